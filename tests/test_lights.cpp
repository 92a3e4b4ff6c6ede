// Light sampling (common/lights/lights.hpp) against closed forms: irradiance E(x) = mean of L cos / pdf_sa
// without occlusion, by z-tests with the estimator's own standard error (docs/analytic-oracles.md § A.1-A.3),
// in both sampling modes; the cone estimator's variance (A.2); selection by power and uniform (pmfs
// that sum to 1, counts that follow them); pdf_sa of MIS equal to the sampler's for every light kind
// and both selections; tiny, huge, enclosing and horizon lights; emission sampling.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/lights/lights.hpp"
#include "common/rng.hpp"
#include "common/sampling.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/rays.hpp"

using namespace ris;

namespace {

constexpr double kZ = 5.0;  // z-test bound: 5 sigma
const LightSamplingMode kModes[] = {LightSamplingMode::Area, LightSamplingMode::SolidAngle};

const LightSelection kSelections[] = {LightSelection::Power, LightSelection::Uniform};

const char* mode_name(LightSamplingMode m) { return m == LightSamplingMode::Area ? "area" : "solid-angle"; }

struct Estimate {
  double mean = 0, var = 0, m4 = 0;  // sample mean, variance, fourth central moment
  long n = 0, nonfinite = 0;
  double se() const { return std::sqrt(var / double(n)); }
};

// N samples of L cos(theta_x) / pdf_sa (channel average), 0 when sample() refuses.
Estimate estimate(const Lights& lights, const Vec3& x, const Vec3& n_x, long n, uint64_t seed) {
  Pcg32 rng(seed, 0);
  std::vector<double> v(static_cast<size_t>(n));
  Estimate e;
  e.n = n;
  for (auto& value : v) {
    LightSample s;
    float us = rng.next_float();
    Vec2 u(rng.next_float(), rng.next_float());
    value = 0.0;
    if (lights.sample(x, n_x, us, u, &s)) {
      double L = (double(s.L.r) + s.L.g + s.L.b) / 3.0;
      value = L * glm::dot(s.wi, n_x) / s.pdf_sa;
      if (!std::isfinite(value)) {
        ++e.nonfinite;
        value = 0.0;
      }
    }
    e.mean += value;
  }
  e.mean /= double(n);
  for (double value : v) {
    double d = value - e.mean;
    e.var += d * d;
    e.m4 += d * d * d * d;
  }
  e.var /= double(n - 1);
  e.m4 /= double(n);
  return e;
}

// The z-test, plus the float rounding of each sample (1e-5 relative, about 100 ulp) for estimators
// of (nearly) zero variance: the cone of a tiny sphere, the inside of a sphere light.
void require_matches(const Estimate& e, double exact) {
  INFO("estimate " << e.mean << " +- " << e.se() << " exact " << exact << " z " << (e.mean - exact) / e.se());
  CHECK(e.nonfinite == 0);
  CHECK(std::abs(e.mean - exact) <= kZ * e.se() + 1e-5 * std::abs(exact));
}

Vec3 tilted(float deg) {  // the normal +z tilted about the x axis
  float a = glm::radians(deg);
  return Vec3(0.0f, -std::sin(a), std::cos(a));
}

Scene rect_scene(Vec3 center, Vec3 e1, Vec3 e2, Rgb le) {
  Scene sc;
  SceneAreaLight a;
  a.kind = SceneAreaLight::Kind::Rect;
  a.center = center;
  a.edge1 = e1;
  a.edge2 = e2;
  a.le = le;
  sc.area_lights.push_back(a);
  return sc;
}

Scene sphere_scene(Vec3 center, float radius, Rgb le) {
  Scene sc;
  SceneAreaLight a;
  a.kind = SceneAreaLight::Kind::Sphere;
  a.center = center;
  a.radius = radius;
  a.le = le;
  sc.area_lights.push_back(a);
  return sc;
}

// A 1 x 2 rectangle (Phi = 2 pi), a sphere of radius 0.5 and radiance sphere_le
// (Phi = pi^2 mean(sphere_le)) and a point light of I = 0.25 (Phi = pi).
Scene mixed_scene(Rgb sphere_le) {
  Scene sc = rect_scene(Vec3(0, 0, 2), Vec3(1, 0, 0), Vec3(0, -2, 0), Rgb(1.0f));
  Scene ball = sphere_scene(Vec3(3, 0, 2), 0.5f, sphere_le);
  sc.area_lights.push_back(ball.area_lights[0]);
  sc.point_lights.push_back({Vec3(-2, 0, 2), Rgb(0.25f)});
  return sc;
}

// One light of every kind above the receivers (z in [0, 1]), every area light emitting downwards
// (or on both sides): a RectLight (a rectangle: the spherical rectangle in solid-angle mode), a
// skew RectLight (a parallelogram, by area), a SphereLight, emissive sphere, triangle, disc, polygon
// and box, a PointLight and a POV light_source. Powers from 0.63 W (the PointLight) to 12.6 W.
Scene every_kind_scene() {
  return load_scene_from_string(
      "#include \"ris.inc\"\n"
      "#declare E = texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 2 } }\n"
      "RectLight(<0, 0, 3>, y, x, 2)\n"
      "RectLight(<3, 0, 3>, <0.5, 1, 0>, x, 1)\n"
      "SphereLight(<-3, 0, 3>, 0.5, 1)\n"
      "sphere { <0, -3, 3>, 0.4 texture { E } }\n"
      "triangle { <0, 3, 3>, <1, 3, 3>, <0, 4, 3> texture { E } }\n"
      "disc { <3, 3, 3>, z, 0.5 texture { E } }\n"
      "polygon { 5, <-3, 3, 3>, <-2, 3, 3>, <-2, 4, 3>, <-3, 4, 3>, <-3, 3, 3> texture { E } }\n"
      "box { <3, -3, 3>, <3.5, -2.5, 3.5> texture { E } }\n"
      "PointLight(<-3, -3, 3>, 0.05)\n"
      "light_source { <1.5, 1.5, 4> color rgb 0.1 }\n",
      "every_kind.pov");
}

// Lambert's formula (docs/analytic-oracles.md § A.3): E = (L/2) |sum_i Theta_i n . normalize(u_i x u_i+1)|
// for a polygon above the receiver's horizon; angles by angle_between (no acos near 0 and pi).
double lambert_irradiance(const std::vector<Vec3>& poly, const Vec3& x, const Vec3& n, double le) {
  double sum = 0.0;
  for (size_t i = 0; i < poly.size(); ++i) {
    Vec3 a = glm::normalize(poly[i] - x), b = glm::normalize(poly[(i + 1) % poly.size()] - x);
    Vec3 c = glm::cross(a, b);
    sum += double(angle_between(a, b)) * glm::dot(n, glm::normalize(c));
  }
  return 0.5 * le * std::abs(sum);
}

}  // namespace

