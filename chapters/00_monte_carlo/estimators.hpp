// estimators: the basic Monte Carlo estimators of chapter 00, written out for reading.
//
// An integral I = integral over D of f(x) dmu(x) is estimated from n samples X_j drawn with a
// density p (with respect to the same measure mu) by the primary estimator f(X)/p(X), averaged:
//     F_n = (1/n) sum_j f(X_j) / p(X_j),   E[F_n] = I wherever p > 0 on the support of f,
//     Var[F_n] = sigma^2 / n,              sigma^2 = integral f^2/p dmu - I^2  (Veach 1997, 2.4).
// A pdf close to proportional to f makes f/p nearly constant and sigma^2 small; a pdf that is small
// where f is large makes f^2/p large: the variance blows up (Veach 1997, 2.5.2).
// Stratification (Veach 1997, 2.5.3) puts one sample in each of n equal cells; for a smooth 1D f
// its variance falls like n^-3 instead of n^-1, so its error falls like n^-1.5 instead of n^-0.5.
#pragma once

#include <cmath>
#include <functional>
#include <stdexcept>

#include "common/math.hpp"
#include "common/rng.hpp"

namespace ris::ch00 {

// The integrand, over a domain of points of type X.
template <typename X>
using Integrand = std::function<double(const X&)>;

// A sampling strategy: how to draw X, and its density p(X) in the measure of the integral.
template <typename X>
struct Strategy {
  std::function<X(Pcg32&)> sample;
  std::function<double(const X&)> pdf;
};

// An estimator of an integral from n samples: one realisation of F_n.
using Estimator = std::function<double(Pcg32& rng, int n)>;

// Exercise importance_sampling.
// F_n = (1/n) sum_j f(X_j) / p(X_j) with X_j ~ p (Veach 1997, eq. 2.8). Uniform sampling is the
// case p = 1 / |D|. A sample where p(X) = 0 (a warp's boundary, an event of probability zero) adds
// nothing, as in pbrt: f/p would be 0/0 there.
template <typename X>
double importance_estimate(const Integrand<X>& f, const Strategy<X>& p, Pcg32& rng, int n) {
  // BEGIN EXERCISE importance_sampling
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    const X x = p.sample(rng);
    const double pdf = p.pdf(x);
    if (pdf > 0) sum += f(x) / pdf;
  }
  return sum / n;
  // END EXERCISE
}

// Exercise stratified_sampling, part 1: jittered stratification of [a, b] into n cells of width h =
// (b - a)/n, one uniform sample per cell: F_n = h sum_j f(a + (j + U_j) h). Each cell contributes
// its own unbiased estimate of its part.
inline double stratified_estimate_1d(const Integrand<double>& f, double a, double b, Pcg32& rng,
                                     int n) {
  // BEGIN EXERCISE stratified_sampling-1
  const double h = (b - a) / n;
  double sum = 0;
  for (int j = 0; j < n; ++j) sum += f(a + (j + rng.next_double()) * h);
  return sum * h;
  // END EXERCISE
}

// Exercise stratified_sampling, part 2: the 2D analogue on the rectangle lo..hi: an nx x ny grid of
// cells with nx * ny = n as square as possible (nx the largest divisor of n not above sqrt(n)), one
// jittered sample per cell.
inline double stratified_estimate_2d(const Integrand<glm::dvec2>& f, glm::dvec2 lo, glm::dvec2 hi,
                                     Pcg32& rng, int n) {
  // BEGIN EXERCISE stratified_sampling-2
  int nx = static_cast<int>(std::sqrt(static_cast<double>(n)));
  while (nx > 1 && n % nx != 0) --nx;
  const int ny = n / nx;
  const glm::dvec2 cell((hi.x - lo.x) / nx, (hi.y - lo.y) / ny);
  double sum = 0;
  for (int iy = 0; iy < ny; ++iy) {
    for (int ix = 0; ix < nx; ++ix) {
      const double u = rng.next_double(), v = rng.next_double();
      sum += f(lo + glm::dvec2((ix + u) * cell.x, (iy + v) * cell.y));
    }
  }
  return sum * (cell.x * cell.y);
  // END EXERCISE
}

}  // namespace ris::ch00
