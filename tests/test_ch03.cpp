// Chapter 03, area lights (direct light only): renders of a Lambertian floor seen by an
// orthographic camera, each pixel z-tested against rho/pi times the closed-form irradiance averaged
// over the pixel's floor footprint (Lambert's polygon formula for rectangles, the parallel-disc
// form factor, the sphere's point-source law, the inverse-square and POV-Ray fade laws), in both
// light-sampling modes; the lecture's two orthogonal unit squares (slide 7, Howell C-14); thread
// determinism; the binary's command line and every repository scene.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "chapters/03_area_lights/direct_light.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

constexpr int kSize = 16;        // pixels per side of the 2 x 2 floor patch
constexpr double kAlbedo = 0.5;  // pigment 0.5, diffuse 1

// The floor y = 0 (a large polygon), seen from above by an orthographic camera covering
// x, z in [0, 2]; the lights sit over x < 0, outside the view, so the camera sees only the floor.
std::string floor_scene(const std::string& lights) {
  return "#version 3.7;\n#include \"ris.inc\"\n"
         "camera { orthographic location <1, 5, 1> look_at <1, 0, 1> direction -y sky z right x*2 "
         "up z*2 }\n"
         "polygon { 5, <-3, 0, -3>, <3, 0, -3>, <3, 0, 3>, <-3, 0, 3>, <-3, 0, -3>\n"
         "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n" +
         lights + "\n";
}

struct RenderedFloor {
  Image mean, variance_of_mean;
  uint64_t nonfinite = 0;
};

RenderedFloor render_scene(const Scene& scene, LightSamplingMode mode, uint32_t spp,
                           int light_samples, int w, int h, int threads = 2,
                           LightSelection selection = LightSelection::Power) {
  const Lights lights(scene, mode, selection);
  const World world(scene, threads);
  const ch03::DirectLighting integrator{world, lights, fixed_camera_rays(scene.camera, w, h),
                                        light_samples};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.seed = 3;
  rs.progress = false;
  Film film(w, h);
  const RenderResult r = render(rs, film, std::cref(integrator));
  return {film.mean_image(), film.variance_of_mean_image(), r.nonfinite};
}

// The floor point behind film position (fx, fy) of the scene's orthographic camera.
DVec3 floor_point(const Scene& scene, double fx, double fy) {
  const Ray r =
      generate_ray(scene.camera, kSize, kSize, Vec2(float(fx), float(fy)), Vec2(0.5f), 0.0f);
  const double t = -double(r.origin.y) / double(r.dir.y);
  return DVec3(r.origin) + t * DVec3(r.dir);
}

// Irradiance on the floor (normal +y) at x from the closed forms below; the expected pixel value is
// rho/pi times its average over the pixel (8 x 8 midpoint rule: its error is far below the film's).
using Irradiance = std::function<double(const DVec3& x)>;

// Lambert's formula for a polygon entirely above the receiver's horizon (docs/analytic-oracles.md):
//   E = Le/2 |sum_i Theta_i n . unit(r_i x r_{i+1})|.
double lambert_polygon(const DVec3& x, const std::vector<DVec3>& verts, double le) {
  double sum = 0;
  for (size_t i = 0; i < verts.size(); ++i) {
    const DVec3 a = glm::normalize(verts[i] - x),
                b = glm::normalize(verts[(i + 1) % verts.size()] - x);
    const DVec3 c = glm::cross(a, b);
    sum += std::atan2(glm::length(c), glm::dot(a, b)) * glm::normalize(c).y;
  }
  return le / 2 * std::abs(sum);
}

// Checks every pixel (|z| < 5.5; a pixel of zero variance must be exact) and the pool of all pixels
// (|z| < 4.5) against the closed form.
void check_floor(const Scene& scene, const RenderedFloor& img, const Irradiance& e) {
  REQUIRE(img.nonfinite == 0);
  double sum_diff = 0, sum_var = 0, max_abs_z = 0;
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      double expected = 0;
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
          expected += e(floor_point(scene, px + (i + 0.5) / 8, py + (j + 0.5) / 8)) / 64;
      expected *= kAlbedo / kPi;
      const double got = img.mean.at(px, py).r, var = img.variance_of_mean.at(px, py).r;
      if (var == 0) {  // an umbra pixel: no light sample gets through, and none may
        CHECK(got == expected);
        continue;
      }
      const double z = (got - expected) / std::sqrt(var);
      INFO("pixel " << px << " " << py << " got " << got << " expected " << expected << " z " << z);
      CHECK(std::abs(z) < 5.5);
      max_abs_z = std::max(max_abs_z, std::abs(z));
      sum_diff += got - expected;
      sum_var += var;
    }
  const double pooled_z = sum_diff / std::sqrt(sum_var);
  INFO("pooled z " << pooled_z << ", max |z| " << max_abs_z);
  CHECK(std::abs(pooled_z) < 4.5);
}

