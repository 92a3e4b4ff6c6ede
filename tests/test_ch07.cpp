// Chapter 07, multiple importance sampling of direct light: the weights of the two techniques sum
// to 1 (a property test over random pdfs, 0, huge, tiny and delta); every strategy and heuristic is
// unbiased on the lecture's orthogonal unit squares (slide 7; albedo Le F, F = 0.200044, Howell
// C-14) and on a floor under a sphere light (E = pi Le sin^2(theta_max) cos(omega)) and under two
// of unequal power with both light selections, z-tested with the film's own standard errors; on a
// sharp glossy plate under a tiny and a large light, balance and power MIS have less variance than
// either single technique at equal samples; the --stderr-csv of experiment 2(d); 1/2-thread
// bit-identity; the binary on every scene and on bad input.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/07_mis/mis_radiance.hpp"
#include "common/image/film.hpp"
#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch07;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

// A strategy with a name for INFO and the light sampling mode it runs with.
struct Config {
  std::string name;
  MisOptions options;
  LightSamplingMode mode = LightSamplingMode::Area;
  LightSelection selection = LightSelection::Power;
};

MisOptions options_of(Strategy s, MisParams p = {}, int n_light = 1, int n_bsdf = 1,
                      bool one_sample = false) {
  MisOptions o;
  o.strategy = s;
  o.params = p;
  o.light_samples = n_light;
  o.bsdf_samples = n_bsdf;
  o.one_sample = one_sample;
  return o;
}

// The six heuristics of experiment 3.
std::vector<std::pair<std::string, MisParams>> heuristics() {
  return {{"balance", {Heuristic::Balance}},
          {"power 2", {Heuristic::Power, 2.0f}},
          {"power 3", {Heuristic::Power, 3.0f}},
          {"cutoff 0.1", {Heuristic::Cutoff, 2.0f, 0.1f}},
          {"cutoff 0.3", {Heuristic::Cutoff, 2.0f, 0.3f}},
          {"maximum", {Heuristic::Maximum}}};
}

// Every single strategy, every heuristic in multi-sample MIS (one with unequal counts), and
// one-sample MIS. Light sampling alone uses solid-angle sampling on scenes where area sampling's
// variance is unbounded (a receiver touching the light: docs/analytic-oracles.md § D.7).
std::vector<Config> all_configs(LightSamplingMode light_only_mode) {
  std::vector<Config> c = {
      {"light", options_of(Strategy::Light), light_only_mode},
      {"bsdf", options_of(Strategy::Bsdf), LightSamplingMode::Area},
      {"mis power 2, 3 light + 1 bsdf", options_of(Strategy::Mis, {}, 3, 1),
       LightSamplingMode::Area},
      {"one-sample balance", options_of(Strategy::Mis, {Heuristic::Balance}, 1, 1, true),
       LightSamplingMode::Area},
      {"one-sample power, c_L 2/3", options_of(Strategy::Mis, {}, 2, 1, true),
       LightSamplingMode::SolidAngle}};
  for (const auto& [name, p] : heuristics())
    c.push_back({"mis " + name, options_of(Strategy::Mis, p), LightSamplingMode::Area});
  return c;
}

// The configurations of one sampling model: light or BSDF sampling alone and multi-sample MIS (the
// code of exercise multi_sample_mis), or one-sample MIS (exercise one_sample_mis).
std::vector<Config> configs_of(bool one_sample, LightSamplingMode light_only_mode) {
  std::vector<Config> out;
  for (const Config& c : all_configs(light_only_mode))
    if (c.options.one_sample == one_sample) out.push_back(c);
  return out;
}

// Renders into `film` (empty, of the image size); returns the count of nonfinite samples.
uint64_t render_scene(Film& film, const Scene& scene, const Config& c, uint32_t spp,
                      int threads = 2, uint64_t seed = 7) {
  const Lights lights(scene, c.mode, c.selection);
  const World world(scene, threads);
  const MisRadiance radiance{
      world, lights, fixed_camera_rays(scene.camera, film.width(), film.height()), c.options};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.seed = seed;
  rs.progress = false;
  return render(rs, film, std::cref(radiance)).nonfinite;
}

// spp samples of `sample` per pixel of film, none of them nonfinite: the film's statistics are
// those of the samples (every pixel an independent estimate of the same quantity).
void render_samples(Film& film, const SampleFunction& sample, uint32_t spp) {
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = 2;
  rs.progress = false;
  REQUIRE(render(rs, film, sample).nonfinite == 0);
}

// The image mean and its standard error from the pixels' own variances of the mean (red channel).
struct MeanAndError {
  double mean = 0, se = 0;
};
MeanAndError image_mean(const Film& film) {
  double sum = 0, var = 0;
  const double n = double(film.width()) * film.height();
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      sum += film.pixel(x, y).stats.mean.x;
      var += film.pixel(x, y).stats.variance_of_mean().x;
    }
  return {sum / n, std::sqrt(var) / n};
}

