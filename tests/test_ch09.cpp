// Chapter 09, next-event estimation, with chapter 08 where it can see the light: the furnace's
// truncated series Le (1 + r + ... + r^K) by z-test; a Lambertian floor under a RectLight (the
// corner form factor of a parallel rectangle, by superposition), a SphereLight (pi Le (R/d)^2 cos)
// and a PointLight (I cos / d^2), each pixel z-tested against rho/pi times the irradiance averaged
// over its footprint (no double counting: the floor sees the light once); the delta exception (an
// emitter seen in a mirror counts); thread determinism; the command line; every repository scene.
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "chapters/08_path_tracing/path_tracing.hpp"
#include "chapters/09_next_event/next_event.hpp"
#include "common/image/film.hpp"
#include "common/lights/lights.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

constexpr int kPixels = 16;  // the floor patch x, z in [0, 2], seen from above
constexpr double kRho = 0.5;

// A floor of albedo 0.5 under an orthographic camera that covers x, z in [0, 2]; the light sits
// over x < 0, outside the view, so every pixel sees the floor.
Scene floor_under(const std::string& light) {
  const std::string sdl =
      "#version 3.7;\n#include \"ris.inc\"\n"
      "camera { orthographic location <1, 5, 1> look_at <1, 0, 1> direction -y sky z "
      "right x*2 up z*2 }\n"
      "plane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n" +
      light + "\n";
  return load_scene_from_string(sdl, "floor_under_light.pov");
}

struct Rendered {
  Image mean, var;  // the pixel means and the variance of each mean
  uint64_t nonfinite = 0;
};

Rendered render_with(const SampleFunction& f, int w, int h, uint32_t spp) {
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = 2;
  rs.seed = 11;
  rs.progress = false;
  Film film(w, h);
  const RenderResult r = render(rs, film, f);
  return {film.mean_image(), film.variance_of_mean_image(), r.nonfinite};
}

Rendered render_ch09(const Scene& scene, LightSamplingMode mode, int w, int h, uint32_t spp,
                     int max_depth = ch09::kDefaultMaxDepth) {
  const Lights lights(scene, mode);
  const World world(scene, 2);
  const ch09::NextEventTracer t{world, lights, fixed_camera_rays(scene.camera, w, h), max_depth};
  return render_with(std::cref(t), w, h, spp);
}

Rendered render_ch08(const Scene& scene, int w, int h, uint32_t spp) {
  const World world(scene, 2);
  const ch08::PathTracer t{world, fixed_camera_rays(scene.camera, w, h), ch08::kDefaultMaxDepth};
  return render_with(std::cref(t), w, h, spp);
}

// The corner form factor of a rectangle a x b parallel to the receiver at height c, the receiver
// below one corner (docs/analytic-oracles.md § A.3, Siegel and Howell), signed by the quadrant of
// (a, b).
double corner_factor(double a, double b, double c) {
  const double x = std::abs(a) / c, y = std::abs(b) / c;
  const double sx = std::sqrt(1 + x * x), sy = std::sqrt(1 + y * y);
  const double f = (x / sx * std::atan(y / sx) + y / sy * std::atan(x / sy)) / (2 * kPi);
  return (a < 0) == (b < 0) ? f : -f;
}

// The form factor from the floor point (x, 0, z) to the rectangle [x0, x1] x [z0, z1] at height c:
// the four corner rectangles by inclusion and exclusion.
double parallel_rect_factor(double x, double z, double x0, double x1, double z0, double z1,
                            double c) {
  return corner_factor(x1 - x, z1 - z, c) - corner_factor(x0 - x, z1 - z, c) -
         corner_factor(x1 - x, z0 - z, c) + corner_factor(x0 - x, z0 - z, c);
}

// Every pixel against rho/pi E averaged over its footprint (8 x 8 midpoints), |z| < 5.5 (a pixel
// whose samples are all equal must be exact), and all pixels pooled, |z| < 4.5.
void check_floor(const Scene& scene, const Rendered& img, const std::function<double(DVec3)>& irr) {
  REQUIRE(img.nonfinite == 0);
  double diff = 0, var = 0;
  for (int py = 0; py < kPixels; ++py)
    for (int px = 0; px < kPixels; ++px) {
      double e = 0;
      for (int k = 0; k < 64; ++k) {
        const Vec2 film(float(px + (k % 8 + 0.5) / 8), float(py + (k / 8 + 0.5) / 8));
        const Ray r = generate_ray(scene.camera, kPixels, kPixels, film, Vec2(0.5f), 0.0f);
        e += irr(DVec3(r.origin) - (double(r.origin.y) / double(r.dir.y)) * DVec3(r.dir)) / 64;
      }
      const double expected = kRho / kPi * e, got = img.mean.at(px, py).g;
      const double v = img.var.at(px, py).g;
      INFO("pixel " << px << " " << py << " got " << got << " expected " << expected << " se "
                    << std::sqrt(v));
      if (v == 0) {
        CHECK(got == Approx(expected).epsilon(1e-6));
        continue;
      }
      CHECK(std::abs(got - expected) < 5.5 * std::sqrt(v));
      diff += got - expected;
      var += v;
    }
  INFO("pooled z " << diff / std::sqrt(var));
  CHECK(std::abs(diff) < 4.5 * std::sqrt(var));
}

