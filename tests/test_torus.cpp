// Tests of common/shapes/poly_roots and common/shapes/torus: the root finder on quartics and
// sextics with known roots (simple, double, close and wide-ranging), and POV-Ray's torus against
// closed forms (hits and normals of rays along the axes, the tangent ray of the tube's top) from
// 1e-5 to 1e5 units, the nearest hit checked against an independent march of the inside test, and
// robust offsets (a ray leaving the outer equator outward never finds the torus again).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "common/rng.hpp"
#include "common/shapes/poly_roots.hpp"
#include "common/shapes/primitive.hpp"
#include "common/shapes/torus.hpp"

using namespace ris;

namespace {

// The coefficients (ascending) of prod (x - r_i).
std::vector<double> from_roots(const std::vector<double>& roots) {
  std::vector<double> c{1.0};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= r * c[i];
    }
    c = next;
  }
  return c;
}

std::vector<double> solve(const std::vector<double>& c, double lo, double hi) {
  double roots[kMaxPolyDegree];
  const int n = poly_roots(c.data(), static_cast<int>(c.size()) - 1, lo, hi, roots);
  return std::vector<double>(roots, roots + n);
}

bool hit_of(const Torus& t, Vec3 o, Vec3 d, Hit& h) { return t.intersect(Ray{o, d}, kInfinity, h); }

Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

}  // namespace

TEST_CASE("poly_roots finds simple roots of quartics to a few ulps", "[unit]") {
  for (double scale : {1e-5, 1.0, 1e5}) {
    const std::vector<double> want{-3.0 * scale, -0.5 * scale, 1.25 * scale, 7.0 * scale};
    const std::vector<double> got = solve(from_roots(want), -10.0 * scale, 10.0 * scale);
    INFO("scale " << scale);
    REQUIRE(got.size() == 4);
    for (int i = 0; i < 4; ++i) CHECK(got[i] == Approx(want[i]).epsilon(1e-12));
    // Only the roots inside the interval.
    const std::vector<double> inside = solve(from_roots(want), 0.0, 5.0 * scale);
    REQUIRE(inside.size() == 1);
    CHECK(inside[0] == Approx(1.25 * scale).epsilon(1e-12));
  }
  // Roots 1e-6 apart and roots 8 decades apart: each is isolated by the derivative's roots. Close
  // roots are ill-conditioned: each is good to the rounding of p there over |p'| (times 4).
  const std::vector<double> c_close = from_roots({1.0, 1.0 + 1e-6, 2.0, 3.0});
  const std::vector<double> close = solve(c_close, 0.0, 4.0);
  REQUIRE(close.size() == 4);
  const double d_close[4] = {c_close[1], 2.0 * c_close[2], 3.0 * c_close[3], 4.0 * c_close[4]};
  for (int i = 0; i < 2; ++i) {
    const double want = i == 0 ? 1.0 : 1.0 + 1e-6;
    double rounding = 0.0;
    poly_eval(c_close.data(), 4, want, &rounding);
    const double tol = 4.0 * rounding / std::abs(poly_eval(d_close, 3, want));
    CHECK(std::abs(close[i] - want) <= tol);
    CHECK(tol < 1e-7);  // the separation, 1e-6, is resolved
  }
  const std::vector<double> wide = solve(from_roots({1e-4, 1.0, 1e2, 1e4}), 0.0, 2e4);
  REQUIRE(wide.size() == 4);
  CHECK(wide[0] == Approx(1e-4).epsilon(1e-10));
  CHECK(wide[3] == Approx(1e4).epsilon(1e-12));
  // Degree lowered by a zero leading coefficient; no real roots; the quadratic and linear cases.
  CHECK(solve({-2.0, 0.0, 1.0, 0.0, 0.0}, 0.0, 2.0).size() == 1);
  CHECK(solve({1.0, 0.0, 1.0}, -10.0, 10.0).empty());
  CHECK(solve({0.0, 0.0, 0.0, 0.0, 0.0}, -1.0, 1.0).empty());
  CHECK(solve({3.0, -2.0}, 0.0, 2.0).at(0) == Approx(1.5));
}

