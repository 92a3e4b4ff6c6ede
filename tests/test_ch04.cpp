// Chapter 04, glossy reflection: the chapter's BSDF-sampling estimator with its three strategies
// (lobe, cosine, uniform) in scenes built in code. A glossy plate in a white furnace (an emitting
// enclosure of Le = 1 that reflects nothing) shows the lobe's directional albedo A(theta_o),
// checked against a quadrature (and that against table A.9); lobe sampling has the lowest variance
// for a sharp lobe; a Lambertian floor under a spherical emitter matches the closed form; a mirror
// shows the emitter exactly; 1/2-thread bit-identity; the binary on every scene and on bad input.
// Cook's branching (--branch N): the furnace's K-truncated series for every N, with exactly
// 1 + N + ... + N^K rays a camera ray; N = 1 and N = 4 agree on glossy.pov.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/04_glossy/glossy.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;
using namespace ris::ch04;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

constexpr BsdfSampling kStrategies[] = {BsdfSampling::Lobe, BsdfSampling::Cosine,
                                        BsdfSampling::Uniform};
const char* name_of(BsdfSampling s) {
  return s == BsdfSampling::Lobe ? "lobe" : s == BsdfSampling::Cosine ? "cosine" : "uniform";
}

// The directional albedo of the modified Phong lobe with Ks = 1, by quadrature in the lobe frame
// (the lobe's own warp, cos alpha = xi^(1/(n+1)), makes the integrand smooth but for the horizon):
//   A(theta_o) = (n+2)/(n+1) integral over [0,1]^2 of max(0, cos theta_i) dxi dv,
//   cos theta_i = cos alpha cos theta_o + sin alpha sin theta_o cos(2 pi v).
double phong_albedo(double n, double theta_o) {
  const int kSteps = 1200;
  double sum = 0;
  for (int i = 0; i < kSteps; ++i) {
    const double cos_a = std::pow((i + 0.5) / kSteps, 1.0 / (n + 1));
    const double sin_a = std::sqrt(std::max(0.0, 1 - cos_a * cos_a));
    for (int j = 0; j < kSteps; ++j) {
      const double c = cos_a * std::cos(theta_o) +
                       sin_a * std::sin(theta_o) * std::cos(2 * kPiD * (j + 0.5) / kSteps);
      sum += std::max(0.0, c);
    }
  }
  return (n + 2) / (n + 1) * sum / (double(kSteps) * kSteps);
}

double radians(double deg) { return deg * kPiD / 180; }

// A sphere and the plane y = 0 of the given materials.
SceneSphere sphere_of(const Vec3& centre, float radius, int material) {
  SceneSphere s;
  s.geom = Sphere{centre, radius};
  s.material = material;
  return s;
}
ScenePlane floor_of(int material) {
  ScenePlane p;
  p.geom = Plane{Vec3(0, 1, 0), 0.0f};
  p.material = material;
  return p;
}

// An emitting enclosure (Le = 1, albedo 0) around the origin, with the plane y = 0 of `surface`
// inside it.
Scene furnace_scene(const Material& surface, float le = 1.0f) {
  Scene scene;
  Material enclosure;
  enclosure.emission = Rgb(le);
  scene.materials = {Material{}, enclosure, surface};
  scene.spheres = {sphere_of(Vec3(0.0f), 100.0f, 1)};
  scene.planes = {floor_of(2)};
  return scene;
}

// An orthographic camera whose parallel rays meet the plane y = 0 at angle theta_o from its normal,
// through a 0.2 x 0.2 film rectangle centred 20 units from the origin (above the plane even at
// 89 degrees, where the film's lower edge would dip below it at 5 units).
CameraDesc oblique_camera(double theta_o) {
  const Vec3 d(float(std::sin(theta_o)), float(-std::cos(theta_o)), 0.0f);
  const Vec3 up(float(std::cos(theta_o)), float(std::sin(theta_o)), 0.0f);
  return make_orthographic_camera(-20.0f * d, d, Vec3(0, 0, 0.2f), 0.2f * up);
}

