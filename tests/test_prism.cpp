// Tests of common/shapes/prism and its parser: a linear prism that is a box and a conic prism that
// is a pyramid against the box and the triangles on random rays (the same hits, t within the
// rounding bound of both) from 1e-5 to 1e5 units; closed-form hits and normals; each spline's
// basis against its textbook definition (de Casteljau, Catmull-Rom) through a ray aimed at a point
// of the curve; POV-Ray's closing rules (sub-prisms, a loop inside a loop is a hole with its
// normals turned into the hole); the inside test; a prism in CSG; bad prisms refused at FILE:LINE:COL.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "common/shapes/box.hpp"
#include "common/shapes/primitive.hpp"
#include "common/shapes/prism.hpp"
#include "common/shapes/triangle.hpp"
#include "common/world.hpp"
#include "tests/support/scene_error.hpp"
#include "tests/support/spline_textbook.hpp"

using namespace ris;
using DVec2 = glm::dvec2;

namespace {

Prism prism_of(SplineKind kind, const std::vector<DVec2>& points, double h1, double h2, bool conic = false) {
  Prism p;
  p.curve = std::make_shared<PrismCurve>(prism_curve(kind, points));
  p.height1 = h1, p.height2 = h2, p.conic = conic;
  return p;
}

std::vector<DVec2> scaled(std::vector<DVec2> points, double s) {
  for (DVec2& p : points) p *= s;
  return points;
}

Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// The nearest hit of a triangle list (the independent oracle of the pyramid).
bool nearest_triangle(const std::vector<Triangle>& tris, const Ray& ray, Hit& best) {
  bool found = false;
  for (const Triangle& t : tris) {
    Hit h;
    if (intersect_shape(Shape(t), ray, found ? best.t : kInfinity, h)) best = h, found = true;
  }
  return found;
}

// The tolerance of two t's of the same surface: the rounding of each, relative to how far the
// origin and the hit are from the coordinates' origin, over |d|.
float t_tolerance(const Ray& r, float t) {
  return gamma_bound(16) * (t + glm::length(r.origin) / glm::length(r.dir) + 4.0f);
}

const std::vector<DVec2> kUnitSquare = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};

}  // namespace

TEST_CASE("a linear prism over a square is the box: the same hits and normals from 1e-5 to 1e5", "[unit]") {
  for (double scale : {1e-5, 1.0, 1e5}) {
    const Prism prism = prism_of(SplineKind::Linear, scaled(kUnitSquare, scale), 0.0, scale);
    const Box box{Vec3(0.0f), Vec3(float(scale))};
    Pcg32 rng(7, 11);
    int hits = 0, agreed = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vec3 target = float(scale) * Vec3(1.4f * rng.next_float() - 0.2f, 1.4f * rng.next_float() - 0.2f,
                                              1.4f * rng.next_float() - 0.2f);
      const Vec3 o = float(scale) * (Vec3(0.5f) + 3.0f * random_dir(rng));
      const Ray r{o, (target - o) * (0.5f + rng.next_float())};
      Hit hp, hb;
      const bool fp = prism.intersect(r, kInfinity, hp), fb = box.intersect(r, kInfinity, hb);
      // A ray through an edge may be a hit for one and a miss for the other by a rounding.
      const Vec3 q = (hb.p - box.lo) / float(scale);
      const bool near_edge = fb && (std::min({q.x, q.y, q.z, 1.0f - q.x, 1.0f - q.y, 1.0f - q.z}) < 1e-4f &&
                                    ((q.x < 1e-4f || q.x > 1 - 1e-4f) + (q.y < 1e-4f || q.y > 1 - 1e-4f) +
                                     (q.z < 1e-4f || q.z > 1 - 1e-4f)) >= 2);
      if (near_edge) continue;
      INFO("scale " << scale << " ray " << i);
      REQUIRE(fp == fb);
      if (!fp) continue;
      ++hits;
      CHECK(std::abs(hp.t - hb.t) <= t_tolerance(r, hb.t));
      CHECK(glm::dot(hp.ng, hb.ng) > 0.9999f);
      CHECK(glm::all(glm::lessThanEqual(glm::abs(hp.p - hb.p), 4.0f * (hp.p_error + hb.p_error) +
                                                                  gamma_bound(8) * float(scale))));
      agreed += glm::dot(hp.ng, hb.ng) > 0.9999f;
    }
    CHECK(hits > 500);
    CHECK(agreed == hits);
  }
}

