// image: a float RGB image of linear radiance, row 0 at the top (as the camera's pixel (0,0)).
#pragma once

#include <vector>

#include "common/math.hpp"

namespace ris {

class Image {
 public:
  Image() = default;
  // A width x height image filled with `fill`; throws std::invalid_argument on a negative size.
  Image(int width, int height, Rgb fill = Rgb(0.0f));

  int width() const { return width_; }
  int height() const { return height_; }
  bool empty() const { return pixels_.empty(); }
  size_t pixel_count() const { return pixels_.size(); }

  Rgb& at(int x, int y) { return pixels_[index(x, y)]; }
  const Rgb& at(int x, int y) const { return pixels_[index(x, y)]; }
  const std::vector<Rgb>& pixels() const { return pixels_; }
  std::vector<Rgb>& pixels() { return pixels_; }

  // Mean over all pixels, accumulated in double.
  DVec3 mean() const;
  // Pixels with a NaN or infinite channel.
  size_t nonfinite_pixels() const;

 private:
  size_t index(int x, int y) const { return static_cast<size_t>(y) * width_ + x; }
  int width_ = 0, height_ = 0;
  std::vector<Rgb> pixels_;
};

// sRGB transfer function (IEC 61966-2-1) of a linear value in [0, 1], and its inverse.
float linear_to_srgb(float linear);
float srgb_to_linear(float encoded);
// A linear value as an 8-bit sRGB code: clamped to [0, 1] (the display's tone map), encoded, and
// rounded to nearest. NaN gives 0 (the film counts non-finite samples; this is only the display).
unsigned char srgb_byte(float linear);

}  // namespace ris