TEST_CASE("Lambert formula reproduces the oracle values", "[unit][ch03]") {
  std::vector<Vec3> square = {Vec3(-0.5f, -0.5f, 1), Vec3(0.5f, -0.5f, 1), Vec3(0.5f, 0.5f, 1), Vec3(-0.5f, 0.5f, 1)};
  CHECK(lambert_irradiance(square, Vec3(0.0f), Vec3(0, 0, 1), 1.0) / kPiD == Approx(0.239456).epsilon(1e-5));
  // Tilted by 30 degrees (about an edge-parallel axis): 0.207375.
  CHECK(lambert_irradiance(square, Vec3(0.0f), tilted(30), 1.0) / kPiD == Approx(0.207375).epsilon(1e-5));
}

TEST_CASE("rectangle light irradiance matches Lambert at tilted receivers", "[analytic][ch03]") {
  Rgb le(2.0f, 1.0f, 0.5f);
  Scene sc = rect_scene(Vec3(0.3f, 0.2f, 1.0f), Vec3(1.5f, 0, 0), Vec3(0, -1.0f, 0), le);  // emits down (-z)
  std::vector<Vec3> poly = {Vec3(-0.45f, 0.7f, 1), Vec3(1.05f, 0.7f, 1), Vec3(1.05f, -0.3f, 1), Vec3(-0.45f, -0.3f, 1)};
  double le_avg = (2.0 + 1.0 + 0.5) / 3.0;
  for (LightSamplingMode mode : kModes) {
    Lights lights(sc, mode);
    for (float deg : {0.0f, 30.0f, 55.0f}) {
      Vec3 n = tilted(deg);
      INFO(mode_name(mode) << " tilt " << deg);
      require_matches(estimate(lights, Vec3(0.0f), n, 200000, 11), lambert_irradiance(poly, Vec3(0.0f), n, le_avg));
    }
    // Behind the one-sided light: nothing, exactly.
    Estimate back = estimate(lights, Vec3(0.3f, 0.2f, 2.0f), Vec3(0, 0, -1), 1000, 12);
    CHECK(back.mean == 0.0);
  }
}

TEST_CASE("area-sampled rectangle converts its pdf to solid angle", "[analytic][exercise][ch03][ex_light_pdf_sa]") {
  Scene sc = rect_scene(Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(0, -1, 0), Rgb(1.0f));
  Lights lights(sc, LightSamplingMode::Area);
  require_matches(estimate(lights, Vec3(0.0f), tilted(30), 100000, 3), 0.207375 * kPiD);
}

TEST_CASE("solid-angle sampling of a rectangle has lower variance than area sampling", "[analytic][ch03]") {
  // Close to a large light, area sampling's 1/d^2 weights spread widely; the spherical rectangle's
  // weights are Le cos S, bounded. Both means agree with Lambert (above); here the spread.
  Scene sc = rect_scene(Vec3(0, 0, 0.1f), Vec3(4, 0, 0), Vec3(0, -4, 0), Rgb(1.0f));
  Estimate area = estimate(Lights(sc, LightSamplingMode::Area), Vec3(0.0f), Vec3(0, 0, 1), 100000, 5);
  Estimate sa = estimate(Lights(sc, LightSamplingMode::SolidAngle), Vec3(0.0f), Vec3(0, 0, 1), 100000, 5);
  INFO("variance area " << area.var << " solid angle " << sa.var);
  CHECK(sa.var < 0.05 * area.var);
  CHECK(std::abs(area.mean - sa.mean) <= kZ * std::sqrt(area.se() * area.se() + sa.se() * sa.se()));
}

