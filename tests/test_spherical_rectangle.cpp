// Spherical rectangle sampling (Urena, Fajardo, King 2013): its solid angle against closed forms
// and the Van Oosterom-Strackee triangle formula, its distribution against uniform-in-solid-angle
// (chi-square in the rectangle's own coordinates), and finite samples at the extremes.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "common/lights/spherical_rectangle.hpp"
#include "common/rng.hpp"
#include "tests/support/chi2.hpp"

using namespace ris;

namespace {

// Solid angle of the triangle (a, b, c) seen from the origin (Van Oosterom and Strackee 1983).
double triangle_solid_angle(const DVec3& a, const DVec3& b, const DVec3& c) {
  double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  double num = std::abs(glm::dot(a, glm::cross(b, c)));
  double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
  return 2.0 * std::atan2(num, den);
}

double rectangle_solid_angle(const DVec3& o, const DVec3& corner, const DVec3& ex, const DVec3& ey) {
  DVec3 a = corner - o, b = a + ex, c = a + ex + ey, d = a + ey;
  return triangle_solid_angle(a, b, c) + triangle_solid_angle(a, c, d);
}

}  // namespace

TEST_CASE("polar_angle is atan2 to a relative 3e-9 in every octant", "[unit][ch03]") {
  // Random directions at every ratio |y / x| from 1e-12 to 1e12 and every sign, and the axes and
  // diagonals exactly: against libm's double atan2 (correctly rounded to within an ulp or so).
  Pcg32 rng(3, 0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double ratio = std::pow(10.0, 24.0 * rng.next_double() - 12.0);
    const double scale = std::pow(10.0, 60.0 * rng.next_double() - 30.0);
    const double x = (rng.next_float() < 0.5f ? -scale : scale);
    const double y = (rng.next_float() < 0.5f ? -ratio : ratio) * scale;
    const double ref = std::atan2(y, x);
    worst = std::max(worst, std::abs(polar_angle(y, x) - ref) / std::abs(ref));
  }
  INFO("worst relative error " << worst);
  CHECK(worst <= 3e-9);
  CHECK(worst > 1e-10);  // the polynomial is not exact: a measured bound, not a vacuous one
  for (double x : {-2.0, -0.0, 0.0, 2.0})
    for (double y : {-2.0, -0.0, 0.0, 2.0}) {
      INFO("x " << x << " y " << y);
      CHECK(polar_angle(y, x) == Approx(std::atan2(y, x)).epsilon(3e-9).margin(0.0));
      CHECK(std::signbit(polar_angle(y, x)) == std::signbit(std::atan2(y, x)));
    }
}

TEST_CASE("unit square at distance 1 subtends 0.805432 sr", "[unit][ch03]") {
  SphericalRectangle sr(Vec3(0.0f), Vec3(-0.5f, -0.5f, 1.0f), Vec3(1, 0, 0), Vec3(0, 1, 0));
  CHECK(sr.solid_angle() == Approx(0.805432).epsilon(1e-6));
  CHECK(sr.solid_angle() == Approx(4.0 * std::asin(0.2)).epsilon(1e-8));
  // Seen from below or above, the same.
  SphericalRectangle below(Vec3(0, 0, 2), Vec3(-0.5f, -0.5f, 1.0f), Vec3(1, 0, 0), Vec3(0, 1, 0));
  CHECK(below.solid_angle() == Approx(0.805432).epsilon(1e-6));
}

TEST_CASE("spherical rectangle solid angle matches Van Oosterom-Strackee from tiny to nearly 2 pi", "[unit][stability][ch03]") {
  struct Case {
    Vec3 o, corner, ex, ey;
  };
  // Measured relative error (Van Oosterom-Strackee in the rectangle's frame, polar_angle): 2.7e-9
  // to 2.9e-9 from 1e-8 sr to 0.03 sr, 6e-12 and 6e-14 within 1e-2 and 1e-4 of 2 pi (the float
  // atan2 it replaced gave 2e-8 to 5e-8); the reference itself, in the world frame, has about
  // 1e-16 / S. Cases: a tiny 1e-4 square at distance 1 (1e-8 sr), far, off-axis, tilted, and a
  // point 1e-3 and 1e-5 above a unit square.
  Case cases[] = {
      {Vec3(0.0f), Vec3(-5e-5f, -5e-5f, 1.0f), Vec3(1e-4f, 0, 0), Vec3(0, 1e-4f, 0)},
      {Vec3(0.0f), Vec3(100.0f, 50.0f, 1000.0f), Vec3(2, 0, 0), Vec3(0, 3, 0)},
      {Vec3(0.3f, -0.2f, 0.1f), Vec3(1.0f, 0.5f, 0.7f), Vec3(0.6f, 0.8f, 0), Vec3(0, 0, 2.0f)},
      {Vec3(0.2f, 0.1f, 1e-3f), Vec3(-0.5f, -0.5f, 0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0)},
      {Vec3(0.2f, 0.1f, 1e-5f), Vec3(-0.5f, -0.5f, 0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0)},
  };
  for (const Case& c : cases) {
    SphericalRectangle sr(c.o, c.corner, c.ex, c.ey);
    double ref = rectangle_solid_angle(DVec3(c.o), DVec3(c.corner), DVec3(c.ex), DVec3(c.ey));
    INFO("reference " << ref << " relative error " << (sr.solid_angle() - ref) / ref);
    CHECK(sr.usable());
    CHECK(sr.solid_angle() == Approx(ref).epsilon(1e-8));
    // The MIS pdf takes the solid angle alone from the light's frame: the very same number.
    CHECK(ris::rectangle_solid_angle(c.o, rectangle_frame(c.corner, c.ex, c.ey)) == sr.solid_angle());
  }
  // kMinSolidAngle = 1e-9: a 3.2e-5 square at distance 1 is still sampled by solid angle.
  CHECK(SphericalRectangle(Vec3(0.0f), Vec3(-1.6e-5f, -1.6e-5f, 1.0f), Vec3(3.2e-5f, 0, 0), Vec3(0, 3.2e-5f, 0)).usable());
  // Below the precise range (1e-10 sr): not usable, the caller samples by area.
  CHECK_FALSE(SphericalRectangle(Vec3(0.0f), Vec3(-5e-6f, -5e-6f, 1.0f), Vec3(1e-5f, 0, 0), Vec3(0, 1e-5f, 0)).usable());
  // In the rectangle's plane: no solid angle, never a NaN.
  SphericalRectangle in_plane(Vec3(2, 0, 0), Vec3(-0.5f, -0.5f, 0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0));
  CHECK(in_plane.solid_angle() == 0.0);
  CHECK_FALSE(in_plane.usable());
}

