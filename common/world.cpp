// world: compiling the scene's shapes into the Bvh's geometry, and the hit record shading needs.
#include "common/world.hpp"

#include <algorithm>
#include <chrono>
#include <optional>
#include <stdexcept>

#include "common/shapes/tessellate.hpp"

namespace ris {
namespace {

constexpr int kKinds = 11;  // the kinds of ShapeRef::Kind

int kind_index(ShapeRef::Kind k) { return static_cast<int>(k); }

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A usable direction: finite and not zero.
bool good_direction(const Vec3& v) { return finite(v) && glm::dot(v, v) > 0.0f; }

// The geometry of the Bvh and what stands behind every primitive id, in the Bvh's id order
// (triangles, then shapes, then planes): the scene shape, and for a triangle of a transformed box
// its place among that box's triangles (World::PrimInfo::box_triangle).
struct Compiled {
  struct Origin {
    ShapeRef ref;
    int box_triangle = -1;
  };
  SceneGeometry geometry;
  std::vector<Origin> tri_origins, shape_origins, plane_origins;

  void add_triangle(const Triangle& t, ShapeRef ref, int box_triangle = -1) {
    geometry.triangles.push_back(t);
    tri_origins.push_back({ref, box_triangle});
  }
  void add_shape(ShapePrimitive p, ShapeRef ref) {
    geometry.shapes.push_back(std::move(p));
    shape_origins.push_back({ref});
  }
  void add_plane(const Plane& p, ShapeRef ref) {
    geometry.planes.push_back(p);
    plane_origins.push_back({ref});
  }
  size_t origin_count() const {
    return tri_origins.size() + shape_origins.size() + plane_origins.size();
  }
  // f(origin) over all of them in id order (not concatenated: the triangles' list is as long as a
  // mesh, and a copy of it would add to the World's peak memory).
  template <typename F>
  void for_each_origin(F&& f) const {
    for (const std::vector<Origin>* list : {&tri_origins, &shape_origins, &plane_origins})
      for (const Origin& o : *list) f(o);
  }
};

// A static placement that keeps orientation (the mesh-normal and polygon-normal conventions of
// the analytic path hold for the world-space triangles only then).
bool keeps_orientation(const glm::dmat4& m) { return glm::determinant(glm::dmat3(m)) > 0.0; }

glm::dmat4 placement(const ShapeBase& b) {
  return b.has_xform ? glm::dmat4(b.placement().to_world) : glm::dmat4(1.0);
}

bool all_proper(const std::array<Triangle, 12>& tris) {
  for (const Triangle& t : tris)
    if (t.normal() == Vec3(0.0f)) return false;
  return true;
}

// The world-space fan of a static polygon with a single convex outline; nullopt keeps it analytic.
std::optional<std::vector<Triangle>> polygon_fan(const ScenePolygon& p) {
  if (p.geom.outlines().size() != 1) return std::nullopt;
  if (!p.has_xform) return convex_fan(p.geom.outlines()[0], p.geom.normal());
  const glm::dmat4 m(p.placement().to_world);
  if (!keeps_orientation(m)) return std::nullopt;
  std::vector<Vec3> outline;
  for (const Vec3& q : p.geom.outlines()[0]) outline.push_back(Vec3(m * glm::dvec4(DVec3(q), 1.0)));
  const DVec3 n = glm::transpose(glm::inverse(glm::dmat3(m))) * DVec3(p.geom.normal());
  return convex_fan(outline, Vec3(glm::normalize(n)));
}

// Counts of degenerate input, reported once per kind.
struct Degenerate {
  int triangles = 0, spheres = 0, discs = 0, boxes = 0, cones = 0, tori = 0, quartics = 0, prisms = 0, lathes = 0, planes = 0, normals = 0;
};

}  // namespace

World::World(const Scene& scene, int threads) : scene_(&scene) {
  const auto start = std::chrono::steady_clock::now();
  const int materials = static_cast<int>(scene.materials.size());
  const int motions = static_cast<int>(scene.motions.size());
  const int lights = static_cast<int>(scene.area_lights.size());
  const int textures = static_cast<int>(scene.textures.size());
  for (size_t i = 0; i < scene.materials.size(); ++i)
    if (scene.materials[i].texture < -1 || scene.materials[i].texture >= textures)
      throw std::invalid_argument("world: material " + std::to_string(i) + ": texture " +
                                  std::to_string(scene.materials[i].texture) + " out of range");
  auto check = [&](const ShapeBase& b, const char* what, size_t i) {
    auto fail = [&](const char* field, int value) {
      throw std::invalid_argument("world: " + std::string(what) + " " + std::to_string(i) + ": " +
                                  field + " " + std::to_string(value) + " out of range");
    };
    if (b.material < 0 || b.material >= materials) fail("material", b.material);
    if (b.motion < -1 || b.motion >= motions) fail("motion", b.motion);
    if (b.light < -1 || b.light >= lights) fail("light", b.light);
  };

  // casting: only the shapes that cast shadows, filled only when some do not (a second copy of the
  // geometry otherwise unused).
  Compiled all, casting;
  bool any_no_shadow = false;
  auto note = [&](const auto& list) {
    for (const auto& shape : list) any_no_shadow = any_no_shadow || shape.no_shadow;
  };
  note(scene.spheres), note(scene.triangles), note(scene.boxes), note(scene.discs);
  note(scene.polygons), note(scene.cones), note(scene.tori), note(scene.quartics), note(scene.prisms), note(scene.lathes);
  note(scene.planes);
  Degenerate bad;
  // A shape goes into the lists as a ShapePrimitive placed by its motion, its transform, or
  // nothing.
  auto primitive = [&](const Shape& s, const ShapeBase& b) {
    ShapePrimitive p;
    p.shape = s;
    if (b.motion >= 0)
      p.motion = scene.motions[b.motion];
    else if (b.has_xform)
      p.to_world = b.placement().to_world;
    p.clip = b.clip;
    return p;
  };
  auto add = [&](const ShapeBase& b, auto&& into) {
    into(all);
    if (any_no_shadow && !b.no_shadow) into(casting);
  };

  // Sized once: growing by doubling holds the old and the new copy of a large mesh at once.
  all.geometry.triangles.reserve(scene.triangles.size());
  all.tri_origins.reserve(scene.triangles.size());
  std::vector<uint8_t> smooth(scene.triangles.size(), 0);  // per scene triangle: good normals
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
      smooth[i] = good;
      if (!good) ++bad.normals;
    }
    // A static transform is applied once, in double; a mirror stays analytic, whose normal is
    // the transformed one, not the winding's.
    std::optional<Triangle> world;
    if (t.motion < 0 && !t.has_xform) world = g;
    if (t.motion < 0 && t.has_xform && keeps_orientation(placement(t))) {
      const glm::dmat4 m = placement(t);
      auto place = [&](const Vec3& q) { return Vec3(m * glm::dvec4(DVec3(q), 1.0)); };
      world = Triangle{place(g.p0), place(g.p1), place(g.p2)};
      if (world->normal() == Vec3(0.0f)) world.reset();
    }
    if (world && !t.clip)
      add(t, [&](Compiled& c) { c.add_triangle(*world, ref); });
    else
      add(t, [&](Compiled& c) { c.add_shape(primitive(g, t), ref); });
  }
  // The analytic shapes: each list, its kind, what makes one degenerate (left out, counted), and
  // the compilation into world-space triangles, where it applies (true when done).
  auto add_analytic = [&](const auto& list, ShapeRef::Kind kind, const char* what,
                          auto&& degenerate, int* count, auto&& as_triangles) {
    for (size_t i = 0; i < list.size(); ++i) {
      const auto& shape = list[i];
      check(shape, what, i);
      if (degenerate(shape.geom)) {
        ++*count;
        continue;
      }
      ShapeRef ref{kind, static_cast<int>(i)};
      if (!as_triangles(shape, ref))
        add(shape, [&](Compiled& c) { c.add_shape(primitive(shape.geom, shape), ref); });
    }
  };
  auto stays_analytic = [](const auto&, ShapeRef) { return false; };
  add_analytic(
      scene.spheres, ShapeRef::Kind::Sphere, "sphere",
      [](const Sphere& g) {
        return !(g.radius > 0.0f) || !std::isfinite(g.radius) || !finite(g.center);
      },
      &bad.spheres, stays_analytic);
  // A static box with volume: 12 triangles. One under a transform remembers its placement for
  // the inset of its hit points from the edges (inset_placed_box).
  auto box_as_triangles = [&](const SceneBox& b, ShapeRef ref) {
    const Vec3 e = b.geom.hi - b.geom.lo;
    if (b.motion >= 0 || b.clip || !(e.x > 0.0f && e.y > 0.0f && e.z > 0.0f)) return false;
    const glm::dmat4 m = placement(b);
    const std::array<Triangle, 12> tris = box_triangles(b.geom, m);
    if (!all_proper(tris)) return false;
    int slot = -1;
    if (b.has_xform) {
      float extent = 0.0f;
      for (const Triangle& t : tris)
        for (const Vec3& v : {t.p0, t.p1, t.p2})
          extent =
              std::max(extent, std::max(std::abs(v.x), std::max(std::abs(v.y), std::abs(v.z))));
      slot = static_cast<int>(placed_boxes_.size());
      placed_boxes_.push_back({b.geom, m, glm::inverse(m), next_float_up(extent) - extent});
    }
    for (int k = 0; k < 12; ++k)
      add(b, [&](Compiled& c) { c.add_triangle(tris[k], ref, slot < 0 ? -1 : 12 * slot + k); });
    return true;
  };
  add_analytic(
      scene.boxes, ShapeRef::Kind::Box, "box",
      [](const Box& g) { return !finite(g.lo) || !finite(g.hi) || !(g.area() > 0.0f); }, &bad.boxes,
      box_as_triangles);
  add_analytic(
      scene.discs, ShapeRef::Kind::Disc, "disc",
      [](const Disc& g) {
        return !(g.area() > 0.0f) || !std::isfinite(g.radius) || !good_direction(g.n);
      },
      &bad.discs, stays_analytic);
  int no_polygon = 0;  // Polygon::from_points already refuses degenerate outlines
  auto polygon_as_triangles = [&](const ScenePolygon& p, ShapeRef ref) {
    if (p.motion >= 0 || p.clip) return false;
    const std::optional<std::vector<Triangle>> fan = polygon_fan(p);
    if (!fan) return false;
    for (const Triangle& t : *fan) add(p, [&](Compiled& c) { c.add_triangle(t, ref); });
    return true;
  };
  add_analytic(
      scene.polygons, ShapeRef::Kind::Polygon, "polygon", [](const Polygon&) { return false; },
      &no_polygon, polygon_as_triangles);
  add_analytic(
      scene.cones, ShapeRef::Kind::Cone, "cone",
      [](const Cone& g) {
        return !finite(g.base) || !finite(g.cap) || g.base == g.cap || !std::isfinite(g.base_radius) ||
               !std::isfinite(g.cap_radius) || !(std::max(g.base_radius, g.cap_radius) > 0.0f);
      },
      &bad.cones, stays_analytic);
  add_analytic(
      scene.tori, ShapeRef::Kind::Torus, "torus",
      [](const Torus& g) {
        return !std::isfinite(g.major) || !std::isfinite(g.minor) || !(g.minor > 0.0f) || !(g.major >= 0.0f);
      },
      &bad.tori, stays_analytic);
  add_analytic(
      scene.quartics, ShapeRef::Kind::Quartic, "quartic",
      [](const Quartic& g) {
        return !g.c || !std::all_of(g.c->begin(), g.c->end(), [](double a) { return std::isfinite(a); });
      },
      &bad.quartics, stays_analytic);
  add_analytic(
      scene.prisms, ShapeRef::Kind::Prism, "prism",
      [](const Prism& g) { return !g.curve || g.curve->segments.empty() || !(g.height1 < g.height2); },
      &bad.prisms, stays_analytic);
  add_analytic(
      scene.lathes, ShapeRef::Kind::Lathe, "lathe",
      [](const Lathe& g) { return !g.curve || g.curve->segments.empty() || !(g.curve->max_radius > 0.0); },
      &bad.lathes, stays_analytic);
  std::vector<std::pair<int, ScenePlane>> moving;
  for (size_t i = 0; i < scene.planes.size(); ++i) {
    const ScenePlane& p = scene.planes[i];
    check(p, "plane", i);
    ShapeRef ref{ShapeRef::Kind::Plane, static_cast<int>(i)};
    if (!good_direction(p.geom.n) || !std::isfinite(p.geom.distance)) {
      ++bad.planes;
      continue;
    }
    if (p.clip) {  // a CSG operand: a primitive cut to its region's bounds
      add(p, [&](Compiled& c) { c.add_shape(primitive(p.geom, p), ref); });
      continue;
    }
    if (p.motion >= 0 || p.has_xform) {
      moving.emplace_back(static_cast<int>(i), p);
      continue;
    }
    add(p, [&](Compiled& c) { c.add_plane(p.geom, ref); });
  }

  bvh_ = Bvh(std::move(all.geometry), threads);  // it releases the triangles once in its leaves
  all.geometry = SceneGeometry{};
  separate_shadow_ = any_no_shadow;
  if (separate_shadow_) shadow_bvh_ = Bvh(std::move(casting.geometry), threads);
  casting = Compiled{};
  for (const auto& [index, p] : moving) {
    // A plane with a static has_xform (only from scenes built in code) is a motion constant in
    // time.
    moving_planes_.push_back(
        {p.geom, p.motion, static_cast<uint32_t>(all.origin_count()), !p.no_shadow});
    all.plane_origins.push_back({{ShapeRef::Kind::Plane, index}});  // ids after the static planes
  }

  std::array<std::vector<int>, kKinds> emitter_index;  // per ShapeRef::Kind, per shape
  emitter_index[kind_index(ShapeRef::Kind::Sphere)].assign(scene.spheres.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Triangle)].assign(scene.triangles.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Box)].assign(scene.boxes.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Disc)].assign(scene.discs.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Polygon)].assign(scene.polygons.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Cone)].assign(scene.cones.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Plane)].assign(scene.planes.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Torus)].assign(scene.tori.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Quartic)].assign(scene.quartics.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Prism)].assign(scene.prisms.size(), -1);
  emitter_index[kind_index(ShapeRef::Kind::Lathe)].assign(scene.lathes.size(), -1);
  for (size_t e = 0; e < scene.emitters.size(); ++e) {
    ShapeRef r = scene.emitters[e];
    int k = kind_index(r.kind);
    if (k < 0 || k >= kKinds || r.index < 0 || r.index >= static_cast<int>(emitter_index[k].size()))
      throw std::invalid_argument("world: emitter " + std::to_string(e) + " names no shape");
    emitter_index[k][r.index] = static_cast<int>(e);
  }
  // Everything a hit needs of its primitive, gathered once (World::intersect reads one record).
  prims_.reserve(all.origin_count());
  all.for_each_origin([&](const Compiled::Origin& o) {
    const ShapeBase& b = shape_base(scene, o.ref);
    PrimInfo info;
    info.shape = o.ref;
    info.material = &scene.materials[b.material];
    info.area_light = b.light;
    info.emitter = emitter_index[kind_index(o.ref.kind)][o.ref.index];
    info.box_triangle = o.box_triangle;
    info.no_shadow = b.no_shadow;
    info.smooth = o.ref.kind == ShapeRef::Kind::Triangle && smooth[o.ref.index];
    prims_.push_back(info);
  });
  all = Compiled{};

  auto warn = [&](int n, const std::string& what) {
    if (n > 0) warnings_.push_back("world: warning: " + std::to_string(n) + " " + what);
  };
  warn(bad.triangles, "zero-area or non-finite triangle(s) left out");
  warn(bad.spheres, "sphere(s) of zero or non-finite radius left out");
  warn(bad.boxes, "box(es) of zero area or non-finite corners left out");
  warn(bad.discs, "disc(s) of zero area or a bad normal left out");
  warn(bad.cones, "cone(s) or cylinder(s) of zero length or radius left out");
  warn(bad.tori, "tori with a non-positive or non-finite radius left out");
  warn(bad.quartics, "quartic(s) or quadric(s) with a non-finite coefficient left out");
  warn(bad.prisms, "prism(s) without segments or height left out");
  warn(bad.lathes, "lathe(s) of zero radius left out");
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
    case ShapeRef::Kind::Cone:
      return s.cones[ref.index];
    case ShapeRef::Kind::Torus:
      return s.tori[ref.index];
    case ShapeRef::Kind::Quartic:
      return s.quartics[ref.index];
    case ShapeRef::Kind::Prism:
      return s.prisms[ref.index];
    case ShapeRef::Kind::Lathe:
      return s.lathes[ref.index];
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
    const ScenePlane& sp = scene_->planes[prims_[mp.prim].shape.index];
    glm::dmat4 m(mp.motion >= 0 ? scene_->motions[mp.motion](ray.time) : sp.placement().to_world);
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

