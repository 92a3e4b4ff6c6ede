// Chapter 02, anti-aliasing: the pixel integral of a slanted edge against its exact area fraction,
// tent and Gaussian coverage of a straight edge against the filters' CDFs, the measured
// error-vs-spp slopes of the three samplers, determinism over threads, and the binary's command
// line.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/02_antialiasing/antialiasing.hpp"
#include "common/image/film.hpp"
#include "common/rng.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch02;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

// A 2D "scene": L = 1 on the half-plane n . x < c of the film (x in pixels), 0 elsewhere.
struct Edge {
  double nx = 0, ny = 0, c = 0;
  bool inside(double x, double y) const { return nx * x + ny * y < c; }
};

struct EdgeRadiance {
  Edge edge;
  Rgb operator()(Vec2 p, ThreadContext&) const { return Rgb(edge.inside(p.x, p.y) ? 1.0f : 0.0f); }
};

// The oracle: the exact area of the unit pixel [px, px+1] x [py, py+1] inside the half-plane, by
// clipping the square against the line (Sutherland-Hodgman) and the shoelace formula, in double.
double exact_box_coverage(const Edge& e, double px, double py) {
  const double sx[4] = {px, px + 1, px + 1, px}, sy[4] = {py, py, py + 1, py + 1};
  std::vector<double> cx, cy;
  for (int i = 0; i < 4; ++i) {
    const int j = (i + 1) % 4;
    const double di = e.c - (e.nx * sx[i] + e.ny * sy[i]), dj = e.c - (e.nx * sx[j] + e.ny * sy[j]);
    if (di >= 0) cx.push_back(sx[i]), cy.push_back(sy[i]);
    if ((di >= 0) != (dj >= 0)) {
      const double t = di / (di - dj);
      cx.push_back(sx[i] + t * (sx[j] - sx[i]));
      cy.push_back(sy[i] + t * (sy[j] - sy[i]));
    }
  }
  double area2 = 0;
  for (size_t i = 0; i < cx.size(); ++i) {
    const size_t j = (i + 1) % cx.size();
    area2 += cx[i] * cy[j] - cx[j] * cy[i];
  }
  return std::abs(area2) / 2;
}

void render_edge(Film& film, const Edge& edge, FilterKind filter, SamplerKind sampler, uint32_t spp,
                 int threads, uint64_t seed = 1) {
  const PixelIntegral<EdgeRadiance> integral{EdgeRadiance{edge}, filter};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.sampler = sampler;
  rs.seed = seed;
  rs.progress = false;
  const RenderResult r = render(rs, film, std::cref(integral));
  REQUIRE(r.nonfinite == 0);
  REQUIRE(r.spp == spp);
}

// An edge of slope ~ 0.37 through a 24 x 24 image: 40-odd partly covered pixels.
Edge slanted_edge() {
  const double angle = 0.36;  // radians from the vertical
  return Edge{std::cos(angle), std::sin(angle), 12.3};
}

// Least-squares slope of log(rmse) against log(spp).
double fit_slope(const std::vector<double>& spp, const std::vector<double>& rmse) {
  double mx = 0, my = 0;
  for (size_t i = 0; i < spp.size(); ++i) mx += std::log(spp[i]), my += std::log(rmse[i]);
  mx /= spp.size(), my /= spp.size();
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < spp.size(); ++i) {
    const double dx = std::log(spp[i]) - mx;
    sxy += dx * (std::log(rmse[i]) - my), sxx += dx * dx;
  }
  return sxy / sxx;
}

struct SlopeEstimate {
  double slope = 0, standard_error = 0;
};