TEST_CASE("disc emitter irradiance on and off axis", "[analytic][ch03]") {
  auto disc_scene = [](Vec3 c, float radius) {
    Scene sc;
    Material m;
    m.emission = Rgb(1.5f);
    sc.materials = {Material{}, m};
    SceneDisc d;
    d.geom = Disc{c, Vec3(0, 0, -1), radius, 0.0f};
    d.material = 1;
    sc.discs.push_back(d);
    sc.emitters.push_back({ShapeRef::Kind::Disc, 0});
    return sc;
  };
  for (LightSamplingMode mode : kModes) {
    INFO(mode_name(mode));
    // On axis, R = 1, h = 2, receiver tilted 20 degrees: F = 0.187939.
    Lights on_axis(disc_scene(Vec3(0, 0, 2), 1.0f), mode);
    require_matches(estimate(on_axis, Vec3(0.0f), tilted(20), 200000, 21), kPiD * 1.5 * 0.187939);
    // Off axis by a = 0.7, R = 1, h = 1, parallel receiver: F = 0.381019.
    Lights off_axis(disc_scene(Vec3(0.7f, 0, 1), 1.0f), mode);
    require_matches(estimate(off_axis, Vec3(0.0f), Vec3(0, 0, 1), 200000, 22), kPiD * 1.5 * 0.381019);
  }
}

TEST_CASE("sphere light irradiance facing and tilted", "[analytic][ch03]") {
  Scene sc = sphere_scene(Vec3(0, 0, 3), 1.0f, Rgb(1.0f));
  for (LightSamplingMode mode : kModes) {
    Lights lights(sc, mode);
    INFO(mode_name(mode));
    require_matches(estimate(lights, Vec3(0.0f), Vec3(0, 0, 1), 200000, 31), kPiD / 9.0);
    require_matches(estimate(lights, Vec3(0.0f), tilted(40), 200000, 32), kPiD * 0.0851160);
  }
}

TEST_CASE("cone estimator variance equals its closed form", "[analytic][ch03]") {
  // A.2: cos theta uniform on [cos theta_max, 1], so the variance is (2 pi L)^2 (1 - cos)^4 / 12.
  // The sample variance's standard error is sqrt((m4 - var^2) / N).
  const double L = 2.0, R = 1.0, d = 3.0;
  Lights lights(sphere_scene(Vec3(0, 0, float(d)), float(R), Rgb(float(L))), LightSamplingMode::SolidAngle);
  Estimate e = estimate(lights, Vec3(0.0f), Vec3(0, 0, 1), 400000, 41);
  double omc = 1.0 - std::sqrt(1.0 - (R / d) * (R / d));
  double var = sqr(2.0 * kPiD * L) * std::pow(omc, 4) / 12.0;
  double se_var = std::sqrt((e.m4 - e.var * e.var) / double(e.n));
  INFO("sample variance " << e.var << " +- " << se_var << " closed form " << var);
  CHECK(std::abs(e.var - var) <= kZ * se_var);
  require_matches(e, kPiD * L * (R / d) * (R / d));
}

TEST_CASE("point light and POV light_source deliver their irradiance", "[analytic][ch03]") {
  Scene sc;
  sc.point_lights.push_back({Vec3(1, 0, 2), Rgb(3.0f)});
  for (LightSamplingMode mode : kModes) {
    Lights lights(sc, mode);
    Vec3 n = glm::normalize(Vec3(0.2f, 0.1f, 1.0f));
    LightSample s;
    REQUIRE(lights.sample(Vec3(0.0f), n, 0.5f, Vec2(0.3f), &s));
    CHECK(s.delta);
    double cos = glm::dot(glm::normalize(Vec3(1, 0, 2)), n);
    CHECK(s.L.r * glm::dot(s.wi, n) / s.pdf_sa == Approx(3.0 * cos / 5.0).epsilon(1e-5));
  }
  // POV-Ray: E = pi C fade(d) cos (docs/povray-semantics.md § 1.1), fade 2 / (1 + (d/FD)^P).
  Scene pov;
  PovLight p;
  p.position = Vec3(0, 0, 4);
  p.color = Rgb(0.5f);
  p.fade_distance = 2.0f;
  p.fade_power = 2.0f;
  pov.pov_lights.push_back(p);
  Lights lights(pov, LightSamplingMode::Area);
  Vec3 n = tilted(30);
  LightSample s;
  REQUIRE(lights.sample(Vec3(0.0f), n, 0.1f, Vec2(0.6f), &s));
  double expected = kPiD * 0.5 * (2.0 / (1.0 + 4.0)) * std::cos(glm::radians(30.0));
  CHECK(s.L.g * glm::dot(s.wi, n) / s.pdf_sa == Approx(expected).epsilon(1e-5));
}

TEST_CASE("POV area_light is the average of its lightlets each shaded on its own", "[analytic][ch03]") {
  Scene sc;
  PovLight p;
  p.position = Vec3(0, 0, 1);
  p.color = Rgb(1.0f);
  p.area = true;
  p.axis1 = Vec3(2, 0, 0);
  p.axis2 = Vec3(0, 2, 0);
  p.size1 = 4;
  p.size2 = 3;
  p.fade_distance = 1.0f;
  p.fade_power = 2.0f;
  sc.pov_lights.push_back(p);
  Vec3 x(0.4f, 0.0f, 0.0f), n(0, 0, 1);
  double exact = 0.0;  // (1 / n1 n2) sum over the lightlets of pi C fade(d) cos
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) {
      Vec3 d = p.lightlet(i, j, 0.0f, 0.0f, x) - x;
      float dist = glm::length(d);
      exact += kPiD * p.fade(dist) * d.z / dist / 12.0;
    }
  Lights lights(sc, LightSamplingMode::SolidAngle);
  Estimate e = estimate(lights, x, n, 100000, 51);
  require_matches(e, exact);
  // Not POV-Ray's centre shading (pi C fade(1) = pi): the test can tell the two apart.
  CHECK(std::abs(e.mean - kPiD) > kZ * e.se());
}

