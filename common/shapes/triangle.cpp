#include "common/shapes/triangle.hpp"

#include "common/sampling.hpp"
#include "common/shapes/offset.hpp"

namespace ris {

WatertightRay::WatertightRay(const Ray& r) : origin(r.origin) {
  Vec3 a = glm::abs(r.dir);
  kz = a.x > a.y ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  kx = kz == 2 ? 0 : kz + 1;
  ky = kx == 2 ? 0 : kx + 1;
  sz = 1.0f / r.dir[kz];
  sx = -r.dir[kx] * sz;
  sy = -r.dir[ky] * sz;
}

Vec3 triangle_point(const Triangle& tri, const TriangleHit& h, Vec3& p_error) {
  Vec3 q0 = h.b0 * tri.p0, q1 = h.b1 * tri.p1, q2 = h.b2 * tri.p2;
  p_error = gamma_bound(7) * (glm::abs(q0) + glm::abs(q1) + glm::abs(q2));
  return q0 + q1 + q2;
}

ShapeSample sample_triangle_area(const Triangle& tri, Vec2 u) {
  Vec2 b = sample_uniform_triangle(u);
  float b0 = b.x, b1 = b.y, b2 = 1.0f - b0 - b1;
  ShapeSample s;
  s.p = b0 * tri.p0 + b1 * tri.p1 + b2 * tri.p2;
  s.n = tri.normal();
  float a = tri.area();
  s.pdf = a > 0.0f ? 1.0f / a : 0.0f;
  return s;
}

}  // namespace ris
