// Tests for common/bsdf (with common/bsdf/phong and common/bsdf/fresnel): Lambert's zero-variance weight, the
// modified Phong albedo table of docs/analytic-oracles.md § A.9, chi-square fits of sample()
// against pdf_sa(), weight = eval |cos| / pdf, energy bounds, the smooth dielectric (Fresnel
// against Hecht's forms, total internal reflection, the F-split, Snell's law, the adjoint of Veach
// 1997 ch. 5, the slab transmittance (1 - R)/(1 + R)) and the hard cases of D.6 and D.8.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <vector>

#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/fresnel.hpp"
#include "common/rng.hpp"
#include "tests/support/chi2.hpp"

using namespace ris;
using namespace ris::test;

namespace {

constexpr double kZ = 4.5;        // z-test threshold (many tests in this file, fixed seeds)
constexpr int kChi2Tests = 15;    // the chi-square tests of this file are one family (Sidak)
const Vec3 kUp(0.0f, 0.0f, 1.0f);

Material lambert(Rgb albedo) {
  Material m;
  m.albedo = albedo;
  return m;
}
Material phong(float ks, float n, Rgb albedo = Rgb(0.0f)) {
  Material m;
  m.albedo = albedo;
  m.phong_ks = ks;
  m.phong_n = n;
  return m;
}
Material glass(float ior, Rgb tint = Rgb(1.0f)) {
  Material m;
  m.dielectric = true;
  m.transmission = tint;
  m.ior = ior;
  return m;
}

// The direction at polar angle theta (degrees) from +z in the xz plane, computed in double.
Vec3 polar(double theta_deg, double phi = 0) {
  const double t = theta_deg * kPiD / 180;
  const float z = theta_deg == 90 ? 0.0f : float(std::cos(t));  // cos(pi/2) is 6e-17 in double
  return Vec3(float(std::sin(t) * std::cos(phi)), float(std::sin(t) * std::sin(phi)), z);
}

Vec2 next_u(Pcg32& rng) {
  const float a = rng.next_float();
  return Vec2(a, rng.next_float());
}

Vec3 random_dir(Pcg32& rng) {
  const float z = 1 - 2 * rng.next_float(), phi = 2 * kPi * rng.next_float();
  const float r = safe_sqrt(1 - z * z);
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// Mean and standard error of a stream of values (double accumulation).
struct Mean {
  double sum = 0, sum2 = 0;
  uint64_t n = 0;
  void add(double x) { sum += x, sum2 += x * x, ++n; }
  double mean() const { return sum / double(n); }
  double std_error() const {
    const double m = mean();
    return std::sqrt(std::max(0.0, sum2 / double(n) - m * m) / double(n - 1));
  }
};

Chi2Options chi2_options(const std::string& name, uint64_t seed) {
  return Chi2Options{.name = name, .seed = seed, .num_tests = kChi2Tests};
}

void require_pass(const Chi2Result& r) {
  INFO(r.message << " (chi2 " << r.statistic << ", dof " << r.dof << ", p " << r.p_value
                 << ", outside " << r.outside << ")");
  REQUIRE(r.passed);
}

// sample() against pdf_sa() on the sphere of directions in the local frame of `frame`; delta
// samples and failures fall into the chi2 helper's outside cell.
Chi2Result chi2_bsdf(const std::string& name, uint64_t seed, const Bsdf& bsdf, const Frame& frame,
                     const Vec3& wo, double z0 = -1, double z1 = 1) {
  Pcg32 lobe_rng(seed, 7);
  const auto sampler = [&](Vec2 u) -> std::optional<Vec3> {
    BsdfSample s;
    if (!bsdf.sample(wo, u, lobe_rng.next_float(), Transport::Radiance, &s) || s.delta)
      return std::nullopt;
    return frame.to_local(s.wi);
  };
  const auto pdf = [&](const DVec3& w) {
    return double(bsdf.pdf_sa(wo, frame.to_world(Vec3(w))));
  };
  return chi2_test_sphere(chi2_options(name, seed), sampler, pdf, z0, z1);
}

// The float precision of comparing a sample's closed-form weight and pdf with eval and pdf_sa at
// its world direction: the direction passes through rotations (error delta ~ 2^-21 per component)
// before eval sees it. A Phong lobe turns an angle error delta into a relative error
// n tan(alpha) delta ~ n alpha delta (alpha the angle to the mirror direction), and a grazing
// cosine into delta / cos.
double float_tol(double n, double alpha, double abs_cos) {
  const double delta = 0x1p-21;
  return 2e-5 + n * alpha * delta + delta / abs_cos;
}

// The angle between wi and the mirror of wo about the normal n, in double.
double mirror_angle(const Vec3& n, const Vec3& wo, const Vec3& wi) {
  const DVec3 nd(n), o(wo), i(wi);
  const DVec3 r = 2 * glm::dot(nd, o) * nd - o;
  return std::atan2(glm::length(glm::cross(r, i)), glm::dot(r, i));
}

double rel_diff(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-30); }

}  // namespace