// The error-vs-spp slope of one sampler on the unit pixel crossed by random edges: trial t draws a
// random edge (angle uniform, through a uniform point of the pixel) and renders the pixel with the
// sampler seeded by t at every spp. The trials are split into kGroups independent groups; each
// group's RMSE curve gives one slope, and the slope's standard error is the groups' spread.
SlopeEstimate measure_slope(SamplerKind kind, const std::vector<double>& spps) {
  constexpr int kGroups = 8, kTrialsPerGroup = 80;
  std::vector<double> slopes;
  for (int g = 0; g < kGroups; ++g) {
    std::vector<double> rmse;
    for (double spp_d : spps) {
      const uint32_t spp = static_cast<uint32_t>(spp_d);
      double sum_sq = 0;
      for (int t = 0; t < kTrialsPerGroup; ++t) {
        const uint64_t trial = static_cast<uint64_t>(g) * kTrialsPerGroup + t;
        Pcg32 rng(hash_u64(trial), 1000);
        const double phi = 2 * kPi * rng.next_float();
        const double ox = rng.next_float(), oy = rng.next_float();
        const Edge e{std::cos(phi), std::sin(phi), std::cos(phi) * ox + std::sin(phi) * oy};
        Sampler s(kind, spp, trial + 1);
        double sum = 0;
        for (uint32_t i = 0; i < spp; ++i) {
          s.start_pixel_sample(0, 0, i);
          const Vec2 p = film_position(0, 0, FilterKind::Box, s);
          sum += e.inside(p.x, p.y) ? 1.0 : 0.0;
        }
        const double err = sum / spp - exact_box_coverage(e, 0, 0);
        sum_sq += err * err;
      }
      rmse.push_back(std::sqrt(sum_sq / kTrialsPerGroup));
    }
    slopes.push_back(fit_slope(spps, rmse));
  }
  double mean = 0, var = 0;
  for (double s : slopes) mean += s / kGroups;
  for (double s : slopes) var += (s - mean) * (s - mean) / (kGroups - 1);
  return {mean, std::sqrt(var / kGroups)};
}

}  // namespace

TEST_CASE("the clipping oracle gives known areas", "[unit][ch02]") {
  CHECK(exact_box_coverage(Edge{1, 0, 0.25}, 0, 0) == Approx(0.25).margin(1e-15));
  CHECK(exact_box_coverage(Edge{1, 1, 1}, 0, 0) == Approx(0.5).margin(1e-15));
  CHECK(exact_box_coverage(Edge{1, 1, 0.5}, 0, 0) == Approx(0.125).margin(1e-15));
  CHECK(exact_box_coverage(Edge{-1, -1, -1.5}, 0, 0) == Approx(0.125).margin(1e-15));
  CHECK(exact_box_coverage(Edge{1, 0, -3}, 0, 0) == 0.0);
  CHECK(exact_box_coverage(Edge{0, 1, 9}, 2, 3) == Approx(1.0).margin(1e-15));
}

TEST_CASE("box-filtered coverage of a slanted edge is the exact area fraction per pixel",
          "[analytic][ch02]") {
  // Random samples: the pixel mean of N Bernoulli(p) samples. Pixels the edge misses are exact;
  // every pixel with N p (1 - p) >= 10 passes a z-test with the film's standard error at 5 sigma
  // (about 40 pixels: a family false-alarm rate near 1e-5); all partial pixels together pass a
  // pooled z-test with the exact variance sum p (1 - p) / N.
  constexpr int kSize = 24;
  constexpr uint32_t kSpp = 1024;
  const Edge edge = slanted_edge();
  Film film(kSize, kSize);
  render_edge(film, edge, FilterKind::Box, SamplerKind::Random, kSpp, 2);
  int partial = 0, tested = 0;
  double pooled_diff = 0, pooled_var = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double p = exact_box_coverage(edge, x, y);
      const FilmPixel& px = film.pixel(x, y);
      const double mean = px.stats.mean.x;
      INFO("pixel " << x << " " << y << " exact " << p << " mean " << mean);
      REQUIRE(px.stats.count == kSpp);
      if (p == 0.0 || p == 1.0) {
        REQUIRE(mean == p);
        continue;
      }
      ++partial;
      pooled_diff += mean - p;
      pooled_var += p * (1 - p) / kSpp;
      if (kSpp * p * (1 - p) >= 10) {
        ++tested;
        const double se = std::sqrt(px.stats.variance_of_mean().x);
        REQUIRE(se > 0);
        CHECK(std::abs(mean - p) / se < 5);
      }
    }
  CHECK(partial >= 24);
  CHECK(tested >= 15);
  CHECK(std::abs(pooled_diff) / std::sqrt(pooled_var) < 5);
}