// Pooled z of the pixel means against expected(x, y): sum (mean - e) / sqrt(sum var_of_mean).
double pooled_z(const Film& film, const std::function<double(int, int)>& expected) {
  double diff = 0, var = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      diff += film.pixel(x, y).stats.mean.x - expected(x, y);
      var += film.pixel(x, y).stats.variance_of_mean().x;
    }
  return var > 0 ? diff / std::sqrt(var) : (diff == 0 ? 0 : INFINITY);
}

// The per-sample variance averaged over pixels that all estimate (nearly) the same integral, with
// its standard error from the spread of the per-pixel variances.
struct PooledVariance {
  double mean = 0, se = 0;
};
PooledVariance pooled_variance(const Film& film) {
  std::vector<double> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.push_back(film.pixel(x, y).stats.variance().x);
  double m = 0, s2 = 0;
  for (double a : v) m += a / double(v.size());
  for (double a : v) s2 += (a - m) * (a - m) / double(v.size() - 1);
  return {m, std::sqrt(s2 / double(v.size()))};
}

constexpr double kOrthogonalPlatesMean = 0.5 * 10 * 0.200044;  // albedo Le F (C-14)

// A floor y = 0 of albedo 0.5 under SphereLights, seen straight down from y = 1 over x, z in
// [-1, 1] by an orthographic camera (the rays start below the spheres), and its closed form: each
// sphere of radius r and radiance Le at height h gives E = pi Le (r/d)^2 (h/d)
// (docs/analytic-oracles.md § A.2: sin theta_max = r/d, cos omega = h/d; the sphere is above the
// horizon everywhere), so the floor's radiance is the sum of rho Le r^2 h / d^3, averaged over each
// pixel's footprint by an 8 x 8 midpoint rule.
struct Ball {
  double x, h, z, r, le;
};
constexpr double kFloorAlbedo = 0.5;

Scene spheres_over_floor(const std::vector<Ball>& balls) {
  std::ostringstream sdl;
  sdl << "#version 3.7;\n#include \"ris.inc\"\n"
      << "camera { orthographic location <0, 1, 0> look_at <0, 0, 0> sky z right x up z }\n"
      << "polygon { 5, <-4, 0, -4>, <4, 0, -4>, <4, 0, 4>, <-4, 0, 4>, <-4, 0, -4>\n"
      << "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n";
  for (const Ball& b : balls)
    sdl << "SphereLight(<" << b.x << ", " << b.h << ", " << b.z << ">, " << b.r << ", " << b.le
        << ")\n";
  Scene scene = load_scene_from_string(sdl.str(), "spheres_floor.pov");
  scene.camera =
      make_orthographic_camera(Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(2, 0, 0), Vec3(0, 0, 2));
  return scene;
}

double floor_under_spheres(const std::vector<Ball>& balls, int n, int px, int py) {
  double sum = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j)
      for (const Ball& b : balls) {
        const double x = 2 * ((px + (i + 0.5) / 8) / n - 0.5) - b.x;
        const double z = 2 * (0.5 - (py + (j + 0.5) / 8) / n) - b.z;
        const double d = std::sqrt(b.h * b.h + x * x + z * z);
        sum += kFloorAlbedo * b.le * b.r * b.r * b.h / (d * d * d) / 64;
      }
  return sum;
}

}  // namespace

