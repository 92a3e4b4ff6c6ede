// Tests of common/shapes/triangle4.hpp: the 4-wide watertight test gives bit-identical answers
// (lane, t, b0, b1, b2) to the scalar test of common/shapes/triangle.hpp run on the four lanes in
// order, on random groups made of the hard cases: rays through edges and vertices, degenerate
// triangles, rays in the triangle's plane, grazing rays, origins on the triangle, axis-parallel
// rays, ties between lanes, NaN padding, scales from 1e-5 to 1e5.
#include <catch2/catch.hpp>
#include <cstring>
#include <vector>

#include "common/rng.hpp"
#include "common/bvh/bvh_wide.hpp"
#include "common/shapes/triangle4.hpp"
#include "common/shapes/triangle8.hpp"

using namespace ris;

namespace {

Vec3 random_in(Pcg32& rng, float lo, float hi) {
  return Vec3(lo) + Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * (hi - lo);
}

bool same_bits(const TriangleHit& a, const TriangleHit& b) {
  return std::memcmp(&a, &b, sizeof(a)) == 0;
}

// One case: a ray and the triangle it was made for (the other lanes come from other cases).
struct Case {
  Triangle tri;
  Ray ray;
};

// The hard cases, at scale s around centre c. kinds: 0 random, 1 through an edge, 2 through a
// vertex, 3 degenerate triangle (a line or a point), 4 ray in the triangle's plane, 5 grazing,
// 6 origin on the triangle (a spawned ray), 7 axis-parallel ray through an edge, 8 the reverse
// of an earlier hit's direction from beyond.
Case make_case(Pcg32& rng, int kind, float s, Vec3 c) {
  Triangle t{c + s * random_in(rng, -1, 1), c + s * random_in(rng, -1, 1),
             c + s * random_in(rng, -1, 1)};
  const Vec3 verts[3] = {t.p0, t.p1, t.p2};
  const int i = int(rng.next_bounded(3)), j = (i + 1) % 3;
  const float u = rng.next_float();
  const Vec3 on_edge = verts[i] + u * (verts[j] - verts[i]);
  const Vec3 inside = (t.p0 + t.p1 + t.p2) / 3.0f;
  Vec3 target = inside, origin = c + 3.0f * s * random_in(rng, -1, 1);
  switch (kind) {
    case 1:
      target = on_edge;
      break;
    case 2:
      target = verts[i];
      break;
    case 3:
      if (rng.next_float() < 0.5f)
        t.p2 = t.p0 + rng.next_float() * (t.p1 - t.p0);  // collinear
      else
        t.p1 = t.p2 = t.p0;  // a point
      target = rng.next_float() < 0.5f ? t.p0 : on_edge;
      break;
    case 4:
      origin = verts[j] + 2.0f * (on_edge - verts[j]);  // beyond the edge, in the plane
      target = inside;
      break;
    case 5: {
      const Vec3 n = glm::cross(t.p1 - t.p0, t.p2 - t.p0);
      const float ln = glm::length(n);
      const Vec3 along = on_edge - inside;
      origin = inside - 4.0f * along + (ln > 0.0f ? 1e-4f * s * (n / ln) : Vec3(0.0f));
      target = on_edge;
      break;
    }
    case 6: {
      origin = (1.0f - u) * inside + u * on_edge;  // on the triangle, up to float rounding
      const Ray probe{origin, random_in(rng, -1, 1)};
      return {t, probe};
    }
    case 7: {
      const int axis = int(rng.next_bounded(3));
      Vec3 d(0.0f);
      d[axis] = rng.next_float() < 0.5f ? 1.0f : -1.0f;
      return {t, Ray{on_edge - 2.0f * s * d, d}};
    }
    default:
      break;
  }
  Vec3 dir = target - origin;
  if (!(glm::length(dir) > 0.0f)) dir = Vec3(0.0f, 0.0f, 1.0f);
  if (kind == 8) origin = target + dir, dir = -dir;  // from beyond, back through the target
  return {t, Ray{origin, rng.next_float() < 0.5f ? dir : glm::normalize(dir)}};
}

}  // namespace

