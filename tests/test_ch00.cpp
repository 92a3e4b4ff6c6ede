// Tests of chapter 00 (Monte Carlo integration): every estimator is unbiased, variances match their
// closed forms, poor pdfs really are worse, stratification converges at n^-1.5 and random sampling
// at n^-0.5, and the MIS weights and combinations behave as Veach 1997, ch. 9 says.
// Statistical tolerances are z-tests on the estimators' own standard errors, with fixed seeds.
#include <catch2/catch.hpp>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/00_monte_carlo/runner.hpp"
#include "common/mis/mis.hpp"

using namespace ris;
using namespace ris::ch00;

namespace {

constexpr double kZ00 = 4.5;  // two-sided z threshold of the mean checks added for the mutants

const Experiment& experiment(const std::vector<Experiment>& list, const std::string& name) {
  for (const Experiment& ex : list)
    if (ex.name == name) return ex;
  throw std::runtime_error("no experiment " + name);
}

const EstimatorCase& estimator(const Experiment& ex, const std::string& name) {
  for (const EstimatorCase& c : ex.estimators)
    if (c.name == name) return c;
  throw std::runtime_error("no estimator " + name + " in " + ex.name);
}

// The variance of one sample of an estimator, and the standard error of that variance estimate:
// Var[s^2] ~ (m4 - s^4) / N (the large-N sampling variance of the sample variance).
struct VarianceEstimate {
  double mean = 0, variance = 0, std_error = 0;
};

VarianceEstimate per_sample_variance(const Experiment& ex, const EstimatorCase& c, int units,
                                     uint64_t seed) {
  Pcg32 rng = estimator_rng(ex, c, seed);
  const int unit = c.unit > 0 ? c.unit : 1;
  std::vector<double> v(units);
  double mean = 0;
  for (double& x : v) {
    x = c.estimate(rng, unit);
    mean += x;
  }
  mean /= units;
  double m2 = 0, m4 = 0;
  for (double x : v) {
    const double d = (x - mean) * (x - mean);
    m2 += d;
    m4 += d * d;
  }
  m2 /= units - 1;
  m4 /= units;
  // A unit of k samples has k times the per-sample variance of an estimator with k samples.
  return {mean, m2 * unit, std::sqrt(std::max(0.0, m4 - m2 * m2) / units) * unit};
}

// The mean and per-call variance of draw(rng) over `runs` calls, as per_sample_variance gives them.
VarianceEstimate moments(const std::function<double(Pcg32&)>& draw, int runs, uint64_t seed) {
  Pcg32 rng(seed, 11);
  std::vector<double> v(runs);
  double mean = 0;
  for (double& x : v) mean += (x = draw(rng));
  mean /= runs;
  double m2 = 0, m4 = 0;
  for (double x : v) {
    const double d = (x - mean) * (x - mean);
    m2 += d;
    m4 += d * d;
  }
  m2 /= runs - 1;
  m4 /= runs;
  return {mean, m2, std::sqrt(std::max(0.0, m4 - m2 * m2) / runs)};
}

// Least-squares slope of log(y) over log(x).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// The log-log slope of the RMS error over n, fitted in kGroups independent groups of kRuns runs per
// n: its mean and the groups' standard error of that mean (the tolerance comes from repeated runs).
struct Slope {
  double mean, std_error;
};

Slope fitted_slope(const Estimator& estimate, double exact, const std::vector<int>& ns,
                   uint64_t seed) {
  const int kGroups = 8, kRuns = 128;
  RunningStats slopes;
  for (int g = 0; g < kGroups; ++g) {
    Pcg32 rng(seed + g, 7);
    std::vector<double> x, rmse;
    for (int n : ns) {
      double sum2 = 0;
      for (int k = 0; k < kRuns; ++k) sum2 += sqr(estimate(rng, n) - exact);
      x.push_back(n);
      rmse.push_back(std::sqrt(sum2 / kRuns));
    }
    slopes.add(log_log_slope(x, rmse));
  }
  return {slopes.mean, std::sqrt(slopes.variance() / kGroups)};
}

// Composite Simpson's rule on [a, b] with n (even) intervals: the independent, deterministic
// reference for variances that have no closed form.
double simpson(const std::function<double(double)>& g, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = g(a) + g(b);
  for (int k = 1; k < n; ++k) sum += g(a + k * h) * (k % 2 ? 4 : 2);
  return sum * h / 3;
}

// The exact variance of jittered stratification of e^x on [0,1] with n cells of width h = 1/n:
// sum_j h^2 Var[e^(jh + hU)] = h^2 [(e^2h - 1)/(2h) - ((e^h - 1)/h)^2] sum_j e^(2jh).
double stratified_exp_variance(int n) {
  const double h = 1.0 / n;
  const double cell = std::expm1(2 * h) / (2 * h) - std::pow(std::expm1(h) / h, 2);
  const double sum = std::expm1(2.0) / std::expm1(2 * h);
  return h * h * cell * sum;
}

}  // namespace