TEST_CASE("the weights of light and BSDF sampling sum to 1 for any pdfs",
          "[unit][ch07][exercise][ex_technique_weight]") {
  // Veach 1997, 9.2.1: unbiased iff w_L + w_B = 1 where f != 0, and w_t = 0 where p_t = 0.
  Pcg32 rng(2024, 7);
  const float specials[] = {0.0f, 1e-30f, 1e-6f, 1.0f, 1e6f, 1e30f, 3e38f};
  int checked = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const auto [name, p] = heuristics()[trial % 6];
    // Half the pdfs from the special values, half log-uniform over 1e-20 .. 1e20.
    auto draw = [&]() {
      return rng.next_float() < 0.5f ? specials[rng.next_bounded(7)]
                                     : std::pow(10.0f, 40.0f * rng.next_float() - 20.0f);
    };
    const float p_l = draw(), p_b = draw();
    const bool one_sample = trial % 2 == 1;
    const float c_l = one_sample ? (1 + rng.next_bounded(4)) / 5.0f : 0.0f;
    const float n_l = one_sample ? c_l : float(1 + rng.next_bounded(4));
    const float n_b = one_sample ? 1 - c_l : float(1 + rng.next_bounded(4));
    const float w_l = technique_weight(p, n_l, p_l, n_b, p_b, false);
    const float w_b = technique_weight(p, n_b, p_b, n_l, p_l, false);
    INFO(name << " p_L " << p_l << " p_B " << p_b << " n_L " << n_l << " n_B " << n_b << " w_L "
              << w_l << " w_B " << w_b);
    REQUIRE(std::isfinite(w_l));
    REQUIRE(std::isfinite(w_b));
    CHECK(w_l >= 0);
    CHECK(w_b >= 0);
    if (p_l == 0) CHECK(w_l == 0);
    if (p_b == 0) CHECK(w_b == 0);
    if (p_l > 0 || p_b > 0) CHECK(std::abs(w_l + w_b - 1) < 1e-6);
    // Balance and power on q_t = n_t p_t, in double from their definitions (Veach 1997, 9.2.2),
    // where the float products n_t p_t are finite (an infinite q is a delta: mis.hpp).
    const double q_l = double(n_l) * p_l, q_b = double(n_b) * p_b;
    const double beta = p.heuristic == Heuristic::Balance ? 1.0 : double(p.beta);
    const bool finite_q = std::isfinite(n_l * p_l) && std::isfinite(n_b * p_b);
    if ((p.heuristic == Heuristic::Balance || p.heuristic == Heuristic::Power) && q_l > 0 && q_b > 0 &&
        finite_q)
      CHECK(w_l == Approx(1.0 / (1.0 + std::pow(q_b / q_l, beta))).epsilon(1e-4).margin(1e-6));
    ++checked;
  }
  CHECK(checked == 20000);
  // A delta light sample: only light sampling can produce it, weight 1 whatever the pdfs.
  for (const auto& [name, p] : heuristics()) {
    CHECK(technique_weight(p, 1, 0.25f, 1, 0.0f, true) == 1.0f);
    CHECK(technique_weight(p, 1, 0.25f, 1, 1e30f, true) == 1.0f);
  }
  // A technique that takes no samples leaves the other weight 1 (the single strategies), whatever
  // its pdf, even an infinite one (a light seen edge-on: 0 samples x inf is no q at all).
  CHECK(technique_weight({}, 1, 1e-3f, 0, 1e3f, false) == 1.0f);
  for (const auto& [name, p] : heuristics()) CHECK(technique_weight(p, 1, 0.5f, 0, kInfinity, false) == 1.0f);
  // The heuristics are what they say: balance 1/3 for q = (1, 2), power 2 gives 1/5, cutoff 0.6
  // drops q = 1 below 0.6 * 2, maximum gives 0.
  CHECK(technique_weight({Heuristic::Balance}, 1, 1, 2, 1, false) == Approx(1.0 / 3));
  CHECK(technique_weight({Heuristic::Power, 2}, 1, 1, 2, 1, false) == Approx(1.0 / 5));
  CHECK(technique_weight({Heuristic::Cutoff, 2, 0.6f}, 1, 1, 2, 1, false) == 0);
  CHECK(technique_weight({Heuristic::Maximum}, 1, 1, 2, 1, false) == 0);
}

namespace {

// scenes/orthogonal_plates.pov: the orthographic camera covers exactly the receiver, so the image
// mean is albedo Le F = 1.00022 (docs/analytic-oracles.md § A.4).
void check_orthogonal_plates(const std::vector<Config>& configs) {
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/orthogonal_plates.pov");
  const int n = 32;
  for (const Config& c : configs) {
    Film film(n, n);
    REQUIRE(render_scene(film, scene, c, 128) == 0);
    const MeanAndError m = image_mean(film);
    INFO(c.name << ": mean " << m.mean << " se " << m.se << " expected " << kOrthogonalPlatesMean);
    CHECK(std::abs(m.mean - kOrthogonalPlatesMean) < 4.5 * m.se);
    // The test can fail: the standard error is below 1 % of the value.
    CHECK(m.se < 0.01 * kOrthogonalPlatesMean);
  }
}

}  // namespace

TEST_CASE("orthogonal unit squares: light BSDF and multi-sample MIS average albedo Le F",
          "[analytic][ch07][exercise][ex_multi_sample_mis]") {
  check_orthogonal_plates(configs_of(false, LightSamplingMode::SolidAngle));
}

TEST_CASE("orthogonal unit squares: one-sample MIS averages albedo Le F",
          "[analytic][ch07][exercise][ex_one_sample_mis]") {
  check_orthogonal_plates(configs_of(true, LightSamplingMode::SolidAngle));
}

namespace {

void check_sphere_floor(const std::vector<Config>& configs) {
  // The floor under one SphereLight (spheres_over_floor): rho Le r^2 h / d^3.
  const std::vector<Ball> balls = {{0.3, 2.5, -0.4, 1, 3}};
  const Scene scene = spheres_over_floor(balls);
  const int n = 16;
  const auto expected = [&](int px, int py) { return floor_under_spheres(balls, n, px, py); };
  for (const Config& c : configs) {
    Film film(n, n);
    REQUIRE(render_scene(film, scene, c, 256) == 0);
    const double z = pooled_z(film, expected);
    const double z_off = pooled_z(film, [&](int x, int y) { return 1.05 * expected(x, y); });
    INFO(c.name << ": pooled z " << z << ", against 1.05 x the closed form " << z_off);
    CHECK(std::abs(z) < 4.5);
    CHECK(std::abs(z_off) > 4.5);  // the test can fail: 5 % too bright is far outside
  }
}

}  // namespace

TEST_CASE("a floor under a sphere light: light BSDF and multi-sample MIS match the closed form",
          "[analytic][ch07][exercise][ex_multi_sample_mis]") {
  // E = pi Le sin^2(theta_max) cos(omega) (docs/analytic-oracles.md § A.2).
  std::vector<Config> configs = configs_of(false, LightSamplingMode::Area);
  configs.push_back(
      {"mis power, solid angle", options_of(Strategy::Mis), LightSamplingMode::SolidAngle});
  check_sphere_floor(configs);
}

