// image_file: a PNG or JPEG decoded with stb_image into linear texels (image_map.hpp). POV-Ray 3.7
// decodes an 8-bit PNG or JPEG as sRGB under assumed_gamma 1 (checked with povray: the value 128
// renders as 55 = 255 x srgb_to_linear(128/255) with File_Gamma 1); `gamma G` decodes (v/255)^G
// instead. Alpha becomes transmit 1 - a.
#include <cmath>

#include "common/scene/image_map.hpp"

// stb_image with internal linkage, as image_io.cpp compiles stb_image_write.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace ris {

namespace {
float srgb_to_linear(float c) {
  return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
}  // namespace

bool image_file_size(const std::string& path, int* width, int* height) {
  int channels = 0;
  return stbi_info(path.c_str(), width, height, &channels) != 0;
}

std::shared_ptr<const ImageTexels> decode_image_file(const std::string& path, double gamma, std::string* error) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!data) {
    *error = std::string("cannot decode image ") + path + ": " + stbi_failure_reason();
    return nullptr;
  }
  auto img = std::make_shared<ImageTexels>();
  img->width = w, img->height = h;
  img->rgbft.resize(static_cast<size_t>(w) * static_cast<size_t>(h));
  float linear[256];
  for (int i = 0; i < 256; ++i) {
    const float c = static_cast<float>(i) / 255.0f;
    linear[i] = gamma == 0.0 ? srgb_to_linear(c) : static_cast<float>(std::pow(double(c), gamma));
  }
  for (size_t i = 0; i < img->rgbft.size(); ++i) {
    const unsigned char* px = data + 4 * i;
    img->rgbft[i] = {linear[px[0]], linear[px[1]], linear[px[2]], 0.0f, 1.0f - static_cast<float>(px[3]) / 255.0f};
  }
  stbi_image_free(data);
  return img;
}

}  // namespace ris
