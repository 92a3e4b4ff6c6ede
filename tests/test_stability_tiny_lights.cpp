// Tiny lights with their power held, end to end through ch03_area_lights
// (docs/analytic-oracles.md § D.8): a SphereLight of radius 1e-4 with Le r^2 = 1 and a RectLight of
// side 1e-4 with Le A = 1 light a Lambertian floor (albedo 0.5) seen by an orthographic camera that
// covers exactly the patch [0, 2] x [0, 2]; the lights sit outside the view. The image mean must be
// the closed form within 2 % by area and by solid-angle sampling: float 1 - cos(theta_max) of the
// tiny cone (sin^2 = 1e-8) must not cancel. A sphere of radius 1e-2 is the control.
//
// Closed form: a sphere light fully seen gives E = pi Le (r/d)^2 cos(theta) (A.2), and
// cos(theta)/d^2 dA is the solid angle the floor element subtends at the light's centre, so the
// patch mean of E is pi Le r^2 Omega / |patch|, Omega the patch's solid angle seen from the light;
// the radiance is albedo/pi times that. A tiny square of area A facing down gives Le A Omega'/|patch|
// with the extra cosine at the light (Omega' = the patch's projected solid angle from the light).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/image/image_io.hpp"
#include "common/math.hpp"
#include "tests/support/chapter_binary.hpp"

namespace fs = std::filesystem;
using ris::test::bin;
using ris::test::run;

namespace {

constexpr double kAlbedo = 0.5;

// The solid angle of the floor rectangle [x1, x2] x [z1, z2] (y = 0) seen from a point at height h
// above (px, pz): corner terms atan(x z / (h sqrt(x^2 + z^2 + h^2))) by inclusion-exclusion.
double patch_solid_angle(double px, double h, double pz, double x1, double x2, double z1, double z2) {
  auto corner = [&](double x, double z) { return std::atan(x * z / (h * std::sqrt(x * x + z * z + h * h))); };
  x1 -= px, x2 -= px, z1 -= pz, z2 -= pz;
  return corner(x2, z2) - corner(x1, z2) - corner(x2, z1) + corner(x1, z1);
}

// The integral over the patch of cos(theta_light) cos(theta_floor) / d^2 = h^2 / d^4, by a
// 1000 x 1000 midpoint rule in double (a smooth integrand: relative error about 1e-7).
double patch_projected(double px, double h, double pz) {
  const int n = 1000;
  double sum = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const double x = 2.0 * (i + 0.5) / n - px, z = 2.0 * (j + 0.5) / n - pz;
      const double d2 = x * x + z * z + h * h;
      sum += h * h / (d2 * d2);
    }
  return sum * 4.0 / (double(n) * n);
}

std::string floor_scene(const std::string& light) {
  return "#version 3.7;\n#include \"ris.inc\"\nglobal_settings { assumed_gamma 1.0 }\n"
         "camera { orthographic location <1, 5, 1> look_at <1, 0, 1> direction -y sky z right x*2 up z*2 }\n"
         "polygon { 5, <-3, 0, -3>, <3, 0, -3>, <3, 0, 3>, <-3, 0, 3>, <-3, 0, -3>\n"
         "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n" +
         light + "\n";
}

// The mean of the image ch03 renders of `scene` (32 x 32, 16 spp).
double render_mean(const std::string& scene_text, const std::string& mode, const std::string& stem) {
  std::ofstream(stem + ".pov") << scene_text;
  const std::string cmd = bin("ch03_area_lights") + " --quiet --size 32x32 --spp 16 --threads 2 --light-sampling " +
                          mode + " --out " + stem + ".pfm " + stem + ".pov";
  REQUIRE(run(cmd) == 0);
  const ris::Image image = ris::read_image(stem + ".pfm");
  REQUIRE(image.nonfinite_pixels() == 0);
  return image.mean().x;
}

}  // namespace

TEST_CASE("tiny sphere and square lights with their power held light the floor within 2 percent", "[stability][ch03]") {
  if (access(bin("ch03_area_lights").c_str(), X_OK) != 0) FAIL("ch03_area_lights is not built");
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/stability_tiny_lights";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The light over x = -0.5, z = 1 at height 1.2: outside the view, the whole patch lit.
  const double px = -0.5, h = 1.2, pz = 1.0;
  const double omega = patch_solid_angle(px, h, pz, 0, 2, 0, 2);
  for (const char* mode : {"area", "solid-angle"}) {
    for (double r : {1e-2, 1e-4}) {
      char light[160];
      std::snprintf(light, sizeof light, "SphereLight(<%g, %g, %g>, %g, %.17g)", px, h, pz, r, 1.0 / (r * r));
      const double expected = kAlbedo / ris::kPiD * ris::kPiD * omega / 4.0;
      const double mean = render_mean(floor_scene(light), mode, dir + "/sphere_" + mode + "_" + std::to_string(r));
      INFO("--light-sampling " << mode << ", sphere radius " << r << ": mean " << mean << ", expected " << expected);
      CHECK(std::abs(mean - expected) <= 0.02 * expected);
    }
    // A square of side s facing down (edges <s, 0, 0> and <0, 0, s>: their cross product is -y),
    // Le s^2 = 1.
    const double s = 1e-4;
    char light[200];
    std::snprintf(light, sizeof light, "RectLight(<%g, %g, %g>, <%g, 0, 0>, <0, 0, %g>, %.17g)", px, h, pz, s, s,
                  1.0 / (s * s));
    const double expected = kAlbedo / ris::kPiD * patch_projected(px, h, pz) / 4.0;
    const double mean = render_mean(floor_scene(light), mode, dir + std::string("/square_") + mode);
    INFO("--light-sampling " << mode << ", square side " << s << ": mean " << mean << ", expected " << expected);
    CHECK(std::abs(mean - expected) <= 0.02 * expected);
  }
}
