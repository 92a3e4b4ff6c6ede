// Tests of CSG (common/shapes/csg.hpp, through the loader and the World, as every chapter sees it):
// the lens of two spheres, a box minus a sphere, a merge, inverse, and a plane cut by a box hit at
// their closed-form distances with the result's outward normals; rays go on through the solid from
// robustly offset origins; operands without an inside are refused at the operand.
#include <catch2/catch.hpp>

#include "common/scene/loader.hpp"
#include "common/world.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
struct Csg {
  explicit Csg(const std::string& object) : scene(load_scene_from_string(object, "csg.pov")), world(scene, 1) {}
  // The hits along the ray from o in direction d, each continued from a robustly offset origin.
  std::vector<SurfaceHit> hits(Vec3 o, Vec3 d) const {
    std::vector<SurfaceHit> out;
    Ray r{o, d};
    SurfaceHit h;
    while (out.size() < 8 && world.intersect(r, &h)) {
      out.push_back(h);
      r = spawn_ray(h.hit, d);
    }
    return out;
  }
  Scene scene;
  World world;
};
using test::check_scene_error;
}  // namespace

TEST_CASE("the lens of two spheres is hit at its closed-form surfaces", "[unit]") {
  // Spheres of radius 1 at x = -0.5 and 0.5: the lens spans x in [-0.5, 0.5] on the axis; a ray at
  // height h meets it at x = +-(0.5 - sqrt(1 - h^2)) (B's near side, then A's far side).
  Csg lens("intersection { sphere { <-0.5, 0, 0>, 1 } sphere { <0.5, 0, 0>, 1 } }");
  for (float h : {0.0f, 0.3f, 0.6f}) {
    const auto hits = lens.hits(Vec3(-5.0f, h, 0.0f), Vec3(1.0f, 0.0f, 0.0f));
    const float x = 0.5f - std::sqrt(1.0f - h * h);
    INFO("height " << h);
    REQUIRE(hits.size() == 2);
    CHECK(hits[0].hit.p.x == Approx(x).margin(1e-5));
    CHECK(hits[1].hit.p.x == Approx(-x).margin(1e-5));
    CHECK(hits[0].hit.ng.x < 0.0f);  // outward: against the ray where it enters
    CHECK(hits[1].hit.ng.x > 0.0f);
  }
  // Beside the lens (|y| > sqrt(0.75)) both spheres are hit but the lens is not.
  CHECK(lens.hits(Vec3(-5.0f, 0.9f, 0.0f), Vec3(1.0f, 0.0f, 0.0f)).empty());
}

TEST_CASE("a difference keeps the first operand outside the others with reversed inner normals", "[unit]") {
  Csg bite("difference { box { -1, 1 } sphere { <0, 0, 1>, 0.5 } }");
  // Down the axis: the box's top is inside the sphere; the sphere's bottom, inside the box, is the
  // surface at z = 0.5, its normal turned up (out of the solid); then the box's bottom.
  auto hits = bite.hits(Vec3(0.0f, 0.0f, 5.0f), Vec3(0.0f, 0.0f, -1.0f));
  REQUIRE(hits.size() == 2);
  CHECK(hits[0].hit.p.z == Approx(0.5f).margin(1e-5));
  CHECK(hits[0].hit.ng.z == Approx(1.0f).margin(1e-5));
  CHECK(hits[1].hit.p.z == Approx(-1.0f).margin(1e-5));
  CHECK(hits[1].hit.ng.z == Approx(-1.0f).margin(1e-5));
  // Beside the bite the box's top is there.
  hits = bite.hits(Vec3(0.8f, 0.0f, 5.0f), Vec3(0.0f, 0.0f, -1.0f));
  REQUIRE(hits.size() == 2);
  CHECK(hits[0].hit.p.z == Approx(1.0f).margin(1e-5));
  // inverse: the same solid as intersection { box, sphere inverse }.
  Csg inverse("intersection { box { -1, 1 } sphere { <0, 0, 1>, 0.5 inverse } }");
  const auto same = inverse.hits(Vec3(0.0f, 0.0f, 5.0f), Vec3(0.0f, 0.0f, -1.0f));
  REQUIRE(same.size() == 2);
  CHECK(same[0].hit.p.z == Approx(0.5f).margin(1e-5));
  CHECK(same[0].hit.ng.z == Approx(1.0f).margin(1e-5));
}