// A tag [ex_NAME] names the exercise region (docs/exercises.md) whose stub alone makes the test
// fail: `ctest -L ex_mis_weights` runs that exercise's tests. This first test has no such tag: it
// fails when any ch00 region is stubbed.
TEST_CASE("every ch00 estimator is unbiased within 4 standard errors",
          "[analytic][exercise][ch00]") {
  for (const Experiment& ex : make_experiments()) {
    for (const EstimatorCase& c : ex.estimators) {
      const Result r = run_estimator(ex, c, 1 << 16, 64, 7);
      INFO(ex.name << " / " << c.name << ": estimate " << r.estimate << " exact " << r.exact
                   << " std_error " << r.std_error);
      CHECK(r.nonfinite == 0);
      REQUIRE(r.std_error > 0);
      CHECK(std::abs(r.estimate - r.exact) < 4 * r.std_error);
      CHECK(r.samples >= (1 << 16) - 64);
    }
  }
}

TEST_CASE("per-sample variances match their closed forms",
          "[analytic][exercise][ch00][ex_importance_sampling]") {
  int checked = 0;
  for (const Experiment& ex : make_experiments()) {
    for (const EstimatorCase& c : ex.estimators) {
      if (!c.sigma2) continue;
      const VarianceEstimate v = per_sample_variance(ex, c, 1 << 18, 11);
      INFO(ex.name << " / " << c.name << ": variance " << v.variance << " +- " << v.std_error
                   << ", closed form " << *c.sigma2);
      CHECK(std::abs(v.variance - *c.sigma2) < 5 * v.std_error);
      ++checked;
    }
  }
  CHECK(checked >= 18);
  // The textbook example, spelled out: uniform sampling of x^2 on [0,1] has variance 4/45.
  const auto list = make_experiments();
  CHECK(*estimator(experiment(list, "quadratic"), "uniform").sigma2 == Approx(4.0 / 45));
}

TEST_CASE("importance sampling x squared with p equal 2x",
          "[analytic][exercise][ch00][ex_importance_sampling]") {
  // f/p = x/2 with x ~ 2x: mean 1/3, variance E[x^2/4] - 1/9 = 1/8 - 1/9 = 1/72.
  Integrand<double> f = [](const double& x) { return x * x; };
  const Strategy<double> p = linear_ramp_pdf();
  Pcg32 rng(3, 4);
  const int kRuns = 4000, kN = 64;
  RunningStats s;
  for (int k = 0; k < kRuns; ++k) s.add(importance_estimate(f, p, rng, kN));
  const double mean = s.mean, var = s.variance();
  CHECK(std::abs(mean - 1.0 / 3) < 4 * std::sqrt(var / kRuns));
  // Var[F_n] = (1/72)/n; the sample variance of 4000 near-normal values is good to ~2.2%.
  CHECK(var * kN == Approx(1.0 / 72).epsilon(0.12));
}

