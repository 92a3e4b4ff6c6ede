// Tests of common/shapes/quartic: POV-Ray's term order, the ray's quartic against closed forms (a
// sphere written as a quadric, hits and normals from 1e-5 to 1e5 units), and the coefficients of
// POV-Ray's own torus example against the analytic torus primitive (hits, normals, inside).
#include <catch2/catch.hpp>
#include <cmath>

#include "common/rng.hpp"
#include "common/shapes/quartic.hpp"
#include "common/shapes/sphere.hpp"
#include "common/shapes/torus.hpp"

using namespace ris;

namespace {

Quartic quartic(const QuarticCoefficients& c) {
  return Quartic{std::make_shared<QuarticCoefficients>(c)};
}

Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// POV-Ray's objects/quartic/torus.pov: the torus of major radius sqrt(40), minor sqrt(12), as the
// 35 coefficients written in that scene (POV-Ray's order).
const QuarticCoefficients kPovTorus = {1.0,    0.0, 0.0, 0.0, 2.0, 0.0,    0.0, 2.0,  0.0,
                                       -104.0, 0.0, 0.0, 0.0, 0.0, 0.0,    0.0, 0.0,  0.0,
                                       0.0,    0.0, 1.0, 0.0, 0.0, 2.0,    0.0, 56.0, 0.0,
                                       0.0,    0.0, 0.0, 1.0, 0.0, -104.0, 0.0, 784.0};

}  // namespace

TEST_CASE("quartic terms come in POV-Ray's order", "[unit]") {
  // Indices as POV-Ray's Poly normal names them (x^3 z is a[2], x^2 y z a[5], x y z^2 a[13], ...).
  const auto& t = quartic_terms();
  auto is = [&](int n, int i, int j, int k) { return t[n].i == i && t[n].j == j && t[n].k == k; };
  CHECK(is(0, 4, 0, 0));
  CHECK(is(1, 3, 1, 0));
  CHECK(is(2, 3, 0, 1));
  CHECK(is(3, 3, 0, 0));
  CHECK(is(5, 2, 1, 1));
  CHECK(is(7, 2, 0, 2));
  CHECK(is(9, 2, 0, 0));
  CHECK(is(13, 1, 1, 2));
  CHECK(is(19, 1, 0, 0));
  CHECK(is(20, 0, 4, 0));
  CHECK(is(25, 0, 2, 0));
  CHECK(is(26, 0, 1, 3));
  CHECK(is(32, 0, 0, 2));
  CHECK(is(34, 0, 0, 0));
}

TEST_CASE("a quadric sphere is hit at the closed-form distances and normals from 1e-5 to 1e5",
          "[unit]") {
  for (double R : {1e-5, 1.0, 1e5}) {
    INFO("radius " << R);
    // x^2 + y^2 + z^2 - R^2, and 2x^2 + 2y^2 + 2z^2 - 2R^2 (the same surface).
    for (double w : {1.0, 2.0}) {
      const Quartic q = quartic(quadric_coefficients(DVec3(w), DVec3(0.0), DVec3(0.0), -w * R * R));
      const Vec3 axes[3] = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
      for (const Vec3& a : axes)
        for (float sgn : {1.0f, -1.0f}) {
          const Vec3 o = float(3.0 * R) * sgn * a;
          Hit h;
          REQUIRE(q.intersect(Ray{o, -sgn * a}, kInfinity, h));
          CHECK(h.t == Approx(2.0 * R).epsilon(1e-6));
          CHECK(glm::dot(h.ng, sgn * a) == Approx(1.0).epsilon(1e-6));
          CHECK(glm::length(h.p - float(R) * sgn * a) <= 1e-6 * R);
          // From the centre outward: the far side, the normal still outward.
          Hit in;
          REQUIRE(q.intersect(Ray{Vec3(0.0f), sgn * a}, kInfinity, in));
          CHECK(in.t == Approx(R).epsilon(1e-6));
          CHECK(glm::dot(in.ng, sgn * a) == Approx(1.0).epsilon(1e-6));
          // A ray that passes at 1.01 R misses.
          Hit miss;
          const Vec3 side = a.x != 0.0f ? Vec3(0, 1, 0) : Vec3(1, 0, 0);
          CHECK_FALSE(q.intersect(Ray{o + float(1.01 * R) * side, -sgn * a}, kInfinity, miss));
        }
      CHECK(q.inside(DVec3(0.99 * R, 0.0, 0.0)));
      CHECK_FALSE(q.inside(DVec3(0.0, 0.0, 1.01 * R)));
    }
  }
}

