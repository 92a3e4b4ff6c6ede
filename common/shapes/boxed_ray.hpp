// boxed_ray: a ray in double for a shape whose ray equation is a polynomial (prism, lathe), its
// origin moved to where it enters the shape's bounding box, so that a far origin does not cost the
// polynomial's digits; and the nearest hit found along it.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/offset.hpp"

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

// The nearest hit so far along a BoxedRay: its s, the point on the surface, the normal (any
// length) and the point's error bound.
struct NearestHit {
  double s = std::numeric_limits<double>::infinity();
  DVec3 p{0.0}, n{0.0}, err{0.0};

  bool found() const { return s < std::numeric_limits<double>::infinity(); }
  // The hit in the ray's terms: t, the point rounded to float (its error bound grown by that
  // rounding), the unit normal, uv = (0, 0).
  void write(const BoxedRay& boxed, const Ray& ray, Hit& hit) const {
    hit.t = static_cast<float>((boxed.shift + s) / boxed.len);
    hit.p = Vec3(p);
    hit.p_error = Vec3(err) + gamma_bound(1) * glm::abs(hit.p);
    hit.ng = Vec3(glm::normalize(n));
    hit.uv = Vec2(0.0f);
    hit.time = ray.time;
  }
};

}  // namespace ris
