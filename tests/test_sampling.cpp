// Tests for common/sampling and common/lights/discrete_distribution: every warp passes a chi-square
// goodness-of-fit test (docs/analytic-oracles.md § B), round-trips through its inverse and has a
// pdf that integrates to 1; the hard cases of D.6 (grazing u) and D.8 (Phong n up to 1e6, tiny
// cones).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "common/lights/discrete_distribution.hpp"
#include "common/rng.hpp"
#include "common/sampling.hpp"
#include "tests/support/chi2.hpp"

using namespace ris;
using namespace ris::test;

namespace {

// Every chi-square test in this file belongs to one family (Sidak correction over all of them).
constexpr int kChi2Tests = 18;

Chi2Options options(const std::string& name, uint64_t seed) {
  Chi2Options o;
  o.name = name;
  o.seed = seed;
  o.num_tests = kChi2Tests;
  return o;
}

void require_pass(const Chi2Result& r) {
  INFO("chi2 " << r.statistic << " dof " << r.dof << " p " << r.p_value << " level " << r.level
               << " integral " << r.density_integral << " outside " << r.outside << ": " << r.message);
  REQUIRE(r.passed);
}

// The azimuth distance on the circle of turns [0, 1).
float turn_distance(float a, float b) {
  const float d = std::abs(a - b);
  return std::min(d, 1 - d);
}

// The u values of D.6: zero, the largest float below 1, corners and edge midpoints.
std::vector<Vec2> boundary_us() {
  const float one = kOneMinusEpsilon;
  return {{0, 0}, {0, one}, {one, 0}, {one, one}, {0.5f, 0}, {0, 0.5f}, {0.5f, one}, {one, 0.5f},
          {0.5f, 0.5f}, {0x1p-24f, 0x1p-24f}, {0.25f, 0.75f}};
}

std::vector<Vec2> random_us(int count, uint64_t seed) {
  Pcg32 rng(seed, 99);
  std::vector<Vec2> us = boundary_us();
  for (int i = 0; i < count; ++i) {
    const float u0 = rng.next_float();
    us.emplace_back(u0, rng.next_float());
  }
  return us;
}

// Inverse maps of the support's extreme points stay in [0, 1)^2.
bool in_unit_square(Vec2 u) { return u.x >= 0 && u.x < 1 && u.y >= 0 && u.y < 1; }

// 1 - cos(theta) in double for a float direction, accurate near the pole.
double one_minus_cos_d(const Vec3& w) {
  const DVec3 d(w);
  return d.z > 0 ? (d.x * d.x + d.y * d.y) / (1 + d.z) : 1 - d.z;
}

}  // namespace

// --- the chi-square helper itself ----------------------------------------------------------------

TEST_CASE("chi2 helper p-values match the chi-square distribution", "[unit]") {
  for (double x : {0.1, 1.0, 3.0, 20.0}) {
    CHECK(regularized_gamma_q(1, x) == Approx(std::exp(-x)).epsilon(1e-12));
    CHECK(regularized_gamma_q(0.5, x) == Approx(std::erfc(std::sqrt(x))).epsilon(1e-10));
    CHECK(chi2_survival(x, 2) == Approx(std::exp(-x / 2)).epsilon(1e-12));
  }
  // Upper 1 % points of the chi-square distribution (standard tables).
  CHECK(chi2_survival(6.634897, 1) == Approx(0.01).epsilon(1e-5));
  CHECK(chi2_survival(23.209251, 10) == Approx(0.01).epsilon(1e-5));
  CHECK(chi2_survival(135.806723, 100) == Approx(0.01).epsilon(1e-5));
  CHECK(chi2_survival(0, 5) == 1.0);
  CHECK(std::isnan(regularized_gamma_q(-1, 1)));
  CHECK(sidak_level(0.01, 1) == Approx(0.01));
  CHECK(sidak_level(0.01, 10) == Approx(1 - std::pow(0.99, 0.1)));
}

