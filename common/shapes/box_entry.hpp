// box_entry: a ray in double for a shape whose ray equation is a polynomial (prism, lathe), its
// origin moved to where it enters the shape's bounding box, so that a far origin does not cost the
// polynomial's digits.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"

namespace ris {

// o + s d (d unit) for s in [0, s_max] is the part of the ray inside the box and before tmax;
// the ray's own parameter is t = (shift + s) / len.
struct BoxedRay {
  DVec3 o{0.0}, d{0.0};
  double len = 0.0, shift = 0.0, s_max = 0.0;
};

// False when the ray misses the box or has no direction. An axis the ray is parallel to keeps
// the ray when its origin is inside that slab. s_max is enlarged by 1e-9 of itself, so that a
// hit on the box's far side is kept.
inline bool enter_box(const Ray& ray, float tmax, const Aabb& box, BoxedRay& out) {
  const DVec3 dir(ray.dir);
  out.len = glm::length(dir);
  if (!(out.len > 0.0)) return false;
  out.d = dir / out.len;
  out.o = DVec3(ray.origin);
  double s_in = 0.0, s_out = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double inv = 1.0 / out.d[a];
    double s0 = (double(box.lo[a]) - out.o[a]) * inv, s1 = (double(box.hi[a]) - out.o[a]) * inv;
    if (s0 > s1) std::swap(s0, s1);
    if (std::isnan(s0) || std::isnan(s1)) {  // parallel to the slab: inside it or not
      if (out.o[a] < box.lo[a] || out.o[a] > box.hi[a]) return false;
      continue;
    }
    s_in = std::max(s_in, s0);
    s_out = std::min(s_out, s1);
  }
  if (!(s_in <= s_out)) return false;
  out.shift = s_in;
  out.o += s_in * out.d;
  out.s_max = std::min(s_out - s_in, double(tmax) * out.len - s_in) * (1.0 + 1e-9);
  return true;
}

}  // namespace ris
