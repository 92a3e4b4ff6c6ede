// world: compiling the scene's shapes into the Bvh's geometry, and the hit record shading needs.
#include "common/world.hpp"

#include <chrono>
#include <stdexcept>

namespace ris {
namespace {

constexpr int kKinds = 6;  // the kinds of ShapeRef::Kind

int kind_index(ShapeRef::Kind k) { return static_cast<int>(k); }

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A usable direction: finite and not zero.
bool good_direction(const Vec3& v) { return finite(v) && glm::dot(v, v) > 0.0f; }

// The geometry of the Bvh and the scene shape behind every primitive id, in the Bvh's id order
// (triangles, then shapes, then planes).
struct Compiled {
  SceneGeometry geometry;
  std::vector<ShapeRef> tri_refs, shape_refs, plane_refs;

  void add_triangle(const Triangle& t, ShapeRef ref) {
    geometry.triangles.push_back(t);
    tri_refs.push_back(ref);
  }
  void add_shape(ShapePrimitive p, ShapeRef ref) {
    geometry.shapes.push_back(std::move(p));
    shape_refs.push_back(ref);
  }
  void add_plane(const Plane& p, ShapeRef ref) {
    geometry.planes.push_back(p);
    plane_refs.push_back(ref);
  }
  std::vector<ShapeRef> refs() const {
    std::vector<ShapeRef> all = tri_refs;
    all.insert(all.end(), shape_refs.begin(), shape_refs.end());
    all.insert(all.end(), plane_refs.begin(), plane_refs.end());
    return all;
  }
};

// Counts of degenerate input, reported once per kind.
struct Degenerate {
  int triangles = 0, spheres = 0, discs = 0, boxes = 0, planes = 0, normals = 0;
};

}  // namespace

World::World(const Scene& scene, int threads) : scene_(&scene) {
  const auto start = std::chrono::steady_clock::now();
  const int materials = static_cast<int>(scene.materials.size());
  const int motions = static_cast<int>(scene.motions.size());
  const int lights = static_cast<int>(scene.area_lights.size());
  auto check = [&](const ShapeBase& b, const char* what, size_t i) {
    auto fail = [&](const char* field, int value) {
      throw std::invalid_argument("world: " + std::string(what) + " " + std::to_string(i) + ": " +
                                  field + " " + std::to_string(value) + " out of range");
    };
    if (b.material < 0 || b.material >= materials) fail("material", b.material);
    if (b.motion < -1 || b.motion >= motions) fail("motion", b.motion);
    if (b.light < -1 || b.light >= lights) fail("light", b.light);
  };

  Compiled all, casting;  // casting: only shapes that cast shadows (used when some do not)
  bool any_no_shadow = false;
  Degenerate bad;
  // A shape goes into the lists as a ShapePrimitive placed by its motion, its transform, or
  // nothing.
  auto primitive = [&](const Shape& s, const ShapeBase& b) {
    ShapePrimitive p;
    p.shape = s;
    if (b.motion >= 0)
      p.motion = scene.motions[b.motion];
    else if (b.has_xform)
      p.to_world = b.xform.to_world;
    return p;
  };
  auto add = [&](const ShapeBase& b, auto&& into) {
    into(all);
    if (b.no_shadow)
      any_no_shadow = true;
    else
      into(casting);
  };

  use_normals_.assign(scene.triangles.size(), 0);
  for (size_t i = 0; i < scene.triangles.size(); ++i) {
    const SceneTriangle& t = scene.triangles[i];
    check(t, "triangle", i);
    ShapeRef ref{ShapeRef::Kind::Triangle, static_cast<int>(i)};
    const Triangle& g = t.geom;
    if (!finite(g.p0) || !finite(g.p1) || !finite(g.p2) || g.normal() == Vec3(0.0f)) {
      ++bad.triangles;
      continue;
    }
    if (t.has_normals) {
      bool good = good_direction(t.n[0]) && good_direction(t.n[1]) && good_direction(t.n[2]);
      use_normals_[i] = good;
      if (!good) ++bad.normals;
    }
    if (t.motion < 0 && !t.has_xform)
      add(t, [&](Compiled& c) { c.add_triangle(g, ref); });
    else
      add(t, [&](Compiled& c) { c.add_shape(primitive(g, t), ref); });
  }
  // The analytic shapes: each list, its kind, and what makes one degenerate (left out, counted).
  auto add_analytic = [&](const auto& list, ShapeRef::Kind kind, const char* what,
                          auto&& degenerate, int* count) {
    for (size_t i = 0; i < list.size(); ++i) {
      const auto& shape = list[i];
      check(shape, what, i);
      if (degenerate(shape.geom)) {
        ++*count;
        continue;
      }
      ShapeRef ref{kind, static_cast<int>(i)};
      add(shape, [&](Compiled& c) { c.add_shape(primitive(shape.geom, shape), ref); });
    }
  };
  add_analytic(
      scene.spheres, ShapeRef::Kind::Sphere, "sphere",
      [](const Sphere& g) {
        return !(g.radius > 0.0f) || !std::isfinite(g.radius) || !finite(g.center);
      },
      &bad.spheres);
  add_analytic(
      scene.boxes, ShapeRef::Kind::Box, "box",
      [](const Box& g) { return !finite(g.lo) || !finite(g.hi) || !(g.area() > 0.0f); },
      &bad.boxes);
  add_analytic(
      scene.discs, ShapeRef::Kind::Disc, "disc",
      [](const Disc& g) {
        return !(g.area() > 0.0f) || !std::isfinite(g.radius) || !good_direction(g.n);
      },
      &bad.discs);
  int no_polygon = 0;  // Polygon::from_points already refuses degenerate outlines
  add_analytic(
      scene.polygons, ShapeRef::Kind::Polygon, "polygon", [](const Polygon&) { return false; },
      &no_polygon);
  std::vector<std::pair<int, ScenePlane>> moving;
  for (size_t i = 0; i < scene.planes.size(); ++i) {
    const ScenePlane& p = scene.planes[i];
    check(p, "plane", i);
    ShapeRef ref{ShapeRef::Kind::Plane, static_cast<int>(i)};
    if (!good_direction(p.geom.n) || !std::isfinite(p.geom.distance)) {
      ++bad.planes;
      continue;
    }
    if (p.motion >= 0 || p.has_xform) {
      moving.emplace_back(static_cast<int>(i), p);
      if (p.no_shadow) any_no_shadow = true;
      continue;
    }
    add(p, [&](Compiled& c) { c.add_plane(p.geom, ref); });
  }

  bvh_ = Bvh(all.geometry, threads);
  refs_ = all.refs();
  separate_shadow_ = any_no_shadow;
  if (separate_shadow_) shadow_bvh_ = Bvh(casting.geometry, threads);
  for (const auto& [index, p] : moving) {
    // A plane with a static has_xform (only from scenes built in code) is a motion constant in
    // time.
    moving_planes_.push_back({p.geom, p.motion, static_cast<uint32_t>(refs_.size()), !p.no_shadow});
    refs_.push_back({ShapeRef::Kind::Plane, index});
  }

  for (auto& v : emitter_index_) v.clear();
  emitter_index_[kind_index(ShapeRef::Kind::Sphere)].assign(scene.spheres.size(), -1);
  emitter_index_[kind_index(ShapeRef::Kind::Triangle)].assign(scene.triangles.size(), -1);
  emitter_index_[kind_index(ShapeRef::Kind::Box)].assign(scene.boxes.size(), -1);
  emitter_index_[kind_index(ShapeRef::Kind::Disc)].assign(scene.discs.size(), -1);
  emitter_index_[kind_index(ShapeRef::Kind::Polygon)].assign(scene.polygons.size(), -1);
  emitter_index_[kind_index(ShapeRef::Kind::Plane)].assign(scene.planes.size(), -1);
  for (size_t e = 0; e < scene.emitters.size(); ++e) {
    ShapeRef r = scene.emitters[e];
    int k = kind_index(r.kind);
    if (k < 0 || k >= kKinds || r.index < 0 ||
        r.index >= static_cast<int>(emitter_index_[k].size()))
      throw std::invalid_argument("world: emitter " + std::to_string(e) + " names no shape");
    emitter_index_[k][r.index] = static_cast<int>(e);
  }

  auto warn = [&](int n, const std::string& what) {
    if (n > 0) warnings_.push_back("world: warning: " + std::to_string(n) + " " + what);
  };
  warn(bad.triangles, "zero-area or non-finite triangle(s) left out");
  warn(bad.spheres, "sphere(s) of zero or non-finite radius left out");
  warn(bad.boxes, "box(es) of zero area or non-finite corners left out");
  warn(bad.discs, "disc(s) of zero area or a bad normal left out");
  warn(bad.planes, "plane(s) with a zero or non-finite normal left out");
  warn(bad.normals,
       "triangle(s) with a zero or non-finite mesh normal: shaded with the geometric normal");
  build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

const ShapeBase& shape_base(const Scene& s, ShapeRef ref) {
  switch (ref.kind) {
    case ShapeRef::Kind::Sphere:
      return s.spheres[ref.index];
    case ShapeRef::Kind::Triangle:
      return s.triangles[ref.index];
    case ShapeRef::Kind::Box:
      return s.boxes[ref.index];
    case ShapeRef::Kind::Disc:
      return s.discs[ref.index];
    case ShapeRef::Kind::Polygon:
      return s.polygons[ref.index];
    case ShapeRef::Kind::Plane:
      break;
  }
  return s.planes[ref.index];
}

// A plane of a moving chain at the ray's time: n' = M^-T n through the point M (d n).
bool World::intersect_moving_planes(const Ray& ray, bool shadow_only, Hit* hit) const {
  bool found = false;
  float tmax = ray.tmax;
  for (const MovingPlane& mp : moving_planes_) {
    if (shadow_only && !mp.casts_shadow) continue;
    const ScenePlane& sp = scene_->planes[refs_[mp.prim].index];
    glm::dmat4 m(mp.motion >= 0 ? scene_->motions[mp.motion](ray.time) : sp.xform.to_world);
    glm::dvec3 n = glm::transpose(glm::inverse(glm::dmat3(m))) * glm::dvec3(mp.local.n);
    glm::dvec3 p(m * glm::dvec4(glm::dvec3(mp.local.point()), 1.0));
    if (!(glm::dot(n, n) > 0.0)) continue;
    n = glm::normalize(n);
    Plane world{Vec3(n), static_cast<float>(glm::dot(n, p))};
    Hit h;
    if (world.intersect(ray, tmax, h)) {
      h.prim = mp.prim;
      *hit = h;
      tmax = h.t;
      found = true;
      if (shadow_only) return true;
    }
  }
  return found;
}

// Interpolated mesh normal (Phong shading): n = b0 n0 + b1 n1 + b2 n2 in object space, to world by
// the inverse transpose when the triangle is placed by a transform or a motion; else ng.
Vec3 World::shading_normal(const SurfaceHit& sh) const {
  const Vec3& ng = sh.hit.ng;
  if (sh.shape.kind != ShapeRef::Kind::Triangle || !use_normals_[sh.shape.index]) return ng;
  const SceneTriangle& t = scene_->triangles[sh.shape.index];
  const float b1 = sh.hit.uv.x, b2 = sh.hit.uv.y, b0 = 1.0f - b1 - b2;
  Vec3 n = b0 * t.n[0] + b1 * t.n[1] + b2 * t.n[2];
  if (t.motion >= 0)
    n = glm::transpose(glm::inverse(glm::mat3(scene_->motions[t.motion](sh.hit.time)))) * n;
  else if (t.has_xform)
    n = glm::transpose(glm::mat3(t.xform.to_object)) * n;
  if (!good_direction(n)) return ng;
  n = glm::normalize(n);
  if (!finite(n)) return ng;
  return glm::dot(n, ng) < 0.0f ? -n : n;
}

bool World::intersect(const Ray& ray, SurfaceHit* out) const {
  Hit h;
  bool found = bvh_.intersect(ray, h);
  if (!moving_planes_.empty()) {
    Ray r = ray;
    if (found) r.tmax = h.t;
    Hit hp;
    if (intersect_moving_planes(r, false, &hp)) {
      h = hp;
      found = true;
    }
  }
  if (!found) return false;
  SurfaceHit& sh = *out;
  sh.hit = h;
  sh.shape = refs_[h.prim];
  const ShapeBase& base = shape_base(*scene_, sh.shape);
  sh.material = &scene_->materials[base.material];
  sh.area_light = base.light;
  sh.emitter = emitter_index_[kind_index(sh.shape.kind)][sh.shape.index];
  sh.no_shadow = base.no_shadow;
  sh.front_face = glm::dot(ray.dir, h.ng) < 0.0f;
  sh.ns = shading_normal(sh);
  return true;
}

bool World::occluded(const Ray& ray) const {
  if ((separate_shadow_ ? shadow_bvh_ : bvh_).occluded(ray)) return true;
  if (moving_planes_.empty()) return false;
  Hit h;
  return intersect_moving_planes(ray, true, &h);
}

}  // namespace ris
