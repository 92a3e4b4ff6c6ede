// Tests of common/shapes/lathe and its parser: a linear lathe that is a closed cylinder or a cone
// against the cone primitive on random rays (the same hits, t within the rounding bound of both,
// the same normals) from 1e-5 to 1e5 units, and on horizontal and nearly horizontal rays; each
// spline's segments against its textbook definition (de Casteljau, Catmull-Rom) through a ray
// aimed at a revolved point of the curve; the inside test of a closed and of an open curve and the
// outward normal of both; spawned rays; a lathe in CSG; bad lathes refused at FILE:LINE:COL.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "common/shapes/cone.hpp"
#include "common/shapes/lathe.hpp"
#include "common/shapes/primitive.hpp"
#include "common/world.hpp"
#include "tests/support/scene_error.hpp"
#include "tests/support/spline_textbook.hpp"

using namespace ris;
using DVec2 = glm::dvec2;

namespace {

Lathe lathe_of(SplineKind kind, std::vector<DVec2> points, double scale = 1.0) {
  for (DVec2& p : points) p *= scale;
  Lathe l;
  l.curve = std::make_shared<LatheCurve>(lathe_curve(kind, points));
  return l;
}

Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// The tolerance of two t's of the same surface: the rounding of each, relative to how far the
// origin and the hit are from the coordinates' origin, over |d|.
float t_tolerance(const Ray& r, float t) {
  return gamma_bound(16) * (t + glm::length(r.origin) / glm::length(r.dir) + 4.0f);
}

// The closed cylinder r = 1, 0 <= y <= 1 and the cone of base radius 1 at y = 0, apex at y = 1,
// each profile running from the axis out and back (counter-clockwise in (radius, height)).
const std::vector<DVec2> kCylinder = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
const std::vector<DVec2> kCone = {{0, 0}, {1, 0}, {0, 1}};

}  // namespace

TEST_CASE("a linear lathe is the closed cylinder or cone: the same hits and normals from 1e-5 to 1e5", "[unit]") {
  struct Case {
    const std::vector<DVec2>* profile;
    float cap_radius;
  };
  for (const Case& c : {Case{&kCylinder, 1.0f}, Case{&kCone, 0.0f}})
    for (bool reversed : {false, true})
      for (double scale : {1e-5, 1.0, 1e5}) {
        std::vector<DVec2> profile = *c.profile;
        if (reversed) std::reverse(profile.begin(), profile.end());  // clockwise: the normals still outward
        const Lathe lathe = lathe_of(SplineKind::Linear, profile, scale);
        const float s = float(scale);
        const Cone cone{Vec3(0.0f), Vec3(0.0f, s, 0.0f), s, c.cap_radius * s, false};
        Pcg32 rng(7, 11);
        int hits = 0;
        for (int i = 0; i < 2000; ++i) {
          const Vec3 target = s * Vec3(2.4f * rng.next_float() - 1.2f, 1.4f * rng.next_float() - 0.2f,
                                       2.4f * rng.next_float() - 1.2f);
          const Vec3 o = s * (Vec3(0.0f, 0.5f, 0.0f) + 3.0f * random_dir(rng));
          const Ray r{o, (target - o) * (0.5f + rng.next_float())};
          Hit hl, hc;
          const bool fl = lathe.intersect(r, kInfinity, hl), fc = cone.intersect(r, kInfinity, hc);
          // Through a rim (where a rounding decides) either may miss.
          const Hit& h = fl ? hl : hc;
          const float rho = std::hypot(h.p.x, h.p.z) / s, y = h.p.y / s;
          const bool on_rim = (fl || fc) && std::abs(rho - (1.0f - (1.0f - c.cap_radius) * y)) < 1e-4f &&
                              (y < 1e-4f || y > 1.0f - 1e-4f);
          if (on_rim) continue;
          INFO("scale " << scale << " reversed " << reversed << " cap " << c.cap_radius << " ray " << i);
          REQUIRE(fl == fc);
          if (!fl) continue;
          ++hits;
          CHECK(std::abs(hl.t - hc.t) <= t_tolerance(r, hc.t));
          CHECK(glm::dot(hl.ng, hc.ng) > 0.9999f);
          CHECK(glm::all(glm::lessThanEqual(glm::abs(hl.p - hc.p), 4.0f * (hl.p_error + hc.p_error) +
                                                                      gamma_bound(8) * s)));
        }
        CHECK(hits > 500);
      }
}

