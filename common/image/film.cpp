#include "common/image/film.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace ris {

Film::Film(int width, int height, Splats splats) : width_(width), height_(height) {
  if (width < 1 || height < 1)
    throw std::invalid_argument("film size " + std::to_string(width) + "x" + std::to_string(height));
  size_t n = static_cast<size_t>(width) * height;
  pixels_ = std::make_unique<FilmPixel[]>(n);
  if (splats == Splats::Yes) splats_ = std::make_unique<std::atomic<int64_t>[]>(kSplatWordsPerPixel * n);
  clear();
}

double Film::bytes(int width, int height, Splats splats) {
  const double per_pixel =
      sizeof(FilmPixel) + (splats == Splats::Yes ? kSplatWordsPerPixel * sizeof(std::atomic<int64_t>) : 0);
  return per_pixel * width * height;
}

void Film::clear() {
  size_t n = static_cast<size_t>(width_) * height_;
  for (size_t i = 0; i < n; ++i) pixels_[i] = FilmPixel{};
  if (splats_)
    for (size_t i = 0; i < kSplatWordsPerPixel * n; ++i) splats_[i].store(0, std::memory_order_relaxed);
  any_splat_ = false;
  nonfinite_splats_ = 0;
}

void Film::add_sample(int x, int y, const Rgb& L) {
  FilmPixel& p = pixels_[index(x, y)];
  if (!is_finite(L)) {
    ++p.nonfinite;
    return;
  }
  p.stats.add(DVec3(L));
}

void Film::splat(Vec2 pos, const Rgb& L) {
  if (!splats_) throw std::logic_error("Film::splat: the film was made without a splat buffer");
  if (!(pos.x >= 0 && pos.y >= 0 && pos.x < width_ && pos.y < height_)) return;
  if (!is_finite(L)) {
    nonfinite_splats_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  int x = std::min(static_cast<int>(pos.x), width_ - 1), y = std::min(static_cast<int>(pos.y), height_ - 1);
  std::atomic<int64_t>* words = &splats_[kSplatWordsPerPixel * index(x, y)];
  for (int c = 0; c < 3; ++c) exact_sum::add(words + c, 3, L[c]);
  if (!any_splat_.load(std::memory_order_relaxed)) any_splat_.store(true, std::memory_order_relaxed);
}

Image Film::mean_image() const {
  Image image(width_, height_);
  for (size_t i = 0; i < image.pixel_count(); ++i) image.pixels()[i] = Rgb(pixels_[i].stats.mean);
  return image;
}

Image Film::variance_of_mean_image() const {
  Image image(width_, height_);
  for (size_t i = 0; i < image.pixel_count(); ++i)
    image.pixels()[i] = Rgb(pixels_[i].stats.variance_of_mean());
  return image;
}

std::optional<double> Film::noise_mse() const {
  if (splats_) return std::nullopt;
  const size_t n = static_cast<size_t>(width_) * height_;
  double sum = 0;
  for (size_t i = 0; i < n; ++i) {
    const Welford<DVec3>& w = pixels_[i].stats;
    if (w.count < 2) return std::nullopt;
    const DVec3 v = w.variance_of_mean();
    sum += v.x + v.y + v.z;
  }
  return sum / (3.0 * static_cast<double>(n));
}

Image Film::splat_image(double scale) const {
  Image image(width_, height_);
  if (!splats_) return image;
  for (size_t i = 0; i < image.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c)
      image.pixels()[i][c] =
          static_cast<float>(exact_sum::value(&splats_[kSplatWordsPerPixel * i + c], 3) * scale);
  return image;
}

uint64_t Film::samples() const {
  uint64_t n = 0;
  for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) n += pixels_[i].stats.count;
  return n;
}

uint64_t Film::nonfinite_samples() const {
  uint64_t n = 0;
  for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i) n += pixels_[i].nonfinite;
  return n;
}

uint64_t Film::min_pixel_samples() const {
  uint64_t m = std::numeric_limits<uint64_t>::max();
  for (size_t i = 0; i < static_cast<size_t>(width_) * height_; ++i)
    m = std::min(m, pixels_[i].stats.count + pixels_[i].nonfinite);
  return m;
}

}  // namespace ris
