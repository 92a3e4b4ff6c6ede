// discrete_distribution: choosing one of n items with probability proportional to its weight, by
// inverting the cumulative distribution (pbrt-v4 PiecewiseConstant1D, discrete case). Lights are
// chosen this way, by power or uniformly (Veach 1997, 9.1; the lecture's slide 26,
// docs/lecture-map.md).
//
// sample() returns an index whose pmf is > 0 (zero-weight items are never chosen) and can return
// the remapped u: the position of u inside the chosen item's cdf interval, again uniform in [0, 1),
// so one sample dimension serves both the choice and the item's own sampling.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace ris {

class DiscreteDistribution {
 public:
  DiscreteDistribution() = default;
  // Weights must be finite and >= 0; otherwise std::invalid_argument names the offending index.
  // All-zero (or no) weights give an empty distribution: sample() returns -1 with pmf 0.
  explicit DiscreteDistribution(std::span<const float> weights);

  // The item for u in [0, 1) (u outside is clamped); -1 when the distribution is empty or u is NaN.
  int sample(float u, float* pmf = nullptr, float* u_remapped = nullptr) const;
  // Probability of item i (0 for an index out of range or a zero weight).
  float pmf(int i) const;
  // Number of items (including zero-weight ones).
  size_t size() const { return pmf_.size(); }
  // Sum of the weights, in double.
  double total() const { return total_; }
  bool empty() const { return total_ == 0; }

 private:
  std::vector<float> pmf_;
  std::vector<double> cdf_;  // size() + 1 entries, cdf_[0] = 0, cdf_[size()] = 1
  double total_ = 0;
};

}  // namespace ris
