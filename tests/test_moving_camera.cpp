// A moving camera in every chapter that renders with a camera. The camera sample (lens point,
// shutter time, the camera placed where it is at that time) is one function,
// common/camera/camera_sample.hpp, so every chapter that simulates the shutter must blur a panning
// camera the same way, and every chapter before the shutter (chapter 06) must say so and render
// shutter time 0; likewise every chapter before the thin lens (chapter 05) renders an aperture as
// the pinhole and says so.
//
// The scene: a pinhole looking down +z at a Lambertian emitter of radiance 1 on black, parallel to
// the film at distance 1, 8 pixels wide and taller than the view; over the shutter the camera
// translates along x by 8 pixels' width. A pinhole projects a plane parallel to the film affinely,
// so at time t the emitter covers the film columns [12 - 8 t, 20 - 8 t], and a pixel's expected
// value is its time-averaged coverage (docs/analytic-oracles.md § A.8), the same in every row:
//     g_c = integral over t in [0, 1] of |[c, c + 1] intersected with [12 - 8 t, 20 - 8 t]| dt.
// Each column's mean over its rows is z-tested against g_c with the estimator's own variance:
//  - a camera path sees the emitter (value 1) or black (value 0): a Bernoulli sample of mean g_c,
//    so the column mean of spp samples in each of H rows has variance g_c (1 - g_c) / (spp H);
//  - a light path (ch12) starts uniformly on the emitter (area a in pixels) and lands in column c
//    with probability q_c = H g_c / a, splatting the same amount a there (W_e G is constant for a
//    plane parallel to a pinhole's film); with n = spp W H paths the column mean has variance
//    a^2 q_c (1 - q_c) / (n H^2).
// A chapter this test does not know yet gets the larger of the two. The static scene (no motion)
// is checked the same way against its sharp profile, which checks the oracle's geometry.
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "common/image/image_io.hpp"
#include "tests/support/chapter_binary.hpp"

namespace fs = std::filesystem;
using ris::test::bin;
using ris::test::slurp;

