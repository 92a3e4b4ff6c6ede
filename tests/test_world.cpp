// World (common/world.hpp): closest hits against brute force over the scene's shapes, shading
// normals, no_shadow, motion, and self-intersection of rays spawned in tiny and far enclosures;
// the boxes and polygons World compiles into triangles against the analytic shapes (hit or miss,
// t to rounding, ng, ShapeRef), through their edges, corners and diagonals, and off their
// surfaces at 1e-5, 1 and 1e5.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <glm/gtc/matrix_transform.hpp>
#include <string>

#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "common/world.hpp"
#include "tests/support/rays.hpp"

using namespace ris;

namespace {

Vec3 uniform_sphere(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float();
  float phi = 2.0f * kPi * rng.next_float();
  float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

// The closest hit of one scene shape, computed directly by the shape modules: static world-space
// shapes as they are, shapes under has_xform or a motion through intersect_transformed with the
// matrix of the ray's time, planes under a motion by taking the ray to object space (a different
// route from World's, which moves the plane: their t agree to rounding only).
bool shape_hit(const Scene& s, ShapeRef ref, const Ray& ray, Hit* hit) {
  auto placed = [&](const Shape& shape, const ShapeBase& b) {
    if (b.motion < 0 && !b.has_xform) return intersect_shape(shape, ray, ray.tmax, *hit);
    glm::dmat4 m(b.motion >= 0 ? s.motions[b.motion](ray.time) : b.placement().to_world);
    return intersect_transformed(shape, m, glm::inverse(m), ray, ray.tmax, *hit);
  };
  switch (ref.kind) {
    case ShapeRef::Kind::Sphere:
      return placed(s.spheres[ref.index].geom, s.spheres[ref.index]);
    case ShapeRef::Kind::Triangle:
      return placed(s.triangles[ref.index].geom, s.triangles[ref.index]);
    case ShapeRef::Kind::Box:
      return placed(s.boxes[ref.index].geom, s.boxes[ref.index]);
    case ShapeRef::Kind::Disc:
      return placed(s.discs[ref.index].geom, s.discs[ref.index]);
    case ShapeRef::Kind::Polygon:
      return placed(s.polygons[ref.index].geom, s.polygons[ref.index]);
    case ShapeRef::Kind::Cone:
      return placed(s.cones[ref.index].geom, s.cones[ref.index]);
    case ShapeRef::Kind::Torus:
      return placed(s.tori[ref.index].geom, s.tori[ref.index]);
    case ShapeRef::Kind::Quartic:
      return placed(s.quartics[ref.index].geom, s.quartics[ref.index]);
    case ShapeRef::Kind::Prism:
      return placed(s.prisms[ref.index].geom, s.prisms[ref.index]);
    case ShapeRef::Kind::Lathe:
      return placed(s.lathes[ref.index].geom, s.lathes[ref.index]);
    case ShapeRef::Kind::Plane:
      break;
  }
  const ScenePlane& p = s.planes[ref.index];
  if (p.motion < 0 && !p.has_xform) return p.geom.intersect(ray, ray.tmax, *hit);
  glm::dmat4 m(p.motion >= 0 ? s.motions[p.motion](ray.time) : p.placement().to_world),
      inv = glm::inverse(m);
  Ray local = ray;
  local.origin = Vec3(inv * glm::dvec4(glm::dvec3(ray.origin), 1.0));
  local.dir = Vec3(inv * glm::dvec4(glm::dvec3(ray.dir), 0.0));
  return p.geom.intersect(local, ray.tmax, *hit);
}

std::vector<ShapeRef> all_shapes(const Scene& s) {
  std::vector<ShapeRef> refs;
  auto add = [&](ShapeRef::Kind k, size_t n) {
    for (size_t i = 0; i < n; ++i) refs.push_back({k, static_cast<int>(i)});
  };
  add(ShapeRef::Kind::Sphere, s.spheres.size());
  add(ShapeRef::Kind::Triangle, s.triangles.size());
  add(ShapeRef::Kind::Box, s.boxes.size());
  add(ShapeRef::Kind::Disc, s.discs.size());
  add(ShapeRef::Kind::Polygon, s.polygons.size());
  add(ShapeRef::Kind::Cone, s.cones.size());
  add(ShapeRef::Kind::Plane, s.planes.size());
  return refs;
}

struct BruteHit {
  bool found = false;
  float t = kInfinity;
};

BruteHit brute_force(const Scene& s, const std::vector<ShapeRef>& refs, const Ray& ray,
                     bool shadow = false) {
  BruteHit best;
  for (ShapeRef r : refs) {
    if (shadow && shape_base(s, r).no_shadow) continue;
    Hit h;
    if (shape_hit(s, r, ray, &h) && h.t < best.t) best = {true, h.t};
  }
  return best;
}

bool close_t(float a, float b) { return std::abs(a - b) <= 1e-5f * std::max(1.0f, std::abs(b)); }

// Random rays: camera rays at random film positions and times, and rays spawned in random
// directions from where those hit (so closed rooms are probed from inside). World and brute force
// must agree on whether there is a hit, on its distance, and the shape World names must itself be
// hit at that distance (ties between coincident surfaces may go either way).
void check_against_brute_force(const Scene& scene, int rays, uint64_t seed) {
  World world(scene, 2);
  const std::vector<ShapeRef> refs = all_shapes(scene);
  Pcg32 rng(seed, 1);
  int hits = 0, mismatches = 0;
  for (int i = 0; i < rays; ++i) {
    const float time = rng.next_float();
    Ray ray = generate_ray(scene.camera, 64, 48, Vec2(64 * rng.next_float(), 48 * rng.next_float()),
                           Vec2(0.5f), time);
    for (int bounce = 0; bounce < 2; ++bounce) {
      SurfaceHit sh;
      const bool w = world.intersect(ray, &sh);
      const BruteHit b = brute_force(scene, refs, ray);
      // Shadow rays: occluded() against a brute-force search over the shadow-casting shapes, on
      // the segment to a point short of the closest hit and on the unbounded ray.
      Ray segment = ray;
      segment.tmax = b.found ? 0.5f * b.t : 10.0f;
      const bool shadows_ok =
          world.occluded(ray) == brute_force(scene, refs, ray, true).found &&
          world.occluded(segment) == brute_force(scene, refs, segment, true).found;
      bool ok = w == b.found && shadows_ok;
      if (ok && w) {
        Hit own;
        ok = close_t(sh.hit.t, b.t) && shape_hit(scene, sh.shape, ray, &own) &&
             close_t(own.t, b.t) &&
             &*sh.material == &scene.materials[shape_base(scene, sh.shape).material] &&
             std::isfinite(sh.ns.x + sh.ns.y + sh.ns.z) && glm::dot(sh.ns, sh.hit.ng) >= 0.0f;
      }
      if (!ok) {
        ++mismatches;
        UNSCOPED_INFO("ray " << i << " bounce " << bounce << ": world " << w << " t " << sh.hit.t
                             << ", brute " << b.found << " t " << b.t);
      }
      if (!w) break;
      ++hits;
      ray = spawn_ray(sh.hit, uniform_sphere(rng));
    }
  }
  CHECK(mismatches == 0);
  CHECK(hits > rays / 4);  // the rays did meet the scene
}

Material diffuse(Rgb albedo) {
  Material m;
  m.albedo = albedo;
  return m;
}

Mat4 rotation(float deg, Vec3 axis) { return glm::rotate(Mat4(1.0f), glm::radians(deg), axis); }

// A scene of every shape kind, static, transformed and moving, built in code.
Scene mixed_scene() {
  Scene s;
  s.materials = {Material{}, diffuse(Rgb(0.8f)), diffuse(Rgb(0.2f, 0.5f, 0.7f))};
  s.camera = make_look_at_camera(Vec3(0, 2, -12), Vec3(0, 0, 0), Vec3(0, 1, 0), 60.0f, 4.0f / 3.0f);
  Pcg32 rng(7, 1);
  for (int i = 0; i < 30; ++i) {
    SceneSphere sp;
    sp.geom =
        Sphere{Vec3(8 * rng.next_float() - 4, 8 * rng.next_float() - 4, 8 * rng.next_float() - 4),
               0.2f + rng.next_float()};
    sp.material = 1 + i % 2;
    s.spheres.push_back(sp);
  }
  SceneSphere ellipsoid;
  const Mat4 ellipsoid_place = glm::translate(Mat4(1.0f), Vec3(2, 1, 0)) *
                               rotation(30, Vec3(0, 0, 1)) *
                               glm::scale(Mat4(1.0f), Vec3(2.0f, 0.5f, 1.0f));
  ellipsoid.set_xform(ellipsoid_place, glm::inverse(ellipsoid_place));
  s.spheres.push_back(ellipsoid);
  SceneSphere ghost;  // looks_like geometry: seen, casts no shadow (the shadow-only Bvh is built)
  ghost.geom = Sphere{Vec3(0.5f, 0.5f, -3.0f), 1.2f};
  ghost.no_shadow = true;
  s.spheres.push_back(ghost);
  for (int i = 0; i < 200; ++i) {
    SceneTriangle t;
    Vec3 c(10 * rng.next_float() - 5, 10 * rng.next_float() - 5, 10 * rng.next_float() - 5);
    t.geom = Triangle{c, c + uniform_sphere(rng), c + uniform_sphere(rng)};
    t.material = 2;
    s.triangles.push_back(t);
  }
  SceneBox box;
  box.geom = Box{Vec3(-1, -3, -1), Vec3(1, -2, 1)};
  s.boxes.push_back(box);
  const Mat4 box_place =
      glm::translate(Mat4(1.0f), Vec3(-2, 2, 1)) * rotation(40, glm::normalize(Vec3(1, 1, 0)));
  box.set_xform(box_place, glm::inverse(box_place));
  s.boxes.push_back(box);
  SceneDisc disc;
  disc.geom = Disc{Vec3(0, 3, 0), glm::normalize(Vec3(0.2f, 1, -0.3f)), 1.5f, 0.5f};
  s.discs.push_back(disc);
  ScenePolygon poly;
  poly.geom = *Polygon::from_points(
      {Vec3(-3, 0, 3), Vec3(-1, 0, 3), Vec3(-1, 2, 3), Vec3(-3, 2, 3), Vec3(-3, 0, 3)});
  s.polygons.push_back(poly);
  ScenePlane floor;
  floor.geom = Plane{Vec3(0, 1, 0), -5.0f};
  s.planes.push_back(floor);
  // Moving: a sphere, a box and a tilted plane (translations and a rotation over the shutter).
  s.motions.push_back(
      [](float t) { return glm::translate(Mat4(1.0f), Vec3(3.0f * t, 0.0f, 0.0f)); });
  s.motions.push_back([](float t) {
    return glm::translate(Mat4(1.0f), Vec3(0, -1, -3)) * rotation(90.0f * t, Vec3(0, 1, 0));
  });
  s.motions.push_back([](float t) { return rotation(20.0f * t, Vec3(1, 0, 0)); });
  SceneSphere moving;
  moving.geom = Sphere{Vec3(-2, -1, -2), 0.7f};
  moving.motion = 0;
  s.spheres.push_back(moving);
  SceneBox spinning;
  spinning.geom = Box{Vec3(-0.5f), Vec3(0.5f)};
  spinning.motion = 1;
  s.boxes.push_back(spinning);
  ScenePlane wall;
  wall.geom = Plane{Vec3(0, 0, -1), -9.0f};
  wall.motion = 2;
  s.planes.push_back(wall);
  s.effects = analyse_effects(s);
  return s;
}

}  // namespace

TEST_CASE("world agrees with brute force on a scene built in code", "[unit]") {
  Scene s = mixed_scene();
  World world(s, 1);
  CHECK(world.warnings().empty());
  // The two static boxes are 12 triangles each, the rectangle polygon a fan of 2; the moving box
  // stays one primitive.
  CHECK(world.primitive_count() ==
        s.spheres.size() + s.triangles.size() + 2 * 12 + 1 + s.discs.size() + 2 + s.planes.size());
  CHECK(world.bvh().triangle_count() == s.triangles.size() + 2 * 12 + 2);
  check_against_brute_force(s, 3000, 11);
}

TEST_CASE("world agrees with brute force on every scene file", "[unit]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pov") continue;
    INFO(entry.path().string());
    Scene s = load_scene(entry.path().string());
    check_against_brute_force(s, 1500, 5 + scenes);
    ++scenes;
  }
  CHECK(scenes >= 5);
}

