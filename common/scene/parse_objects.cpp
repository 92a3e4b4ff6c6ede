// parse_objects: objects and object modifiers (POV-Ray 3.4.4-3.4.7; grammar in
// docs/povray-semantics.md § 8). Transformations: parse_transform.cpp; light sources and ris.inc's
// lights: parse_lights.cpp.
#include <algorithm>
#include <cmath>
#include <map>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

std::uint64_t shape_count(const Node& n) {
  std::uint64_t count = 0;
  switch (n.kind) {
    case Node::Kind::Union:
    case Node::Kind::Intersection:
    case Node::Kind::Difference:
    case Node::Kind::Merge:
    case Node::Kind::Reference:
      for (const auto& c : n.children) count = std::min(count + c->shapes, kMaxShapes + 1);
      return count;
    case Node::Kind::Mesh: return n.faces.size();
    case Node::Kind::Light: return 1 + (n.looks_like ? n.looks_like->shapes : 0);
    default: return 2;  // a RectLight is two triangles; everything else one shape
  }
}

const char* unsupported_object(const std::string& w) {
  static const std::map<std::string, const char*> k = {
      {"isosurface", "isosurfaces are outside the ris subset"},
      {"parametric", "parametric surfaces are outside the ris subset"},
      {"blob", "blobs are outside the ris subset"},
      {"height_field", "height fields are outside the ris subset"},
      {"sor", "sor is outside the ris subset"},
      {"sphere_sweep", "sphere_sweep is outside the ris subset"},
      {"cubic", "cubic is outside the ris subset"},
      {"poly", "poly is outside the ris subset"},
      {"polynomial", "polynomial is outside the ris subset"},
      {"bicubic_patch", "bicubic_patch is outside the ris subset"},
      {"julia_fractal", "julia_fractal is outside the ris subset"},
      {"ovus", "ovus is outside the ris subset"},
      {"lemon", "lemon is outside the ris subset"},
  };
  auto it = k.find(w);
  return it == k.end() ? nullptr : it->second;
}

bool Parser::at_object_start() {
  const Token& t = peek();
  if (t.kind != Token::Kind::Ident) return false;
  return is_object_keyword(t.text) || t.text == "RectLight" || t.text == "SphereLight" || t.text == "PointLight" ||
         unsupported_object(t.text);
}

// The object is read to its closing brace (directives and macro calls inside it run, as POV-Ray
// runs them) and kept as a placeholder that names why it cannot be rendered.
NodePtr Parser::parse_unsupported_object(const Token& kw, const char* why) {
  auto n = std::make_shared<Node>();
  n->kind = Node::Kind::Unsupported;
  n->keyword = kw.text;
  n->pos = kw.pos;
  n->unsupported = why;
  n->unsupported_pos = kw.pos;
  skip_block(kw.pos);
  return n;
}

// text { ttf "font.ttf" "string" ... }: ris reads no TrueType fonts. The object is read to its closing
// brace and left out (an empty union), with one warning: text in the example scenes labels a
// picture, and the rest of the scene renders as written.
NodePtr Parser::parse_skipped_text(const Token& kw) {
  auto n = std::make_shared<Node>();
  n->kind = Node::Kind::Union;
  n->keyword = kw.text;
  n->pos = kw.pos;
  skip_block(kw.pos);
  warn_once("text", kw.pos, "text objects are left out: ris reads no TrueType fonts");
  return n;
}

void Parser::parse_material_body(std::optional<Texture>& texture, std::optional<Interior>& interior,
                                 Transforms* transforms) {
  expect_punct("{", "after material");
  if (const Symbol* s = take_symbol_of(Symbol::Kind::Material)) {
    if (s->material_texture) texture = s->texture;
    if (s->material_interior) interior = s->interior;
  }
  for (;;) {
    if (accept_punct("}")) break;
    if (peek().is_ident("texture")) {
      take();
      texture = parse_texture_body();
    } else if (peek().is_ident("interior")) {
      take();
      interior = parse_interior_body();
    } else if (!transforms || !parse_transform(*transforms)) {
      fail_here("expected texture or interior in material { }, found " + describe(peek()));
    }
  }
}