const char* mode_name(LightSamplingMode m) {
  return m == LightSamplingMode::Area ? "area" : "solid-angle";
}

}  // namespace

TEST_CASE("the orthographic floor camera covers exactly the 2 x 2 patch", "[unit][ch03]") {
  const Scene scene = load_scene_from_string(floor_scene(""), "floor.pov");
  double min_x = 1e9, max_x = -1e9, min_z = 1e9, max_z = -1e9;
  for (double fx : {0.0, double(kSize)})
    for (double fy : {0.0, double(kSize)}) {
      const DVec3 p = floor_point(scene, fx, fy);
      min_x = std::min(min_x, p.x), max_x = std::max(max_x, p.x);
      min_z = std::min(min_z, p.z), max_z = std::max(max_z, p.z);
    }
  CHECK(min_x == Approx(0).margin(1e-6));
  CHECK(max_x == Approx(2).margin(1e-6));
  CHECK(min_z == Approx(0).margin(1e-6));
  CHECK(max_z == Approx(2).margin(1e-6));
}

TEST_CASE("direct light from a facing and a tilted RectLight is Lambert's formula per pixel",
          "[analytic][exercise][ch03][ex_direct_light]") {
  // Facing down over x in [-1.5, -0.5]: normal cross(x, z) = -y.
  const std::vector<DVec3> flat = {{-1.5, 1, 0.5}, {-0.5, 1, 0.5}, {-0.5, 1, 1.5}, {-1.5, 1, 1.5}};
  // Tilted: edges 0.8 (0.8, 0.6, 0) and z, normal (0.6, -0.8, 0), centre (-0.6, 0.9, 1).
  const DVec3 c(-0.6, 0.9, 1), e1 = 0.8 * DVec3(0.8, 0.6, 0), e2(0, 0, 1);
  const std::vector<DVec3> tilted = {c - e1 / 2. - e2 / 2., c + e1 / 2. - e2 / 2.,
                                     c + e1 / 2. + e2 / 2., c - e1 / 2. + e2 / 2.};
  struct Case {
    std::string sdl;
    std::vector<DVec3> verts;
    double le;
  };
  for (const Case& cs : {Case{"RectLight(<-1, 1, 1>, x, z, 5)", flat, 5},
                         Case{"RectLight(<-0.6, 0.9, 1>, <0.64, 0.48, 0>, z, 3)", tilted, 3}})
    for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
      INFO(cs.sdl << " --light-sampling " << mode_name(mode));
      const Scene scene = load_scene_from_string(floor_scene(cs.sdl), "rect.pov");
      const RenderedFloor img = render_scene(scene, mode, 64, 2, kSize, kSize);
      check_floor(scene, img, [&](const DVec3& x) { return lambert_polygon(x, cs.verts, cs.le); });
    }
}

TEST_CASE("a wall casts umbra and penumbra: Lambert on the visible part of a RectLight",
          "[analytic][exercise][ch03][ex_direct_light]") {
  // The light of the first case above; a wall x = -0.25, 0 < y < 0.6 (long in z) stands between
  // it and the floor. From the floor point (xf, 0, zf) the segment to the light point (xl, 1, zl)
  // crosses x = -0.25 at height (xf + 0.25) / (xf - xl), so the light is seen where
  // xl > xf - (xf + 0.25) / 0.6: umbra for xf < 0.125, penumbra up to xf = 1.625, then full light.
  const std::string wall =
      "polygon { 5, <-0.25, 0, -3>, <-0.25, 0.6, -3>, <-0.25, 0.6, 5>, <-0.25, 0, 5>, <-0.25, 0, "
      "-3>\n"
      "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n";
  for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
    INFO("--light-sampling " << mode_name(mode));
    const Scene scene =
        load_scene_from_string(floor_scene(wall + "RectLight(<-1, 1, 1>, x, z, 5)"), "wall.pov");
    const RenderedFloor img = render_scene(scene, mode, 64, 2, kSize, kSize);
    check_floor(scene, img, [&](const DVec3& x) {
      const double lo = std::max(-1.5, x.x - (x.x + 0.25) / 0.6);
      if (lo >= -0.5) return 0.0;
      return lambert_polygon(x, {{lo, 1, 0.5}, {-0.5, 1, 0.5}, {-0.5, 1, 1.5}, {lo, 1, 1.5}}, 5);
    });
  }
}