TEST_CASE("lights are selected in proportion to their power or uniformly", "[unit][ch03]") {
  Scene sc = mixed_scene(Rgb(0.3f, 0.6f, 0.9f));
  double powers[] = {2.0 * kPiD, 4.0 * kPiD * kPiD * 0.25 * 0.6, kPiD};
  double total = powers[0] + powers[1] + powers[2];
  for (LightSelection selection : kSelections) {
    INFO("--light-selection " << light_selection_name(selection));
    Lights lights(sc, LightSamplingMode::Area, selection);
    CHECK(lights.selection() == selection);
    CHECK(lights.total_power() == Approx(total).epsilon(1e-6));  // the power, whatever the selection
    Pcg32 rng(61, 0);
    const long n = 300000;
    long counts[3] = {0, 0, 0};
    for (long k = 0; k < n; ++k) {
      LightSample s;
      if (lights.sample(Vec3(0.0f), Vec3(0.0f), rng.next_float(), Vec2(rng.next_float(), rng.next_float()), &s))
        ++counts[s.light];
    }
    for (int i = 0; i < 3; ++i) {
      double pmf = selection == LightSelection::Power ? powers[i] / total : 1.0 / 3.0;
      CHECK(lights.selection_pmf(i) == Approx(pmf).epsilon(1e-6));
      // Light 1 (the sphere) loses its far-side samples; the others never fail from x = 0 with n = 0.
      if (i == 1) continue;
      double sd = std::sqrt(n * pmf * (1 - pmf));
      INFO("light " << i << " count " << counts[i] << " expected " << n * pmf);
      CHECK(std::abs(counts[i] - n * pmf) <= kZ * sd);
    }
  }
}

TEST_CASE("the selection pmfs of every light kind sum to 1 for both selections", "[unit][ch03]") {
  const Scene sc = every_kind_scene();
  for (LightSelection selection : kSelections) {
    INFO("--light-selection " << light_selection_name(selection));
    const Lights lights(sc, LightSamplingMode::Area, selection);
    REQUIRE(lights.size() == 10);
    double sum = 0, max_pmf = 0, min_pmf = 1;
    for (int i = 0; i < static_cast<int>(lights.size()); ++i) {
      const double pmf = lights.selection_pmf(i);
      INFO("light " << i << " power " << lights.light(i).power << " pmf " << pmf);
      CHECK(pmf == Approx(selection == LightSelection::Power ? lights.light(i).power / lights.total_power()
                                                            : 1.0 / lights.size())
                       .epsilon(1e-6));
      sum += pmf;
      max_pmf = std::max(max_pmf, pmf);
      min_pmf = std::min(min_pmf, pmf);
    }
    CHECK(sum == Approx(1.0).epsilon(1e-6));
    // The powers differ (0.63 W to 12.6 W): only the uniform selection gives every light the same pmf.
    CHECK((max_pmf / min_pmf > 10) == (selection == LightSelection::Power));
  }
}

TEST_CASE("parse_light_selection reads power and uniform", "[unit][ch03]") {
  CHECK(parse_light_selection("power") == LightSelection::Power);
  CHECK(parse_light_selection("uniform") == LightSelection::Uniform);
  CHECK(std::string(light_selection_name(LightSelection::Uniform)) == "uniform");
  CHECK_THROWS_WITH(parse_light_selection("luminance"), Catch::Contains("power or uniform"));
}

TEST_CASE("pdf_sa for MIS equals the sampler's pdf", "[unit][ch03]") {
  Scene sc = mixed_scene(Rgb(1.0f));
  SceneAreaLight skew = sc.area_lights[0];  // a parallelogram: area sampling in both modes
  skew.edge2 = Vec3(0.5f, -2, 0);
  skew.center = Vec3(-2, 0, 2);
  sc.area_lights.push_back(skew);
  for (LightSamplingMode mode : kModes) {
    Lights lights(sc, mode);
    Pcg32 rng(71, 0);
    int checked = 0, bad = 0;
    for (int k = 0; k < 20000; ++k) {
      Vec3 x(rng.next_float() * 4 - 2, rng.next_float() * 4 - 2, rng.next_float());
      LightSample s;
      if (!lights.sample(x, Vec3(0, 0, 1), rng.next_float(), Vec2(rng.next_float(), rng.next_float()), &s) ||
          s.delta)
        continue;
      ++checked;
      float pdf = lights.pdf_sa(s.light, x, s.p, s.n, s.wi);
      if (!(std::abs(pdf - s.pdf_sa) <= 1e-3f * s.pdf_sa)) ++bad;
    }
    INFO(mode_name(mode) << " checked " << checked);
    CHECK(checked > 5000);
    CHECK(bad == 0);
  }
}

