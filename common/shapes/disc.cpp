#include "common/shapes/disc.hpp"

#include "common/shapes/planar.hpp"

namespace ris {

Aabb Disc::bounds() const {
  Vec3 e = radius * Vec3(safe_sqrt(1.0f - n.x * n.x), safe_sqrt(1.0f - n.y * n.y), safe_sqrt(1.0f - n.z * n.z));
  // One float outward, so that the rounding of the rim points stays inside.
  Aabb b{center - e, center + e};
  for (int i = 0; i < 3; ++i) {
    b.lo[i] = next_float_down(b.lo[i]);
    b.hi[i] = next_float_up(b.hi[i]);
  }
  return b;
}

bool Disc::intersect(const Ray& ray, float tmax, Hit& hit) const {
  float t = planar_hit_t(ray, n, center);
  if (!(t > 0.0f) || !(t < tmax)) return false;
  Vec3 p_error;
  Vec3 p = planar_hit_point(ray, t, n, center, p_error);
  Vec3 v = p - center;
  float r2 = glm::dot(v, v);
  if (r2 > radius * radius || r2 < hole * hole) return false;
  hit.t = t;
  hit.p = p;
  hit.p_error = p_error;
  hit.ng = n;
  Frame f(n);
  float phi = std::atan2(glm::dot(v, f.t), glm::dot(v, f.s));
  if (phi < 0.0f) phi += 2.0f * kPi;
  hit.uv = Vec2(std::sqrt(r2) / radius, phi * kInv2Pi);
  hit.time = ray.time;
  return true;
}

ShapeSample Disc::sample_area(Vec2 u) const {
  float r = std::sqrt(hole * hole + u.x * (radius * radius - hole * hole));
  float phi = 2.0f * kPi * u.y;
  Frame f(n);
  ShapeSample s;
  s.p = center + r * (std::cos(phi) * f.s + std::sin(phi) * f.t);
  s.n = n;
  float a = area();
  s.pdf = a > 0.0f ? 1.0f / a : 0.0f;
  return s;
}

}  // namespace ris
