// film: where pixel samples accumulate. Per pixel, in double: the sample count and Welford's running
// mean and M2 per channel (Welford, Technometrics 4(3), 1962; pbrt-v4 VarianceEstimator), so the
// mean of 2^25 equal samples is exact and 1e7 samples do not drift (float would stall at 2^24).
// Non-finite samples (NaN or Inf in any channel) are counted, per pixel and in total, and kept out of
// the mean: the stats report them, they are never dropped silently.
//
// Light tracing splats into a separate buffer (made only for a film that asks for it: 168 bytes per
// pixel) at any film position from any thread. Each channel's splats are summed exactly
// (exact_sum.hpp: every finite float, from 2^-149 to the largest, any number of them), so the
// result is the same bits for any thread count and any order of the adds.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>

#include "common/image/exact_sum.hpp"
#include "common/image/image.hpp"

namespace ris {

// Welford's online mean and variance of values of type T (double, or DVec3 channel-wise).
template <typename T>
struct Welford {
  uint64_t count = 0;
  T mean = T(0.0), m2 = T(0.0);

  void add(const T& x) {
    ++count;
    T delta = x - mean;
    mean += delta / static_cast<double>(count);
    m2 += delta * (x - mean);
  }
  // Chan, Golub, LeVeque (1979): the statistics of the union of two sample sets.
  void merge(const Welford& o) {
    if (o.count == 0) return;
    uint64_t n = count + o.count;
    T delta = o.mean - mean;
    double wa = static_cast<double>(count) / n, wb = static_cast<double>(o.count) / n;
    mean = mean * wa + o.mean * wb;
    m2 += o.m2 + delta * delta * (static_cast<double>(count) * wb);
    count = n;
  }
  // The unbiased sample variance M2 / (n - 1); 0 for fewer than two samples.
  T variance() const { return count > 1 ? m2 / static_cast<double>(count - 1) : T(0.0); }
  // The variance of the mean, variance / n (the squared standard error).
  T variance_of_mean() const { return count > 1 ? variance() / static_cast<double>(count) : T(0.0); }
};

struct FilmPixel {
  Welford<DVec3> stats;
  uint64_t nonfinite = 0;
};

class Film {
 public:
  enum class Splats : bool { No, Yes };  // Yes: a splat buffer (light tracing)
  // The words of a pixel's splat sums: exact_sum's words of r, g and b, interleaved.
  static constexpr int kSplatWordsPerPixel = 3 * exact_sum::kWords;

  // Throws std::invalid_argument unless both sides are >= 1.
  Film(int width, int height, Splats splats = Splats::No);
  // The bytes a film of this size holds (for the memory estimate before a render).
  static double bytes(int width, int height, Splats splats);

  int width() const { return width_; }
  int height() const { return height_; }

  // One sample of pixel (x, y). Not synchronised: the render loop gives each pixel to one thread at
  // a time and adds its samples in sample order.
  void add_sample(int x, int y, const Rgb& L);
  // Adds L to the pixel containing continuous film position p (pixel (0,0) covers [0,1)^2), exactly.
  // Safe from any thread; positions off the film are ignored; a non-finite L is counted in
  // nonfinite_splats() and not added. Only on a film made with Splats::Yes (else std::logic_error).
  void splat(Vec2 p, const Rgb& L);

  const FilmPixel& pixel(int x, int y) const { return pixels_[index(x, y)]; }
  // Per pixel: the mean of its finite samples (black for a pixel without samples).
  Image mean_image() const;
  // Per pixel: the estimated variance of that mean, s^2 / n per channel.
  Image variance_of_mean_image() const;
  // The squared error the mean image is expected to have against its own expectation (its noise,
  // not its bias): the mean over pixels and channels of s^2 / n, in double. For independent samples
  // each s^2 / n is an unbiased estimate of Var[pixel mean], so this estimates E[MSE against the
  // converged image of the same estimator]; for stratified or QMC samples it overestimates it.
  // Empty when a pixel has fewer than two samples (no variance to estimate) or the film was made
  // with a splat buffer (light tracing: the image is the splat sums, whose noise the per-pixel
  // statistics of the returned samples do not describe).
  std::optional<double> noise_mse() const;
  // Per pixel: the splat sums (rounded to double) times `scale`, rounded to float. Light tracing
  // that traces one light path per pixel sample uses scale = width * height /
  // RenderResult::samples (1 / light paths per pixel).
  Image splat_image(double scale) const;
  bool has_splats() const { return any_splat_.load(std::memory_order_relaxed); }

  uint64_t samples() const;            // finite samples over all pixels
  uint64_t nonfinite_samples() const;  // non-finite samples over all pixels
  uint64_t nonfinite_splats() const { return nonfinite_splats_.load(std::memory_order_relaxed); }
  uint64_t min_pixel_samples() const;  // the fewest samples (finite or not) of any pixel

  void clear();

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  int width_, height_;
  std::unique_ptr<FilmPixel[]> pixels_;
  std::unique_ptr<std::atomic<int64_t>[]> splats_;  // kSplatWordsPerPixel per pixel, or none
  std::atomic<bool> any_splat_{false};
  std::atomic<uint64_t> nonfinite_splats_{0};
};

}  // namespace ris
