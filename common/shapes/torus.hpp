// torus: POV-Ray's torus { major, minor }: the points at distance `minor` from the circle of radius
// `major` about the y axis in the xz plane, (|p|^2 + R^2 - r^2)^2 = 4 R^2 (x^2 + z^2). A ray meets
// it where a quartic in t vanishes (poly_roots.hpp, in double). The ray's origin is first moved to
// where it enters the bounding sphere of radius R + r, so a far origin does not cost the quartic's
// digits; each hit is re-projected onto the surface (the nearest point of the core circle plus r
// along the direction to the hit), as the sphere does.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"

namespace ris {

struct Torus {
  float major = 1.0f;  // R, the radius of the core circle
  float minor = 0.5f;  // r, the radius of the tube

  Aabb bounds() const;
  // Inside: the tube's solid, (sqrt(x^2 + z^2) - R)^2 + y^2 <= r^2 (the boundary counts).
  bool inside(const DVec3& p) const;
  // The nearest hit in (0, tmax), from outside or inside: ng outward (away from the core circle),
  // uv = (0, 0).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
};

}  // namespace ris
