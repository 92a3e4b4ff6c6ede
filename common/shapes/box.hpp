// box: POV-Ray's box { corner1, corner2 }, axis-aligned in its own space (the scene's transform
// turns it). The slab test decides by the signs of exact float subtractions, so an origin offset
// off a face (one float beyond it at least) never finds that face again.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/sample.hpp"

namespace ris {

struct Box {
  Vec3 lo{-1.0f};
  Vec3 hi{1.0f};

  Aabb bounds() const { return {lo, hi}; }
  float area() const {
    Vec3 e = hi - lo;
    return 2.0f * (e.x * e.y + e.y * e.z + e.z * e.x);
  }
  // The outward normal of the face nearest p.
  Vec3 normal(const Vec3& p) const;
  // The nearest hit in (0, tmax), from outside or from inside; ng is outward, uv = the face's
  // two other coordinates scaled to [0, 1].
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
  // Uniform by area: a face chosen by its area, then a uniform point on it; pdf_area = 1 / area.
  ShapeSample sample_area(Vec2 u) const;
};

}  // namespace ris
