// runner: runs one estimator of an experiment and measures it: estimate, standard error, variance,
// time, and efficiency = 1 / (variance x seconds) (Veach 1997, 2.3: the efficiency of an
// estimator).
//
// The standard error is always taken from independent units of the estimator, so it is honest for
// every estimator: a unit is one sample for plain (importance) sampling, one sample per strategy
// for multi-sample MIS, and a whole batch of samples/batches samples for stratified patterns, whose
// samples are never independent (their spread among themselves says nothing about the error).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "chapters/00_monte_carlo/experiments.hpp"
#include "common/rng.hpp"

namespace ris::ch00 {

// Welford's running mean and sum of squared deviations (Knuth, TAOCP vol. 2, 4.2.2).
struct RunningStats {
  int64_t count = 0;
  double mean = 0, m2 = 0;
  void add(double v) {
    ++count;
    const double d = v - mean;
    mean += d / static_cast<double>(count);
    m2 += d * (v - mean);
  }
  double variance() const { return count > 1 ? m2 / static_cast<double>(count - 1) : std::nan(""); }
};

struct Result {
  std::string experiment, estimator, note;
  double exact = 0;
  double estimate = 0;
  double std_error = 0;            // sqrt(variance)
  double variance = 0;             // Var of the estimate, from the spread of independent units
  double variance_per_sample = 0;  // samples x variance: sigma^2 for independent samples
  int64_t samples = 0, units = 0;
  double seconds = 0;
  double efficiency = 0;         // 1 / (variance x seconds); inf when the variance is 0
  int64_t nonfinite = 0;         // units whose value was NaN or Inf (they stay in the mean)
  std::optional<double> sigma2;  // the closed form of variance_per_sample, where one exists
};

// FNV-1a, so that an estimator's random stream depends on its name, not on its place in the table.
inline uint64_t name_hash(std::string_view s) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  return h;
}

// The stream of one estimator: a pure function of (experiment, estimator, seed).
inline Pcg32 estimator_rng(const Experiment& ex, const EstimatorCase& c, uint64_t seed) {
  return Pcg32(hash_u64(name_hash(ex.name), name_hash(c.name), seed), hash_u64(seed, 0xc400ull));
}

// Runs about `samples` samples of `c` (a whole number of units; at least one) and measures them.
// The run is repeated `timing_runs` times with the same stream (so with the same result) and the
// fastest time is kept: other processes on the machine only ever add time.
inline Result run_estimator(const Experiment& ex, const EstimatorCase& c, int64_t samples,
                            int batches, uint64_t seed, int timing_runs = 1) {
  const int64_t unit = c.unit > 0 ? c.unit : std::max<int64_t>(1, samples / std::max(1, batches));
  const int64_t units = std::max<int64_t>(1, samples / unit);
  RunningStats stats;  // over the unit estimates
  int64_t nonfinite = 0;
  double seconds = std::numeric_limits<double>::infinity();
  for (int t = 0; t < std::max(1, timing_runs); ++t) {
    Pcg32 rng = estimator_rng(ex, c, seed);
    stats = RunningStats();
    nonfinite = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int64_t k = 0; k < units; ++k) {
      const double v = c.estimate(rng, static_cast<int>(unit));
      if (!std::isfinite(v)) ++nonfinite;
      stats.add(v);
    }
    seconds = std::min(
        seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }

  Result r;
  r.experiment = ex.name;
  r.estimator = c.name;
  r.note = c.note;
  r.exact = ex.exact;
  r.estimate = stats.mean;
  r.units = units;
  r.samples = units * unit;
  r.variance = stats.variance() / static_cast<double>(units);
  r.std_error = std::sqrt(r.variance);
  r.variance_per_sample = r.variance * static_cast<double>(r.samples);
  r.seconds = seconds;
  r.efficiency = 1 / (r.variance * seconds);
  r.nonfinite = nonfinite;
  r.sigma2 = c.sigma2;
  return r;
}

}  // namespace ris::ch00
