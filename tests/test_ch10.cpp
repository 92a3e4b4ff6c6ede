// Chapter 10, the path tracer with NEE + BSDF sampling combined by MIS. Closed forms
// (docs/analytic-oracles.md § A.2-A.5) by z-tests with the film's own standard errors: the furnace
// Le/(1-r) and its truncations at K = 0, 1, 3 for every heuristic, the maximum heuristic's ties
// there (every path's weights sum to 1); the floor under a RectLight, a
// SphereLight and a PointLight (no double counting); 1/2-thread bit-identity; ch08, ch09 and ch10
// agree on the Cornell box; the binary on every scene and on bad input.
#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "chapters/10_path_mis/path_mis.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch10;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

constexpr double kZ = 4.5;  // two-sided z threshold of every statistical check here

const MisParams kHeuristics[] = {{Heuristic::Balance, 2.0f, 0.1f},
                                 {Heuristic::Power, 2.0f, 0.1f},
                                 {Heuristic::Cutoff, 2.0f, 0.3f},
                                 {Heuristic::Maximum, 2.0f, 0.1f}};

struct Setup {
  Scene scene;
  int size = 8;
  int max_depth = kDefaultMaxDepth;
  MisParams mis;
  LightSamplingMode light_sampling = LightSamplingMode::SolidAngle;
  LightSelection light_selection = LightSelection::Power;
};

void render_setup(Film& film, const Setup& s, uint32_t spp, int threads = 2, uint64_t seed = 7) {
  const World world(s.scene, 2);
  const Lights lights(s.scene, s.light_sampling, s.light_selection);
  const PathMis path{world, lights, camera_rays(s.scene, s.size, s.size), s.max_depth, s.mis};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.progress = false;
  rs.seed = seed;
  const RenderResult r = render(rs, film, std::cref(path));
  REQUIRE(r.nonfinite == 0);
  REQUIRE(r.spp == spp);
}

// Pooled z of the pixel means (channel c) against `expected`, with the film's standard errors:
// z = sum (mean_i - e) / sqrt(sum var_of_mean_i). A zero-variance estimator (a point light seen
// by NEE) is compared to float precision instead: `exact` is set and z is the relative error.
struct PooledZ {
  double z = 0, mean = 0;
  bool exact = false;
};
PooledZ pooled_z(const Film& film, double expected, int c = 0) {
  double diff = 0, var = 0, sum = 0;
  const int n = film.width() * film.height();
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const auto& st = film.pixel(x, y).stats;
      diff += st.mean[c] - expected;
      var += st.variance_of_mean()[c];
      sum += st.mean[c];
    }
  PooledZ p;
  p.mean = sum / n;
  const double rel_float = 1e-5 * std::abs(expected) * n;  // float rounding of a sure sample
  if (std::sqrt(var) < rel_float) {
    p.exact = true;
    p.z = std::abs(diff) / rel_float;  // < 1 within float precision
  } else {
    p.z = diff / std::sqrt(var);
  }
  return p;
}

Scene load_text(const std::string& text) { return load_scene_from_string(text, "test.pov"); }
Scene load_file(const std::string& name, int w = 8, int h = 8) {
  LoadOptions o;
  o.image_width = w;
  o.image_height = h;
  return load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/" + name, o);
}

// A Lambertian floor y = 0 of albedo 0.5 under `light`; a tiny orthographic film straight down
// at the origin, so every pixel sees the irradiance at the origin, L = rho E / pi.
Setup floor_under(const std::string& light) {
  Setup s;
  s.scene = load_text("#include \"ris.inc\"\n" + light +
                      "\nplane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 "
                      "} } }\n");
  s.scene.camera = make_orthographic_camera(Vec3(0, 0.5f, 0), Vec3(0, -1, 0), Vec3(1e-3f, 0, 0),
                                            Vec3(0, 0, 1e-3f));
  return s;
}