TEST_CASE("the pdf of a sampled direction is pdf_sa for every light kind and both selections",
          "[unit][ch03]") {
  // The selection pmf in a sample's pdf_sa is the one pdf_sa() uses for MIS: for area lights the two
  // agree to float rounding, for delta lights the sample's pdf_sa is the pmf itself and pdf_sa() is
  // 0 (a BSDF ray never hits them).
  const Scene sc = every_kind_scene();
  for (LightSelection selection : kSelections)
    for (LightSamplingMode mode : kModes) {
      INFO("--light-selection " << light_selection_name(selection) << " --light-sampling " << mode_name(mode));
      const Lights lights(sc, mode, selection);
      std::vector<int> checked(lights.size(), 0);
      int bad = 0;
      Pcg32 rng(72, 0);
      for (int k = 0; k < 80000; ++k) {
        const Vec3 x(rng.next_float() * 8 - 4, rng.next_float() * 8 - 4, rng.next_float());
        LightSample s;
        if (!lights.sample(x, Vec3(0, 0, 1), rng.next_float(), Vec2(rng.next_float(), rng.next_float()), &s))
          continue;
        ++checked[static_cast<size_t>(s.light)];
        const float pmf = lights.selection_pmf(s.light);
        const float pdf = lights.pdf_sa(s.light, x, s.p, s.n, s.wi);
        const bool ok = s.delta ? s.pdf_sa == pmf && pdf == 0.0f : std::abs(pdf - s.pdf_sa) <= 1e-3f * s.pdf_sa;
        if (!ok) {
          ++bad;
          UNSCOPED_INFO("light " << s.light << " delta " << s.delta << " sample pdf_sa " << s.pdf_sa
                                 << " pdf_sa() " << pdf << " pmf " << pmf);
        }
      }
      std::vector<bool> kinds(8, false);
      for (size_t i = 0; i < lights.size(); ++i) {
        INFO("light " << i << " checked " << checked[i]);
        CHECK(checked[i] >= 400);
        kinds[static_cast<size_t>(lights.light(static_cast<int>(i)).kind)] = true;
      }
      CHECK(std::count(kinds.begin(), kinds.end(), true) == 8);  // every Light::Kind
      CHECK(bad == 0);
    }
}

TEST_CASE("tiny lights with their power held stay within 2 percent", "[stability][ch03]") {
  // r = 1e-4 with Le r^2 = 1: E = pi Le (r/d)^2 cos (A.2) at d = 2; float 1 - cos theta_max must not
  // cancel (sin^2 = 2.5e-9).
  const float r = 1e-4f;
  Scene sc = sphere_scene(Vec3(0, 0, 2), r, Rgb(1.0f / (r * r)));
  for (LightSamplingMode mode : kModes) {
    Lights lights(sc, mode);
    for (float deg : {0.0f, 50.0f}) {
      INFO(mode_name(mode) << " tilt " << deg);
      double exact = kPiD * 0.25 * std::cos(glm::radians(double(deg)));
      Estimate e = estimate(lights, Vec3(0.0f), tilted(deg), 100000, 81);
      require_matches(e, exact);
      CHECK(std::abs(e.mean - exact) <= 0.02 * exact);
    }
  }
  // Tiny squares (side 1e-4: 2e-9 sr, sampled by area in both modes; side 1e-3: 2e-7 sr, by the
  // spherical rectangle), Le A = 1, off axis: E = Le A cos_l cos_x / d^2 to O((side/d)^2).
  for (float side : {1e-4f, 1e-3f}) {
    Scene rs = rect_scene(Vec3(0.5f, 0, 2), Vec3(side, 0, 0), Vec3(0, -side, 0), Rgb(1.0f / (side * side)));
    double d2 = 4.25, cos2 = 4.0 / d2;
    for (LightSamplingMode mode : kModes) {
      INFO(mode_name(mode) << " side " << side);
      Estimate e = estimate(Lights(rs, mode), Vec3(0.0f), Vec3(0, 0, 1), 100000, 82);
      require_matches(e, cos2 / d2);
      CHECK(std::abs(e.mean - cos2 / d2) <= 0.02 * cos2 / d2);
    }
  }
}

TEST_CASE("huge lights with their power held stay within 2 percent", "[stability][ch03]") {
  // r = 1e4, Le r^2 = 1. Solid angle: the centre at r + 1 (sin^2 theta_max = 0.9998, a cone of
  // nearly a hemisphere). Area sampling sees only 5e-5 of that sphere's surface, a variance no test
  // affords, so by area the centre is at 1.5 r (sin^2 = 4/9).
  const float r = 1e4f;
  struct Case {
    LightSamplingMode mode;
    float height;
  };
  for (Case c : {Case{LightSamplingMode::SolidAngle, r + 1.0f}, Case{LightSamplingMode::SolidAngle, 1.5f * r},
                 Case{LightSamplingMode::Area, 1.5f * r}}) {
    Lights lights(sphere_scene(Vec3(0, 0, c.height), r, Rgb(1.0f / (r * r))), c.mode);
    double sin2 = sqr(double(r) / double(c.height));
    double exact = kPiD * sin2 / (double(r) * r);
    INFO(mode_name(c.mode) << " height " << c.height);
    Estimate e = estimate(lights, Vec3(0.0f), Vec3(0, 0, 1), 100000, 91);
    require_matches(e, exact);
    CHECK(std::abs(e.mean - exact) <= 0.02 * exact);
  }
  // A 1e4 x 1e4 rectangle at height 1 (within 4e-4 sr of 2 pi) by its spherical rectangle, and at
  // height 1e4 (F = 0.239456 by A.3) by both.
  Scene near = rect_scene(Vec3(0, 0, 1), Vec3(r, 0, 0), Vec3(0, -r, 0), Rgb(1.0f));
  std::vector<Vec3> poly = {Vec3(-r / 2, r / 2, 1), Vec3(r / 2, r / 2, 1), Vec3(r / 2, -r / 2, 1), Vec3(-r / 2, -r / 2, 1)};
  double exact_near = lambert_irradiance(poly, Vec3(0.0f), Vec3(0, 0, 1), 1.0);
  Estimate e = estimate(Lights(near, LightSamplingMode::SolidAngle), Vec3(0.0f), Vec3(0, 0, 1), 100000, 92);
  require_matches(e, exact_near);
  CHECK(std::abs(e.mean - exact_near) <= 0.02 * exact_near);
  Scene far = rect_scene(Vec3(0, 0, r), Vec3(r, 0, 0), Vec3(0, -r, 0), Rgb(1.0f));
  for (LightSamplingMode mode : kModes) {
    INFO(mode_name(mode));
    Estimate f = estimate(Lights(far, mode), Vec3(0.0f), Vec3(0, 0, 1), 100000, 93);
    require_matches(f, kPiD * 0.239456);
    CHECK(std::abs(f.mean - kPiD * 0.239456) <= 0.02 * kPiD * 0.239456);
  }
}