TEST_CASE("a merge has no inner surfaces and a plane is cut by a box", "[unit]") {
  Csg merged("merge { sphere { <-0.5, 0, 0>, 1 } sphere { <0.5, 0, 0>, 1 } }");
  const auto hits = merged.hits(Vec3(-5.0f, 0.0f, 0.0f), Vec3(1.0f, 0.0f, 0.0f));
  REQUIRE(hits.size() == 2);
  CHECK(hits[0].hit.p.x == Approx(-1.5f).margin(1e-5));
  CHECK(hits[1].hit.p.x == Approx(1.5f).margin(1e-5));
  // A union keeps them: four surfaces.
  Csg joined("union { sphere { <-0.5, 0, 0>, 1 } sphere { <0.5, 0, 0>, 1 } }");
  CHECK(joined.hits(Vec3(-5.0f, 0.0f, 0.0f), Vec3(1.0f, 0.0f, 0.0f)).size() == 4);
  // The half-box below y = 0.25 (a plane's inside is behind its normal), moved by a transform.
  Csg half("intersection { box { -1, 1 } plane { y, 0.25 } translate <10, 0, 0> }");
  const auto down = half.hits(Vec3(10.0f, 5.0f, 0.3f), Vec3(0.0f, -1.0f, 0.0f));
  REQUIRE(down.size() == 2);
  CHECK(down[0].hit.p.y == Approx(0.25f).margin(1e-5));
  CHECK(down[1].hit.p.y == Approx(-1.0f).margin(1e-5));
  CHECK(half.hits(Vec3(12.0f, 5.0f, 0.3f), Vec3(0.0f, -1.0f, 0.0f)).empty());  // beside the box
}

TEST_CASE("an operand without an inside is refused where it is written", "[unit]") {
  check_scene_error("difference {\n  box { -1, 1 }\n  triangle { 0, x, y }\n}", "has no inside", 3, 3);
  check_scene_error("intersection { disc { 0, y, 1 } sphere { 0, 1 } }", "has no inside", 1, 16);
  check_scene_error("difference { plane { y, 0 } sphere { 0, 1 } }", "cut by a bounded operand", 1, 14);
  check_scene_error("intersection { sphere { 0, 1 } sphere { x, 1 } translate clock * x }", "moving intersection", 1, 1);
}

TEST_CASE("clipped_by keeps the surface inside the clipping solid and leaves it open", "[unit]") {
  // A unit sphere clipped by the half-space below y = 0.5, moved with the object: a ray down the
  // axis passes the cut cap and meets only the inside of the bottom.
  Csg cut("sphere { 0, 1 clipped_by { plane { y, 0.5 } } translate <0, 0, 3> }");
  const auto hits = cut.hits(Vec3(0.0f, 5.0f, 3.0f), Vec3(0.0f, -1.0f, 0.0f));
  REQUIRE(hits.size() == 1);
  CHECK(hits[0].hit.p.y == Approx(-1.0f).margin(1e-5));
  CHECK(cut.hits(Vec3(0.0f, 5.0f, 0.0f), Vec3(0.0f, -1.0f, 0.0f)).empty());  // the clip moved too
  Csg uncut("sphere { 0, 1 translate <0, 0, 3> }");
  CHECK(uncut.hits(Vec3(0.0f, 5.0f, 3.0f), Vec3(0.0f, -1.0f, 0.0f)).size() == 2);
}
