// metrics: error of an image against a reference, averaged over every pixel and channel, in double.
//   MSE    = mean (a - r)^2,  RMSE = sqrt(MSE)
//   relMSE = mean (a - r)^2 / (r^2 + kRelMseEpsilon)   (Rousselle, Knaus, Zwicker 2011; the epsilon
//            keeps black reference pixels from dominating the mean; we use 0.01)
//   MAE    = mean |a - r|
// Pixels where either image is not finite are left out of the means and counted in `nonfinite`.
#pragma once

#include <cstddef>

#include "common/image/image.hpp"

namespace ris {

inline constexpr double kRelMseEpsilon = 1e-2;

struct ErrorMetrics {
  double mse = 0, rmse = 0, relmse = 0, mae = 0;
  size_t nonfinite = 0;  // values (pixel channels) left out because a or r was NaN or infinite
};

// Throws std::invalid_argument when the sizes differ.
ErrorMetrics compute_error(const Image& image, const Image& reference);
double rmse(const Image& image, const Image& reference);
double relmse(const Image& image, const Image& reference);
double mae(const Image& image, const Image& reference);

}  // namespace ris