// docs/analytic-oracles.md § A.3: a receiver under the corner of an a x b rectangle at height c.
double f_corner(double a, double b, double c) {
  const double x = a / c, y = b / c;
  return (x / std::sqrt(1 + x * x) * std::atan(y / std::sqrt(1 + x * x)) +
          y / std::sqrt(1 + y * y) * std::atan(x / std::sqrt(1 + y * y))) /
         (2 * kPiD);
}

}  // namespace

TEST_CASE("the furnace gives Le times the truncated series at K 0 1 3 and Le over 1 minus r at K 32",
          "[analytic][ch10]") {
  // scenes/furnace.pov: a closed sphere of albedo r = 0.5 emitting Le = 1 (docs/analytic-oracles.md
  // § A.5).
  for (int k : {0, 1, 3, 32}) {
    Setup s;
    s.scene = load_file("furnace.pov");
    s.max_depth = k;
    const double expected = (1 - std::pow(0.5, k + 1)) / 0.5;
    Film film(s.size, s.size);
    render_setup(film, s, k == 32 ? 64 : 128);
    const PooledZ p = pooled_z(film, expected);
    INFO("K " << k << " expected " << expected << " mean " << p.mean << " z " << p.z);
    CHECK(std::abs(p.z) < kZ);
    // It can fail: one more or one fewer bounce is far outside.
    if (k < 32) {
      CHECK(std::abs(pooled_z(film, expected + std::pow(0.5, k + 1)).z) > kZ);
      if (k > 0) CHECK(std::abs(pooled_z(film, expected - std::pow(0.5, k)).z) > kZ);
    }
  }
}

TEST_CASE("every heuristic is unbiased in the furnace at K 3", "[analytic][ch10]") {
  // Inside a sphere, area sampling's pdf_sa = cos/pi is exactly the cosine pdf, so for the maximum
  // heuristic every sample is a tie (mis.hpp, "Ties").
  const double expected = 1.875;
  for (const MisParams& h : kHeuristics)
    for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
      Setup s;
      s.scene = load_file("furnace.pov");
      s.max_depth = 3;
      s.mis = h;
      s.light_sampling = mode;
      Film film(s.size, s.size);
      render_setup(film, s, 64);
      const PooledZ p = pooled_z(film, expected);
      INFO(heuristic_name(h.heuristic) << " area " << (mode == LightSamplingMode::Area) << " mean "
                                       << p.mean << " z " << p.z);
      CHECK(std::abs(p.z) < kZ);
    }
}

TEST_CASE("the maximum heuristic's weights sum to one on every furnace path", "[analytic][ch10]") {
  // Every vertex is a tie of p_light and p_bsdf, which light sampling and the BSDF hit evaluate
  // with different rounding. When both split the tie (w = 1/2 each), every path carries
  // Le (1 + r + ... + r^K) exactly, as under the balance heuristic: the film's variance is zero to
  // float precision (PooledZ::exact). The textbook rule (tie = 0) lets rounding decide, a path then
  // gets both strategies' contributions or neither, and the variance is not zero.
  for (int k : {1, 3})
    for (float tie : {kMisTieTolerance, 0.0f}) {
      Setup s;
      s.scene = load_file("furnace.pov");
      s.max_depth = k;
      s.mis = {Heuristic::Maximum, 2.0f, 0.1f, tie};
      Film film(s.size, s.size);
      render_setup(film, s, 64);
      const double expected = (1 - std::pow(0.5, k + 1)) / 0.5;
      const PooledZ p = pooled_z(film, expected);
      INFO("K " << k << " tie " << tie << " mean " << p.mean << " z " << p.z);
      CHECK(p.exact == (tie > 0));
      if (p.exact) CHECK(p.z < 1);
    }
}