TEST_CASE("a lathe meets horizontal and nearly horizontal rays where the cylinder does", "[unit]") {
  const Lathe lathe = lathe_of(SplineKind::Linear, kCylinder);
  // d_y = 0, 1e-9 and 9e-7 (below the nearly horizontal bound) and 1e-5 (above it), from outside
  // and inside; the hit's height is the ray's there (9e-7 over t = 0.87 is 13 float steps at y = 0.5).
  for (float dy : {0.0f, 1e-9f, 9e-7f, 1e-5f})
    for (float y : {0.25f, 0.5f, 0.9f}) {
      INFO("d_y " << dy << " y " << y);
      Hit h;
      REQUIRE(lathe.intersect(Ray{Vec3(-3.0f, y, 0.5f), Vec3(1.0f, dy, 0.0f)}, kInfinity, h));
      const float entry = 3.0f - std::sqrt(0.75f);
      CHECK(h.t == Approx(entry).epsilon(1e-6));
      CHECK(h.p.x == Approx(-std::sqrt(0.75f)).epsilon(1e-6));
      CHECK(h.ng.x == Approx(-std::sqrt(0.75f)).epsilon(1e-5));
      CHECK(std::hypot(h.p.x, h.p.z) == Approx(1.0f).epsilon(1e-6));
      CHECK(std::abs(h.p.y - (y + h.t * dy)) <= 2e-7f);
      REQUIRE(lathe.intersect(Ray{Vec3(0.0f, y, 0.5f), Vec3(1.0f, dy, 0.0f)}, kInfinity, h));
      CHECK(h.t == Approx(std::sqrt(0.75f)).epsilon(1e-6));
      CHECK(h.ng.x == Approx(std::sqrt(0.75f)).epsilon(1e-5));  // outward, seen from inside
      CHECK(std::abs(h.p.y - (y + h.t * dy)) <= 2e-7f);
      CHECK_FALSE(lathe.intersect(Ray{Vec3(-3.0f, y, 1.01f), Vec3(1.0f, dy, 0.0f)}, kInfinity, h));
    }
}

TEST_CASE("each spline's segments follow its textbook basis and the ray finds their revolved points", "[unit]") {
  // An open profile (a vase: from the axis at the bottom out and up, ending inside the rim) for
  // every kind; a ray aimed along -(outward normal) at the revolved point of the curve at w, at
  // an angle about y, hits it there with that normal.
  const std::vector<DVec2> profile = {{0, 0}, {1, 0.1}, {1.4, 0.8}, {0.9, 1.6}, {1.2, 2.3}, {1.1, 2.6}};
  const std::vector<DVec2> bezier = {{0, 0}, {0.8, -0.1}, {1.5, 0.4}, {1.3, 1.0}, {1.3, 1.0}, {1.1, 1.6},
                                     {0.6, 2.0}, {1.0, 2.6}};
  struct Case {
    SplineKind kind;
    const std::vector<DVec2>& points;
    int segments;
  };
  for (const Case& c : {Case{SplineKind::Linear, profile, 5}, Case{SplineKind::Quadratic, profile, 4},
                        Case{SplineKind::Cubic, profile, 3}, Case{SplineKind::Bezier, bezier, 2}}) {
    const Lathe lathe = lathe_of(c.kind, c.points);
    INFO("spline kind " << int(c.kind));
    REQUIRE(int(lathe.curve->segments.size()) == c.segments);
    Pcg32 rng(int(c.kind) + 1, 9);
    for (int k = 0; k < c.segments; ++k) {
      const CurveSegment& s = lathe.curve->segments[k];
      for (double w : {0.13, 0.5, 0.77}) {
        const DVec2 want = test::textbook_spline_point(c.kind, c.points, k, w);
        CHECK(glm::length(s.at(w) - want) < 1e-12);
        // The profile and the line from its end to the axis run counter-clockwise in (radius,
        // height): (f'_y, -f'_x) is outward.
        CHECK(s.outward == 1.0);
        const DVec2 t = s.tangent(w);
        const DVec2 n = glm::normalize(DVec2(t.y, -t.x));
        const float phi = 2.0f * kPi * rng.next_float();
        const Vec3 u(std::cos(phi), 0.0f, std::sin(phi));
        const Vec3 aim = float(want.x) * u + Vec3(0.0f, float(want.y), 0.0f);
        const Vec3 normal = float(n.x) * u + Vec3(0.0f, float(n.y), 0.0f);
        const Vec3 from = aim + normal * 1e-3f;
        Hit h;
        REQUIRE(lathe.intersect(Ray{from, aim - from}, kInfinity, h));
        CHECK(h.t == Approx(1.0f).margin(1e-3));
        CHECK(glm::length(h.p - aim) < 1e-5f);
        CHECK(glm::dot(h.ng, normal) > 0.999f);
      }
    }
  }
}