bool Parser::parse_modifier(Node& n) {
  if (parse_transform(n.transforms)) return true;
  const Token& t = peek();
  if (t.kind != Token::Kind::Ident) return false;
  const std::string w = t.text;
  if (w == "inverse") {
    take();
    n.inverse = !n.inverse;
  } else if (w == "open" && (n.kind == Node::Kind::Cone || n.kind == Node::Kind::Prism)) {
    take();
    n.open = true;
  } else if (w == "texture") {
    Token k = take();
    // POV-Ray layers a second texture over the first (layered textures).
    Texture t = parse_texture_body();
    n.texture = n.texture_keyword && n.texture ? layered(std::move(*n.texture), std::move(t)) : std::move(t);
    n.texture_keyword = true;
  } else if (w == "pigment") {
    take();
    if (!n.texture) n.texture = Texture{};
    n.texture->pigment = parse_pigment_body();
  } else if (w == "finish") {
    take();
    if (!n.texture) n.texture = Texture{};
    n.texture->finish = parse_finish_body();
  } else if (w == "interior") {
    take();
    n.interior = parse_interior_body();
  } else if (w == "no_shadow") {
    take();
    n.no_shadow = true;
  } else if (w == "hollow" || w == "double_illuminate" || w == "sturm" || w == "no_radiosity") {
    Token k = take();
    const bool on = parse_optional_bool();  // each takes an optional boolean, as in POV-Ray 3.7
    if (w != "hollow" && on) warn(k.pos, w + " ignored");
  } else if (w == "normal") {
    Token k = take();
    skip_block(k.pos);
    warn_once("normal", k.pos, "normal { } (bump mapping) skipped: ris shades with the true surface normal");
  } else if (w == "bounded_by" && n.kind != Node::Kind::Quartic) {
    skip_block(take().pos);  // a bounding hint for POV-Ray's own speed: no effect on the image
  } else if (w == "photons") {
    const Token k = take();
    parse_photons(k, PhotonsIn::Object);
  } else if (w == "radiosity") {
    Token k = take();
    skip_block(k.pos);
    warn_once(w, k.pos, w + " { } skipped: path tracing needs no radiosity settings");
  } else if (w == "clipped_by" || (w == "bounded_by" && n.kind == Node::Kind::Quartic)) {
    // A quartic's bounded_by clips it (parse_quartic.cpp); bounded_by { clipped_by } is that clip.
    const Token k = take();
    expect_punct("{", (std::string("after ") + w).c_str());
    if (w == "bounded_by" && accept_ident("clipped_by")) {
      // bounded_by { clipped_by }: the bound is the clip, read already.
    } else if (accept_ident("bounded_by")) {  // clipped_by { bounded_by }: clipped by the bounds, which ris has none of
      warn_once("clipped_by bounded_by", k.pos, "clipped_by { bounded_by } ignored: ris keeps no bounded_by objects");
    } else {
      while (!peek().is_punct("}")) {
        if (!at_object_start()) fail_here("expected an object in " + w + ", found " + describe(peek()));
        n.clipped_by.push_back(parse_object());
        const NodePtr& c = n.clipped_by.back();
        if (!c->unsupported.empty() && n.unsupported.empty()) {
          n.unsupported = c->unsupported;
          n.unsupported_pos = c->unsupported_pos;
        }
      }
    }
    expect_punct("}", (std::string("to close ") + w).c_str());
  } else if (w == "no_reflection") {
    const Token k = take();
    if (parse_optional_bool()) warn_once(w, k.pos, "no_reflection ignored: ris shows every object on every path (mirrors too)");
  } else if (w == "no_image") {
    const Token k = take();
    if (parse_optional_bool() && n.unsupported.empty()) {
      n.unsupported = "no_image is outside the ris subset: an object that mirrors and shadows show but the camera "
                      "does not has no physical counterpart, and drawing it would show what the scene hides";
      n.unsupported_pos = k.pos;
    }
  } else if (w == "inverse" || w == "open" || w == "interior_texture") {
    Token k = take();
    if (w == "interior_texture") skip_block(k.pos);
    if (n.unsupported.empty()) {
      n.unsupported = "object modifier '" + w + "' is outside the ris subset";
      n.unsupported_pos = k.pos;
    }
  } else if (w == "material") {
    take();
    parse_material_body(n.texture, n.interior, &n.transforms);
  } else {
    return false;
  }
  return true;
}