TEST_CASE("a general quadric agrees with the sphere primitive on random rays", "[unit]") {
  // (x - 1)^2 + (y + 2)^2 + (z - 0.5)^2 - 4, expanded: x^2 + y^2 + z^2 - 2x + 4y - z + 1.25.
  const Quartic q =
      quartic(quadric_coefficients(DVec3(1.0), DVec3(0.0), DVec3(-2.0, 4.0, -1.0), 1.25));
  const Sphere s{Vec3(1.0f, -2.0f, 0.5f), 2.0f};
  Pcg32 rng(7, 1);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 o = Vec3(1.0f, -2.0f, 0.5f) + 5.0f * random_dir(rng);
    const Vec3 d = glm::normalize(Vec3(1.0f, -2.0f, 0.5f) + 2.5f * random_dir(rng) - o);
    Hit hq, hs;
    const bool a = q.intersect(Ray{o, d}, kInfinity, hq), b = s.intersect(Ray{o, d}, kInfinity, hs);
    REQUIRE(a == b);
    if (!a) continue;
    ++hits;
    CHECK(hq.t == Approx(hs.t).epsilon(1e-5));
    CHECK(glm::dot(hq.ng, hs.ng) == Approx(1.0).epsilon(1e-5));
  }
  CHECK(hits > 100);
}

TEST_CASE("POV-Ray's torus as a quartic agrees with the torus primitive", "[unit]") {
  const Quartic q = quartic(kPovTorus);
  const Torus t{float(std::sqrt(40.0)), float(std::sqrt(12.0))};
  Pcg32 rng(11, 1);
  int hits = 0;
  for (int i = 0; i < 500; ++i) {
    const Vec3 o = 20.0f * random_dir(rng);
    const Vec3 d = glm::normalize(10.0f * random_dir(rng) * rng.next_float() - o);
    Hit hq, ht;
    const bool a = q.intersect(Ray{o, d}, kInfinity, hq), b = t.intersect(Ray{o, d}, kInfinity, ht);
    REQUIRE(a == b);
    if (!a) continue;
    ++hits;
    CHECK(hq.t == Approx(ht.t).epsilon(1e-5));
    CHECK(glm::dot(hq.ng, ht.ng) == Approx(1.0).epsilon(1e-4));
  }
  CHECK(hits > 100);
  for (int i = 0; i < 1000; ++i) {
    const DVec3 p(10.0 * DVec3(random_dir(rng)) * double(rng.next_float()));
    CHECK(q.inside(p) == t.inside(p));
  }
}

TEST_CASE("a quadric's ten coefficients multiply POV-Ray's terms", "[unit]") {
  // A x^2 + B y^2 + C z^2 + D xy + E xz + F yz + G x + H y + I z + J at (x, y, z) = (2, 3, 5), with
  // coefficients that are distinct powers of 10: each product lands in its own decade.
  const Quartic q = quartic(quadric_coefficients(DVec3(1.0, 10.0, 100.0), DVec3(1e3, 1e4, 1e5),
                                                 DVec3(1e6, 1e7, 1e8), 1e9));
  const double x = 2.0, y = 3.0, z = 5.0;
  const double want = 1.0 * x * x + 10.0 * y * y + 100.0 * z * z + 1e3 * x * y + 1e4 * x * z +
                      1e5 * y * z + 1e6 * x + 1e7 * y + 1e8 * z + 1e9;
  CHECK(q.value(DVec3(x, y, z)) == want);
}
