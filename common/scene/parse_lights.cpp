// parse_lights: light_source { ... } and ris.inc's lights, RectLight, SphereLight and PointLight
// (POV-Ray 3.7's light sources; grammar in docs/povray-semantics.md § 8).
#include <algorithm>
#include <cmath>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

NodePtr Parser::parse_light_source(const Token& kw) {
  auto n = std::make_shared<Node>();
  n->kind = Node::Kind::Light;
  n->keyword = kw.text;
  n->pos = kw.pos;
  expect_punct("{", "after light_source");
  LightSpec l;
  bool copied = false;
  if (peek().kind == Token::Kind::Ident) {
    const Token id = peek();
    if (const Symbol* s = take_symbol_of(Symbol::Kind::Object)) {
      if (s->node->kind != Node::Kind::Light) fail(id.pos, "'" + id.text + "' is not a light_source");
      *n = *s->node;
      l = *n->light;
      copied = true;
    }
  }
  if (!copied) {
    l.location = parse_vec3("the light location");
    skip_comma();
    l.color = parse_color_value("the light colour");
  }
  for (;;) {
    if (peek().is_punct("}")) break;
    if (parse_transform(n->transforms)) continue;
    Token k = expect_ident("a light_source item");
    const std::string& w = k.text;
    if (w == "spotlight") {
      l.kind = LightSpec::Kind::Spot;
      l.radius = 30.0, l.falloff = 45.0, l.tightness = 0.0;  // parse.cpp: spotlight resets these
    } else if (w == "parallel") {
      l.kind = LightSpec::Kind::Parallel;
    } else if (w == "point_at") {
      l.point_at = parse_vec3("point_at");
    } else if (w == "radius") {
      l.radius = parse_float("radius");
    } else if (w == "falloff") {
      l.falloff = parse_float("falloff");
    } else if (w == "tightness") {
      l.tightness = parse_non_negative("tightness");
    } else if (w == "fade_distance") {
      l.fade_distance = parse_non_negative("fade_distance");
    } else if (w == "fade_power") {
      l.fade_power = parse_non_negative("fade_power");
    } else if (w == "shadowless") {
      l.shadowless = true;
    } else if (w == "area_light") {
      l.area = true;
      l.axis1 = parse_vec3("area_light axis 1");
      skip_comma();
      l.axis2 = parse_vec3("area_light axis 2");
      skip_comma();
      l.size1 = static_cast<int>(parse_count("area_light size 1", 1, 1024));
      skip_comma();
      l.size2 = static_cast<int>(parse_count("area_light size 2", 1, 1024));
    } else if (w == "jitter") {
      l.jitter = true;
    } else if (w == "adaptive") {
      l.adaptive = static_cast<int>(parse_count("adaptive", 0, 100));
    } else if (w == "circular") {
      l.circular = true;
    } else if (w == "orient") {
      l.orient = true;
    } else if (w == "area_illumination") {
      l.area_illumination = parse_optional_bool();
    } else if (w == "looks_like") {
      expect_punct("{", "after looks_like");
      if (!at_object_start()) fail_here("expected an object in looks_like { }, found " + describe(peek()));
      n->looks_like = parse_object();
      if (!n->looks_like->unsupported.empty() && n->unsupported.empty()) {
        n->unsupported = n->looks_like->unsupported;
        n->unsupported_pos = n->looks_like->unsupported_pos;
      }
      expect_punct("}", "to close looks_like");
    } else if (w == "media_attenuation" || w == "media_interaction") {
      parse_optional_bool();
      warn(k.pos, w + " ignored");
    } else if (w == "photons") {
      parse_photons(k, PhotonsIn::Light);
    } else if (w == "cylinder" || w == "projected_through") {
      fail(k.pos, "light_source item '" + w + "' is outside the ris subset");
    } else {
      fail(k.pos, "unknown light_source item " + describe(k));
    }
  }
  take();
  if (l.orient && !(l.circular && l.size1 == l.size2 && l.size1 > 1 &&
                    glm::length(l.axis1) == glm::length(l.axis2))) {
    warn(kw.pos, "orient needs circular, equal axes and equal sizes above 1: ignored (as POV-Ray)");
    l.orient = false;
  }
  if (l.area && glm::length(glm::cross(l.axis1, l.axis2)) == 0.0 && l.size1 > 1 && l.size2 > 1)
    fail(kw.pos, "area_light axes must not be parallel");
  n->light = std::make_shared<const LightSpec>(l);
  n->shapes = shape_count(*n);
  return n;
}

// ris.inc's lights, known natively (DESIGN.md): RectLight(Center, Edge1, Edge2, Le),
// SphereLight(Center, Radius, Le), PointLight(Position, I).
NodePtr Parser::parse_ris_light(const Token& kw) {
  if (!ris_inc_) fail(kw.pos, kw.text + " is defined by ris.inc: add #include \"ris.inc\" first");
  auto n = std::make_shared<Node>();
  n->keyword = kw.text;
  n->pos = kw.pos;
  expect_punct("(", ("after " + kw.text).c_str());
  n->points.push_back(parse_vec3("the light position"));
  if (kw.text == "RectLight") {
    n->kind = Node::Kind::RectLight;
    expect_punct(",", "between the arguments");
    n->points.push_back(parse_vec3("Edge1"));
    expect_punct(",", "between the arguments");
    n->points.push_back(parse_vec3("Edge2"));
    if (glm::length(glm::cross(n->points[1], n->points[2])) == 0.0) fail(kw.pos, "RectLight edges are parallel or zero");
  } else if (kw.text == "SphereLight") {
    n->kind = Node::Kind::SphereLight;
    expect_punct(",", "between the arguments");
    SourcePos pos = peek().pos;
    n->a = parse_float("Radius");
    if (!(n->a > 0.0)) fail(pos, "SphereLight radius must be positive");
  } else {
    n->kind = Node::Kind::PointLight;
  }
  expect_punct(",", "between the arguments");
  Color5 c = parse_color_value(kw.text == "PointLight" ? "the intensity" : "the radiance");
  c[3] = c[4] = 0.0;
  n->color = c;
  expect_punct(")", ("to close " + kw.text + "(").c_str());
  n->shapes = shape_count(*n);
  return n;
}

}  // namespace ris::sdl
