// The smooth dielectric (common/bsdf/bsdf.hpp) as the path tracer uses it. Its sampling by
// chi-square (tests/support/chi2.hpp): the reflect/refract choice with probabilities F and 1 - F
// (F = 1 beyond the critical angle), and glass under a diffuse coat, whose diffuse directions must
// follow pdf_sa while the delta choices keep their share. Energy: the weights average to exactly 1
// when radiance is not scaled (Transport::Importance), and to F + (1 - F)/eta^2 when it is.
// Rendered by ch10 (z-tests with the film's standard errors): a glass slab seen through at 0 and
// 50 degrees transmits (1 - F)/(1 + F) of the light behind it, and a glass sphere inside the
// furnace changes nothing (Le/(1 - r) through it: the dielectric neither creates nor loses energy).
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <optional>
#include <string>

#include "chapters/10_path_mis/path_mis.hpp"
#include "common/bsdf/fresnel.hpp"
#include "common/rng.hpp"
#include "common/sampler.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chi2.hpp"

using namespace ris;

namespace {

constexpr double kZ = 4.5;
constexpr float kIor = 1.5f;
const Vec3 kUp(0, 0, 1);

Material glass(Rgb tint = Rgb(1.0f), Rgb coat = Rgb(0.0f)) {
  Material m;
  m.dielectric = true;
  m.transmission = tint;
  m.ior = kIor;
  m.albedo = coat;
  return m;
}

// wo at polar angle theta (degrees) from +z; inside the glass (below the interface) when inside.
Vec3 incident(double theta_deg, bool inside) {
  const double t = theta_deg * kPiD / 180;
  const Vec3 w(float(std::sin(t)), 0.0f, float(std::cos(t)));
  return inside ? -w : w;
}

// The mean of the film's pixel means (channel 0) and its pooled z against `expected`.
struct Pooled {
  double mean = 0, z = 0;
};
Pooled pooled(const Film& film, double expected) {
  double diff = 0, var = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      diff += film.pixel(x, y).stats.mean.x - expected;
      var += film.pixel(x, y).stats.variance_of_mean().x;
    }
  const int n = film.width() * film.height();
  return {expected + diff / n, var > 0 ? diff / std::sqrt(var) : (diff == 0 ? 0 : INFINITY)};
}

// Renders the scene text with ch10's path tracer (camera replaced when given) into film.
void render_ch10(Film& film, const std::string& sdl, const std::optional<CameraDesc>& camera,
                 int max_depth, uint32_t spp) {
  Scene scene = load_scene_from_string(sdl, "dielectric.pov");
  if (camera) scene.camera = *camera;
  const World world(scene, 2);
  const Lights lights(scene, LightSamplingMode::SolidAngle);
  const ch10::PathMis path{world, lights,
                           fixed_camera_rays(scene.camera, film.width(), film.height()), max_depth,
                           MisParams{}};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = 2;
  rs.progress = false;
  rs.seed = 5;
  const RenderResult r = render(rs, film, std::cref(path));
  REQUIRE(r.nonfinite == 0);
}

}  // namespace