// Renders into `film` (size x size, empty).
void render_scene(Film& film, const World& world, const CameraDesc& camera, BsdfSampling strategy,
                  uint32_t spp, int threads = 2, int bsdf_samples = 1) {
  const int size = film.width();
  const GlossyRadiance radiance{world, fixed_camera_rays(camera, size, size), strategy,
                                bsdf_samples};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.progress = false;
  rs.seed = 11;
  const RenderResult r = render(rs, film, std::cref(radiance));
  REQUIRE(r.nonfinite == 0);
  REQUIRE(r.spp == spp);
}

// Pooled z of the pixel means against expected(x, y), red channel, with the film's own standard
// errors: z = sum (mean_i - e_i) / sqrt(sum var_of_mean_i).
double pooled_z(const Film& film, const std::function<double(int, int)>& expected) {
  double diff = 0, var = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const auto& s = film.pixel(x, y).stats;
      diff += s.mean.x - expected(x, y);
      var += s.variance_of_mean().x;
    }
  return var > 0 ? diff / std::sqrt(var) : (diff == 0 ? 0 : INFINITY);
}

// The per-sample variance averaged over pixels (all pixels estimate the same integral) and its
// standard error from the spread of the per-pixel variances.
struct PooledVariance {
  double mean = 0, standard_error = 0;
};
PooledVariance pooled_variance(const Film& film) {
  std::vector<double> v;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) v.push_back(film.pixel(x, y).stats.variance().x);
  double m = 0, s2 = 0;
  for (double a : v) m += a / v.size();
  for (double a : v) s2 += (a - m) * (a - m) / (v.size() - 1);
  return {m, std::sqrt(s2 / v.size())};
}

Material phong_plate(float n) {
  Material m;
  m.phong_ks = 1.0f;
  m.phong_n = n;
  return m;
}

}  // namespace

TEST_CASE("the Phong albedo quadrature reproduces table A.9", "[unit][ch04]") {
  // A.9, A(theta_o) for Ks = 1 (3 decimals there).
  const struct {
    double n, deg, albedo;
  } rows[] = {{1, 45, 0.755},   {1, 85, 0.363},   {10, 60, 0.505},  {10, 85, 0.171},
              {100, 75, 0.259}, {100, 85, 0.098}, {100, 89, 0.049}, {1000, 0, 1.000}};
  for (const auto& r : rows) {
    INFO("n " << r.n << " theta " << r.deg);
    CHECK(std::abs(phong_albedo(r.n, radians(r.deg)) - r.albedo) < 6e-4);
  }
}

TEST_CASE("white furnace: a glossy plate shows its directional albedo for every strategy",
          "[analytic][ch04]") {
  for (float n : {1.0f, 10.0f, 100.0f}) {
    const Scene scene = furnace_scene(phong_plate(n));
    const World world(scene, 2);
    for (double deg : {0.0, 45.0, 75.0}) {
      const double albedo = phong_albedo(n, radians(deg));
      for (BsdfSampling s : kStrategies) {
        INFO("n " << n << " theta " << deg << " " << name_of(s) << " A " << albedo);
        Film film(16, 16);
        render_scene(film, world, oblique_camera(radians(deg)), s, 256);
        const double z = pooled_z(film, [&](int, int) { return albedo; });
        INFO("pooled z " << z << " mean " << film.pixel(3, 5).stats.mean.x);
        CHECK(std::abs(z) < 4.5);
      }
    }
  }
}

TEST_CASE("white furnace at grazing incidence: the loss below the horizon is not a bias",
          "[analytic][ch04][exercise][ex_bsdf_sampling_estimate]") {
  // n = 100 at 85 degrees: 19 % of the lobe samples are lost below the horizon (A.9); the plate
  // shows A = 0.098, far from Ks cos(85) = 0.087 and from Ks = 1. Four BSDF samples per pixel
  // sample: a lost one still counts in the four (dividing by the others would be 23 % too bright).
  const Scene scene = furnace_scene(phong_plate(100));
  const World world(scene, 2);
  const double albedo = phong_albedo(100, radians(85));
  for (BsdfSampling s : kStrategies) {
    INFO(name_of(s));
    Film film(16, 16);
    render_scene(film, world, oblique_camera(radians(85)), s, 1024, 2, 4);
    CHECK(std::abs(pooled_z(film, [&](int, int) { return albedo; })) < 4.5);
    CHECK(std::abs(pooled_z(film, [&](int, int) { return std::cos(radians(85)); })) > 4.5);
  }
}