TEST_CASE("poly_roots finds the simple and double roots of sextics from 1e-5 to 1e5", "[unit]") {
  static_assert(kMaxPolyDegree >= 6, "a lathe's cubic segment gives a sextic");
  for (double scale : {1e-5, 1.0, 1e5}) {
    const std::vector<double> want{-2.5 * scale, -1.0 * scale, 0.25 * scale,
                                   0.5 * scale,  3.0 * scale,  40.0 * scale};
    const std::vector<double> got = solve(from_roots(want), -50.0 * scale, 50.0 * scale);
    INFO("scale " << scale);
    REQUIRE(got.size() == 6);
    for (int i = 0; i < 6; ++i) CHECK(got[i] == Approx(want[i]).epsilon(1e-11));
    const std::vector<double> inside = solve(from_roots(want), 0.3 * scale, 4.0 * scale);
    REQUIRE(inside.size() == 2);
    CHECK(inside[0] == Approx(0.5 * scale).epsilon(1e-11));
    CHECK(inside[1] == Approx(3.0 * scale).epsilon(1e-11));
  }
  // (x - 1)^2 (x + 2) (x - 4) (x^2 + 1): a double root among simple ones and a complex pair.
  std::vector<double> c = from_roots({1.0, 1.0, -2.0, 4.0});
  std::vector<double> sextic(7, 0.0);
  for (size_t i = 0; i < c.size(); ++i) {
    sextic[i] += c[i];
    sextic[i + 2] += c[i];
  }
  const std::vector<double> got = solve(sextic, -5.0, 5.0);
  REQUIRE(got.size() == 3);
  CHECK(got[0] == Approx(-2.0).epsilon(1e-12));
  CHECK(got[1] == Approx(1.0).epsilon(1e-7));
  CHECK(got[2] == Approx(4.0).epsilon(1e-12));
}

TEST_CASE("poly_roots reports a double root once and at its place to half the digits", "[unit]") {
  // (x - 2)^2 (x + 1) (x - 5): the double root is a root of p' where p vanishes within rounding.
  const std::vector<double> got = solve(from_roots({2.0, 2.0, -1.0, 5.0}), -4.0, 8.0);
  REQUIRE(got.size() == 3);
  CHECK(got[0] == Approx(-1.0).epsilon(1e-12));
  CHECK(got[1] == Approx(2.0).epsilon(1e-7));
  CHECK(got[2] == Approx(5.0).epsilon(1e-12));
  // Two double roots, (x - 1)^2 (x - 3)^2 (a ray tangent to a torus at two points).
  const std::vector<double> two = solve(from_roots({1.0, 1.0, 3.0, 3.0}), 0.0, 4.0);
  REQUIRE(two.size() == 2);
  CHECK(two[0] == Approx(1.0).epsilon(1e-7));
  CHECK(two[1] == Approx(3.0).epsilon(1e-7));
  // Lifted by 1e-6 the double roots are gone: (x - 1)^2 (x - 3)^2 + 1e-6 > 0 everywhere.
  std::vector<double> lifted = from_roots({1.0, 1.0, 3.0, 3.0});
  lifted[0] += 1e-6;
  CHECK(solve(lifted, 0.0, 4.0).empty());
}

