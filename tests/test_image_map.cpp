// image_map (common/scene/image_map.hpp): a 4x2 PNG written here with stb_image_write, read by the
// scene loader and looked up through the albedo it gives (diffuse 1): at texel centres (the texel,
// sRGB-decoded, or by the PNG's gAMA or sRGB chunk: closed forms), between centres (bilinear and normalised-distance weights: closed
// forms), decoded with `gamma G`, repeated outside the unit square, clear outside it under `once` (layered over a solid),
// the spherical and cylindrical maps at chosen angles; a missing file is FILE:LINE:COL, exit 2.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <unistd.h>

#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#define STB_IMAGE_WRITE_STATIC
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb_image_write.h>
#pragma GCC diagnostic pop

using namespace ris;
namespace fs = std::filesystem;

namespace {
constexpr int kW = 4, kH = 2;
// The red channel of texel (column i, row j from the top); green and blue are fixed.
constexpr unsigned char kRed[kH][kW] = {{0, 10, 128, 255}, {40, 200, 90, 170}};

// IEC 61966-2-1's decoding, in double.
double srgb_to_linear(int v) {
  const double c = v / 255.0;
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
double texel(int i, int j) { return srgb_to_linear(kRed[j][i]); }

// PNG's chunk CRC (ISO/IEC 15948 annex D), bit by bit.
std::uint32_t png_crc(const std::string& bytes) {
  std::uint32_t c = 0xffffffffu;
  for (unsigned char b : bytes) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xedb88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xffffffffu;
}
std::string big_endian(std::uint32_t v) {
  return {char(v >> 24), char((v >> 16) & 0xff), char((v >> 8) & 0xff), char(v & 0xff)};
}
// One PNG chunk: length, type, data, CRC over type and data.
std::string png_chunk(const std::string& type, const std::string& data) {
  return big_endian(std::uint32_t(data.size())) + type + data + big_endian(png_crc(type + data));
}
const std::string kPngSignature = "\x89PNG\r\n\x1a\n";
// A PNG of only a header claiming w x h RGB texels of 8 bits, and its end: no pixel data.
std::string png_header_only(std::uint32_t w, std::uint32_t h) {
  return kPngSignature + png_chunk("IHDR", big_endian(w) + big_endian(h) + std::string("\x08\x02\0\0\0", 5)) +
         png_chunk("IEND", "");
}

// A folder of this process holding t.png (the texels above, opaque) and the scenes written into
// it, removed when the process ends.
struct Folder {
  fs::path path = fs::path(RIS_TEST_OUTPUT_DIR) / ("image_map_" + std::to_string(getpid()));
  ~Folder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const std::string& folder() {
  static const Folder owned;
  static const std::string dir = [] {
    const fs::path& d = owned.path;
    fs::create_directories(d);
    unsigned char px[kH][kW][3];
    for (int j = 0; j < kH; ++j)
      for (int i = 0; i < kW; ++i) px[j][i][0] = kRed[j][i], px[j][i][1] = 64, px[j][i][2] = 255;
    REQUIRE(stbi_write_png((d / "t.png").c_str(), kW, kH, 3, px, kW * 3) != 0);
    return d.string();
  }();
  return dir;
}

Scene scene_of(const std::string& text, const std::string& name = "s.pov") {
  const std::string path = folder() + "/" + name;
  std::ofstream(path) << text;
  return load_scene(path);
}

// The red albedo at p of a plane with pigment { image_map { png "t.png" MODS } }.
struct Mapped {
  explicit Mapped(const std::string& mods)
      : scene(scene_of("plane { z, 0 pigment { image_map { png \"t.png\" " + mods + " } } finish { diffuse 1 } }")) {}
  double at(double x, double y, double z = 0.0) const {
    return albedo_at(scene.textures, scene.materials.at(1).texture, Vec3(float(x), float(y), float(z))).r;
  }
  Scene scene;
};

// The planar map's point where image coordinates are (xc, yc): x right, y down, in texels.
double px(double xc) { return xc / kW; }
double py(double yc) { return 1.0 - yc / kH; }
}  // namespace

TEST_CASE("image_map shows each texel at its centre sRGB-decoded with the top row at the top", "[unit]") {
  for (const char* mods : {"", "interpolate 2", "interpolate 4"}) {
    const Mapped m(mods);
    for (int j = 0; j < kH; ++j)
      for (int i = 0; i < kW; ++i) {
        INFO(mods << " texel " << i << "," << j);
        CHECK(m.at(px(i + 0.5), py(j + 0.5)) == Approx(texel(i, j)).margin(1e-6));
        // repeated over the plane, in every direction
        CHECK(m.at(px(i + 0.5) + 2.0, py(j + 0.5) - 3.0) == Approx(texel(i, j)).margin(1e-6));
      }
  }
  // POV-Ray 3.7 renders the value 128 of a PNG as 55 of 255 (File_Gamma 1, assumed_gamma 1).
  CHECK(std::abs(texel(2, 0) * 255.0 - 55.0) < 0.5);
  // `gamma G` decodes (v / 255)^G instead (povray 3.7: 128 with gamma 2.2 renders as 56 of 255).
  const Mapped gamma("gamma 2.2");
  for (int i = 0; i < kW; ++i)
    CHECK(gamma.at(px(i + 0.5), py(1.5)) == Approx(std::pow(kRed[1][i] / 255.0, 2.2)).margin(1e-6));
  const Mapped nearest("");
  CHECK(nearest.at(px(2.9), py(0.1)) == Approx(texel(2, 0)).margin(1e-6));  // the texel's whole square
}

TEST_CASE("image_map interpolate 2 is bilinear between texel centres and wraps at the edges", "[unit]") {
  const Mapped m("interpolate 2");
  auto bilinear = [](int i0, int i1, int j0, int j1, double a, double b) {
    return (1 - a) * (1 - b) * texel(i0, j0) + a * (1 - b) * texel(i1, j0) + (1 - a) * b * texel(i0, j1) +
           a * b * texel(i1, j1);
  };
  for (const auto& [a, b] : {std::pair{0.25, 0.6}, {0.8, 0.1}, {0.5, 0.5}}) {
    INFO(a << " " << b);
    CHECK(m.at(px(1.5 + a), py(0.5 + b)) == Approx(bilinear(1, 2, 0, 1, a, b)).margin(1e-6));
    // between the last column and the first (the image repeats)
    CHECK(m.at(px(3.5 + a), py(0.5 + b)) == Approx(bilinear(3, 0, 0, 1, a, b)).margin(1e-6));
  }
}

TEST_CASE("image_map interpolate 4 weights the four centres by inverse squared distance", "[unit]") {
  const Mapped m("interpolate 4");
  const double a = 0.3, b = 0.2;  // from centre (1, 0) towards (2, 1)
  const double w[4] = {1 / (a * a + b * b), 1 / ((1 - a) * (1 - a) + b * b), 1 / (a * a + (1 - b) * (1 - b)),
                       1 / ((1 - a) * (1 - a) + (1 - b) * (1 - b))};
  const double expected = (w[0] * texel(1, 0) + w[1] * texel(2, 0) + w[2] * texel(1, 1) + w[3] * texel(2, 1)) /
                          (w[0] + w[1] + w[2] + w[3]);
  CHECK(m.at(px(1.5 + a), py(0.5 + b)) == Approx(expected).margin(1e-6));
}

TEST_CASE("image_map once is clear outside the unit square so the layer under it shows", "[unit]") {
  const Scene s = scene_of(
      "plane { z, 0 texture { pigment { rgb <0.25, 0.5, 0.75> } finish { diffuse 1 } }\n"
      "  texture { pigment { image_map { png \"t.png\" once } } finish { diffuse 1 } } }");
  const int tex = s.materials.at(1).texture;
  auto red = [&](double x, double y) { return albedo_at(s.textures, tex, Vec3(float(x), float(y), 0.0f)).r; };
  CHECK(red(px(1.5), py(0.5)) == Approx(texel(1, 0)).margin(1e-6));
  CHECK(red(px(1.5) + 1.0, py(0.5)) == Approx(0.25).margin(1e-6));
  CHECK(red(px(1.5), py(0.5) - 1.0) == Approx(0.25).margin(1e-6));
  // Without once the same layer repeats.
  const Scene r = scene_of(
      "plane { z, 0 texture { pigment { rgb <0.25, 0.5, 0.75> } finish { diffuse 1 } }\n"
      "  texture { pigment { image_map { png \"t.png\" } } finish { diffuse 1 } } }");
  CHECK(albedo_at(r.textures, r.materials.at(1).texture, Vec3(float(px(1.5) + 1.0), float(py(0.5)), 0.0f)).r ==
        Approx(texel(1, 0)).margin(1e-6));
  // A single layer with once would show what lies behind the surface: refused.
  CHECK_THROWS_AS(scene_of("plane { z, 0 pigment { image_map { png \"t.png\" once } } }"), SceneError);
  CHECK_THROWS_AS(scene_of("plane { z, 0 pigment { image_map { png \"t.png\" transmit all 0.5 } } }"), SceneError);
}

TEST_CASE("image_map map_type 1 and 2 wrap the image about the y axis", "[unit]") {
  const double two_pi = 2.0 * std::numbers::pi;
  {  // spherical: u = the turn from +x towards +z, v = 1/2 + latitude / pi
    const Mapped m("map_type 1");
    const double turn = 0.375, lat = std::numbers::pi / 4;  // u 1.5 texels, v 0.75: row 0
    const double r = 2.5;
    CHECK(m.at(r * std::cos(lat) * std::cos(two_pi * turn), r * std::sin(lat), r * std::cos(lat) * std::sin(two_pi * turn)) ==
          Approx(texel(1, 0)).margin(1e-6));
  }
  {  // cylindrical: u as above, v = y, repeated along y
    const Mapped m("map_type 2");
    const double turn = 0.625;  // u 2.5 texels; y 0.25: row 1
    CHECK(m.at(3 * std::cos(two_pi * turn), 0.25, 3 * std::sin(two_pi * turn)) == Approx(texel(2, 1)).margin(1e-6));
    CHECK(m.at(3 * std::cos(two_pi * turn), 1.25, 3 * std::sin(two_pi * turn)) == Approx(texel(2, 1)).margin(1e-6));
  }
}

TEST_CASE("image_map files are decoded once per scene and shared", "[unit]") {
  const Scene s = scene_of(
      "plane { z, 0 pigment { image_map { png \"t.png\" } } finish { diffuse 1 } }\n"
      "sphere { 0, 1 pigment { image_map { png \"./t.png\" interpolate 2 } scale 2 } finish { diffuse 0.5 } }\n"
      "sphere { 0, 1 pigment { image_map { \"t\" } } finish { diffuse 0.5 } }");
  std::vector<const ImageTexels*> images;
  for (const AlbedoTexture& t : s.textures)
    if (t.kind == AlbedoTexture::Kind::ImageMap) images.push_back(t.image->image.get());
  REQUIRE(images.size() == 3);  // the last named without its extension, as POV-Ray allows
  CHECK(images[0] == images[1]);
  CHECK(images[0] == images[2]);
}

TEST_CASE("a missing or refused image_map file is FILE:LINE:COL with exit 2", "[unit]") {
  const std::string scene = folder() + "/missing.pov";
  std::ofstream(scene) << "#version 3.7;\n"
                          "plane { z, 0\n"
                          "  pigment { image_map { png \"absent.png\" } } }\n";
  const std::string err = folder() + "/missing.err";
  const int raw = std::system((test::bin("ris_scene") + " " + scene + " > /dev/null 2> " + err).c_str());
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 2);
  CHECK(test::slurp(err).find(scene + ":3:29: error: image_map file 'absent.png' not found") != std::string::npos);
  std::ofstream(folder() + "/bad.png") << "not an image";
  CHECK_THROWS_WITH(scene_of("plane { z, 0 pigment { image_map { png \"bad.png\" } } }"), Catch::Contains("cannot decode"));
  CHECK_THROWS_WITH(scene_of("plane { z, 0 pigment { image_map { gif \"t.gif\" } } }"), Catch::Contains("outside the ris subset"));
  for (const char* format : {"bmp", "pot"})
    CHECK_THROWS_WITH(scene_of(std::string("plane { z, 0 pigment { image_map { ") + format + " \"t." + format + "\" } } }"),
                      Catch::Contains(std::string("image_map format '") + format + "' is outside the ris subset"));
  // POV-Ray 3.7 refuses interpolate 0 ("Invalid interpolate value"); bicubic is not evaluated.
  CHECK_THROWS_WITH(scene_of("plane { z, 0 pigment { image_map { png \"t.png\" interpolate 0 } } }"),
                    Catch::Contains("invalid image_map interpolate"));
  CHECK_THROWS_WITH(scene_of("plane { z, 0 pigment { image_map { png \"t.png\" interpolate 3 } } }"),
                    Catch::Contains("outside the ris subset"));
}

TEST_CASE("an image_map whose header claims more texels than the size guard is FILE:LINE:COL with exit 2", "[unit]") {
  // 16000 x 16000 texels would decode to about 5.7 GiB: refused from the header, nothing allocated
  // (stb_image itself refuses only 8-bit copies above 1 GiB).
  std::ofstream(folder() + "/huge.png", std::ios::binary) << png_header_only(16000, 16000);
  const std::string scene = folder() + "/huge.pov";
  std::ofstream(scene) << "plane { z, 0\n  pigment { image_map { png \"huge.png\" } } }\n";
  const std::string err = folder() + "/huge.err";
  const int raw = std::system((test::bin("ris_scene") + " " + scene + " > /dev/null 2> " + err).c_str());
  CHECK(WIFEXITED(raw));
  CHECK(WEXITSTATUS(raw) == 2);
  const std::string text = test::slurp(err);
  CHECK(text.find(scene + ":2:29: error: image_map file ") != std::string::npos);
  CHECK(text.find("16000 x 16000 texels") != std::string::npos);
  CHECK(text.find("larger than the limit of 1024 MiB") != std::string::npos);
  CHECK(text.find("--max-scene-size") != std::string::npos);
  // The guard is the scene-size option's: 300 x 300 texels (about 2 MiB decoded) over a 1 MiB limit.
  std::ofstream(folder() + "/large.png", std::ios::binary) << png_header_only(300, 300);
  std::ofstream(folder() + "/large.pov") << "plane { z, 0 pigment { image_map { png \"large.png\" } } }";
  LoadOptions small;
  small.max_file_mib = 1;
  CHECK_THROWS_WITH(load_scene(folder() + "/large.pov", small), Catch::Contains("larger than the limit of 1 MiB"));
  std::ofstream(folder() + "/small.pov") << "plane { z, 0 pigment { image_map { png \"t.png\" } } }";
  CHECK_NOTHROW(load_scene(folder() + "/small.pov", small));
}

namespace {
// t.png's bytes with `chunks` inserted after its IHDR (stb_image_write writes no gAMA or sRGB).
void write_png_with(const std::string& name, const std::string& chunks) {
  folder();
  std::ifstream in(folder() + "/t.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t after_ihdr = 8 + 8 + 13 + 4;
  REQUIRE(png.substr(12, 4) == "IHDR");
  std::ofstream(folder() + "/" + name, std::ios::binary) << png.substr(0, after_ihdr) + chunks + png.substr(after_ihdr);
}
std::string gama_chunk(std::uint32_t gamma_x100000) { return png_chunk("gAMA", big_endian(gamma_x100000)); }
std::string srgb_chunk() { return png_chunk("sRGB", std::string(1, '\0')); }
// The red albedo of texel (i, j) of the PNG `name` under the image_map's MODS.
double red_of(const std::string& name, const std::string& mods, int i, int j) {
  const Scene s = scene_of("plane { z, 0 pigment { image_map { png \"" + name + "\" " + mods + " } } finish { diffuse 1 } }",
                           name + ".pov");
  return albedo_at(s.textures, s.materials.at(1).texture, Vec3(float(px(i + 0.5)), float(py(j + 0.5)), 0.0f)).r;
}
}  // namespace

TEST_CASE("image_map reads a PNG's gAMA and sRGB chunks as POV-Ray 3.7 does and gamma G overrides them", "[unit]") {
  write_png_with("linear.png", gama_chunk(100000));  // file gamma 1.0: the values are linear
  write_png_with("g22.png", gama_chunk(45455));      // file gamma 1/2.2: decoded by the power 1/0.45455
  write_png_with("both.png", gama_chunk(100000) + srgb_chunk());  // an sRGB chunk wins over gAMA
  for (int j = 0; j < kH; ++j)
    for (int i = 0; i < kW; ++i) {
      INFO("texel " << i << "," << j);
      const double v = kRed[j][i] / 255.0;
      CHECK(red_of("linear.png", "", i, j) == Approx(v).margin(1e-6));
      CHECK(red_of("g22.png", "", i, j) == Approx(std::pow(v, 1.0 / 0.45455)).margin(1e-6));
      CHECK(red_of("both.png", "", i, j) == Approx(texel(i, j)).margin(1e-6));
      CHECK(red_of("linear.png", "gamma srgb", i, j) == Approx(texel(i, j)).margin(1e-6));
      CHECK(red_of("linear.png", "gamma 2.2", i, j) == Approx(std::pow(v, 2.2)).margin(1e-6));
    }
  CHECK(red_of("linear.png", "", 2, 0) == Approx(128.0 / 255.0).margin(1e-6));
  // A file cut inside the chunk scan is the decoder's error, never a crash.
  std::ifstream in(folder() + "/g22.png", std::ios::binary);
  const std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t cut : {size_t(10), size_t(35), size_t(41), size_t(47)}) {
    std::ofstream(folder() + "/cut.png", std::ios::binary) << png.substr(0, cut);
    CHECK_THROWS_WITH(red_of("cut.png", "", 0, 0), Catch::Contains("cannot decode"));
  }
}

TEST_CASE("an image_map file is searched as an include file is: beside the file naming it and under the size guard", "[unit]") {
  // Named in sub/inc.inc: found in sub/ although the scene's folder has no u.png.
  fs::create_directories(folder() + "/sub");
  fs::copy_file(folder() + "/t.png", folder() + "/sub/u.png", fs::copy_options::overwrite_existing);
  std::ofstream(folder() + "/sub/inc.inc") << "plane { z, 0 pigment { image_map { png \"u.png\" } } finish { diffuse 1 } }";
  const Scene s = scene_of("#include \"sub/inc.inc\"\n", "includes.pov");
  CHECK(albedo_at(s.textures, s.materials.at(1).texture, Vec3(float(px(2.5)), float(py(0.5)), 0.0f)).r ==
        Approx(texel(2, 0)).margin(1e-6));
  CHECK_THROWS_WITH(scene_of("plane { z, 0 pigment { image_map { png \"u.png\" } } }"), Catch::Contains("not found"));
  // A folder of the name is no file to read.
  fs::create_directories(folder() + "/folder.png");
  CHECK_THROWS_WITH(scene_of("plane { z, 0 pigment { image_map { png \"folder.png\" } } }"),
                    Catch::Contains("folder.png is a directory"));
  // A file over the size guard is refused before it is read.
  std::ofstream(folder() + "/big.png", std::ios::binary) << std::string((1 << 20) + 1, 'x');
  std::ofstream(folder() + "/big.pov") << "plane { z, 0 pigment { image_map { png \"big.png\" } } }";
  LoadOptions small;
  small.max_file_mib = 1;
  CHECK_THROWS_WITH(load_scene(folder() + "/big.pov", small),
                    Catch::Contains("image_map file") && Catch::Contains("larger than the limit of 1 MiB"));
}

TEST_CASE("image_map decodes a file once for each gamma however close the gammas are", "[unit]") {
  // gamma 1e-7 and the sRGB curve would both print as 0.000000.
  const Scene s = scene_of(
      "plane { z, 0 pigment { image_map { png \"t.png\" gamma srgb } } finish { diffuse 1 } }\n"
      "plane { z, 1 pigment { image_map { png \"t.png\" gamma 0.0000001 } } finish { diffuse 1 } }",
      "gammas.pov");
  const Vec3 at(float(px(2.5)), float(py(0.5)), 0.0f);
  CHECK(albedo_at(s.textures, s.materials.at(1).texture, at).r == Approx(texel(2, 0)).margin(1e-6));
  CHECK(albedo_at(s.textures, s.materials.at(2).texture, at).r == Approx(std::pow(128.0 / 255.0, 1e-7)).margin(1e-6));
}
