#include "common/image/image.hpp"

#include <stdexcept>
#include <string>

namespace ris {

Image::Image(int width, int height, Rgb fill) : width_(width), height_(height) {
  if (width < 0 || height < 0)
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height));
  pixels_.assign(static_cast<size_t>(width) * height, fill);
}

DVec3 Image::mean() const {
  DVec3 sum(0.0);
  for (const Rgb& p : pixels_) sum += DVec3(p);
  return pixels_.empty() ? sum : sum / static_cast<double>(pixels_.size());
}

size_t Image::nonfinite_pixels() const {
  size_t n = 0;
  for (const Rgb& p : pixels_) n += is_finite(p) ? 0 : 1;
  return n;
}

float linear_to_srgb(float linear) {
  if (linear <= 0.0031308f) return 12.92f * linear;
  return 1.055f * std::pow(linear, 1.0f / 2.4f) - 0.055f;
}

float srgb_to_linear(float encoded) {
  if (encoded <= 0.04045f) return encoded / 12.92f;
  return std::pow((encoded + 0.055f) / 1.055f, 2.4f);
}

unsigned char srgb_byte(float linear) {
  if (!(linear > 0.0f)) return 0;
  float encoded = linear_to_srgb(std::min(linear, 1.0f));
  return static_cast<unsigned char>(std::min(255.0f, encoded * 255.0f + 0.5f));
}

}  // namespace ris