// --- Lambert ---------------------------------------------------------------------------------------

TEST_CASE("Lambert weight is exactly the albedo and agrees with eval over pdf", "[unit][bsdf]") {
  const Rgb rho(0.8f, 0.5f, 0.2f);
  Pcg32 rng(1, 1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 ng = random_dir(rng);
    const Bsdf bsdf(lambert(rho), ng, ng);
    const Vec3 wo = random_dir(rng);  // either side: two-sided
    BsdfSample s;
    if (!bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Radiance, &s)) continue;
    REQUIRE_FALSE(s.delta);
    REQUIRE(s.weight == rho);  // zero variance: f cos / pdf = rho exactly
    REQUIRE(glm::dot(s.wi, ng) * glm::dot(wo, ng) > 0);
    const Rgb f = bsdf.eval(wo, s.wi);
    CHECK(f.r == Approx(rho.r / kPi).epsilon(1e-6));
    CHECK(s.pdf_sa == Approx(bsdf.pdf_sa(wo, s.wi)).epsilon(1e-5));
    CHECK(s.pdf_sa == Approx(bsdf.abs_cos(s.wi) / kPi).epsilon(1e-5));
    CHECK(f.g * bsdf.abs_cos(s.wi) / s.pdf_sa == Approx(rho.g).epsilon(1e-5));
    // The other side of the surface gets nothing (no leak) and has no density.
    CHECK(bsdf.eval(wo, -s.wi) == Rgb(0.0f));
    CHECK(bsdf.pdf_sa(wo, -s.wi) == 0.0f);
  }
}

TEST_CASE("opaque surfaces shade the side of wo and ignore the shading normal's sign", "[unit][bsdf]") {
  const Material m = phong(0.4f, 20, Rgb(0.5f));
  const Bsdf front(m, kUp, kUp), flipped(m, -kUp, kUp);
  Pcg32 rng(2, 1);
  for (int i = 0; i < 500; ++i) {
    const Vec3 wo = random_dir(rng), wi = random_dir(rng);
    CHECK(front.eval(wo, wi) == flipped.eval(wo, wi));
    CHECK(front.pdf_sa(wo, wi) == flipped.pdf_sa(wo, wi));
    // Two-sided and mirror-symmetric: the back side sees the mirror image of the front.
    const Vec3 wo_m(wo.x, wo.y, -wo.z), wi_m(wi.x, wi.y, -wi.z);
    CHECK(front.eval(wo, wi).r == Approx(front.eval(wo_m, wi_m).r).epsilon(1e-6));
    if (wo.z * wi.z <= 0) CHECK(front.eval(wo, wi) == Rgb(0.0f));
  }
}

TEST_CASE("shading normals never leak light through the geometric surface", "[unit][bsdf]") {
  // A shading normal tilted 27 degrees from the geometric one: some directions are above the
  // shading hemisphere but behind the surface. Reflection lobes must give them nothing.
  const Vec3 ns = glm::normalize(Vec3(0.5f, 0.0f, 1.0f));
  const Bsdf bsdf(phong(0.5f, 5, Rgb(0.5f)), ns, kUp);
  Pcg32 rng(3, 1);
  int leaky = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 wo = random_dir(rng), wi = random_dir(rng);
    if (wo.z * wi.z < 0 && glm::dot(wo, ns) * glm::dot(wi, ns) > 0) {
      ++leaky;
      CHECK(bsdf.eval(wo, wi) == Rgb(0.0f));
      CHECK(bsdf.pdf_sa(wo, wi) == 0.0f);
    }
    BsdfSample s;
    if (bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Radiance, &s))
      CHECK(s.wi.z * wo.z > 0);
  }
  CHECK(leaky > 100);
}

// --- modified Phong --------------------------------------------------------------------------------

