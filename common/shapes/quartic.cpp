#include "common/shapes/quartic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/shapes/offset.hpp"
#include "common/shapes/poly_roots.hpp"

namespace ris {
namespace {

// Products of polynomials in t, truncated at degree 4 (a term's degree never exceeds 4).
using Poly4 = std::array<double, 5>;

Poly4 times(const Poly4& a, const Poly4& b) {
  Poly4 r{};
  for (int m = 0; m < 5; ++m)
    for (int n = 0; m + n < 5; ++n) r[m + n] += a[m] * b[n];
  return r;
}

// Powers 0..4 of the linear polynomial o + t d (with |o| + t |d| for the error bound).
std::array<Poly4, 5> powers(double o, double d) {
  std::array<Poly4, 5> p{};
  p[0] = {1.0, 0.0, 0.0, 0.0, 0.0};
  const Poly4 line = {o, d, 0.0, 0.0, 0.0};
  for (int e = 1; e < 5; ++e) p[e] = times(p[e - 1], line);
  return p;
}

double ipow(double x, int e) {
  double r = 1.0;
  for (int k = 0; k < e; ++k) r *= x;
  return r;
}

}  // namespace

const std::array<QuarticTerm, kQuarticTerms>& quartic_terms() {
  static const std::array<QuarticTerm, kQuarticTerms> terms = [] {
    std::array<QuarticTerm, kQuarticTerms> t{};
    int n = 0;
    for (int i = 4; i >= 0; --i)
      for (int j = 4 - i; j >= 0; --j)
        for (int k = 4 - i - j; k >= 0; --k) t[n++] = {i, j, k};
    return t;
  }();
  return terms;
}

QuarticCoefficients quadric_coefficients(const DVec3& abc, const DVec3& def, const DVec3& ghi,
                                         double j) {
  QuarticCoefficients c{};
  const auto& terms = quartic_terms();
  auto set = [&](int i, int jj, int k, double v) {
    for (int n = 0; n < kQuarticTerms; ++n)
      if (terms[n].i == i && terms[n].j == jj && terms[n].k == k) c[n] = v;
  };
  set(2, 0, 0, abc.x), set(0, 2, 0, abc.y), set(0, 0, 2, abc.z);
  set(1, 1, 0, def.x), set(1, 0, 1, def.y), set(0, 1, 1, def.z);
  set(1, 0, 0, ghi.x), set(0, 1, 0, ghi.y), set(0, 0, 1, ghi.z);
  set(0, 0, 0, j);
  return c;
}

double Quartic::value(const DVec3& p, DVec3* gradient) const {
  const auto& terms = quartic_terms();
  double v = 0.0;
  DVec3 g(0.0);
  for (int n = 0; n < kQuarticTerms; ++n) {
    const double a = (*c)[n];
    if (a == 0.0) continue;
    const auto [i, j, k] = terms[n];
    const double xi = ipow(p.x, i), yj = ipow(p.y, j), zk = ipow(p.z, k);
    v += a * xi * yj * zk;
    if (gradient) {
      if (i > 0) g.x += a * i * ipow(p.x, i - 1) * yj * zk;
      if (j > 0) g.y += a * j * xi * ipow(p.y, j - 1) * zk;
      if (k > 0) g.z += a * k * xi * yj * ipow(p.z, k - 1);
    }
  }
  if (gradient) *gradient = g;
  return v;
}

bool Quartic::intersect(const Ray& ray, float tmax, Hit& hit) const {
  const DVec3 dir(ray.dir);
  const double len = glm::length(dir);
  if (!(len > 0.0)) return false;
  const DVec3 d = dir / len;  // unit: t_unit = len * t
  const DVec3 o(ray.origin);
  const auto px = powers(o.x, d.x), py = powers(o.y, d.y), pz = powers(o.z, d.z);
  // The same products of |o| + t |d|: they bound the terms' rounding.
  const auto ax = powers(std::abs(o.x), std::abs(d.x)), ay = powers(std::abs(o.y), std::abs(d.y)),
             az = powers(std::abs(o.z), std::abs(d.z));
  double coef[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, c_error[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
  const auto& terms = quartic_terms();
  for (int n = 0; n < kQuarticTerms; ++n) {
    const double a = (*c)[n];
    if (a == 0.0) continue;
    const auto [i, j, k] = terms[n];
    const Poly4 term = times(times(px[i], py[j]), pz[k]);
    const Poly4 bound = times(times(ax[i], ay[j]), az[k]);
    for (int m = 0; m < 5; ++m) {
      coef[m] += a * term[m];
      c_error[m] += std::abs(a) * bound[m];
    }
  }
  const double g = 16.0 * std::numeric_limits<double>::epsilon();
  for (double& e : c_error) e *= g;
  // The roots lie within Cauchy's bound of the highest coefficient that is not rounding noise.
  int degree = 4;
  while (degree > 0 && !(std::abs(coef[degree]) > c_error[degree])) --degree;
  if (degree == 0) return false;
  double cauchy = 0.0;
  for (int m = 0; m < degree; ++m) cauchy = std::max(cauchy, std::abs(coef[m] / coef[degree]));
  const double hi = std::min(double(tmax) * len, 1.0 + cauchy);
  double roots[kMaxPolyDegree];
  const int count = poly_roots(coef, degree, 0.0, hi, roots, c_error);
  for (int r = 0; r < count; ++r) {
    const float tf = static_cast<float>(roots[r] / len);
    if (!(tf > 0.0f)) continue;
    if (!(tf < tmax)) return false;
    // One Newton step along the gradient puts the point back onto the surface.
    DVec3 p = o + roots[r] * d, grad;
    const double f = value(p, &grad);
    const double g2 = glm::dot(grad, grad);
    if (!(g2 > 0.0)) continue;  // a singular point: no normal
    p -= (f / g2) * grad;
    value(p, &grad);
    const double gl = glm::length(grad);
    if (!(gl > 0.0)) continue;
    hit.t = tf;
    hit.p = Vec3(p);
    hit.p_error = gamma_bound(8) * Vec3(glm::abs(p)) + Vec3(float(std::abs(f) / gl));
    hit.ng = Vec3(grad / gl);
    hit.uv = Vec2(0.0f);
    hit.time = ray.time;
    return true;
  }
  return false;
}

}  // namespace ris
