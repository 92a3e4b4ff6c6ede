// world: the scene compiled for ray queries, shared by every rendering chapter (ch01-ch12).
//
// From a ris::Scene it builds the Bvh's SceneGeometry and answers closest-hit and shadow queries
// with what shading needs (SurfaceHit). What goes where:
//  - world-space triangles, the Bvh's fast path: static triangles (a static transform applied once,
//    in double, unless it mirrors), static boxes with volume (12 each, common/shapes/tessellate),
//    and static polygons whose outline is one simple convex planar loop (a fan);
//  - ShapePrimitive (object space, per-ray transform): spheres, discs, moving shapes, mirrored
//    triangles, flat boxes and the other polygons;
//  - static infinite planes; moving planes are tested on their own (below).
// Several primitives may stand for one scene shape (a box's 12 triangles): Hit::prim maps to it
// through shape_of(), and everything shading reads (material, lights, emitter, normals) is the
// shape's, so the triangles are invisible to lights and integrators (Lights samples the scene's
// shapes, never the World). Hit::uv is the barycentric pair for scene triangles; for the
// triangles of a box or polygon it is that triangle's own and means nothing (no pattern reads it).
//
// Conventions every integrator relies on:
//  - Hit::ng is the geometric normal of the shape (winding for triangles, outward for closed
//    shapes, the Newell normal's side for polygons, the given normal for planes and discs); it is
//    not flipped toward the ray. A box's triangles are wound outward; a polygon's fan follows
//    its outline, which gives the Newell normal's side.
//  - A closed box as triangles stays closed: its 8 corners are rounded once and shared, and hit
//    points near the edges of a transformed box are kept inside the neighbouring faces as the
//    analytic box does (World::inset_placed_box), so spawned rays neither leak nor self-hit.
//  - SurfaceHit::ns, the shading normal, is unit length and always on the side of ng
//    (dot(ns, ng) >= 0): interpolated mesh normals are flipped to that side when they point away.
//    Surfaces are two-sided: an integrator flips ng and ns together to the side of wo when it needs
//    them facing the viewer; front_face says which side the ray came from.
//  - Shading never sees a NaN: a mesh normal that is not finite or zero, or an interpolated normal
//    that cancels to zero, falls back to ng.
//  - POV-Ray's no_shadow objects (looks_like geometry) are seen by intersect() but never block
//    occluded(). Mechanism: when the scene has any no_shadow shape, a second Bvh over the
//    shadow-casting shapes only serves occluded() (the general and simple choice: no filter in the
//    traversal, and shadow rays stay any-hit). Without no_shadow shapes there is one tree.
//  - Degenerate input (zero-area triangles, spheres of zero or non-finite radius, discs of zero
//    radius, bad mesh normals) is left out or repaired and reported once per kind in warnings().
//  - Moving planes (a plane under a clock-dependent transform) are outside the Bvh, which keeps
//    only static planes: they are tested one by one at the ray's time.
//
// The World keeps a reference to the Scene: the Scene must outlive it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "common/bvh/bvh.hpp"
#include "common/ray.hpp"
#include "common/scene/scene.hpp"
#include "common/shapes/hit.hpp"

namespace ris {

// The material at a hit: the scene's, or (when its albedo is a texture) a copy of it with the albedo
// at the hit point. Read it as a pointer: *hit.material, hit.material->albedo.
class HitMaterial {
 public:
  HitMaterial() = default;
  explicit HitMaterial(const Material* m) : scene_(m) {}
  HitMaterial(const Material& m, const Rgb& albedo) : local_(m) { local_.albedo = albedo; }
  const Material& operator*() const { return scene_ ? *scene_ : local_; }
  const Material* operator->() const { return &**this; }

 private:
  const Material* scene_ = nullptr;
  Material local_;
};

// A hit with what shading needs.
struct SurfaceHit {
  Hit hit;                             // t, p, p_error, ng (geometric normal), uv, prim, time
  Vec3 ns{0.0f, 0.0f, 1.0f};           // unit shading normal on the side of ng (see above)
  HitMaterial material;                // the shape's material, its albedo at this point
  ShapeRef shape;                      // which shape of the scene was hit
  int area_light = -1;                 // index into Scene::area_lights when this is light geometry
  int emitter = -1;                    // index into Scene::emitters when the material emits
  bool front_face = true;              // the ray arrived on the side ng points to (dot(d, ng) < 0)
  bool no_shadow = false;              // the shape casts no shadow (POV no_shadow)
};

// The common fields (material, motion, light, no_shadow, transform) of the shape ref names.
const ShapeBase& shape_base(const Scene& scene, ShapeRef ref);

class World {
 public:
  // Builds the trees (threads = 0: all cores; the trees do not depend on it) and measures the
  // build time. Throws std::invalid_argument for a material or motion index out of range.
  explicit World(const Scene& scene, int threads = 0);
  World(Scene&&, int = 0) = delete;  // the World refers to the Scene: a temporary would dangle

  // The closest hit in (0, ray.tmax) at ray.time.
  bool intersect(const Ray& ray, SurfaceHit* hit) const;
  // Is any shadow-casting surface hit in (0, ray.tmax) at ray.time? (no_shadow shapes are not)
  bool occluded(const Ray& ray) const;

  const Scene& scene() const { return *scene_; }
  double build_seconds() const { return build_seconds_; }
  // One line per kind of degenerate input ("world: warning: 3 zero-area triangles left out").
  const std::vector<std::string>& warnings() const { return warnings_; }
  // Hit::prim ids run over [0, primitive_count()); shape_of(prim) is the scene shape behind one.
  uint32_t primitive_count() const { return static_cast<uint32_t>(prims_.size()); }
  ShapeRef shape_of(uint32_t prim) const { return prims_[prim].shape; }
  const Bvh& bvh() const { return bvh_; }

 private:
  struct MovingPlane {
    Plane local;    // in object space
    int motion;     // index into Scene::motions
    uint32_t prim;  // its Hit::prim id
    bool casts_shadow;
  };
  // What a hit on one primitive needs, by Hit::prim (Bvh order, then the moving planes).
  struct PrimInfo {
    ShapeRef shape;
    const Material* material = nullptr;
    int area_light = -1;
    int emitter = -1;       // Scene::emitters index
    int box_triangle = -1;  // a transformed box's triangle: 12 x placed_boxes_ index + k
    bool no_shadow = false;
    bool smooth = false;  // a scene triangle with good mesh normals
  };
  // A box compiled to triangles under a static transform, for the inset of its hit points.
  struct PlacedBox {
    Box local;
    glm::dmat4 to_world, to_object;
    float corner_ulp;  // one float of the largest world corner coordinate
  };
  Vec3 shading_normal(const SurfaceHit& sh) const;
  bool intersect_moving_planes(const Ray& ray, bool shadow_only, Hit* hit) const;
  void inset_placed_box(int box_triangle, Hit& hit) const;

  const Scene* scene_;
  Bvh bvh_;
  Bvh shadow_bvh_;
  bool separate_shadow_ = false;
  std::vector<PrimInfo> prims_;
  std::vector<PlacedBox> placed_boxes_;
  std::vector<MovingPlane> moving_planes_;
  std::vector<std::string> warnings_;
  double build_seconds_ = 0;
};

}  // namespace ris