TEST_CASE("a POV area_light behind a wall shadows each lightlet on its own", "[analytic][ch03]") {
  // A 4 x 4 area_light of colour C = 1 (lightlets of C/16 at position + axis (u/3 - 1/2), y = 1,
  // docs/povray-semantics.md § 3), no fade: lightlet i gives pi C/16 cos theta_i = pi/16 / d_i on
  // the floor, and the wall of the test above hides it from the floor points xf < b_i with
  // b_i = -(xl_i + 0.25/0.6) / (1/0.6 - 1) (the crossing height 0.6 solved for xf). The expected
  // pixel is the average of sum_i V_i pi/16 / d_i over the footprint, split at every b_i (the sum
  // of products, not POV-Ray's product of the average visibility and the average shading).
  const std::string sdl =
      "polygon { 5, <-0.25, 0, -3>, <-0.25, 0.6, -3>, <-0.25, 0.6, 5>, <-0.25, 0, 5>, <-0.25, 0, "
      "-3>\n"
      "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n"
      "light_source { <-1, 1, 1>, rgb 1 area_light <1, 0, 0>, <0, 0, 1>, 4, 4 }\n";
  const Scene scene = load_scene_from_string(floor_scene(sdl), "area_light.pov");
  const RenderedFloor img = render_scene(scene, LightSamplingMode::SolidAngle, 64, 2, kSize, kSize);
  REQUIRE(img.nonfinite == 0);
  double sum_diff = 0, sum_var = 0;
  for (int py = 0; py < kSize; ++py)
    for (int px = 0; px < kSize; ++px) {
      const DVec3 a = floor_point(scene, px, py), b = floor_point(scene, px + 1, py + 1);
      const double x0 = std::min(a.x, b.x), x1 = std::max(a.x, b.x), z0 = std::min(a.z, b.z),
                   z1 = std::max(a.z, b.z);
      double e = 0;  // the footprint's integral of the irradiance, lightlet by lightlet
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const DVec3 l(-1 + (i / 3.0 - 0.5), 1, 1 + (j / 3.0 - 0.5));
          const double lo = std::max(x0, -(l.x + 0.25 / 0.6) / (1 / 0.6 - 1));
          if (lo >= x1) continue;
          constexpr int kQ = 16;  // midpoint rule on the lit part: a smooth integrand there
          for (int qi = 0; qi < kQ; ++qi)
            for (int qj = 0; qj < kQ; ++qj) {
              const DVec3 x(lo + (x1 - lo) * (qi + 0.5) / kQ, 0, z0 + (z1 - z0) * (qj + 0.5) / kQ);
              e += kPi / 16 / glm::length(l - x) * (x1 - lo) * (z1 - z0) / (kQ * kQ);
            }
        }
      const double expected = kAlbedo / kPi * e / ((x1 - x0) * (z1 - z0));
      const double got = img.mean.at(px, py).r, var = img.variance_of_mean.at(px, py).r;
      INFO("pixel " << px << " " << py << " got " << got << " expected " << expected);
      if (var == 0) {
        CHECK(got == Approx(expected).margin(1e-12));  // the oracle's rounding at b_i = 0.125 = x1
        continue;
      }
      CHECK(std::abs(got - expected) < 5.5 * std::sqrt(var));
      sum_diff += got - expected;
      sum_var += var;
    }
  INFO("pooled z " << sum_diff / std::sqrt(sum_var));
  CHECK(std::abs(sum_diff) < 4.5 * std::sqrt(sum_var));
}

TEST_CASE("direct light from a SphereLight is pi Le (r/d)^2 cos theta per pixel",
          "[analytic][ch03]") {
  const DVec3 centre(-1, 1.2, 1);
  const double r = 0.3, le = 8;
  for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
    INFO("--light-sampling " << mode_name(mode));
    const Scene scene =
        load_scene_from_string(floor_scene("SphereLight(<-1, 1.2, 1>, 0.3, 8)"), "sphere.pov");
    const RenderedFloor img = render_scene(scene, mode, 64, 2, kSize, kSize);
    check_floor(scene, img, [&](const DVec3& x) {
      const DVec3 d = centre - x;
      const double dist = glm::length(d);
      return kPi * le * r * r / (dist * dist) * (d.y / dist);
    });
  }
}