TEST_CASE("a floor under a sphere light: one-sample MIS matches the closed form",
          "[analytic][ch07][exercise][ex_one_sample_mis]") {
  check_sphere_floor(configs_of(true, LightSamplingMode::Area));
}

TEST_CASE("one-sample MIS with the balance heuristic has the second moment of the mixture density",
          "[analytic][ch07][exercise][ex_one_sample_mis]") {
  // Veach 1997, 9.2.4: one sample of technique t chosen with probability c_t, weighted by the
  // balance heuristic on c_t p_t, is F = f Le cos / (c_L p_L + c_B p_B) whichever technique drew
  // it, so E[F^2] = integral of (f Le cos)^2 / (c_L p_L + c_B p_B) over the light's directions.
  // Weights on other q (the counts, or the pdfs alone) keep the mean but not this second moment.
  // A Lambertian point (albedo 0.5) under a 2 x 2 RectLight of Le 3 at height 1, area sampling
  // (p_L = d^2 / (A cos_L)), c_L = 2/3; the integral by a midpoint rule over the light.
  const Scene scene = load_scene_from_string(
      "#include \"ris.inc\"\nRectLight(<0.3, 1, 0>, x*2, z*2, 3)\n"
      "plane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n",
      "one_sample.pov");
  const World world(scene, 2);
  const Lights lights(scene, LightSamplingMode::Area);
  SurfaceHit h;
  REQUIRE(world.intersect(Ray{Vec3(0, 0.5f, 0), Vec3(0, -1, 0)}, &h));
  const Vec3 wo(0, 1, 0);
  const Bsdf bsdf(*h.material, h.ns, h.hit.ng);
  const DirectLight direct(world, lights, options_of(Strategy::Mis, {Heuristic::Balance}, 2, 1, true));
  const double c_l = 2.0 / 3, c_b = 1.0 / 3, le = 3, f = 0.5 / kPiD, area = 4;
  double expected = 0;
  const int kGrid = 400;
  for (int i = 0; i < kGrid; ++i)
    for (int j = 0; j < kGrid; ++j) {
      const DVec3 y(0.3 - 1 + 2 * (i + 0.5) / kGrid, 1, -1 + 2 * (j + 0.5) / kGrid);
      const DVec3 x(h.hit.p);
      const double d2 = glm::dot(y - x, y - x), cos_x = (y.y - x.y) / std::sqrt(d2), cos_l = cos_x;
      const double p_l = d2 / (area * cos_l), p_b = cos_x / kPiD;
      const double F = f * le * cos_x / (c_l * p_l + c_b * p_b);
      // dw = cos_L dA / d^2, and E[F^2] = integral of F^2 (c_L p_L + c_B p_B) dw.
      expected += F * F * (c_l * p_l + c_b * p_b) * cos_l / d2 * (area / (kGrid * kGrid));
    }
  Film film(4, 4);
  render_samples(film, [&](int, int, ThreadContext& ctx) { return direct.estimate(h, bsdf, wo, ctx); }, 32768);
  std::vector<double> second;  // E[F^2] per pixel: each pixel is an independent estimate of it
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const auto& st = film.pixel(x, y).stats;
      second.push_back(st.variance().x + st.mean.x * st.mean.x);
    }
  double m = 0, s2 = 0;
  for (double v : second) m += v / 16;
  for (double v : second) s2 += (v - m) * (v - m) / 15;
  const double se = std::sqrt(s2 / 16);
  INFO("E[F^2] measured " << m << " +- " << se << ", integral " << expected);
  CHECK(std::abs(m - expected) < 4.5 * se);
  CHECK(se < 0.01 * expected);  // the test can fail: weights on the pdfs alone are 12 % off here
}

TEST_CASE("two sphere lights of unequal power: both selections match the sum of the closed forms",
          "[analytic][ch07]") {
  // The floor and sphere of the test above (Phi = 4 pi^2 Le r^2 = 118 W) and a second SphereLight
  // of 32 W off to the side. The MIS weights of light and BSDF samples both use the selection pmf
  // (Lights::pdf_sa for a BSDF ray that hits a light), so every strategy that chooses lights reads
  // the sum of the two closed forms whichever pmf chooses them.
  const std::vector<Ball> balls = {{0.3, 2.5, -0.4, 1, 3}, {-2, 1.5, 2, 0.2, 20}};
  const Scene scene = spheres_over_floor(balls);
  const int n = 16;
  const auto expected = [&](int px, int py) { return floor_under_spheres(balls, n, px, py); };
  for (LightSelection selection : {LightSelection::Power, LightSelection::Uniform})
    for (Config c : {Config{"light", options_of(Strategy::Light)},
                     Config{"mis balance", options_of(Strategy::Mis, {Heuristic::Balance})},
                     Config{"mis power", options_of(Strategy::Mis)},
                     Config{"one-sample balance",
                            options_of(Strategy::Mis, {Heuristic::Balance}, 1, 1, true)}}) {
      c.selection = selection;
      Film film(n, n);
      // Area sampling loses the far half of each sphere: 1024 samples resolve 5 % in every case.
      REQUIRE(render_scene(film, scene, c, 1024) == 0);
      const double z = pooled_z(film, expected);
      const double z_off = pooled_z(film, [&](int x, int y) { return 1.05 * expected(x, y); });
      INFO(c.name << ", lights by " << light_selection_name(selection) << ": pooled z " << z
                  << ", against 1.05 x the closed form " << z_off);
      CHECK(std::abs(z) < 4.5);
      CHECK(std::abs(z_off) > 4.5);
    }
}