TEST_CASE("a poor pdf has the larger variance", "[analytic][ch00]") {
  const auto list = make_experiments();
  auto larger = [&](const std::string& ex_name, const std::string& worse,
                    const std::string& better) {
    const Experiment& ex = experiment(list, ex_name);
    const VarianceEstimate a = per_sample_variance(ex, estimator(ex, worse), 1 << 17, 5);
    const VarianceEstimate b = per_sample_variance(ex, estimator(ex, better), 1 << 17, 5);
    INFO(ex_name << ": " << worse << " " << a.variance << " vs " << better << " " << b.variance);
    CHECK(a.variance - b.variance > 4 * std::hypot(a.std_error, b.std_error));
  };
  larger("quadratic", "importance_poor", "uniform");
  larger("quadratic", "uniform", "importance_good");
  larger("glossy_lobe", "uniform_sphere", "uniform_hemisphere");
  larger("glossy_lobe", "uniform_hemisphere", "cosine");
  larger("glossy_lobe", "cosine", "lobe_m26");
  larger("glossy_lobe", "lobe_m26", "lobe_m16");
  larger("infinite_domain", "pareto_a0.5", "pareto_a1");
  larger("infinite_domain", "pareto_a1", "pareto_a1.5");
  larger("two_peaks", "sample_h", "sample_g");
}

TEST_CASE("stratified variance of e to the x matches its closed form",
          "[analytic][exercise][ch00][ex_stratified_sampling-1]") {
  Integrand<double> f = [](const double& x) { return std::exp(x); };
  Pcg32 rng(21, 22);
  for (int n : {4, 16, 64, 256}) {
    const int kRuns = 20000;
    RunningStats s;
    for (int k = 0; k < kRuns; ++k) s.add(stratified_estimate_1d(f, 0, 1, rng, n));
    const double mean = s.mean, var = s.variance(), exact = stratified_exp_variance(n);
    INFO("n = " << n << ": variance " << var << ", closed form " << exact);
    CHECK(std::abs(mean - (std::exp(1.0) - 1)) < 4 * std::sqrt(var / kRuns));
    // The estimate is a sum of n independent cell terms, nearly normal: Var[s^2] = 2 s^4/(R - 1).
    CHECK(std::abs(var - exact) < 5 * exact * std::sqrt(2.0 / (kRuns - 1)));
  }
}

TEST_CASE("stratified error falls like n to the -1.5 and random like n to the -0.5",
          "[analytic][ch00]") {
  Integrand<double> f = [](const double& x) { return std::exp(x); };
  const Strategy<double> uniform = uniform_interval(0, 1);
  const double exact = std::exp(1.0) - 1;
  const std::vector<int> ns = {64, 128, 256, 512, 1024, 2048, 4096};
  const Slope strat = fitted_slope(
      [&](Pcg32& rng, int n) { return stratified_estimate_1d(f, 0, 1, rng, n); }, exact, ns, 100);
  const Slope rand = fitted_slope(
      [&](Pcg32& rng, int n) { return importance_estimate(f, uniform, rng, n); }, exact, ns, 200);
  // The slope the closed form predicts over the same n (-1.5 up to O(1/n) terms).
  std::vector<double> x(ns.begin(), ns.end()), rmse_exact;
  for (int n : ns) rmse_exact.push_back(std::sqrt(stratified_exp_variance(n)));
  const double predicted = log_log_slope(x, rmse_exact);
  CHECK(predicted == Approx(-1.5).margin(0.005));
  INFO("stratified slope " << strat.mean << " +- " << strat.std_error << " (predicted " << predicted
                           << "), random " << rand.mean << " +- " << rand.std_error);
  CHECK(std::abs(strat.mean - predicted) < 5 * strat.std_error);
  CHECK(std::abs(rand.mean + 0.5) < 5 * rand.std_error);
  CHECK(strat.mean < rand.mean - 0.9);
}