TEST_CASE("chi2 helper rejects a wrong pdf and impossible samples", "[unit]") {
  Chi2Options o = options("self_test_wrong_pdf", 5);
  o.num_tests = 1;
  o.samples = 200000;
  // Uniform hemisphere samples tested against the cosine pdf: must be rejected.
  const Chi2Result wrong = chi2_test_sphere(
      o, [](Vec2 u) { return std::optional<Vec3>(sample_uniform_hemisphere(u)); },
      [](const DVec3& w) { return w.z > 0 ? w.z / kPiD : 0.0; }, 0, 1);
  CHECK_FALSE(wrong.passed);
  // Cosine samples against a density that is zero on half the grid.
  o.name = "self_test_impossible";
  const Chi2Result impossible = chi2_test_sphere(
      o, [](Vec2 u) { return std::optional<Vec3>(sample_cosine_hemisphere(u)); },
      [](const DVec3& w) { return w.y > 0 ? 2 * w.z / kPiD : 0.0; }, 0, 1);
  CHECK_FALSE(impossible.passed);
  // A sampler that fails 10 % of the time against a pdf that integrates to 1: rejected, and
  // accepted when the pdf integrates to 0.9 (the failure cell is tested too).
  o.name = "self_test_failing_sampler";
  const auto failing = [](Vec2 u) -> std::optional<Vec2> {
    if (u.y < 0.1f) return std::nullopt;
    return Vec2(u.x, (u.y - 0.1f) / 0.9f);
  };
  CHECK_FALSE(chi2_test(o, {}, failing, [](double, double) { return 1.0; }).passed);
  require_pass(chi2_test(o, {}, failing, [](double, double) { return 0.9; }));
}

// --- chi-square goodness of fit of every warp ----------------------------------------------------

TEST_CASE("chi2 concentric disk", "[unit]") {
  // Binned in (phi, r^2), which is equal-area: dA = (1/2) d(r^2) dphi, so the density is 1/(2 pi).
  const Chi2Sampler sample = [](Vec2 u) -> std::optional<Vec2> {
    const Vec2 p = sample_concentric_disk(u);
    float phi = std::atan2(p.y, p.x);
    if (phi < 0) phi += 2 * kPi;
    return Vec2(phi, glm::dot(p, p));
  };
  require_pass(chi2_test(options("concentric_disk", 11), Chi2Rect{0, 2 * kPiD, 0, 1}, sample,
                         [](double, double) { return 1 / (2 * kPiD); }));
}

TEST_CASE("chi2 uniform hemisphere and sphere", "[unit]") {
  require_pass(chi2_test_sphere(
      options("uniform_hemisphere", 12), [](Vec2 u) { return std::optional<Vec3>(sample_uniform_hemisphere(u)); },
      [](const DVec3&) { return 1 / (2 * kPiD); }, 0, 1));
  require_pass(chi2_test_sphere(
      options("uniform_sphere", 13), [](Vec2 u) { return std::optional<Vec3>(sample_uniform_sphere(u)); },
      [](const DVec3&) { return 1 / (4 * kPiD); }));
}

TEST_CASE("chi2 cosine hemisphere", "[unit]") {
  // The grid covers the whole sphere: a sample below the horizon would be an impossible sample.
  Chi2Options o = options("cosine_hemisphere", 14);
  o.ny = 64;
  require_pass(chi2_test_sphere(
      o, [](Vec2 u) { return std::optional<Vec3>(sample_cosine_hemisphere(u)); },
      [](const DVec3& w) { return w.z > 0 ? w.z / kPiD : 0.0; }));
}