TEST_CASE("chi2 the dielectric reflects with probability F and refracts with 1 - F",
          "[unit][ch10]") {
  // Two cells: x in [0, 1/2) for a reflection, [1/2, 1) for a refraction; the density is 2F and
  // 2(1 - F). From inside beyond the critical angle (41.8 degrees) F = 1: total internal reflection.
  const struct {
    double theta;
    bool inside;
  } cases[] = {{0, false}, {30, false}, {70, false}, {89, false},
               {20, true}, {41, true},  {42.5, true}, {70, true}};
  const int n = 6;  // the cases below the critical angle: the chi-square family
  const Bsdf bsdf(glass(), kUp, kUp);
  for (const auto& c : cases) {
    const Vec3 wo = incident(c.theta, c.inside);
    const double f = fresnel_dielectric(std::abs(wo.z), c.inside ? 1 / kIor : kIor);
    INFO("theta " << c.theta << " inside " << c.inside << " F " << f);
    if (c.inside && c.theta > 41.82) {
      // Total internal reflection: F = 1, one outcome (no chi-square): every sample reflects.
      CHECK(f == 1.0);
      Pcg32 rng(17, 3);
      int refracted = 0;
      for (int i = 0; i < 10000; ++i) {
        BsdfSample s;
        REQUIRE(bsdf.sample(wo, Vec2(rng.next_float(), 0.5f), rng.next_float(),
                            Transport::Radiance, &s));
        refracted += s.wi.z * wo.z < 0;
      }
      CHECK(refracted == 0);
      continue;
    }
    test::Chi2Options o;
    o.name = "dielectric_choice";
    o.nx = 2;
    o.ny = 1;
    o.samples = 100000;
    o.num_tests = n;
    o.seed = 3 + uint64_t(c.theta * 10);
    const test::Chi2Result r = test::chi2_test(
        o, test::Chi2Rect{},
        [&](Vec2 u) -> std::optional<Vec2> {
          BsdfSample s;
          if (!bsdf.sample(wo, Vec2(u.x, 0.5f), u.y, Transport::Radiance, &s)) return std::nullopt;
          if (!s.delta) return std::nullopt;
          return Vec2(s.wi.z * wo.z > 0 ? 0.25f : 0.75f, 0.5f);
        },
        [&](double x, double) { return x < 0.5 ? 2 * f : 2 * (1 - f); });
    INFO(r.message);
    CHECK(r.passed);
    CHECK(r.outside == 0);
  }
}

TEST_CASE("chi2 glass under a diffuse coat samples the coat by pdf_sa and the glass by its share",
          "[unit][ch10]") {
  // The coat's cosine lobe is a density over the hemisphere of wo; the delta choices (reflect,
  // refract) land outside the grid, in the chi2's extra cell, whose expected count is
  // N (1 - the integral of pdf_sa): the lobe choice probability is tested with the lobe's shape.
  const Bsdf bsdf(glass(Rgb(1.0f), Rgb(0.6f)), kUp, kUp);
  for (double theta : {10.0, 60.0, 85.0}) {
    const Vec3 wo = incident(theta, false);
    test::Chi2Options o;
    o.name = "dielectric_coat";
    o.num_tests = 3;
    o.samples = 400000;
    const test::Chi2Result r = test::chi2_test_sphere(
        o,
        [&](Vec2 u) -> std::optional<Vec3> {
          // The lobe choice: a hash of u, independent of the direction's uniform u.
          const uint64_t h = hash_u64(uint64_t(u.x * 0x1p24f), uint64_t(u.y * 0x1p24f));
          const float u_lobe = fraction_to_float(uint32_t(h >> 32));
          BsdfSample s;
          if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &s) || s.delta)
            return std::nullopt;
          return s.wi;
        },
        [&](const DVec3& w) { return double(bsdf.pdf_sa(wo, Vec3(w))); }, 0, 1);
    INFO("theta " << theta << ": " << r.message << " integral " << r.density_integral);
    CHECK(r.passed);
    CHECK(r.density_integral < 0.99);  // the delta choices hold a real share
  }
}

