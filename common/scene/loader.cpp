// loader: flattening the SDL tree into the scene model (POV-Ray meaning: transforms compose from
// the leaf outwards, union and object textures go to children that have none, looks_like geometry
// sits at the light's location and casts no shadow).
#include "common/scene/loader.hpp"

#include <map>
#include <optional>

#include "common/scene/camera_build.hpp"
#include "common/scene/material_build.hpp"
#include "common/scene/parser.hpp"

namespace ris {

using namespace sdl;

namespace {
using Chain = std::vector<NodePtr>;  // root first; each node's transforms act after its children's

DMat4 chain_matrix(const Chain& chain, double t) {
  DMat4 m(1.0);
  for (const auto& n : chain) m = m * compose(n->transforms, t);
  return m;
}

Vec3 f3(const DVec3& v) { return Vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)); }
DVec3 point(const DMat4& m, const DVec3& p) { return DVec3(m * glm::dvec4(p, 1.0)); }
DVec3 vector(const DMat4& m, const DVec3& v) { return DVec3(m * glm::dvec4(v, 0.0)); }
DVec3 normal(const DMat4& m, const DVec3& n) {
  glm::dmat3 it = glm::transpose(glm::inverse(glm::dmat3(m)));
  return glm::normalize(it * n);
}
Xform xform_of(const DMat4& m) { return Xform{Mat4(m), Mat4(glm::inverse(m))}; }

// A similarity (rotation, uniform scale, translation): spheres and discs stay spheres and discs.
bool similarity(const DMat4& m, double& scale) {
  DVec3 c0(m[0]), c1(m[1]), c2(m[2]);
  double l0 = glm::dot(c0, c0), l1 = glm::dot(c1, c1), l2 = glm::dot(c2, c2);
  double tol = 1e-12 * l0;  // relative: rounding of rotation matrices, independent of scene scale
  bool ok = std::abs(l0 - l1) <= tol && std::abs(l0 - l2) <= tol && std::abs(glm::dot(c0, c1)) <= tol &&
            std::abs(glm::dot(c0, c2)) <= tol && std::abs(glm::dot(c1, c2)) <= tol;
  scale = std::sqrt(l0);
  return ok;
}

class Flattener {
 public:
  Flattener(Scene& s, const ParsedScene& p) : s_(s), p_(p) {
    s_.materials.push_back(Material{});  // materials[0]: the default texture
    material_of(nullptr, nullptr);  // interned first: materials[0]
  }

  void node(const NodePtr& n, Chain chain, const Texture* inherited, const Texture* override_tex,
            const Interior* interior, bool no_shadow) {
    chain.push_back(n);
    no_shadow = no_shadow || n->no_shadow;
    const Interior* in = n->interior ? &*n->interior : interior;
    switch (n->kind) {
      case Node::Kind::Union:
        for (const auto& c : n->children)
          node(c, chain, n->texture ? &*n->texture : inherited, nullptr, in, no_shadow);
        return;
      case Node::Kind::Reference: {
        const Texture* tex = n->texture ? &*n->texture : inherited;
        const Texture* over = n->texture ? &*n->texture : override_tex;
        node(n->children.at(0), chain, tex, over, in, no_shadow);
        return;
      }
      case Node::Kind::Light: light(*n, chain, inherited, interior); return;
      case Node::Kind::RectLight:
      case Node::Kind::SphereLight:
      case Node::Kind::PointLight: ris_light(*n, chain); return;
      default: break;
    }
    Texture tex = resolve_texture(n, inherited, override_tex);
    int material = material_of(&tex, in);
    shape(*n, chain, material, no_shadow);
  }

 private:
  Texture resolve_texture(const NodePtr& n, const Texture* inherited, const Texture* override_tex) {
    Texture t = n->texture ? *n->texture : (inherited ? *inherited : Texture{});
    if (n->texture && override_tex) {  // object { Declared pigment { } }: modifies the object's texture
      if (override_tex->pigment) t.pigment = override_tex->pigment;
      if (override_tex->finish) t.finish = override_tex->finish;
    }
    return t;
  }

  int material_of(const Texture* tex, const Interior* in) {
    Material m = build_material(tex ? *tex : Texture{}, in, p_.default_finish, p_.default_pigment);
    return intern(m);
  }