TEST_CASE("lobe sampling has less variance than cosine and cosine less than uniform for n 100",
          "[analytic][ch04]") {
  const Scene scene = furnace_scene(phong_plate(100));
  const World world(scene, 2);
  PooledVariance v[3];
  for (int i = 0; i < 3; ++i) {
    Film film(16, 16);
    render_scene(film, world, oblique_camera(radians(30)), kStrategies[i], 256);
    v[i] = pooled_variance(film);
  }
  INFO("variance lobe " << v[0].mean << " +- " << v[0].standard_error << ", cosine " << v[1].mean
                        << " +- " << v[1].standard_error << ", uniform " << v[2].mean << " +- "
                        << v[2].standard_error);
  const double kSigmas = 4;
  CHECK(v[0].mean + kSigmas * std::hypot(v[0].standard_error, v[1].standard_error) < v[1].mean);
  CHECK(v[1].mean + kSigmas * std::hypot(v[1].standard_error, v[2].standard_error) < v[2].mean);
}

TEST_CASE("a Lambertian floor under a spherical emitter matches the closed form",
          "[analytic][ch04][exercise][ex_bsdf_sampling_estimate]") {
  // Floor y = 0 of albedo rho; a sphere of radius r and radiance Le centred at height h. Where the
  // sphere is wholly above the horizon, the irradiance is E = pi Le (r/d)^2 cos(beta), d the
  // distance to the centre and cos(beta) = h/d (docs/analytic-oracles.md), so L = rho Le r^2 h /
  // d^3.
  const float rho = 0.5f, le = 3.0f, r = 0.5f, h = 2.0f;
  Scene scene;
  Material floor, light;
  floor.albedo = Rgb(rho);
  light.emission = Rgb(le);
  scene.materials = {Material{}, floor, light};
  scene.planes = {floor_of(1)};
  const int size = 16;
  const auto expected = [&](int px, int py) {
    const double x = 0.2 * ((px + 0.5) / size - 0.5), z = 0.2 * (0.5 - (py + 0.5) / size);
    const double d = std::sqrt(double(h) * h + x * x + z * z);
    return rho * le * r * r * h / (d * d * d);
  };
  // Above the floor, and mirrored below it: the floor is lit on its back, where the lobes turn
  // over with the side wo lies on.
  for (const float side : {1.0f, -1.0f}) {
    scene.spheres = {sphere_of(Vec3(0, side * h, 0), r, 2)};
    const World world(scene, 2);
    // Straight at the floor from between it and the sphere: pixel (x, y) sees the floor point at
    // its centre (the mirrored camera flips z, which the symmetric closed form ignores).
    const CameraDesc camera = make_orthographic_camera(Vec3(0, side, 0), Vec3(0, -side, 0),
                                                       Vec3(0.2f, 0, 0), Vec3(0, 0, 0.2f));
    for (BsdfSampling s : kStrategies) {
      INFO(name_of(s) << (side > 0 ? ", from above" : ", from below"));
      Film film(size, size);
      render_scene(film, world, camera, s, 256, 2, 2);
      CHECK(std::abs(pooled_z(film, expected)) < 4.5);
      // The test can fail: a floor 10 % too bright is far outside.
      CHECK(std::abs(pooled_z(film, [&](int x, int y) { return 1.1 * expected(x, y); })) > 4.5);
    }
  }
}

TEST_CASE("a mirror shows the emitter's radiance exactly", "[analytic][ch04]") {
  for (float reflectance : {1.0f, 0.8f}) {
    Material mirror;
    mirror.mirror = Rgb(reflectance);
    const Scene scene = furnace_scene(mirror, 2.0f);
    const World world(scene, 2);
    for (BsdfSampling s : kStrategies) {
      Film film(8, 8);
      render_scene(film, world, oblique_camera(radians(60)), s, 4);
      double worst = 0;
      for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x)
          worst = std::max(worst, std::abs(film.pixel(x, y).stats.mean.x - 2.0 * reflectance));
      INFO(name_of(s) << " R " << reflectance);
      CHECK(worst < 1e-6);
    }
  }
}