TEST_CASE("a conic prism over a square is the pyramid of its apex and base", "[unit]") {
  for (double scale : {1e-5, 1.0, 1e5}) {
    const std::vector<DVec2> square = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
    // conic_sweep from 0 to scale: the apex at the origin, at height y the square scaled by y.
    const Prism prism = prism_of(SplineKind::Linear, square, 0.0, scale, true);
    const float s = float(scale);
    const Vec3 apex(0.0f), c[4] = {{-s, s, -s}, {s, s, -s}, {s, s, s}, {-s, s, s}};
    std::vector<Triangle> tris;
    for (int k = 0; k < 4; ++k) tris.push_back({apex, c[k], c[(k + 1) % 4]});
    tris.push_back({c[0], c[1], c[2]});
    tris.push_back({c[0], c[2], c[3]});
    Pcg32 rng(3, 5);
    int hits = 0;
    for (int i = 0; i < 2000; ++i) {
      const Vec3 target = s * Vec3(2.2f * rng.next_float() - 1.1f, 1.2f * rng.next_float() - 0.1f,
                                   2.2f * rng.next_float() - 1.1f);
      const Vec3 o = s * (Vec3(0.0f, 0.5f, 0.0f) + 4.0f * random_dir(rng));
      const Ray r{o, target - o};
      Hit hp, ht;
      const bool fp = prism.intersect(r, kInfinity, hp), ft = nearest_triangle(tris, r, ht);
      if (fp != ft) {  // only through an edge, where a rounding decides
        const Hit& h = fp ? hp : ht;
        const Vec3 q = h.p / s;
        const bool on_rim = std::abs(q.y - 1.0f) < 1e-4f || std::abs(std::abs(q.x) - q.y) < 1e-4f ||
                            std::abs(std::abs(q.z) - q.y) < 1e-4f;
        INFO("scale " << scale << " ray " << i << " p " << q.x << " " << q.y << " " << q.z);
        CHECK(on_rim);
        continue;
      }
      if (!fp) continue;
      ++hits;
      INFO("scale " << scale << " ray " << i);
      CHECK(std::abs(hp.t - ht.t) <= t_tolerance(r, ht.t));
      // The triangles wind either way; the prism's normal is outward: away from the pyramid's axis
      // point at the hit's height (or up on the base).
      CHECK(std::abs(glm::dot(hp.ng, ht.ng)) > 0.9999f);
      const Vec3 axis(0.0f, hp.ng.y > 0.999f ? 0.0f : hp.p.y, 0.0f);
      INFO("p " << hp.p.x / s << " " << hp.p.y / s << " " << hp.p.z / s << " ng " << hp.ng.x << " " << hp.ng.y << " " << hp.ng.z);
      CHECK(glm::dot(hp.ng, hp.p - axis) > 0.0f);
    }
    CHECK(hits > 500);
  }
}