  int intern(const Material& m) {
    std::vector<float> key = material_key(m);
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    int id = static_cast<int>(s_.materials.size());
    if (index_.empty()) id = 0, s_.materials[0] = m;
    else s_.materials.push_back(m);
    index_[key] = id;
    return id;
  }

  // Evaluates a leaf's placement at every probe time: static when all are exactly equal.
  template <class Local>
  bool moves(const Chain& chain, Local local, DMat4& at0) {
    at0 = chain_matrix(chain, 0.0) * local(0.0);
    bool moving = false;
    for (double t : shutter_probe_times())
      if (chain_matrix(chain, t) * local(t) != at0) moving = true;
    return moving;
  }

  template <class Local>
  int add_motion(const Chain& chain, Local local) {
    s_.motions.push_back([chain, local](float t) { return Mat4(chain_matrix(chain, t) * local(t)); });
    return static_cast<int>(s_.motions.size()) - 1;
  }

  // Shapes placed by the same chain of transforms (a moving union's children) share one motion.
  int chain_motion(const Chain& chain) {
    std::vector<const Node*> key;
    for (const auto& n : chain)
      if (!n->transforms.empty()) key.push_back(n.get());  // nodes without transforms place nothing
    auto it = chain_motions_.find(key);
    if (it != chain_motions_.end()) return it->second;
    int id = add_motion(chain, [](double) { return DMat4(1.0); });
    chain_motions_[key] = id;
    return id;
  }

  void shape(const Node& n, const Chain& chain, int material, bool no_shadow) {
    ShapeBase base;
    base.material = material;
    base.no_shadow = no_shadow;
    base.looks_like_of = looks_like_of_;
    auto identity = [](double) { return DMat4(1.0); };
    switch (n.kind) {
      case Node::Kind::Sphere: {
        ExprPtr c = n.center, r = n.radius;
        SourcePos pos = n.pos;
        auto local = [c, r, pos](double t) {
          Value cv = evaluate(*c, t), rv = evaluate(*r, t);
          if (cv.size > 3) throw SceneError(pos, "sphere centre must be a 3-vector");
          if (!rv.is_float() || !(rv[0] > 0.0)) throw SceneError(pos, "sphere radius must be a positive float");
          cv = cv.promoted(3);
          DMat4 m(rv[0]);
          m[3] = glm::dvec4(cv[0], cv[1], cv[2], 1.0);
          return m;
        };
        DMat4 m;
        SceneSphere sp;
        static_cast<ShapeBase&>(sp) = base;
        double scale;
        if (moves(chain, local, m)) {
          sp.motion = add_motion(chain, local);
        } else if (similarity(m, scale)) {
          sp.geom.center = f3(point(m, DVec3(0.0)));
          sp.geom.radius = static_cast<float>(scale);
        } else {
          sp.has_xform = true;
          sp.xform = xform_of(m);
        }
        s_.spheres.push_back(sp);
        return;
      }
      case Node::Kind::Box: {
        DMat4 m;
        SceneBox b;
        static_cast<ShapeBase&>(b) = base;
        DVec3 lo = glm::min(n.points[0], n.points[1]), hi = glm::max(n.points[0], n.points[1]);
        bool moving = moves(chain, identity, m);
        bool axis_aligned = m[0][1] == 0 && m[0][2] == 0 && m[1][0] == 0 && m[1][2] == 0 && m[2][0] == 0 && m[2][1] == 0;
        if (moving) {
          b.motion = chain_motion(chain);
        } else if (axis_aligned) {
          DVec3 a = point(m, lo), c = point(m, hi);
          lo = glm::min(a, c), hi = glm::max(a, c);
        } else {
          b.has_xform = true;
          b.xform = xform_of(m);
        }
        b.geom.lo = f3(lo);
        b.geom.hi = f3(hi);
        s_.boxes.push_back(b);
        return;
      }
      case Node::Kind::Plane: {
        DMat4 m;
        ScenePlane pl;
        static_cast<ShapeBase&>(pl) = base;
        DVec3 nrm = glm::normalize(n.points[0]);
        if (moves(chain, identity, m)) {
          pl.motion = chain_motion(chain);
          pl.geom.n = f3(nrm);
          pl.geom.distance = static_cast<float>(n.a);
        } else {
          DVec3 wn = normal(m, nrm), wp = point(m, nrm * n.a);
          pl.geom.n = f3(wn);
          pl.geom.distance = static_cast<float>(glm::dot(wn, wp));
        }
        s_.planes.push_back(pl);
        return;
      }
      case Node::Kind::Disc: {
        if (!(n.a > 0.0)) throw SceneError(n.pos, "disc radius must be positive");
        DMat4 m;
        SceneDisc d;
        static_cast<ShapeBase&>(d) = base;
        double scale;
        d.geom.center = f3(n.points[0]);
        d.geom.n = f3(glm::normalize(n.points[1]));
        d.geom.radius = static_cast<float>(n.a);
        d.geom.hole = static_cast<float>(n.b);
        if (moves(chain, identity, m)) {
          d.motion = chain_motion(chain);
        } else if (similarity(m, scale)) {
          d.geom.center = f3(point(m, n.points[0]));
          d.geom.n = f3(normal(m, n.points[1]));
          d.geom.radius = static_cast<float>(n.a * scale);
          d.geom.hole = static_cast<float>(n.b * scale);
        } else {
          d.has_xform = true;
          d.xform = xform_of(m);
        }
        s_.discs.push_back(d);
        return;
      }
      case Node::Kind::Polygon: polygon(n, chain, base); return;
      default: triangles(n, chain, base); return;
    }
  }

