#include "common/shapes/cone.hpp"

#include <algorithm>
#include <cmath>

#include "common/shapes/offset.hpp"

namespace ris {
namespace {

// The box of a disc of radius r about c with unit normal w: half-extent r sqrt(1 - w_i^2) per axis.
Aabb disc_box(const DVec3& c, const DVec3& w, double r) {
  DVec3 h;
  for (int i = 0; i < 3; ++i) h[i] = r * std::sqrt(std::max(0.0, 1.0 - w[i] * w[i]));
  return {Vec3(c - h), Vec3(c + h)};
}

}  // namespace

Aabb Cone::bounds() const {
  const DVec3 b(base), c(cap);
  const double len = glm::length(c - b);
  if (!(len > 0.0)) return {};
  const DVec3 w = (c - b) / len;
  Aabb box = disc_box(b, w, base_radius);
  box.extend(disc_box(c, w, cap_radius));
  // Rounding of the two boxes to float: a few ulps outward.
  const Vec3 pad = gamma_bound(4) * glm::max(glm::abs(box.lo), glm::abs(box.hi));
  return {box.lo - pad, box.hi + pad};
}

bool Cone::intersect(const Ray& ray, float tmax, Hit& hit) const {
  const DVec3 b(base), axis = DVec3(cap) - b;
  const double len = glm::length(axis);
  if (!(len > 0.0)) return false;
  const DVec3 w = axis / len, o = DVec3(ray.origin) - b, d(ray.dir);
  const double r0 = base_radius, k = (double(cap_radius) - r0) / len;  // r(z) = r0 + k z
  const double zo = glm::dot(o, w), zd = glm::dot(d, w);
  const DVec3 po = o - zo * w, pd = d - zd * w;
  const double ro = r0 + k * zo;

  double best = kInfinity;
  DVec3 best_p(0.0), best_n(0.0);
  double best_z = 0.0;
  auto consider_side = [&](double t) {
    if (!(t > 0.0) || !(t < best)) return;
    const double z = zo + t * zd;
    if (z < 0.0 || z > len) return;
    const double r = r0 + k * z;
    if (!(r > 0.0)) return;
    DVec3 q = po + t * pd;  // the perpendicular part, re-projected to the radius at its height
    const double ql = glm::length(q);
    if (!(ql > 0.0)) return;
    q *= r / ql;
    best = t;
    best_z = z;
    best_p = z * w + q;
    best_n = glm::normalize(q / r - k * w);  // the gradient of |q|^2 - r(z)^2, halved and scaled
  };
  // (pd.pd - k^2 zd^2) t^2 + 2 (po.pd - ro k zd) t + (po.po - ro^2) = 0, half-b form.
  const double qa = glm::dot(pd, pd) - k * k * zd * zd;
  const double qb = glm::dot(po, pd) - ro * k * zd;
  const double qc = glm::dot(po, po) - ro * ro;
  if (qa != 0.0) {
    const double disc = qb * qb - qa * qc;
    if (disc >= 0.0) {
      const double q = -(qb + std::copysign(std::sqrt(disc), qb));
      if (q != 0.0) consider_side(qc / q);
      consider_side(q / qa);
    }
  } else if (qb != 0.0) {
    consider_side(-qc / (2.0 * qb));
  }
  if (!open && zd != 0.0) {
    for (int end = 0; end < 2; ++end) {
      const double z = end ? len : 0.0, r = end ? double(cap_radius) : r0;
      const double t = (z - zo) / zd;
      if (!(t > 0.0) || !(t < best) || !(r > 0.0)) continue;
      const DVec3 q = po + t * pd;
      if (glm::dot(q, q) > r * r) continue;
      best = t;
      best_z = z;
      best_p = z * w + q;  // exactly in the end's plane
      best_n = end ? w : -w;
    }
  }
  const float tf = static_cast<float>(best);
  if (!(tf > 0.0f) || !(tf < tmax)) return false;
  hit.t = tf;
  hit.p = Vec3(b + best_p);
  // The double work is exact to far below float; what is left is rounding b + p to float.
  hit.p_error = gamma_bound(3) * (glm::abs(base) + glm::abs(Vec3(best_p)));
  hit.ng = Vec3(best_n);
  hit.uv = Vec2(0.0f, static_cast<float>(best_z / len));
  hit.time = ray.time;
  return true;
}

}  // namespace ris