TEST_CASE("a prism is hit at closed-form points with outward normals and holes too", "[unit]") {
  // The square [-1, 1]^2 with the hole [-0.5, 0.5]^2 (a second loop, inside the first), y in [0, 2].
  const std::vector<DVec2> outer_ccw = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
  const std::vector<DVec2> hole_ccw = {{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}};
  for (bool reversed : {false, true}) {
    std::vector<DVec2> points = outer_ccw;
    std::vector<DVec2> hole = hole_ccw;
    if (reversed) std::reverse(points.begin(), points.end());  // the outer loop clockwise
    points.insert(points.end(), hole.begin(), hole.end());
    const Prism p = prism_of(SplineKind::Linear, points, 0.0, 2.0);
    REQUIRE(p.curve->segments.size() == 8);
    INFO("outer loop reversed: " << reversed);
    Hit h;
    // From the left, at the middle height: the outer wall x = -1, normal -x.
    REQUIRE(p.intersect(Ray{Vec3(-5, 1, 0.75f), Vec3(1, 0, 0)}, kInfinity, h));
    CHECK(h.t == Approx(4.0f));
    CHECK(h.ng.x == Approx(-1.0f));
    // From inside the hole: its wall x = 0.5, the normal into the hole (-x).
    REQUIRE(p.intersect(Ray{Vec3(0, 1, 0), Vec3(1, 0, 0)}, kInfinity, h));
    CHECK(h.t == Approx(0.5f));
    CHECK(h.ng.x == Approx(-1.0f));
    // Down onto the cap over the ring, and through the hole to nothing.
    REQUIRE(p.intersect(Ray{Vec3(0.75f, 5, 0.75f), Vec3(0, -2, 0)}, kInfinity, h));
    CHECK(h.t == Approx(1.5f));
    CHECK(h.ng.y == Approx(1.0f));
    CHECK(h.p.y == 2.0f);
    CHECK_FALSE(p.intersect(Ray{Vec3(0.1f, 5, 0.2f), Vec3(0, -1, 0)}, kInfinity, h));
    // From below onto the base.
    REQUIRE(p.intersect(Ray{Vec3(-0.75f, -1, 0), Vec3(0, 1, 0)}, kInfinity, h));
    CHECK(h.t == Approx(1.0f));
    CHECK(h.ng.y == Approx(-1.0f));
    // Inside: the ring between the loops, between the heights.
    CHECK(p.inside(DVec3(0.75, 1, 0)));
    CHECK(p.inside(DVec3(-0.9, 0, 0.9)));
    CHECK_FALSE(p.inside(DVec3(0.0, 1, 0.0)));
    CHECK_FALSE(p.inside(DVec3(0.75, 2.5, 0.0)));
    CHECK_FALSE(p.inside(DVec3(1.5, 1, 0.0)));
  }
  // open: no caps, the walls remain.
  Prism open = prism_of(SplineKind::Linear, kUnitSquare, 0.0, 1.0);
  open.open = true;
  Hit h;
  REQUIRE(open.intersect(Ray{Vec3(0.5f, 3, 0.5f), Vec3(0, -1, 0)}, kInfinity, h) == false);
  REQUIRE(open.intersect(Ray{Vec3(0.5f, 0.5f, 0.5f), Vec3(1, 0, 0)}, kInfinity, h));
  CHECK(h.t == Approx(0.5f));
  CHECK(h.ng.x == Approx(1.0f));  // outward, seen from inside
}

TEST_CASE("each spline's segments follow its textbook basis and the ray finds their points", "[unit]") {
  // Control points of one closed loop for every kind; a ray aimed along -(outward normal) at the
  // point of the curve at w hits it there.
  const std::vector<DVec2> bezier = {{0, 0}, {1, -0.5}, {2, 0.5}, {3, 0}, {3, 0}, {3.5, 1}, {2, 2.5}, {1.5, 2},
                                     {1.5, 2}, {1, 1.5}, {-0.5, 1}, {0, 0}};
  const std::vector<DVec2> ring = {{0, 0}, {2, 0.2}, {3, 1.5}, {1.5, 3}, {-0.5, 2}, {-0.7, 0.8}, {0, 0}};
  const std::vector<DVec2> cubic = [&] {  // Catmull-Rom: p0 control, p1 .. p1 closed, one more control
    std::vector<DVec2> p = {ring[5]};
    p.insert(p.end(), ring.begin(), ring.end());
    p.push_back(ring[1]);
    return p;
  }();
  const std::vector<DVec2> quadratic = [&] {  // p0 control, p1 .. p1 closed
    std::vector<DVec2> p = {ring[5]};
    p.insert(p.end(), ring.begin(), ring.end());
    return p;
  }();
  struct Case {
    SplineKind kind;
    std::vector<DVec2> points;
    int segments;
  };
  for (const Case& c : {Case{SplineKind::Bezier, bezier, 3}, Case{SplineKind::Cubic, cubic, 6},
                        Case{SplineKind::Quadratic, quadratic, 6}, Case{SplineKind::Linear, ring, 6}}) {
    const Prism p = prism_of(c.kind, c.points, -1.0, 1.0);
    INFO("spline kind " << int(c.kind));
    REQUIRE(int(p.curve->segments.size()) == c.segments);
    Pcg32 rng(int(c.kind) + 1, 9);
    for (int k = 0; k < c.segments; ++k) {
      const CurveSegment& s = p.curve->segments[k];
      for (double w : {0.13, 0.5, 0.77}) {
        const DVec2 want = test::textbook_spline_point(c.kind, c.points, k, w);
        CHECK(glm::length(s.at(w) - want) < 1e-12);
        const DVec2 t = s.tangent(w);
        const DVec2 n = s.outward * glm::normalize(DVec2(t.y, -t.x));
        const float y = 2.0f * rng.next_float() - 1.0f;
        const Vec3 aim(float(want.x), y, float(want.y));
        const Vec3 from = aim + Vec3(float(n.x), 0.0f, float(n.y)) * 1e-3f;
        Hit h;
        REQUIRE(p.intersect(Ray{from, aim - from}, kInfinity, h));
        CHECK(h.t == Approx(1.0f).margin(1e-3));
        CHECK(glm::dot(h.ng, Vec3(float(n.x), 0.0f, float(n.y))) > 0.999f);
      }
    }
  }
}