TEST_CASE("4-wide watertight test is bit-identical to the scalar test", "[unit]") {
  Pcg32 rng(4, 13);
  const float scales[] = {1e-5f, 1e-3f, 1.0f, 1e3f, 1e5f};
  long compared = 0, hits = 0, edge_hits = 0, tiny_t_hits = 0, any_hits = 0, ties = 0;
  for (int iter = 0; iter < 200000; ++iter) {
    const float s = scales[rng.next_bounded(5)];
    const Vec3 c = rng.next_float() < 0.5f ? Vec3(0.0f) : s * random_in(rng, -10, 10);
    // The ray's own case, and three more triangles near it (other kinds, a copy, or padding).
    const Case main = make_case(rng, int(rng.next_bounded(9)), s, c);
    Triangle4 g;
    const int main_lane = int(rng.next_bounded(4));
    for (int lane = 0; lane < 4; ++lane) {
      Triangle t =
          lane == main_lane ? main.tri : make_case(rng, int(rng.next_bounded(9)), s, c).tri;
      const float r = rng.next_float();
      if (lane != main_lane && r < 0.15f) t = main.tri;  // a tie with the main lane
      if (lane != main_lane && r > 0.9f) t = Triangle4::padding();
      g.set(lane, t);
    }
    float tmax = kInfinity;
    TriangleHit probe;
    if (rng.next_float() < 0.3f &&
        intersect_triangle(WatertightRay(main.ray), main.tri, kInfinity, probe))
      tmax = rng.next_float() < 0.5f
                 ? probe.t
                 : probe.t * (0.5f + rng.next_float());  // cut at or near the hit

    const WatertightRay wr(main.ray);
    const WatertightRay4 wr4(wr);
    TriangleHit h_scalar{}, h_sse{};
    // All four lanes, or some (a leaf that owns part of a group).
    const int lanes = rng.next_float() < 0.5f ? 0xf : int(rng.next_bounded(16));
    const int lane_scalar = intersect_triangle4_scalar<false>(wr, g, lanes, tmax, h_scalar);
    const int lane_sse = intersect_triangle4<false>(wr4, g, lanes, tmax, h_sse);
    INFO("iter " << iter << " scale " << s << " tmax " << tmax);
    REQUIRE(lane_sse == lane_scalar);
    if (lane_scalar >= 0) {
      REQUIRE(same_bits(h_sse, h_scalar));
      ++hits;
      if (h_scalar.b0 == 0.0f || h_scalar.b1 == 0.0f || h_scalar.b2 == 0.0f) ++edge_hits;
      if (h_scalar.t < 1e-3f * s) ++tiny_t_hits;
      for (int lane = lane_scalar + 1; lane < 4; ++lane) {  // a later lane at the same t: a tie
        TriangleHit h;
        if ((lanes >> lane & 1) && intersect_triangle(wr, g.get(lane), tmax, h) &&
            h.t == h_scalar.t)
          ++ties;
      }
    }
    const int any_scalar = intersect_triangle4_scalar<true>(wr, g, lanes, tmax, h_scalar);
    const int any_sse = intersect_triangle4<true>(wr4, g, lanes, tmax, h_sse);
    REQUIRE((any_sse >= 0) == (any_scalar >= 0));
    if (any_sse >= 0) {
      TriangleHit h;  // the lane it names is one asked for, and does hit
      REQUIRE((lanes >> any_sse & 1) == 1);
      REQUIRE(intersect_triangle(wr, g.get(any_sse), tmax, h));
      ++any_hits;
    }
    ++compared;
  }
  INFO("hits " << hits << " on an edge " << edge_hits << " at tiny t " << tiny_t_hits << " ties "
               << ties);
  // The hard branches were reached: exact zeros (hits with a zero barycentric come from the double
  // re-evaluation or an exact zero), hits near the origin (the delta_t bound), and ties.
  CHECK(hits > compared / 10);
  CHECK(edge_hits > 100);
  CHECK(tiny_t_hits > 100);
  CHECK(ties > 1000);
  CHECK(any_hits >= hits);
}

TEST_CASE("4-wide watertight test: padding never hits", "[unit]") {
  Pcg32 rng(5, 2);
  Triangle4 g;
  for (int lane = 0; lane < 4; ++lane) g.set(lane, Triangle4::padding());
  for (int iter = 0; iter < 10000; ++iter) {
    Vec3 dir = random_in(rng, -1, 1);
    if (iter % 4 == 0) dir = Vec3(0.0f, 0.0f, iter % 8 == 0 ? 1.0f : -1.0f);  // axis-parallel
    const Ray ray{random_in(rng, -2, 2), dir};
    const WatertightRay wr(ray);
    TriangleHit h;
    CHECK(intersect_triangle4<false>(WatertightRay4(wr), g, 0xf, kInfinity, h) == -1);
    CHECK(intersect_triangle4<true>(WatertightRay4(wr), g, 0xf, kInfinity, h) == -1);
    CHECK(intersect_triangle4_scalar<false>(wr, g, 0xf, kInfinity, h) == -1);
  }
}

