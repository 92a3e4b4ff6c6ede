// POV-Ray cross-check of whole images (label povray): cornell_box, soft_shadow and dof
// rendered by POV-Ray 3.7 and by ch03_area_lights (direct light; dof, whose thin lens chapter 03
// renders as a pinhole, by ch07_mis --strategy light, the same estimator with the lens) agree
// within 1% where the pixels are lit. The comparison is the user's tool,
// tools/povray_compare.py (POV-Ray at docs/povray-semantics.md § 9's settings, luminance, lit
// pixels only), run on 8 x 8 pixel blocks: per-pixel differences at this size are mostly the two
// renderers' noise and their different antialiasing patterns at edges (at 4 x 4 blocks and a
// quarter of the samples soft_shadow reads 1.15%, at 8 x 8 blocks 0.50%: it falls as noise does).
// cornell_box leaves out the emitter seen directly and its neighbours: its outline pixels measure
// how each renderer covers a polygon's edge, not the light it casts (scenes/README.md). It also
// renders the RectLight in POV-Ray as 16 x 16 tiles of one lightlet each (RisTiles=16
// RisLightlets=1): with ris.inc's default 4 x 4 tiles of 4 x 4 lightlets the faces of the tall
// block whose horizon cuts the light read 5-10% darker in POV-Ray (1.09% over the image), because
// POV-Ray multiplies a tile's average visibility by its average shading, and the lightlets behind
// the face's horizon are both unshaded and occluded, removed twice (docs/povray-semantics.md
// § 3); single lightlets have no such product (0.47%). Measured at 128 x 96: soft_shadow 0.50%,
// cornell_box 0.47%, dof 0.88%.
//
// dof's far, dim, defocused floor reads 3-5% brighter in ris. The tests at the end settle who is
// right: ch03's direct light through the thin lens matches an independent double-precision
// quadrature of the thin lens there, and
// POV-Ray is dark for two reasons of its own (chapters/05_depth_of_field/README.md): its focal blur
// samples every pixel 1/32 px up and to the left (TracePixel::TraceRayWithFocalBlur adds
// (Jitter2d - 0.5) / 16 with Jitter2d in [-1/2, 1/2]), and at blur_samples 64 its fixed lens
// pattern (a 37-point hex grid and 27 sub-random points, barely jittered) is a quadrature rule that
// blurs less than the disc. At blur_samples 1024 the pattern is nearly a disc, and the quadrature
// moved by POV-Ray's 1/32 px matches POV-Ray.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <regex>
#include <string>

#include "chapters/03_area_lights/direct_light.hpp"
#include "common/image/film.hpp"
#include "common/lights/lights.hpp"
#include "common/run/render.hpp"
#include "common/scene/loader.hpp"
#include "common/world.hpp"
#include "tests/support/chapter_binary.hpp"
#include "tests/support/povray.hpp"

namespace {

// The number after "key": in the tool's JSON (NaN when absent).
double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\": *(-?[0-9.eE+-]+)");
  return std::regex_search(json, m, re) ? std::atof(m[1].str().c_str()) : std::nan("");
}

struct Crosscheck {
  double mean_relative_difference, ratio_of_sums, lit_blocks;
};

Crosscheck crosscheck(const std::string& scene, const std::string& extra_options,
                      const std::string& program = "ch03_area_lights") {
  const std::string json =
      std::string(RIS_TEST_OUTPUT_DIR) + "/povray_crosscheck_" + scene + ".json";
  const std::string cmd = "python3 " RIS_SOURCE_DIR "/tools/povray_compare.py " +
                          ris::test::bin(program) + " " RIS_SOURCE_DIR "/scenes/" +
                          scene + ".pov --size 128x96 --aa 4 --spp 256 --block 8 --json " + json +
                          " " + extra_options;
  INFO(cmd);
  REQUIRE(ris::test::run(cmd) == 0);
  const std::string text = ris::test::slurp(json);
  INFO(text.substr(0, 600));
  return {json_number(text, "mean_relative_difference"), json_number(text, "ratio_of_sums"),
          json_number(text, "lit_pixels")};
}