TEST_CASE("inside the furnace every strategy gives Le plus r Le", "[analytic][ch07]") {
  // scenes/furnace.pov: a closed sphere of albedo r = 0.5 emitting Le = 1, the camera inside; every
  // receiver lies on the emitter and sees the rest of it, E = pi Le, so a pixel reads Le + r Le =
  // 1.5 (docs/analytic-oracles.md § A.5, K = 1). Light samples drawn from hit.p instead of the
  // shadow ray's offset origin lose some to rounding (the point reads as outside the sphere): 1.48.
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov");
  for (LightSamplingMode mode : {LightSamplingMode::Area, LightSamplingMode::SolidAngle})
    for (const Config& base : all_configs(mode)) {
      Config c = base;
      c.mode = mode;
      Film film(12, 12);
      REQUIRE(render_scene(film, scene, c, 32) == 0);
      const MeanAndError m = image_mean(film);
      INFO(c.name << (mode == LightSamplingMode::Area ? " (area)" : " (solid angle)") << ": mean " << m.mean
                  << " se " << m.se);
      CHECK(std::abs(m.mean - 1.5) < 4.5 * m.se + 1e-5);
      CHECK(m.se < 0.004);
      // Area sampling's pdf_sa is exactly the cosine pdf here, so with one sample of each
      // technique every heuristic splits each sample's weight 1/2 : 1/2 and every sample reads
      // 1.5: zero variance to float precision. This needs the weights of the light sample and of
      // the BSDF hit, evaluated with different rounding, to sum to 1 (the maximum heuristic's
      // ties, mis.hpp).
      const MisOptions& o = c.options;
      if (o.strategy == Strategy::Mis && !o.one_sample && o.light_samples == 1 && o.bsdf_samples == 1)
        CHECK(m.se < 1e-6);
    }
}

TEST_CASE("delta lights and mirrors keep weight 1 for the only technique that reaches them",
          "[analytic][ch07][exercise][ex_multi_sample_mis]") {
  // (Light sampling, BSDF sampling and multi-sample MIS; one-sample MIS takes the same weights.)
  // A floor of albedo 0.5 under a PointLight of intensity I at height h: E = I h / d^3, so the
  // floor shows rho I h / (pi d^3); BSDF rays never hit the point, so BSDF sampling alone shows
  // black.
  const double rho = 0.5, intensity = 4, h = 1.5;
  std::ostringstream sdl;
  sdl << "#version 3.7;\n#include \"ris.inc\"\n"
      << "camera { orthographic location <0, 1, 0> look_at <0, 0, 0> sky z right x up z }\n"
      << "polygon { 5, <-4, 0, -4>, <4, 0, -4>, <4, 0, 4>, <-4, 0, 4>, <-4, 0, -4>\n"
      << "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n"
      << "PointLight(<0, " << h << ", 0>, " << intensity << ")\n";
  Scene scene = load_scene_from_string(sdl.str(), "point_floor.pov");
  scene.camera =
      make_orthographic_camera(Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(2, 0, 0), Vec3(0, 0, 2));
  const int n = 8;
  const auto expected = [&](int px, int py) {
    double sum = 0;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) {
        const double x = 2 * ((px + (i + 0.5) / 8) / n - 0.5);
        const double z = 2 * (0.5 - (py + (j + 0.5) / 8) / n);
        const double d = std::sqrt(h * h + x * x + z * z);
        sum += rho * intensity * h / (kPiD * d * d * d) / 64;
      }
    return sum;
  };
  for (const Config& c : configs_of(false, LightSamplingMode::Area)) {
    Film film(n, n);
    REQUIRE(render_scene(film, scene, c, 256) == 0);
    if (c.options.strategy == Strategy::Bsdf) {
      CHECK(image_mean(film).mean == 0);
      continue;
    }
    const double z = pooled_z(film, expected);
    const double z_off = pooled_z(film, [&](int x, int y) { return 1.05 * expected(x, y); });
    INFO(c.name << ": pooled z " << z << ", against 1.05 x the closed form " << z_off);
    CHECK(std::abs(z) < 4.5);
    CHECK(std::abs(z_off) > 4.5);
  }
  // Through the pixel centres (--film-position center) light sampling of the one point light has
  // no randomness left: each pixel is the closed form at its centre, to float rounding.
  {
    const Lights lights(scene, LightSamplingMode::Area);
    const World world(scene, 2);
    const MisRadiance centre{world, lights, fixed_camera_rays(scene.camera, n, n),
                             options_of(Strategy::Light), true};
    RenderSettings rs;
    rs.spp = 2;
    rs.progress = false;
    Film film(n, n);
    REQUIRE(render(rs, film, std::cref(centre)).nonfinite == 0);
    double worst = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const double px = 2 * ((x + 0.5) / n - 0.5), pz = 2 * (0.5 - (y + 0.5) / n);
        const double d = std::sqrt(h * h + px * px + pz * pz);
        const double want = rho * intensity * h / (kPiD * d * d * d);
        worst = std::max(worst, std::abs(film.pixel(x, y).stats.mean.x / want - 1));
      }
    INFO("worst relative error at the pixel centres " << worst);
    CHECK(worst < 1e-5);
  }
  // A perfect mirror (no smooth lobe) under a large RectLight facing down: every strategy sees
  // R Le through the mirror, exactly.
  const std::string mirror_sdl =
      "#version 3.7;\n#include \"ris.inc\"\n"
      "camera { orthographic location <0, 1, 0> look_at <0, 0, 0> sky z right x up z }\n"
      "polygon { 5, <-4, 0, -4>, <4, 0, -4>, <4, 0, 4>, <-4, 0, 4>, <-4, 0, -4>\n"
      "  texture { pigment { rgb 0 } finish { ambient 0 diffuse 0 reflection 0.8 } } }\n"
      "RectLight(<0, 2, 0>, x*10, z*10, 3)\n";
  Scene mirror = load_scene_from_string(mirror_sdl, "mirror_floor.pov");
  mirror.camera =
      make_orthographic_camera(Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(2, 0, 0), Vec3(0, 0, 2));
  for (const Config& c : configs_of(false, LightSamplingMode::Area)) {
    Film film(n, n);
    REQUIRE(render_scene(film, mirror, c, 4) == 0);
    double worst = 0;
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        worst = std::max(worst, std::abs(film.pixel(x, y).stats.mean.x - 0.8 * 3));
    INFO(c.name << ": worst error " << worst);
    CHECK(worst < 1e-5);
  }
}