TEST_CASE("chi2 uniform cone", "[unit]") {
  uint64_t seed = 20;
  for (double k : {2.0, 1.0, 0.3, 1e-3}) {
    // Grid z in [cos theta_max, 1]; samples outside the cone land in the outside cell (expected 0).
    const float kf = static_cast<float>(k);
    require_pass(chi2_test_sphere(
        options("uniform_cone_" + std::to_string(seed), seed),
        [kf](Vec2 u) { return std::optional<Vec3>(sample_uniform_cone(u, kf)); },
        [k](const DVec3&) { return 1 / (2 * kPiD * k); }, 1 - k, 1));
    ++seed;
  }
  // A tiny cone (r/d = 1e-4): bin (phi, 1 - cos) so the float digits of z do not matter.
  const double k = 5e-9;
  const float kf = static_cast<float>(k);
  const Chi2Sampler sample = [kf](Vec2 u) -> std::optional<Vec2> {
    const Vec3 w = sample_uniform_cone(u, kf);
    float phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * kPi;
    return Vec2(phi, static_cast<float>(one_minus_cos_d(w)));
  };
  require_pass(chi2_test(options("uniform_cone_tiny", seed), Chi2Rect{0, 2 * kPiD, 0, double(kf)}, sample,
                         [kf](double, double) { return 1 / (2 * kPiD * double(kf)); }));
}

TEST_CASE("chi2 uniform triangle", "[unit]") {
  // Binned in (b0, t = b1 / (1 - b0)) over the unit square: db0 db1 = (1 - b0) db0 dt, so the
  // density of a uniform triangle (2 per unit barycentric area) is 2 (1 - b0).
  const Chi2Sampler sample = [](Vec2 u) -> std::optional<Vec2> {
    const Vec2 b = sample_uniform_triangle(u);
    if (b.x < 0 || b.y < 0 || b.x + b.y > 1.0f + 1e-6f) return Vec2(-1, -1);  // outside: impossible
    return Vec2(b.x, 1 - b.x > 0 ? b.y / (1 - b.x) : 0.0f);
  };
  require_pass(chi2_test(options("uniform_triangle", 30), {}, sample,
                         [](double b0, double) { return 2 * (1 - b0); }));
}

TEST_CASE("chi2 Phong lobe for exponents 1 to 1e6", "[unit][stability]") {
  // Lobe-aligned window (phi, t = 1 - cos alpha) in [0, T] with T = min(1, 8/(n+1)) (B.1): the
  // mass beyond T, (1 - T)^(n+1) ~ e^-8, is tested in the outside cell. Density in (phi, t):
  // (n+1)/(2 pi) (1 - t)^n, since d omega = dphi dt.
  uint64_t seed = 40;
  for (double n : {1.0, 10.0, 100.0, 1e4, 1e5, 1e6}) {
    const float nf = static_cast<float>(n);
    const double t_max = std::min(1.0, 8 / (n + 1));
    const Chi2Sampler sample = [nf](Vec2 u) -> std::optional<Vec2> {
      const Vec3 w = sample_phong_lobe(u, nf);
      float phi = std::atan2(w.y, w.x);
      if (phi < 0) phi += 2 * kPi;
      return Vec2(phi, static_cast<float>(one_minus_cos_d(w)));
    };
    const Chi2Density density = [n](double, double t) {
      return (n + 1) / (2 * kPiD) * std::exp(n * std::log1p(-t));
    };
    INFO("n = " << n);
    require_pass(chi2_test(options("phong_" + std::to_string(int(n)), seed++), Chi2Rect{0, 2 * kPiD, 0, t_max},
                           sample, density));
  }
}

// --- inverse round trips -------------------------------------------------------------------------