void check(const Crosscheck& c) {
  CHECK(c.lit_blocks > 50);  // most of the 16 x 12 blocks are lit: the comparison has substance
  CHECK(c.mean_relative_difference < 0.01);
  CHECK(std::abs(c.ratio_of_sums - 1.0) < 0.01);
}

}  // namespace

TEST_CASE("soft_shadow in ch03 and in POV-Ray differ by under 1 percent where lit",
          "[povray][ch03]") {
  check(crosscheck("soft_shadow", ""));
}

TEST_CASE("cornell_box in ch03 and in POV-Ray differ by under 1 percent where lit",
          "[povray][ch03]") {
  check(crosscheck("cornell_box",
                   "--mask-emitters 4 --pov-declare RisTiles=16 --pov-declare RisLightlets=1"));
}

TEST_CASE("dof in ch07 with light sampling and its thin lens and in POV-Ray differ by under 1 percent",
          "[povray][ch07]") {
  // ch03's estimator (light sampling, solid angle) with the lens: chapter 03 renders the pinhole.
  check(crosscheck("dof", "-- --strategy light --light-sampling solid-angle", "ch07_mis"));
}

namespace {

using ris::DVec3;

// dof.pov at 128 x 96 without its spheres: the floor y = 0 (albedo 0.5) under the PointLight of
// intensity 150 at (3, 6, -4), through the lens. Its far part, rows 24-35, lies just below the
// horizon (row 23), where the floor's brightness rises steeply and convexly: defocus raises it
// there (a blur of a convex profile), and any shift of the pixel samples changes it.
constexpr int kW = 128, kH = 96;
constexpr int kBands[2][2] = {{24, 30}, {30, 36}};  // rows [first, last)

std::string dof_floor_text() {
  std::ifstream in(RIS_SOURCE_DIR "/scenes/dof.pov");
  std::string text, line;
  while (std::getline(in, line))
    if (line.rfind("sphere", 0) != 0) text += line + "\n";
  return text;
}

// POV-Ray's perspective camera with look_at and its focal blur, in double precision and written
// from POV-Ray 3.7 (TracePixel::CreateCameraRay, JitterCameraRay, FocalBlurData;
// docs/povray-semantics.md § 4-5), not from common/camera: pixel position (x, y) gives D =
// direction + (x/W - 1/2) right + (1/2 - y/H) up; a lens point (u, v) in the disc of radius 1/2
// moves the eye by l = (aperture/2) (u X - v Y), X = up x direction, Y = direction x X (unit), and
// the ray runs from eye + l along (F / |direction|) D - l, F = |focal_point - location|. The
// expected pixel is the floor's radiance rho/pi I cos / d^2 averaged by midpoint rules over 6 x 6
// pixel positions (moved by `shift` pixels on both axes) and 32 x 32 lens points (polar map, r =
// sqrt(u1) / 2).
struct DofFloorQuadrature {
  DVec3 eye{0, 1.5, -5}, look_at{0, 0.5, 2}, light{3, 6, -4};
  double intensity = 150, rho = 0.5, aperture = 0.8;