TEST_CASE("stratified error in 2D falls like n to the -1 and across an edge like n to the -0.75",
          "[analytic][exercise][ch00][ex_stratified_sampling-2]") {
  // Jittered strata in 2D: Var ~ n^-(1 + 2/d) = n^-2 for a smooth integrand; for an indicator only
  // the ~sqrt(n) cells on the edge vary, Var ~ n^-1.5 (Veach 1997, 2.5.3; Mitchell 1996).
  const auto list = make_experiments();
  const std::vector<int> ns = {64, 256, 1024, 4096, 16384};
  const Experiment& smooth = experiment(list, "gaussian_2d");
  const Experiment& edge = experiment(list, "disk");
  const Slope s = fitted_slope(estimator(smooth, "stratified").estimate, smooth.exact, ns, 300);
  const Slope e = fitted_slope(estimator(edge, "stratified").estimate, edge.exact, ns, 400);
  INFO("smooth " << s.mean << " +- " << s.std_error << ", edge " << e.mean << " +- "
                 << e.std_error);
  CHECK(std::abs(s.mean + 1.0) < 5 * s.std_error);
  CHECK(std::abs(e.mean + 0.75) < 5 * e.std_error);
}

TEST_CASE("2D stratified sampling is unbiased on grids that are not square",
          "[analytic][exercise][ch00][ex_stratified_sampling-2]") {
  // f(x, y) = x y on [0, 1] x [0, 2] integrates to 1. n = 6, 12 and 7 give the grids 2 x 3, 3 x 4
  // and 1 x 7: a cell's height taken from the wrong count, or one random number for both
  // coordinates (a sample on the cell's diagonal, where x y has its largest mean), is biased.
  const Integrand<glm::dvec2> f = [](const glm::dvec2& p) { return p.x * p.y; };
  for (int n : {6, 12, 7}) {
    const VarianceEstimate m = moments(
        [&](Pcg32& rng) { return stratified_estimate_2d(f, glm::dvec2(0, 0), glm::dvec2(1, 2), rng, n); },
        20000, 40 + n);
    const double se = std::sqrt(m.variance / 20000);
    INFO("n = " << n << ": mean " << m.mean << " +- " << se);
    CHECK(std::abs(m.mean - 1) < 4.5 * se);
    CHECK(se < 0.002);  // the test can fail: the diagonal's bias is 0.06 at n = 6
  }
}

TEST_CASE("chapter MIS weights agree with common mis and sum to one",
          "[unit][exercise][ch00][ex_mis_weights]") {
  Pcg32 rng(9, 9);
  std::vector<MisParams> rules = {{Heuristic::Balance},
                                  {Heuristic::Power, 2.0f},
                                  {Heuristic::Power, 3.0f},
                                  {Heuristic::Cutoff, 2.0f, 0.1f},
                                  {Heuristic::Cutoff, 2.0f, 0.3f},
                                  {Heuristic::Maximum}};
  for (int trial = 0; trial < 2000; ++trial) {
    const int m = 2 + trial % 3;
    std::vector<double> q(m);
    std::vector<float> qf(m);
    for (int k = 0; k < m; ++k) {
      // Magnitudes over many decades, and some strategies that cannot produce the sample.
      q[k] = (rng.next_u32() % 7 == 0) ? 0.0 : std::exp(20 * (rng.next_double() - 0.5));
      qf[k] = static_cast<float>(q[k]);
      q[k] = qf[k];
    }
    if (std::all_of(q.begin(), q.end(), [](double v) { return v == 0; })) continue;
    for (const MisParams& rule : rules) {
      double sum = 0;
      for (int i = 0; i < m; ++i) {
        const double w = ch00::mis_weight(rule, i, q);
        INFO("heuristic " << heuristic_name(rule.heuristic) << " i " << i << " q " << q[i]);
        REQUIRE(std::isfinite(w));
        CHECK(w >= 0);
        if (q[i] == 0) CHECK(w == 0);
        CHECK(w == Approx(ris::mis_weight(rule, i, qf)).margin(2e-6));
        sum += w;
      }
      CHECK(sum == Approx(1.0).epsilon(1e-12));
    }
  }
  // Ties share the maximum; q far beyond float (q^beta would overflow or underflow a double
  // unless it is computed on the ratios to q_max) keeps the weights of the ratios.
  const MisParams maximum{Heuristic::Maximum}, balance{Heuristic::Balance},
      power{Heuristic::Power, 2.0f};
  const double tie[] = {1, 1}, three[] = {2, 2, 1}, huge[] = {1e200, 2e200},
               tiny[] = {1e-200, 3e-200};
  CHECK(ch00::mis_weight(maximum, 0, tie) == Approx(0.5));
  CHECK(ch00::mis_weight(maximum, 1, three) == Approx(0.5));
  CHECK(ch00::mis_weight(maximum, 2, three) == 0);
  CHECK(ch00::mis_weight(balance, 0, huge) == Approx(1.0 / 3));
  CHECK(ch00::mis_weight(power, 1, huge) == Approx(0.8));
  CHECK(ch00::mis_weight(balance, 1, tiny) == Approx(0.75));
  CHECK(ch00::mis_weight(power, 0, tiny) == Approx(0.1));
}