TEST_CASE("ch04 images are bit-identical for 1 and 2 threads", "[analytic][ch04]") {
  // A glossy and a mirror sphere on a diffuse floor under an emitting sphere.
  Scene scene;
  Material floor, gloss, mirror, light;
  floor.albedo = Rgb(0.5f);
  gloss.albedo = Rgb(0.2f, 0.1f, 0.1f);
  gloss.phong_ks = 0.7f;
  gloss.phong_n = 50.0f;
  mirror.mirror = Rgb(0.9f);
  light.emission = Rgb(4.0f);
  scene.materials = {Material{}, floor, gloss, mirror, light};
  scene.spheres = {sphere_of(Vec3(-1.1f, 1, 5), 1.0f, 2), sphere_of(Vec3(1.1f, 1, 5), 1.0f, 3),
                   sphere_of(Vec3(0, 5, 4), 1.5f, 4)};
  scene.planes = {floor_of(1)};
  scene.camera = make_look_at_camera(Vec3(0, 1.5f, 0), Vec3(0, 1, 5), Vec3(0, 1, 0), 50.0f, 1.0f);
  const World world(scene, 2);
  for (BsdfSampling s : kStrategies) {
    INFO(name_of(s));
    Film one(24, 24), two(24, 24);
    render_scene(one, world, scene.camera, s, 8, 1);
    render_scene(two, world, scene.camera, s, 8, 2);
    bool identical = true;
    double sum = 0;
    for (int y = 0; y < 24; ++y)
      for (int x = 0; x < 24; ++x) {
        identical = identical && one.pixel(x, y).stats.mean == two.pixel(x, y).stats.mean;
        sum += one.pixel(x, y).stats.mean.x;
      }
    CHECK(identical);
    CHECK(sum > 0);
  }
}

TEST_CASE("the ch04 binary renders every scene and rejects bad input", "[analytic][ch04]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "ch04";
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
    REQUIRE(
        run(bin("ch04_glossy") + " --bsdf-sampling cosine --bsdf-samples 2 --spp 2 --size 16x12" +
            " --threads 2 --quiet --stats " + stats.string() + " " + entry.path().string()) == 0);
    const std::string json = slurp(stats);
    CHECK(json.find("\"program\": \"ch04_glossy\"") != std::string::npos);
    CHECK(json.find("\"bsdf_sampling\": \"cosine\"") != std::string::npos);
    CHECK(json.find("\"bsdf_samples\": 2") != std::string::npos);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
  }
  CHECK(scenes >= 5);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/glossy.pov";
  const std::filesystem::path branch_stats = dir / "branch.json";
  REQUIRE(run(bin("ch04_glossy") + " --branch 2 --max-depth 2 --spp 1 --size 16x12 --quiet --stats " +
              branch_stats.string() + " " + scene) == 0);
  const std::string branch_json = slurp(branch_stats);
  CHECK(branch_json.find("\"branch\": 2") != std::string::npos);
  CHECK(branch_json.find("\"max_depth\": 2") != std::string::npos);
  CHECK(branch_json.find("\"rays_per_camera_ray_closed_scene\": 7") != std::string::npos);
  // --max-depth alone is branch 1: a path tracer with BSDF sampling.
  REQUIRE(run(bin("ch04_glossy") + " --max-depth 4 --spp 1 --size 16x12 --quiet --stats " + branch_stats.string() +
              " " + scene) == 0);
  CHECK(slurp(branch_stats).find("\"branch\": 1") != std::string::npos);
  const std::filesystem::path png = dir / "bad.png";
  std::filesystem::remove(png);
  const std::string out = " --out " + png.string() + " ";
  CHECK(run(bin("ch04_glossy") + " --bsdf-sampling mis" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --bsdf-samples 0" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --bsdf-samples x" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --branch 0" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --branch 2 --bsdf-samples 2" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --max-depth 2 --bsdf-samples 2" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --branch 2 --max-depth -1" + out + scene) == 2);
  CHECK(run(bin("ch04_glossy") + " --spp 2" + out + (dir / "missing.pov").string()) == 2);
  const std::filesystem::path bad = dir / "bad.pov";
  std::ofstream(bad) << "sphere { <0, 0, 0>, 1 texture { pigment { rgb 1 } }\n";
  CHECK(run(bin("ch04_glossy") + " --spp 2" + out + bad.string()) == 2);
  CHECK(!std::filesystem::exists(png));
}

