// Chapter 06, motion blur: the time-averaged coverage of a sliding emissive square under an
// orthographic camera against its closed form per pixel (z-tests), the same square seen by a camera
// moving the opposite way, `translate clock*0` and a static scene (no time dimension, no pixel
// changed), the shutter_time exercise, threads and the binary's command line.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/02_antialiasing/antialiasing.hpp"
#include "chapters/06_motion_blur/shutter.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch06;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

// The 1-D setup of docs/analytic-oracles.md § A.8 in pixel units: a kW x kH orthographic film whose
// pixel column u is the world strip x in [u, u+1]; an emitter (Le = 1, no albedo) spanning x in [kA
// + kD t, kA + kW_sq + kD t] and every row, t the shutter time.
constexpr int kW = 32, kH = 4;
constexpr double kA = 4.3, kWSq = 5.2, kD = 13.7;

std::string ortho_camera(const std::string& extra) {
  return "camera { orthographic location <16, 2, -5> direction z right x*32 up y*4 " + extra +
         " }\n";
}

std::string square(const std::string& extra) {
  std::ostringstream s;
  s.precision(17);
  s << "box { <" << kA << ", -1, 0>, <" << kA + kWSq << ", 5, 1> texture { pigment { rgb 1 } "
    << "finish { ambient 0 diffuse 0 emission 1 } } " << extra << " }\n";
  return s.str();
}

// Closed form: point x is covered for the times t in [(x - a - w)/D, (x - a)/D] within [0, 1]; the
// pixel's value is the integral of that fraction over [p, p+1] (midpoint rule on a piecewise-linear
// integrand: error below 1e-8).
double expected_coverage(int p) {
  constexpr int kSteps = 20000;
  double sum = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double x = p + (i + 0.5) / kSteps;
    const double t0 = std::max(0.0, (x - kA - kWSq) / kD), t1 = std::min(1.0, (x - kA) / kD);
    sum += std::max(0.0, t1 - t0);
  }
  return sum / kSteps;
}

RenderSettings settings(uint32_t spp, int threads, SamplerKind sampler = SamplerKind::Random) {
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.sampler = sampler;
  rs.seed = 6;
  rs.progress = false;
  return rs;
}

// Film holds atomics and does not move: the rendered film is returned on the heap.
template <typename F>
std::unique_ptr<Film> render_film(int w, int h, const RenderSettings& rs, const F& f) {
  auto film = std::make_unique<Film>(w, h);
  const RenderResult r = render(rs, *film, std::cref(f));
  REQUIRE(r.nonfinite == 0);
  return film;
}

std::unique_ptr<Film> render_scene(const Scene& scene, int w, int h, const RenderSettings& rs) {
  const World world(scene, 2);
  const MotionBlur f{ShutterRadiance{world, camera_rays(scene, w, h)}, FilterKind::Box};
  return render_film(w, h, rs, f);
}

bool same_pixels(const Film& a, const Film& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x)
      if (a.pixel(x, y).stats.mean != b.pixel(x, y).stats.mean) return false;
  return true;
}

// Every pixel against the closed form: exact 0 where the square never comes, else a z-test with the
// Bernoulli standard error sqrt(p (1 - p) / N) of N samples that are each 0 or 1.
void check_coverage(const Film& film, uint32_t spp) {
  double max_z = 0;
  int swept = 0;
  for (int u = 0; u < kW; ++u) {
    const double p = expected_coverage(u);
    for (int y = 0; y < kH; ++y) {
      const double v = film.pixel(u, y).stats.mean.x;
      INFO("pixel " << u << ", " << y << ": " << v << ", expected " << p);
      if (p == 0.0) {
        CHECK(v == 0.0);
        continue;
      }
      ++swept;
      const double z = (v - p) / std::sqrt(p * (1 - p) / spp);
      max_z = std::max(max_z, std::abs(z));
      CHECK(std::abs(z) < 4.5);
    }
  }
  CHECK(swept == 20 * kH);  // columns 4 .. 23
  CHECK(max_z > 0.0);
}

}  // namespace

TEST_CASE("the closed form of the sliding square's coverage is right", "[unit][ch06]") {
  // Interior of the swept band: w / D; the column sums equal the static square's width (A.8).
  CHECK(expected_coverage(12) == Approx(kWSq / kD).epsilon(1e-9));
  double sum = 0;
  for (int u = 0; u < kW; ++u) sum += expected_coverage(u);
  CHECK(sum == Approx(kWSq).epsilon(1e-7));
  CHECK(expected_coverage(3) == 0.0);
  CHECK(expected_coverage(24) == 0.0);
}