TEST_CASE("every warp inverts to its u", "[unit]") {
  const std::vector<Vec2> us = random_us(20000, 3);
  for (const Vec2& u : us) {
    INFO("u = (" << u.x << ", " << u.y << ")");
    const Vec2 d = invert_concentric_disk(sample_concentric_disk(u));
    REQUIRE(d.x == Approx(u.x).margin(2e-6));
    REQUIRE(d.y == Approx(u.y).margin(2e-6));
    const Vec2 c = invert_cosine_hemisphere(sample_cosine_hemisphere(u));
    REQUIRE(c.x == Approx(u.x).margin(2e-6));
    REQUIRE(c.y == Approx(u.y).margin(2e-6));
    const Vec2 t = invert_uniform_triangle(sample_uniform_triangle(u));
    REQUIRE(t.x == Approx(u.x).margin(2e-6));
    if (u.x > 1e-6f) REQUIRE(t.y == Approx(u.y).margin(2e-5));  // at u0 = 0 all u1 give one point
    // Spherical warps: u1 is an azimuth, compared on the circle; at the pole it is undefined.
    const Vec2 h = invert_uniform_hemisphere(sample_uniform_hemisphere(u));
    REQUIRE(h.x == Approx(u.x).margin(2e-6));
    if (u.x < 0.9999f) REQUIRE(turn_distance(h.y, u.y) < 2e-6f);
    const Vec2 s = invert_uniform_sphere(sample_uniform_sphere(u));
    REQUIRE(s.x == Approx(u.x).margin(2e-6));
    if (u.x > 1e-4f && u.x < 0.9999f) REQUIRE(turn_distance(s.y, u.y) < 2e-6f);
    for (float k : {2.0f, 0.3f, 1e-3f, 1e-8f}) {
      const Vec2 k_u = invert_uniform_cone(sample_uniform_cone(u, k), k);
      REQUIRE(k_u.x == Approx(u.x).margin(2e-5));
      if (u.x > 1e-4f) REQUIRE(turn_distance(k_u.y, u.y) < 2e-6f);
    }
    for (float n : {0.0f, 1.0f, 50.0f, 1e4f, 1e6f}) {
      const Vec2 p = invert_phong_lobe(sample_phong_lobe(u, n), n);
      REQUIRE(p.x == Approx(u.x).margin(2e-5));
      if (u.x > 1e-4f) REQUIRE(turn_distance(p.y, u.y) < 2e-6f);
    }
  }
}

TEST_CASE("inverse maps of rim and pole points stay in the unit square", "[unit][stability]") {
  const Vec3 extremes[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -1, 0}, {0.6f, 0.8f, 0}, {-1, 1e-7f, 0}};
  for (const Vec3& w : extremes) {
    INFO("w = (" << w.x << ", " << w.y << ", " << w.z << ")");
    CHECK(in_unit_square(invert_uniform_sphere(w)));
    CHECK(in_unit_square(invert_uniform_hemisphere(w)));
    CHECK(in_unit_square(invert_cosine_hemisphere(w)));
    CHECK(in_unit_square(invert_phong_lobe(w, 10)));
    CHECK(in_unit_square(invert_uniform_cone(w, 2.0f)));
    CHECK(in_unit_square(invert_concentric_disk(Vec2(w.x, w.y) * 1.0000001f)));
  }
  CHECK(in_unit_square(invert_uniform_triangle(Vec2(1, 0))));
  CHECK(in_unit_square(invert_uniform_triangle(Vec2(0, 1))));
  CHECK(in_unit_square(invert_uniform_triangle(Vec2(0, 0))));
}

// --- pdfs integrate to one and vanish outside the support ----------------------------------------