namespace {

constexpr int kW = 32, kH = 8;
constexpr uint32_t kSpp = 64;
constexpr double kLeft = 12.0, kWidth = 8.0;  // the emitter's columns at time 0
constexpr double kShift = 8.0;                // columns the camera pans over the shutter
constexpr double kEmitterRows = 12.8;         // the emitter's height in pixels (0.8 at 16 px/unit)

// The scene text; `pan` the camera's translation over the shutter (0: it stands still), `lens` a
// thin lens focused behind the emitter (false: a pinhole).
std::string scene_text(double pan, bool lens = false) {
  return "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n#include \"ris.inc\"\n"
         "camera { location <0, 0, 0> look_at <0, 0, 1> right x*4 angle 90 " +
         std::string(lens ? "aperture 0.4 focal_point <0, 0, 3> " : "") + "translate x*" +
         std::to_string(pan) + "*clock }\nRectLight(<0, 0, 1>, y*0.8, x*0.5, 1)\n";
}

// |[c, c + 1] intersected with [left - shift t, left + width - shift t]|, integrated over t in
// [0, 1]: piecewise linear in t between the times an edge crosses c or c + 1, so the trapezoid
// rule between those times is exact.
double coverage(int c, double shift) {
  auto overlap = [&](double t) {
    const double lo = kLeft - shift * t, hi = lo + kWidth;
    return std::max(0.0, std::min(hi, c + 1.0) - std::max(lo, static_cast<double>(c)));
  };
  std::vector<double> times{0.0, 1.0};
  if (shift > 0)
    for (double edge : {kLeft, kLeft + kWidth})
      for (double x : {static_cast<double>(c), c + 1.0}) {
        const double t = (edge - x) / shift;
        if (t > 0 && t < 1) times.push_back(t);
      }
  std::sort(times.begin(), times.end());
  double sum = 0;
  for (size_t i = 1; i < times.size(); ++i)
    sum += 0.5 * (overlap(times[i - 1]) + overlap(times[i])) * (times[i] - times[i - 1]);
  return sum;
}

enum class Estimator { CameraPaths, LightPaths, Unknown };

// The variance of a column's mean over its rows (the header's two models).
double column_variance(double g, Estimator e) {
  const double camera = g * (1 - g) / (kSpp * kH);
  const double a = kWidth * kEmitterRows, q = kH * g / a, n = double(kSpp) * kW * kH;
  const double light = a * a * q * (1 - q) / (n * kH * kH);
  return e == Estimator::CameraPaths  ? camera
         : e == Estimator::LightPaths ? light
                                      : std::max(camera, light);
}

struct Render {
  int status = -1;
  std::string err;
  ris::Image image;
  std::string pfm;  // the file's bytes
};

Render render(const std::string& program, const std::string& dir, const std::string& name,
              double pan, bool lens = false) {
  const std::string scene = dir + "/" + name + ".pov", stem = dir + "/" + program + "_" + name;
  std::ofstream(scene) << scene_text(pan, lens);
  const std::string cmd = "timeout -k 5 60 " + bin(program) + " --quiet --size " +
                          std::to_string(kW) + "x" + std::to_string(kH) + " --spp " +
                          std::to_string(kSpp) + " --threads 2 --seed 5 --out " + stem + ".pfm " +
                          scene + " > /dev/null 2> " + stem + ".err";
  Render r;
  const int raw = std::system(cmd.c_str());
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.err = slurp(stem + ".err");
  if (r.status == 0) {
    r.image = ris::read_pfm(stem + ".pfm");
    r.pfm = slurp(stem + ".pfm");
  }
  return r;
}

// The largest |z| over the columns of `image` against the profile g_c for a camera shift `shift`;
// a column of variance 0 (g_c = 0 or a camera path's g_c = 1) must be within 1e-5.
double worst_column_z(const ris::Image& image, double shift, Estimator e, std::string* report) {
  double worst = 0;
  for (int c = 0; c < kW; ++c) {
    double mean = 0;
    for (int y = 0; y < kH; ++y) mean += image.at(c, y).x;
    mean /= kH;
    const double g = coverage(c, shift);
    const double se = std::max(std::sqrt(column_variance(g, e)), 1e-5 / 4.5);
    const double z = (mean - g) / se;
    worst = std::max(worst, std::abs(z));
    char line[96];
    std::snprintf(line, sizeof line, "col %2d: %.4f expected %.4f z %+.2f\n", c, mean, g, z);
    *report += line;
  }
  return worst;
}

}  // namespace

TEST_CASE("the closed form of a panning camera's coverage", "[unit]") {
  // The triangle of a box swept over its own width: the profile rises linearly from 0 at column 4
  // to 1 at column 12 and falls back by column 20 (§ A.8: an edge crossing a pixel gives (a +
  // b)/2).
  CHECK(coverage(4, kShift) ==
        Approx(1.0 / 16).margin(1e-12));  // the edge enters column 4 at t = 7/8
  CHECK(coverage(11, kShift) == Approx(15.0 / 16).margin(1e-12));
  CHECK(coverage(12, kShift) == Approx(15.0 / 16).margin(1e-12));
  CHECK(coverage(3, kShift) == 0.0);
  CHECK(coverage(20, kShift) == 0.0);
  double total = 0;
  for (int c = 0; c < kW; ++c) total += coverage(c, kShift);
  CHECK(total == Approx(kWidth).margin(1e-12));  // the motion moves energy, it creates none
  for (int c = 0; c < kW; ++c) CHECK(coverage(c, 0.0) == (c >= 12 && c < 20 ? 1.0 : 0.0));
}