TEST_CASE("modified Phong directional albedo and horizon loss match table A.9", "[analytic][exercise][ch04][ex_phong_sample]") {
  // docs/analytic-oracles.md § A.9: A(theta_o) / fraction of lobe samples above the horizon, Ks =
  // 1.
  struct Row {
    float n;
    double a[6], frac[6];
  };
  const double thetas[6] = {0, 45, 60, 75, 85, 89};
  const Row rows[] = {
      {1, {1.000, 0.755, 0.609, 0.458, 0.363, 0.327}, {1.000, 0.854, 0.750, 0.629, 0.544, 0.509}},
      {10, {1.000, 0.707, 0.505, 0.292, 0.171, 0.132}, {1.000, 0.997, 0.959, 0.804, 0.612, 0.523}},
      {100, {1.000, 0.707, 0.500, 0.259, 0.098, 0.049}, {1.000, 1.000, 1.000, 0.996, 0.810, 0.570}},
      {1000, {1.000, 0.707, 0.500, 0.259, 0.087, 0.023}, {1.000, 1.000, 1.000, 1.000, 0.997, 0.710}},
  };
  constexpr int kSamples = 400000;
  constexpr double kRounding = 0.0005;  // the table has three digits
  for (const Row& row : rows) {
    const Bsdf bsdf(phong(1, row.n), kUp, kUp);
    for (int j = 0; j < 6; ++j) {
      const Vec3 wo = polar(thetas[j]);
      Pcg32 rng(uint64_t(row.n) * 100 + j, 3);
      Mean albedo;
      uint64_t above = 0;
      for (int i = 0; i < kSamples; ++i) {
        BsdfSample s;
        const bool ok = bsdf.sample(wo, next_u(rng), 0.5f, Transport::Radiance, &s);
        albedo.add(ok ? s.weight.r : 0.0);
        above += ok;
      }
      const double frac = double(above) / kSamples;
      const double frac_se = std::sqrt(row.frac[j] * (1 - row.frac[j]) / kSamples);
      INFO("n " << row.n << " theta " << thetas[j] << ": A " << albedo.mean() << " +- "
                << albedo.std_error() << " (table " << row.a[j] << "), frac " << frac << " (table "
                << row.frac[j] << ")");
      CHECK(std::abs(albedo.mean() - row.a[j]) <= kZ * albedo.std_error() + kRounding);
      CHECK(std::abs(frac - row.frac[j]) <= kZ * frac_se + kRounding);
    }
  }
}

TEST_CASE("Phong eval integrates to the albedo of lobe sampling", "[analytic][ch04]") {
  // An estimator independent of sample(): uniform hemisphere directions, eval cos 2 pi.
  constexpr int kSamples = 400000;
  for (float n : {1.0f, 10.0f, 50.0f}) {
    for (double theta : {0.0, 60.0, 85.0}) {
      const Bsdf bsdf(phong(1, n), kUp, kUp);
      const Vec3 wo = polar(theta);
      Pcg32 rng(uint64_t(n) * 10 + uint64_t(theta), 4);
      Mean uniform, lobe;
      for (int i = 0; i < kSamples; ++i) {
        const Vec2 u = next_u(rng);
        const float z = 1 - u.x, r = safe_sqrt(1 - z * z), phi = 2 * kPi * u.y;
        const Vec3 wi(r * std::cos(phi), r * std::sin(phi), z);
        uniform.add(double(bsdf.eval(wo, wi).r) * wi.z * 2 * kPiD);
        BsdfSample s;
        lobe.add(bsdf.sample(wo, next_u(rng), 0.5f, Transport::Radiance, &s) ? s.weight.r : 0.0);
      }
      const double se = std::hypot(uniform.std_error(), lobe.std_error());
      INFO("n " << n << " theta " << theta << ": uniform " << uniform.mean() << " lobe " << lobe.mean());
      CHECK(std::abs(uniform.mean() - lobe.mean()) <= kZ * se);
      CHECK(lobe.mean() <= 1 + kZ * lobe.std_error());  // white furnace: A <= Ks
    }
  }
}

// --- chi-square: sample() against pdf_sa() ---------------------------------------------------------

TEST_CASE("chi2 Lambert", "[unit][bsdf]") {
  const Bsdf bsdf(lambert(Rgb(0.7f)), kUp, kUp);
  require_pass(chi2_bsdf("bsdf_lambert", 21, bsdf, Frame(kUp), polar(30)));
  // From the back side, on a tilted surface.
  const Vec3 n = glm::normalize(Vec3(0.3f, -0.5f, 0.8f));
  const Bsdf tilted(lambert(Rgb(0.7f)), n, n);
  require_pass(chi2_bsdf("bsdf_lambert_back", 22, tilted, Frame(n), -Frame(n).to_world(polar(50))));
}

TEST_CASE("chi2 modified Phong lobes", "[unit][ch04]") {
  uint64_t seed = 30;
  for (float n : {1.0f, 10.0f, 100.0f}) {
    for (double theta : {0.0, 45.0, 80.0}) {
      const Bsdf bsdf(phong(0.8f, n), kUp, kUp);
      const std::string name = "bsdf_phong_n" + std::to_string(int(n)) + "_t" + std::to_string(int(theta));
      require_pass(chi2_bsdf(name, ++seed, bsdf, Frame(kUp), polar(theta), 0, 1));
    }
  }
}