const auto kRectIrradiance = [](DVec3 p) {  // RectLight(<-0.5, 1, 1>, x, z, 4): x in [-1, 0]
  return kPi * 4 * parallel_rect_factor(p.x, p.z, -1, 0, 0.5, 1.5, 1);
};
const auto kSphereIrradiance = [](DVec3 p) {  // SphereLight(<-0.5, 0.7, 1>, 0.4, 6)
  const DVec3 d = DVec3(-0.5, 0.7, 1) - p;
  const double d2 = glm::dot(d, d);
  return kPi * 6 * 0.16 / d2 * d.y / std::sqrt(d2);
};
constexpr const char* kRect = "RectLight(<-0.5, 1, 1>, x, z, 4)";
constexpr const char* kSphere = "SphereLight(<-0.5, 0.7, 1>, 0.4, 6)";

std::string out_dir(const std::string& name) {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/ch09_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace

TEST_CASE("the corner form factor reproduces the oracle's check values", "[unit][ch09]") {
  CHECK(corner_factor(1, 2, 1) == Approx(0.167375).epsilon(1e-5));
  CHECK(parallel_rect_factor(0, 0, -0.5, 0.5, -0.5, 0.5, 1) == Approx(0.239456).epsilon(1e-5));
}

TEST_CASE("ch09 in the furnace gives Le (1 + r + ... + r^K) at K = 0 1 3 and 32 by z-test",
          "[analytic][exercise][ch09][ex_no_double_counting]") {
  // Every vertex samples the enclosing sphere (the light) and never counts it again when the BSDF
  // ray hits it: the light sample at x_j estimates r^(j+1) Le. Counting both would add r^j Le more.
  // From a point of a sphere, cos_x cos_y / d^2 = 1 / (4 R^2) for every point of it, so a light
  // sample by area is exact, and so is the cone's: the samples differ only by float rounding (and
  // a rare shadow ray that grazes the sphere on its way), so the z-test allows 1e-5 relative on
  // top.
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov");
  for (LightSamplingMode mode : {LightSamplingMode::SolidAngle, LightSamplingMode::Area})
    for (int k : {0, 1, 3, 32}) {
      const Rendered img = render_ch09(scene, mode, 12, 9, 32, k);
      REQUIRE(img.nonfinite == 0);
      const double expected = (1 - std::pow(0.5, k + 1)) / 0.5;
      double diff = 0, var = 0;
      int bad = 0;
      for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 12; ++x) {
          const double d = img.mean.at(x, y).r - expected, v = img.var.at(x, y).r;
          bad += std::abs(d) > 5.5 * std::sqrt(v) + 1e-5 * expected;
          diff += d;
          var += v;
        }
      INFO("K = " << k << " expected " << expected << " mean " << expected + diff / 108
                  << " pooled z " << diff / std::sqrt(var));
      CHECK(bad == 0);
      CHECK(std::abs(diff) <= 4.5 * std::sqrt(var) + 1e-5 * expected * 108);
      if (k == 0) CHECK(var == 0);
    }
}

TEST_CASE("ch09 under a RectLight a SphereLight and a PointLight matches the closed forms",
          "[analytic][ch09]") {
  for (LightSamplingMode mode : {LightSamplingMode::SolidAngle, LightSamplingMode::Area}) {
    INFO("light sampling " << (mode == LightSamplingMode::Area ? "area" : "solid-angle"));
    {
      const Scene s = floor_under(kRect);
      check_floor(s, render_ch09(s, mode, kPixels, kPixels, 64), kRectIrradiance);
    }
    {
      const Scene s = floor_under(kSphere);
      check_floor(s, render_ch09(s, mode, kPixels, kPixels, 64), kSphereIrradiance);
    }
    {
      const Scene s = floor_under("PointLight(<-0.5, 1, 1>, 2)");
      check_floor(s, render_ch09(s, mode, kPixels, kPixels, 16), [](DVec3 p) {
        const DVec3 d = DVec3(-0.5, 1, 1) - p;
        const double d2 = glm::dot(d, d);
        return 2 * d.y / std::sqrt(d2) / d2;
      });
    }
  }
}