TEST_CASE("receivers inside a sphere light and on emitters stay finite and unbiased", "[stability][ch03]") {
  // Inside a sphere of radiance Le every direction sees Le: E = pi Le, wherever the receiver is.
  Scene sc = sphere_scene(Vec3(0, 0, 1), 1.0f, Rgb(2.0f));
  for (LightSamplingMode mode : kModes) {
    Lights lights(sc, mode);
    INFO(mode_name(mode));
    require_matches(estimate(lights, Vec3(0, 0, 1), glm::normalize(Vec3(1, 2, 3)), 100000, 101), 2.0 * kPiD);
    require_matches(estimate(lights, Vec3(0.5f, 0, 1.2f), Vec3(0, 0, -1), 100000, 102), 2.0 * kPiD);
    // On the sphere (its lowest point), the normal into it: the sphere fills the hemisphere, pi Le;
    // the normal out of it: nothing, and no NaN.
    require_matches(estimate(lights, Vec3(0.0f), Vec3(0, 0, 1), 100000, 103), 2.0 * kPiD);
    Estimate out = estimate(lights, Vec3(0.0f), Vec3(0, 0, -1), 10000, 104);
    CHECK(out.nonfinite == 0);
    CHECK(out.mean == 0.0);
  }
  // A floor point at eps from the edge of a wall light standing on it (C-14 geometry, D.7): Lambert.
  Scene wall = rect_scene(Vec3(0, 0, 0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), Rgb(1.0f));  // emits towards -y
  for (float eps : {1e-2f, 1e-4f}) {
    Vec3 x(0.2f, -eps, 0.0f);
    std::vector<Vec3> poly = {Vec3(-0.5f, 0, 0), Vec3(0.5f, 0, 0), Vec3(0.5f, 0, 1), Vec3(-0.5f, 0, 1)};
    double exact = lambert_irradiance(poly, x, Vec3(0, 0, 1), 1.0);
    // Area sampling's weights grow as 1/eps^2 there (D.7): at eps = 1e-4 its 2e5 samples miss the
    // region that carries the irradiance (measured 0.056 for 1.571) and its standard error cannot
    // tell, so only the spherical rectangle, whose weights stay below Le S, is tested that close.
    for (LightSamplingMode mode : kModes) {
      if (eps < 1e-3f && mode == LightSamplingMode::Area) continue;
      INFO(mode_name(mode) << " eps " << eps);
      require_matches(estimate(Lights(wall, mode), x, Vec3(0, 0, 1), 200000, 105), exact);
    }
  }
  // On the rectangle light itself, facing out of it: the light is in the receiver's plane, E = 0.
  Lights lw(wall, LightSamplingMode::SolidAngle);
  Estimate on = estimate(lw, Vec3(0.1f, 0, 0.5f), Vec3(0, -1, 0), 10000, 106);
  CHECK(on.nonfinite == 0);
  CHECK(on.mean == 0.0);
}

TEST_CASE("lights exactly on the receiver's horizon", "[stability][ch03]") {
  // A wall light whose lower edge lies in the receiver's tangent plane (Lambert, the polygon
  // touching the horizon), and a sphere centred in that plane: only its upper half is seen,
  // E = Le (alpha - sin alpha cos alpha) with sin alpha = r/d.
  Scene wall = rect_scene(Vec3(0, 1, 0.5f), Vec3(1, 0, 0), Vec3(0, 0, 1), Rgb(1.0f));
  std::vector<Vec3> poly = {Vec3(-0.5f, 1, 0), Vec3(0.5f, 1, 0), Vec3(0.5f, 1, 1), Vec3(-0.5f, 1, 1)};
  double exact_wall = lambert_irradiance(poly, Vec3(0.0f), Vec3(0, 0, 1), 1.0);
  Scene ball = sphere_scene(Vec3(3, 0, 0), 1.0f, Rgb(1.0f));
  double alpha = std::asin(1.0 / 3.0);
  double exact_ball = alpha - std::sin(alpha) * std::cos(alpha);
  for (LightSamplingMode mode : kModes) {
    INFO(mode_name(mode));
    require_matches(estimate(Lights(wall, mode), Vec3(0.0f), Vec3(0, 0, 1), 200000, 111), exact_wall);
    require_matches(estimate(Lights(ball, mode), Vec3(0.0f), Vec3(0, 0, 1), 200000, 112), exact_ball);
  }
}