TEST_CASE("stratified coverage of a slanted edge is within its deterministic bound",
          "[analytic][ch02]") {
  // With a x b jittered strata, only strata the edge crosses can be wrong, each by at most 1/N, and
  // a line crosses at most a + b - 1 of them: |estimate - p| <= (a + b - 1) / N, for every seed.
  constexpr int kSize = 24;
  constexpr uint32_t kSpp = 1024;
  const Edge edge = slanted_edge();
  Film film(kSize, kSize);
  render_edge(film, edge, FilterKind::Box, SamplerKind::Stratified, kSpp, 2);
  const Sampler grid(SamplerKind::Stratified, kSpp, 1);
  REQUIRE(grid.strata_x() * grid.strata_y() == kSpp);
  const double bound = (grid.strata_x() + grid.strata_y() - 1) / static_cast<double>(kSpp);
  double max_err = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double err = std::abs(film.pixel(x, y).stats.mean.x - exact_box_coverage(edge, x, y));
      INFO("pixel " << x << " " << y << " error " << err);
      REQUIRE(err <= bound);
      max_err = std::max(max_err, err);
    }
  CHECK(max_err > 0);
}

TEST_CASE("tent and Gaussian coverage of a straight edge is the filter's CDF", "[analytic][ch02]") {
  // Edge x < c: pixel i's filtered coverage is P(i + 1/2 + d < c) = F(c - i - 1/2), F the 1D CDF of
  // the filter (tent: (1 + t)^2 / 2 below 0; Gaussian: (1 + erf(t / (s sqrt 2)) / erf(3 / sqrt 2))
  // / 2). One z-test per pixel column with the exact Bernoulli variance, pooled over the column's
  // rows.
  constexpr int kW = 8, kH = 16;
  constexpr uint32_t kSpp = 64;
  const double c = 3.8;
  auto tent_cdf = [](double t) {
    if (t <= -1) return 0.0;
    if (t >= 1) return 1.0;
    return t < 0 ? 0.5 * (1 + t) * (1 + t) : 1 - 0.5 * (1 - t) * (1 - t);
  };
  auto gaussian_cdf = [](double t) {
    if (t <= -kGaussianRadius) return 0.0;
    if (t >= kGaussianRadius) return 1.0;
    return 0.5 *
           (1 + std::erf(t / (kGaussianSigma * std::sqrt(2.0))) / std::erf(3 / std::sqrt(2.0)));
  };
  for (FilterKind kind : {FilterKind::Tent, FilterKind::Gaussian}) {
    Film film(kW, kH);
    render_edge(film, Edge{1, 0, c}, kind, SamplerKind::Random, kSpp, 2);
    for (int x = 0; x < kW; ++x) {
      const double p = kind == FilterKind::Tent ? tent_cdf(c - x - 0.5) : gaussian_cdf(c - x - 0.5);
      double sum = 0;
      for (int y = 0; y < kH; ++y) sum += film.pixel(x, y).stats.mean.x;
      const double mean = sum / kH;
      INFO(filter_kind_name(kind) << " column " << x << " exact " << p << " mean " << mean);
      if (p == 0.0 || p == 1.0) {
        CHECK(mean == p);
        continue;
      }
      CHECK(std::abs(mean - p) / std::sqrt(p * (1 - p) / (kSpp * kH)) < 5);
    }
  }
}

TEST_CASE("stratified and Sobol errors fall faster than random on an edge", "[analytic][ch02]") {
  // RMSE over random edges through one pixel at 16 .. 1024 spp. Random samples: RMSE =
  // sqrt(E[p (1 - p)] / N) exactly, slope -1/2. Jittered strata and scrambled (0,2)-nets on an
  // edge: O(N^-3/4) (Mitchell 1996). Tolerances: 5 standard errors of the measured slopes.
  const std::vector<double> spps = {16, 64, 256, 1024};
  const SlopeEstimate random = measure_slope(SamplerKind::Random, spps);
  const SlopeEstimate stratified = measure_slope(SamplerKind::Stratified, spps);
  const SlopeEstimate sobol = measure_slope(SamplerKind::Sobol, spps);
  INFO("random " << random.slope << " +- " << random.standard_error << ", stratified "
                 << stratified.slope << " +- " << stratified.standard_error << ", sobol "
                 << sobol.slope << " +- " << sobol.standard_error);
  CHECK(std::abs(random.slope + 0.5) < 5 * random.standard_error);
  for (const SlopeEstimate& s : {stratified, sobol}) {
    CHECK(std::abs(s.slope + 0.75) < 5 * s.standard_error);
    const double se_diff = std::hypot(s.standard_error, random.standard_error);
    CHECK(random.slope - s.slope > 5 * se_diff);
  }
  WARN("measured slopes: "
       << "random " << random.slope << " +- " << random.standard_error << ", stratified "
       << stratified.slope << " +- " << stratified.standard_error << ", sobol " << sobol.slope
       << " +- " << sobol.standard_error);
}