TEST_CASE("ch08 under a RectLight and a SphereLight matches the closed forms", "[analytic][ch08]") {
  {
    const Scene s = floor_under(kRect);
    check_floor(s, render_ch08(s, kPixels, kPixels, 4096), kRectIrradiance);
  }
  {
    const Scene s = floor_under(kSphere);
    check_floor(s, render_ch08(s, kPixels, kPixels, 4096), kSphereIrradiance);
  }
}

namespace {

// The camera at y = 2 looks down at a black mirror of reflectance 0.5 at y = 0; a RectLight of
// Le = 3 facing down at y = 3 covers the whole view in the mirror. Every sample is 0.5 x 3 for
// K >= 1 and 0 for K = 0, in ch09 and ch08 alike (no light sample can reach a delta lobe).
const char* const kMirrorScene =
    "#version 3.7;\n#include \"ris.inc\"\n"
    "camera { orthographic location <0, 2, 0> look_at <0, 0, 0> direction -y sky z "
    "right x up z }\n"
    "plane { y, 0 texture { pigment { rgb 0 } finish { diffuse 0 reflection 0.5 } } }\n"
    "RectLight(<0, 3, 0>, x*20, z*20, 3)\n";

// An infinite emissive plane (Le = 2, reflecting nothing) at y = 3 over the Lambertian floor
// (albedo 0.5) is no light for next-event estimation (Lights::unsampled_emitters), so only the
// BSDF rays find it: every floor sample is exactly rho Le = 1, in ch09 as in ch08.
const char* const kSkyScene =
    "#version 3.7;\n"
    "camera { orthographic location <1, 2, 1> look_at <1, 0, 1> direction -y sky z "
    "right x*2 up z*2 }\n"
    "plane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n"
    "plane { y, 3 texture { pigment { rgb 1 } finish { diffuse 0 emission 2 } } }\n";

// Every pixel of img (channel c) is `expected`, to float rounding.
void check_exact(const Rendered& img, int c, float expected, const std::string& what) {
  for (int y = 0; y < img.mean.height(); ++y)
    for (int x = 0; x < img.mean.width(); ++x) {
      INFO(what << " pixel " << x << " " << y);
      CHECK(img.mean.at(x, y)[c] == Approx(expected).margin(1e-6));
    }
}

}  // namespace

TEST_CASE("ch09 counts an emitter seen in a mirror since after a delta bounce the BSDF ray counts",
          "[analytic][exercise][ch09][ex_no_double_counting]") {
  const Scene scene = load_scene_from_string(kMirrorScene, "mirror.pov");
  const World world(scene, 2);
  const Lights lights(scene, LightSamplingMode::SolidAngle);
  for (int k : {0, 1, 3}) {
    const ch09::NextEventTracer t{world, lights, fixed_camera_rays(scene.camera, 4, 4), k};
    check_exact(render_with(std::cref(t), 4, 4, 4), 0, k == 0 ? 0.0f : 1.5f, "K = " + std::to_string(k));
  }
}

TEST_CASE("ch08 sees the emitter in the mirror and the emissive plane as ch09 does", "[analytic][ch08]") {
  const Scene mirror = load_scene_from_string(kMirrorScene, "mirror.pov");
  const World world(mirror, 2);
  for (int k : {0, 1, 3}) {
    const ch08::PathTracer t8{world, fixed_camera_rays(mirror.camera, 4, 4), k};
    check_exact(render_with(std::cref(t8), 4, 4, 4), 0, k == 0 ? 0.0f : 1.5f, "K = " + std::to_string(k));
  }
  const Scene sky = load_scene_from_string(kSkyScene, "sky.pov");
  const World sky_world(sky, 2);
  const ch08::PathTracer t8{sky_world, fixed_camera_rays(sky.camera, 4, 4), 8};
  check_exact(render_with(std::cref(t8), 4, 4, 4), 1, 1.0f, "sky");
}

TEST_CASE("ch09 counts an emitter that Lights cannot sample: a floor under an emissive plane",
          "[analytic][exercise][ch09][ex_no_double_counting]") {
  const Scene scene = load_scene_from_string(kSkyScene, "sky.pov");
  const Lights lights(scene, LightSamplingMode::SolidAngle);
  REQUIRE(lights.empty());
  REQUIRE(lights.unsampled_emitters() == 1);
  const World world(scene, 2);
  const ch09::NextEventTracer t{world, lights, fixed_camera_rays(scene.camera, 4, 4), 8};
  check_exact(render_with(std::cref(t), 4, 4, 4), 1, 1.0f, "sky");
}