TEST_CASE("mesh normals are interpolated and faced to the geometric normal", "[unit]") {
  Scene s;
  s.materials = {Material{}};
  SceneTriangle t;
  t.geom = Triangle{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};  // ng = +z by the winding
  t.has_normals = true;
  t.n = {glm::normalize(Vec3(-1, 0, 1)), glm::normalize(Vec3(1, 0, 1)),
         glm::normalize(Vec3(0, 1, 1))};
  s.triangles.push_back(t);
  SceneTriangle flipped = t;  // the same normals pointing away from ng: shading flips them
  for (Vec3& n : flipped.n) n = -n;
  for (Vec3* p : {&flipped.geom.p0, &flipped.geom.p1, &flipped.geom.p2}) p->z = -2.0f;
  s.triangles.push_back(flipped);
  World world(s, 1);
  Pcg32 rng(3, 1);
  for (int i = 0; i < 200; ++i) {
    float b1 = rng.next_float(), b2 = rng.next_float();
    if (b1 + b2 > 1.0f) b1 = 1.0f - b1, b2 = 1.0f - b2;
    const float b0 = 1.0f - b1 - b2;
    const Vec3 expected = glm::normalize(b0 * t.n[0] + b1 * t.n[1] + b2 * t.n[2]);
    for (float z : {0.0f, -2.0f}) {
      Ray ray{Vec3(b1, b2, 5.0f), Vec3(0, 0, -1)};
      SurfaceHit h;
      if (z < 0.0f) ray.origin.z = -7.0f, ray.dir = Vec3(0, 0, 1);
      REQUIRE(world.intersect(ray, &h));
      CHECK(h.shape.index == (z < 0.0f ? 1 : 0));
      CHECK(h.hit.ng.z == Approx(1.0f));
      CHECK(h.front_face == (z == 0.0f));
      CHECK(glm::length(h.ns - expected) < 1e-5f);
    }
  }
}

