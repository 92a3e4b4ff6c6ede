#include "common/shapes/poly_roots.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ris {

double poly_eval(const double* c, int degree, double x, double* error_bound) {
  double p = c[degree];
  double e = 0.5 * std::abs(p);
  const double ax = std::abs(x);
  for (int i = degree - 1; i >= 0; --i) {
    p = p * x + c[i];
    e = e * ax + std::abs(p);
  }
  if (error_bound) {
    constexpr double u = std::numeric_limits<double>::epsilon() / 2.0;
    *error_bound = u * (2.0 * e - std::abs(p));
  }
  return p;
}

namespace {

// The one root of p in [a, b], where p is monotone and p(a), p(b) have opposite signs (or one is
// 0).
double bracketed_root(const double* c, int degree, double a, double b, double pa) {
  double d[kMaxPolyDegree];
  for (int i = 1; i <= degree; ++i) d[i - 1] = i * c[i];
  const bool rising = pa < 0.0;
  double x = 0.5 * (a + b);
  for (int iter = 0; iter < 100; ++iter) {
    const double px = poly_eval(c, degree, x);
    if (px == 0.0) return x;
    if ((px < 0.0) == rising)
      a = x;
    else
      b = x;
    const double dx = poly_eval(d, degree - 1, x);
    double next = dx != 0.0 ? x - px / dx : 0.5 * (a + b);
    if (!(next > a && next < b)) next = 0.5 * (a + b);
    if (next == x || next == a || next == b)
      return next;  // the bracket is down to adjacent doubles
    if (std::abs(next - x) <= 4.0 * std::numeric_limits<double>::epsilon() * std::abs(next))
      return next;
    x = next;
  }
  return x;
}

}  // namespace

int poly_roots(const double* c, int degree, double lo, double hi, double* roots,
               const double* c_error) {
  while (degree > 0 && c[degree] == 0.0) --degree;
  if (degree == 0 || !(lo <= hi)) return 0;
  if (degree == 1) {
    const double x = -c[0] / c[1];
    if (!(x >= lo && x <= hi)) return 0;
    roots[0] = x;
    return 1;
  }
  // The pieces where p is monotone: between lo, the roots of p' inside (lo, hi), and hi.
  double d[kMaxPolyDegree], d_error[kMaxPolyDegree];
  for (int i = 1; i <= degree; ++i) {
    d[i - 1] = i * c[i];
    d_error[i - 1] = c_error ? i * c_error[i] : 0.0;
  }
  double ends[kMaxPolyDegree + 1];
  int n_ends = 0;
  ends[n_ends++] = lo;
  double crit[kMaxPolyDegree];
  const int n_crit = poly_roots(d, degree - 1, lo, hi, crit, c_error ? d_error : nullptr);
  for (int k = 0; k < n_crit; ++k)
    if (crit[k] > ends[n_ends - 1] && crit[k] < hi) ends[n_ends++] = crit[k];
  ends[n_ends++] = hi;

  // Each end is zero when p vanishes there, or, at a root of p', when |p| is within its rounding
  // bound (a double root: p touches 0 without changing sign).
  double p[kMaxPolyDegree + 1];
  bool zero[kMaxPolyDegree + 1];
  for (int k = 0; k < n_ends; ++k) {
    double err = 0.0;
    p[k] = poly_eval(c, degree, ends[k], &err);
    if (c_error) err += poly_eval(c_error, degree, std::abs(ends[k]));
    const bool critical = k > 0 && k + 1 < n_ends;
    zero[k] = p[k] == 0.0 || (critical && std::abs(p[k]) <= err);
  }
  int count = 0;
  for (int k = 0; k < n_ends; ++k) {
    if (zero[k] && count < degree) roots[count++] = ends[k];
    if (k + 1 < n_ends && count < degree && !zero[k] && !zero[k + 1] &&
        (p[k] < 0.0) != (p[k + 1] < 0.0))
      roots[count++] = bracketed_root(c, degree, ends[k], ends[k + 1], p[k]);
  }
  return count;
}

}  // namespace ris
