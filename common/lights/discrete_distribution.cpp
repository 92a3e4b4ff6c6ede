// discrete_distribution: cdf inversion by binary search (pbrt-v4 PiecewiseConstant1D::Sample).
#include "common/lights/discrete_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "common/math.hpp"

namespace ris {

DiscreteDistribution::DiscreteDistribution(std::span<const float> weights) {
  for (size_t i = 0; i < weights.size(); ++i) {
    const float w = weights[i];
    if (!(w >= 0) || !std::isfinite(w))
      throw std::invalid_argument("DiscreteDistribution: weight " + std::to_string(i) + " is " +
                                  std::to_string(w) + "; weights must be finite and >= 0");
    total_ += w;
  }
  pmf_.assign(weights.size(), 0.0f);
  cdf_.assign(weights.size() + 1, 0.0);
  if (total_ == 0) return;
  size_t last_positive = 0;
  for (size_t i = 0; i < weights.size(); ++i) {
    pmf_[i] = static_cast<float>(weights[i] / total_);
    cdf_[i + 1] = cdf_[i] + weights[i] / total_;
    if (weights[i] > 0) last_positive = i;
  }
  // Exactly 1 from the last positive item on, so trailing zero weights keep an empty interval.
  std::fill(cdf_.begin() + static_cast<std::ptrdiff_t>(last_positive) + 1, cdf_.end(), 1.0);
}

int DiscreteDistribution::sample(float u, float* pmf, float* u_remapped) const {
  if (empty() || std::isnan(u)) {
    if (pmf) *pmf = 0;
    if (u_remapped) *u_remapped = u;
    return -1;
  }
  if (pmf_.size() == 1) {  // one item (one light): what the search below gives, without it
    if (pmf) *pmf = pmf_[0];
    if (u_remapped) *u_remapped = std::clamp(u, 0.0f, kOneMinusEpsilon);
    return 0;
  }
  // The first i with cdf[i + 1] > u: its interval [cdf[i], cdf[i + 1]) contains u and is not empty.
  // u is clamped below 1 so that the search always ends on the last positive item or before it.
  const double uu = std::clamp(static_cast<double>(u), 0.0, std::nextafter(1.0, 0.0));
  const auto it = std::upper_bound(cdf_.begin() + 1, cdf_.end(), uu);
  const size_t i = std::min(static_cast<size_t>(it - cdf_.begin()) - 1, pmf_.size() - 1);
  if (pmf) *pmf = pmf_[i];
  if (u_remapped) {
    const double width = cdf_[i + 1] - cdf_[i];
    *u_remapped = std::clamp(static_cast<float>((uu - cdf_[i]) / width), 0.0f, kOneMinusEpsilon);
  }
  return static_cast<int>(i);
}

float DiscreteDistribution::pmf(int i) const {
  if (i < 0 || static_cast<size_t>(i) >= pmf_.size()) return 0.0f;
  return pmf_[i];
}

}  // namespace ris
