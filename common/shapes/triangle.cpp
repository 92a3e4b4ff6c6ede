#include "common/shapes/triangle.hpp"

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

bool intersect_triangle(const WatertightRay& ray, const Triangle& tri, float tmax, TriangleHit& hit) {
  // Vertices relative to the origin, permuted and sheared (Woop et al. 2013, section 3).
  Vec3 a = tri.p0 - ray.origin, b = tri.p1 - ray.origin, c = tri.p2 - ray.origin;
  float az = a[ray.kz], bz = b[ray.kz], cz = c[ray.kz];
  float ax = a[ray.kx] + ray.sx * az, ay = a[ray.ky] + ray.sy * az;
  float bx = b[ray.kx] + ray.sx * bz, by = b[ray.ky] + ray.sy * bz;
  float cx = c[ray.kx] + ray.sx * cz, cy = c[ray.ky] + ray.sy * cz;

  // Edge functions: e0 is opposite p0, and so on (pbrt-v4's order).
  float e0 = difference_of_products(bx, cy, by, cx);
  float e1 = difference_of_products(cx, ay, cy, ax);
  float e2 = difference_of_products(ax, by, ay, bx);
  if (e0 == 0.0f || e1 == 0.0f || e2 == 0.0f) {
    e0 = static_cast<float>(double(bx) * cy - double(by) * cx);
    e1 = static_cast<float>(double(cx) * ay - double(cy) * ax);
    e2 = static_cast<float>(double(ax) * by - double(ay) * bx);
  }
  if ((e0 < 0.0f || e1 < 0.0f || e2 < 0.0f) && (e0 > 0.0f || e1 > 0.0f || e2 > 0.0f)) return false;
  float det = e0 + e1 + e2;
  if (det == 0.0f) return false;

  // The distance, scaled by det; its sign must agree with det's (the hit lies ahead). It is then
  // divided out and compared with tmax directly, so that the closest hit never depends on the
  // order in which triangles are tested. Overflow (coordinates beyond about 1e12 from the origin)
  // gives a non-finite t and no hit, never a NaN.
  az *= ray.sz;
  bz *= ray.sz;
  cz *= ray.sz;
  float t_scaled = e0 * az + e1 * bz + e2 * cz;
  if (det < 0.0f ? t_scaled >= 0.0f : t_scaled <= 0.0f) return false;
  float inv_det = 1.0f / det;
  float t = t_scaled * inv_det;
  if (!(t < tmax)) return false;

  // Is t > 0 beyond doubt? pbrt-v3 section 3.9.6, the bound delta_t on the error of t.
  float max_z = std::max(std::abs(az), std::max(std::abs(bz), std::abs(cz)));
  float max_x = std::max(std::abs(ax), std::max(std::abs(bx), std::abs(cx)));
  float max_y = std::max(std::abs(ay), std::max(std::abs(by), std::abs(cy)));
  float delta_z = gamma_bound(3) * max_z;
  float delta_x = gamma_bound(5) * (max_x + max_z);
  float delta_y = gamma_bound(5) * (max_y + max_z);
  float delta_e = 2.0f * (gamma_bound(2) * max_x * max_y + delta_y * max_x + delta_x * max_y);
  float max_e = std::max(std::abs(e0), std::max(std::abs(e1), std::abs(e2)));
  float delta_t =
      3.0f * (gamma_bound(3) * max_e * max_z + delta_e * max_z + delta_z * max_e) * std::abs(inv_det);
  if (t <= delta_t) return false;

  hit = {t, e0 * inv_det, e1 * inv_det, e2 * inv_det};
  return true;
}

Vec3 triangle_point(const Triangle& tri, const TriangleHit& h, Vec3& p_error) {
  Vec3 q0 = h.b0 * tri.p0, q1 = h.b1 * tri.p1, q2 = h.b2 * tri.p2;
  p_error = gamma_bound(7) * (glm::abs(q0) + glm::abs(q1) + glm::abs(q2));
  return q0 + q1 + q2;
}

ShapeSample sample_triangle_area(const Triangle& tri, Vec2 u) {
  float su = std::sqrt(u.x);
  float b0 = 1.0f - su, b1 = u.y * su, b2 = 1.0f - b0 - b1;
  ShapeSample s;
  s.p = b0 * tri.p0 + b1 * tri.p1 + b2 * tri.p2;
  s.n = tri.normal();
  float a = tri.area();
  s.pdf = a > 0.0f ? 1.0f / a : 0.0f;
  return s;
}

}  // namespace ris
