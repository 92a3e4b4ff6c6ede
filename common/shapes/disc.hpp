// disc: POV-Ray's disc { center, normal, radius, hole radius }: an annulus in a plane.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/sample.hpp"

namespace ris {

struct Disc {
  Vec3 center{0.0f};
  Vec3 n{0.0f, 1.0f, 0.0f};  // unit normal
  float radius = 1.0f;
  float hole = 0.0f;  // inner radius, 0 for a full disc

  Vec3 normal() const { return n; }
  float area() const { return kPi * (radius - hole) * (radius + hole); }
  // Tight box of the rim circle: the half-extent along axis i is radius sqrt(1 - n_i^2).
  Aabb bounds() const;
  // Hit in (0, tmax): ng = n, uv = (distance from centre / radius, phi / 2 pi).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
  // Uniform by area: r^2 uniform in [hole^2, radius^2], phi uniform; pdf_area = 1 / area.
  ShapeSample sample_area(Vec2 u) const;
};

}  // namespace ris
