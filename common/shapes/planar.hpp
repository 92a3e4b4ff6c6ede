// planar: the hit point of a ray on a plane, projected back onto the plane, with its error bound.
// o + t d carries the rounding of t; the projection p - (n.(p - c)) n removes it along n, leaving
// errors of a few roundings of |p| and |c| (pbrt-v3 section 3.9: the offset only looks along n).
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/offset.hpp"

namespace ris {

// The plane through c with unit normal n; t from the ray.
inline Vec3 planar_hit_point(const Ray& ray, float t, const Vec3& n, const Vec3& c, Vec3& p_error) {
  Vec3 p = ray.at(t);
  p -= glm::dot(n, p - c) * n;
  p_error = gamma_bound(6) * (glm::abs(p) + glm::abs(c));
  return p;
}

// t of the ray on that plane, or a non-positive / non-finite value when there is no crossing.
inline float planar_hit_t(const Ray& ray, const Vec3& n, const Vec3& c) {
  float denom = glm::dot(n, ray.dir);
  return denom != 0.0f ? glm::dot(n, c - ray.origin) / denom : -1.0f;
}

}  // namespace ris
