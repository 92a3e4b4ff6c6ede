// plane: POV-Ray's infinite plane { normal, distance }, the points p with n . p = distance (kept
// outside the BVH: its box would be infinite). It has no area and is never sampled.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/planar.hpp"

namespace ris {

struct Plane {
  Vec3 n{0.0f, 1.0f, 0.0f};  // unit normal: the side it points to is POV-Ray's "outside"
  float distance = 0.0f;

  Vec3 normal() const { return n; }
  // Unbounded: a plane enters the BVH only as a CSG operand, cut by the region it is clipped to.
  Aabb bounds() const { return {Vec3(-kInfinity), Vec3(kInfinity)}; }
  Vec3 point() const { return distance * n; }

  // Hit in (0, tmax): ng = n, uv = the coordinates in the plane's frame.
  bool intersect(const Ray& ray, float tmax, Hit& hit) const {
    float t = planar_hit_t(ray, n, point());
    if (!(t > 0.0f) || !(t < tmax)) return false;
    hit.t = t;
    hit.p = planar_hit_point(ray, t, n, point(), hit.p_error);
    hit.ng = n;
    Frame f(n);
    hit.uv = Vec2(glm::dot(hit.p, f.s), glm::dot(hit.p, f.t));
    hit.time = ray.time;
    return true;
  }
};

}  // namespace ris
