// parse_pigment: pigment { } bodies (POV-Ray 3.4.6.1): a solid colour, a declared pigment, or one of
// the patterns ris evaluates (checker, hexagon, brick, average, image_map, and the continuous patterns of
// parse_patterns.cpp with a colour or pigment map), with their transforms. Another pattern (cells,
// image_pattern, ...) is read past and remembered as unsupported: a scene may declare it (textures.inc
// declares dozens), placing it on an object is the error.
#include <algorithm>
#include <cmath>
#include <set>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
const std::set<std::string>& unsupported_patterns() {
  static const std::set<std::string> k = {
      "aoi", "boxed", "cells", "cubic", "cylindrical", "density_file", "facets", "function",
      "image_pattern", "julia", "magnet", "object", "pavement", "pigment_pattern",
      "quilted", "slope", "spherical", "square", "tiling", "triangular"};
  return k;
}

// Keywords that modify a pattern rather than start one of its colours.
bool is_pattern_modifier(const std::string& w) {
  static const std::set<std::string> k = {
      "translate", "rotate", "scale", "matrix", "transform", "color_map", "colour_map", "pigment_map",
      "turbulence", "octaves", "omega", "lambda", "frequency", "phase", "ramp_wave", "triangle_wave",
      "sine_wave", "scallop_wave", "cubic_wave", "poly_wave", "warp", "quick_color", "quick_colour",
      "mortar", "brick_size", "noise_generator", "interpolate", "agate_turb"};
  return k.count(w) > 0;
}

Pigment solid(const Color5& c) {
  Pigment p;
  p.color = c;
  return p;
}

Color5 mix(const Color5& a, const Color5& b, double w) {
  Color5 c{};
  for (int i = 0; i < 5; ++i) c[i] = a[i] + (b[i] - a[i]) * w;
  return c;
}

// The mean colour over the pattern's cell: what a texture averages to (the tests' closed forms).
Color5 mean_color(const Pattern& p) {
  Color5 m{};
  auto add = [&m](const Color5& c, double w) {
    for (int i = 0; i < 5; ++i) m[i] += c[i] * w;
  };
  switch (p.kind) {
    case Pattern::Kind::Checker:
    case Pattern::Kind::Hexagon:
      for (const Pigment& e : p.entries) add(e.color, 1.0 / static_cast<double>(p.entries.size()));
      break;
    case Pattern::Kind::Brick: {
      const DVec3 f = DVec3(1.0) - DVec3(p.mortar) / p.brick_size;  // the brick's share along each axis
      const double brick = std::max(0.0, f.x) * std::max(0.0, f.y) * std::max(0.0, f.z);
      add(p.entries[0].color, 1.0 - brick);
      add(p.entries[1].color, brick);
      break;
    }
    case Pattern::Kind::ImageMap: {
      const Rgbft c = image_map_mean(*p.image);
      add({c[0], c[1], c[2], c[3], c[4]}, 1.0);
      break;
    }
    case Pattern::Kind::Average: {
      double total = 0.0;
      for (const auto& e : p.map) total += e.first;
      for (const auto& e : p.map) add(e.second.color, e.first / total);
      break;
    }
    case Pattern::Kind::Mapped: {
      const patterns::ScalarPattern plain_gradient;
      const patterns::ScalarPattern& s = p.scalar;
      bool ascending = true;
      for (size_t i = 1; i < p.map.size(); ++i) ascending = ascending && p.map[i].first >= p.map[i - 1].first;
      if (s.function != patterns::Function::Gradient || s.turbulence != plain_gradient.turbulence ||
          s.frequency != 1.0 || s.phase != 0.0 || s.wave != patterns::Wave::Ramp || !ascending)
        return sampled_map_mean(p);
      // A plain gradient takes every value of [0, 1) equally often: the mean is the map's integral,
      // constant below its first key and above its last, linear between keys.
      const auto& e = p.map;
      add(e.front().second.color, std::clamp(e.front().first, 0.0, 1.0));
      for (size_t i = 0; i + 1 < e.size(); ++i) {
        const double a = std::clamp(e[i].first, 0.0, 1.0), b = std::clamp(e[i + 1].first, 0.0, 1.0);
        add(mix(e[i].second.color, e[i + 1].second.color, 0.5), b - a);
      }
      add(e.back().second.color, 1.0 - std::clamp(e.back().first, 0.0, 1.0));
      break;
    }
  }
  return m;
}

