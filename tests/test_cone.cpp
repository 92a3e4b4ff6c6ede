// Tests of common/shapes/cone: POV-Ray's cylinder and cone against closed forms (hit distances and
// normals of axis-aligned rays, docs/analytic-oracles.md's plain geometry) from 1e-5 to 1e5 units,
// open and closed ends, and robust offsets: a ray spawned outward from a closed cone or cylinder
// (a convex solid) never finds it again, one spawned inward finds the far side once.
#include <catch2/catch.hpp>

#include "common/rng.hpp"
#include "common/shapes/cone.hpp"
#include "common/shapes/primitive.hpp"

#include <cmath>

using namespace ris;

namespace {

Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

bool hit_of(const Cone& c, Vec3 o, Vec3 d, Hit& h) { return c.intersect(Ray{o, d}, kInfinity, h); }

}  // namespace

TEST_CASE("a cylinder is hit at the closed-form distances and normals from 1e-5 to 1e5", "[unit]") {
  for (float s : {1e-5f, 1.0f, 1e5f}) {
    const Vec3 at = s * Vec3(3.0f, -2.0f, 0.5f);  // the base, off the origin
    Cone cyl{at, at + Vec3(0.0f, 0.0f, 4.0f * s), 1.0f * s, 1.0f * s, false};
    INFO("scale " << s);
    Hit h;
    // From outside, across the axis at mid height: the side at distance 2 s, normal -x.
    REQUIRE(hit_of(cyl, at + s * Vec3(-3.0f, 0.0f, 2.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    CHECK(h.t == Approx(2.0f * s).epsilon(1e-5));
    CHECK(h.ng.x == Approx(-1.0f).margin(1e-5));
    CHECK(h.p.x == Approx(at.x - s).epsilon(1e-5));
    // From the axis, at an angle of 45 degrees about it: the side at distance s.
    REQUIRE(hit_of(cyl, at + s * Vec3(0.0f, 0.0f, 1.0f), glm::normalize(Vec3(1.0f, 1.0f, 0.0f)), h));
    CHECK(h.t == Approx(s).epsilon(1e-5));
    CHECK(h.ng.x == Approx(std::sqrt(0.5f)).margin(1e-5));
    // Along the axis from below: the base disc at distance s, normal -z; from inside, the cap.
    REQUIRE(hit_of(cyl, at + s * Vec3(0.2f, 0.1f, -1.0f), Vec3(0.0f, 0.0f, 1.0f), h));
    CHECK(h.t == Approx(s).epsilon(1e-5));
    CHECK(h.ng.z == Approx(-1.0f).margin(1e-6));
    REQUIRE(hit_of(cyl, at + s * Vec3(0.2f, 0.1f, 1.0f), Vec3(0.0f, 0.0f, 1.0f), h));
    CHECK(h.t == Approx(3.0f * s).epsilon(1e-5));
    CHECK(h.ng.z == Approx(1.0f).margin(1e-6));
    // Open: the same axial ray passes through; a ray beside the cylinder misses.
    Cone open = cyl;
    open.open = true;
    CHECK_FALSE(hit_of(open, at + s * Vec3(0.2f, 0.1f, -1.0f), Vec3(0.0f, 0.0f, 1.0f), h));
    CHECK_FALSE(hit_of(cyl, at + s * Vec3(-3.0f, 1.01f, 2.0f), Vec3(1.0f, 0.0f, 0.0f), h));
    // Above the cap: the infinite cylinder would be hit, this one is not.
    CHECK_FALSE(hit_of(cyl, at + s * Vec3(-3.0f, 0.0f, 4.5f), Vec3(1.0f, 0.0f, 0.0f), h));
  }
}

TEST_CASE("a cone is hit where its radius shrinks linearly with the slanted normal", "[unit]") {
  // Base radius R = 2 at z = 0, apex (radius 0) at height H = 4: at height z the radius is
  // R (1 - z / H); the outward normal on the -x side is (-H, 0, R) / sqrt(H^2 + R^2).
  for (float s : {1e-5f, 1.0f, 1e5f}) {
    const float R = 2.0f * s, H = 4.0f * s;
    Cone cone{Vec3(0.0f), Vec3(0.0f, 0.0f, H), R, 0.0f, false};
    INFO("scale " << s);
    Hit h;
    for (float z : {0.5f * s, 1.0f * s, 3.0f * s}) {
      REQUIRE(hit_of(cone, Vec3(-5.0f * s, 0.0f, z), Vec3(1.0f, 0.0f, 0.0f), h));
      CHECK(h.t == Approx(5.0f * s - R * (1.0f - z / H)).epsilon(1e-5));
      const float n = std::sqrt(H * H + R * R);
      CHECK(h.ng.x == Approx(-H / n).margin(1e-5));
      CHECK(h.ng.z == Approx(R / n).margin(1e-5));
    }
    // Truncated (a frustum with cap radius R/2 at H) and open: an axial ray from below passes.
    Cone frustum{Vec3(0.0f), Vec3(0.0f, 0.0f, H), R, 0.5f * R, true};
    CHECK_FALSE(hit_of(frustum, Vec3(0.0f, 0.0f, -s), Vec3(0.0f, 0.0f, 1.0f), h));
    // Above the apex's height the double cone's upper nappe is no part of it.
    CHECK_FALSE(hit_of(cone, Vec3(-5.0f * s, 0.0f, 4.5f * s), Vec3(1.0f, 0.0f, 0.0f), h));
  }
}

TEST_CASE("rays spawned off a closed cone or cylinder never find it again outward", "[stability]") {
  Pcg32 rng(41, 7);
  int self_hits = 0, inward_misses = 0, tested = 0;
  for (int inst = 0; inst < 400; ++inst) {
    const float dist = std::pow(10.0f, -5.0f + 10.0f * rng.next_float());
    const float size = dist * std::pow(10.0f, -2.0f + 4.0f * rng.next_float());
    const Vec3 base = dist * random_dir(rng);
    const Vec3 cap = base + size * random_dir(rng);
    const float r0 = size * (0.1f + rng.next_float()), r1 = (inst % 2) ? r0 : size * rng.next_float();
    const Shape shape = Cone{base, cap, r0, r1, false};
    const Vec3 mid = 0.5f * (base + cap);
    const Vec3 from = mid + 5.0f * size * random_dir(rng);
    const Vec3 target = mid + 0.5f * std::min(r0, std::max(r1, 0.2f * r0)) * random_dir(rng);
    Hit hit;
    if (!intersect_shape(shape, Ray{from, target - from}, kInfinity, hit)) continue;
    for (int k = 0; k < 20; ++k) {
      const Vec3 w = random_dir(rng);
      Hit again;
      const bool hits = intersect_shape(shape, spawn_ray(hit, w), kInfinity, again);
      ++tested;
      if (glm::dot(w, hit.ng) > 0.0f) {
        if (hits) ++self_hits;
      } else if (!hits) {
        ++inward_misses;
      } else {
        Hit third;  // through the solid: out on the far side, and no more
        if (intersect_shape(shape, spawn_ray(again, w), kInfinity, third)) ++self_hits;
      }
    }
  }
  CHECK(tested > 4000);
  CHECK(self_hits == 0);
  CHECK(inward_misses == 0);
}

TEST_CASE("a cone's bounds contain its surface", "[unit]") {
  Pcg32 rng(43, 9);
  for (int inst = 0; inst < 200; ++inst) {
    const Vec3 base = 10.0f * random_dir(rng), cap = base + 3.0f * random_dir(rng);
    const Cone c{base, cap, 2.0f * rng.next_float() + 0.01f, 2.0f * rng.next_float(), false};
    const Aabb b = c.bounds();
    for (int k = 0; k < 50; ++k) {
      Hit h;
      const Vec3 from = 0.5f * (base + cap) + 20.0f * random_dir(rng);
      if (!c.intersect(Ray{from, 0.5f * (base + cap) - from + random_dir(rng)}, kInfinity, h)) continue;
      for (int i = 0; i < 3; ++i) {
        CHECK(h.p[i] >= b.lo[i]);
        CHECK(h.p[i] <= b.hi[i]);
      }
    }
  }
}