  double pixel(int px, int py, double shift) const {
    const double right_len = double(kW) / kH, dir_len = 0.5 * right_len / std::tan(ris::kPiD / 9);
    const DVec3 dir = dir_len * glm::normalize(look_at - eye);
    const DVec3 right = right_len * glm::normalize(glm::cross(DVec3(0, 1, 0), dir));
    const DVec3 up = glm::normalize(glm::cross(dir, right));
    const DVec3 x_perp = glm::normalize(glm::cross(up, dir)),
                y_perp = glm::normalize(glm::cross(dir, x_perp));
    const double focal_scale = glm::length(look_at - eye) / dir_len, r = aperture / 2;
    constexpr int kPix = 6, kLens = 32;
    double sum = 0;
    for (int j = 0; j < kPix; ++j)
      for (int i = 0; i < kPix; ++i) {
        const double x = px + (i + 0.5) / kPix + shift, y = py + (j + 0.5) / kPix + shift;
        const DVec3 d_pin = dir + (x / kW - 0.5) * right + (0.5 - y / kH) * up;
        for (int b = 0; b < kLens; ++b)
          for (int a = 0; a < kLens; ++a) {
            const double rad = 0.5 * std::sqrt((a + 0.5) / kLens),
                         phi = 2 * ris::kPiD * (b + 0.5) / kLens;
            const DVec3 l = r * rad * (std::cos(phi) * x_perp - std::sin(phi) * y_perp);
            const DVec3 o = eye + l, d = focal_scale * d_pin - l;
            if (d.y >= 0) continue;  // the sky: black
            const DVec3 to_light = light - (o - (o.y / d.y) * d);
            const double d2 = glm::dot(to_light, to_light);
            sum += rho / ris::kPiD * intensity * (to_light.y / std::sqrt(d2)) / d2;
          }
      }
    return sum / (kPix * kPix * kLens * kLens);
  }
  // The sum of pixel() over the rows [y0, y1) and all columns.
  double band(int y0, int y1, double shift) const {
    double s = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < kW; ++x) s += pixel(x, y, shift);
    return s;
  }
};

// POV-Ray's focal blur moves each pixel's samples by (Jitter2d - 1/2) / 16 with Jitter2d uniform in
// [-1/2, 1/2], meant for [0, 1): -1/32 px on both axes (up and to the left).
constexpr double kPovBlurShift = -1.0 / 32;

}  // namespace

TEST_CASE("ch03's direct light through ch05's thin lens matches a quadrature on the far dof floor",
          "[analytic][ch05]") {
  ris::LoadOptions o;
  o.image_width = kW;
  o.image_height = kH;
  o.include_dirs = {ris::testing::scenes_dir()};
  const ris::Scene scene = ris::load_scene_from_string(dof_floor_text(), "dof_floor.pov", o);
  REQUIRE(scene.camera.has_lens());
  const ris::Lights lights(scene, ris::LightSamplingMode::SolidAngle);
  const ris::World world(scene, 2);
  const ris::ch03::DirectLighting integrator{
      world, lights, ris::camera_rays(scene, kW, kH, ris::CameraEffects::of_chapter(5)), 1};
  ris::RenderSettings rs;
  rs.spp = 256;
  rs.threads = 2;
  rs.seed = 11;
  rs.progress = false;
  ris::Film film(kW, kH);
  REQUIRE(ris::render(rs, film, std::cref(integrator)).nonfinite == 0);
  const DofFloorQuadrature quad;
  double all_diff_pov = 0, all_var = 0;
  for (const auto& band : kBands) {
    double sum = 0, var = 0;
    for (int y = band[0]; y < band[1]; ++y)
      for (int x = 0; x < kW; ++x) {
        sum += film.pixel(x, y).stats.mean.x;
        var += film.pixel(x, y).stats.variance_of_mean().x;
      }
    // The quadrature's own error: 1.3e-4 (rows 24-29) and 4e-5 (30-35) relative, from 12 x 12
    // pixel and 64 x 64 lens points; the film's standard error is 0.25 %.
    const double exact = quad.band(band[0], band[1], 0.0),
                 pov = quad.band(band[0], band[1], kPovBlurShift);
    const double z = (sum - exact) / std::sqrt(var);
    INFO("rows " << band[0] << "-" << band[1] - 1 << ": ris / quadrature " << sum / exact << " (z "
                 << z << "), / the quadrature with POV-Ray's 1/32 px shift " << sum / pov);
    CHECK(std::abs(z) < 4.5);
    all_diff_pov += sum - pov;
    all_var += var;
  }
  // The test can fail: POV-Ray's 32nd of a pixel (1.3 % and 0.9 % in the two bands) is far outside.
  INFO("z against the shifted quadrature, rows 24-35: " << all_diff_pov / std::sqrt(all_var));
  CHECK(std::abs(all_diff_pov / std::sqrt(all_var)) > 4.5);
}

