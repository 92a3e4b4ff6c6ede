// rays: checks shared by the tests of ray construction.
#pragma once

#include "common/ray.hpp"

#include <catch2/catch.hpp>

namespace ris::test {

// The two rays are the same bits: origin, direction, tmax and time (a reused origin must give
// exactly the ray the plain construction gives).
inline void check_same_ray(const Ray& a, const Ray& b) {
  auto same = [](const Vec3& u, const Vec3& v) { return u.x == v.x && u.y == v.y && u.z == v.z; };
  CHECK(same(a.origin, b.origin));
  CHECK(same(a.dir, b.dir));
  CHECK(a.tmax == b.tmax);
  CHECK(a.time == b.time);
}

}  // namespace ris::test