TEST_CASE("every chapter blurs a panning camera like the others or says it renders shutter time 0",
          "[analytic]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/moving_camera";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The chapters before the shutter (chapter 06): they render time 0 and warn.
  const std::set<std::string> time_zero{"ch01_ray_casting", "ch02_antialiasing",
                                        "ch03_area_lights", "ch04_glossy", "ch05_depth_of_field"};
  const std::set<std::string> camera_paths{
      "ch03_area_lights",  "ch04_glossy",     "ch06_motion_blur", "ch07_mis",
      "ch08_path_tracing", "ch09_next_event", "ch10_path_mis",    "ch11_russian_roulette"};
  const std::string warning = "warning: the scene moves over the shutter";
  int blurred = 0, warned = 0;
  for (const auto& entry : fs::directory_iterator(RIS_BIN_DIR)) {
    const std::string program = entry.path().filename().string();
    if (!std::regex_match(program, std::regex("ch[0-9][0-9]_.*")) ||
        access(entry.path().c_str(), X_OK) != 0 ||
        program == "ch00_monte_carlo")  // no camera: integrals on the line and the square
      continue;
    const Estimator e = camera_paths.count(program)       ? Estimator::CameraPaths
                        : program == "ch12_light_tracing" ? Estimator::LightPaths
                                                          : Estimator::Unknown;
    const Render still = render(program, dir, "still", 0.0),
                 panning = render(program, dir, "panning", 0.5);
    INFO(program << ": exit " << still.status << " and " << panning.status << "; stderr:\n"
                 << still.err << panning.err);
    REQUIRE(still.status == 0);
    REQUIRE(panning.status == 0);
    CHECK(still.err.find(warning) == std::string::npos);
    std::string report;
    const double z_still = worst_column_z(still.image, 0.0, e, &report);
    INFO("the still camera:\n" << report);
    CHECK(z_still < 4.5);
    if (time_zero.count(program)) {
      ++warned;
      CHECK(panning.err.find(program + ": " + warning) != std::string::npos);
      CHECK(panning.pfm == still.pfm);  // shutter time 0, bit for bit
    } else {
      ++blurred;
      CHECK(panning.err.find(warning) == std::string::npos);
      report.clear();
      const double z_panning = worst_column_z(panning.image, kShift, e, &report);
      INFO("the panning camera:\n" << report);
      CHECK(z_panning < 4.5);
    }
  }
  if (blurred + warned == 0) WARN("no chapter program is built yet: nothing was rendered");
}

TEST_CASE("the chapters before the thin lens render an aperture as a pinhole and say so",
          "[analytic]") {
  // The panning scene's still camera with a lens focused behind the emitter: the chapters before
  // chapter 05 render the pinhole's image bit for bit (the still camera's, z-tested above) and warn;
  // the others blur the emitter's edges, and do not warn.
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/moving_camera_lens";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::set<std::string> pinhole{"ch01_ray_casting", "ch02_antialiasing", "ch03_area_lights",
                                      "ch04_glossy"};
  const std::string warning = "warning: the camera has an aperture";
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(RIS_BIN_DIR)) {
    const std::string program = entry.path().filename().string();
    if (!std::regex_match(program, std::regex("ch[0-9][0-9]_.*")) ||
        access(entry.path().c_str(), X_OK) != 0 || program == "ch00_monte_carlo")
      continue;
    const Render still = render(program, dir, "still", 0.0),
                 lens = render(program, dir, "lens", 0.0, true);
    INFO(program << ": exit " << still.status << " and " << lens.status << "; stderr:\n"
                 << still.err << lens.err);
    REQUIRE(still.status == 0);
    REQUIRE(lens.status == 0);
    ++checked;
    CHECK(still.err.find(warning) == std::string::npos);
    if (pinhole.count(program)) {
      CHECK(lens.err.find(program + ": " + warning) != std::string::npos);
      CHECK(lens.pfm == still.pfm);  // the pinhole, bit for bit
    } else {
      CHECK(lens.err.find(warning) == std::string::npos);
      CHECK(lens.pfm != still.pfm);  // out of focus: the emitter's edges spread
    }
  }
  if (checked == 0) WARN("no chapter program is built yet: nothing was rendered");
}