TEST_CASE("every pdf integrates to one", "[unit]") {
  // Midpoint rule in z = cos theta over the whole sphere (the pdfs depend on z only): 2 pi int p dz.
  const int steps = 200000;
  double cosine = 0, hemisphere_check = 0;
  for (int i = 0; i < steps; ++i) {
    const float z = static_cast<float>(-1 + (i + 0.5) * 2.0 / steps);
    cosine += pdf_sa_cosine_hemisphere(z);
    hemisphere_check += z > 0 ? pdf_sa_uniform_hemisphere() : 0.0f;
  }
  CHECK(2 * kPiD * cosine * 2.0 / steps == Approx(1).epsilon(1e-5));
  CHECK(2 * kPiD * hemisphere_check * 2.0 / steps == Approx(1).epsilon(1e-5));
  CHECK(4 * kPiD * pdf_sa_uniform_sphere() == Approx(1).epsilon(1e-6));
  CHECK(kPiD * pdf_area_concentric_disk() == Approx(1).epsilon(1e-6));
  CHECK(0.37 * pdf_area_uniform_triangle(0.37f) == Approx(1).epsilon(1e-6));
  for (float k : {2.0f, 1.0f, 1e-3f, 1e-9f}) CHECK(2 * kPiD * k * pdf_sa_uniform_cone(k) == Approx(1).epsilon(1e-6));
  // Phong, in t = 1 - cos alpha over the hemisphere and beyond (t in [0, 2]); a window scaled to the
  // lobe width keeps the quadrature fine enough for n = 1e6.
  for (float n : {0.0f, 1.0f, 7.5f, 100.0f, 1e4f, 1e6f}) {
    const double t_max = std::min(2.0, 60.0 / (n + 1));
    double sum = 0;
    for (int i = 0; i < steps; ++i) sum += pdf_sa_phong_lobe_from_one_minus_cos(float((i + 0.5) * t_max / steps), n);
    INFO("n = " << n);
    CHECK(2 * kPiD * sum * t_max / steps == Approx(1).epsilon(1e-4));
  }
  // Zero outside the support.
  CHECK(pdf_sa_cosine_hemisphere(0.0f) == 0.0f);
  CHECK(pdf_sa_cosine_hemisphere(-0.5f) == 0.0f);
  CHECK(pdf_sa_phong_lobe(0.0f, 10) == 0.0f);
  CHECK(pdf_sa_phong_lobe(-0.2f, 0) == 0.0f);
  CHECK(pdf_sa_phong_lobe_from_one_minus_cos(1.0f, 3) == 0.0f);
  CHECK(pdf_sa_phong_lobe_from_one_minus_cos(1.5f, 0) == 0.0f);
  // The two Phong pdf forms agree where cos has enough digits.
  for (float c : {0.1f, 0.5f, 0.9f, 0.999f})
    CHECK(pdf_sa_phong_lobe(c, 20) == Approx(pdf_sa_phong_lobe_from_one_minus_cos(1 - c, 20)).epsilon(1e-5));
}

TEST_CASE("area to solid angle conversion", "[unit]") {
  CHECK(area_to_solid_angle(0.5f, 4.0f, 0.25f) == Approx(8.0f));
  CHECK(area_to_solid_angle(0.0f, 4.0f, 0.0f) == 0.0f);
  CHECK(std::isinf(area_to_solid_angle(1.0f, 4.0f, 0.0f)));
}

// --- hard cases ----------------------------------------------------------------------------------

TEST_CASE("grazing u gives finite unit directions with a positive or flagged pdf", "[stability]") {
  // D.6: u in {0, 1 - 2^-24, corners}. Cosine sampling at the rim returns z = 0 with pdf 0 (the
  // documented rejection flag); otherwise f cos / pdf is exactly the albedo for a Lambertian.
  const float albedo = 0.8f;
  for (const Vec2& u : boundary_us()) {
    INFO("u = (" << u.x << ", " << u.y << ")");
    const std::vector<Vec3> dirs = {sample_uniform_hemisphere(u), sample_uniform_sphere(u), sample_cosine_hemisphere(u),
                                    sample_uniform_cone(u, 1e-7f), sample_uniform_cone(u, 2.0f),
                                    sample_phong_lobe(u, 0), sample_phong_lobe(u, 1e6f)};
    for (const Vec3& w : dirs) {
      REQUIRE(std::isfinite(w.x));
      REQUIRE(std::isfinite(w.y));
      REQUIRE(std::isfinite(w.z));
      REQUIRE(glm::length(w) == Approx(1).margin(1e-6));
    }
    const Vec3 c = sample_cosine_hemisphere(u);
    REQUIRE(c.z >= 0);
    const float pdf = pdf_sa_cosine_hemisphere(c.z);
    if (pdf > 0) REQUIRE(albedo * kInvPi * c.z / pdf == Approx(albedo).epsilon(1e-6));
    else REQUIRE(c.z == 0);
    for (float n : {0.0f, 1.0f, 1e6f}) {
      const Vec3 p = sample_phong_lobe(u, n);
      REQUIRE(pdf_sa_phong_lobe_from_one_minus_cos(one_minus_cos_theta(p), n) > 0);
    }
    const Vec2 d = sample_concentric_disk(u);
    REQUIRE(glm::length(d) <= 1.0f + 1e-6f);
    const Vec2 b = sample_uniform_triangle(u);
    REQUIRE(b.x >= 0);
    REQUIRE(b.y >= 0);
    REQUIRE(b.x + b.y <= 1.0f + 1e-6f);
  }
}

