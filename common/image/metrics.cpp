#include "common/image/metrics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ris {

ErrorMetrics compute_error(const Image& image, const Image& reference) {
  if (image.width() != reference.width() || image.height() != reference.height())
    throw std::invalid_argument("image is " + std::to_string(image.width()) + "x" +
                                std::to_string(image.height()) + " but the reference is " +
                                std::to_string(reference.width()) + "x" + std::to_string(reference.height()));
  ErrorMetrics m;
  double se = 0, rel = 0, ae = 0;
  size_t n = 0;
  for (size_t i = 0; i < image.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) {
      double a = image.pixels()[i][c], r = reference.pixels()[i][c];
      if (!std::isfinite(a) || !std::isfinite(r)) {
        ++m.nonfinite;
        continue;
      }
      double d = a - r;
      se += d * d;
      rel += d * d / (r * r + kRelMseEpsilon);
      ae += std::abs(d);
      ++n;
    }
  if (n > 0) {
    m.mse = se / n;
    m.relmse = rel / n;
    m.mae = ae / n;
  }
  m.rmse = std::sqrt(m.mse);
  return m;
}

double rmse(const Image& image, const Image& reference) { return compute_error(image, reference).rmse; }
double relmse(const Image& image, const Image& reference) { return compute_error(image, reference).relmse; }
double mae(const Image& image, const Image& reference) { return compute_error(image, reference).mae; }

}  // namespace ris