void Parser::parse_modifiers(Node& n) {
  while (!peek().is_punct("}")) {
    if (!parse_modifier(n)) fail_here("expected an object modifier or '}', found " + describe(peek()));
  }
}

NodePtr Parser::parse_object() {
  Token kw = take();
  Depth guard(*this, kw.pos);
  const std::string& w = kw.text;
  if (const char* why = unsupported_object(w)) return parse_unsupported_object(kw, why);
  if (w == "text") return parse_skipped_text(kw);
  count(kw.text);
  if (w == "RectLight" || w == "SphereLight" || w == "PointLight") return parse_ris_light(kw);
  if (w == "light_source") return parse_light_source(kw);
  auto n = std::make_shared<Node>();
  n->keyword = w;
  n->pos = kw.pos;
  expect_punct("{", ("after " + w).c_str());
  auto comma = [&] { skip_comma(); };  // commas between items are optional (POV-Ray's Parse_Comma)
  if (w == "sphere") {
    n->kind = Node::Kind::Sphere;
    n->center = parse_expr();
    comma();
    n->radius = parse_expr();
  } else if (w == "box") {
    n->kind = Node::Kind::Box;
    n->points.push_back(parse_vec3("a box corner"));
    comma();
    n->points.push_back(parse_vec3("a box corner"));
  } else if (w == "plane") {
    n->kind = Node::Kind::Plane;
    SourcePos pos = peek().pos;
    n->points.push_back(parse_vec3("the plane normal"));
    if (glm::length(n->points[0]) == 0.0) fail(pos, "the plane normal is a zero vector");
    comma();
    n->a = parse_float("the plane offset");
  } else if (w == "disc") {
    n->kind = Node::Kind::Disc;
    n->points.push_back(parse_vec3("the disc centre"));
    comma();
    SourcePos pos = peek().pos;
    n->points.push_back(parse_vec3("the disc normal"));
    if (glm::length(n->points[1]) == 0.0) fail(pos, "the disc normal is a zero vector");
    comma();
    n->a = parse_float("the disc radius");
    if (accept_punct(",")) n->b = parse_non_negative("the disc hole radius");
  } else if (w == "cylinder" || w == "cone") {
    // cylinder { base, cap, radius } and cone { base, base_radius, cap, cap_radius }
    n->kind = Node::Kind::Cone;
    const bool cone = w == "cone";
    n->points.push_back(parse_vec3("the base point"));
    comma();
    if (cone) {
      n->a = parse_non_negative("the base radius");
      comma();
    }
    n->points.push_back(parse_vec3("the cap point"));
    comma();
    if (cone) {
      n->b = parse_non_negative("the cap radius");
    } else {
      const SourcePos at = peek().pos;
      n->a = n->b = parse_float("the cylinder radius");
      if (!(n->a > 0.0)) fail(at, "the cylinder radius must be positive");
    }
    if (!(std::max(n->a, n->b) > 0.0)) fail(kw.pos, "a cone needs a positive radius at one end at least");
    if (n->points[0] == n->points[1]) fail(kw.pos, "the base and cap points of a " + w + " are the same point");
  } else if (w == "torus") {
    parse_torus_body(*n);
  } else if (w == "quartic" || w == "quadric") {
    parse_quartic_body(*n, w);
  } else if (w == "prism") {
    parse_prism_body(*n);
  } else if (w == "lathe") {
    parse_lathe_body(*n);
  } else if (w == "superellipsoid") {
    parse_superellipsoid_body(*n);
  } else if (w == "triangle" || w == "smooth_triangle") {
    bool smooth = w == "smooth_triangle";
    n->kind = smooth ? Node::Kind::SmoothTriangle : Node::Kind::Triangle;
    for (int k = 0; k < 3; ++k) {
      if (k > 0) comma();
      n->points.push_back(parse_vec3("a triangle vertex"));
      if (smooth) {
        comma();
        n->normals.push_back(parse_vec3("a triangle normal"));
      }
    }
  } else if (w == "polygon") {
    n->kind = Node::Kind::Polygon;
    long count = parse_count("the number of polygon points", 3, kMaxItems);
    for (long k = 0; k < count; ++k) {
      if (peek().is_punct("}"))
        fail_here("polygon: " + std::to_string(count) + " points announced, " + std::to_string(k) + " given");
      comma();
      n->points.push_back(parse_vec3("a polygon point"));
    }
  } else if (w == "mesh") {
    n->kind = Node::Kind::Mesh;
    while (peek().is_ident("triangle") || peek().is_ident("smooth_triangle")) {
      Token t = take();
      Depth inner(*this, t.pos);
      bool smooth = t.text == "smooth_triangle";
      expect_punct("{", ("after " + t.text).c_str());
      MeshFace f;
      for (int k = 0; k < 3; ++k) {
        if (k > 0) comma();
        f.v[k] = static_cast<int>(n->points.size());
        n->points.push_back(parse_vec3("a mesh vertex"));
        if (smooth) {
          comma();
          f.n[k] = static_cast<int>(n->normals.size());
          n->normals.push_back(parse_vec3("a mesh normal"));
        }
      }
      if (accept_ident("texture")) {
        expect_punct("{", "after texture");
        const Token id = peek();
        const Symbol* s = take_symbol_of(Symbol::Kind::Texture);
        if (!s) fail(id.pos, "expected a declared texture (mesh triangles take texture { IDENT }), found " + describe(id));
        f.texture = static_cast<int>(n->mesh_textures.size());
        n->mesh_textures.push_back(s->texture);
        expect_punct("}", "to close texture");
      }
      expect_punct("}", ("to close " + t.text).c_str());
      if (static_cast<long>(n->faces.size()) >= kMaxItems) fail(t.pos, "too many mesh triangles");
      n->faces.push_back(f);
    }
    if (n->faces.empty()) fail(kw.pos, "mesh has no triangles");
    if (accept_ident("inside_vector")) parse_vec3("inside_vector");
  } else if (w == "mesh2") {
    n->kind = Node::Kind::Mesh;
    // The announced count sizes the arrays once, but no more than the file's text can hold (an
    // item takes at least 7 bytes, `<0,0,0>`), so that a false count cannot claim memory.
    auto reserve = [&](auto& v, long count) {
      v.reserve(std::min(static_cast<size_t>(count), frames_.back().file->text.size() / 7));
    };
    auto list = [&](const char* name, auto&& item, auto&& sized) {
      Token t = expect_ident(name);
      if (t.text != name) fail(t.pos, std::string("expected ") + name + ", found " + describe(t));
      expect_punct("{", ("after " + t.text).c_str());
      long count = parse_count("the item count", 0, kMaxItems);
      sized(count);
      for (long k = 0; k < count; ++k) {
        if (peek().is_punct("}"))
          fail_here(t.text + ": " + std::to_string(count) + " items announced, " + std::to_string(k) + " given");
        skip_comma();
        item();
      }
      expect_punct("}", ("to close " + t.text + " (more items than announced?)").c_str());
      return count;
    };
    auto index3 = [&](long limit, const char* what) {
      SourcePos pos = peek().pos;
      DVec3 v = parse_vec3(what);
      std::array<int, 3> r{};
      for (int k = 0; k < 3; ++k) {
        if (v[k] != std::floor(v[k]) || v[k] < 0 || v[k] >= static_cast<double>(limit))
          fail(pos, std::string(what) + " " + std::to_string(v[k]) + " is not an index in [0, " +
                        std::to_string(limit) + ")");
        r[k] = static_cast<int>(v[k]);
      }
      return r;
    };
    list("vertex_vectors", [&] { n->points.push_back(parse_vec3("a vertex")); },
         [&](long count) { reserve(n->points, count); });
    if (peek().is_ident("normal_vectors"))
      list("normal_vectors", [&] { n->normals.push_back(parse_vec3("a normal")); },
           [&](long count) { reserve(n->normals, count); });
    if (peek().is_ident("uv_vectors") || peek().is_ident("texture_list"))
      fail_here(peek().text + " is outside the ris subset");
    long nv = static_cast<long>(n->points.size());
    list("face_indices", [&] {
      MeshFace f;
      f.v = index3(nv, "vertex index");
      if (peek().is_punct(",") && peek2().kind == Token::Kind::Number)
        fail_here("per-face texture indices need texture_list, which is outside the ris subset");
      n->faces.push_back(f);
    }, [&](long count) { reserve(n->faces, count); });
    long nn = static_cast<long>(n->normals.size());
    if (peek().is_ident("normal_indices")) {
      size_t face = 0;
      long count = list("normal_indices", [&] {
        std::array<int, 3> idx = index3(nn, "normal index");
        if (face < n->faces.size()) n->faces[face].n = idx;
        ++face;
      }, [](long) {});
      if (count != static_cast<long>(n->faces.size()))
        fail(kw.pos, "mesh2: normal_indices has " + std::to_string(count) + " entries for " +
                         std::to_string(n->faces.size()) + " faces");
    } else if (nn > 0) {
      // Without normal_indices POV-Ray indexes the normals with the vertex indices.
      if (nn != nv) fail(kw.pos, "mesh2: normal_vectors without normal_indices must match vertex_vectors in count");
      for (auto& f : n->faces) f.n = f.v;
    }
    if (n->faces.empty()) fail(kw.pos, "mesh2 has no faces");
    if (accept_ident("inside_vector")) parse_vec3("inside_vector");
  } else if (w == "union" || w == "intersection" || w == "difference" || w == "merge") {
    n->kind = w == "union" ? Node::Kind::Union
              : w == "intersection" ? Node::Kind::Intersection
              : w == "difference" ? Node::Kind::Difference : Node::Kind::Merge;
    for (;;) {
      if (peek().is_punct("}")) break;
      if (at_object_start()) {
        n->children.push_back(parse_object());
        continue;
      }
      if (parse_modifier(*n)) continue;
      if (peek().kind == Token::Kind::Ident && lookup(peek().text))
        fail_here("a declared object inside a " + w + " is written object { " + peek().text + " }");
      fail_here("expected an object, a modifier or '}' in " + w + ", found " + describe(peek()));
    }
    if (n->children.empty()) fail(kw.pos, w + " has no objects");
  } else if (w == "object") {
    n->kind = Node::Kind::Reference;
    if (at_object_start()) {
      n->children.push_back(parse_object());
    } else {
      const Token id = peek();
      if (const Symbol* s = take_symbol_of(Symbol::Kind::Object)) n->children.push_back(s->node);
      else if (id.kind != Token::Kind::Ident) fail(id.pos, "expected a declared object in object { }, found " + describe(id));
      else if (!lookup(id.text)) fail(id.pos, "undeclared identifier '" + id.text + "'");
      else fail(id.pos, "'" + id.text + "' is not an object");
    }
  }
  parse_modifiers(*n);
  take();
  for (const auto& c : n->children)
    if (!c->unsupported.empty() && n->unsupported.empty()) {
      n->unsupported = c->unsupported;
      n->unsupported_pos = c->unsupported_pos;
    }
  n->shapes = shape_count(*n);
  if (n->shapes > kMaxShapes) fail(kw.pos, "this object expands to more than 2^24 primitives");
  return n;
}

}  // namespace ris::sdl