TEST_CASE("time-averaged coverage of a sliding square is its closed form per pixel",
          "[analytic][ch06]") {
  const Scene scene =
      load_scene_from_string(ortho_camera("") + square("translate x*13.7*clock"), "slide.pov");
  REQUIRE(scene.effects.motion_blur);
  REQUIRE(scene.camera.projection == CameraDesc::Projection::Orthographic);
  constexpr uint32_t kSpp = 1024;
  check_coverage(*render_scene(scene, kW, kH, settings(kSpp, 2)), kSpp);
}

TEST_CASE("a moving camera gives the image of the scene moving the opposite way",
          "[analytic][ch06]") {
  const Scene moving_square =
      load_scene_from_string(ortho_camera("") + square("translate x*13.7*clock"), "a.pov");
  const Scene moving_camera =
      load_scene_from_string(ortho_camera("translate -x*13.7*clock") + square(""), "b.pov");
  REQUIRE(moving_camera.effects.motion_blur);
  REQUIRE(static_cast<bool>(moving_camera.camera_at));
  constexpr uint32_t kSpp = 1024;
  const auto a = render_scene(moving_square, kW, kH, settings(kSpp, 2));
  const auto b = render_scene(moving_camera, kW, kH, settings(kSpp, 2));
  check_coverage(*b, kSpp);
  // The same seed gives the same film positions and times: the images differ at most by samples
  // that land within rounding of an edge.
  double max_diff = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      max_diff =
          std::max(max_diff, std::abs(a->pixel(x, y).stats.mean.x - b->pixel(x, y).stats.mean.x));
  CHECK(max_diff <= 2.0 / kSpp);
}

TEST_CASE("a constant clock transform and a static scene change no pixel and draw no time",
          "[unit][ch06]") {
  const std::string rest =
      "sphere { <1, 0.5, 5>, 0.5 texture { pigment { rgb 1 } finish { emission 2 } } }\n"
      "plane { y, 0 texture { pigment { rgb 0.5 } finish { diffuse 1 } } }\n";
  const std::string camera =
      "camera { location <0, 1.5, -5> look_at <0, 0.5, 2> right x*4/3 angle 40 ";
  const std::string ball = "sphere { <0, 0.5, 2>, 0.5 texture { pigment { rgb <0.2, 0.8, 0.2> } } ";
  const Scene plain = load_scene_from_string(camera + "}\n" + ball + "}\n" + rest, "a.pov");
  const Scene zero = load_scene_from_string(
      camera + "translate clock*0 }\n" + ball + "translate clock*0 }\n" + rest, "b.pov");
  const Scene moving =
      load_scene_from_string(camera + "}\n" + ball + "translate x*clock }\n" + rest, "c.pov");
  CHECK_FALSE(zero.effects.motion_blur);
  CHECK(moving.effects.motion_blur);
  for (SamplerKind k : {SamplerKind::Random, SamplerKind::Sobol})
    CHECK(same_pixels(*render_scene(plain, 40, 30, settings(4, 2, k)),
                      *render_scene(zero, 40, 30, settings(4, 2, k))));
  // The Time and total requests of each pixel sample, as an image.
  const auto time_dims = [](const World& w, const Scene& s) {
    return [&w, &s](int px, int py, ThreadContext& ctx) {
      MotionBlur{ShutterRadiance{w, camera_rays(s, 40, 30)}, FilterKind::Box}(px, py, ctx);
      return Rgb(static_cast<float>(ctx.sampler.dimensions_used(SampleUse::Time)),
                 static_cast<float>(ctx.sampler.dimensions_used_total()), 0.0f);
    };
  };
  const World wz(zero, 2), wm(moving, 2);
  const auto none = render_film(40, 30, settings(2, 2), time_dims(wz, zero));
  const auto one = render_film(40, 30, settings(2, 2), time_dims(wm, moving));
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      CHECK(none->pixel(x, y).stats.mean == DVec3(0, 1, 0));  // only the Pixel dimension
      CHECK(one->pixel(x, y).stats.mean == DVec3(1, 2, 0));   // Pixel and Time, no Lens
    }
}

