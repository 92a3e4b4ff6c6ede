// Extreme coordinates (DESIGN.md promise 2; common/scene/precision.hpp): one lit scene (a floor, a
// glossy sphere, a RectLight and the camera, all under one transform) scaled from 1e-8 to 1e8 and
// moved by up to 1e12 gives the same ch10 image mean as at unit size and at the origin, within its
// standard error, and with no warning; where float cannot hold it the loader says so (a light
// beyond [2^-31, 2^31] units; shapes whose coordinates are resolved to more than 3e-3 of their
// size, which begins between an offset of 1e13 and 1e14, where double's spacing of the SDL's own
// coordinates passes 4e-3). Before the loader placed far scenes around a nearby origin, the mean
// drifted by 1.6 % at an offset of 1e5 and 13 % at 1e6, and the image was black at 1e7.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "chapters/10_path_mis/path_mis.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"

namespace {

using namespace ris;

constexpr int kW = 48, kH = 36;
constexpr double kZ = 5.0;  // two-sided threshold of each z-test (P(|z| > 5) = 6e-7)

std::string scene_text(const std::string& scale, const std::string& offset) {
  const std::string place = " scale " + scale + " translate <" + offset + ", " + offset + ", " + offset + ">";
  return "#version 3.7;\n#include \"ris.inc\"\n"
         "camera { perspective location <0, 1, -3> look_at <0, 0.5, 0> right x*4/3" + place + " }\n"
         "union {\n"
         "  plane { y, 0 pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } }\n"
         "  sphere { <0, 0.5, 0>, 0.5 pigment { rgb <0.8, 0.4, 0.2> } finish { diffuse 1 phong 0.3 phong_size 30 } }\n"
         "  RectLight(<0, 2, 0>, <1, 0, 0>, <0, 0, 1>, 5)\n" + place + "\n}\n";
}

struct Mean {
  double mean = 0, se = 0;  // the image mean of the red channel and its standard error
  std::string warnings;     // the loader's warnings about float
};

Mean render_mean(const std::string& scale, const std::string& offset, uint64_t seed) {
  LoadOptions o;
  o.image_width = kW;
  o.image_height = kH;
  const Scene scene = load_scene_from_string(scene_text(scale, offset), "extreme.pov", o);
  Mean m;
  for (const std::string& w : scene.warnings)
    if (w.find("warning: no #version") == std::string::npos) m.warnings += w + "\n";
  const World world(scene, 2);
  const Lights lights(scene, LightSamplingMode::Area);
  const ch10::PathMis path{world, lights, fixed_camera_rays(scene.camera, kW, kH), 8, MisParams{}};
  Film film(kW, kH);
  RenderSettings rs;
  rs.spp = 128;
  rs.threads = 2;
  rs.progress = false;
  rs.seed = seed;
  const RenderResult r = render(rs, film, std::cref(path));
  REQUIRE(r.nonfinite == 0);
  const Image mean = film.mean_image(), var = film.variance_of_mean_image();
  double sum = 0, var_sum = 0;
  for (size_t i = 0; i < mean.pixel_count(); ++i) {
    sum += mean.pixels()[i].r;
    var_sum += var.pixels()[i].r;
  }
  const double n = static_cast<double>(mean.pixel_count());
  m.mean = sum / n;
  m.se = std::sqrt(var_sum) / n;
  return m;
}

double z_of(const Mean& a, const Mean& b) { return (a.mean - b.mean) / std::sqrt(a.se * a.se + b.se * b.se); }

}  // namespace

TEST_CASE("a scene scaled from 1e-8 to 1e8 gives the same image mean within its standard error", "[stability]") {
  const Mean unit = render_mean("1", "0", 1);
  REQUIRE(unit.mean > 0.01);
  REQUIRE(unit.warnings.empty());
  uint64_t seed = 2;
  for (const char* scale : {"1e-8", "1e-4", "1e4", "1e8"}) {
    const Mean m = render_mean(scale, "0", seed++);
    INFO("scale " << scale << ": mean " << m.mean << " +- " << m.se << ", unit " << unit.mean << " +- " << unit.se
                  << "\n" << m.warnings);
    CHECK(m.warnings.empty());
    CHECK(std::abs(z_of(m, unit)) < kZ);
  }
  // Where float cannot hold the light's area squared, the loader says so (and names the size).
  for (const char* scale : {"1e10", "1e-12"}) {
    INFO("scale " << scale);
    CHECK(render_mean(scale, "0", seed++).warnings.find("a light is 1.4e") != std::string::npos);
  }
}

TEST_CASE("an offset sweep renders the same image mean until the precision warning begins", "[stability]") {
  const Mean origin = render_mean("1", "0", 1);
  REQUIRE(origin.warnings.empty());
  std::string first_warning;
  uint64_t seed = 2;
  for (const char* offset : {"1e3", "1e6", "1e7", "1e9", "1e12", "1e13", "1e14", "1e15"}) {
    const Mean m = render_mean("1", offset, seed++);
    const bool warned = m.warnings.find("warning: float precision") != std::string::npos;
    INFO("offset " << offset << ": mean " << m.mean << " +- " << m.se << ", at the origin " << origin.mean << " +- "
                   << origin.se << "\n" << m.warnings);
    if (warned && first_warning.empty()) first_warning = offset;
    if (!warned) CHECK(std::abs(z_of(m, origin)) < kZ);
  }
  // double's spacing at 1e13 is 2e-3 (1.4e-3 of the 1.4-unit light), at 1e14 1.6e-2 (1.1e-2).
  CHECK(first_warning == "1e14");
}
