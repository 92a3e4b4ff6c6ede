// image_map: POV-Ray 3.7's image_map pigment (3.4.6.1.5), an image of texels in linear rgbft laid
// onto the pattern's space: planar (map_type 0) onto the unit square of x-y, v up; spherical (1) and
// cylindrical (2) about the y axis. The image repeats unless `once`, where outside it is clear
// (rgbft 1 1 1 0 1). Evaluated by albedo_texture.cpp; decoded from PNG/JPEG by image_file.cpp.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "common/math.hpp"

namespace ris {

using Rgbft = std::array<float, 5>;

// The decoded image: row 0 is the image's top row; colours linear (8-bit values decoded as POV-Ray
// 3.7 reads a PNG or JPEG under assumed_gamma 1, or by the image_map's `gamma G`),
// transmit = 1 - alpha.
struct ImageTexels {
  int width = 0, height = 0;
  std::vector<Rgbft> rgbft;  // width x height, row-major
};

struct ImageMap {
  enum class Mapping { Planar = 0, Spherical = 1, Cylindrical = 2 };
  enum class Interpolation { Nearest = 0, Bilinear = 2, NormalizedDistance = 4 };  // `interpolate N`; none: Nearest
  std::shared_ptr<const ImageTexels> image;
  Mapping mapping = Mapping::Planar;
  Interpolation interpolation = Interpolation::Nearest;
  bool once = false;
  float filter_all = 0.0f, transmit_all = 0.0f;  // added to every texel (POV-Ray 3.7's legacy order)
};

// The image's rgbft at point p of the pattern's space.
Rgbft image_map_at(const ImageMap& m, const DVec3& p);
// Whether some point shows filter or transmit (the image's alpha, filter/transmit all, or `once`).
bool image_map_transparent(const ImageMap& m);
// The texels' mean rgbft.
Rgbft image_map_mean(const ImageMap& m);

// The width and height in the header of the PNG or JPEG at path (nothing decoded); false when
// there is none.
bool image_file_size(const std::string& path, int* width, int* height);
// decode_image_file's gamma: a power G > 0 decodes v to (v / 255)^G; these two name curves.
inline constexpr double kGammaSrgb = 0.0;     // IEC 61966-2-1's sRGB decoding
inline constexpr double kGammaOfFile = -1.0;  // as POV-Ray 3.7 reads the file: a PNG's sRGB chunk,
                                              // else its gAMA chunk, else (and for JPEG) sRGB
// PNG or JPEG decoded with stb_image, its 8-bit values by gamma (above); null with *error set
// when the file cannot be decoded.
std::shared_ptr<const ImageTexels> decode_image_file(const std::string& path, double gamma, std::string* error);

}  // namespace ris