TEST_CASE("chi2 high Phong exponent in the lobe frame", "[stability][ch04]") {
  // D.8 / B.1: bin (phi, 1 - cos alpha) about the mirror direction, where dw = dphi d(1 - cos).
  const float n = 1e4f;
  const Bsdf bsdf(phong(1, n), kUp, kUp);
  const Vec3 wo = polar(60);
  const Frame lobe(Vec3(-wo.x, -wo.y, wo.z));
  const double t_max = 20.0 / n;  // cos^n = exp(-n t) is below e^-20 beyond
  Pcg32 lobe_rng(41, 7);
  const auto sampler = [&](Vec2 u) -> std::optional<Vec2> {
    BsdfSample s;
    if (!bsdf.sample(wo, u, lobe_rng.next_float(), Transport::Radiance, &s)) return std::nullopt;
    const DVec3 l(lobe.to_local(s.wi));
    double phi = std::atan2(l.y, l.x);
    if (phi < 0) phi += 2 * kPiD;
    return Vec2(float(phi), float((l.x * l.x + l.y * l.y) / (1 + l.z)));
  };
  const auto density = [&](double phi, double t) {
    const double s = std::sqrt(t * (2 - t));
    const Vec3 w = lobe.to_world(Vec3(float(s * std::cos(phi)), float(s * std::sin(phi)), float(1 - t)));
    return double(bsdf.pdf_sa(wo, w));
  };
  require_pass(chi2_test(chi2_options("bsdf_phong_1e4", 41), Chi2Rect{0, 2 * kPiD, 0, t_max},
                         sampler, density));
}

TEST_CASE("chi2 lobe mixtures", "[unit][bsdf]") {
  const Vec3 n = glm::normalize(Vec3(-0.2f, 0.4f, 0.9f));
  const Frame frame(n);
  const Bsdf glossy(phong(0.5f, 20, Rgb(0.2f, 0.4f, 0.3f)), n, n);
  require_pass(chi2_bsdf("bsdf_diffuse_phong", 51, glossy, frame, frame.to_world(polar(60, 1.0))));
  Material m = phong(0.3f, 200, Rgb(0.3f));
  m.mirror = Rgb(0.3f);  // its delta samples land in the outside cell
  const Bsdf three(m, n, n);
  require_pass(chi2_bsdf("bsdf_diffuse_phong_mirror", 52, three, frame, frame.to_world(polar(20, 2.0))));
  // The back side of a two-sided glossy surface.
  require_pass(chi2_bsdf("bsdf_diffuse_phong_back", 53, glossy, frame, -frame.to_world(polar(40))));
}

// --- weight, eval and pdf agree --------------------------------------------------------------------

TEST_CASE("sample weight equals eval cos over pdf for non-delta samples", "[unit][bsdf]") {
  Material three = phong(0.3f, 50, Rgb(0.4f, 0.3f, 0.2f));
  three.mirror = Rgb(0.2f);
  const Material materials[] = {lambert(Rgb(0.9f)), phong(0.7f, 10), phong(0.7f, 1000),
                                phong(0.5f, 30, Rgb(0.4f)), three};
  Pcg32 rng(60, 1);
  int checked = 0;
  for (const Material& m : materials) {
    for (int i = 0; i < 3000; ++i) {
      const Vec3 ng = random_dir(rng);
      const Bsdf bsdf(m, ng, ng);
      const Vec3 wo = random_dir(rng);
      BsdfSample s;
      if (!bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Radiance, &s) || s.delta)
        continue;
      const Rgb f = bsdf.eval(wo, s.wi);
      const float pdf = bsdf.pdf_sa(wo, s.wi);
      REQUIRE(pdf > 0);
      const double tol = float_tol(m.phong_ks > 0 ? m.phong_n : 0, mirror_angle(ng, wo, s.wi),
                                   bsdf.abs_cos(s.wi));
      for (int c = 0; c < 3; ++c)
        CHECK(rel_diff(s.weight[c], f[c] * bsdf.abs_cos(s.wi) / pdf) <= tol);
      CHECK(rel_diff(s.pdf_sa, pdf) <= tol);
      ++checked;
    }
  }
  CHECK(checked > 10000);
}

TEST_CASE("opaque lobes are reciprocal and the same in both transport modes", "[unit][bsdf]") {
  Pcg32 rng(61, 1);
  const Bsdf bsdf(phong(0.5f, 30, Rgb(0.4f)), kUp, kUp);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 wo = random_dir(rng), wi = random_dir(rng);
    const Rgb a = bsdf.eval(wo, wi), b = bsdf.eval(wi, wo);
    CHECK(a.r == Approx(b.r).epsilon(1e-5).margin(1e-12));
    const Vec2 u = next_u(rng);
    const float u_lobe = rng.next_float();
    BsdfSample r, m;
    const bool ok_r = bsdf.sample(wo, u, u_lobe, Transport::Radiance, &r);
    const bool ok_m = bsdf.sample(wo, u, u_lobe, Transport::Importance, &m);
    REQUIRE(ok_r == ok_m);
    if (ok_r) CHECK(r.weight == m.weight);
  }
}

// --- energy ----------------------------------------------------------------------------------------

