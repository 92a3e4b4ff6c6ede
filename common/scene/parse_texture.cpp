// parse_texture: texture, finish and interior bodies (pigments: parse_pigment.cpp) with POV-Ray's
// defaults (manual 3.4.6; docs/povray-semantics.md § 7), and #declare'd ones reused by name.
#include <functional>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

Finish Parser::parse_finish_body() {
  Depth guard(*this, peek().pos);
  expect_punct("{", "after finish");
  Finish f = default_finish_;
  if (const Symbol* s = take_symbol_of(Symbol::Kind::Finish)) f = s->finish;
  bool diffuse_albedo = false;
  for (;;) {
    if (accept_punct("}")) break;
    Token k = expect_ident("a finish item");
    const std::string& w = k.text;
    if (w == "ambient") {
      parse_ignored_color("ambient");  // not physical: ignored (DESIGN.md)
    } else if (w == "emission") {
      f.emission = parse_color_value("emission");
    } else if (w == "diffuse") {
      diffuse_albedo = accept_ident("albedo");
      f.diffuse = parse_non_negative("diffuse");
      if (accept_punct(",")) {
        parse_float("back-side diffuse");
        warn(k.pos, "the second (back-side) diffuse value is ignored");
      }
    } else if (w == "brilliance") {
      f.brilliance = parse_float("brilliance");
      if (f.brilliance != 1.0) warn(k.pos, "brilliance is not Lambertian: ignored (ris uses brilliance 1)");
    } else if (w == "phong") {
      accept_ident("albedo");  // the value is the energy-conserving lobe's Ks either way
      f.phong = parse_non_negative("phong");
    } else if (w == "phong_size") {
      f.phong_size = parse_non_negative("phong_size");
    } else if (w == "specular" || w == "roughness") {
      if (w == "specular") accept_ident("albedo");
      double v = parse_float(w.c_str());
      if (w == "specular") f.specular = v;
      warn(k.pos, w + " (Blinn highlight) ignored: use phong for a glossy lobe");
    } else if (w == "metallic") {
      if (at_float_start()) parse_float("metallic");
      f.metallic = true;
      warn(k.pos, "metallic ignored");
    } else if (w == "conserve_energy") {
      f.conserve_energy = true;
    } else if (w == "reflection") {
      if (accept_punct("{")) {
        f.reflection_max = parse_color_value("reflection");
        f.reflection_min = f.reflection_max;
        if (accept_punct(",")) {
          f.reflection_min = f.reflection_max;
          f.reflection_max = parse_color_value("reflection maximum");
        } else if (peek().kind != Token::Kind::Ident && !peek().is_punct("}")) {
          f.reflection_min = f.reflection_max;
          f.reflection_max = parse_color_value("reflection maximum");
        }
        for (;;) {
          if (accept_punct("}")) break;
          Token r = expect_ident("a reflection item (fresnel, falloff, metallic, exponent)");
          if (r.text == "fresnel") f.fresnel = parse_optional_bool();
          else if (r.text == "falloff") f.reflection_falloff = parse_float("falloff");
          else if (r.text == "metallic") {
            if (at_float_start()) parse_float("metallic");
            warn(r.pos, "reflection metallic ignored");
          } else if (r.text == "exponent") {
            parse_float("exponent");
            warn(r.pos, "reflection exponent ignored (not physical)");
          } else {
            fail(r.pos, "unknown reflection item " + describe(r));
          }
        }
      } else {
        f.reflection_max = parse_color_value("reflection");
        f.reflection_min = f.reflection_max;
      }
    } else if (w == "crand") {
      parse_float("crand");
      warn_once("crand", k.pos, "crand (random speckle added to the shading) ignored: no physical meaning");
    } else if (w == "irid" || w == "subsurface") {
      fail(k.pos, "finish item '" + w + "' is outside the ris subset");
    } else {
      fail(k.pos, "unknown finish item " + describe(k));
    }
  }
  // POV-Ray 3.7 Parse_Finish: `diffuse albedo` multiplies diffuse by (brilliance + 1) / 2.
  if (diffuse_albedo) f.diffuse *= (f.brilliance + 1.0) / 2.0;
  return f;
}

Interior Parser::parse_interior_body() {
  Depth guard(*this, peek().pos);
  expect_punct("{", "after interior");
  Interior in;
  if (const Symbol* s = take_symbol_of(Symbol::Kind::Interior)) in = s->interior;
  for (;;) {
    if (accept_punct("}")) break;
    Token k = expect_ident("an interior item");
    if (k.text == "ior") {
      SourcePos pos = peek().pos;
      in.ior = parse_float("ior");
      if (!(in.ior > 0.0)) fail(pos, "ior must be positive");
    } else if (k.text == "dispersion" || k.text == "fade_distance" || k.text == "fade_power" || k.text == "caustics") {
      parse_float(k.text.c_str());
      warn(k.pos, "interior " + k.text + " ignored");
    } else if (k.text == "fade_color" || k.text == "fade_colour") {
      parse_ignored_color("fade_color");
      warn(k.pos, "interior fade_color ignored");
    } else {
      fail(k.pos, "interior item " + describe(k) + " is outside the ris subset (ior)");
    }
  }
  return in;
}