TEST_CASE("the floor under a RectLight matches Lambert's closed form for every heuristic",
          "[analytic][ch10][exercise][ex_bsdf_hit_weight]") {
  // A 1 x 2 rectangle of Le = 10 facing down at height 1 (Edge1 x Edge2 = x x z = -y). Its back
  // is black and reflects nothing, so the answer is the same at any K >= 1: rho Le F with
  // F = 4 F_corner(0.5, 1, 1). Double counting (light sample plus BSDF hit, unweighted) would
  // give twice the reflected light.
  const double expected = 0.5 * 10 * 4 * f_corner(0.5, 1.0, 1.0);
  for (const MisParams& h : kHeuristics)
    for (int k : {1, kDefaultMaxDepth}) {
      Setup s = floor_under("RectLight(<0, 1, 0>, x, 2*z, 10)");
      s.mis = h;
      s.max_depth = k;
      Film film(s.size, s.size);
      render_setup(film, s, 256);
      const PooledZ p = pooled_z(film, expected);
      INFO(heuristic_name(h.heuristic) << " K " << k << " expected " << expected << " mean "
                                       << p.mean << " z " << p.z);
      CHECK(std::abs(p.z) < kZ);
      CHECK(std::abs(pooled_z(film, 1.02 * expected).z) > kZ);
    }
}

TEST_CASE("the BSDF hit's weight and the light sample's weight sum to one for every heuristic",
          "[unit][ch10][exercise][ex_bsdf_hit_weight]") {
  // Veach 1997, 9.2: the two strategies' weights of one direction sum to 1, so the light is counted
  // once. From receivers x under a RectLight, light samples (wi, pdf_sa) and the emitter point the
  // ray along wi hits: the light sample's weight h(p_light, p_bsdf) (light_sample_mis) plus
  // bsdf_hit_weight with a BSDF pdf p_bsdf over many decades must be 1; after the camera or a delta
  // lobe the BSDF ray's emission counts in full, as does an emitter that Lights cannot sample (the
  // emissive plane far below).
  const Scene scene = load_text(
      "#include \"ris.inc\"\nRectLight(<0, 1, 0>, x, 2*z, 10)\n"
      "plane { y, -5 texture { pigment { rgb 0 } finish { ambient 0 diffuse 0 emission 1 } } }\n");
  const World world(scene, 1);
  const Lights lights(scene, LightSamplingMode::SolidAngle);
  REQUIRE(lights.size() == 1);
  Pcg32 rng(10, 3);
  int checked = 0;
  for (int k = 0; k < 4000; ++k) {
    const Vec3 x(rng.next_float() * 3 - 1.5f, rng.next_float() * 0.9f - 0.5f, rng.next_float() * 4 - 2);
    LightSample ls;
    if (!lights.sample(x, Vec3(0.0f), rng.next_float(), Vec2(rng.next_float(), rng.next_float()), &ls)) continue;
    SurfaceHit hit;
    REQUIRE(world.intersect(Ray{x, ls.wi}, &hit));
    REQUIRE(lights.light_of(hit.shape) == 0);
    const float pdf_bsdf = std::exp(rng.next_float() * 20 - 10);
    const MisParams& mis = kHeuristics[k % 4];
    const float w_light = mis_weight_2(mis, ls.pdf_sa, pdf_bsdf);
    const float w_bsdf = bsdf_hit_weight(mis, lights, PrevVertex{x, pdf_bsdf, false}, hit, ls.wi);
    INFO(heuristic_name(mis.heuristic) << " p_light " << ls.pdf_sa << " p_bsdf " << pdf_bsdf << " w_light "
                                       << w_light << " w_bsdf " << w_bsdf);
    REQUIRE(w_light + w_bsdf == Approx(1.0f).margin(1e-4));
    CHECK(bsdf_hit_weight(mis, lights, PrevVertex{x, pdf_bsdf, true}, hit, ls.wi) == 1.0f);
    ++checked;
  }
  CHECK(checked > 3000);
  // Straight down from under the light: the emissive plane, which no light sample reaches.
  const Ray down{Vec3(0, 0, 0), Vec3(0, -1, 0)};
  SurfaceHit plane;
  REQUIRE(world.intersect(down, &plane));
  REQUIRE(lights.light_of(plane.shape) < 0);
  for (const MisParams& mis : kHeuristics)
    for (bool specular : {false, true})
      CHECK(bsdf_hit_weight(mis, lights, PrevVertex{down.origin, 0.3f, specular}, plane, down.dir) == 1.0f);
}

