// parse_settings: the scene's settings, camera { }, sky_sphere { }, background { } and
// global_settings { } (POV-Ray 3.7; grammar in docs/povray-semantics.md § 8).
#include "common/scene/camera_build.hpp"
#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

// ---- camera -----------------------------------------------------------------------------------

CameraSpec Parser::parse_camera_spec(const Token& kw) {
  Depth guard(*this, kw.pos);
  CameraSpec c;
  c.pos = kw.pos;
  expect_punct("{", "after camera");
  if (peek().kind == Token::Kind::Ident) {
    if (const Symbol* s = lookup(peek().text)) {
      if (s->kind != Symbol::Kind::Camera) fail_here("'" + peek().text + "' is not a camera");
      c = *s->camera;
      c.pos = kw.pos;
      take();
    }
  }
  if (accept_ident("perspective")) c.orthographic = false;
  else if (accept_ident("orthographic")) c.orthographic = true;
  for (;;) {
    const Token& t = peek();
    if (t.is_punct("}")) break;
    if (parse_transform(c.transforms)) continue;
    Token k = expect_ident("a camera item");
    const std::string& w = k.text;
    if (w == "location" || w == "look_at" || w == "up" || w == "right" || w == "direction" || w == "sky" ||
        w == "focal_point" || w == "angle" || w == "aperture") {
      c.items.push_back({w, parse_expr(), k.pos});
    } else if (w == "blur_samples") {
      ExprPtr n = parse_expr();
      if (accept_punct(",")) n = parse_expr();  // blur_samples min, max: we keep max
      c.items.push_back({w, n, k.pos});
    } else if (w == "confidence" || w == "variance") {
      parse_float(w.c_str());  // POV's adaptive focal-blur stop; our sampler does not stop early
    } else if (w == "fisheye" || w == "ultra_wide_angle" || w == "omnimax" || w == "panoramic" ||
               w == "cylinder" || w == "spherical" || w == "mesh_camera") {
      fail(k.pos, "camera type '" + w + "' is outside the ris subset (perspective, orthographic)");
    } else if (w == "perspective" || w == "orthographic") {
      fail(k.pos, "the camera type must come first in camera { }");
    } else {
      fail(k.pos, "unknown camera item " + describe(k));
    }
  }
  take();
  build_camera(c, 0.0);  // reports impossible cameras (look_at = location ...) where they are written
  return c;
}

// ---- global_settings --------------------------------------------------------------------------

void Parser::skip_block(const SourcePos& pos) {
  expect_punct("{", "to open the block");
  int level = 1;
  while (level > 0) {
    Token t = take();
    if (t.kind == Token::Kind::End) fail(pos, "unterminated block: missing '}'");
    if (t.is_punct("{")) ++level;
    if (t.is_punct("}")) --level;
  }
}

namespace {
// The pigment with every colour's filter and transmit set to 0; `dropped` tells whether there were any.
Pigment opaque(const Pigment& p, bool& dropped) {
  return map_colours(p, [&dropped](Color5& c) {
    if (c[3] != 0.0 || c[4] != 0.0) dropped = true;
    c[3] = c[4] = 0.0;
  });
}
}  // namespace

// sky_sphere { [SKY] pigment { } ... transforms }: the pigment's colour, or its pattern evaluated by
// direction (DESIGN.md). Filter and transmit mean nothing for radiance (they are dropped, with a
// warning); of layered pigments (POV-Ray composites them by their transmit) only the first is kept.
Sky Parser::parse_sky_body(const Token& kw) {
  expect_punct("{", "after sky_sphere");
  Sky sky;
  if (const Symbol* s = take_symbol_of(Symbol::Kind::Sky)) sky = *s->sky;
  sky.pos = kw.pos;
  bool layered = false;
  for (;;) {
    if (accept_punct("}")) break;
    if (parse_transform(sky.transforms)) continue;
    const Token k = expect_ident("pigment in sky_sphere");
    if (k.text == "emission") {
      sky.color = parse_color_value("sky_sphere emission");
      sky.pigment = nullptr;
      continue;
    }
    if (k.text != "pigment") fail(k.pos, "sky_sphere item " + describe(k) + " is outside the ris subset (pigment)");
    const Pigment p = parse_pigment_body();
    if (layered) {
      warn_once("layered sky", k.pos, "layered sky_sphere pigments: only the first is used");
      continue;
    }
    if (!p.unsupported.empty()) fail(p.unsupported_pos, p.unsupported);
    layered = true;
    sky.color = p.color;
    sky.pigment = nullptr;
    if (p.pattern) {
      bool dropped = false;
      sky.pigment = std::make_shared<const Pigment>(opaque(p, dropped));
      if (dropped) warn_once("sky transmit", k.pos, "sky_sphere: filter and transmit ignored (the environment is radiance)");
    }
  }
  return sky;
}

// background { C } and sky_sphere { ... }: the radiance of every direction no surface is in (an
// environment emitter, DESIGN.md). The last one written holds, as in POV-Ray. fog { } is read and
// left out with one warning: ris renders surfaces in a vacuum.
void Parser::parse_environment(const Token& kw) {
  if (kw.text == "fog") {
    skip_block(kw.pos);
    warn_once("fog", kw.pos, "fog is left out: ris renders surfaces in a vacuum (no participating media)");
    return;
  }
  Sky sky;
  if (kw.text == "background") {
    expect_punct("{", "after background");
    sky.color = parse_color_value("the background colour");
    sky.pos = kw.pos;
    expect_punct("}", "to close background");
  } else {
    sky = parse_sky_body(kw);
  }
  if (sky.color[3] > 0.0 || sky.color[4] > 0.0)
    warn(kw.pos, kw.text + ": filter and transmit ignored (the environment is radiance)");
  out_.environment = std::move(sky);
  count(kw.text);
}

void Parser::parse_global_settings() {
  expect_punct("{", "after global_settings");
  for (;;) {
    if (accept_punct("}")) return;
    Token k = expect_ident("a global_settings item");
    const std::string& w = k.text;
    if (w == "assumed_gamma") {
      double g = parse_float("assumed_gamma");
      if (g != 1.0) warn(k.pos, "assumed_gamma " + std::to_string(g) + " ignored: ris works in linear colour");
    } else if (w == "max_trace_level") {
      out_.max_trace_level = static_cast<int>(parse_count("max_trace_level", 1, 256));
    } else if (w == "adc_bailout") {
      out_.adc_bailout = parse_non_negative("adc_bailout");
    } else if (w == "ambient_light") {
      parse_ignored_color("ambient_light");
      warn(k.pos, "ambient_light ignored (ambient is not physical)");
    } else if (w == "photons") {
      parse_photons(k, PhotonsIn::Global);
    } else if (peek().is_punct("{")) {
      skip_block(k.pos);
      warn(k.pos, "global_settings " + w + " { } ignored (outside the ris subset)");
    } else {
      if (at_float_start() || peek().is_punct("<") || peek().is_ident("rgb") || peek().is_ident("color")) parse_color();
      warn(k.pos, "global_settings " + w + " ignored (outside the ris subset)");
    }
  }
}

}  // namespace ris::sdl