TEST_CASE("mean weight is at most one when albedo plus Ks plus R is at most one", "[analytic][bsdf]") {
  Material a = phong(0.5f, 10, Rgb(0.5f));
  Material b = phong(0.3f, 100, Rgb(0.3f));
  b.mirror = Rgb(0.4f);
  Material c = lambert(Rgb(0.2f));
  c.mirror = Rgb(0.8f);
  c.mirror_fresnel = true;
  c.ior = 1.5f;
  const Material materials[] = {lambert(Rgb(1.0f)), phong(1, 1), a, b, c, glass(1.5f)};
  Pcg32 rng(70, 1);
  for (const Material& m : materials) {
    const Bsdf bsdf(m, kUp, kUp);
    for (double theta : {5.0, 40.0, 70.0, 88.0}) {
      const Vec3 wo = polar(theta, rng.next_float() * 6.0);
      Mean w;
      for (int i = 0; i < 100000; ++i) {
        BsdfSample s;
        const bool ok = bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Importance, &s);
        w.add(ok ? max_component(s.weight) : 0.0);
      }
      INFO("albedo " << m.albedo.r << " ks " << m.phong_ks << " R " << m.mirror.r << " glass "
                     << m.dielectric << " theta " << theta << ": " << w.mean() << " +- " << w.std_error());
      CHECK(w.mean() <= 1 + kZ * w.std_error() + 1e-6);
    }
  }
}

// --- the smooth dielectric -------------------------------------------------------------------------

TEST_CASE("Fresnel at normal incidence and grazing", "[unit][exercise][ch04][ex_fresnel]") {
  for (float eta : {1.5f, 1.33f, 2.4f}) {
    const double r0 = sqr((eta - 1.0) / (eta + 1.0));
    CHECK(fresnel_dielectric(1, eta) == Approx(r0).epsilon(1e-6));
    CHECK(fresnel_dielectric(1, 1 / eta) == Approx(r0).epsilon(1e-5));  // the same from inside
    CHECK(fresnel_dielectric(0, eta) == 1.0f);
  }
  CHECK(fresnel_dielectric(1, 1.5f) == Approx(0.04).epsilon(1e-6));
  CHECK(fresnel_dielectric(0.7f, 1.0f) == 0.0f);  // no interface, no reflection
}

TEST_CASE("Fresnel matches the sine and tangent forms of Hecht", "[unit][exercise][ch04][ex_fresnel]") {
  // Hecht, Optics, eqs. 4.42-4.43: R_s = sin^2(t_t - t_i)/sin^2(t_t + t_i),
  // R_p = tan^2(t_t - t_i)/tan^2(t_t + t_i), in double; an independent form of the same law.
  for (double eta : {1.5, 1 / 1.5, 2.4, 1.05}) {
    for (double deg = 0.5; deg < 90; deg += 0.5) {
      const double ti = deg * kPiD / 180, st = std::sin(ti) / eta;
      const float f = fresnel_dielectric(float(std::cos(ti)), float(eta));
      if (st >= 1) {
        CHECK(f == 1.0f);
        continue;
      }
      const double tt = std::asin(st);
      const double rs = sqr(std::sin(tt - ti) / std::sin(tt + ti));
      const double rp = sqr(std::tan(tt - ti) / std::tan(tt + ti));
      INFO("eta " << eta << " theta " << deg);
      CHECK(f == Approx((rs + rp) / 2).margin(3e-6));
    }
    // Brewster's angle tan(theta_B) = eta: the p wave is not reflected.
    const double tb = std::atan(eta), tt = kPiD / 2 - tb;
    CHECK(fresnel_dielectric(float(std::cos(tb)), float(eta)) ==
          Approx(sqr(std::sin(tt - tb) / std::sin(tt + tb)) / 2).margin(3e-6));
  }
}

TEST_CASE("total internal reflection beyond the critical angle", "[unit][ch10]") {
  // Leaving glass of index 1.5 (wo inside, on the back of the geometric normal): critical angle
  // asin(1/1.5) = 41.81 degrees.
  const Bsdf bsdf(glass(1.5f), kUp, kUp);
  Pcg32 rng(80, 1);
  for (double theta : {41.9, 45.0, 60.0, 89.0}) {
    const Vec3 wo = -polar(theta);
    for (int i = 0; i < 100; ++i) {
      BsdfSample s;
      REQUIRE(bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Radiance, &s));
      CHECK(s.delta);
      CHECK(s.wi.z < 0);  // reflected back into the glass
      CHECK(s.weight == Rgb(1.0f));
      CHECK(s.pdf_sa == 1.0f);
      CHECK(glm::length(s.wi - Vec3(-wo.x, -wo.y, wo.z)) < 1e-6f);
    }
  }
  CHECK(fresnel_dielectric(float(std::cos(41.7 * kPiD / 180)), 1 / 1.5f) < 1.0f);
}