TEST_CASE("two lights of unequal power: power and uniform selection both give the sum of their closed forms",
          "[analytic][ch03]") {
  // A RectLight (Phi = pi Le A = 5 pi, facing down over x in [-1.5, -0.5]) and a SphereLight nine
  // times as powerful (Phi = 4 pi^2 Le r^2 = 14.4 pi^2) off to the side, where neither shadows the
  // other from the floor. E = Lambert's polygon + pi Le (r/d)^2 cos theta at every floor point,
  // whichever pmf chooses the light, as long as the sample's pdf carries the pmf that chose it.
  const std::vector<DVec3> rect = {{-1.5, 1, 0.5}, {-0.5, 1, 0.5}, {-0.5, 1, 1.5}, {-1.5, 1, 1.5}};
  const DVec3 centre(-1, 0.6, -1.5);
  const double r = 0.3, le_sphere = 40, le_rect = 5;
  const Scene scene = load_scene_from_string(
      floor_scene("RectLight(<-1, 1, 1>, x, z, 5)\nSphereLight(<-1, 0.6, -1.5>, 0.3, 40)"), "two.pov");
  for (LightSelection selection : {LightSelection::Power, LightSelection::Uniform})
    for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
      INFO("--light-selection " << light_selection_name(selection) << " --light-sampling " << mode_name(mode));
      const Lights lights(scene, mode, selection);
      REQUIRE(lights.size() == 2);
      CHECK(lights.selection_pmf(0) == Approx(selection == LightSelection::Power ? 0.09952 : 0.5).epsilon(1e-3));
      const RenderedFloor img = render_scene(scene, mode, 64, 2, kSize, kSize, 2, selection);
      check_floor(scene, img, [&](const DVec3& x) {
        const DVec3 d = centre - x;
        const double dist = glm::length(d);
        return lambert_polygon(x, rect, le_rect) + kPi * le_sphere * r * r / (dist * dist) * (d.y / dist);
      });
    }
}

TEST_CASE("direct light from an emissive disc is the parallel-disc form factor per pixel",
          "[analytic][ch03]") {
  // A horizontal two-sided disc of radius R at height h; a floor point at horizontal offset a from
  // its axis: F = 1/2 [1 - (h^2 + a^2 - R^2) / sqrt((h^2 + a^2 + R^2)^2 - 4 a^2 R^2)], E = pi Le F.
  const double radius = 0.5, height = 1, le = 4;
  for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
    INFO("--light-sampling " << mode_name(mode));
    const Scene scene = load_scene_from_string(
        floor_scene(
            "disc { <-1, 1, 1>, y, 0.5 texture { pigment { rgb 1 } finish { emission 4 } } }"),
        "disc.pov");
    const RenderedFloor img = render_scene(scene, mode, 64, 2, kSize, kSize);
    check_floor(scene, img, [&](const DVec3& x) {
      const double a2 = (x.x + 1) * (x.x + 1) + (x.z - 1) * (x.z - 1), h2 = height * height,
                   r2 = radius * radius;
      const double f =
          0.5 * (1 - (h2 + a2 - r2) / std::sqrt((h2 + a2 + r2) * (h2 + a2 + r2) - 4 * a2 * r2));
      return kPi * le * f;
    });
  }
}

TEST_CASE("a PointLight gives I cos theta / d^2 and a POV light_source pi C fade cos theta",
          "[analytic][ch03]") {
  const DVec3 p(-1, 1, 1);
  const auto cos_over = [&](const DVec3& x, double* dist) {
    const DVec3 d = p - x;
    *dist = glm::length(d);
    return d.y / *dist;
  };
  {
    const Scene scene =
        load_scene_from_string(floor_scene("PointLight(<-1, 1, 1>, 3)"), "point.pov");
    const RenderedFloor img =
        render_scene(scene, LightSamplingMode::SolidAngle, 16, 1, kSize, kSize);
    check_floor(scene, img, [&](const DVec3& x) {
      double d = 0;
      const double c = cos_over(x, &d);
      return 3 * c / (d * d);
    });
  }
  {
    const Scene scene = load_scene_from_string(
        floor_scene("light_source { <-1, 1, 1>, rgb 0.5 fade_distance 0.7 fade_power 2 }"),
        "pov.pov");
    const RenderedFloor img = render_scene(scene, LightSamplingMode::Area, 16, 1, kSize, kSize);
    check_floor(scene, img, [&](const DVec3& x) {
      double d = 0;
      const double c = cos_over(x, &d);
      return kPi * 0.5 * 2 / (1 + (d / 0.7) * (d / 0.7)) * c;
    });
  }
}