TEST_CASE("a BSDF sample's light pdf integrates to the lights' selection probabilities",
          "[analytic][ch07][exercise][ex_light_pdf_of_hit]") {
  // The light technique's density over directions, p_light (selection pmf included), integrates to
  // the pmf of each light over the directions where that light is visible, so over BSDF samples
  //     E[ p_light(wi) / p_bsdf(wi) ; wi hits a light ] = sum of the pmfs = 1
  // when every light is fully visible above the receiver (Veach 1997, 9.2: the pdf MIS weighs the
  // BSDF sample with). An emitter that Lights cannot sample has p_light = 0.
  struct Case {
    const char* lights;
    LightSamplingMode mode;
    double expected;
  } cases[] = {
      {"RectLight(<0, 1, 0>, x, 2*z, 10)\nRectLight(<-1.5, 1.5, 0.5>, x, z, 4)", LightSamplingMode::Area, 1},
      {"RectLight(<0, 1, 0>, x, 2*z, 10)\nRectLight(<-1.5, 1.5, 0.5>, x, z, 4)", LightSamplingMode::SolidAngle, 1},
      {"SphereLight(<1.5, 2, 0>, 0.5, 5)\nRectLight(<0, 1, 0>, x, 2*z, 10)", LightSamplingMode::SolidAngle, 1},
      {"plane { y, 3 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 2 } } }",
       LightSamplingMode::Area, 0}};
  for (const Case& c : cases) {
    const Scene scene = load_scene_from_string(
        std::string("#include \"ris.inc\"\n") + c.lights +
            "\nplane { y, 0 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n",
        "light_pdf.pov");
    const World world(scene, 2);
    const Lights lights(scene, c.mode);
    SurfaceHit h;
    REQUIRE(world.intersect(Ray{Vec3(0.1f, 0.5f, 0.2f), Vec3(0, -1, 0)}, &h));
    const Vec3 wo(0, 1, 0);
    const Bsdf bsdf(*h.material, h.ns, h.hit.ng);
    const DirectLight direct(world, lights, options_of(Strategy::Mis));
    // Per sample: (p_light / p_bsdf, 1 when p_light is 0, 1) for a BSDF sample that found emission.
    const auto ratio = [&](int, int, ThreadContext& ctx) {
      const TechniqueSample t = direct.sample_bsdf(h, bsdf, wo, ctx);
      if (!t.valid) return Rgb(0.0f);
      return Rgb(t.pdf_light / t.pdf_bsdf, t.pdf_light == 0.0f ? 1.0f : 0.0f, 1.0f);
    };
    Film film(4, 4);
    render_samples(film, ratio, 16384);
    const MeanAndError m = image_mean(film);
    double found = 0, zero = 0;
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        zero += film.pixel(x, y).stats.mean.y;
        found += film.pixel(x, y).stats.mean.z;
      }
    INFO(c.lights << ": mean " << m.mean << " se " << m.se << " expected " << c.expected
                  << "; fraction of samples that found emission " << found / 16);
    REQUIRE(found > 0.1 * 16);
    if (c.expected == 0) {
      CHECK(m.mean == 0);
      CHECK(zero == Approx(found));
    } else {
      CHECK(std::abs(m.mean - c.expected) < 4.5 * m.se);
      CHECK(m.se < 0.01);  // the test can fail: 1 % of the value
    }
  }
}

