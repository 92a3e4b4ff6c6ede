// mis_estimators: several sampling strategies combined by multiple importance sampling (MIS).
//
// Veach and Guibas 1995; Veach 1997, ch. 9. With strategies p_1..p_m and n_i samples from each,
//   multi-sample:  F = sum_i (1/n_i) sum_j w_i(X_ij) f(X_ij) / p_i(X_ij)                 (eq. 9.3)
//   one-sample:    pick strategy i with probability c_i, draw X ~ p_i,
//                  F = w_i(X) f(X) / (c_i p_i(X))
// Both are unbiased whenever sum_i w_i(x) = 1 where f(x) != 0, and w_i(x) = 0 where p_i(x) = 0.
// The heuristics (the lecture's slide 6, "Other weighting heuristics"; docs/analytic-oracles.md
// § A.11) are functions of q_k = n_k p_k(x) (multi-sample) or q_k = c_k p_k(x) (one-sample):
//   balance  w_i = q_i / sum_k q_k                                   (Veach 1997, eq. 9.4)
//   power    w_i = q_i^beta / sum_k q_k^beta                          (9.2.4, beta = 2 recommended)
//   cutoff   w_i = 0 if q_i < alpha q_max, else q_i / sum_{q_k >= alpha q_max} q_k
//   maximum  w_i = 1 if q_i = q_max, else 0 (ties share the weight)
// A tie is r_k = q_k / q_max >= 1 - rule.tie (relative, common/mis/mis.hpp "Ties"): two strategies that
// evaluate the same pdfs with different rounding then still rank them alike; cutoff's threshold
// is alpha (1 - tie), so that alpha = 1 is the maximum heuristic.
// The renderer's version is common/mis/mis.hpp (float); this is the same rule in double, written out.
#pragma once

#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include "chapters/00_monte_carlo/estimators.hpp"
#include "common/mis/mis.hpp"

namespace ris::ch00 {

// Exercise mis_weights. The weight of strategy i at one sample, from q[k] = n_k p_k(x) (or c_k
// p_k(x)) of every strategy. Everything is computed on the ratios r_k = q_k / q_max in [0, 1], so
// q^beta never overflows.
inline double mis_weight(const MisParams& rule, int i, std::span<const double> q) {
  // BEGIN EXERCISE mis_weights
  double q_max = 0;
  for (double qk : q) q_max = std::max(q_max, qk);
  if (q[i] == 0) return 0;  // strategy i cannot produce this sample
  const double r_i = q[i] / q_max;
  double sum = 0;
  switch (rule.heuristic) {
    case Heuristic::Balance:
      for (double qk : q) sum += qk / q_max;
      return r_i / sum;
    case Heuristic::Power:
      for (double qk : q) sum += std::pow(qk / q_max, double(rule.beta));
      return std::pow(r_i, double(rule.beta)) / sum;
    case Heuristic::Cutoff: {
      const double threshold = double(rule.alpha) * (1.0 - double(rule.tie));
      if (r_i < threshold) return 0;
      for (double qk : q)
        if (qk / q_max >= threshold) sum += qk / q_max;
      return r_i / sum;
    }
    case Heuristic::Maximum: {
      const double threshold = 1.0 - double(rule.tie);
      if (r_i < threshold) return 0;
      for (double qk : q) sum += (qk / q_max >= threshold) ? 1 : 0;
      return 1 / sum;
    }
  }
  return std::nan("");
  // END EXERCISE
}

// A-priori weights (the lecture's slide 4, "a-priori weighted integration"): the estimators of the
// strategies combined with constant weights w_i, sum w_i = 1, chosen before any sample is drawn:
//   F = sum_i w_i (1/n_i) sum_j f(X_ij) / p_i(X_ij).
// Unbiased for any such weights, since each strategy's estimator is. Its samples are independent,
// so Var[F] = sum_i w_i^2 V_i / n_i with V_i = integral f^2/p_i - I^2, and the weights that
// minimise it are w_i proportional to n_i / V_i ("weight inversely proportional to variance"):
// with n_i = n/2 each, Var = (2/n) V_1 V_2 / (V_1 + V_2). A constant weight cannot follow the
// integrand: where strategy 1 is poor its samples still count with w_1, which is what the
// a-posteriori weights of mis_weight (the balance heuristic, slide 5) repair.
template <typename X>
double a_priori_estimate(const Integrand<X>& f, std::span<const Strategy<X>> strategies,
                         std::span<const int> counts, std::span<const double> weights, Pcg32& rng) {
  double sum = 0;
  for (size_t i = 0; i < strategies.size(); ++i) {
    double strategy_sum = 0;
    for (int j = 0; j < counts[i]; ++j) {
      const X x = strategies[i].sample(rng);
      const double pdf = strategies[i].pdf(x);
      if (pdf > 0) strategy_sum += f(x) / pdf;
    }
    if (counts[i] > 0) sum += weights[i] * strategy_sum / counts[i];
  }
  return sum;
}

// Exercise mis_combination, part 1. Multi-sample MIS (Veach 1997, eq. 9.3): counts[i] samples from
// strategy i, each weighted by w_i(x) f(x) / (n_i p_i(x)), with the weights evaluated on q_k = n_k
// p_k(x).
template <typename X>
double mis_multi_sample_estimate(const Integrand<X>& f, std::span<const Strategy<X>> strategies,
                                 std::span<const int> counts, const MisParams& rule, Pcg32& rng) {
  // BEGIN EXERCISE mis_combination-1
  std::vector<double> q(strategies.size());
  double sum = 0;
  for (size_t i = 0; i < strategies.size(); ++i) {
    for (int j = 0; j < counts[i]; ++j) {
      const X x = strategies[i].sample(rng);
      for (size_t k = 0; k < strategies.size(); ++k) q[k] = counts[k] * strategies[k].pdf(x);
      const double w = mis_weight(rule, static_cast<int>(i), q);
      sum += w * f(x) / q[i];
    }
  }
  return sum;
  // END EXERCISE
}

// Exercise mis_combination, part 2. One-sample MIS (Veach 1997, 9.2.4), n times: strategy i is
// chosen with probability c[i], and the weights are evaluated on q_k = c_k p_k(x). With the balance
// heuristic this is sampling the mixture sum_k c_k p_k, the optimal weighting in the one-sample
// model (Veach 1997, Theorem 9.5).
template <typename X>
double mis_one_sample_estimate(const Integrand<X>& f, std::span<const Strategy<X>> strategies,
                               std::span<const double> c, const MisParams& rule, Pcg32& rng,
                               int n) {
  // BEGIN EXERCISE mis_combination-2
  std::vector<double> q(strategies.size());
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    const double u = rng.next_double();
    size_t i = 0;
    double cdf = c[0];
    while (i + 1 < strategies.size() && u >= cdf) cdf += c[++i];
    const X x = strategies[i].sample(rng);
    for (size_t k = 0; k < strategies.size(); ++k) q[k] = c[k] * strategies[k].pdf(x);
    sum += mis_weight(rule, static_cast<int>(i), q) * f(x) / q[i];
  }
  return sum / n;
  // END EXERCISE
}

}  // namespace ris::ch00