TEST_CASE("sharp lobes at grazing views give finite samples and the right albedo",
          "[stability][ch04]") {
  // n = 1e5 (a float pow of cos alpha near 1 is fragile) seen at 89 degrees: a lobe about 0.2
  // degrees wide, just above the horizon, so A = cos(89 degrees) = 0.01745 (a 1 % error is many
  // standard errors). Every strategy stays finite and >= 0; lobe sampling, the only one that finds
  // such a lobe, stays <= Ks and matches the quadrature.
  const Scene scene = furnace_scene(phong_plate(1e5f));
  const World world(scene, 2);
  const double albedo = phong_albedo(1e5, radians(89));
  for (BsdfSampling s : kStrategies) {
    INFO(name_of(s) << " A " << albedo);
    Film film(8, 8);
    render_scene(film, world, oblique_camera(radians(89)), s, 256);
    double lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < 8; ++y)
      for (int x = 0; x < 8; ++x) {
        lo = std::min(lo, film.pixel(x, y).stats.mean.x);
        hi = std::max(hi, film.pixel(x, y).stats.mean.x);
      }
    CHECK(lo >= 0);
    if (s == BsdfSampling::Lobe) {
      CHECK(hi <= 1);
      CHECK(std::abs(pooled_z(film, [&](int, int) { return albedo; })) < 4.5);
    }
  }
}

namespace {

// Renders `radiance` (any sample function of the chapter) into a fresh w x h film.
template <typename Radiance>
RenderResult render_into(Film& film, const Radiance& radiance, uint32_t spp, uint64_t seed) {
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = 2;
  rs.progress = false;
  rs.seed = seed;
  const RenderResult r = render(rs, film, std::cref(radiance));
  REQUIRE(r.nonfinite == 0);
  return r;
}

// glossy.pov at w x h.
Scene glossy_scene(int w, int h) {
  LoadOptions lo;
  lo.image_width = w;
  lo.image_height = h;
  return load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/glossy.pov", lo);
}

// z of the difference of two films' means over the pixel rectangle [x0, x1) x [y0, y1), channel
// c, with both films' standard errors (pixels and films are independent).
double difference_z(const Film& a, const Film& b, int x0, int y0, int x1, int y1, int c) {
  double diff = 0, var = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const auto& sa = a.pixel(x, y).stats;
      const auto& sb = b.pixel(x, y).stats;
      diff += sa.mean[c] - sb.mean[c];
      var += sa.variance_of_mean()[c] + sb.variance_of_mean()[c];
    }
  return var > 0 ? diff / std::sqrt(var) : (diff == 0 ? 0 : INFINITY);
}

}  // namespace