TEST_CASE("the dielectric reflects with probability F", "[analytic][ch10]") {
  constexpr int kSamples = 200000;
  const Bsdf bsdf(glass(1.5f, Rgb(0.9f, 0.8f, 0.7f)), kUp, kUp);
  struct Case {
    double theta;
    bool inside;
  };
  for (const Case c : {Case{0, false}, Case{30, false}, Case{70, false}, Case{85, false}, Case{30, true}}) {
    const Vec3 wo = c.inside ? -polar(c.theta) : polar(c.theta);
    const double f = fresnel_dielectric(float(std::cos(c.theta * kPiD / 180)), c.inside ? 1 / 1.5f : 1.5f);
    Pcg32 rng(90 + uint64_t(c.theta), 2);
    uint64_t reflected = 0;
    for (int i = 0; i < kSamples; ++i) {
      BsdfSample s;
      REQUIRE(bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Radiance, &s));
      const bool refl = s.wi.z * wo.z > 0;
      reflected += refl;
      if (i < 100) CHECK(s.pdf_sa == Approx(refl ? f : 1 - f).epsilon(1e-5));
    }
    const double se = std::sqrt(f * (1 - f) / kSamples);
    INFO("theta " << c.theta << " inside " << c.inside << ": " << double(reflected) / kSamples << " vs F " << f);
    CHECK(std::abs(double(reflected) / kSamples - f) <= kZ * se + 1e-9);
  }
}

TEST_CASE("refraction obeys Snell's law and R plus T is one", "[unit][ch10]") {
  const float ior = 1.5f;
  const Bsdf bsdf(glass(ior), kUp, kUp);
  const Vec2 u_reflect(0.0f, 0.5f), u_refract(kOneMinusEpsilon, 0.5f);
  for (int side = 0; side < 2; ++side) {
    for (double theta = 0; theta < 90; theta += 7) {
      const Vec3 wo = side == 0 ? polar(theta, 0.7) : -polar(theta, 0.7);
      const double eta_o = side == 0 ? 1 : ior, eta_t = side == 0 ? ior : 1;
      BsdfSample t, r;
      if (!bsdf.sample(wo, u_refract, 0.5f, Transport::Radiance, &t) || t.wi.z * wo.z > 0)
        continue;  // total internal reflection
      INFO("side " << side << " theta " << theta);
      const double sin_o = std::sqrt(double(wo.x) * wo.x + double(wo.y) * wo.y);
      const double sin_t = std::sqrt(double(t.wi.x) * t.wi.x + double(t.wi.y) * t.wi.y);
      CHECK(eta_o * sin_o == Approx(eta_t * sin_t).epsilon(1e-5).margin(1e-7));
      CHECK(std::abs(glm::dot(t.wi, glm::cross(kUp, wo))) < 1e-6f);  // plane of incidence
      CHECK(glm::length(t.wi) == Approx(1).epsilon(1e-6));
      // Energy: F reflected plus (1 - F) transmitted, the 1/eta^2 of radiance undone.
      const float scale = float(sqr(eta_t / eta_o));
      if (bsdf.sample(wo, u_reflect, 0.5f, Transport::Radiance, &r) && r.wi.z * wo.z > 0) {
        CHECK(r.pdf_sa * r.weight.r + t.pdf_sa * t.weight.r * scale == Approx(1).epsilon(1e-6));
        BsdfSample ri, ti;
        REQUIRE(bsdf.sample(wo, u_reflect, 0.5f, Transport::Importance, &ri));
        REQUIRE(bsdf.sample(wo, u_refract, 0.5f, Transport::Importance, &ti));
        CHECK(ri.pdf_sa * ri.weight.r + ti.pdf_sa * ti.weight.r == Approx(1).epsilon(1e-6));
      } else {
        CHECK(theta == 0.0);  // F = 0.04 > 0 everywhere else: both branches exist
      }
    }
  }
}

TEST_CASE("the adjoint of refraction is reciprocal as in Veach chapter 5", "[analytic][ch10]") {
  // Veach 1997, 5.2-5.3: eta_i^2 dsigma(wi) = eta_o^2 dsigma(wo) across the interface, and the
  // adjoint BSDF is f*(wo, wi) = f(wi, wo). For the delta lobe this reads
  // W_importance(wo -> wi) = W_radiance(wi -> wo) eta_o^2 / eta_i^2, and the reversed path
  // refracts back to wo.
  const float ior = 1.5f;
  const Rgb tint(0.9f, 0.6f, 0.3f);
  const Bsdf bsdf(glass(ior, tint), kUp, kUp);
  const Vec2 u_refract(kOneMinusEpsilon, 0.5f);
  for (int side = 0; side < 2; ++side) {
    for (double theta = 0; theta < 40; theta += 3) {
      const Vec3 wo = side == 0 ? polar(theta, 2.0) : -polar(theta, 2.0);
      const double eta_o = side == 0 ? 1 : ior, eta_i = side == 0 ? ior : 1;
      BsdfSample fwd, back;
      REQUIRE(bsdf.sample(wo, u_refract, 0.5f, Transport::Importance, &fwd));
      REQUIRE(fwd.wi.z * wo.z < 0);
      REQUIRE(bsdf.sample(fwd.wi, u_refract, 0.5f, Transport::Radiance, &back));
      INFO("side " << side << " theta " << theta);
      CHECK(glm::length(back.wi - wo) < 2e-6f);
      CHECK(fwd.pdf_sa == Approx(back.pdf_sa).epsilon(1e-5));  // F is symmetric
      for (int c = 0; c < 3; ++c)
        CHECK(fwd.weight[c] * fwd.pdf_sa ==
              Approx(back.weight[c] * back.pdf_sa * sqr(eta_o / eta_i)).epsilon(1e-5));
    }
  }
}