TEST_CASE("POV-Ray's closing rules: sub-prisms and a linear prism closed for it while open splines are refused", "[unit]") {
  // Two linear sub-prisms: a loop closes where its first point comes again.
  const std::vector<DVec2> two = {{0, 0}, {1, 0}, {0, 1}, {0, 0}, {2, 2}, {3, 2}, {2, 3}, {2, 2}};
  CHECK(prism_curve(SplineKind::Linear, two).segments.size() == 6);
  // A linear prism left open is closed with its first point.
  const PrismCurve closed = prism_curve(SplineKind::Linear, {{0, 0}, {1, 0}, {0, 1}});
  CHECK(closed.closing_point_added);
  CHECK(closed.segments.size() == 3);
  // A quadratic or cubic loop that does not come back to its second point, a Bezier run that does
  // not end where it began, too few points: POV-Ray's errors.
  CHECK_THROWS_WITH(prism_curve(SplineKind::Quadratic, {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}}),
                    Catch::Contains("do not close"));
  CHECK_THROWS_WITH(prism_curve(SplineKind::Cubic, {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0.5}, {1, 0}}),
                    Catch::Contains("too few points"));
  CHECK_THROWS_WITH(prism_curve(SplineKind::Bezier, {{0, 0}, {1, 0}, {1, 1}, {0, 1}}), Catch::Contains("do not close"));
  CHECK_THROWS_WITH(prism_curve(SplineKind::Bezier, {{0, 0}, {1, 0}, {1, 1}}), Catch::Contains("four points"));
  CHECK_THROWS_WITH(prism_curve(SplineKind::Cubic, {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}}),
                    Catch::Contains("at least six"));
  // Two quadratic sub-prisms (each a leading control point, then its first point again at its
  // end) and two Bezier runs: the second loop starts where the first closed.
  const std::vector<DVec2> ring = {{-0.7, 0.8}, {0, 0}, {2, 0.2}, {3, 1.5}, {1.5, 3}, {-0.5, 2}, {-0.7, 0.8}, {0, 0}};
  std::vector<DVec2> two_quadratic = ring;
  for (const DVec2& q : ring) two_quadratic.push_back(q + DVec2(10.0, 0.0));
  const PrismCurve quadratic = prism_curve(SplineKind::Quadratic, two_quadratic);
  CHECK(quadratic.segments.size() == 12);
  CHECK(quadratic.inside({1.0, 1.2}));
  CHECK(quadratic.inside({11.0, 1.2}));
  CHECK_FALSE(quadratic.inside({6.0, 1.2}));
  const std::vector<DVec2> two_bezier = {{0, 0}, {1, 0}, {1, 0}, {1, 0}, {1, 0}, {1, 1}, {1, 1}, {0, 0},
                                         {5, 0}, {6, 0}, {6, 0}, {6, 0}, {6, 0}, {6, 1}, {6, 1}, {5, 0}};
  const PrismCurve bez = prism_curve(SplineKind::Bezier, two_bezier);
  CHECK(bez.segments.size() == 4);
  CHECK(bez.inside({0.9, 0.5}));
  CHECK(bez.inside({5.9, 0.5}));
  std::vector<DVec2> first_open = two_bezier;
  first_open[7] = {0, 0.5};  // the first run ends away from its start
  CHECK_THROWS_WITH(prism_curve(SplineKind::Bezier, first_open), Catch::Contains("do not close"));
}

