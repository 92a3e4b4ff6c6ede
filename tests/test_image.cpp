// Tests of common/image, image_io and metrics: round trips through every linear format, the sRGB
// encoding of known values (also decoded back from the PNG), atomic writes, and the error metrics.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "common/image/image.hpp"
#include "common/image/image_io.hpp"
#include "common/image/metrics.hpp"
#include "common/rng.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>
#pragma GCC diagnostic pop

namespace fs = std::filesystem;

namespace {

std::string out_path(const std::string& name) {
  std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/image";
  fs::create_directories(dir);
  return dir + "/" + name;
}

// A 7x5 image (odd sizes catch row-order mistakes) of values over many orders of magnitude.
ris::Image test_image() {
  ris::Image image(7, 5);
  ris::Pcg32 rng(42, 7);
  for (int y = 0; y < image.height(); ++y)
    for (int x = 0; x < image.width(); ++x)
      for (int c = 0; c < 3; ++c) image.at(x, y)[c] = std::ldexp(rng.next_float() + 0.01f, int(rng.next_bounded(20)) - 10);
  image.at(0, 0) = ris::Rgb(0.0f);
  return image;
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool no_temporary_files(const std::string& dir) {
  for (const auto& entry : fs::directory_iterator(dir))
    if (entry.path().string().find(".tmp") != std::string::npos) return false;
  return true;
}

}  // namespace

TEST_CASE("PFM and EXR round trips are exact", "[unit]") {
  ris::Image image = test_image();
  for (const char* name : {"round.pfm", "round.exr", "ROUND.PFM"}) {
    std::string path = out_path(name);
    ris::write_image(path, image);
    ris::Image back = ris::read_image(path);
    INFO(name);
    REQUIRE(back.width() == image.width());
    REQUIRE(back.height() == image.height());
    for (size_t i = 0; i < image.pixel_count(); ++i) REQUIRE(back.pixels()[i] == image.pixels()[i]);
  }
}

TEST_CASE("HDR round trip within the RGBE precision", "[unit]") {
  ris::Image image = test_image();
  std::string path = out_path("round.hdr");
  ris::write_image(path, image);
  int w = 0, h = 0, n = 0;
  float* data = stbi_loadf(path.c_str(), &w, &h, &n, 3);
  REQUIRE(data != nullptr);
  REQUIRE(w == image.width());
  REQUIRE(h == image.height());
  // RGBE keeps an 8-bit mantissa per channel under the exponent of the largest channel:
  // each channel is within max_channel / 128 of its value.
  for (size_t i = 0; i < image.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) {
      float m = ris::max_component(image.pixels()[i]);
      REQUIRE(std::abs(data[3 * i + c] - image.pixels()[i][c]) <= m / 128.0f);
    }
  stbi_image_free(data);
}

TEST_CASE("PFM reader: big-endian and grey files and bad files", "[unit]") {
  // A 2x1 big-endian colour PFM: the bottom row comes first; values 1.5 and -2.
  std::string be = "PF\n2 1\n1.0\n";
  for (float v : {1.5f, 1.5f, 1.5f, -2.0f, -2.0f, -2.0f}) {
    uint32_t word;
    std::memcpy(&word, &v, 4);
    word = __builtin_bswap32(word);
    be.append(reinterpret_cast<const char*>(&word), 4);
  }
  write_bytes(out_path("be.pfm"), be);
  ris::Image a = ris::read_pfm(out_path("be.pfm"));
  REQUIRE(a.width() == 2);
  CHECK(a.at(0, 0) == ris::Rgb(1.5f));
  CHECK(a.at(1, 0) == ris::Rgb(-2.0f));

  // A 1x2 little-endian grey PFM: the first value is the bottom row.
  std::string grey = "Pf\n1 2\n-1\n";
  for (float v : {0.25f, 4.0f}) grey.append(reinterpret_cast<const char*>(&v), 4);
  write_bytes(out_path("grey.pfm"), grey);
  ris::Image g = ris::read_pfm(out_path("grey.pfm"));
  REQUIRE(g.height() == 2);
  CHECK(g.at(0, 0) == ris::Rgb(4.0f));
  CHECK(g.at(0, 1) == ris::Rgb(0.25f));

  write_bytes(out_path("short.pfm"), "PF\n4 4\n-1.0\nabc");
  CHECK_THROWS_AS(ris::read_pfm(out_path("short.pfm")), ris::ImageIoError);
  write_bytes(out_path("magic.pfm"), "P6\n4 4\n255\n");
  CHECK_THROWS_AS(ris::read_pfm(out_path("magic.pfm")), ris::ImageIoError);
  write_bytes(out_path("huge.pfm"), "PF\n100000 1\n-1.0\n");
  CHECK_THROWS_AS(ris::read_pfm(out_path("huge.pfm")), ris::ImageIoError);
  CHECK_THROWS_AS(ris::read_image(out_path("missing.exr")), ris::ImageIoError);
  CHECK_THROWS_AS(ris::read_image(out_path("round.hdr")), ris::ImageIoError);
}

TEST_CASE("sRGB encoding of known values", "[unit]") {
  CHECK(ris::srgb_byte(0.0f) == 0);
  CHECK(ris::srgb_byte(1.0f) == 255);
  CHECK(ris::srgb_byte(5.0f) == 255);  // clamped
  CHECK(ris::srgb_byte(-1.0f) == 0);
  CHECK(ris::srgb_byte(NAN) == 0);
  CHECK(ris::srgb_byte(0.5f) == 188);        // 1.055 * 0.5^(1/2.4) - 0.055 = 0.7354
  CHECK(ris::srgb_byte(0.18f) == 118);       // 0.4614
  CHECK(ris::srgb_byte(0.002f) == 7);        // linear segment: 12.92 * 0.002 = 0.02584
  CHECK(ris::linear_to_srgb(0.0031308f) == Approx(0.04045f).epsilon(1e-4));
  for (float v : {0.001f, 0.04f, 0.3f, 0.9f}) CHECK(ris::srgb_to_linear(ris::linear_to_srgb(v)) == Approx(v).epsilon(1e-5));

  ris::Image image(3, 2);
  image.at(0, 0) = ris::Rgb(0.5f, 0.18f, 0.0f);
  image.at(2, 1) = ris::Rgb(1.0f, 0.002f, 2.0f);
  std::string path = out_path("srgb.png");
  ris::write_image(path, image);
  int w = 0, h = 0, n = 0;
  unsigned char* px = stbi_load(path.c_str(), &w, &h, &n, 3);
  REQUIRE(px != nullptr);
  REQUIRE(w == 3);
  REQUIRE(h == 2);
  CHECK(int(px[0]) == 188);
  CHECK(int(px[1]) == 118);
  CHECK(int(px[2]) == 0);
  CHECK(int(px[15]) == 255);
  CHECK(int(px[16]) == 7);
  CHECK(int(px[17]) == 255);
  stbi_image_free(px);
}

TEST_CASE("writes are atomic and failures leave nothing behind", "[unit]") {
  std::string dir = fs::path(out_path("x")).parent_path().string();
  std::string path = out_path("atomic.pfm");
  write_bytes(path, "old");
  CHECK_THROWS_AS(ris::write_image(path, ris::Image()), ris::ImageIoError);
  std::ifstream in(path);
  std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(old == "old");
  CHECK_THROWS_AS(ris::write_image(out_path("nowhere/a.exr"), test_image()), ris::ImageIoError);
  CHECK_THROWS_AS(ris::write_image(out_path("nowhere/a.png"), test_image()), ris::ImageIoError);
  CHECK_THROWS_AS(ris::write_image(out_path("a.jpg"), test_image()), ris::ImageIoError);
  CHECK_THROWS_WITH(ris::write_file_atomically(path, [](const std::string& tmp) {
                      write_bytes(tmp, "partial");
                      return false;
                    }),
                    Catch::Contains("atomic.pfm"));
  ris::write_image(path, test_image());
  CHECK(ris::read_image(path).width() == 7);
  CHECK(no_temporary_files(dir));
}

TEST_CASE("error metrics against closed forms", "[unit]") {
  ris::Image ref(4, 3, ris::Rgb(0.0f, 1.0f, 2.0f));
  ris::Image img(4, 3, ris::Rgb(0.5f, 1.0f, 1.0f));
  ris::ErrorMetrics m = ris::compute_error(img, ref);
  // Per channel errors 0.5, 0, -1 at every pixel.
  CHECK(m.mse == Approx((0.25 + 0 + 1) / 3).epsilon(1e-12));
  CHECK(m.rmse == Approx(std::sqrt(1.25 / 3)).epsilon(1e-12));
  CHECK(m.mae == Approx(1.5 / 3).epsilon(1e-12));
  CHECK(m.relmse == Approx((0.25 / 0.01 + 0 + 1 / 4.01) / 3).epsilon(1e-12));
  CHECK(m.nonfinite == 0);
  CHECK(ris::rmse(ref, ref) == 0.0);
  img.at(1, 1).g = NAN;
  m = ris::compute_error(img, ref);
  CHECK(m.nonfinite == 1);
  CHECK(m.mae == Approx(1.5 * 12 / 35).epsilon(1e-12));
  CHECK_THROWS_AS(ris::compute_error(ris::Image(4, 4), ref), std::invalid_argument);
}