TEST_CASE("spherical rectangle samples are uniform in solid angle", "[unit][ch03]") {
  // Uniform per steradian means, on the rectangle, the area density cos(theta_l) / (d^2 S):
  // binned in the rectangle's coordinates (s, t) in [0, 1]^2 that is A cos / (d^2 S), smooth.
  struct Case {
    const char* name;
    Vec3 o, corner, ex, ey;
  };
  Case cases[] = {
      {"srect_centred", Vec3(0.0f), Vec3(-0.5f, -0.5f, 0.5f), Vec3(1, 0, 0), Vec3(0, 1, 0)},
      {"srect_offaxis", Vec3(0.4f, -0.3f, 0.2f), Vec3(0.5f, 0.0f, 0.5f), Vec3(0.8f, 0.6f, 0), Vec3(0, 0, 1.5f)},
      {"srect_close", Vec3(0.1f, 0.2f, 0.05f), Vec3(-0.5f, -0.5f, 0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0)},
      // Most of the hemisphere (5.7 sr) and a tiny, far, off-axis rectangle (8e-9 sr, near the
      // origin so that the float points it returns resolve it finely): the rotation of
      // (cos k, sin k) by phi must hold at both ends of the range.
      {"srect_wide", Vec3(0.1f, 0.2f, 0.1f), Vec3(-1.0f, -1.0f, 0.0f), Vec3(2, 0, 0), Vec3(0, 2, 0)},
      {"srect_tiny", Vec3(-3.0f, -2.0f, -10.0f), Vec3(0.0f), Vec3(1e-3f, 0, 0), Vec3(0, 0.6e-3f, 0.8e-3f)},
  };
  for (const Case& c : cases) {
    SphericalRectangle sr(c.o, c.corner, c.ex, c.ey);
    DVec3 o(c.o), corner(c.corner), ex(c.ex), ey(c.ey);
    DVec3 n = glm::normalize(glm::cross(ex, ey));
    double area = glm::length(glm::cross(ex, ey));
    double omega = sr.solid_angle();
    test::Chi2Options opt;
    opt.name = c.name;
    opt.nx = 32;
    opt.ny = 32;
    opt.samples = 200000;
    opt.num_tests = 5;
    INFO("solid angle " << sr.solid_angle());
    auto sample = [&](Vec2 u) -> std::optional<Vec2> {
      DVec3 q = DVec3(sr.sample(u)) - corner;
      return Vec2(float(glm::dot(q, ex) / glm::dot(ex, ex)), float(glm::dot(q, ey) / glm::dot(ey, ey)));
    };
    auto density = [&](double s, double t) {
      DVec3 d = corner + s * ex + t * ey - o;
      double d2 = glm::dot(d, d);
      return area * std::abs(glm::dot(n, d)) / std::sqrt(d2) / (d2 * omega);
    };
    test::Chi2Result r = test::chi2_test(opt, {}, sample, density);
    INFO(c.name << ": " << r.message << " chi2 " << r.statistic << " dof " << r.dof << " p " << r.p_value);
    CHECK(r.density_integral == Approx(1.0).epsilon(1e-4));
    CHECK(r.passed);
    if (c.name == std::string("srect_close")) {
      // The test can fail: the same samples against uniform-by-area are rejected.
      opt.name = "srect_close_area";
      CHECK_FALSE(test::chi2_test(opt, {}, sample, [](double, double) { return 1.0; }).passed);
    }
  }
}

TEST_CASE("spherical rectangle samples stay on the rectangle at the extremes", "[stability][ch03]") {
  Pcg32 rng(7, 0);
  Vec2 corners[] = {Vec2(0.0f), Vec2(0.0f, kOneMinusEpsilon), Vec2(kOneMinusEpsilon, 0.0f), Vec2(kOneMinusEpsilon)};
  for (float h : {1e-5f, 1e-3f, 1.0f, 1e3f}) {
    SphericalRectangle sr(Vec3(0.1f, 0.2f, h), Vec3(-0.5f, -0.5f, 0.0f), Vec3(1, 0, 0), Vec3(0, 1, 0));
    int bad = 0;
    auto check = [&](Vec2 u) {
      Vec3 p = sr.sample(u);
      bool ok = std::isfinite(p.x) && std::isfinite(p.y) && p.z == 0.0f && std::abs(p.x) <= 0.5f &&
                std::abs(p.y) <= 0.5f;
      if (!ok) ++bad;
    };
    for (Vec2 u : corners) check(u);
    for (int i = 0; i < 10000; ++i) check(Vec2(rng.next_float(), rng.next_float()));
    INFO("height " << h);
    CHECK(bad == 0);
  }
}