// The box's edges, where two faces of a closed surface meet (as intersect_transformed does for
// the analytic box, common/shapes/primitive.cpp): the hit point is moved within its face, in the
// box's own coordinates, to at least a margin inside the neighbouring faces' planes. The margin
// is twice the point's error bound and two floats of the box's largest corner coordinate (the
// rounding of the spawned origin and of the shared corners), mapped to object space by the rows
// of |M^-1|; the bound grows by the distance moved, so it still contains the exact hit. A ray
// spawned near an edge then starts inside the neighbour's plane and finds it instead of escaping.
// (Axis-aligned boxes need none of this: triangle_point keeps their points inside the face.)
void World::inset_placed_box(int box_triangle, Hit& hit) const {
  const PlacedBox& pb = placed_boxes_[box_triangle / 12];
  const int axis = (box_triangle % 12) / 4;  // box_triangles' face order
  const DVec3 po(pb.to_object * glm::dvec4(DVec3(hit.p), 1.0));
  const float e = std::max(hit.p_error.x, std::max(hit.p_error.y, hit.p_error.z));
  const double slack = 2.0 * (double(e) + 2.0 * double(pb.corner_ulp));
  DVec3 q = po;
  for (int i = 0; i < 3; ++i) {
    if (i == axis) continue;
    double row = 0.0;
    for (int j = 0; j < 3; ++j) row += std::abs(pb.to_object[j][i]);
    const double margin = row * slack;
    const double lo = pb.local.lo[i], hi = pb.local.hi[i];
    if (!(hi - lo > 4.0 * margin)) continue;
    q[i] = std::clamp(po[i], lo + margin, hi - margin);
  }
  if (q == po) return;
  const Vec3 p(pb.to_world * glm::dvec4(q, 1.0));
  for (int i = 0; i < 3; ++i)
    hit.p_error[i] = next_float_up(
        static_cast<float>(double(hit.p_error[i]) + std::abs(double(p[i]) - double(hit.p[i]))));
  hit.p = p;
}