TEST_CASE("a non-absorbing slab transmits one minus R over one plus R", "[analytic][ch10]") {
  // Two parallel interfaces (top: normal +z, glass below; bottom: normal -z, glass above). A
  // camera path enters from above and bounces between them; what leaves below scores its weight.
  // The geometric series of internal reflections sums to (1 - F)^2 sum F^2k = (1 - F)/(1 + F),
  // with F the Fresnel reflectance at the entry angle (the same inside, by Snell's law).
  const float ior = 1.5f;
  const Bsdf top(glass(ior), kUp, kUp), bottom(glass(ior), -kUp, -kUp);
  constexpr int kPaths = 200000;
  for (const Transport mode : {Transport::Radiance, Transport::Importance}) {
    for (double theta : {0.0, 60.0}) {
      const double f = fresnel_dielectric(float(std::cos(theta * kPiD / 180)), ior);
      Pcg32 rng(100 + uint64_t(theta), uint64_t(mode));
      Mean t;
      int truncated = 0;
      for (int p = 0; p < kPaths; ++p) {
        Vec3 dir = -polar(theta);  // travelling down onto the top interface
        bool at_top = true;
        Rgb beta(1.0f);
        double score = 0;
        for (int bounce = 0;; ++bounce) {
          if (bounce == 200) {
            ++truncated;
            break;
          }
          BsdfSample s;
          REQUIRE((at_top ? top : bottom).sample(-dir, next_u(rng), rng.next_float(), mode, &s));
          beta *= s.weight;
          dir = s.wi;
          if (at_top && dir.z > 0) break;  // reflected away above
          if (!at_top && dir.z < 0) {      // transmitted below
            score = beta.r;
            break;
          }
          at_top = !at_top;
        }
        t.add(score);
      }
      const double expected = (1 - f) / (1 + f);
      INFO("theta " << theta << ": " << t.mean() << " +- " << t.std_error() << " vs " << expected);
      CHECK(std::abs(t.mean() - expected) <= kZ * t.std_error());
      CHECK(truncated == 0);
      if (theta == 0.0) CHECK(expected == Approx(0.923077).epsilon(1e-5));
    }
  }
}

// --- hard cases (docs/analytic-oracles.md § D.6, D.8) --------------------------------------------

TEST_CASE("exponents 1e4 and 1e5 give finite consistent sample pdf and eval", "[stability][ch04]") {
  Pcg32 rng(110, 1);
  for (float n : {1e4f, 1e5f}) {
    const Bsdf bsdf(phong(0.9f, n), kUp, kUp);
    for (double theta : {0.0, 30.0, 80.0, 89.0}) {
      const Vec3 wo = polar(theta, 0.3);
      int ok = 0;
      for (int i = 0; i < 2000; ++i) {
        BsdfSample s;
        if (!bsdf.sample(wo, next_u(rng), rng.next_float(), Transport::Radiance, &s)) continue;
        ++ok;
        const Rgb f = bsdf.eval(wo, s.wi);
        const float pdf = bsdf.pdf_sa(wo, s.wi);
        REQUIRE(is_finite(f));
        REQUIRE(std::isfinite(pdf));
        REQUIRE(is_finite(s.weight));
        REQUIRE(pdf > 0);
        // The closed form in double: (n + 1)/(2 pi) cos^n(alpha), from 1 - cos in double.
        const Vec3 r(-wo.x, -wo.y, wo.z);
        const DVec3 d = DVec3(s.wi) - DVec3(r);
        const double t = glm::dot(d, d) / 2;
        const double pdf_d = (n + 1.0) / (2 * kPiD) * std::exp(n * std::log1p(-t));
        const double tol = float_tol(n, mirror_angle(kUp, wo, s.wi), bsdf.abs_cos(s.wi));
        CHECK(rel_diff(pdf, pdf_d) <= tol);
        CHECK(rel_diff(s.pdf_sa, pdf_d) <= tol);
        CHECK(rel_diff(s.weight.r, f.r * bsdf.abs_cos(s.wi) / pdf) <= tol);
      }
      CHECK(ok > 0);
    }
  }
}