  void triangles(const Node& n, const Chain& chain, ShapeBase base) {
    DMat4 m;
    auto identity = [](double) { return DMat4(1.0); };
    if (moves(chain, identity, m)) {
      base.motion = chain_motion(chain);
      m = DMat4(1.0);
    }
    std::vector<MeshFace> faces = n.faces;
    if (faces.empty()) {  // triangle / smooth_triangle
      MeshFace f;
      f.v = {0, 1, 2};
      if (n.kind == Node::Kind::SmoothTriangle) f.n = {0, 1, 2};
      faces.push_back(f);
    }
    std::vector<int> textured(n.mesh_textures.size(), -1);
    for (const auto& f : faces) {
      SceneTriangle tri;
      static_cast<ShapeBase&>(tri) = base;
      if (f.texture >= 0) {
        if (textured[f.texture] < 0) textured[f.texture] = material_of(&n.mesh_textures[f.texture], nullptr);
        tri.material = textured[f.texture];
      }
      tri.geom = Triangle{f3(point(m, n.points[f.v[0]])), f3(point(m, n.points[f.v[1]])), f3(point(m, n.points[f.v[2]]))};
      if (f.n[0] >= 0) {
        tri.has_normals = true;
        for (int k = 0; k < 3; ++k) {
          DVec3 v = n.normals[f.n[k]];
          if (glm::length(v) == 0.0) throw SceneError(n.pos, n.keyword + ": a zero normal vector");
          tri.n[k] = f3(normal(m, v));
        }
      }
      s_.triangles.push_back(tri);
    }
  }

  // POV-Ray polygon (manual 3.4.5.2.8): a loop closes when its first point comes back; the next
  // point starts a new loop; an unclosed last loop is closed (with a warning, as POV-Ray).
  void polygon(const Node& n, const Chain& chain, ShapeBase base) {
    DMat4 m;
    auto identity = [](double) { return DMat4(1.0); };
    if (moves(chain, identity, m)) {
      base.motion = chain_motion(chain);
      m = DMat4(1.0);
    }
    ScenePolygon poly;
    static_cast<ShapeBase&>(poly) = base;
    const auto& pts = n.points;
    std::vector<Vec3> placed;
    for (const auto& q : pts) placed.push_back(f3(point(m, q)));
    for (size_t i = 0; i < pts.size();) {
      std::vector<Vec3> loop{placed[i]};
      size_t j = i + 1;
      bool closed = false;
      for (; j < pts.size(); ++j) {
        if (pts[j] == pts[i]) {
          closed = true;
          ++j;
          break;
        }
        loop.push_back(placed[j]);
      }
      if (!closed) warn(n, "polygon is not closed (repeat the first point): closed automatically, as POV-Ray");
      poly.loops.push_back(std::move(loop));
      i = j;
    }
    // The geometry (even-odd fill, Newell normal, coplanarity) is common/shapes/polygon's.
    std::string why;
    std::optional<Polygon> geom = Polygon::from_points(placed, &why);
    if (!geom) throw SceneError(n.pos, "polygon: " + why);
    poly.geom = *geom;
    s_.polygons.push_back(std::move(poly));
  }