TEST_CASE("a torus is hit at the closed-form distances and normals from 1e-5 to 1e5", "[unit]") {
  for (float s : {1e-5f, 1.0f, 1e5f}) {
    const Torus tor{2.0f * s, 0.5f * s};
    INFO("scale " << s);
    Hit h;
    // Along x through the centre from x = -4: the outer equator at t = 1.5, normal -x; from the
    // centre of the hole, the inner equator at x = 1.5, its normal away from the core circle (-x).
    REQUIRE(hit_of(tor, s * Vec3(-4.0f, 0.0f, 0.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    CHECK(h.t == Approx(1.5f * s).epsilon(1e-5));
    CHECK(h.ng.x == Approx(-1.0f).margin(1e-5));
    CHECK(h.p.x == Approx(-2.5f * s).epsilon(1e-6));
    REQUIRE(hit_of(tor, Vec3(0.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    CHECK(h.t == Approx(1.5f * s).epsilon(1e-5));
    CHECK(h.ng.x == Approx(-1.0f).margin(1e-5));
    // From inside the tube (on the core circle) straight up: the top at t = 0.5, normal +y.
    REQUIRE(hit_of(tor, s * Vec3(0.0f, 0.0f, 2.0f), Vec3(0.0f, 1.0f, 0.0f), h));
    CHECK(h.t == Approx(0.5f * s).epsilon(1e-5));
    CHECK(h.ng.y == Approx(1.0f).margin(1e-5));
    // A direction of any length: t is in units of it.
    REQUIRE(hit_of(tor, s * Vec3(0.0f, 3.0f, 2.0f), Vec3(0.0f, -4.0f, 0.0f), h));
    CHECK(h.t == Approx(2.5f / 4.0f * s).epsilon(1e-5));
    CHECK(h.ng.y == Approx(1.0f).margin(1e-5));
    // Through the hole along y, and beside the torus: no hit.
    CHECK_FALSE(hit_of(tor, s * Vec3(0.0f, -3.0f, 0.0f), Vec3(0.0f, 1.0f, 0.0f), h));
    CHECK_FALSE(hit_of(tor, s * Vec3(-4.0f, 0.51f, 0.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    // Just below the tangent line y = r the ray enters at x ~ -2 (the tube's top); tangent (a
    // double root at x = -2 and x = 2) it touches there with normal +y.
    REQUIRE(hit_of(tor, s * Vec3(-4.0f, 0.4999f, 0.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    CHECK(h.p.x == Approx(-2.0f * s).epsilon(2e-2));
    CHECK(h.ng.y == Approx(1.0f).margin(0.03));
    REQUIRE(hit_of(tor, s * Vec3(-4.0f, 0.5f, 0.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    CHECK(h.t == Approx(2.0f * s).epsilon(1e-3));
    CHECK(h.ng.y == Approx(1.0f).margin(1e-3));
    // The bound: tmax before the hit.
    CHECK_FALSE(
        tor.intersect(Ray{s * Vec3(-4.0f, 0.0f, 0.0f), Vec3(1.0f, 0.0f, 0.0f)}, 1.4f * s, h));
  }
}

TEST_CASE("a torus's nearest hit is where a march of its inside test first changes", "[unit]") {
  // Independent of the quartic: sample inside() at 4000 points along each ray; the first change
  // brackets the first crossing. The hit must lie in that step, and a ray the march sees cross
  // nothing must miss (a chord thinner than a step, 0.002, is too rare to meet in 400 rays).
  Pcg32 rng(11, 1);
  const Torus tor{1.0f, 0.3f};
  int checked = 0;
  for (int k = 0; k < 400; ++k) {
    // From anywhere in a cube of side 6 towards a point of the torus's box: most rays meet it.
    const Vec3 o =
        6.0f * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
    const Vec3 aim = Vec3(2.6f * (rng.next_float() - 0.5f), 0.6f * (rng.next_float() - 0.5f),
                          2.6f * (rng.next_float() - 0.5f));
    const Vec3 d = glm::normalize(aim - o);
    const double tmax = 8.0, step = tmax / 4000.0;
    const bool start = tor.inside(DVec3(o));
    double first = -1.0;
    for (int i = 1; i <= 4000; ++i)
      if (tor.inside(DVec3(o) + (i * step) * DVec3(d)) != start) {
        first = i * step;
        break;
      }
    Hit h;
    const bool hit = tor.intersect(Ray{o, d}, float(tmax), h);
    if (first < 0.0) {
      CHECK_FALSE(hit);
      continue;
    }
    ++checked;
    REQUIRE(hit);
    CHECK(double(h.t) <= first + 1e-6);
    CHECK(double(h.t) >= first - step - 1e-6);
    // On the surface, with the normal away from the core circle.
    const DVec3 p(h.p);
    const double rho = std::hypot(p.x, p.z);
    CHECK(std::hypot(rho - 1.0, p.y) == Approx(0.3).epsilon(1e-5));
    const DVec3 q(p.x / rho, 0.0, p.z / rho);
    CHECK(glm::dot(glm::normalize(p - q), DVec3(h.ng)) == Approx(1.0).epsilon(1e-5));
  }
  CHECK(checked > 150);
}

TEST_CASE("a ray spawned outward from a torus's outer equator never finds it again", "[unit]") {
  Pcg32 rng(5, 1);
  for (float s : {1e-5f, 1.0f, 1e5f}) {
    const Torus tor{3.0f * s, 1.0f * s};
    int misses = 0;
    for (int k = 0; k < 300; ++k) {
      const float phi = 2.0f * kPi * rng.next_float();
      const Vec3 radial(std::cos(phi), 0.0f, std::sin(phi));
      Hit h;
      // Hit the outer equator from outside along -radial, then leave on the outer side.
      REQUIRE(hit_of(tor, 6.0f * s * radial, -radial, h));
      Vec3 w = random_dir(rng);
      if (glm::dot(w, h.ng) < 0.0f) w = -w;
      // Leaving with a positive radial component keeps rho growing (rho along a line is convex).
      if (glm::dot(w, radial) <= 0.0f) continue;
      Hit again;
      const bool found = intersect_shape(Shape(tor), spawn_ray(h, w), kInfinity, again);
      CHECK_FALSE(found);
      misses += !found;
    }
    CHECK(misses > 100);
  }
}