TEST_CASE("grazing wo at 89.9999 and 90 degrees stays finite and non-negative", "[stability][bsdf]") {
  Material mix = phong(0.3f, 1e4f, Rgb(0.3f));
  mix.mirror = Rgb(0.3f);
  Material fresnel_mirror;
  fresnel_mirror.mirror = Rgb(1.0f);
  fresnel_mirror.mirror_fresnel = true;
  fresnel_mirror.ior = 1.5f;
  const Material materials[] = {lambert(Rgb(0.8f)), phong(1, 10), phong(1, 1e5f), mix,
                                fresnel_mirror, glass(1.5f), glass(1.0f)};
  const float one = kOneMinusEpsilon;
  const std::vector<Vec2> us = {{0, 0}, {0, one}, {one, 0}, {one, one}, {0.5f, 0.5f}, {0x1p-24f, 0.25f}};
  Pcg32 rng(120, 1);
  for (const Material& m : materials) {
    const Bsdf bsdf(m, kUp, kUp);
    for (double theta : {89.9999, 90.0, 90.0001}) {
      const Vec3 wo = polar(theta, 1.0);
      std::vector<Vec2> all = us;
      for (int i = 0; i < 200; ++i) all.push_back(next_u(rng));
      for (const Vec2 u : all) {
        for (float u_lobe : {0.0f, 0.5f, one}) {
          BsdfSample s;
          if (bsdf.sample(wo, u, u_lobe, Transport::Radiance, &s)) {
            CHECK(theta != 90.0);  // wo in the tangent plane scatters nothing
            REQUIRE(is_finite(s.weight));
            CHECK(glm::all(glm::greaterThanEqual(s.weight, Rgb(0.0f))));
            CHECK(std::isfinite(s.pdf_sa));
            CHECK(s.pdf_sa > 0);
            CHECK(glm::length(s.wi) == Approx(1).epsilon(1e-5));
          }
        }
        const Vec3 wi = random_dir(rng);
        const Rgb f = bsdf.eval(wo, wi);
        const float pdf = bsdf.pdf_sa(wo, wi);
        REQUIRE(is_finite(f));
        CHECK(glm::all(glm::greaterThanEqual(f, Rgb(0.0f))));
        CHECK((std::isfinite(pdf) && pdf >= 0));
        CHECK(is_finite(bsdf.albedo_hint(wo)));
      }
    }
  }
}

// --- interface -------------------------------------------------------------------------------------

TEST_CASE("lobe flags albedo hint and bad materials", "[unit][bsdf]") {
  CHECK(Bsdf(lambert(Rgb(0.5f)), kUp, kUp).has_non_delta());
  CHECK_FALSE(Bsdf(lambert(Rgb(0.5f)), kUp, kUp).is_delta_only());
  CHECK(Bsdf(glass(1.5f), kUp, kUp).is_delta_only());
  Material mirror;
  mirror.mirror = Rgb(0.9f);
  CHECK(Bsdf(mirror, kUp, kUp).is_delta_only());
  CHECK_FALSE(Bsdf(Material{}, kUp, kUp).is_delta_only());
  CHECK_FALSE(Bsdf(Material{}, kUp, kUp).has_non_delta());
  BsdfSample s;
  CHECK_FALSE(Bsdf(Material{}, kUp, kUp).sample(kUp, Vec2(0.5f), 0.5f, Transport::Radiance, &s));
  // The hint: albedo + Ks + R; for glass F + (1 - F) T (0.04 + 0.96 * 0.5 at normal incidence).
  CHECK(Bsdf(phong(0.2f, 10, Rgb(0.5f)), kUp, kUp).albedo_hint(kUp).r == Approx(0.7f));
  CHECK(Bsdf(glass(1.5f, Rgb(0.5f)), kUp, kUp).albedo_hint(kUp).g == Approx(0.52f).epsilon(1e-5));
  // A mirror weight is its reflectance over its choice probability.
  REQUIRE(Bsdf(mirror, kUp, kUp).sample(polar(30), Vec2(0.5f), 0.5f, Transport::Radiance, &s));
  CHECK((s.delta && s.pdf_sa == 1.0f && s.weight == Rgb(0.9f)));
  CHECK(glm::length(s.wi - polar(30, kPiD)) < 1e-6f);
  // Glass of index 1 is no interface: the ray passes straight through, tinted.
  REQUIRE(Bsdf(glass(1.0f, Rgb(0.5f)), kUp, kUp).sample(polar(30), Vec2(0.5f), 0.5f, Transport::Radiance, &s));
  CHECK((s.delta && s.pdf_sa == 1.0f && s.weight == Rgb(0.5f)));
  CHECK(glm::length(s.wi + polar(30)) < 1e-6f);
  Material bad = phong(0.5f, -1);
  CHECK_THROWS_AS(Bsdf(bad, kUp, kUp), std::invalid_argument);
  CHECK_THROWS_AS(Bsdf(glass(0.0f), kUp, kUp), std::invalid_argument);
  CHECK_THROWS_AS(Bsdf(glass(std::nanf("")), kUp, kUp), std::invalid_argument);
}