TEST_CASE("a sharp glossy plate under a tiny and a large light: MIS beats both single strategies",
          "[analytic][ch07]") {
  // A Phong plate (Ks 0.5, n 400, albedo 0.5) seen at 45 degrees by an orthographic camera over a
  // 0.1 x 0.1 patch, so every pixel estimates nearly the same integral. A large sphere light
  // (r 1, Le 1) sits on the mirror direction: light sampling spreads its samples over a light much
  // wider than the lobe. A small one (r 0.15, Le 44.4, the same power) lights the diffuse part
  // from above: BSDF samples rarely hit it (about 1 in 400: often enough that the sample variance
  // sees the hits, which it would not for a light much smaller still). At equal samples (2 per
  // vertex), balance and power MIS (1 + 1) have a lower variance than light (2) and BSDF (2)
  // sampling, by more than 4 standard errors of the pooled per-pixel variances.
  const std::string sdl =
      "#version 3.7;\n#include \"ris.inc\"\n"
      "camera { orthographic location <0, 1, 0> look_at <0, 0, 0> sky z right x up z }\n"
      "polygon { 5, <-3, 0, -3>, <3, 0, -3>, <3, 0, 3>, <-3, 0, 3>, <-3, 0, -3>\n"
      "  texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 phong 0.5 phong_size 400 } } "
      "}\n"
      "SphereLight(<-2.8284, 2.8284, 0>, 1, 1)\n"
      "SphereLight(<0.3, 2, 0.5>, 0.15, 44.444)\n";
  Scene scene = load_scene_from_string(sdl, "two_lights.pov");
  const Vec3 d = glm::normalize(Vec3(-1, -1, 0));  // the view: the lobe points to -x, up
  scene.camera = make_orthographic_camera(-5.0f * d, d, Vec3(0, 0, 0.1f),
                                          0.1f * glm::normalize(Vec3(-1, 1, 0)));
  const int n = 16;
  const uint32_t spp = 128;
  const Config light{"light x2", options_of(Strategy::Light, {}, 2, 1), LightSamplingMode::Area};
  const Config bsdf{"bsdf x2", options_of(Strategy::Bsdf, {}, 1, 2), LightSamplingMode::Area};
  // Each render's pooled variance, and its image mean with standard error: all strategies must
  // agree on the mean (the glossy case of unbiasedness: independent estimators, z on differences).
  MeanAndError first{};
  auto variance_of = [&](const Config& c) {
    Film film(n, n);
    REQUIRE(render_scene(film, scene, c, spp) == 0);
    const MeanAndError m = image_mean(film);
    if (first.se == 0) first = m;
    INFO(c.name << ": mean " << m.mean << " +- " << m.se << ", first " << first.mean << " +- "
                << first.se);
    CHECK(std::abs(m.mean - first.mean) < 4.5 * std::hypot(m.se, first.se));
    return pooled_variance(film);
  };
  const PooledVariance v_light = variance_of(light), v_bsdf = variance_of(bsdf);
  for (const MisParams p : {MisParams{Heuristic::Balance}, MisParams{Heuristic::Power, 2.0f}}) {
    const Config mis{"mis", options_of(Strategy::Mis, p, 1, 1), LightSamplingMode::Area};
    const PooledVariance v_mis = variance_of(mis);
    INFO(heuristic_name(p.heuristic)
         << ": variance light " << v_light.mean << " +- " << v_light.se << ", bsdf " << v_bsdf.mean
         << " +- " << v_bsdf.se << ", mis " << v_mis.mean << " +- " << v_mis.se);
    CHECK(v_mis.mean + 4 * std::hypot(v_mis.se, v_light.se) < v_light.mean);
    CHECK(v_mis.mean + 4 * std::hypot(v_mis.se, v_bsdf.se) < v_bsdf.mean);
  }
}