TEST_CASE("MIS beats both strategies and balance is best in the one-sample model",
          "[analytic][exercise][ch00][ex_mis_combination]") {
  const auto list = make_experiments();
  const Experiment& multi = experiment(list, "two_peaks");
  const Experiment& one = experiment(list, "two_peaks_one_sample");
  const int kUnits = 1 << 17;
  // Sampling g or h alone: the per-sample variance integral f^2 / p - I^2 by Simpson's rule (as in
  // "MIS variances match numerical quadrature"), so this test needs only the MIS estimators.
  const Mixture peak_1 = peak_g(), peak_2 = peak_h();
  const auto alone = [&](const Mixture& p) {
    return simpson(
               [&](double x) {
                 const double f = mixture_density(peak_1, x) * mixture_density(peak_2, x);
                 return f * f / mixture_density(p, x);
               },
               -12, 12, 100000) -
           multi.exact * multi.exact;
  };
  const double g = alone(peak_1), h = alone(peak_2);
  const VarianceEstimate bal =
      per_sample_variance(multi, estimator(multi, "mis_balance"), kUnits, 3);
  INFO("per sample: g " << g << ", h " << h << ", balance " << bal.variance << " +- "
                        << bal.std_error);
  CHECK(std::abs(bal.mean - multi.exact) < 4 * std::sqrt(bal.variance / 2 / kUnits));
  CHECK(g - bal.variance > 4 * bal.std_error);
  CHECK(h - bal.variance > 4 * bal.std_error);

  // Veach 1997, Theorem 9.2: Var[balance] - Var[other] <= (1/min n_i - 1/sum n_i) mu^2 for one unit
  // (n_i = 1): mu^2 / 2. Per sample (two per unit) that is mu^2.
  const double bound = multi.exact * multi.exact;
  for (const EstimatorCase& c : multi.estimators) {
    if (c.unit != 2 || c.name == "mis_balance") continue;
    const VarianceEstimate o = per_sample_variance(multi, c, kUnits, 3);
    INFO(c.name << " " << o.variance << " vs balance " << bal.variance);
    CHECK(bal.variance - o.variance < bound + 4 * std::hypot(bal.std_error, o.std_error));
  }
  // Veach 1997, Theorem 9.5: in the one-sample model the balance heuristic has the least variance.
  const VarianceEstimate bal1 = per_sample_variance(one, estimator(one, "mis1_balance"), kUnits, 4);
  for (const EstimatorCase& c : one.estimators) {
    if (c.name == "mis1_balance") continue;
    const VarianceEstimate o = per_sample_variance(one, c, kUnits, 4);
    INFO(c.name << " " << o.variance << " vs balance " << bal1.variance);
    CHECK(bal1.variance - o.variance < 4 * std::hypot(bal1.std_error, o.std_error));
  }
}