TEST_CASE("ch08 and ch09 agree on the glossy and the glass scene by a pooled z-test",
          "[analytic][ch09]") {
  // Two independent estimators of the same image: the difference of the image means over the
  // standard error of that difference (both films' own variances), with every lobe kind in play
  // (Phong, Lambert, mirror, glass: the delta exception), at the default depth. ch08's noise sets
  // the power: the standard error of the difference is required below 4 % of the mean on glossy,
  // 15 % on glass (its light is seen through glass and mirror only by ch08's rare hits), enough
  // for a double count (+50 %) or a lost bounce; the exact mirror test above is the fine one.
  struct Case {
    const char* name;
    uint32_t spp;
    double power;
  };
  for (const Case& k : {Case{"glossy", 128, 0.04}, Case{"glass", 64, 0.15}}) {
    const std::string name = k.name;
    const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/" + name + ".pov");
    const World world(scene, 2);
    const Lights lights(scene, LightSamplingMode::SolidAngle);
    const int w = 48, h = 36;
    const ch08::PathTracer t8{world, fixed_camera_rays(scene.camera, w, h), ch08::kDefaultMaxDepth};
    const ch09::NextEventTracer t9{world, lights, fixed_camera_rays(scene.camera, w, h),
                                   ch09::kDefaultMaxDepth};
    const Rendered a = render_with(std::cref(t8), w, h, k.spp),
                   b = render_with(std::cref(t9), w, h, k.spp);
    REQUIRE(a.nonfinite == 0);
    REQUIRE(b.nonfinite == 0);
    for (int c = 0; c < 3; ++c) {
      double diff = 0, var = 0, mean = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          diff += a.mean.at(x, y)[c] - b.mean.at(x, y)[c];
          var += a.var.at(x, y)[c] + b.var.at(x, y)[c];
          mean += b.mean.at(x, y)[c];
        }
      INFO(name << " channel " << c << " mean " << mean / (w * h) << " ch08 - ch09 "
                << diff / (w * h) << " z " << diff / std::sqrt(var));
      CHECK(std::abs(diff) < 4.5 * std::sqrt(var));
      CHECK(std::sqrt(var) < k.power * mean);
    }
  }
}

TEST_CASE("ch09 images are bit-identical for 1 and 2 threads", "[unit][ch09]") {
  const std::string dir = out_dir("threads");
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/glass.pov";
  for (int t = 1; t <= 2; ++t)
    REQUIRE(run(bin("ch09_next_event") + " --quiet --size 40x30 --spp 3 --seed 5 --max-depth 5 " +
                "--threads " + std::to_string(t) + " --out " + dir + "/t" + std::to_string(t) +
                ".pfm " + scene) == 0);
  const std::string a = slurp(dir + "/t1.pfm"), b = slurp(dir + "/t2.pfm");
  CHECK(a.size() > 40 * 30 * 12);
  CHECK(a == b);
}

TEST_CASE("ch09 exits 2 on a bad option or a bad scene and writes nothing", "[unit][ch09]") {
  const std::string dir = out_dir("bad");
  std::ofstream(dir + "/bad.pov") << "#version 3.7;\nbox { <0, 0, 0> }\n";
  const std::string good = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  const std::string outs = " --out " + dir + "/a.exr --stats " + dir + "/a.json ";
  for (const std::string& args :
       {outs + dir + "/bad.pov", outs + dir + "/nothing.pov", " --max-depth -2" + outs + good,
        " --light-sampling cone" + outs + good, " --per-bounce" + outs + good}) {
    INFO(args);
    CHECK(run(bin("ch09_next_event") + args) == 2);
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files += e.path().filename() != "bad.pov";
  CHECK(files == 0);
}

TEST_CASE("ch09 renders every scene with no nonfinite samples and names its strategy",
          "[unit][ch09]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pov") continue;
    const std::string stats =
        std::string(RIS_TEST_OUTPUT_DIR) + "/ch09_scene_" + entry.path().stem().string() + ".json";
    INFO(entry.path().string());
    REQUIRE(run(bin("ch09_next_event") + " --quiet --size 32x24 --spp 2 --max-depth 8 --stats " +
                stats + " " + entry.path().string()) == 0);
    const std::string json = slurp(stats);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
    CHECK(json.find("\"sampling\": \"nee\"") != std::string::npos);
    ++scenes;
  }
  CHECK(scenes >= 5);
}