TEST_CASE("POV-Ray's focal blur samples each pixel a 32nd of a pixel up and to the left",
          "[povray][ch05]") {
  // Two emitters on the plane of focus (sharp with or without the lens): x >= 0 in the upper half,
  // y <= 0 on the left. The pixel right of the vertical edge (column 64) and the one below the
  // horizontal edge (row 48) are wholly inside an emitter, yet with focal blur they lose the
  // samples moved across the edge (exactly 1/32 of them for a uniform jitter; POV-Ray's jitter is a
  // fixed function of the sub-pixel cell). With antialiasing instead of focal blur they read 1.
  const std::string scene = ris::testing::write_test_file(
      "pov_blur_offset.pov",
      "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
      "#declare E = texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }\n"
      "camera { perspective location 0 look_at z right x*4/3 up y angle 40\n"
      "#ifdef (Blur) aperture 1e-6 focal_point <0, 0, 5> blur_samples 256 confidence 0.999999 "
      "variance 0 #end }\n"
      "box { <0, 0.5, 5>, <10, 10, 5.00001> texture { E } }\n"
      "box { <-10, -10, 5>, <-0.5, 0, 5.00001> texture { E } }\n");
  for (bool blur : {true, false}) {
    const std::string exr = std::string(RIS_TEST_OUTPUT_DIR) + "/pov_blur_offset.exr";
    const ris::testing::PovrayRun run = ris::testing::run_povray(
        scene, exr, kW, kH, blur ? "-A Declare=Blur=1" : "+A0.0 +AM1 +R4 +J");
    INFO(run.log);
    REQUIRE(run.exit_code == 0);
    const ris::testing::ExrImage img = ris::testing::read_exr(exr);
    double column = 0, row = 0;
    for (int y = 5; y < 30; ++y) column += img.pixel(64, y).x / 25;
    for (int x = 5; x < 40; ++x) row += img.pixel(x, 48).x / 35;
    INFO((blur ? "focal blur" : "antialiasing") << ": column 64 " << column << ", row 48 " << row);
    if (blur) {
      CHECK(column < 1 - 1.0 / 64);
      CHECK(column > 1 - 1.0 / 16);
      CHECK(row < 1 - 1.0 / 64);
      CHECK(row > 1 - 1.0 / 16);
    } else {
      CHECK(column > 0.999);
      CHECK(row > 0.999);
    }
  }
}

TEST_CASE(
    "POV-Ray at 1024 blur samples is the far dof floor's quadrature moved by its 32nd of a pixel",
    "[povray][ch05]") {
  // At blur_samples 1024 POV-Ray's lens pattern is close to a uniform disc; what is left of the
  // floor's difference is the sample shift. Rows 20-40 only (+SR/+ER), one thread: about 2 s.
  std::string text = dof_floor_text();
  const std::string samples = "blur_samples 64";
  REQUIRE(text.find(samples) != std::string::npos);
  text.replace(text.find(samples), samples.size(),
               "blur_samples 1024 confidence 0.999999 variance 0");
  const std::string scene = ris::testing::write_test_file("dof_floor_1024.pov", text);
  const std::string exr = std::string(RIS_TEST_OUTPUT_DIR) + "/dof_floor_1024.exr";
  const ris::testing::PovrayRun run =
      ris::testing::run_povray(scene, exr, kW, kH, "-A +SR20 +ER40");
  INFO(run.log);
  REQUIRE(run.exit_code == 0);
  const ris::testing::ExrImage img = ris::testing::read_exr(exr);
  const DofFloorQuadrature quad;
  for (const auto& band : kBands) {
    double sum = 0;
    for (int y = band[0]; y < band[1]; ++y)
      for (int x = 0; x < kW; ++x) sum += img.pixel(x, y).x;
    const double exact = quad.band(band[0], band[1], 0.0),
                 moved = quad.band(band[0], band[1], kPovBlurShift);
    INFO("rows " << band[0] << "-" << band[1] - 1 << ": POV-Ray / quadrature " << sum / exact
                 << ", / quadrature moved by -1/32 px " << sum / moved);
    CHECK(std::abs(sum / moved - 1) < 0.006);
    if (band[0] == kBands[0][0]) CHECK(std::abs(sum / moved - 1) < std::abs(sum / exact - 1) / 3);
  }
}