TEST_CASE("a-priori weights have variance w_g^2 V_g + w_h^2 V_h and are best inversely to the variances",
          "[analytic][ch00]") {
  // The lecture's slide 4: two unbiased estimators combined with constant weights w_g + w_h = 1.
  // V_g, V_h are computed here by Simpson quadrature, independently of the closed forms of
  // experiments.hpp (mixture_triple_product_integral).
  const auto list = make_experiments();
  const Experiment& ex = experiment(list, "two_peaks");
  const Mixture g = peak_g(), h = peak_h();
  auto f = [&](double x) { return mixture_density(g, x) * mixture_density(h, x); };
  const double I = ex.exact;
  const double v_g = simpson([&](double x) { return f(x) * f(x) / mixture_density(g, x); }, -12, 12,
                             100000) - I * I;
  const double v_h = simpson([&](double x) { return f(x) * f(x) / mixture_density(h, x); }, -12, 12,
                             100000) - I * I;
  CHECK(*estimator(ex, "sample_g").sigma2 == Approx(v_g).epsilon(1e-9));
  CHECK(*estimator(ex, "sample_h").sigma2 == Approx(v_h).epsilon(1e-9));
  const double w_opt = v_h / (v_g + v_h);
  CHECK(*estimator(ex, "a_priori_equal").sigma2 == Approx(0.5 * (v_g + v_h)).epsilon(1e-9));
  CHECK(*estimator(ex, "a_priori_inverse_variance").sigma2 ==
        Approx(2 * v_g * v_h / (v_g + v_h)).epsilon(1e-9));

  // Measured: the variance of constant weights w against 2 (w^2 V_g + (1 - w)^2 V_h) per sample,
  // for the optimum and for weights 0.15 to either side of it, which must be worse. All three use
  // the same samples (one name, one seed: common random numbers), so their differences are far
  // more precise than the standard errors, which treat them as independent.
  const std::vector<Strategy<double>> both = {mixture_pdf(g), mixture_pdf(h)};
  const Integrand<double> fi = f;
  auto measured = [&](double w_g, uint64_t seed) {
    const EstimatorCase c{"a_priori_w", "",
                          [&, w_g](Pcg32& rng, int n) {
                            const int counts[2] = {n / 2, n - n / 2};
                            const double weights[2] = {w_g, 1 - w_g};
                            return a_priori_estimate<double>(fi, both, counts, weights, rng);
                          },
                          2, std::nullopt};
    return per_sample_variance(ex, c, 1 << 17, seed);
  };
  const VarianceEstimate best = measured(w_opt, 21);
  INFO("w_g* = " << w_opt << ": variance " << best.variance << " +- " << best.std_error
                 << ", closed form " << 2 * v_g * v_h / (v_g + v_h));
  CHECK(std::abs(best.mean - I) < 4 * std::sqrt(best.variance / 2 / (1 << 17)));
  CHECK(std::abs(best.variance - 2 * v_g * v_h / (v_g + v_h)) < 5 * best.std_error);
  for (double dw : {-0.15, 0.15}) {
    const double w = w_opt + dw;
    const VarianceEstimate other = measured(w, 21);
    const double closed = 2 * (w * w * v_g + (1 - w) * (1 - w) * v_h);
    INFO("w_g = " << w << ": variance " << other.variance << " +- " << other.std_error
                  << ", closed form " << closed);
    CHECK(std::abs(other.variance - closed) < 5 * other.std_error);
    CHECK(other.variance - best.variance > 4 * std::hypot(other.std_error, best.std_error));
  }

  // A-posteriori weights (slide 5) beat the best constant ones: the balance heuristic follows
  // the integrand, a constant weight cannot.
  const VarianceEstimate bal = per_sample_variance(ex, estimator(ex, "mis_balance"), 1 << 17, 23);
  INFO("balance " << bal.variance << " +- " << bal.std_error);
  CHECK(best.variance - bal.variance > 4 * std::hypot(best.std_error, bal.std_error));
}