TEST_CASE("a lathe's inside is the crossing count of its curve whether closed or open", "[unit]") {
  // A closed ring: the square [1, 2] x [0, 1] in (radius, height), revolved (a square torus).
  const Lathe ring = lathe_of(SplineKind::Linear, {{1, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 0}});
  CHECK(ring.inside(DVec3(1.5, 0.5, 0.0)));
  CHECK(ring.inside(DVec3(0.0, 0.5, -1.9)));
  CHECK(ring.inside(DVec3(1.0, 0.25, 1.0)));
  CHECK_FALSE(ring.inside(DVec3(0.5, 0.5, 0.0)));  // the hole
  CHECK_FALSE(ring.inside(DVec3(2.5, 0.5, 0.0)));
  CHECK_FALSE(ring.inside(DVec3(1.5, 1.5, 0.0)));
  Hit h;
  // From the hole outward: the inner wall, normal toward the axis.
  REQUIRE(ring.intersect(Ray{Vec3(0.0f, 0.5f, 0.0f), Vec3(1.0f, 0.0f, 0.0f)}, kInfinity, h));
  CHECK(h.t == Approx(1.0f));
  CHECK(h.ng.x == Approx(-1.0f));
  // Down onto the top of the ring.
  REQUIRE(ring.intersect(Ray{Vec3(0.0f, 3.0f, 1.5f), Vec3(0.0f, -1.0f, 0.0f)}, kInfinity, h));
  CHECK(h.t == Approx(2.0f));
  CHECK(h.ng.y == Approx(1.0f));
  // An open cup: the bottom from the axis out, the wall up, no top. Inside where the ray outward
  // crosses the wall once (the curve closed, in effect, by the line from its end to the axis).
  const Lathe cup = lathe_of(SplineKind::Linear, {{0, 0}, {1, 0}, {1, 2}});
  CHECK(cup.inside(DVec3(0.5, 1.0, 0.0)));
  CHECK(cup.inside(DVec3(0.0, 1.9, 0.5)));
  CHECK_FALSE(cup.inside(DVec3(0.5, 2.1, 0.0)));
  CHECK_FALSE(cup.inside(DVec3(1.2, 1.0, 0.0)));
  CHECK_FALSE(cup.inside(DVec3(0.5, -0.1, 0.0)));
  // The wall's normal is outward of that solid (+radius), also seen from inside.
  REQUIRE(cup.intersect(Ray{Vec3(0.0f, 1.0f, 0.0f), Vec3(0.0f, 0.0f, 1.0f)}, kInfinity, h));
  CHECK(h.t == Approx(1.0f));
  CHECK(h.ng.z == Approx(1.0f));
  REQUIRE(cup.intersect(Ray{Vec3(0.3f, -1.0f, 0.0f), Vec3(0.0f, 1.0f, 0.0f)}, kInfinity, h));
  CHECK(h.t == Approx(1.0f));
  CHECK(h.ng.y == Approx(-1.0f));
  // Into the cup from above: no top, the bottom's upper face at y = 0.
  REQUIRE(cup.intersect(Ray{Vec3(0.3f, 3.0f, 0.0f), Vec3(0.0f, -1.0f, 0.0f)}, kInfinity, h));
  CHECK(h.t == Approx(3.0f));
  // Down the axis itself (r = 0: the polynomial is -d_y^2 f_x(w)^2, a double root where the
  // bottom meets the axis).
  REQUIRE(cup.intersect(Ray{Vec3(0.0f, 3.0f, 0.0f), Vec3(0.0f, -2.0f, 0.0f)}, kInfinity, h));
  CHECK(h.t == Approx(1.5f));
  CHECK(h.ng.y == Approx(-1.0f));
}

