// Tests of common/math.hpp: the orthonormal frame (Duff et al. 2017) and the small numerical helpers.
#include <catch2/catch.hpp>

#include "common/math.hpp"
#include "common/rng.hpp"

using namespace ris;

static float frame_error(const Frame& f) {
  float e = 0;
  e = std::max(e, std::abs(glm::dot(f.s, f.n)));
  e = std::max(e, std::abs(glm::dot(f.t, f.n)));
  e = std::max(e, std::abs(glm::dot(f.s, f.t)));
  e = std::max(e, std::abs(glm::length(f.s) - 1));
  e = std::max(e, std::abs(glm::length(f.t) - 1));
  e = std::max(e, glm::length(glm::cross(f.s, f.t) - f.n));  // right-handed
  return e;
}

TEST_CASE("frame is orthonormal and right-handed near both poles", "[unit][stability]") {
  Pcg32 rng(7, 0);
  float worst = 0;
  for (int i = 0; i < 200000; ++i) {
    // Normals concentrated near (0, 0, +-1): tiny x, y drawn log-uniformly.
    float x = std::pow(10.0f, -8.0f * rng.next_float()) * (rng.next_float() < 0.5f ? -1 : 1);
    float y = std::pow(10.0f, -8.0f * rng.next_float()) * (rng.next_float() < 0.5f ? -1 : 1);
    float z = (i % 2 ? -1.0f : 1.0f) * std::sqrt(std::max(0.0f, 1 - x * x - y * y));
    Vec3 n = glm::normalize(Vec3(x, y, z));
    worst = std::max(worst, frame_error(Frame(n)));
  }
  CHECK(worst <= 1e-6f);
  for (Vec3 n : {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(0.0f, -0.0f, -1), Vec3(-0.0f, 0.0f, 1), Vec3(0, 0, -0.0f) + Vec3(0, 0, -1)}) {
    INFO("n = " << n.x << " " << n.y << " " << n.z);
    CHECK(frame_error(Frame(n)) <= 1e-6f);
  }
}

TEST_CASE("frame round-trips directions", "[unit]") {
  Pcg32 rng(3, 1);
  for (int i = 0; i < 1000; ++i) {
    Vec3 n = glm::normalize(Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f));
    Vec3 v = glm::normalize(Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f));
    Frame f(n);
    CHECK(glm::length(f.to_world(f.to_local(v)) - v) < 1e-6f);
    CHECK(f.to_local(n).z == Approx(1.0f).margin(1e-6));
  }
}

TEST_CASE("angle_between is accurate near 0 and pi", "[unit][stability]") {
  Vec3 a(1, 0, 0);
  Vec3 b = glm::normalize(Vec3(1, 1e-6f, 0));
  CHECK(angle_between(a, b) == Approx(1e-6).epsilon(1e-3));
  CHECK(angle_between(a, -b) == Approx(kPiD - 1e-6).epsilon(1e-6));
  CHECK(angle_between(a, Vec3(0, 1, 0)) == Approx(kPiD / 2).epsilon(1e-6));
}

TEST_CASE("difference_of_products does not cancel", "[unit]") {
  // 33962.035 * 41563.4 - 4393.48 * 321299.3: the naive product loses every digit in float.
  double exact = 33962.035 * 41563.4 - 4393.48 * 321299.3;
  float a = 33962.035f, b = 41563.4f, c = 4393.48f, d = 321299.3f;
  double exact_f = double(a) * double(b) - double(c) * double(d);
  CHECK(difference_of_products(a, b, c, d) == Approx(exact_f).epsilon(1e-6));
  (void)exact;
}