TEST_CASE("MIS variances match numerical quadrature",
          "[analytic][exercise][ch00][ex_mis_combination]") {
  // Per sample, with q_k = n_k p_k (multi-sample, one sample of each per unit: n_k = 1) or c_k p_k:
  //   multi-sample  2 sum_i [ integral w_i^2 f^2 / p_i - (integral w_i f)^2 ]   (two samples a
  //   unit) one-sample    integral sum_i w_i^2 f^2 / (c_i p_i) - I^2
  // evaluated by Simpson's rule on [-12, 12], where the peaks' tails are far below double
  // precision.
  const auto list = make_experiments();
  const Experiment& multi = experiment(list, "two_peaks");
  const Experiment& one = experiment(list, "two_peaks_one_sample");
  const Mixture g = peak_g(), h = peak_h();
  auto density = [&](int i, double x) { return mixture_density(i == 0 ? g : h, x); };
  const double a = -12, b = 12, exact = multi.exact;
  const int kIntervals = 100000;
  for (const NamedRule& r : heuristics_side_by_side()) {
    // The weights of common/mis/mis.hpp (not the exercise's own): the prediction is independent.
    auto weight = [&](int i, double x, double c) {
      const float q[2] = {float(c * density(0, x)), float(c * density(1, x))};
      return double(ris::mis_weight(r.rule, i, q));
    };
    double predicted_multi = 0;
    for (int i = 0; i < 2; ++i) {
      const double second = simpson(
          [&](double x) {
            const double wf = weight(i, x, 1) * density(0, x) * density(1, x);
            return wf * wf / density(i, x);
          },
          a, b, kIntervals);
      const double first =
          simpson([&](double x) { return weight(i, x, 1) * density(0, x) * density(1, x); }, a, b,
                  kIntervals);
      predicted_multi += 2 * (second - first * first);
    }
    const double predicted_one = simpson(
                                     [&](double x) {
                                       const double f = density(0, x) * density(1, x);
                                       double sum = 0;
                                       for (int i = 0; i < 2; ++i)
                                         sum += sqr(weight(i, x, 0.5) * f) / (0.5 * density(i, x));
                                       return sum;
                                     },
                                     a, b, kIntervals) -
                                 exact * exact;
    const VarianceEstimate vm =
        per_sample_variance(multi, estimator(multi, "mis_" + r.name), 1 << 17, 8);
    const VarianceEstimate vo =
        per_sample_variance(one, estimator(one, "mis1_" + r.name), 1 << 17, 8);
    INFO(r.name << ": multi-sample " << vm.variance << " +- " << vm.std_error << " vs quadrature "
                << predicted_multi << "; one-sample " << vo.variance << " +- " << vo.std_error
                << " vs " << predicted_one);
    CHECK(std::abs(vm.variance - predicted_multi) < 5 * vm.std_error);
    CHECK(std::abs(vo.variance - predicted_one) < 5 * vo.std_error);
  }
}

TEST_CASE("MIS with unequal counts and choice probabilities matches its quadrature",
          "[analytic][exercise][ch00][ex_mis_combination]") {
  // The two peaks with n = (1, 3) samples of g and h (multi-sample, q_k = n_k p_k) and with the
  // choice probabilities c = (1/4, 3/4) (one-sample, q_k = c_k p_k), where a count or probability
  // that is forgotten, or weights on the pdfs alone, change the mean or the variance. Per call:
  //   multi-sample  sum_i (1/n_i) [ integral w_i^2 f^2 / p_i - (integral w_i f)^2 ]
  //   one-sample    integral sum_i w_i^2 f^2 / (c_i p_i) - I^2      (one sample a call)
  // by Simpson's rule with the weights of common/mis/mis.hpp.
  const Mixture g = peak_g(), h = peak_h();
  const std::vector<Strategy<double>> both = {mixture_pdf(g), mixture_pdf(h)};
  const Integrand<double> f = [&](const double& x) { return mixture_density(g, x) * mixture_density(h, x); };
  auto density = [&](int i, double x) { return mixture_density(i == 0 ? g : h, x); };
  const double exact = mixture_product_integral(g, h);
  const int counts[2] = {1, 3};
  const double c[2] = {0.25, 0.75};
  const int kRuns = 1 << 17, kIntervals = 100000;
  for (const MisParams& rule : {MisParams{Heuristic::Balance}, MisParams{Heuristic::Power, 2.0f}}) {
    auto weight = [&](int i, double x, const double* scale) {
      const float q[2] = {float(scale[0] * density(0, x)), float(scale[1] * density(1, x))};
      return double(ris::mis_weight(rule, i, q));
    };
    const double n_scale[2] = {double(counts[0]), double(counts[1])};
    double predicted_multi = 0, predicted_one = -exact * exact;
    for (int i = 0; i < 2; ++i) {
      const double second = simpson(
          [&](double x) { return sqr(weight(i, x, n_scale) * f(x)) / density(i, x); }, -12, 12, kIntervals);
      const double first = simpson([&](double x) { return weight(i, x, n_scale) * f(x); }, -12, 12, kIntervals);
      predicted_multi += (second - first * first) / counts[i];
      predicted_one += simpson(
          [&](double x) { return sqr(weight(i, x, c) * f(x)) / (c[i] * density(i, x)); }, -12, 12, kIntervals);
    }
    const VarianceEstimate vm = moments(
        [&](Pcg32& rng) { return mis_multi_sample_estimate<double>(f, both, counts, rule, rng); }, kRuns, 5);
    const VarianceEstimate vo = moments(
        [&](Pcg32& rng) { return mis_one_sample_estimate<double>(f, both, c, rule, rng, 1); }, kRuns, 6);
    INFO(heuristic_name(rule.heuristic) << ": multi-sample mean " << vm.mean << " variance " << vm.variance
                                        << " +- " << vm.std_error << " vs " << predicted_multi
                                        << "; one-sample mean " << vo.mean << " variance " << vo.variance
                                        << " +- " << vo.std_error << " vs " << predicted_one << "; exact " << exact);
    CHECK(std::abs(vm.mean - exact) < kZ00 * std::sqrt(vm.variance / kRuns));
    CHECK(std::abs(vo.mean - exact) < kZ00 * std::sqrt(vo.variance / kRuns));
    CHECK(std::abs(vm.variance - predicted_multi) < 5 * vm.std_error);
    CHECK(std::abs(vo.variance - predicted_one) < 5 * vo.std_error);
  }
}

