// primitive: an analytic shape placed in the world by a fixed transform or by a motion over the
// shutter, intersected at the ray's time. Triangles of static meshes do not come through here: the
// BVH keeps them in its own compact fast path (common/bvh/bvh.hpp).
//
// Motion bounds, and exactly what they guarantee. The object-space box is transformed at
// kMotionSamples + 1 equally spaced times over [0, 1] (both ends included); the union of those
// boxes is padded on every side by the largest distance any box corner moves between two
// consecutive sample times. That contains the shape at every time t in [0, 1] whenever, within each
// sampling interval, no point of the box strays from the straight segment between its two sampled
// positions by more than the length of that segment: true for any motion affine in t per interval
// (translations, scalings, matrix interpolation) and for rotations of up to 60 degrees per interval
// (the arc's sagitta is then below its chord), i.e. 60 x 64 degrees over the shutter. Faster spins
// or motions that double back within 1/64 of the shutter are not bounded.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/box.hpp"
#include "common/shapes/cone.hpp"
#include "common/shapes/csg.hpp"
#include "common/shapes/disc.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/lathe.hpp"
#include "common/shapes/plane.hpp"
#include "common/shapes/polygon.hpp"
#include "common/shapes/prism.hpp"
#include "common/shapes/sphere.hpp"
#include "common/shapes/quartic.hpp"
#include "common/shapes/torus.hpp"
#include "common/shapes/triangle.hpp"

#include <functional>
#include <memory>
#include <variant>

namespace ris {

using Shape = std::variant<Sphere, Disc, Box, Polygon, Triangle, Cone, Plane, Torus, Quartic, Prism, Lathe>;
// Object to world at a time in the shutter interval [0, 1] (supplied by the scene).
using Motion = std::function<Mat4(float time)>;

inline constexpr int kMotionSamples = 64;

struct ShapePrimitive {
  Shape shape;
  Mat4 to_world{1.0f};  // used when motion is empty; identity leaves the shape in world space
  Motion motion;        // when set, the shape moves and to_world is ignored
  std::shared_ptr<const Clip> clip;  // a CSG operand's surface: only its hits inside clip->region

  bool moves() const { return static_cast<bool>(motion); }
  // World bounds over the whole shutter (see the guarantee above).
  Aabb world_bounds() const;
};

// The object-space parts every shape answers.
Aabb shape_bounds(const Shape& s);
bool intersect_shape(const Shape& s, const Ray& ray, float tmax, Hit& hit);
// How many times a ray can meet the shape's surface: 2 for a convex one, 4 for a torus or
// quartic, per segment the roots of a prism's cubic (and its two caps) or of a lathe's sextic.
int max_ray_hits(const Shape& s);

// The hit of a ray with a shape placed by object_to_world (world_to_object is its inverse): the ray
// goes to object space in double, the hit comes back with its error bound propagated (pbrt-v3
// section 3.9.5) and the normal transformed by the inverse transpose.
bool intersect_transformed(const Shape& s, const glm::dmat4& object_to_world, const glm::dmat4& world_to_object,
                           const Ray& ray, float tmax, Hit& hit);

}  // namespace ris