void inherit_unsupported(Pigment& into, const Pigment& from) {
  if (into.unsupported.empty() && !from.unsupported.empty()) {
    into.unsupported = from.unsupported;
    into.unsupported_pos = from.unsupported_pos;
  }
}
}  // namespace

std::vector<std::pair<double, Pigment>> Parser::parse_color_map_body(bool pigments, bool ordered) {
  Depth guard(*this, peek().pos);
  const SourcePos pos = peek().pos;
  expect_punct("{", pigments ? "after pigment_map" : "after color_map");
  std::vector<std::pair<double, Pigment>> map;
  if (const Symbol* s = take_symbol_of(Symbol::Kind::ColorMap)) map = s->color_map;
  while (accept_punct("[")) {
    const double key = parse_float("a map key");
    accept_punct(",");
    if (!pigments && peek().kind == Token::Kind::Number) {
      // POV-Ray's old form [a b color C1 color C2]: two entries.
      const double key2 = parse_float("the map's second key");
      map.emplace_back(key, solid(parse_color_value("a color_map colour")));
      accept_punct(",");
      map.emplace_back(key2, solid(parse_color_value("a color_map colour")));
    } else if (pigments) {
      Pigment p;
      if (peek().is_ident("pigment")) {
        take();
        p = parse_pigment_body();
      } else if (const Symbol* s = take_symbol_of(Symbol::Kind::Pigment)) {
        p = s->pigment;
        // A declared pigment in a map entry may be moved there: [0.25 P scale 0.25 rotate z*5].
        if (p.pattern) {
          auto moved = std::make_shared<Pattern>(*p.pattern);
          while (parse_transform(moved->transforms)) {}
          p.pattern = moved;
        } else {
          Transforms of_solid;
          while (parse_transform(of_solid)) {}
        }
      } else {
        p = solid(parse_color_value("a pigment_map colour"));
      }
      map.emplace_back(key, std::move(p));
    } else {
      map.emplace_back(key, solid(parse_color_value("a color_map colour")));
    }
    expect_punct("]", "to close the map entry");
  }
  expect_punct("}", pigments ? "to close pigment_map" : "to close color_map");
  if (map.empty()) fail(pos, "the map has no entries");
  if (!ordered) {  // average's weights: non-negative, not all zero (a map's keys may decrease, as in POV-Ray)
    double total = 0.0;
    for (const auto& e : map) {
      if (!(e.first >= 0.0)) fail(pos, "an average's weights must not be negative");
      total += e.first;
    }
    if (!(total > 0.0)) fail(pos, "an average's weights must not all be zero");
  }
  return map;
}

bool Parser::parse_pattern(Pigment& p, const Token& kw) {
  const std::string& w = kw.text;
  int entries = 0;
  auto pat = std::make_shared<Pattern>();
  if (w == "checker") pat->kind = Pattern::Kind::Checker, entries = 2;
  else if (w == "hexagon") pat->kind = Pattern::Kind::Hexagon, entries = 3;
  else if (w == "brick") pat->kind = Pattern::Kind::Brick, entries = 2;
  else if (w == "average") pat->kind = Pattern::Kind::Average;
  else if (w == "image_map") parse_image_map(*pat);
  else if (is_continuous_pattern(w)) parse_continuous_pattern(*pat, kw);
  else return false;
  for (int i = 0; i < entries; ++i) {
    if (i > 0) accept_punct(",");
    const Token& t = peek();
    if (t.is_punct("}") || (t.kind == Token::Kind::Ident && is_pattern_modifier(t.text))) break;
    Pigment e;
    if (t.is_ident("pigment")) {
      take();
      e = parse_pigment_body();
    } else {
      e = solid(parse_color_value("a pattern colour"));
    }
    inherit_unsupported(p, e);
    pat->entries.push_back(std::move(e));
  }
  if (pat->kind == Pattern::Kind::Checker && pat->entries.empty()) {
    pat->entries = {solid({0, 0, 1, 0, 0}), solid({0, 1, 0, 0, 0})};  // POV-Ray's default: blue, green
  }
  if (static_cast<int>(pat->entries.size()) != entries && entries > 0)
    fail(kw.pos, w + " takes " + std::to_string(entries) + " colours or pigments, " +
                     std::to_string(pat->entries.size()) + " given");
  p.pattern = pat;
  return true;
}