TEST_CASE("the floor under a SphereLight and under a PointLight match their closed forms",
          "[analytic][ch10]") {
  // SphereLight radius 1 at height 3, Le 10: E = pi Le (R/d)^2, L = rho Le / 9 (A.2).
  // PointLight I = 8 at height 2: E = I / d^2 = 2, L = rho E / pi (A.0); NEE alone sees it.
  struct Case {
    const char* sdl;
    double expected;
  } cases[] = {{"SphereLight(<0, 3, 0>, 1, 10)", 0.5 * 10 / 9.0},
               {"PointLight(<0, 2, 0>, 8)", 0.5 * 2 / kPiD}};
  for (const Case& c : cases)
    for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle}) {
      Setup s = floor_under(c.sdl);
      s.light_sampling = mode;
      Film film(s.size, s.size);
      // Area sampling of a sphere wastes the far half and varies more: more samples for it.
      render_setup(film, s, mode == LightSamplingMode::Area ? 4096 : 256);
      const PooledZ p = pooled_z(film, c.expected);
      INFO(c.sdl << " area " << (mode == LightSamplingMode::Area) << " expected " << c.expected
                 << " mean " << p.mean << " z " << p.z << " exact " << p.exact);
      CHECK(std::abs(p.z) < (p.exact ? 1.0 : kZ));
      CHECK(std::abs(pooled_z(film, 1.05 * c.expected).z) > (p.exact ? 1.0 : kZ));
    }
}

TEST_CASE("two lights of unequal power: power and uniform selection both give the sum of their closed forms",
          "[analytic][ch10]") {
  // The RectLight of the test above (Phi = 20 pi) and a SphereLight of radius 0.5, Le 80 at
  // (3, 3, 0) (Phi = 20 pi^2, 3.1 times as much; E = pi Le (R/d)^2 cos theta with d^2 = 18 and
  // cos theta = 3 / sqrt(18)), neither shadowing the other from the origin. The MIS weight of a
  // BSDF ray that hits a light uses Lights::pdf_sa, so its pmf must be the sampler's: with either
  // selection the floor reads the sum of the two closed forms, at K = 1 and at K = 32.
  const double expected =
      0.5 * 10 * 4 * f_corner(0.5, 1.0, 1.0) + 0.5 * 80 * 0.25 / 18 * (3 / std::sqrt(18.0));
  for (LightSelection selection : {LightSelection::Power, LightSelection::Uniform})
    for (const MisParams& h : {kHeuristics[0], kHeuristics[1]})
      for (int k : {1, kDefaultMaxDepth}) {
        Setup s = floor_under("RectLight(<0, 1, 0>, x, 2*z, 10)\nSphereLight(<3, 3, 0>, 0.5, 80)");
        s.mis = h;
        s.max_depth = k;
        s.light_selection = selection;
        Film film(s.size, s.size);
        // By power the RectLight, which gives 80 % of the light, gets 24 % of the light samples:
        // more variance, so more samples to resolve the 2 % below.
        render_setup(film, s, selection == LightSelection::Power ? 4096 : 1024);
        const PooledZ p = pooled_z(film, expected);
        INFO(light_selection_name(selection) << " " << heuristic_name(h.heuristic) << " K " << k
                                             << " expected " << expected << " mean " << p.mean << " z " << p.z);
        CHECK(std::abs(p.z) < kZ);
        CHECK(std::abs(pooled_z(film, 1.02 * expected).z) > kZ);
      }
}