  DMat4 static_matrix(const Node& n, const Chain& chain, const char* what) {
    DMat4 m;
    if (moves(chain, [](double) { return DMat4(1.0); }, m))
      throw SceneError(n.pos, std::string(what) + " moves over the shutter: moving lights are not supported");
    return m;
  }

  void light(const Node& n, const Chain& chain, const Texture* inherited, const Interior* interior) {
    DMat4 m = static_matrix(n, chain, "light_source");
    const LightSpec& l = *n.light;
    PovLight out;
    out.kind = l.kind == LightSpec::Kind::Spot ? PovLight::Kind::Spot
               : l.kind == LightSpec::Kind::Parallel ? PovLight::Kind::Parallel : PovLight::Kind::Point;
    out.position = f3(point(m, l.location));
    out.color = Rgb(static_cast<float>(l.color[0]), static_cast<float>(l.color[1]), static_cast<float>(l.color[2]));
    out.point_at = f3(point(m, l.point_at));
    out.radius_deg = static_cast<float>(l.radius);
    out.falloff_deg = static_cast<float>(l.falloff);
    out.tightness = static_cast<float>(l.tightness);
    out.fade_distance = static_cast<float>(l.fade_distance);
    out.fade_power = static_cast<float>(l.fade_power);
    out.shadowless = l.shadowless;
    out.area = l.area;
    out.axis1 = f3(vector(m, l.axis1));
    out.axis2 = f3(vector(m, l.axis2));
    out.size1 = l.size1;
    out.size2 = l.size2;
    out.jitter = l.jitter;
    out.circular = l.circular;
    out.orient = l.orient;
    out.area_illumination = l.area_illumination;
    out.adaptive = l.adaptive;
    if ((out.kind != PovLight::Kind::Point) && out.point_at == out.position)
      throw SceneError(n.pos, "point_at is the light's location");
    s_.pov_lights.push_back(out);
    if (n.looks_like) {
      // parse.cpp: looks_like is translated to the light's location and gets no_shadow.
      auto at = std::make_shared<Node>();
      at->kind = Node::Kind::Reference;
      TransformOp op;
      op.kind = TransformOp::Kind::Translate;
      Value v;
      v.size = 3;
      for (int k = 0; k < 3; ++k) v.v[k] = l.location[k];
      op.args.push_back(make_constant(v, n.pos));
      op.pos = n.pos;
      at->transforms.push_back(op);
      at->children.push_back(n.looks_like);
      looks_like_of_ = static_cast<int>(s_.pov_lights.size()) - 1;
      node(at, chain, inherited, nullptr, interior, true);
      looks_like_of_ = -1;
    }
  }

  void ris_light(const Node& n, const Chain& chain) {
    DMat4 m = static_matrix(n, chain, n.keyword.c_str());
    Rgb c(static_cast<float>(n.color[0]), static_cast<float>(n.color[1]), static_cast<float>(n.color[2]));
    if (n.kind == Node::Kind::PointLight) {
      s_.point_lights.push_back(ScenePointLight{f3(point(m, n.points[0])), c});
      return;
    }
    Material mat;  // emitters reflect nothing (DESIGN.md, ris.inc)
    mat.emission = c;
    mat.one_sided = n.kind == Node::Kind::RectLight;
    SceneAreaLight a;
    a.le = c;
    a.center = f3(point(m, n.points[0]));
    int light_index = static_cast<int>(s_.area_lights.size());
    ShapeBase base;
    base.material = intern(mat);
    base.light = light_index;
    if (n.kind == Node::Kind::RectLight) {
      a.kind = SceneAreaLight::Kind::Rect;
      DVec3 c0 = point(m, n.points[0]), e1 = vector(m, n.points[1]), e2 = vector(m, n.points[2]);
      if (glm::length(glm::cross(e1, e2)) == 0.0) throw SceneError(n.pos, "RectLight is degenerate after its transforms");
      a.edge1 = f3(e1);
      a.edge2 = f3(e2);
      a.first = static_cast<int>(s_.triangles.size());
      DVec3 q[4] = {c0 - 0.5 * e1 - 0.5 * e2, c0 + 0.5 * e1 - 0.5 * e2, c0 + 0.5 * e1 + 0.5 * e2, c0 - 0.5 * e1 + 0.5 * e2};
      // Both triangles wind so that cross(p1 - p0, p2 - p0) points along cross(edge1, edge2).
      for (auto [i, j, k] : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
        SceneTriangle t;
        static_cast<ShapeBase&>(t) = base;
        t.geom = Triangle{f3(q[i]), f3(q[j]), f3(q[k])};
        s_.triangles.push_back(t);
      }
    } else {
      a.kind = SceneAreaLight::Kind::Sphere;
      double scale;
      if (!similarity(m, scale)) throw SceneError(n.pos, "SphereLight under a non-uniform scale is not a sphere");
      a.radius = static_cast<float>(n.a * scale);
      a.first = static_cast<int>(s_.spheres.size());
      SceneSphere sp;
      static_cast<ShapeBase&>(sp) = base;
      sp.geom = Sphere{a.center, a.radius};
      s_.spheres.push_back(sp);
    }
    s_.area_lights.push_back(a);
  }