TEST_CASE("Phong exponents 1e4 to 1e6 stay finite and accurate", "[stability]") {
  // D.8: the pdf at the peak is (n+1)/(2 pi) ~ 1.6e5 at n = 1e6; every sample has a finite pdf
  // matching the double-precision formula, and the mean of 1 - cos matches 1/(n+2)
  // (E[1 - cos] = 1 - (n+1)/(n+2) for cos^(n+1) distributed as u) by a z-test.
  for (float n : {1e4f, 1e5f, 1e6f}) {
    Pcg32 rng(17, 1);
    const int count = 100000;
    double sum = 0, sum2 = 0, worst = 0;
    for (int i = 0; i < count; ++i) {
      const float u0 = rng.next_float();
      const Vec3 w = sample_phong_lobe(Vec2(u0, rng.next_float()), n);
      const double t = one_minus_cos_d(w);
      const float pdf = pdf_sa_phong_lobe_from_one_minus_cos(one_minus_cos_theta(w), n);
      const double exact = (n + 1.0) / (2 * kPiD) * std::exp(double(n) * std::log1p(-t));
      REQUIRE(std::isfinite(pdf));
      REQUIRE(pdf > 0);
      worst = std::max(worst, std::abs(pdf / exact - 1));
      sum += t;
      sum2 += t * t;
    }
    const double mean = sum / count, se = std::sqrt((sum2 / count - mean * mean) / count);
    INFO("n = " << n << " mean " << mean << " se " << se << " worst pdf error " << worst);
    CHECK(worst < 1e-3);
    CHECK(std::abs(mean - 1.0 / (n + 2.0)) < 4.5 * se);
  }
  CHECK(pdf_sa_phong_lobe_from_one_minus_cos(0.0f, 1e6f) == Approx((1e6 + 1) / (2 * kPiD)).epsilon(1e-6));
}

TEST_CASE("tiny cones keep an accurate finite pdf and irradiance", "[stability]") {
  // D.8: a sphere at r/d in {1e-2 ... 1e-5}: the cone pdf equals 1/(2 pi (1 - cos theta_max)) computed
  // in double (as 2 sin^2(theta_max / 2)) to 1e-4 relative, and the cone estimate of the irradiance
  // E = pi L (r/d)^2 passes a z-test (A.2), with L = 1 and the receiver facing the sphere. For tiny
  // cones cos is 1 to within float rounding, the sample variance vanishes, and the test falls back
  // to D.8's accuracy requirement of 1e-4 relative.
  for (double ratio : {1e-2, 1e-3, 1e-4, 1e-5}) {
    const float sin2 = static_cast<float>(ratio * ratio);
    const float k = one_minus_cos_from_sin2(sin2);
    const double exact_k = 2 * sqr(std::sin(std::asin(ratio) / 2));
    const float pdf = pdf_sa_uniform_cone(k);
    INFO("r/d = " << ratio);
    REQUIRE(std::isfinite(pdf));
    CHECK(pdf == Approx(1 / (2 * kPiD * exact_k)).epsilon(1e-4));
    Pcg32 rng(23, 2);
    const int count = 20000;
    double sum = 0, sum2 = 0;
    for (int i = 0; i < count; ++i) {
      const float u0 = rng.next_float();
      const Vec3 w = sample_uniform_cone(Vec2(u0, rng.next_float()), k);
      REQUIRE(one_minus_cos_d(w) <= double(k) * (1 + 1e-5));
      const double f = double(w.z) / pdf;  // L cos / pdf
      sum += f;
      sum2 += f * f;
    }
    const double mean = sum / count, se = std::sqrt(std::max(0.0, sum2 / count - mean * mean) / count);
    const double exact_e = kPiD * ratio * ratio;
    CHECK(std::abs(mean - exact_e) <= std::max(4.5 * se, 1e-4 * exact_e));
  }
}