// Interpolated mesh normal (Phong shading): n = b0 n0 + b1 n1 + b2 n2 in object space, to world by
// the inverse transpose when the triangle is placed by a transform or a motion; else ng.
Vec3 World::shading_normal(const SurfaceHit& sh) const {
  const Vec3& ng = sh.hit.ng;
  const SceneTriangle& t = scene_->triangles[sh.shape.index];
  const float b1 = sh.hit.uv.x, b2 = sh.hit.uv.y, b0 = 1.0f - b1 - b2;
  Vec3 n = b0 * t.n[0] + b1 * t.n[1] + b2 * t.n[2];
  if (t.motion >= 0)
    n = glm::transpose(glm::inverse(glm::mat3(scene_->motions[t.motion](sh.hit.time)))) * n;
  else if (t.has_xform)
    n = glm::transpose(glm::mat3(t.placement().to_object)) * n;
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
  const PrimInfo& info = prims_[h.prim];
  if (info.box_triangle >= 0) inset_placed_box(info.box_triangle, h);
  SurfaceHit& sh = *out;
  sh.hit = h;
  sh.shape = info.shape;
  const Material& m = *info.material;
  sh.material = m.texture < 0 ? HitMaterial(&m) : HitMaterial(m, albedo_at(scene_->textures, m.texture, h.p));
  sh.area_light = info.area_light;
  sh.emitter = info.emitter;
  sh.no_shadow = info.no_shadow;
  sh.front_face = glm::dot(ray.dir, h.ng) < 0.0f;
  sh.ns = info.smooth ? shading_normal(sh) : h.ng;
  return true;
}

bool World::occluded(const Ray& ray) const {
  if ((separate_shadow_ ? shadow_bvh_ : bvh_).occluded(ray)) return true;
  if (moving_planes_.empty()) return false;
  Hit h;
  return intersect_moving_planes(ray, true, &h);
}

}  // namespace ris