TEST_CASE("experiment 2d: the stderr CSV has one row per pixel and the lecture's two trends",
          "[analytic][ch07]") {
  // Light sampling by area is worst next to the light (the 1/r^2 of docs/analytic-oracles.md
  // § D.7), BSDF sampling is worst relative to the value far from it (few directions hit the wall).
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/ch07_csv";
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/orthogonal_plates.pov";
  struct Row {
    double distance, mean, std_dev;
  };
  std::vector<Row> rows[2];
  const char* strategies[2] = {"light", "bsdf"};
  for (int s = 0; s < 2; ++s) {
    const std::string csv = dir + "/" + strategies[s] + ".csv";
    std::filesystem::remove(csv);
    REQUIRE(run(bin("ch07_mis") + " --quiet --size 16x16 --spp 64 --threads 2 --strategy " +
                strategies[s] + " --stderr-csv " + csv + " " + scene) == 0);
    std::istringstream in(slurp(csv));
    std::string line;
    std::getline(in, line);
    CHECK(line == "px,py,distance,mean,std_dev,std_error,emitter,glossy,x");
    while (std::getline(in, line)) {
      Row r;
      int px, py;
      double se;
      int emitter, glossy;
      double x;
      char c;
      std::istringstream l(line);
      l >> px >> c >> py >> c >> r.distance >> c >> r.mean >> c >> r.std_dev >> c >> se >> c >>
          emitter >> c >> glossy >> c >> x;
      REQUIRE(!l.fail());
      // The camera's right is +x, over the receiver's x in [0, 1].
      CHECK(x == Approx((px + 0.5) / 16).margin(1e-6));
      CHECK(glossy == 0);
      CHECK(emitter == 0);  // the camera sees only the receiver
      CHECK(std::isfinite(r.distance));
      CHECK(se == Approx(r.std_dev / 8).epsilon(1e-6));  // 64 samples: std_error = std_dev / 8
      rows[s].push_back(r);
    }
    REQUIRE(rows[s].size() == 256);
    std::sort(rows[s].begin(), rows[s].end(),
              [](const Row& a, const Row& b) { return a.distance < b.distance; });
    // The distances of a unit square seen from the floor lie between 0.5 and sqrt(3).
    CHECK(rows[s].front().distance > 0.5);
    CHECK(rows[s].back().distance < std::sqrt(3.0));
  }
  // The nearest and the farthest 32 pixels (two rows of the image).
  auto average = [](const std::vector<Row>& v, size_t from, size_t to, bool relative) {
    double sum = 0;
    for (size_t i = from; i < to; ++i) sum += relative ? v[i].std_dev / v[i].mean : v[i].std_dev;
    return sum / double(to - from);
  };
  CHECK(average(rows[0], 0, 32, false) > 2 * average(rows[0], 224, 256, false));
  CHECK(average(rows[1], 224, 256, true) > 2 * average(rows[1], 0, 32, true));
}

TEST_CASE("ch07 images are bit-identical for 1 and 2 threads", "[unit][ch07]") {
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/veach_mis.pov";
  for (const char* mode : {"", " --one-sample"}) {
    std::string out[2];
    for (int t = 1; t <= 2; ++t) {
      out[t - 1] = std::string(RIS_TEST_OUTPUT_DIR) + "/ch07_threads_" + std::to_string(t) + ".pfm";
      REQUIRE(run(bin("ch07_mis") + " --quiet --size 48x32 --spp 3 --seed 5 --threads " +
                  std::to_string(t) + mode + " --out " + out[t - 1] + " " + scene) == 0);
    }
    const std::string a = slurp(out[0]), b = slurp(out[1]);
    INFO("mode '" << mode << "'");
    CHECK(a.size() > 48 * 32 * 12);
    CHECK(a == b);
  }
}

TEST_CASE("ch07 exits 2 on a bad option or a bad scene and writes nothing", "[unit][ch07]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/ch07_bad";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/bad.pov") << "#version 3.7;\nsphere { <0, 0, 0>, }\n";
  const std::string good = std::string(RIS_SOURCE_DIR) + "/scenes/orthogonal_plates.pov";
  const std::string outs =
      " --out " + dir + "/a.png --stats " + dir + "/a.json --stderr-csv " + dir + "/a.csv ";
  const std::string ch07 = bin("ch07_mis");
  CHECK(run(ch07 + outs + dir + "/bad.pov") == 2);
  CHECK(run(ch07 + outs + dir + "/missing.pov") == 2);
  CHECK(run(ch07 + " --strategy both" + outs + good) == 2);
  CHECK(run(ch07 + " --heuristic median" + outs + good) == 2);
  CHECK(run(ch07 + " --beta 0" + outs + good) == 2);
  CHECK(run(ch07 + " --alpha 1.5" + outs + good) == 2);
  CHECK(run(ch07 + " --light-samples 0" + outs + good) == 2);
  CHECK(run(ch07 + " --bsdf-samples -1" + outs + good) == 2);
  CHECK(run(ch07 + " --strategy light --one-sample" + outs + good) == 2);
  CHECK(run(ch07 + " --light-sampling cone" + outs + good) == 2);
  CHECK(run(ch07 + " --film-position corner" + outs + good) == 2);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files += e.path().filename() != "bad.pov";
  CHECK(files == 0);
}

TEST_CASE("every scene renders with every strategy with no nonfinite samples", "[unit][ch07]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pov") continue;
    const struct {
      const char *name, *args;
    } runs[] = {{"light", "light --film-position center"},
                {"bsdf", "bsdf"},
                {"mis", "mis --heuristic balance"},
                {"mis", "mis --one-sample"}};
    for (const auto& [strategy, args] : runs) {
      const std::string stats =
          std::string(RIS_TEST_OUTPUT_DIR) + "/ch07_" + entry.path().stem().string() + ".json";
      INFO(entry.path().string() << " --strategy " << args);
      REQUIRE(run(bin("ch07_mis") + " --quiet --size 20x15 --spp 2 --threads 2 --strategy " + args +
                  " --stats " + stats + " " + entry.path().string()) == 0);
      const std::string json = slurp(stats);
      CHECK(json.find("\"program\": \"ch07_mis\"") != std::string::npos);
      CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
      CHECK(json.find("\"strategy\": \"" + std::string(strategy) + "\"") != std::string::npos);
    }
    ++scenes;
  }
  CHECK(scenes >= 5);
}