TEST_CASE("a ray spawned outward from a lathe never finds it again", "[unit]") {
  for (double scale : {1e-5, 1.0, 1e5}) {
    const Lathe lathe = lathe_of(SplineKind::Cubic, {{0, -0.2}, {0, 0}, {1, 0.2}, {1.4, 1.0}, {0.7, 1.8}, {0, 2}, {0, 2.2}},
                                 scale);
    Pcg32 rng(5, 1);
    int checked = 0;
    for (int i = 0; i < 500; ++i) {
      const Vec3 o = float(scale) * (Vec3(0.0f, 1.0f, 0.0f) + 6.0f * random_dir(rng));
      const Vec3 target = float(scale) * Vec3(rng.next_float() - 0.5f, 2.0f * rng.next_float(), rng.next_float() - 0.5f);
      Hit h;
      if (!lathe.intersect(Ray{o, target - o}, kInfinity, h)) continue;
      ++checked;
      const Vec3 w = glm::normalize(h.ng + 0.3f * random_dir(rng));
      if (glm::dot(w, h.ng) <= 0.1f) continue;
      Hit again;
      INFO("scale " << scale << " ray " << i);
      CHECK_FALSE(intersect_shape(Shape(lathe), spawn_ray(h, w), 1e-3f * float(scale), again));
    }
    CHECK(checked > 100);
  }
}

TEST_CASE("a lathe in the scene is a CSG operand and bad lathes are refused at their place", "[unit]") {
  // The closed cylinder minus a sphere at its top rim's centre, moved: the loader's CSG.
  const Scene scene = load_scene_from_string(
      "difference { lathe { linear_spline 4, <0, 0>, <1, 0>, <1, 1>, <0, 1> } sphere { <0, 1, 0>, 0.5 } "
      "translate <10, 0, 0> }",
      "lathe.pov");
  REQUIRE(scene.lathes.size() == 1);
  const World world(scene, 1);
  SurfaceHit h;
  // Down at (10.2, _, 0.1): inside the bite, the sphere's lower surface.
  REQUIRE(world.intersect(Ray{Vec3(10.2f, 5, 0.1f), Vec3(0, -1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(1.0 - std::sqrt(0.25 - 0.05)).margin(1e-5));
  CHECK(h.hit.ng.y > 0.0f);
  // Beside the bite: the lathe's top.
  REQUIRE(world.intersect(Ray{Vec3(10.8f, 5, 0.1f), Vec3(0, -1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(1.0f).margin(1e-5));
  CHECK(h.hit.ng.y == Approx(1.0f));
  // A lathe as the clip of an intersection: a box cut to the cylinder.
  const Scene cut = load_scene_from_string(
      "intersection { box { <-2, 0.5, -2>, <2, 2, 2> } lathe { 4, <0, 0>, <1, 0>, <1, 1>, <0, 1> } }", "cut.pov");
  const World cut_world(cut, 1);
  REQUIRE(cut_world.intersect(Ray{Vec3(0.2f, -5, 0.1f), Vec3(0, 1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(0.5f).margin(1e-5));
  CHECK_FALSE(cut_world.intersect(Ray{Vec3(1.2f, -5, 0.1f), Vec3(0, 1, 0)}, &h));
  // A surface of many hits along one ray: the ring r in [1, 2], 0 <= y <= 1 clipped to x >= 1.5.
  // Along +x at y = 0.5 it is met at x = -2, -1 and 1 (all clipped away) before x = 2.
  const Scene clipped = load_scene_from_string(
      "lathe { 5, <1, 0>, <2, 0>, <2, 1>, <1, 1>, <1, 0> clipped_by { plane { -x, -1.5 } } }", "clipped.pov");
  const World clipped_world(clipped, 1);
  REQUIRE(clipped_world.intersect(Ray{Vec3(-5.0f, 0.5f, 0.0f), Vec3(1, 0, 0)}, &h));
  CHECK(h.hit.p.x == Approx(2.0f).margin(1e-5));
  CHECK(h.hit.t == Approx(7.0f));
  // Bad lathes, at the keyword or the value.
  test::check_scene_error("lathe { linear_spline 1, <1, 0> }", "at least two points", 1, 1);
  test::check_scene_error("lathe { bezier_spline 3, <1, 0>, <1, 1>, <1, 2> }", "four points per segment", 1, 1);
  test::check_scene_error("\n  lathe { 3, <0, 0>, <1, 0> }", "3 points announced, 2 given", 2, 29);
  test::check_scene_error("lathe { 3, <0, 0>, <-1, 0.5>, <0, 1> }", "negative radius", 1, 20);
  test::check_scene_error("lathe { 3, <0, 0>, <1, 0, 2>, <0, 1> }", "2-vector", 1, 20);
  test::check_scene_error("lathe { 3, <0, 0>, <1, 0>, <0, 1> pigment { rgb 1 } finish { emission 1 } }",
                          "emitting lathe", 1, 1);
}