TEST_CASE("emitted rays carry the lights' total power", "[unit][ch12]") {
  // Le cos / (pdf_area pdf_sa_dir) is the sum of the powers (pi Le A per emitting side, 4 pi I)
  // for every ray: cosine directions and power selection make each ray carry the same power.
  // Uniform selection: a ray of light i carries Phi_i / pmf_i = n Phi_i.
  Scene sc = mixed_scene(Rgb(0.5f));
  Material m;
  m.emission = Rgb(0.7f);
  sc.materials = {Material{}, m};
  SceneDisc d;
  d.geom = Disc{Vec3(0, 3, 1), Vec3(0, 1, 0), 0.5f, 0.1f};
  d.material = 1;
  sc.discs.push_back(d);
  sc.emitters.push_back({ShapeRef::Kind::Disc, 0});
  const double powers[] = {2.0 * kPiD, 4.0 * kPiD * kPiD * 0.25 * 0.5, kPiD, 2.0 * kPiD * 0.7 * d.geom.area()};
  const double total = powers[0] + powers[1] + powers[2] + powers[3];
  for (LightSelection selection : kSelections) {
    INFO("--light-selection " << light_selection_name(selection));
    Lights lights(sc, LightSamplingMode::Area, selection);
    REQUIRE(lights.total_power() == Approx(total).epsilon(1e-6));
    Pcg32 rng(121, 0);
    int bad = 0, refused = 0;
    for (int k = 0; k < 100000; ++k) {
      EmissionSample e;
      if (!lights.sample_emission(rng.next_float(), Vec2(rng.next_float(), rng.next_float()),
                                  Vec2(rng.next_float(), rng.next_float()), &e)) {
        ++refused;
        continue;
      }
      double le = (double(e.Le.r) + e.Le.g + e.Le.b) / 3.0;
      double cos = e.delta_position ? 1.0 : std::abs(glm::dot(e.dir, e.n));
      double w = le * cos / (double(e.pdf_area) * e.pdf_sa_dir);
      double expected = selection == LightSelection::Power ? total : 4.0 * powers[e.light];
      if (!(std::abs(w - expected) <= 1e-4 * expected)) ++bad;
    }
    CHECK(bad == 0);
    CHECK(refused == 0);
  }
}

TEST_CASE("bad light input gives clear errors", "[unit][ch03]") {
  CHECK(parse_light_sampling_mode("area") == LightSamplingMode::Area);
  CHECK(parse_light_sampling_mode("solid-angle") == LightSamplingMode::SolidAngle);
  CHECK_THROWS_AS(parse_light_sampling_mode("cone"), std::invalid_argument);
  // No lights: sample() refuses, pdf_sa is 0.
  Lights none(Scene{}, LightSamplingMode::Area);
  LightSample s;
  CHECK_FALSE(none.sample(Vec3(0.0f), Vec3(0, 0, 1), 0.5f, Vec2(0.5f), &s));
  CHECK(none.pdf_sa(0, Vec3(0.0f), Vec3(1.0f), Vec3(0, 0, 1), Vec3(0, 0, 1)) == 0.0f);
  // A moving emitter is refused by name; an emissive plane is counted, not sampled.
  Scene sc;
  Material m;
  m.emission = Rgb(1.0f);
  sc.materials = {Material{}, m};
  SceneSphere sp;
  sp.material = 1;
  sp.motion = 0;
  sc.spheres.push_back(sp);
  sc.emitters.push_back({ShapeRef::Kind::Sphere, 0});
  CHECK_THROWS_WITH(Lights(sc, LightSamplingMode::Area), Catch::Contains("sphere 0") && Catch::Contains("moves"));
  Scene pl;
  pl.materials = sc.materials;
  ScenePlane plane;
  plane.material = 1;
  pl.planes.push_back(plane);
  pl.emitters.push_back({ShapeRef::Kind::Plane, 0});
  Lights lp(pl, LightSamplingMode::Area);
  CHECK(lp.empty());
  CHECK(lp.unsampled_emitters() == 1);
}

TEST_CASE("every scene of the repository gives its lights", "[unit][ch03]") {
  // The loader's model (ris.inc lights with their geometry, emitters, POV light_sources) turns into
  // lights in both modes; a RectLight's two triangles and a SphereLight's sphere map to their light.
  for (const char* name : {"cornell_box", "dof", "furnace", "glass", "glossy", "ize_corner", "motion_blur",
                           "orthogonal_plates", "smallpt", "soft_shadow", "veach_mis"}) {
    INFO(name);
    Scene sc = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/" + name + ".pov");
    for (LightSamplingMode mode : kModes) {
      Lights lights(sc, mode);
      bool any = !sc.area_lights.empty() || !sc.point_lights.empty() || !sc.pov_lights.empty() || !sc.emitters.empty();
      CHECK(lights.empty() == !any);
      CHECK(std::isfinite(lights.total_power()));
      for (const SceneAreaLight& a : sc.area_lights) {
        if (a.first < 0) continue;
        int li = a.kind == SceneAreaLight::Kind::Rect ? lights.light_of({ShapeRef::Kind::Triangle, a.first})
                                                      : lights.light_of({ShapeRef::Kind::Sphere, a.first});
        REQUIRE(li >= 0);
        CHECK(lights.light(li).area_light >= 0);
        if (a.kind == SceneAreaLight::Kind::Rect)
          CHECK(lights.light_of({ShapeRef::Kind::Triangle, a.first + 1}) == li);
      }
    }
  }
}