TEST_CASE("a ray spawned outward from a prism's side never finds it again", "[unit]") {
  for (double scale : {1e-5, 1.0, 1e5}) {
    const Prism p = prism_of(SplineKind::Cubic,
                             scaled({{-0.7, 0.8}, {0, 0}, {2, 0.2}, {3, 1.5}, {1.5, 3}, {-0.5, 2}, {-0.7, 0.8}, {0, 0}, {2, 0.2}},
                                    scale),
                             -scale, scale);
    Pcg32 rng(5, 1);
    int checked = 0;
    for (int i = 0; i < 500; ++i) {
      const Vec3 o = float(scale) * (Vec3(1.0f, 0.0f, 1.2f) + 6.0f * random_dir(rng));
      const Vec3 target = float(scale) * Vec3(1.0f + rng.next_float() - 0.5f, 0.0f, 1.2f + rng.next_float() - 0.5f);
      Hit h;
      if (!p.intersect(Ray{o, target - o}, kInfinity, h) || std::abs(h.ng.y) > 0.5f) continue;
      ++checked;
      // Out along directions on the outer side: a convex-enough curve near this point is not met
      // again within the neighbourhood of the spawn point.
      const Vec3 w = glm::normalize(h.ng + 0.3f * Vec3(0.0f, 1.0f, 0.0f));
      Hit again;
      const bool found = intersect_shape(Shape(p), spawn_ray(h, w), 1e-3f * float(scale), again);
      INFO("scale " << scale << " ray " << i);
      CHECK_FALSE(found);
    }
    CHECK(checked > 100);
  }
}

TEST_CASE("a prism in the scene is a CSG operand and bad prisms are refused at their place", "[unit]") {
  // A unit-square prism minus a sphere at its top corner, turned and moved: the loader's CSG.
  const Scene scene = load_scene_from_string(
      "difference { prism { 0, 1, 4, <0, 0>, <1, 0>, <1, 1>, <0, 1> } sphere { <1, 1, 1>, 0.5 } "
      "translate <10, 0, 0> }",
      "prism.pov");
  REQUIRE(scene.prisms.size() == 1);
  const World world(scene, 1);
  SurfaceHit h;
  // Down at (10.9, _, 0.9): inside the bite; the sphere's lower surface at y = 1 - sqrt(0.25 - 0.02).
  REQUIRE(world.intersect(Ray{Vec3(10.9f, 5, 0.9f), Vec3(0, -1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(1.0 - std::sqrt(0.25 - 0.02)).margin(1e-5));
  CHECK(h.hit.ng.y > 0.0f);
  // Beside the bite: the prism's cap.
  REQUIRE(world.intersect(Ray{Vec3(10.2f, 5, 0.2f), Vec3(0, -1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(1.0f).margin(1e-5));
  CHECK(h.hit.ng.y == Approx(1.0f));
  // A conic prism in an intersection (its inside test): the pyramid cut at y = 0.5.
  const Scene cut = load_scene_from_string(
      "intersection { prism { conic_sweep linear_spline 0, 1, 5, <-1, -1>, <1, -1>, <1, 1>, <-1, 1>, <-1, -1> } "
      "box { <-2, 0.5, -2>, <2, 2, 2> } }",
      "conic.pov");
  const World cut_world(cut, 1);
  REQUIRE(cut_world.intersect(Ray{Vec3(0.2f, 5, 0.1f), Vec3(0, -1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(1.0f).margin(1e-5));
  REQUIRE(cut_world.intersect(Ray{Vec3(0.2f, -5, 0.1f), Vec3(0, 1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(0.5f).margin(1e-5));  // the box's face inside the pyramid
  // At x = 0.7 the box's face is outside the pyramid: the pyramid's side at y = 0.7 is the surface.
  REQUIRE(cut_world.intersect(Ray{Vec3(0.7f, -5, 0.0f), Vec3(0, 1, 0)}, &h));
  CHECK(h.hit.p.y == Approx(0.7f).margin(1e-5));
  CHECK(h.hit.ng.x > 0.0f);
  CHECK(h.hit.ng.y < 0.0f);
  // Bad prisms, at the keyword or the value.
  test::check_scene_error("prism { quadratic_spline 0, 1, 5, <0, 0>, <1, 0>, <1, 1>, <0, 1>, <0.5, 0.5> }",
                          "do not close", 1, 1);
  test::check_scene_error("\n  prism { 0, 1, 4, <0, 0>, <1, 0>, <1, 1> }", "4 points announced, 3 given", 2, 43);
  test::check_scene_error("prism { 1, 1, 4, <0, 0>, <1, 0>, <1, 1>, <0, 0> }", "zero height", 1, 1);
  test::check_scene_error("prism { 0, 1, 4, <0, 0>, <1, 0, 2>, <1, 1>, <0, 0> }", "2-vector", 1, 26);
  test::check_scene_error("prism { 0, 1, 4, <0, 0>, <1, 0>, <1, 1>, <0, 0> pigment { rgb 1 } finish { emission 1 } }",
                          "emitting prism", 1, 1);
}