TEST_CASE("shutter_time is uniform over the shutter and places the camera at that time",
          "[exercise][ch06][ex_shutter_time]") {
  const Scene scene =
      load_scene_from_string(ortho_camera("translate -x*13.7*clock") + square(""), "b.pov");
  constexpr uint32_t kN = 4096;
  Sampler sampler(SamplerKind::Random, kN, 9);
  double sum = 0;
  int below_quarter = 0;
  for (uint32_t i = 0; i < kN; ++i) {
    sampler.start_pixel_sample(3, 1, i);
    CameraDesc cam;
    const float t = shutter_time(scene, sampler, &cam);
    REQUIRE(t >= 0.0f);
    REQUIRE(t < 1.0f);
    REQUIRE(sampler.dimensions_used(SampleUse::Time) == 1);
    CHECK(cam.location.x == Approx(16.0 - 13.7 * t).margin(1e-4));
    sum += t;
    below_quarter += t < 0.25f;
  }
  // Uniform on [0, 1]: mean 1/2 with standard error sqrt(1/12 / N); a quarter below 1/4.
  CHECK(std::abs(sum / kN - 0.5) / std::sqrt(1.0 / 12 / kN) < 4.5);
  CHECK(std::abs(below_quarter - kN / 4.0) / std::sqrt(kN * 0.25 * 0.75) < 4.5);
}

TEST_CASE("ch06 images are bit-identical for 1 and 2 threads", "[unit][ch06]") {
  LoadOptions lo;
  lo.image_width = 40;
  lo.image_height = 30;
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/motion_blur.pov", lo);
  REQUIRE(scene.effects.motion_blur);
  for (SamplerKind k : {SamplerKind::Random, SamplerKind::Stratified, SamplerKind::Sobol})
    CHECK(same_pixels(*render_scene(scene, 40, 30, settings(8, 1, k)),
                      *render_scene(scene, 40, 30, settings(8, 2, k))));
}

TEST_CASE("the ch06 binary lists the effects it simulated and exits 2 on bad input",
          "[unit][ch06]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch06";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  int scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::filesystem::path(RIS_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".pov") continue;
    const std::string stats = (dir / (entry.path().stem().string() + ".json")).string();
    INFO(entry.path().string());
    REQUIRE(run(bin("ch06_motion_blur") + " --quiet --size 32x24 --spp 2 --threads 2 --stats " +
                stats + " " + entry.path().string()) == 0);
    const std::string json = slurp(stats);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
    CHECK((json.find("\"motion_blur\"") != std::string::npos) ==
          (entry.path().stem() == "motion_blur"));
    CHECK((json.find("\"depth_of_field\"") != std::string::npos) == (entry.path().stem() == "dof"));
    ++scenes;
  }
  CHECK(scenes >= 5);
  const ris::test::BadInputRuns bad = ris::test::run_bad_inputs(
      "ch06_motion_blur", dir.string(), "#version 3.7;\nsphere { <0, 0, 0>, 1 translate clock* }\n", std::string(RIS_SOURCE_DIR) + "/scenes/motion_blur.pov",
      {"--sampler halton", "--size 0x0"});
  REQUIRE(bad.exit_statuses.size() == 4);
  for (int status : bad.exit_statuses) CHECK(status == 2);  // bad scene, missing scene, bad options
  CHECK(bad.files_written == 0);
}

TEST_CASE("a static pinhole scene gives chapter 02's image bit for bit", "[unit][ch06]") {
  // Same sampler, seed and filter: with no lens and no time drawn, the pixel dimension lines up and
  // the rays are chapter 02's.
  LoadOptions lo;
  lo.image_width = 40;
  lo.image_height = 30;
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov", lo);
  REQUIRE_FALSE(scene.camera.has_lens());
  REQUIRE_FALSE(scene.effects.motion_blur);
  const World world(scene, 2);
  for (FilterKind filter : {FilterKind::Box, FilterKind::Gaussian})
    for (SamplerKind k : {SamplerKind::Random, SamplerKind::Sobol}) {
      const ch02::SceneAntialiaser theirs{
          ch02::SceneRadiance{world, camera_rays(scene, 40, 30, CameraEffects::of_chapter(2))},
          filter};
      const MotionBlur mine{ShutterRadiance{world, camera_rays(scene, 40, 30)}, filter};
      CHECK(same_pixels(*render_film(40, 30, settings(4, 2, k), theirs),
                        *render_film(40, 30, settings(4, 2, k), mine)));
    }
}