TEST_CASE("the ch00 table is a pure function of the seed", "[unit][ch00]") {
  const auto list = make_experiments();
  for (const Experiment& ex : list) {
    const EstimatorCase& c = ex.estimators.back();
    const Result a = run_estimator(ex, c, 4096, 16, 5), b = run_estimator(ex, c, 4096, 16, 5);
    const Result d = run_estimator(ex, c, 4096, 16, 6);
    CHECK(a.estimate == b.estimate);
    CHECK(a.std_error == b.std_error);
    CHECK(a.estimate != d.estimate);
  }
}

TEST_CASE("ch00_monte_carlo writes the stats JSON and rejects bad options", "[unit][ch00]") {
  const std::string bin = std::string(RIS_BIN_DIR) + "/ch00_monte_carlo";
  const std::string stats = std::string(RIS_TEST_OUTPUT_DIR) + "/ch00_stats.json";
  std::remove(stats.c_str());
  const std::string run = bin + " --experiment quadratic --samples 4096 --seed 3 --stats " + stats +
                          " > " + RIS_TEST_OUTPUT_DIR + "/ch00_table.txt";
  REQUIRE(std::system(run.c_str()) == 0);
  std::ifstream in(stats);
  REQUIRE(in);
  std::stringstream text;
  text << in.rdbuf();
  for (const char* key :
       {"\"experiments\"", "\"name\": \"quadratic\"", "\"estimator\": \"uniform\"", "\"exact\"",
        "\"estimate\"", "\"std_error\"", "\"variance\"", "\"samples\": 4096", "\"seconds\"",
        "\"efficiency\""})
    CHECK(text.str().find(key) != std::string::npos);
  const std::string bad = bin + " --experiment nonsense 2> /dev/null";
  const int status = std::system(bad.c_str());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  const std::string bad_samples = bin + " --samples 0 2> /dev/null";
  CHECK(WEXITSTATUS(std::system(bad_samples.c_str())) == 2);
  // An unwritable --stats is refused before any work (exit 2), not after the whole table (exit 1).
  const std::string stats_dir = bin + " --stats " + std::string(RIS_TEST_OUTPUT_DIR) + " > /dev/null 2> /dev/null";
  CHECK(WEXITSTATUS(std::system(stats_dir.c_str())) == 2);
}