// --- discrete distribution -----------------------------------------------------------------------

TEST_CASE("discrete distribution pmf and choice frequencies", "[unit]") {
  const std::vector<float> weights = {0, 3, 0.5f, 0, 10, 1e-3f, 2, 0};
  const DiscreteDistribution d(weights);
  REQUIRE(d.size() == weights.size());
  REQUIRE(d.total() == Approx(15.501));
  for (size_t i = 0; i < weights.size(); ++i) CHECK(d.pmf(int(i)) == Approx(weights[i] / 15.501).epsilon(1e-6));
  CHECK(d.pmf(-1) == 0.0f);
  CHECK(d.pmf(8) == 0.0f);
  // Frequencies: a chi-square test with one cell per item (the density is constant per cell).
  const int n = int(weights.size());
  const Chi2Sampler choose = [&](Vec2 u) -> std::optional<Vec2> {
    float pmf = 0;
    const int i = d.sample(u.x, &pmf);
    if (pmf != d.pmf(i) || pmf <= 0) return Vec2(-1, -1);  // a wrong pmf or a zero-weight item
    return Vec2(float(i) + 0.5f, 0.5f);
  };
  Chi2Options o = options("discrete_choice", 50);
  o.nx = n;
  o.ny = 1;
  require_pass(chi2_test(o, Chi2Rect{0, double(n), 0, 1}, choose,
                         [&](double x, double) { return double(d.pmf(std::min(int(x), n - 1))); }));
}

TEST_CASE("discrete distribution remapped u is uniform and zero weights are never chosen", "[unit]") {
  const std::vector<float> weights = {0, 1, 0, 2, 0};
  const DiscreteDistribution d(weights);
  CHECK(d.sample(0.0f) == 1);
  CHECK(d.sample(kOneMinusEpsilon) == 3);
  CHECK(d.sample(1.0f) == 3);  // out of range: clamped, still a positive item
  CHECK(d.sample(-0.5f) == 1);
  // The remapped u within item 3 is uniform in [0, 1): 1D chi-square on 32 cells.
  const Chi2Sampler remap = [&](Vec2 u) -> std::optional<Vec2> {
    float r = 0;
    if (d.sample(u.x, nullptr, &r) != 3) return std::nullopt;
    if (!(r >= 0 && r < 1)) return Vec2(-1, -1);
    return Vec2(r, 0.5f);
  };
  Chi2Options o = options("discrete_remap", 51);
  o.nx = 32;
  o.ny = 1;
  require_pass(chi2_test(o, {}, remap, [&](double, double) { return double(d.pmf(3)); }));
}

TEST_CASE("discrete distribution rejects bad weights clearly", "[unit]") {
  const std::vector<float> negative = {1, -1};
  const std::vector<float> nan = {1, std::nanf("")};
  const std::vector<float> inf = {kInfinity};
  CHECK_THROWS_AS(DiscreteDistribution(negative), std::invalid_argument);
  CHECK_THROWS_WITH(DiscreteDistribution(nan), Catch::Contains("weight 1"));
  CHECK_THROWS_AS(DiscreteDistribution(inf), std::invalid_argument);
  const std::vector<float> zeros = {0, 0};
  const DiscreteDistribution empty(zeros);
  float pmf = 1;
  CHECK(empty.sample(0.3f, &pmf) == -1);
  CHECK(pmf == 0.0f);
  CHECK(DiscreteDistribution().sample(0.5f) == -1);
  const std::vector<float> one = {1};
  CHECK(DiscreteDistribution(one).sample(std::nanf("")) == -1);
  CHECK(DiscreteDistribution(one).sample(0.7f) == 0);
}