TEST_CASE("Cook's branching gives the furnace's truncated series for every N with 1 + N + ... + N^K rays",
          "[analytic][ch04]") {
  // A closed sphere of albedo r = 0.5 emitting Le = 1 on both sides, the camera inside: K
  // scattering events give Le (1 + r + ... + r^K) (docs/analytic-oracles.md § A.5) whatever the
  // branching. Uniform hemisphere sampling makes every sample random (its weight is 2 r cos);
  // lobe (cosine) sampling of a Lambertian surface has weight r exactly, so it is exact to float
  // rounding. Every ray hits the sphere, so a camera ray casts exactly 1 + N + ... + N^K rays.
  Scene scene;
  Material wall;
  wall.albedo = Rgb(0.5f);
  wall.emission = Rgb(1.0f);
  scene.materials = {Material{}, wall};
  scene.spheres = {sphere_of(Vec3(0.0f), 2.0f, 1)};
  scene.camera = make_look_at_camera(Vec3(0.2f, -0.1f, 0.3f), Vec3(1, 0.5f, 2), Vec3(0, 1, 0),
                                     90.0f, 4.0f / 3.0f);
  const World world(scene, 2);
  const int w = 12, h = 9;
  for (int K : {0, 1, 3}) {
    const double expected = (1 - std::pow(0.5, K + 1)) / 0.5;
    for (int N : {1, 2, 3}) {
      INFO("K = " << K << ", N = " << N);
      const uint32_t spp = N == 1 ? 64 : N == 2 ? 16 : 8;
      Film random(w, h), exact(w, h);
      const BranchingRadiance uniform{world, fixed_camera_rays(scene.camera, w, h),
                                      BsdfSampling::Uniform, N, K};
      const RenderResult r = render_into(random, uniform, spp, 5);
      CHECK(static_cast<double>(r.rays) == static_cast<double>(r.samples) * branching_rays(N, K));
      if (K > 0) CHECK(std::abs(pooled_z(random, [&](int, int) { return expected; })) < 4.5);
      const BranchingRadiance lobe{world, fixed_camera_rays(scene.camera, w, h), BsdfSampling::Lobe,
                                   N, K};
      render_into(exact, lobe, 2, 6);
      double worst = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          worst = std::max(worst, std::abs(exact.pixel(x, y).stats.mean.x - expected));
      CHECK(worst < 1e-5);
    }
  }
  CHECK(branching_rays(8, 3) == 585.0);
}

TEST_CASE("Cook's branching with N 1 and N 4 agree on glossy.pov per block", "[analytic][ch04]") {
  // The expected image does not depend on N: N = 1 (a path tracer with BSDF sampling) at 16 times
  // the pixel samples of N = 4, K = 2, compared over the image and per 6x6 block in every channel
  // (z of the difference with both films' standard errors).
  const int w = 24, h = 18;
  const Scene scene = glossy_scene(w, h);
  const World world(scene, 2);
  const BranchingRadiance one{world, camera_rays(scene, w, h, CameraEffects::of_chapter(4)), BsdfSampling::Lobe, 1, 2};
  const BranchingRadiance four{world, camera_rays(scene, w, h, CameraEffects::of_chapter(4)), BsdfSampling::Lobe, 4, 2};
  Film a(w, h), b(w, h);
  render_into(a, one, 512, 8);
  render_into(b, four, 32, 9);
  for (int c = 0; c < 3; ++c) {
    INFO("channel " << c);
    CHECK(std::abs(difference_z(a, b, 0, 0, w, h, c)) < 4.5);
    for (int y = 0; y < h; y += 6)
      for (int x = 0; x < w; x += 6) {
        INFO("block " << x << ", " << y);
        CHECK(std::abs(difference_z(a, b, x, y, x + 6, y + 6, c)) < 4.5);
      }
  }
}

TEST_CASE("Cook's branching at depth 1 is the one-bounce estimator bit for bit", "[unit][ch04]") {
  // --branch N --max-depth 1 draws the same directions as --bsdf-samples N (no mirror in the
  // scene) and sums them in the same order.
  const Scene scene = glossy_scene(16, 12);
  const World world(scene, 2);
  const GlossyRadiance glossy{world, camera_rays(scene, 16, 12, CameraEffects::of_chapter(4)), BsdfSampling::Lobe, 3};
  const BranchingRadiance branching{world, camera_rays(scene, 16, 12, CameraEffects::of_chapter(4)), BsdfSampling::Lobe, 3, 1};
  Film a(16, 12), b(16, 12);
  const RenderResult ra = render_into(a, glossy, 4, 3), rb = render_into(b, branching, 4, 3);
  CHECK(ra.rays == rb.rays);
  bool identical = true;
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 16; ++x) identical = identical && a.pixel(x, y).stats.mean == b.pixel(x, y).stats.mean;
  CHECK(identical);
}