TEST_CASE("dielectric weights average to 1 unscaled and to F plus (1 - F) over eta^2 for radiance",
          "[analytic][ch10]") {
  const Bsdf bsdf(glass(), kUp, kUp);
  constexpr int kSamples = 200000;
  for (bool inside : {false, true})
    for (double theta : {0.0, 35.0, 60.0, 80.0}) {
      const Vec3 wo = incident(theta, inside);
      const float eta = inside ? 1 / kIor : kIor;  // eta_t / eta_i seen from wo
      const double f = fresnel_dielectric(std::abs(wo.z), eta);
      Pcg32 rng(41 + uint64_t(theta), inside ? 2 : 1);
      double sum_i = 0, sum_r = 0, sum_r2 = 0;
      for (int i = 0; i < kSamples; ++i) {
        const Vec2 u(rng.next_float(), rng.next_float());
        const float u_lobe = rng.next_float();
        BsdfSample si, sr;
        REQUIRE(bsdf.sample(wo, u, u_lobe, Transport::Importance, &si));
        REQUIRE(bsdf.sample(wo, u, u_lobe, Transport::Radiance, &sr));
        REQUIRE(si.delta);
        sum_i += si.weight.r;
        sum_r += sr.weight.r;
        sum_r2 += double(sr.weight.r) * sr.weight.r;
      }
      const double mean_r = sum_r / kSamples;
      const double se = std::sqrt(std::max(0.0, sum_r2 / kSamples - mean_r * mean_r) / kSamples);
      const double expected_r = f + (1 - f) / (double(eta) * eta);
      INFO("inside " << inside << " theta " << theta << " F " << f << " radiance mean " << mean_r
                     << " +- " << se << " vs " << expected_r);
      CHECK(sum_i / kSamples == Approx(1.0).epsilon(1e-6));  // every weight is exactly 1
      CHECK(std::abs(mean_r - expected_r) <= kZ * se + 1e-7);
    }
}

TEST_CASE("a rendered glass slab transmits one minus F over one plus F", "[analytic][ch10]") {
  // A slab 0 <= z <= 0.5 of glass, an emissive plane of Le = 1 behind it (z = 3, found by BSDF
  // rays only: an infinite plane is no light). An orthographic camera looks through the slab at
  // angle theta; each internal reflection pair costs F^2, so L = Le (1 - F)^2 sum F^2k
  // = Le (1 - F)/(1 + F) (F = 0.04 at normal incidence: 0.923077). Nothing lights the camera side.
  const std::string sdl =
      "box { <-50, -50, 0>, <50, 50, 0.5> pigment { rgbf 1 } finish { ambient 0 diffuse 0 } "
      "interior { ior 1.5 } }\n"
      "plane { z, 3 pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }\n";
  for (double theta : {0.0, 50.0}) {
    const double t = theta * kPiD / 180;
    const Vec3 dir(float(std::sin(t)), 0.0f, float(std::cos(t)));
    const CameraDesc cam = make_orthographic_camera(-2.0f * dir, dir, Vec3(0, 0.1f, 0),
                                                    0.1f * glm::cross(dir, Vec3(0, 1, 0)));
    Film film(8, 8);
    render_ch10(film, sdl, cam, 64, 256);
    const double f = fresnel_dielectric(float(std::cos(t)), kIor);
    const double expected = (1 - f) / (1 + f);
    const Pooled p = pooled(film, expected);
    INFO("theta " << theta << " F " << f << " expected " << expected << " mean " << p.mean
                  << " z " << p.z);
    CHECK(std::abs(p.z) < kZ);
    CHECK(std::abs(pooled(film, 1 - f).z) > kZ);  // a single interface's transmission is wrong
  }
}

TEST_CASE("a glass sphere inside the furnace changes nothing", "[analytic][ch10]") {
  // scenes/furnace.pov's enclosure (albedo 0.5, Le 1: L = 2 everywhere) with a glass sphere in
  // front of the camera: through it, and at the walls it shadows, L stays 2 when the dielectric
  // conserves energy and radiance is scaled by 1/eta^2 on the way in and back on the way out.
  const std::string sdl =
      "camera { location <0, 0, -1.5> look_at <0, 0, 0> angle 30 }\n"
      "sphere { <0, 0, 0>, 2 pigment { rgb 1 } finish { ambient 0 diffuse 0.5 emission 1 } }\n"
      "sphere { <0, 0, 0>, 0.6 pigment { rgbf 1 } finish { ambient 0 diffuse 0 } "
      "interior { ior 1.5 } }\n";
  Film film(8, 8);
  render_ch10(film, sdl, std::nullopt, 200, 256);
  const Pooled p = pooled(film, 2.0);
  INFO("mean " << p.mean << " z " << p.z);
  CHECK(std::abs(p.z) < kZ);
  CHECK(std::abs(pooled(film, 1.99).z) > kZ);
}
