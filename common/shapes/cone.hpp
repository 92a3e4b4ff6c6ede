// cone: POV-Ray's cone { base, base_radius, cap, cap_radius [open] } and cylinder { base, cap,
// radius [open] } (a cone of equal radii): the surface of revolution about the segment base-cap
// whose radius runs linearly from base_radius to cap_radius, closed by two discs unless `open`.
// The side is the quadric |q_perp|^2 = r(z)^2 solved in double with the quadratic's stable form
// (no subtraction of nearly equal roots), the hit re-projected onto the surface at its height.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"

namespace ris {

struct Cone {
  Vec3 base{0.0f};
  Vec3 cap{0.0f, 1.0f, 0.0f};
  float base_radius = 1.0f;
  float cap_radius = 1.0f;
  bool open = false;  // no end discs

  // The union of the two end discs' tight boxes (the surface lies between them).
  Aabb bounds() const;
  // The nearest hit in (0, tmax), from outside or inside: ng outward (the side's gradient, the
  // discs' -axis at the base and +axis at the cap), uv = (0, height / length).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
};

}  // namespace ris