TEST_CASE("ch02 images are bit-identical for 1 and 2 threads", "[analytic][ch02]") {
  // A scene built in code (a sphere in front of a wall, both Lambertian) and the 2D edge, with
  // every filter and sampler: the image is a pure function of (scene, options, seed).
  Scene scene;
  Material grey, red;
  grey.albedo = Rgb(0.5f);
  red.albedo = Rgb(0.8f, 0.1f, 0.1f);
  scene.materials = {Material{}, grey, red};
  SceneSphere sphere;
  sphere.geom = Sphere{Vec3(0.3f, 0.1f, 5), 1.0f};
  sphere.material = 2;
  SceneSphere wall;
  wall.geom = Sphere{Vec3(0, 0, 1000), 990.0f};
  wall.material = 1;
  scene.spheres = {sphere, wall};
  scene.camera =
      make_look_at_camera(Vec3(0.0f), Vec3(0, 0, 1), Vec3(0, 1, 0), 40.0f, 40.0f / 30.0f);
  const World world(scene, 2);
  for (FilterKind filter : {FilterKind::Box, FilterKind::Tent, FilterKind::Gaussian})
    for (SamplerKind sampler : {SamplerKind::Random, SamplerKind::Stratified, SamplerKind::Sobol}) {
      INFO(filter_kind_name(filter) << " " << sampler_kind_name(sampler));
      const SceneAntialiaser aa{
          SceneRadiance{world, camera_rays(scene, 40, 30, CameraEffects::of_chapter(2))},
          filter};
      Image images[2];
      for (int threads : {1, 2}) {
        RenderSettings rs;
        rs.spp = 8;
        rs.threads = threads;
        rs.sampler = sampler;
        rs.progress = false;
        Film film(40, 30);
        const RenderResult r = render(rs, film, std::cref(aa));
        REQUIRE(r.nonfinite == 0);
        images[threads - 1] = film.mean_image();
      }
      REQUIRE(images[0].width() == 40);
      bool identical = true;
      double sum = 0;
      for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) {
          const Rgb a = images[0].at(x, y), b = images[1].at(x, y);
          identical = identical && a.x == b.x && a.y == b.y && a.z == b.z;
          sum += a.x;
        }
      CHECK(identical);
      CHECK(sum > 0);
      Film one(24, 24), two(24, 24);
      render_edge(one, slanted_edge(), filter, sampler, 16, 1);
      render_edge(two, slanted_edge(), filter, sampler, 16, 2);
      bool edge_identical = true;
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x)
          edge_identical =
              edge_identical && one.pixel(x, y).stats.mean == two.pixel(x, y).stats.mean;
      CHECK(edge_identical);
    }
}

TEST_CASE("the ch02 binary writes its strategy and rejects a bad command line",
          "[analytic][ch02]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch02";
  std::filesystem::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  const std::string stats = (dir / "tent_sobol.json").string();
  const std::string png = (dir / "tent_sobol.png").string();
  std::filesystem::remove(stats);
  REQUIRE(run(bin("ch02_antialiasing") +
              " --sampler sobol --filter tent --spp 4 --size 32x24 --threads 2 --quiet" +
              " --stats " + stats + " --out " + png + " " + scene) == 0);
  std::ifstream in(stats);
  std::stringstream text;
  text << in.rdbuf();
  const std::string json = text.str();
  CHECK(json.find("\"program\": \"ch02_antialiasing\"") != std::string::npos);
  CHECK(json.find("\"sampler\": \"sobol\"") != std::string::npos);
  CHECK(json.find("\"filter\": \"tent\"") != std::string::npos);
  CHECK(json.find("\"spp\": 4") != std::string::npos);
  CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
  CHECK(std::filesystem::exists(png));
  CHECK(run(bin("ch02_antialiasing") + " --filter mitchell " + scene) == 2);
  CHECK(run(bin("ch02_antialiasing") + " --sampler halton " + scene) == 2);
  CHECK(run(bin("ch02_antialiasing") + " --spp 2 " + (dir / "missing.pov").string()) == 2);
}