TEST_CASE("a convex diffuse object under a constant sky has radiance albedo times the sky", "[analytic][ch10]") {
  // background { rgb 2 } is an environment of radiance 2 in every open direction; a sphere of albedo
  // 0.5 reflects it: every reflected path escapes (the sphere is convex) and carries 0.5 x 2 = 1.
  Setup s;
  s.scene = load_text("background { rgb 2 }\nsphere { 0, 1 pigment { rgb 0.5 } finish { diffuse 1 } }");
  s.scene.camera = make_orthographic_camera(Vec3(0, 0, -3), Vec3(0, 0, 1), Vec3(1e-3f, 0, 0), Vec3(0, 1e-3f, 0));
  Film film(s.size, s.size);
  render_setup(film, s, 16);
  const PooledZ on = pooled_z(film, 1.0);
  INFO("mean " << on.mean << " z " << on.z);
  CHECK(std::abs(on.z) < kZ);
  CHECK(std::abs(pooled_z(film, 2.0).z) > kZ);  // the sky seen directly would be 2
  // Looking away from the sphere the camera sees the sky itself.
  s.scene.camera = make_orthographic_camera(Vec3(0, 0, -3), Vec3(0, 0, -1), Vec3(1e-3f, 0, 0), Vec3(0, 1e-3f, 0));
  Film sky(s.size, s.size);
  render_setup(sky, s, 4);
  CHECK(std::abs(pooled_z(sky, 2.0).z) < kZ);
  const auto names = s.scene.effects.names();
  CHECK(std::find(names.begin(), names.end(), "environment") != names.end());
  // A chapter that does not simulate the environment refuses the scene at the background, exit 2.
  const std::string scene = std::string(RIS_TEST_OUTPUT_DIR) + "/sky.pov";
  std::ofstream(scene) << "camera { location -3 * z look_at 0 }\n  background { rgb 2 }\nsphere { 0, 1 }\n";
  CHECK(run("(" + bin("ch09_next_event") + " " + scene + " --size 8x8 --spp 1 --quiet 2> " + scene + ".err)") == 2);
  CHECK(slurp(scene + ".err").find("sky.pov:2:3: error: an environment") != std::string::npos);
  CHECK(run(bin("ch10_path_mis") + " " + scene + " --size 8x8 --spp 1 --quiet --out " + scene + ".png") == 0);
}

TEST_CASE("ch10 images are bit-identical for 1 and 2 threads", "[analytic][ch10]") {
  for (const char* name : {"cornell_box.pov", "glass.pov", "dof.pov", "motion_blur.pov"}) {
    Setup s;
    s.scene = load_file(name, 24, 24);
    s.size = 24;
    s.max_depth = 6;
    Film one(s.size, s.size), two(s.size, s.size);
    render_setup(one, s, 4, 1);
    render_setup(two, s, 4, 2);
    bool identical = true;
    double sum = 0;
    for (int y = 0; y < s.size; ++y)
      for (int x = 0; x < s.size; ++x) {
        identical = identical && one.pixel(x, y).stats.mean == two.pixel(x, y).stats.mean;
        sum += one.pixel(x, y).stats.mean.x;
      }
    INFO(name);
    CHECK(identical);
    CHECK(sum > 0);
  }
}

