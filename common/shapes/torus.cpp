#include "common/shapes/torus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/shapes/offset.hpp"
#include "common/shapes/poly_roots.hpp"

namespace ris {

Aabb Torus::bounds() const {
  const float e = major + minor;
  const Vec3 h(e, minor, e);
  const Vec3 pad = gamma_bound(2) * h;
  return {-h - pad, h + pad};
}

bool Torus::inside(const DVec3& p) const {
  const double rho = std::hypot(p.x, p.z) - double(major);
  return rho * rho + p.y * p.y <= double(minor) * minor;
}

bool Torus::intersect(const Ray& ray, float tmax, Hit& hit) const {
  const double R = major, r = minor;
  const DVec3 dir(ray.dir);
  const double len = glm::length(dir);
  if (!(len > 0.0)) return false;
  const DVec3 d = dir / len;  // unit: t_unit = len * t
  DVec3 o(ray.origin);
  // The bounding sphere |o + s d| = R + r (a little wider, for rounding): none of it, no hit.
  const double bound = (R + r) * (1.0 + 1e-9);
  const double b = glm::dot(o, d);
  const double l2 = glm::dot(o - b * d, o - b * d);  // the line's squared distance to the centre
  const double disc = (bound - std::sqrt(l2)) * (bound + std::sqrt(l2));
  if (disc < 0.0) return false;
  const double half = std::sqrt(disc);
  const double s_far = -b + half;
  if (!(s_far > 0.0)) return false;
  const double shift = std::max(0.0, -b - half);
  o += shift * d;
  // (|p|^2 + k)^2 - 4 R^2 (px^2 + pz^2) with p = o + s d, |d| = 1, k = R^2 - r^2.
  const double bo = glm::dot(o, d), co = glm::dot(o, o), k = co + R * R - r * r;
  const double dxz = d.x * d.x + d.z * d.z, oxz = o.x * d.x + o.z * d.z,
               cxz = o.x * o.x + o.z * o.z;
  const double R2 = R * R, k2 = k * k;
  const double c[5] = {k2 - 4.0 * R2 * cxz, 4.0 * bo * k - 8.0 * R2 * oxz,
                       4.0 * bo * bo + 2.0 * k - 4.0 * R2 * dxz, 4.0 * bo, 1.0};
  // Each coefficient's error: a few roundings of the terms it sums (k itself sums |o|^2 and R^2).
  const double ak = co + R2 + r * r, g = 8.0 * std::numeric_limits<double>::epsilon();
  const double c_error[5] = {
      g * (ak * ak + 4.0 * R2 * cxz), g * (4.0 * std::abs(bo) * ak + 8.0 * R2 * std::abs(oxz)),
      g * (4.0 * bo * bo + 2.0 * ak + 4.0 * R2 * dxz), g * 4.0 * std::abs(bo), 0.0};
  double roots[kMaxPolyDegree];
  const int n = poly_roots(c, 4, -shift, s_far - shift, roots, c_error);
  for (int i = 0; i < n; ++i) {
    const double t = (shift + roots[i]) / len;
    const float tf = static_cast<float>(t);
    if (!(tf > 0.0f)) continue;
    if (!(tf < tmax)) return false;
    // Re-project onto the surface: the core circle's nearest point q, then r along p - q.
    const DVec3 p = o + roots[i] * d;
    const double rho = std::hypot(p.x, p.z);
    const DVec3 q = rho > 0.0 ? DVec3(p.x * (R / rho), 0.0, p.z * (R / rho)) : DVec3(R, 0.0, 0.0);
    const DVec3 off = p - q;
    const double ol = glm::length(off);
    const DVec3 n_out = ol > 0.0 ? off / ol : DVec3(0.0, 1.0, 0.0);
    const DVec3 on = q + r * n_out;
    hit.t = tf;
    hit.p = Vec3(on);
    hit.p_error = gamma_bound(4) * (glm::abs(Vec3(q)) + Vec3(float(r)));
    hit.ng = Vec3(n_out);
    hit.uv = Vec2(0.0f);
    hit.time = ray.time;
    return true;
  }
  return false;
}

}  // namespace ris