namespace {

// The 8-wide test, from a function compiled for AVX (the test is inlined into its caller).
template <bool kAnyHit>
RIS_TARGET_AVX int intersect_triangle8_avx(const WatertightRay& ray, const Triangle4* g, int lanes, float tmax,
                                           TriangleHit& hit) {
  const WatertightRay8 ray8(ray);
  return intersect_triangle8<kAnyHit>(ray8, g, lanes, tmax, hit);
}

}  // namespace

TEST_CASE("8-wide watertight test on two groups is bit-identical to the scalar test", "[unit]") {
  if (!cpu_has_avx()) {
    WARN("no AVX on this processor: the 8-wide test is never used, not tested");
    return;
  }
  Pcg32 rng(8, 21);
  const float scales[] = {1e-5f, 1e-3f, 1.0f, 1e3f, 1e5f};
  long compared = 0, hits = 0, second_group = 0, ties_across = 0, any_hits = 0;
  for (int iter = 0; iter < 100000; ++iter) {
    const float s = scales[rng.next_bounded(5)];
    const Vec3 c = rng.next_float() < 0.5f ? Vec3(0.0f) : s * random_in(rng, -10, 10);
    const Case main = make_case(rng, int(rng.next_bounded(9)), s, c);
    alignas(16) Triangle4 g[2];
    const int main_lane = int(rng.next_bounded(8));
    for (int lane = 0; lane < 8; ++lane) {
      Triangle t =
          lane == main_lane ? main.tri : make_case(rng, int(rng.next_bounded(9)), s, c).tri;
      const float r = rng.next_float();
      if (lane != main_lane && r < 0.15f) t = main.tri;  // a tie, in the same group or the other
      if (lane != main_lane && r > 0.9f) t = Triangle4::padding();
      g[lane / 4].set(lane % 4, t);
    }
    float tmax = kInfinity;
    TriangleHit probe;
    if (rng.next_float() < 0.3f &&
        intersect_triangle(WatertightRay(main.ray), main.tri, kInfinity, probe))
      tmax = rng.next_float() < 0.5f ? probe.t : probe.t * (0.5f + rng.next_float());

    const WatertightRay wr(main.ray);
    // All eight lanes, or a leaf's part: from some lane of the first group to some of the second.
    const int lo = int(rng.next_bounded(4)), hi = 5 + int(rng.next_bounded(4));
    const int lanes = rng.next_float() < 0.5f ? 0xff : (0xff >> (8 - hi)) & (0xff << lo);
    TriangleHit h_scalar{}, h_avx{};
    const int lane_scalar = intersect_triangle8_scalar<false>(wr, g, lanes, tmax, h_scalar);
    const int lane_avx = intersect_triangle8_avx<false>(wr, g, lanes, tmax, h_avx);
    INFO("iter " << iter << " scale " << s << " tmax " << tmax << " lanes " << lanes);
    REQUIRE(lane_avx == lane_scalar);
    if (lane_scalar >= 0) {
      REQUIRE(same_bits(h_avx, h_scalar));
      ++hits;
      if (lane_scalar >= 4) ++second_group;
      for (int lane = 4; lane < 8 && lane_scalar < 4; ++lane) {  // a second-group lane at the same t
        TriangleHit h;
        if ((lanes >> lane & 1) && intersect_triangle(wr, g[1].get(lane - 4), tmax, h) &&
            h.t == h_scalar.t)
          ++ties_across;
      }
    }
    const int any_scalar = intersect_triangle8_scalar<true>(wr, g, lanes, tmax, h_scalar);
    const int any_avx = intersect_triangle8_avx<true>(wr, g, lanes, tmax, h_avx);
    REQUIRE((any_avx >= 0) == (any_scalar >= 0));
    if (any_avx >= 0) {
      TriangleHit h;  // the lane it names is one asked for, and does hit
      REQUIRE((lanes >> any_avx & 1) == 1);
      REQUIRE(intersect_triangle(wr, g[any_avx / 4].get(any_avx % 4), tmax, h));
      ++any_hits;
    }
    ++compared;
  }
  INFO("hits " << hits << " in the second group " << second_group << " ties across groups "
               << ties_across);
  // Both groups won, and ties between the groups (the first must keep them) were met.
  CHECK(hits > compared / 10);
  CHECK(second_group > hits / 5);
  CHECK(ties_across > 500);
  CHECK(any_hits >= hits);
}