TEST_CASE("mesh normals of transformed and moving triangles turn with them", "[unit]") {
  Scene s;
  s.materials = {Material{}};
  SceneTriangle t;  // in object space: the unit right triangle in z = 0, normals tilted toward +x
  t.geom = Triangle{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  t.has_normals = true;
  t.n = {glm::normalize(Vec3(1, 0, 1)), glm::normalize(Vec3(1, 0, 1)),
         glm::normalize(Vec3(1, 0, 1))};
  // Placed by a rotation of 90 degrees about y (x -> -z, z -> x) and a translation to z = 5: the
  // normal (1, 0, 1)/sqrt 2 becomes (1, 0, -1)/sqrt 2.
  const Mat4 place = glm::translate(Mat4(1.0f), Vec3(0, 0, 5)) * rotation(90.0f, Vec3(0, 1, 0));
  SceneTriangle fixed = t;
  fixed.set_xform(place, glm::inverse(place));
  s.triangles.push_back(fixed);
  // The same triangle moving: at time tau it is placed by the same rotation, moved up by 2 + 10
  // tau.
  SceneTriangle moving = t;
  moving.motion = 0;
  s.motions.push_back([place](float tau) {
    return glm::translate(Mat4(1.0f), Vec3(0, 2.0f + 10.0f * tau, 0)) * place;
  });
  s.triangles.push_back(moving);
  World world(s, 1);
  const Vec3 expected = glm::normalize(Vec3(1, 0, -1));
  for (int k = 0; k < 6; ++k) {
    // The placed triangle spans z in [4, 5], y in [0, 1] at x = 0; rays along x through y = 0.3
    // (the fixed one) and y = 2.3 + 10 tau (the moving one), z = 4.7.
    const float tau = 0.2f * (k / 2);
    const int which = k % 2;
    const float y = which == 0 ? 0.3f : 2.3f + 10.0f * tau;
    SurfaceHit h;
    REQUIRE(world.intersect(Ray{Vec3(-3, y, 4.7f), Vec3(1, 0, 0), kInfinity, tau}, &h));
    CHECK(h.shape.index == which);
    CHECK(std::abs(std::abs(h.hit.ng.x) - 1.0f) < 1e-6f);
    const Vec3 faced = glm::dot(expected, h.hit.ng) < 0.0f ? -expected : expected;
    CHECK(glm::length(h.ns - faced) < 1e-5f);
  }
}

TEST_CASE("bad mesh normals fall back to the geometric normal with one warning", "[unit]") {
  Scene s;
  s.materials = {Material{}};
  for (int i = 0; i < 3; ++i) {
    SceneTriangle t;
    t.geom = Triangle{Vec3(0, 0, float(i)), Vec3(1, 0, float(i)), Vec3(0, 1, float(i))};
    t.has_normals = true;
    t.n = {Vec3(0, 0, 1),
           i == 0   ? Vec3(std::nanf(""))
           : i == 1 ? Vec3(0.0f)
                    : Vec3(0.6f, 0, 0.8f),
           Vec3(0, 0, 1)};
    s.triangles.push_back(t);
  }
  SceneTriangle sliver;  // zero area: left out
  sliver.geom = Triangle{Vec3(0, 0, 9), Vec3(1, 0, 9), Vec3(2, 0, 9)};
  s.triangles.push_back(sliver);
  SceneSphere point;  // zero radius: left out
  point.geom = Sphere{Vec3(0.2f, 0.2f, 8), 0.0f};
  s.spheres.push_back(point);
  World world(s, 1);
  REQUIRE(world.warnings().size() == 3);  // triangles, spheres, normals: once each
  INFO(world.warnings()[0] << "; " << world.warnings()[1] << "; " << world.warnings()[2]);
  CHECK(world.warnings()[2].find(" 2 triangle(s)") != std::string::npos);
  SurfaceHit h;
  REQUIRE(world.intersect(Ray{Vec3(0.2f, 0.2f, -20), Vec3(0, 0, 1)}, &h));  // the NaN normal
  CHECK(h.shape.kind == ShapeRef::Kind::Triangle);
  CHECK(h.shape.index == 0);
  CHECK(h.ns == h.hit.ng);
  REQUIRE(world.intersect(Ray{Vec3(0.2f, 0.2f, 1.5f), Vec3(0, 0, -1)}, &h));  // the zero normal
  CHECK(h.shape.index == 1);
  CHECK(h.ns == h.hit.ng);
  REQUIRE(world.intersect(Ray{Vec3(0.2f, 0.2f, 20), Vec3(0, 0, -1)}, &h));  // good normals: used
  CHECK(h.shape.index == 2);
  CHECK(h.ns.x > 0.0f);
}

TEST_CASE("no_shadow geometry is hit by camera rays but casts no shadow", "[unit]") {
  Scene s;
  s.materials = {Material{}};
  SceneSphere ghost;
  ghost.geom = Sphere{Vec3(0, 0, 5), 1.0f};
  ghost.no_shadow = true;
  s.spheres.push_back(ghost);
  ScenePlane ghost_plane;  // a moving no_shadow plane takes the moving-plane path
  ghost_plane.geom = Plane{Vec3(1, 0, 0), 3.0f};
  ghost_plane.no_shadow = true;
  ghost_plane.motion = 0;
  s.motions.push_back([](float t) { return glm::translate(Mat4(1.0f), Vec3(t, 0, 0)); });
  s.planes.push_back(ghost_plane);
  const Ray through{Vec3(0, 0, 0), Vec3(0, 0, 1), 10.0f};
  const Ray sideways{Vec3(0, 0, 0), Vec3(1, 0, 0), 10.0f};
  {
    World world(s, 1);
    SurfaceHit h;
    REQUIRE(world.intersect(through, &h));
    CHECK(h.no_shadow);
    CHECK(h.hit.t == Approx(4.0f));
    REQUIRE(world.intersect(sideways, &h));
    CHECK(h.hit.t == Approx(3.0f));
    CHECK_FALSE(world.occluded(through));
    CHECK_FALSE(world.occluded(sideways));
  }
  SceneSphere blocker;  // a shadow-casting sphere behind the ghost still blocks
  blocker.geom = Sphere{Vec3(0, 0, 8), 1.0f};
  s.spheres.push_back(blocker);
  World world(s, 1);
  CHECK(world.occluded(through));
  Ray short_ray = through;
  short_ray.tmax = 6.0f;  // reaches past the ghost, not to the blocker
  CHECK_FALSE(world.occluded(short_ray));
}

TEST_CASE("moving objects are hit where the motion puts them at the ray time", "[unit]") {
  Scene s;
  s.materials = {Material{}};
  s.motions.push_back(
      [](float t) { return glm::translate(Mat4(1.0f), Vec3(4.0f * t, 0.0f, 0.0f)); });
  SceneSphere sphere;
  sphere.geom = Sphere{Vec3(0, 0, 10), 1.0f};
  sphere.motion = 0;
  s.spheres.push_back(sphere);
  SceneBox box;  // moves up by 3 over the shutter
  box.geom = Box{Vec3(-6, -1, 19), Vec3(-4, 1, 21)};
  box.motion = 1;
  s.motions.push_back(
      [](float t) { return glm::translate(Mat4(1.0f), Vec3(0.0f, 3.0f * t, 0.0f)); });
  s.boxes.push_back(box);
  World world(s, 2);
  Pcg32 rng(21, 1);
  for (int i = 0; i < 500; ++i) {
    const float time = rng.next_float();
    const Vec3 centre(4.0f * time, 0.0f, 0.0f);
    // Toward where the sphere is at `time`, from an offset: t = distance - radius.
    Vec3 origin = centre + Vec3(0.3f, -0.2f, 0.0f);
    Ray ray{origin, glm::normalize(Vec3(centre.x, 0, 10) - origin), kInfinity, time};
    SurfaceHit h;
    REQUIRE(world.intersect(ray, &h));
    CHECK(h.shape.kind == ShapeRef::Kind::Sphere);
    CHECK(h.hit.t == Approx(glm::length(Vec3(centre.x, 0, 10) - origin) - 1.0f).epsilon(1e-5));
    // Where the sphere was half the shutter earlier or later it is no more (it moved 2 radii).
    const float other = time < 0.5f ? time + 0.5f : time - 0.5f;
    ray.time = other;
    CHECK_FALSE((world.intersect(ray, &h) && h.shape.kind == ShapeRef::Kind::Sphere));
    // The box's front face z = 19 at height y: hit while the box covers y, i.e. y - 3t in [-1, 1].
    const float y = 4.0f * rng.next_float() - 1.0f;
    const Ray up{Vec3(-5, y, 0), Vec3(0, 0, 1), kInfinity, time};
    const bool covered = y - 3.0f * time > -1.0f && y - 3.0f * time < 1.0f;
    const bool hit = world.intersect(up, &h) && h.shape.kind == ShapeRef::Kind::Box;
    if (std::abs(y - 3.0f * time) < 0.999f || std::abs(y - 3.0f * time) > 1.001f) {
      CHECK(hit == covered);
      if (hit) CHECK(h.hit.t == Approx(19.0f));
    }
  }
}

namespace {

// A closed enclosure of size `scale` centred at `centre`: a box (inside view), the same box as 12
// triangles, a sphere, and a rotated box placed by a transform. A random walk inside it spawns
// every ray from the last hit (spawn_ray: the robust offset of common/shapes/offset.hpp, no
// scene-scale epsilon) and checks that it never finds its own surface again and never escapes:
// in a box the next hit is on another face, in a sphere at the chord length 2 r |cos theta|.
// Walks do land on edges (the float grid is coarse here: 1/512 of the box at 3e4, 1/700 of the
// tiny box at 0.3), where a direction into the inside of one face leaves through the adjacent one
// within an error bound of the origin: the hit points are kept an error bound inside their faces
// (triangle_point, the box's inset_from_edges) and the triangle test settles tiny t in double, so
// not a single walk may escape, at an edge or anywhere else.
enum class Enclosure { Box, Mesh, Sphere, RotatedBox };

Scene enclosure(Enclosure kind, float scale, Vec3 centre) {
  Scene s;
  s.materials = {Material{}};
  const Vec3 lo = centre - Vec3(scale), hi = centre + Vec3(scale);
  switch (kind) {
    case Enclosure::Box: {
      SceneBox b;
      b.geom = Box{lo, hi};
      s.boxes.push_back(b);
      break;
    }
    case Enclosure::RotatedBox: {
      SceneBox b;
      b.geom = Box{Vec3(-scale), Vec3(scale)};
      const Mat4 place =
          glm::translate(Mat4(1.0f), centre) * rotation(33.0f, glm::normalize(Vec3(1, 2, 3)));
      b.set_xform(place, glm::inverse(place));
      s.boxes.push_back(b);
      break;
    }
    case Enclosure::Sphere: {
      SceneSphere sp;
      sp.geom = Sphere{centre, scale};
      s.spheres.push_back(sp);
      break;
    }
    case Enclosure::Mesh: {
      auto corner = [&](int i) {
        return Vec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z);
      };
      const int quads[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                               {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
      for (const auto& q : quads) {
        for (int k = 0; k < 2; ++k) {
          SceneTriangle t;
          t.geom = Triangle{corner(q[0]), corner(q[1 + k]), corner(q[2 + k])};
          s.triangles.push_back(t);
        }
      }
      break;
    }
  }
  return s;
}

void random_walk(Enclosure kind, float scale, Vec3 centre, uint64_t seed) {
  Scene s = enclosure(kind, scale, centre);
  World world(s, 1);
  Pcg32 rng(seed, 1);
  int self_hits = 0, escapes = 0, bad_chords = 0;
  const int kWalks = 200, kBounces = 50;
  for (int w = 0; w < kWalks; ++w) {
    Ray ray{centre, uniform_sphere(rng)};
    SurfaceHit h;
    if (!world.intersect(ray, &h)) {
      ++escapes;
      continue;
    }
    for (int b = 0; b < kBounces; ++b) {
      Vec3 dir = uniform_sphere(rng);
      // Back to the side of ng the ray came from: the inside.
      if ((glm::dot(dir, h.hit.ng) > 0.0f) != (glm::dot(ray.dir, h.hit.ng) < 0.0f)) dir = -dir;
      const Ray next = spawn_ray(h.hit, dir);
      SurfaceHit n;
      if (!world.intersect(next, &n)) {
        ++escapes;
        break;
      }
      if (kind == Enclosure::Sphere) {
        // The exact second root from p along dir, in double: t = 2 (c - p) . dir. p lies within
        // e = |p_error| of the sphere, which moves the root by about e / |cos theta|.
        const double chord = 2.0 * glm::dot(DVec3(centre) - DVec3(h.hit.p), DVec3(dir));
        const double cos_theta = std::max(std::abs(chord) / (2.0 * scale), 1e-3);
        const double e = glm::length(h.hit.p_error) + glm::length(n.hit.p_error);
        if (std::abs(n.hit.t - chord) > 4.0 * e / cos_theta + 1e-6 * scale) {
          if (bad_chords < 3)
            UNSCOPED_INFO("t " << n.hit.t << " chord " << chord << " e " << e << " cos "
                               << cos_theta);
          ++bad_chords;
        }
      } else if (glm::dot(n.hit.ng, h.hit.ng) > 0.5f) {
        ++self_hits;  // the same face (or its coplanar twin triangle) found again
      }
      ray = next;
      h = n;
    }
  }
  INFO("scale " << scale << " centre " << centre.x << " kind " << static_cast<int>(kind));
  CHECK(self_hits == 0);
  CHECK(escapes == 0);
  CHECK(bad_chords == 0);
}

}  // namespace

// ulp(3e4) is about 0.002 in float, so an enclosure 1e-5 across cannot sit 3e4 from the origin:
// the tiny one is tested near the origin and at 0.3 (its centre 3e4 of its own sizes away), the
// unit one at 3e4, a huge one (1e5) at the origin and a few of its sizes away. Boxes, rotated or
// not, are World's 12 triangles here (common/shapes/tessellate).
TEST_CASE("spawned rays never re-hit their own surface in tiny and far enclosures", "[unit]") {
  const struct {
    float scale;
    Vec3 centre;
  } cases[] = {{1e-5f, Vec3(0.0f)},
               {1e-5f, Vec3(0.3f, -0.2f, 0.1f)},
               {1.0f, Vec3(3e4f, -3e4f, 3e4f)},
               {1e5f, Vec3(0.0f)},
               {1e5f, Vec3(2e5f, -1e5f, 3e5f)}};
  uint64_t seed = 1;
  for (const auto& c : cases)
    for (Enclosure k : {Enclosure::Box, Enclosure::Mesh, Enclosure::Sphere, Enclosure::RotatedBox})
      random_walk(k, c.scale, c.centre, seed++);
}

TEST_CASE("extend_ray from the kept origin on wo's side is spawn_ray bit for bit", "[unit]") {
  // A path vertex keeps x = spawn_origin(hit, wo) (the receiver of its light sample) and extends
  // the path with extend_ray(hit, x, wo, wi): for a wi on wo's side it reuses x, on the other side
  // (a refraction) it offsets anew. Both must be the rays spawn_ray(hit, wi) gives, at every scale
  // of hit point and error bound, including directions in the tangent plane (dot(wi, ng) = 0).
  Pcg32 rng(11, 0);
  int reused = 0, offset = 0, tangent = 0;
  for (int k = 0; k < 40000; ++k) {
    const float scale = std::pow(10.0f, float(rng.next_float() * 10.0f - 5.0f));
    Hit hit;
    hit.p =
        scale * Vec3(rng.next_float() * 2 - 1, rng.next_float() * 2 - 1, rng.next_float() * 2 - 1);
    hit.p_error = gamma_bound(7) * glm::abs(hit.p) * rng.next_float();
    hit.ng = uniform_sphere(rng);
    hit.time = rng.next_float();
    const Vec3 wo = uniform_sphere(rng);
    Vec3 wi = uniform_sphere(rng);
    if (k % 8 == 0) {  // exactly in the tangent plane of an axis normal (either sign)
      const int axis = k / 8 % 3;
      hit.ng = Vec3(0.0f);
      hit.ng[axis] = k % 16 == 0 ? 1.0f : -1.0f;
      wi[axis] = 0.0f;
      ++tangent;
    }
    const Vec3 x = spawn_origin(hit, wo);
    const Ray plain = spawn_ray(hit, wi), kept = extend_ray(hit, x, wo, wi);
    (same_offset_side(hit.ng, wi, wo) ? reused : offset)++;
    test::check_same_ray(plain, kept);
  }
  CHECK(reused > 10000);
  CHECK(offset > 10000);
  CHECK(tangent > 100);
}

TEST_CASE("a light's looks_like shape from SDL is seen but casts no shadow", "[unit]") {
  const std::string sdl =
      "#version 3.7;\n"
      "camera { location <0, 0, -5> look_at <0, 0, 0> }\n"
      "light_source { <0, 3, 0> color rgb 1\n"
      "  looks_like { sphere { 0, 0.5 pigment { rgb 1 } finish { emission 1 } } } }\n"
      "sphere { <0, -3, 0>, 1 pigment { rgb 1 } }\n";
  Scene s = load_scene_from_string(sdl, "looks_like.pov");
  World world(s, 1);
  SurfaceHit h;
  // Camera-like ray toward the bulb at (0, 3, 0): hits it (radius 0.5, moved with the light).
  REQUIRE(world.intersect(Ray{Vec3(0, 3, -5), Vec3(0, 0, 1)}, &h));
  CHECK(h.no_shadow);
  CHECK(h.hit.t == Approx(4.5f));
  // A shadow ray through the bulb is not blocked; one through the plain sphere is.
  CHECK_FALSE(world.occluded(Ray{Vec3(0, 3, -5), Vec3(0, 0, 1), 10.0f}));
  CHECK(world.occluded(Ray{Vec3(0, -3, -5), Vec3(0, 0, 1), 10.0f}));
}

namespace {

// Static boxes and polygons are compiled into world-space triangles (World's header): each case
// here is one such shape alone in a scene, placed at `scale` (every coordinate multiplied by it),
// with the points a ray must hit for the surface to be closed: a box's corners, points on its
// edges and on its faces' diagonals; a polygon's fan diagonals.
struct TessellatedCase {
  const char* name;
  Scene scene;
  std::vector<DVec3> seams;  // points on edges, corners and diagonals, in world space
  DVec3 centre;              // inside the box, or on the polygon
  bool closed;
};

TessellatedCase box_case(const char* name, const Box& box, const glm::dmat4& m) {
  TessellatedCase c{name, Scene{}, {}, DVec3(0.0), true};
  c.scene.materials = {Material{}};
  SceneBox b;
  b.geom = box;
  if (m != glm::dmat4(1.0)) b.set_xform(Mat4(m), Mat4(glm::inverse(m)));
  c.scene.boxes.push_back(b);
  c.scene.emitters.push_back({ShapeRef::Kind::Box, 0});  // every hit must name it (SurfaceHit)
  auto world = [&](const DVec3& q) { return DVec3(m * glm::dvec4(q, 1.0)); };
  const DVec3 lo(box.lo), hi(box.hi);
  c.centre = world(0.5 * (lo + hi));
  Pcg32 rng(3, 1);
  auto lerp = [](double a, double b, double f) { return a + (b - a) * f; };
  for (int i = 0; i < 8; ++i)
    c.seams.push_back(world(DVec3(i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z)));
  for (int k = 0; k < 60; ++k) {
    // A point on an edge: two coordinates at a face, the third anywhere along the edge.
    const int axis = k % 3;
    DVec3 q(rng.next_float() < 0.5f ? lo.x : hi.x, rng.next_float() < 0.5f ? lo.y : hi.y,
            rng.next_float() < 0.5f ? lo.z : hi.z);
    q[axis] = lerp(lo[axis], hi[axis], rng.next_float());
    c.seams.push_back(world(q));
    // A point on a face diagonal (the edge the face's two triangles share, corner 00 to 11).
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const double f = rng.next_float();
    q[axis] = rng.next_float() < 0.5f ? lo[axis] : hi[axis];
    q[u] = lerp(lo[u], hi[u], f);
    q[v] = lerp(lo[v], hi[v], f);
    c.seams.push_back(world(q));
  }
  return c;
}

TessellatedCase polygon_case(const char* name, const std::vector<Vec3>& outline, double scale) {
  TessellatedCase c{name, Scene{}, {}, DVec3(0.0), false};
  c.scene.materials = {Material{}};
  std::vector<Vec3> points;
  for (const Vec3& p : outline) points.push_back(Vec3(scale * DVec3(p)));
  ScenePolygon poly;
  poly.loops = {points};
  points.push_back(points.front());
  poly.geom = *Polygon::from_points(points);
  c.scene.polygons.push_back(poly);
  c.scene.emitters.push_back({ShapeRef::Kind::Polygon, 0});
  Pcg32 rng(4, 1);
  for (size_t i = 2; i + 1 < outline.size(); ++i)
    for (int k = 0; k < 20; ++k) {
      const double f = 0.02 + 0.96 * rng.next_float();
      c.seams.push_back((1.0 - f) * DVec3(points[0]) + f * DVec3(points[i]));
    }
  for (size_t i = 0; i + 1 < outline.size(); ++i) c.centre += DVec3(points[i]);
  c.centre /= double(outline.size());
  return c;
}

std::vector<TessellatedCase> tessellated_cases(double scale) {
  const glm::dmat4 s = glm::scale(glm::dmat4(1.0), glm::dvec3(scale));
  auto rotate = [](double deg, glm::dvec3 axis) {
    return glm::rotate(glm::dmat4(1.0), glm::radians(deg), glm::normalize(axis));
  };
  auto translate = [](glm::dvec3 t) { return glm::translate(glm::dmat4(1.0), t); };
  const Box block{Vec3(-0.3f, 0.0f, -0.3f), Vec3(0.3f, 1.2f, 0.3f)};  // cornell_box's tall block
  Box aligned{Vec3(-0.3f, 0.0f, -0.2f), Vec3(0.5f, 1.2f, 0.4f)};
  aligned.lo = Vec3(scale * DVec3(aligned.lo));
  aligned.hi = Vec3(scale * DVec3(aligned.hi));
  std::vector<TessellatedCase> cases;
  cases.push_back(box_case("axis-aligned box", aligned, glm::dmat4(1.0)));
  cases.push_back(
      box_case("rotated box", block, s * translate({-0.35, 0.0, 0.35}) * rotate(20.0, {0, 1, 0})));
  cases.push_back(
      box_case("sheared box", block,
               s * rotate(35.0, {1, 2, 3}) * glm::scale(glm::dmat4(1.0), {2.0, 0.5, 1.0}) *
                   rotate(-25.0, {0, 0, 1})));
  cases.push_back(
      box_case("mirrored box", block,
               s * rotate(50.0, {1, 0, 1}) * glm::scale(glm::dmat4(1.0), {-1.0, 1.0, 1.0})));
  cases.push_back(polygon_case(
      "floor polygon", {Vec3(-1, 0, -1), Vec3(1, 0, -1), Vec3(1, 0, 1), Vec3(-1, 0, 1)}, scale));
  std::vector<Vec3> hexagon;
  for (int i = 0; i < 6; ++i) {
    const double a = 2.0 * kPi * i / 6.0 + 0.3;
    hexagon.push_back(Vec3(DVec3(rotate(30.0, {1, -1, 2}) *
                                 glm::dvec4(1.3 * std::cos(a), 0.8 * std::sin(a), 0.2, 1.0))));
  }
  cases.push_back(polygon_case("tilted hexagon", hexagon, scale));
  return cases;
}

// Runs check(case, world) on every case at 1e-5, 1 and 1e5.
template <class Check>
void for_each_case_at_scales(Check&& check) {
  for (double scale : {1e-5, 1.0, 1e5}) {
    for (TessellatedCase& c : tessellated_cases(scale)) {
      INFO(c.name << " at scale " << scale);
      const World world(c.scene, 1);
      check(c, world);
    }
  }
}

Ray ray_through(const DVec3& from, const DVec3& to) {
  Ray r;
  r.origin = Vec3(from);
  r.dir = Vec3(to - DVec3(r.origin));  // t = 1 at `to` (to the rounding of the origin)
  r.tmax = kInfinity;
  return r;
}

}  // namespace

TEST_CASE("triangulated boxes and polygons equal the analytic shapes on random rays", "[unit]") {
  for (TessellatedCase& c : tessellated_cases(1.0)) {
    INFO(c.name);
    const Scene& s = c.scene;
    World world(s, 1);
    const uint32_t expected = c.closed ? 12u : static_cast<uint32_t>(c.seams.size() / 20 + 1);
    CHECK(world.primitive_count() == expected);
    CHECK(world.bvh().triangle_count() == expected);  // all of it in the triangle path
    const ShapeRef ref =
        c.closed ? ShapeRef{ShapeRef::Kind::Box, 0} : ShapeRef{ShapeRef::Kind::Polygon, 0};
    Pcg32 rng(17, 1);
    int hits = 0, mismatches = 0;
    double worst_t = 0.0, worst_ng = 0.0;
    for (int i = 0; i < 20000; ++i) {
      // From a random point around the shape toward a random point near it.
      const DVec3 from = c.centre + 4.0 * DVec3(uniform_sphere(rng));
      const DVec3 to = c.centre + 1.2 * DVec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f,
                                              rng.next_float() - 0.5f);
      const Ray ray = ray_through(from, to);
      SurfaceHit sh;
      Hit analytic;
      const bool w = world.intersect(ray, &sh), a = shape_hit(s, ref, ray, &analytic);
      bool ok = w == a && w == world.occluded(ray);
      if (ok && w) {
        ++hits;
        // t to float rounding: the two surfaces and the two computations differ by a few
        // roundings of the coordinates (unit roundoff u = 2^-24 of |o|_1 + |p|_1), measured along
        // the normal, which is |dt| |d . n| (grazing rays magnify dt, not this).
        auto norm1 = [](const Vec3& v) {
          return double(std::abs(v.x) + std::abs(v.y) + std::abs(v.z));
        };
        const double dt = std::abs(double(sh.hit.t) - analytic.t) *
                          std::abs(glm::dot(DVec3(ray.dir), DVec3(analytic.ng))) /
                          (0x1p-24 * (norm1(ray.origin) + norm1(analytic.p)));
        const double dn = 1.0 - glm::dot(DVec3(sh.hit.ng), DVec3(analytic.ng));
        worst_t = std::max(worst_t, dt);
        worst_ng = std::max(worst_ng, dn);
        ok = dt < 16.0 && dn < 1e-6 && sh.shape.kind == ref.kind && sh.shape.index == 0 &&
             sh.emitter == 0 && sh.ns == sh.hit.ng &&
             sh.front_face == (glm::dot(ray.dir, analytic.ng) < 0.0f);
      }
      if (!ok) {
        ++mismatches;
        UNSCOPED_INFO("ray " << i << ": world " << w << " t " << sh.hit.t << ", analytic " << a
                             << " t " << analytic.t);
      }
    }
    INFO("largest t difference " << worst_t << " roundings, 1 - cos of normals " << worst_ng);
    CHECK(mismatches == 0);
    CHECK(hits > 2000);
  }
}

TEST_CASE("rays through the edges corners and diagonals of triangulated shapes never leak",
          "[unit]") {
  for_each_case_at_scales([](const TessellatedCase& c, const World& world) {
    Pcg32 rng(23, 1);
    int leaks = 0, rays = 0;
    for (const DVec3& p : c.seams) {
      // From outside, toward the inside through the seam point; from inside (or the other
      // side of a polygon) out through it. Both must hit at t = 1.
      const DVec3 out = p - c.centre;
      const double r = glm::length(out);
      for (int k = 0; k < 8; ++k) {
        const DVec3 jitter = 0.03 * r * DVec3(uniform_sphere(rng));
        DVec3 outside = p + out + jitter, inside = c.centre + jitter;
        if (!c.closed) {  // across the polygon's plane, both sides
          const DVec3 n(c.scene.polygons[0].geom.normal());
          outside = p + r * n + jitter;
          inside = p - r * n + jitter;
        }
        for (const Ray& ray : {ray_through(outside, p), ray_through(inside, p)}) {
          ++rays;
          SurfaceHit sh;
          const bool hit = world.intersect(ray, &sh) && world.occluded(ray);
          if (!hit || std::abs(sh.hit.t - 1.0f) > 1e-4f) {
            ++leaks;
            UNSCOPED_INFO("seam (" << p.x << ", " << p.y << ", " << p.z << "): hit " << hit << " t "
                                   << sh.hit.t);
          }
        }
      }
    }
    CHECK(leaks == 0);
    CHECK(rays > 100);
  });
}

TEST_CASE("rays spawned off triangulated boxes and polygons never re-hit them", "[unit]") {
  // From outside a convex box, or off a plane, a ray leaving on the side it came from can never
  // meet the shape again: any hit of it is a self-intersection. Hit points are drawn near the
  // seams too (rays aimed at edges and corners), at 1e-5, 1 and 1e5.
  for_each_case_at_scales([](const TessellatedCase& c, const World& world) {
    Pcg32 rng(29, 1);
    int hits = 0, self_hits = 0;
    const double r = glm::length(c.seams[0] - c.centre);
    for (int i = 0; i < 4000; ++i) {
      const DVec3 target =
          i % 2 ? c.seams[i / 2 % c.seams.size()] : c.centre + 0.8 * r * DVec3(uniform_sphere(rng));
      const Ray ray = ray_through(c.centre + 3.0 * r * DVec3(uniform_sphere(rng)), target);
      SurfaceHit sh;
      // A ray aimed at an edge may only touch it and meet a face from behind there: such a hit
      // is not from outside, and a ray leaving it may well enter the box.
      if (!world.intersect(ray, &sh) || !sh.front_face) continue;
      ++hits;
      Vec3 dir = uniform_sphere(rng);
      if ((glm::dot(dir, sh.hit.ng) > 0.0f) == (glm::dot(ray.dir, sh.hit.ng) > 0.0f)) dir = -dir;
      Ray next = spawn_ray(sh.hit, dir);
      SurfaceHit again;
      if (world.intersect(next, &again) || world.occluded(next)) {
        if (self_hits < 4)
          UNSCOPED_INFO("ray " << i << " p " << sh.hit.p.x << " " << sh.hit.p.y << " " << sh.hit.p.z
                               << " ng " << sh.hit.ng.x << " " << sh.hit.ng.y << " " << sh.hit.ng.z
                               << " prim " << sh.hit.prim << " again t " << again.hit.t << " prim "
                               << again.hit.prim << " dir.ng " << glm::dot(dir, sh.hit.ng)
                               << " in.ng " << glm::dot(ray.dir, sh.hit.ng));
        ++self_hits;
      }
    }
    CHECK(self_hits == 0);
    CHECK(hits > 1000);
  });
}
