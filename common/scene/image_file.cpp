// image_file: a PNG or JPEG decoded with stb_image into linear texels (image_map.hpp). POV-Ray 3.7
// decodes an 8-bit PNG or JPEG as sRGB under assumed_gamma 1 (checked with povray: the value 128
// renders as 55 = 255 x srgb_to_linear(128/255) with File_Gamma 1) unless the PNG says otherwise:
// its reader (base/image/png.cpp) takes an sRGB chunk as sRGB, else a gAMA chunk's file gamma g
// as the decoding (v/255)^(1/g). The map's `gamma G` overrides both: (v/255)^G. Alpha becomes
// transmit 1 - a.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>

#include "common/image/image.hpp"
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
std::uint32_t big_endian32(const unsigned char* b) {
  return std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | std::uint32_t(b[3]);
}

// The decoding the chunks before a PNG's pixel data ask for: kGammaSrgb for an sRGB chunk, the
// power 1/g for a gAMA chunk of file gamma g (stored as g x 100000) without one, kGammaSrgb for
// neither or for a file that is no PNG. Reads at most kMaxChunks chunk headers; a truncated file
// ends the scan (the decoder reports it).
double png_decoding_gamma(const std::string& path) {
  constexpr int kMaxChunks = 64;
  std::ifstream in(path, std::ios::binary);
  char signature[8];
  if (!in.read(signature, 8) || std::memcmp(signature, "\x89PNG\r\n\x1a\n", 8) != 0) return kGammaSrgb;
  double file_gamma = 0.0;
  for (int chunk = 0; chunk < kMaxChunks; ++chunk) {
    unsigned char head[8];
    if (!in.read(reinterpret_cast<char*>(head), 8)) break;
    const std::uint32_t length = big_endian32(head);
    const char* type = reinterpret_cast<const char*>(head + 4);
    if (std::memcmp(type, "IDAT", 4) == 0 || std::memcmp(type, "IEND", 4) == 0) break;
    if (std::memcmp(type, "sRGB", 4) == 0) return kGammaSrgb;
    if (std::memcmp(type, "gAMA", 4) == 0 && length == 4) {
      unsigned char value[4];
      if (!in.read(reinterpret_cast<char*>(value), 4)) break;
      file_gamma = big_endian32(value) / 100000.0;
      in.seekg(4, std::ios::cur);  // the CRC
      continue;
    }
    in.seekg(std::streamoff(length) + 4, std::ios::cur);
  }
  return file_gamma > 0.0 ? 1.0 / file_gamma : kGammaSrgb;
}
}  // namespace

bool image_file_size(const std::string& path, int* width, int* height) {
  int channels = 0;
  return stbi_info(path.c_str(), width, height, &channels) != 0;
}

std::shared_ptr<const ImageTexels> decode_image_file(const std::string& path, double gamma, std::string* error) {
  if (gamma == kGammaOfFile) gamma = png_decoding_gamma(path);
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
    linear[i] = gamma == kGammaSrgb ? srgb_to_linear(c) : static_cast<float>(std::pow(double(c), gamma));
  }
  for (size_t i = 0; i < img->rgbft.size(); ++i) {
    const unsigned char* px = data + 4 * i;
    img->rgbft[i] = {linear[px[0]], linear[px[1]], linear[px[2]], 0.0f, 1.0f - static_cast<float>(px[3]) / 255.0f};
  }
  stbi_image_free(data);
  return img;
}

}  // namespace ris