TEST_CASE("ch08 ch09 and ch10 agree on the Cornell box over the image and per 8x8 block",
          "[analytic][ch10]") {
  // Each binary renders the same Cornell box at K = 3 (PFM, linear). For a pair a, b the pixel
  // differences d_i = a_i - b_i are independent across pixels with mean 0 when both are unbiased,
  // so z = sum d_i / sqrt(sum d_i^2) is a self-normalised z (each d_i^2 estimates Var(d_i), with
  // no assumption of equal variances), over the whole image and over every 8x8 block. The same
  // seed gives the same camera samples (common random numbers): the noise of the pixels on the
  // light's edge cancels in d_i, which keeps the test sharp and leaves it valid.
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch10";
  std::filesystem::create_directories(dir);
  const char* programs[] = {"ch08_path_tracing", "ch09_next_event", "ch10_path_mis"};
  std::vector<Image> images;
  for (const char* p : programs) {
    if (!std::filesystem::exists(bin(p))) {
      WARN("skipped: " << bin(p) << " is not built, so the three-chapter agreement is not tested");
      return;
    }
    const std::filesystem::path out = dir / (std::string(p) + "_cornell.pfm");
    REQUIRE(run(bin(p) + " --max-depth 3 --spp 128 --size 32x24 --seed 3 --threads 2 --quiet --out " +
                out.string() + " " + RIS_SOURCE_DIR + "/scenes/cornell_box.pov") == 0);
    images.push_back(read_image(out.string()));
  }
  // The control: ch10 at K = 2 (one bounce short, 4 % darker) must be told apart from ch09 at K = 3.
  const std::filesystem::path short_path = dir / "ch10_path_mis_cornell_k2.pfm";
  REQUIRE(run(bin("ch10_path_mis") + " --max-depth 2 --spp 128 --size 32x24 --seed 3 --threads 2" +
              " --quiet --out " + short_path.string() + " " + RIS_SOURCE_DIR +
              "/scenes/cornell_box.pov") == 0);
  images.push_back(read_image(short_path.string()));
  const int w = images[0].width(), h = images[0].height();
  const auto z_over = [&](int a, int b, int c, int x0, int y0, int x1, int y1) {
    double sum = 0, sum2 = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) {
        const double d = double(images[a].at(x, y)[c]) - double(images[b].at(x, y)[c]);
        sum += d;
        sum2 += d * d;
      }
    return sum2 > 0 ? sum / std::sqrt(sum2) : 0.0;
  };
  for (int c = 0; c < 3; ++c) CHECK(std::abs(z_over(1, 3, c, 0, 0, w, h)) > kZ);
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b)
      for (int c = 0; c < 3; ++c) {
        const auto z_block = [&](int x0, int y0, int x1, int y1) {
          return z_over(a, b, c, x0, y0, x1, y1);
        };
        INFO(programs[a] << " vs " << programs[b] << " channel " << c);
        CHECK(std::abs(z_block(0, 0, w, h)) < kZ);
        for (int by = 0; by + 8 <= h; by += 8)
          for (int bx = 0; bx + 8 <= w; bx += 8) {
            INFO("block " << bx << ", " << by);
            CHECK(std::abs(z_block(bx, by, bx + 8, by + 8)) < kZ);
          }
      }
}

TEST_CASE("the ch10 binary renders every scene finitely and rejects bad input", "[analytic][ch10]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch10";
  std::filesystem::create_directories(dir);
  int scenes = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RIS_SOURCE_DIR) + "/scenes")) {
    if (entry.path().extension() != ".pov") continue;
    ++scenes;
    const std::string stem = entry.path().stem().string();
    const std::filesystem::path stats = dir / (stem + ".json");
    std::filesystem::remove(stats);
    INFO(stem);
    REQUIRE(run(bin("ch10_path_mis") + " --heuristic balance --max-depth 8 --spp 2 --size 16x12" +
                " --threads 2 --quiet --stats " + stats.string() + " " + entry.path().string()) ==
            0);
    const std::string json = slurp(stats);
    CHECK(json.find("\"program\": \"ch10_path_mis\"") != std::string::npos);
    CHECK(json.find("\"heuristic\": \"balance\"") != std::string::npos);
    CHECK(json.find("\"max_depth\": 8") != std::string::npos);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
  }
  CHECK(scenes >= 5);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  const std::filesystem::path png = dir / "bad.png";
  std::filesystem::remove(png);
  const std::string out = " --spp 1 --size 8x8 --out " + png.string() + " ";
  CHECK(run(bin("ch10_path_mis") + " --heuristic median" + out + scene) == 2);
  CHECK(run(bin("ch10_path_mis") + " --max-depth -1" + out + scene) == 2);
  CHECK(run(bin("ch10_path_mis") + " --max-depth x" + out + scene) == 2);
  CHECK(run(bin("ch10_path_mis") + " --beta 0" + out + scene) == 2);
  CHECK(run(bin("ch10_path_mis") + " --alpha 2" + out + scene) == 2);
  CHECK(run(bin("ch10_path_mis") + out + (dir / "missing.pov").string()) == 2);
  const std::filesystem::path bad = dir / "bad.pov";
  std::ofstream(bad) << "sphere { <0, 0, 0>, 1 texture { pigment { rgb 1 } }\n";
  CHECK(run(bin("ch10_path_mis") + out + bad.string()) == 2);
  CHECK(!std::filesystem::exists(png));
}