  void warn(const Node& n, const std::string& m) {
    std::string where = n.pos.file ? n.pos.file->path : std::string("<scene>");
    s_.warnings.push_back(where + ":" + std::to_string(n.pos.line) + ":" + std::to_string(n.pos.col) + ": warning: " + m);
  }

  Scene& s_;
  const ParsedScene& p_;
  std::map<std::vector<float>, int> index_;
  std::map<std::vector<const Node*>, int> chain_motions_;
  int looks_like_of_ = -1;  // the light whose looks_like is being flattened
};

template <class Shapes>
void collect_emitters(const Scene& s, const Shapes& shapes, ShapeRef::Kind kind, std::vector<ShapeRef>& out) {
  for (size_t i = 0; i < shapes.size(); ++i)
    if (s.materials[shapes[i].material].is_emitter()) out.push_back(ShapeRef{kind, static_cast<int>(i)});
}

bool same_camera(const CameraDesc& a, const CameraDesc& b) {
  return a.location == b.location && a.direction == b.direction && a.right == b.right && a.up == b.up &&
         a.aperture == b.aperture && a.focal_distance == b.focal_distance && a.projection == b.projection;
}

Scene build(const ParsedScene& p, const LoadOptions& o) {
  Scene s;
  s.image_width = o.image_width;
  s.image_height = o.image_height;
  s.max_trace_level = p.max_trace_level;
  s.adc_bailout = static_cast<float>(p.adc_bailout);
  s.warnings = p.warnings;
  s.object_counts = p.counts;
  Flattener f(s, p);
  for (const auto& n : p.objects) f.node(n, {}, nullptr, nullptr, nullptr, false);
  if (p.camera) {
    CameraSpec spec = *p.camera;
    s.camera = build_camera(spec, 0.0);
    bool moving = false;
    for (double t : shutter_probe_times())
      if (!same_camera(build_camera(spec, t), s.camera)) moving = true;
    if (moving) s.camera_at = [spec](float t) { return build_camera(spec, t); };
  } else {
    s.warnings.push_back("warning: the scene has no camera: POV-Ray's default camera is used");
  }
  collect_emitters(s, s.spheres, ShapeRef::Kind::Sphere, s.emitters);
  collect_emitters(s, s.triangles, ShapeRef::Kind::Triangle, s.emitters);
  collect_emitters(s, s.boxes, ShapeRef::Kind::Box, s.emitters);
  collect_emitters(s, s.discs, ShapeRef::Kind::Disc, s.emitters);
  collect_emitters(s, s.polygons, ShapeRef::Kind::Polygon, s.emitters);
  collect_emitters(s, s.planes, ShapeRef::Kind::Plane, s.emitters);
  s.effects = analyse_effects(s);
  return s;
}

ParseOptions parse_options(const LoadOptions& o) {
  ParseOptions p;
  p.image_width = o.image_width;
  p.image_height = o.image_height;
  p.include_dirs = o.include_dirs;
  return p;
}
}  // namespace

Scene load_scene(const std::string& path, const LoadOptions& options) {
  return build(parse_file(path, parse_options(options)), options);
}

Scene load_scene_from_string(const std::string& text, const std::string& name, const LoadOptions& options) {
  return build(parse_text(text, name, parse_options(options)), options);
}

}  // namespace ris