Pigment Parser::parse_pigment_body() {
  Depth guard(*this, peek().pos);
  expect_punct("{", "after pigment");
  Pigment p;
  if (const Symbol* s = take_symbol_of(Symbol::Kind::Pigment)) p = s->pigment;
  if (peek().kind == Token::Kind::Ident && !is_pattern_modifier(peek().text) &&
      unsupported_patterns().count(peek().text)) {
    const Token kw = take();
    if (p.unsupported.empty()) {
      p.unsupported = "pigment pattern '" + kw.text + "' is outside the ris subset";
      p.unsupported_pos = kw.pos;
    }
    for (int level = 1; level > 0;) {  // the rest of the body, read past
      const Token t = take();
      if (t.kind == Token::Kind::End) fail(kw.pos, "unterminated pigment: missing '}'");
      if (t.is_punct("{")) ++level;
      if (t.is_punct("}")) --level;
    }
    return p;
  }
  if (peek().kind == Token::Kind::Ident) {
    const Token& t = peek();
    if (t.text == "checker" || t.text == "hexagon" || t.text == "brick" || t.text == "average" ||
        t.text == "image_map" || is_continuous_pattern(t.text)) {
      const Token kw = take();
      parse_pattern(p, kw);
    }
  }
  if (!p.pattern && !peek().is_punct("}") &&
      !(peek().kind == Token::Kind::Ident && is_pattern_modifier(peek().text)))
    p.color = parse_color_value("a pigment colour");
  // Modifiers: a copy of the pattern is changed (a declared pigment is shared).
  std::shared_ptr<Pattern> pat = p.pattern ? std::make_shared<Pattern>(*p.pattern) : nullptr;
  Transforms of_solid;  // a solid colour looks the same under any transform
  for (;;) {
    if (accept_punct("}")) break;
    if (parse_transform(pat ? pat->transforms : of_solid)) continue;
    const Token k = expect_ident("a pigment item or '}'");
    const std::string& w = k.text;
    if (w == "color_map" || w == "colour_map" || w == "pigment_map") {
      const bool average = pat && pat->kind == Pattern::Kind::Average;
      auto map = parse_color_map_body(w == "pigment_map", !average);
      if (!pat || (pat->kind != Pattern::Kind::Mapped && !(average && w == "pigment_map"))) {
        if (p.unsupported.empty()) {
          p.unsupported = "a " + w + " needs a continuous pattern (gradient, wood, bozo, ...) in ris";
          p.unsupported_pos = k.pos;
        }
        continue;
      }
      for (const auto& e : map) inherit_unsupported(p, e.second);
      pat->map = std::move(map);
    } else if (w == "brick_size" && pat && pat->kind == Pattern::Kind::Brick) {
      const SourcePos at = peek().pos;
      pat->brick_size = parse_vec3("brick_size");
      if (!(pat->brick_size.x > 0.0 && pat->brick_size.y > 0.0 && pat->brick_size.z > 0.0))
        fail(at, "brick_size must be positive");
    } else if (w == "mortar" && pat && pat->kind == Pattern::Kind::Brick) {
      pat->mortar = parse_non_negative("mortar");
    } else if (pat && parse_pattern_modifier(*pat, k)) {
    } else if (w == "turbulence" || w == "octaves" || w == "omega" || w == "lambda" || w == "frequency" ||
               w == "phase" || w == "noise_generator" || w == "poly_wave" || w == "interpolate") {
      if (w == "turbulence") parse_vec3(w.c_str());
      else if (w != "poly_wave" || at_float_start()) parse_float(w.c_str());
      warn_once(w, k.pos, w + " in a solid pigment ignored: a solid colour has no pattern to change");
    } else if (w == "ramp_wave" || w == "triangle_wave" || w == "sine_wave" || w == "scallop_wave" ||
               w == "cubic_wave" || w == "agate_turb") {
      if (w == "agate_turb") parse_float(w.c_str());
      warn_once(w, k.pos, w + " ignored: it shapes the value of a continuous pattern only");
    } else if (w == "warp") {
      skip_block(k.pos);
      warn_once("warp", k.pos, "warp { } in a pigment ignored: ris evaluates the pattern unwarped");
    } else if (w == "quick_color" || w == "quick_colour") {
      parse_ignored_color(w.c_str());
    } else {
      fail(k.pos, "unknown pigment item " + describe(k));
    }
  }
  if (pat) {
    if (pat->kind == Pattern::Kind::Average && pat->map.empty()) fail(peek().pos, "average needs a pigment_map");
    p.color = mean_color(*pat);
    p.pattern = pat;
  }
  return p;
}

}  // namespace ris::sdl