TEST_CASE("two orthogonal unit squares: the receiver's mean is albedo Le F with F = 0.200044",
          "[analytic][ch03]") {
  // scenes/orthogonal_plates.pov: albedo 0.5, Le 10, the orthographic camera covers exactly the
  // receiver (Howell C-14, docs/analytic-oracles.md § A.4). Solid-angle sampling only: area
  // sampling has unbounded variance at the shared edge (docs/analytic-oracles.md § D.7), so its
  // standard error is no basis for a z-test.
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/orthogonal_plates.pov");
  const int n = 32;
  const RenderedFloor img = render_scene(scene, LightSamplingMode::SolidAngle, 64, 1, n, n);
  REQUIRE(img.nonfinite == 0);
  double sum = 0, var = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) sum += img.mean.at(x, y).r, var += img.variance_of_mean.at(x, y).r;
  const double mean = sum / (n * n), se = std::sqrt(var) / (n * n), expected = 0.5 * 10 * 0.200044;
  INFO("mean " << mean << " expected " << expected << " se " << se);
  CHECK(std::abs(mean - expected) < 4.5 * se);
  CHECK(se < 0.01 * expected);
}

TEST_CASE("inside the furnace direct light is r Le on top of Le in both modes", "[analytic][ch03]") {
  // scenes/furnace.pov: a closed sphere of albedo r = 0.5 emitting Le = 1, the camera inside. Every
  // receiver lies on the emitter itself, which sees the whole rest of the sphere: E = pi Le and
  // the pixel reads Le + r Le = 1.5 (docs/analytic-oracles.md § A.5, K = 1). Sampling the light
  // from hit.p (rather than the shadow ray's offset origin) let rounding put the receiver outside
  // the sphere for some samples: 1.4924.
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov");
  for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
    const int n = 16;
    const RenderedFloor img = render_scene(scene, mode, 64, 1, n, n);
    REQUIRE(img.nonfinite == 0);
    double sum = 0, var = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) sum += img.mean.at(x, y).g, var += img.variance_of_mean.at(x, y).g;
    const double mean = sum / (n * n), se = std::sqrt(var) / (n * n);
    INFO(mode_name(mode) << ": mean " << mean << " se " << se);
    CHECK(std::abs(mean - 1.5) < 4.5 * se + 1e-5);
    CHECK(se < 0.002);
  }
}

TEST_CASE("ch03 images are bit-identical for 1 and 2 threads", "[unit][ch03]") {
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/soft_shadow.pov";
  std::string out[2];
  for (int t = 1; t <= 2; ++t) {
    out[t - 1] = std::string(RIS_TEST_OUTPUT_DIR) + "/ch03_threads_" + std::to_string(t) + ".pfm";
    REQUIRE(run(bin("ch03_area_lights") +
                " --quiet --size 48x36 --spp 3 --light-samples 2 --seed 5 --threads " +
                std::to_string(t) + " --out " + out[t - 1] + " " + scene) == 0);
  }
  const std::string a = slurp(out[0]), b = slurp(out[1]);
  CHECK(a.size() > 48 * 36 * 12);
  CHECK(a == b);
}

TEST_CASE("ch03 exits 2 on a bad option or a bad scene and writes nothing", "[unit][ch03]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/ch03_bad";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  {
    std::ofstream bad(dir + "/bad.pov");
    bad << "#version 3.7;\nsphere { <0, 0, 0>, }\n";
  }
  const std::string good = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  const std::string outs = " --out " + dir + "/a.png --stats " + dir + "/a.json ";
  CHECK(run(bin("ch03_area_lights") + outs + dir + "/bad.pov") == 2);
  CHECK(run(bin("ch03_area_lights") + outs + dir + "/missing.pov") == 2);
  CHECK(run(bin("ch03_area_lights") + " --light-sampling cone" + outs + good) == 2);
  CHECK(run(bin("ch03_area_lights") + " --light-samples 0" + outs + good) == 2);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files += e.path().filename() != "bad.pov";
  CHECK(files == 0);
}

TEST_CASE("every scene renders in both modes with no nonfinite samples and names its strategy",
          "[unit][ch03]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pov") continue;
    for (const char* mode : {"area", "solid-angle"}) {
      const std::string stats = std::string(RIS_TEST_OUTPUT_DIR) + "/ch03_" +
                                entry.path().stem().string() + "_" + mode + ".json";
      INFO(entry.path().string() << " --light-sampling " << mode);
      REQUIRE(run(bin("ch03_area_lights") +
                  " --quiet --size 32x24 --spp 2 --threads 2 --light-sampling " + mode +
                  " --stats " + stats + " " + entry.path().string()) == 0);
      const std::string json = slurp(stats);
      CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
      CHECK(json.find(std::string("\"light_sampling\": \"") + mode + "\"") != std::string::npos);
      CHECK(json.find("\"light_samples\": 1") != std::string::npos);
    }
    ++scenes;
  }
  CHECK(scenes >= 5);
}