Texture Parser::parse_texture_body() {
  Depth guard(*this, peek().pos);
  expect_punct("{", "after texture");
  Texture t;
  if (const Symbol* s = take_symbol_of(Symbol::Kind::Texture)) t = s->texture;
  Transforms moved;  // a texture's transforms move its pigment's pattern
  for (;;) {
    if (accept_punct("}")) break;
    if (parse_transform(moved)) continue;
    Token k = expect_ident("pigment or finish in a texture");
    if (k.text == "checker" && peek().is_ident("texture")) t = parse_texture_checker(k);
    else if (k.text == "pigment") t.pigment = parse_pigment_body();
    else if (k.text == "finish") t.finish = parse_finish_body();
    else if (k.text == "normal") {
      skip_block(k.pos);
      warn_once("normal", k.pos, "normal { } (bump mapping) skipped: ris shades with the true surface normal");
    }
    else fail(k.pos, "texture item " + describe(k) + " is outside the ris subset (pigment, finish)");
  }
  move_texture(t, moved);
  return t;
}

Pigment map_colours(const Pigment& p, const std::function<void(Color5&)>& f) {
  Pigment out = p;
  f(out.color);
  if (p.pattern) {
    auto pat = std::make_shared<Pattern>(*p.pattern);
    for (Pigment& e : pat->entries) e = map_colours(e, f);
    for (auto& e : pat->map) e.second = map_colours(e.second, f);
    out.pattern = pat;
  }
  return out;
}

// texture { checker texture { A } texture { B } }: the checker of the two textures' pigments, each
// times its own diffuse over A's; the lobes (phong, reflection ...) are A's everywhere, with one
// warning where B's finish differs.
Texture Parser::parse_texture_checker(const Token& kw) {
  Texture a, b;
  expect_ident("texture");
  a = parse_texture_body();
  accept_punct(",");
  if (!accept_ident("texture")) fail(peek().pos, "a texture checker takes two textures");
  b = parse_texture_body();
  if (!a.below.empty() || !b.below.empty()) fail(kw.pos, "layered textures in a texture checker are outside the ris subset");
  const Finish fa = a.finish ? *a.finish : default_finish_, fb = b.finish ? *b.finish : default_finish_;
  const Pigment black;
  const Pigment pa = a.pigment ? *a.pigment : (default_pigment_ ? *default_pigment_ : black);
  const Pigment pb = b.pigment ? *b.pigment : (default_pigment_ ? *default_pigment_ : black);
  if (fb.phong != fa.phong || fb.phong_size != fa.phong_size || fb.reflection_max != fa.reflection_max ||
      fb.emission != fa.emission)
    warn_once("texture checker", kw.pos, "texture checker: the second texture's finish differs; ris uses the first's "
                                          "lobes on both (the albedo follows each texture's diffuse)");
  auto pat = std::make_shared<Pattern>();
  pat->kind = Pattern::Kind::Checker;
  const double factor = fa.diffuse > 0.0 ? fb.diffuse / fa.diffuse : 0.0;
  pat->entries = {pa, map_colours(pb, [factor](Color5& c) { c[0] *= factor, c[1] *= factor, c[2] *= factor; })};
  Texture t;
  t.finish = fa;
  t.pigment = Pigment{};
  t.pigment->pattern = pat;
  for (int i = 0; i < 5; ++i) t.pigment->color[i] = 0.5 * (pat->entries[0].color[i] + pat->entries[1].color[i]);
  for (const Pigment* e : {&pa, &pb})
    if (t.pigment->unsupported.empty() && !e->unsupported.empty())
      t.pigment->unsupported = e->unsupported, t.pigment->unsupported_pos = e->unsupported_pos;
  return t;
}

void move_texture(Texture& t, const Transforms& moved) {
  if (moved.empty()) return;
  if (t.pigment && t.pigment->pattern) {
    auto pattern = std::make_shared<Pattern>(*t.pigment->pattern);
    pattern->transforms.insert(pattern->transforms.end(), moved.begin(), moved.end());
    t.pigment->pattern = pattern;
  }
  for (Texture& layer : t.below) move_texture(layer, moved);
}

Texture layered(Texture under, Texture top) {
  std::vector<Texture> layers = std::move(under.below);
  under.below.clear();
  layers.push_back(std::move(under));
  for (Texture& l : top.below) layers.push_back(std::move(l));
  top.below = std::move(layers);
  return top;
}

}  // namespace ris::sdl