TEST_CASE("POV area_light jitter is a deterministic function of the sample", "[unit][ch03]") {
  Scene sc;
  PovLight p;
  p.position = Vec3(0, 0, 2);
  p.area = true;
  p.axis1 = Vec3(3, 0, 0);
  p.axis2 = Vec3(0, 3, 0);
  p.size1 = p.size2 = 4;
  p.jitter = true;
  sc.pov_lights.push_back(p);
  Lights lights(sc, LightSamplingMode::Area);
  Pcg32 rng(131, 0);
  for (int k = 0; k < 1000; ++k) {
    Vec2 u(rng.next_float(), rng.next_float());
    LightSample a, b;
    REQUIRE(lights.sample(Vec3(0.0f), Vec3(0, 0, 1), 0.5f, u, &a));
    REQUIRE(lights.sample(Vec3(0.0f), Vec3(0, 0, 1), 0.5f, u, &b));
    CHECK(a.p == b.p);
    // Cell i of 4 spans axis (i +- 0.5)/3 - 0.5: the grid spills half a cell
    // (docs/povray-semantics.md § 3).
    int i = std::min(int(u.x * 4), 3);
    float lo = 3.0f * ((i - 0.5f) / 3.0f - 0.5f), hi = 3.0f * ((i + 0.5f) / 3.0f - 0.5f);
    CHECK(a.p.x >= lo - 1e-5f);
    CHECK(a.p.x <= hi + 1e-5f);
  }
}

// POV-Ray's circular area light maps the square grid onto its inscribed disc shell by shell (each
// square of half side s onto the circle of radius s), which keeps a uniform density uniform: the
// jittered lightlets of an n x n grid, spread over the square of half side 1/2 + 1/2(n-1) in grid
// units, land uniformly on the disc of that radius, whose mean radius is 2R/3 (sd R/sqrt(18)).
// orient turns the disc to face the receiver: every lightlet offset is perpendicular to the
// direction from the receiver to the light.
TEST_CASE("circular area lights fill a disc uniformly and orient turns it to the receiver", "[unit][ch03]") {
  PovLight p;
  p.position = Vec3(1, 2, 3);
  p.area = true;
  p.axis1 = Vec3(2, 0, 0);
  p.axis2 = Vec3(0, 2, 0);
  p.size1 = p.size2 = 5;
  p.jitter = p.circular = true;
  const double radius = 2.0 * (0.5 + 0.5 / 4.0);  // world units
  Pcg32 rng(71, 0);
  const int n = 100000;
  for (bool orient : {false, true}) {
    p.orient = orient;
    double sum_r = 0.0, max_r = 0.0, max_cos = 0.0;
    for (int k = 0; k < n; ++k) {
      const int i = static_cast<int>(rng.next_u32() % 5), j = static_cast<int>(rng.next_u32() % 5);
      const float ji = rng.next_float() - 0.5f, jj = rng.next_float() - 0.5f;
      const Vec3 receiver = p.position + 10.0f * sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
      const Vec3 offset = p.lightlet(i, j, ji, jj, receiver) - p.position;
      const double r = glm::length(offset);
      sum_r += r;
      max_r = std::max(max_r, r);
      const Vec3 facing = orient ? glm::normalize(p.position - receiver) : Vec3(0, 0, 1);
      if (r > 1e-3) max_cos = std::max(max_cos, std::abs(static_cast<double>(glm::dot(offset, facing))) / r);
    }
    INFO("orient " << orient);
    CHECK(max_r <= radius * (1 + 1e-6));
    CHECK(max_r > radius * 0.99);
    CHECK(max_cos < 1e-4);  // in the disc's plane: z = 0, or perpendicular to the receiver's direction
    const double mean_r = sum_r / n, se = radius / std::sqrt(18.0) / std::sqrt(static_cast<double>(n));
    CHECK(std::abs(mean_r - 2.0 * radius / 3.0) < kZ * se);
  }
}

TEST_CASE("shadow rays from a kept receiver are the plain shadow rays bit for bit",
          "[unit][ch03]") {
  // shadow_ray(from, x, w_side, ls) reuses the receiver x = offset_ray_origin(from, w_side) as its
  // origin when the light lies on w_side's side: the ray must be the same bits as shadow_ray(from,
  // ls), on both sides of the surface, for area and delta lights; light_of of a shape without a
  // light (and of indices past any table) is -1.
  Scene sc = mixed_scene(Rgb(1.0f));
  Lights lights(sc, LightSamplingMode::SolidAngle);
  Pcg32 rng(5, 0);
  int reused = 0, offset = 0;
  for (int k = 0; k < 20000; ++k) {
    Hit from;
    from.p = Vec3(rng.next_float() * 4 - 2, rng.next_float() * 4 - 2, rng.next_float() * 2 - 1);
    from.p_error =
        Vec3(1e-6f * rng.next_float(), 1e-6f * rng.next_float(), 1e-6f * rng.next_float());
    from.ng = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    from.time = rng.next_float();
    const Vec3 w_side = sample_uniform_sphere(Vec2(rng.next_float(), rng.next_float()));
    const Vec3 x = offset_ray_origin(from.p, from.p_error, from.ng, w_side);
    LightSample ls;
    if (!lights.sample(x, Vec3(0.0f), rng.next_float(), Vec2(rng.next_float(), rng.next_float()),
                       &ls))
      continue;
    const Ray plain = shadow_ray(from, ls), kept = shadow_ray(from, x, w_side, ls);
    (same_offset_side(from.ng, ls.p - from.p, w_side) ? reused : offset)++;
    test::check_same_ray(plain, kept);
  }
  CHECK(reused > 1000);
  CHECK(offset > 1000);
  CHECK(lights.light_of({ShapeRef::Kind::Plane, 0}) == -1);
  CHECK(lights.light_of({ShapeRef::Kind::Triangle, 1 << 20}) == -1);
  CHECK(lights.light_of({ShapeRef::Kind::Sphere, -1}) == -1);
}
