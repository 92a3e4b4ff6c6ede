// Parser and loader units: every object kind, transform order, union texture inheritance,
// object { IDENT mods }, polygon closing rules, mesh/mesh2, the camera basis against POV-Ray's rules
// (docs/povray-semantics.md § 5), light_source kinds and modifiers, ris.inc lights, materials,
// includes.
#include <catch2/catch.hpp>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "common/scene/loader.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
Scene load(const std::string& text) { return load_scene_from_string(text, "t.pov"); }

bool near(const Vec3& a, const Vec3& b, float tol = 1e-6f) { return glm::length(a - b) <= tol * (1.0f + glm::length(b)); }
}  // namespace

TEST_CASE("every object kind lands in the model", "[unit]") {
  Scene s = load(R"(
    #version 3.7;
    sphere { <1, 2, 3>, 0.5 }
    box { <1, 1, 1>, <0, -1, 0> }
    plane { <0, 2, 0>, 3 }
    disc { <0, 1, 0>, y, 2, 0.5 }
    triangle { <0, 0, 0>, <1, 0, 0>, <0, 1, 0> }
    smooth_triangle { <0, 0, 0>, z, <1, 0, 0>, z, <0, 1, 0>, <0, 0, 2> }
    polygon { 4, <0, 0>, <1, 0>, <0, 1>, <0, 0> }
  )");
  REQUIRE(s.spheres.size() == 1);
  CHECK(s.spheres[0].geom.center == Vec3(1, 2, 3));
  CHECK(s.spheres[0].geom.radius == 0.5f);
  CHECK_FALSE(s.spheres[0].has_xform);
  REQUIRE(s.boxes.size() == 1);
  CHECK(s.boxes[0].geom.lo == Vec3(0, -1, 0));  // corners sorted
  CHECK(s.boxes[0].geom.hi == Vec3(1, 1, 1));
  REQUIRE(s.planes.size() == 1);
  CHECK(s.planes[0].geom.n == Vec3(0, 1, 0));  // normalised; offset along the unit normal
  CHECK(s.planes[0].geom.distance == 3.0f);
  REQUIRE(s.discs.size() == 1);
  CHECK(s.discs[0].geom.radius == 2.0f);
  CHECK(s.discs[0].geom.hole == 0.5f);
  REQUIRE(s.triangles.size() == 2);
  CHECK_FALSE(s.triangles[0].has_normals);
  CHECK(s.triangles[1].has_normals);
  CHECK(s.triangles[1].n[2] == Vec3(0, 0, 1));  // shading normals are unit
  REQUIRE(s.polygons.size() == 1);
  CHECK(s.polygons[0].loops.size() == 1);
  CHECK(s.polygons[0].loops[0].size() == 3);
  CHECK(s.polygons[0].geom.normal() == Vec3(0, 0, 1));
  CHECK(s.warnings.size() == 1);  // only "no camera"
}

TEST_CASE("transforms apply in written order with POV-Ray rotations", "[unit]") {
  CHECK(near(load("sphere { 0, 1 translate x rotate z*90 }").spheres[0].geom.center, Vec3(0, 1, 0)));
  CHECK(near(load("sphere { 0, 1 rotate z*90 translate x }").spheres[0].geom.center, Vec3(1, 0, 0)));
  // rotate y*90 maps x to -z; x*90 maps y to z; z*90 maps x to y (docs/povray-semantics.md § 5).
  CHECK(near(load("sphere { x, 1 rotate y*90 }").spheres[0].geom.center, Vec3(0, 0, -1)));
  CHECK(near(load("sphere { y, 1 rotate x*90 }").spheres[0].geom.center, Vec3(0, 0, 1)));
  CHECK(near(load("sphere { x, 1 rotate z*90 }").spheres[0].geom.center, Vec3(0, 1, 0)));
  // rotate <90, 90, 0> is x first: y -> z -> x. (y first would give y -> y -> z.)
  CHECK(near(load("sphere { y, 1 rotate <90, 90, 0> }").spheres[0].geom.center, Vec3(1, 0, 0)));
  Scene s = load("sphere { <1, 1, 1>, 1 scale 2 }");
  CHECK(s.spheres[0].geom.center == Vec3(2, 2, 2));
  CHECK(s.spheres[0].geom.radius == 2.0f);
  s = load("sphere { 0, 1 scale <1, 2, 1> translate x }");
  REQUIRE(s.spheres[0].has_xform);  // non-uniform: the general transform is kept
  CHECK(Vec3(s.spheres[0].placement().to_world * glm::vec4(0, 1, 0, 1)) == Vec3(1, 2, 0));
  CHECK(near(Vec3(s.spheres[0].placement().to_object * glm::vec4(1, 2, 0, 1)), Vec3(0, 1, 0)));
  // matrix: POV's row-vector layout, x' = m00 x + m10 y + m20 z + m30.
  s = load("triangle { <1, 0, 0>, <0, 1, 0>, <0, 0, 1> matrix <1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 2, 3> }");
  CHECK(s.triangles[0].geom.p0 == Vec3(2, 3, 3));
  CHECK(s.triangles[0].geom.p1 == Vec3(1, 3, 3));
  // A box stays axis aligned under translate and scale, keeps a transform under rotation.
  s = load("box { 0, 1 scale <2, 3, 4> translate -x } box { 0, 1 rotate y*30 }");
  CHECK(s.boxes[0].geom.lo == Vec3(-1, 0, 0));
  CHECK(s.boxes[0].geom.hi == Vec3(1, 3, 4));
  CHECK_FALSE(s.boxes[0].has_xform);
  CHECK(s.boxes[1].has_xform);
  // A plane's normal goes through the inverse transpose.
  s = load("plane { y, 1 scale <1, 2, 1> translate x }");
  CHECK(near(s.planes[0].geom.n, Vec3(0, 1, 0)));
  CHECK(s.planes[0].geom.distance == Approx(2.0f));
}

TEST_CASE("union and object pass textures and transforms to their children", "[unit]") {
  Scene s = load(R"(
    union {
      sphere { 0, 1 }
      sphere { x, 1 pigment { rgb 1 } }
      pigment { rgb 0.5 }
      translate y
    })");
  REQUIRE(s.spheres.size() == 2);
  CHECK(s.materials[s.spheres[0].material].albedo == Rgb(0.5f * 0.6f));  // inherited, default diffuse 0.6
  CHECK(s.materials[s.spheres[1].material].albedo == Rgb(0.6f));          // its own texture wins
  CHECK(s.spheres[1].geom.center == Vec3(1, 1, 0));
  s = load(R"(
    #declare Ball = sphere { 0, 1 texture { pigment { rgb 0.2 } finish { diffuse 1 } } }
    #declare Pair = union { object { Ball } object { Ball translate 2*x } }
    object { Pair translate z }
    object { Ball pigment { rgb 0.7 } }
  )");
  REQUIRE(s.spheres.size() == 3);
  CHECK(s.spheres[0].geom.center == Vec3(0, 0, 1));
  CHECK(s.spheres[1].geom.center == Vec3(2, 0, 1));
  CHECK(s.materials[s.spheres[1].material].albedo == Rgb(0.2f));
  // object { Declared pigment { } } changes the declared object's pigment, keeps its finish.
  CHECK(s.materials[s.spheres[2].material].albedo == Rgb(0.7f));
  int unions = 0, objects = 0;
  for (const auto& [k, n] : s.object_counts) {
    if (k == "union") unions = n;
    if (k == "object") objects = n;
  }
  CHECK(unions == 1);
  CHECK(objects == 4);
}

TEST_CASE("polygon closing rules", "[unit]") {
  // A loop closes when its first point returns; the next point starts the next loop (a hole).
  Scene s = load("polygon { 10, <0,0>, <4,0>, <4,4>, <0,4>, <0,0>, <1,1>, <2,1>, <2,2>, <1,2>, <1,1> }");
  REQUIRE(s.polygons.size() == 1);
  REQUIRE(s.polygons[0].loops.size() == 2);
  CHECK(s.polygons[0].loops[0].size() == 4);
  CHECK(s.polygons[0].loops[1][0] == Vec3(1, 1, 0));
  // Unclosed: POV-Ray closes it and warns.
  s = load("polygon { 4, <0,0>, <1,0>, <1,1>, <0,1> }");
  REQUIRE(s.polygons[0].loops.size() == 1);
  CHECK(s.polygons[0].loops[0].size() == 4);
  auto warned = [&](const char* what) {
    for (const auto& w : s.warnings)
      if (w.find(what) != std::string::npos) return true;
    return false;
  };
  CHECK(warned("not closed"));
  // POV-Ray needs one plane: the shapes module's polygon refuses anything else, and so do we.
  CHECK_THROWS_WITH(load("polygon { 5, <0, 0, 0>, <1, 0, 0>, <1, 1, 0.1>, <0, 1, 0>, <0, 0, 0> }"),
                    Catch::Contains("polygon: "));
  s = load("polygon { 5, <0, 0, 0>, <1, 0, 0>, <1, 1, 0>, <0, 1, 0>, <0, 0, 0> scale 1e6 }");
  CHECK(s.polygons[0].geom.area() == Approx(1e12));
}

TEST_CASE("mesh and mesh2 with normals indices and textures", "[unit]") {
  Scene s = load(R"(
    #declare T = texture { pigment { rgb 1 } finish { diffuse 1 } }
    mesh {
      triangle { <0,0,0>, <1,0,0>, <0,1,0> texture { T } }
      smooth_triangle { <0,0,1>, <0,0,3>, <1,0,1>, z, <0,1,1>, z }
      pigment { rgb 0.5 }
      translate x
    })");
  REQUIRE(s.triangles.size() == 2);
  CHECK(s.triangles[0].geom.p1 == Vec3(2, 0, 0));
  CHECK(s.materials[s.triangles[0].material].albedo == Rgb(1.0f));
  CHECK(s.materials[s.triangles[1].material].albedo == Rgb(0.3f));
  CHECK(s.triangles[1].n[0] == Vec3(0, 0, 1));
  s = load(R"(
    mesh2 {
      vertex_vectors { 4, <0,0,0>, <1,0,0>, <1,1,0>, <0,1,0> }
      normal_vectors { 2, z, <0, 0, -2> }
      face_indices { 2, <0,1,2>, <0,2,3> }
      normal_indices { 2, <0,0,0>, <1,1,1> }
    })");
  REQUIRE(s.triangles.size() == 2);
  CHECK(s.triangles[1].geom.p2 == Vec3(0, 1, 0));
  CHECK(s.triangles[1].n[0] == Vec3(0, 0, -1));
  // Without normal_indices the vertex indices index the normals.
  s = load("mesh2 { vertex_vectors { 3, 0, x, y } normal_vectors { 3, z, z, -z } face_indices { 1, <2, 1, 0> } }");
  CHECK(s.triangles[0].n[0] == Vec3(0, 0, -1));
}

TEST_CASE("a mesh's plain vectors read exactly as the same expressions", "[unit]") {
  // Plain vectors <x, y, z> are read straight from the text (the lexer's fast path); the same
  // numbers written as expressions go through tokens and expression trees. Both must give the same
  // bits, and a vector that goes on as an expression (.y, * 2, + x) must not be cut short.
  const char* const kNumbers[] = {"1",     "-2.5",     ".25",      "+3",        "1.",
                                  "-0",    "1e5",      "-2E-3",    "7.25e+2",   "0.1",
                                  "1.17549435e-38", "0.30000000000000004", "123456789.123456789"};
  std::string plain, wrapped;
  const int n = static_cast<int>(std::size(kNumbers));
  for (int i = 0; i < n; ++i) {
    const std::string a = kNumbers[i], b = kNumbers[(i + 5) % n], c = kNumbers[(i + 9) % n];
    plain += ", <" + a + ",  " + b + "\n , " + c + ">";
    wrapped += ", <(" + a + "), (" + b + "), (" + c + ")>";
  }
  auto mesh = [&](const std::string& vertices) {
    std::string faces;
    for (int i = 0; i + 2 < n; ++i)
      faces += ", <" + std::to_string(i) + ", " + std::to_string(i + 1) + ", " + std::to_string(i + 2) + ">";
    return load("mesh2 { vertex_vectors { " + std::to_string(n) + vertices + " } face_indices { " +
                std::to_string(n - 2) + faces + " } }");
  };
  const Scene a = mesh(plain), b = mesh(wrapped);
  REQUIRE(a.triangles.size() == size_t(n - 2));
  REQUIRE(b.triangles.size() == a.triangles.size());
  for (size_t i = 0; i < a.triangles.size(); ++i) {
    CHECK(a.triangles[i].geom.p0 == b.triangles[i].geom.p0);
    CHECK(a.triangles[i].geom.p1 == b.triangles[i].geom.p1);
    CHECK(a.triangles[i].geom.p2 == b.triangles[i].geom.p2);
  }
  CHECK(a.triangles[0].geom.p0 == Vec3(1.0f, 0.0f, 0.1f));
  // Vectors that continue as expressions.
  const Scene c = load("mesh2 { vertex_vectors { 3, <1, 2, 3>.y, <1, 0, 0> * 2, <0, 1, 0> + <0, 0, 1> }"
                       " face_indices { 1, <0, 1, 2> } }");
  REQUIRE(c.triangles.size() == 1);
  CHECK(c.triangles[0].geom.p0 == Vec3(2, 2, 2));
  CHECK(c.triangles[0].geom.p1 == Vec3(2, 0, 0));
  CHECK(c.triangles[0].geom.p2 == Vec3(0, 1, 1));
}

// Under AddressSanitizer every allocation carries redzones and a quarantine: the peak says nothing
// about the parser's own memory, so the check runs only in ordinary builds.
#if !defined(__SANITIZE_ADDRESS__)
TEST_CASE("a large mesh2 loads in at most 300 bytes per triangle", "[unit]") {
  // A grid of 100,000 triangles with shared vertices written as a modelling tool writes them. Each
  // load runs in a forked child, so that its peak resident set (wait4) is its own, and the peak of
  // a one-triangle scene is subtracted; a parse that keeps a token or a node per number needs
  // several times the bound.
  const int nx = 224, ny = 224;  // 2 nx ny = 100,352 triangles
  std::string mesh = "mesh2 { vertex_vectors { " + std::to_string((nx + 1) * (ny + 1));
  char buf[96];
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = double(i) / nx, z = double(j) / ny;
      std::snprintf(buf, sizeof buf, ",\n <%.9g, %.9g, %.9g>", x, 0.05 * std::sin(12.9898 * x + 78.233 * z), z);
      mesh += buf;
    }
  mesh += " } face_indices { " + std::to_string(2 * nx * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      std::snprintf(buf, sizeof buf, ",\n <%d, %d, %d>, <%d, %d, %d>", a, b, d, a, d, c);
      mesh += buf;
    }
  mesh += " } pigment { rgb 0.8 } }\n";
  const std::string single = "triangle { <0, 0, 0>, <1, 0, 0>, <0, 0, 1> pigment { rgb 0.8 } }\n";
  auto peak_bytes = [](const std::string& text, size_t triangles) {
    const pid_t pid = fork();
    if (pid == 0) {
      int code = 3;
      try {
        code = load_scene_from_string(text, "mesh.pov").triangles.size() == triangles ? 0 : 1;
      } catch (...) {
      }
      _exit(code);
    }
    int status = 0;
    rusage u{};
    REQUIRE(wait4(pid, &status, 0, &u) == pid);
    REQUIRE(WIFEXITED(status));
    REQUIRE(WEXITSTATUS(status) == 0);
    return double(u.ru_maxrss) * 1024.0;
  };
  const size_t triangles = size_t(2 * nx * ny);
  const double base = peak_bytes(single, 1), loaded = peak_bytes(mesh, triangles);
  const double per_triangle = (loaded - base) / double(triangles);
  INFO("peak " << loaded / (1 << 20) << " MiB, one triangle " << base / (1 << 20) << " MiB: " << per_triangle
               << " bytes per triangle");
  CHECK(per_triangle <= 300.0);
}
#endif

TEST_CASE("a scene file over the size limit is refused with the option that lifts it", "[unit]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_TEST_OUTPUT_DIR) / "scene_parser";
  std::filesystem::create_directories(dir);
  const std::filesystem::path big = dir / "big.pov";
  {
    std::ofstream out(big);
    out << "sphere { 0, 1 }\n";
    const std::string line(1023, ' ');
    for (int i = 0; i < 1100; ++i) out << "//" << line << "\n";  // a little over 1 MiB
  }
  LoadOptions small;
  small.max_file_mib = 1;
  try {
    load_scene(big.string(), small);
    FAIL("a 1.1 MiB file passed a limit of 1 MiB");
  } catch (const SceneError& e) {
    CHECK(std::string(e.what()).find("larger than the limit of 1 MiB") != std::string::npos);
    CHECK(std::string(e.what()).find("--max-scene-size") != std::string::npos);
  }
  LoadOptions enough;
  enough.max_file_mib = 2;
  CHECK(load_scene(big.string(), enough).spheres.size() == 1);
}

TEST_CASE("camera defaults angle and look_at follow POV-Ray", "[unit]") {
  CameraDesc c = load("camera { }").camera;
  CHECK(c.location == Vec3(0));
  CHECK(c.direction == Vec3(0, 0, 1));
  CHECK(c.right == Vec3(1.33f, 0, 0));
  CHECK(c.up == Vec3(0, 1, 0));
  CHECK(c.focal_distance == 1.0f);  // |direction| when focal_point is omitted
  CHECK_FALSE(c.has_lens());
  // angle: the full horizontal field of view; |direction| = |right| / (2 tan(angle/2)).
  c = load("camera { right x angle 90 }").camera;
  CHECK(c.direction.z == Approx(0.5f));
  // look_at: right = cross(sky, forward); the camera at +x looking at the origin equals the default
  // camera turned by rotate -90*y (the transform path, independent of the look_at rule).
  CameraDesc a = load("camera { location <5, 0, 0> look_at 0 }").camera;
  CameraDesc b = load("camera { location <0, 0, -5> rotate -90*y }").camera;
  CHECK(near(a.location, b.location));
  CHECK(near(a.direction, b.direction));
  CHECK(near(a.right, b.right));
  CHECK(near(a.up, b.up));
  CHECK(near(a.right, Vec3(0, 0, 1.33f)));
  // A negative right (written handedness) keeps its sign through look_at.
  c = load("camera { location <0, 0, -5> right -x look_at 0 }").camera;
  CHECK(near(c.right, Vec3(-1, 0, 0)));
  // Tilted view: up = cross(D, R), orthogonal to the view and lengths kept.
  c = load("camera { location <0, 3, -4> up 2*y look_at 0 }").camera;
  CHECK(glm::dot(c.up, c.direction) == Approx(0.0f).margin(1e-6));
  CHECK(glm::length(c.up) == Approx(2.0f));
  CHECK(near(glm::normalize(c.direction), Vec3(0, -0.6f, 0.8f)));
  // sky changes the roll.
  c = load("camera { location <0, 0, -5> sky x look_at 0 }").camera;
  CHECK(near(c.right, Vec3(0, -1.33f, 0)));
  // Focal distance is Euclidean |focal_point - location|; the aperture makes a lens.
  c = load("camera { location <0, 0, -5> look_at 0 aperture 0.8 focal_point <3, 0, -1> blur_samples 4, 16 }").camera;
  CHECK(c.focal_distance == Approx(5.0f));
  CHECK(c.has_lens());
  CHECK(c.lens_radius() == Approx(0.2f));
  CHECK(c.blur_samples == 16);
  CHECK(load("camera { orthographic location <0, 0, -1> }").camera.projection == CameraDesc::Projection::Orthographic);
  // The last camera is used, with a warning, and a declared camera can be reused and modified.
  Scene s = load("#declare C = camera { location <1, 2, 3> } camera { C translate x } camera { C }");
  CHECK(s.camera.location == Vec3(1, 2, 3));
  CHECK(load("#declare C = camera { location <1, 2, 3> } camera { C translate x }").camera.location == Vec3(2, 2, 3));
}

TEST_CASE("light_source kinds and modifiers", "[unit]") {
  Scene s = load(R"(
    light_source { <0, 5, 0>, rgb <1, 2, 3> fade_distance 2 fade_power 2 }
    light_source { <0, 5, 0>, 1 spotlight point_at 0 radius 20 falloff 40 tightness 3 }
    light_source { <0, 5, 0>, 1 parallel point_at 0 shadowless translate x }
    light_source { 0, 1 area_light <1, 0, 0>, <0, 0, 2>, 4, 2 jitter adaptive 1 circular area_illumination on }
  )");
  REQUIRE(s.pov_lights.size() == 4);
  const PovLight& p = s.pov_lights[0];
  CHECK(p.kind == PovLight::Kind::Point);
  CHECK(p.color == Rgb(1, 2, 3));
  CHECK(p.fade(2.0f) == Approx(1.0f));  // 2 / (1 + (d/FD)^P)
  CHECK(p.fade(0.0f) == Approx(2.0f));
  CHECK(p.fade(4.0f) == Approx(0.4f));
  const PovLight& spot = s.pov_lights[1];
  CHECK(spot.kind == PovLight::Kind::Spot);
  CHECK(spot.radius_deg == 20.0f);
  CHECK(spot.falloff_deg == 40.0f);
  CHECK(spot.tightness == 3.0f);
  CHECK(spot.spot(Vec3(0, -1, 0)) == Approx(1.0f));  // on the axis
  float c30 = std::cos(30.0f * kPi / 180.0f), s30 = std::sin(30.0f * kPi / 180.0f);
  float t = (c30 - std::cos(40.0f * kPi / 180.0f)) / (std::cos(20.0f * kPi / 180.0f) - std::cos(40.0f * kPi / 180.0f));
  CHECK(spot.spot(Vec3(s30, -c30, 0)) == Approx(std::pow(c30, 3.0f) * t * t * (3 - 2 * t)));
  CHECK(spot.spot(Vec3(std::sin(0.8f), -std::cos(0.8f), 0)) == 0.0f);  // 45.8 degrees: outside falloff
  CHECK(s.pov_lights[2].kind == PovLight::Kind::Parallel);
  CHECK(s.pov_lights[2].position == Vec3(1, 5, 0));
  CHECK(s.pov_lights[2].point_at == Vec3(1, 0, 0));  // transforms move point_at too
  CHECK(s.pov_lights[2].shadowless);
  const PovLight& a = s.pov_lights[3];
  CHECK(a.area);
  CHECK(a.size1 == 4);
  CHECK(a.size2 == 2);
  CHECK(a.jitter);
  CHECK(a.circular);
  CHECK(a.adaptive == 1);
  CHECK(a.area_illumination);
  // circular: the grid's corners (-1/2, -1/2) and (1/2, 1/2) move onto the inscribed disc, each
  // coordinate scaled by max(|g1|, |g2|) / |g| = 1/sqrt(2).
  const float c = 0.5f / std::sqrt(2.0f);
  const Vec3 far_away(0, 100, 0);
  CHECK(glm::length(a.lightlet(0, 0, 0, 0, far_away) - Vec3(-c, 0, -2 * c)) < 1e-6f);
  CHECK(glm::length(a.lightlet(3, 1, 0, 0, far_away) - Vec3(c, 0, 2 * c)) < 1e-6f);
  PovLight square = a;
  square.circular = false;
  CHECK(square.lightlet(0, 0, 0, 0, far_away) == Vec3(-0.5f, 0, -1));  // the grid reaches the corners
  CHECK(square.lightlet(3, 1, 0, 0, far_away) == Vec3(0.5f, 0, 1));
  CHECK(s.effects.area_lights);
  CHECK(s.effects.point_lights);
  // spotlight resets radius, falloff and tightness (parse.cpp), so order matters.
  s = load("light_source { 0, 1 radius 10 spotlight point_at y }");
  CHECK(s.pov_lights[0].radius_deg == 30.0f);
  CHECK(s.pov_lights[0].falloff_deg == 45.0f);
}

TEST_CASE("looks_like sits at the light and declared lights are reused", "[unit]") {
  Scene s = load(R"(
    #declare Tile = light_source { <0, 0, 0>, 1
      looks_like { sphere { 0, 0.25 pigment { rgb 1 } finish { emission 3 } } } }
    object { Tile translate <1, 4, 0> }
    object { Tile translate <-1, 4, 0> }
    light_source { Tile translate z }
  )");
  REQUIRE(s.pov_lights.size() == 3);
  CHECK(s.pov_lights[1].position == Vec3(-1, 4, 0));
  CHECK(s.pov_lights[2].position == Vec3(0, 0, 1));
  REQUIRE(s.spheres.size() == 3);
  CHECK(s.spheres[0].geom.center == Vec3(1, 4, 0));
  CHECK(s.spheres[0].no_shadow);
  CHECK(s.spheres[0].looks_like_of == 0);
  CHECK(s.spheres[1].looks_like_of == 1);
  CHECK(s.materials[s.spheres[0].material].emission == Rgb(3.0f));
  CHECK(s.emitters.size() == 3);
  CHECK(s.effects.emissive_surfaces);
}

TEST_CASE("ris.inc lights are native physical lights", "[unit]") {
  Scene s = load(R"(
    #include "ris.inc"
    RectLight(<0, 2, 0>, <0.5, 0, 0>, <0, 0, -0.25>, rgb <10, 20, 30>)
    SphereLight(<1, 1, 1>, 0.5, 4)
    PointLight(<0, 3, 0>, 7)
    object { RectLight(<0, 0, 0>, x, z, 1) translate y }
  )");
  REQUIRE(s.area_lights.size() == 3);
  const SceneAreaLight& r = s.area_lights[0];
  CHECK(r.kind == SceneAreaLight::Kind::Rect);
  CHECK(r.le == Rgb(10, 20, 30));
  CHECK(r.edge1 == Vec3(0.5f, 0, 0));
  REQUIRE(r.first >= 0);
  // Both triangles face cross(edge1, edge2) = (0, 0.125, 0) (here +y) and cover the parallelogram.
  for (int k = 0; k < 2; ++k) {
    const SceneTriangle& t = s.triangles.at(r.first + k);
    Vec3 n = glm::cross(t.geom.p1 - t.geom.p0, t.geom.p2 - t.geom.p0);
    CHECK(glm::dot(n, glm::cross(r.edge1, r.edge2)) > 0.0f);
    CHECK(glm::length(n) * 0.5f == Approx(0.0625f));
    CHECK(t.light == 0);
    const Material& m = s.materials[t.material];
    CHECK(m.emission == Rgb(10, 20, 30));
    CHECK(m.one_sided);
    CHECK(m.albedo == Rgb(0.0f));  // emitters reflect nothing
  }
  const SceneAreaLight& sp = s.area_lights[1];
  CHECK(sp.kind == SceneAreaLight::Kind::Sphere);
  CHECK(sp.radius == 0.5f);
  CHECK(s.spheres.at(sp.first).geom.center == Vec3(1, 1, 1));
  CHECK_FALSE(s.materials[s.spheres[sp.first].material].one_sided);
  REQUIRE(s.point_lights.size() == 1);
  CHECK(s.point_lights[0].intensity == Rgb(7.0f));
  CHECK(s.area_lights[2].center == Vec3(0, 1, 0));
  CHECK(s.effects.area_lights);
  CHECK(s.effects.point_lights);
  CHECK_FALSE(s.effects.emissive_surfaces);  // ris.inc geometry is a light, not an emissive surface
}

TEST_CASE("materials map POV-Ray finishes to the physical model", "[unit]") {
  Scene s = load(R"(
    #declare Glass = texture { pigment { rgbf 1 } finish { ambient 0 diffuse 0 reflection { 0, 1 fresnel on } conserve_energy } }
    sphere { 0, 1 }
    sphere { 0, 1 pigment { rgb 0.5 } }
    sphere { 0, 1 pigment { rgb 0.5 } finish { ambient 0.3 diffuse 0.9 phong 0.4 phong_size 25 } }
    sphere { 0, 1 pigment { rgb 1 } finish { diffuse 0 reflection 0.8 } }
    sphere { 0, 1 texture { Glass } interior { ior 1.5 } }
    sphere { 0, 1 pigment { rgb <1, 0.5, 0.25> } finish { diffuse 0 emission 4 } }
    sphere { 0, 1 pigment { rgb 1 } finish { diffuse albedo 0.5 brilliance 3 } }
  )");
  auto m = [&](int i) { return s.materials[s.spheres.at(i).material]; };
  CHECK(m(0).albedo == Rgb(0.0f));  // POV's default pigment is black
  CHECK(m(1).albedo == Rgb(0.3f));  // default diffuse 0.6
  CHECK(m(2).albedo == Rgb(0.45f));  // ambient ignored
  CHECK(m(2).phong_ks == 0.4f);
  CHECK(m(2).phong_n == 25.0f);
  CHECK(m(3).mirror == Rgb(0.8f));
  CHECK_FALSE(m(3).mirror_fresnel);
  CHECK(m(4).dielectric);
  CHECK(m(4).ior == 1.5f);
  CHECK(m(4).mirror_fresnel);
  CHECK(m(4).transmission == Rgb(1.0f));
  CHECK(m(5).emission == Rgb(4, 2, 1));
  CHECK(m(5).is_emitter());
  CHECK(m(6).albedo == Rgb(1.0f));  // diffuse albedo multiplies by (brilliance + 1) / 2
  CHECK(s.effects.glossy);
  CHECK(s.effects.specular);
  CHECK(s.effects.emissive_surfaces);
  // Declared pigments, finishes, interiors and copies of declared objects.
  s = load(R"(
    #declare P = pigment { rgbf <0.5, 0.5, 0.5, 0.5> }
    #declare F = finish { diffuse 1 phong 0.2 }
    #declare I = interior { ior 1.3 }
    #declare O = sphere { 0, 1 pigment { P } finish { F phong_size 9 } interior { I } }
    #declare Copy = O;
    object { Copy }
  )");
  REQUIRE(s.spheres.size() == 1);
  const Material& d = s.materials[s.spheres[0].material];
  CHECK(d.albedo == Rgb(0.25f));  // 0.5 x diffuse 1 x (1 - filter 0.5)
  CHECK(d.transmission == Rgb(0.25f));
  CHECK(d.ior == 1.3f);
  CHECK(d.phong_ks == 0.2f);
  CHECK(d.phong_n == 9.0f);
  // #default finish applies to textures that give none.
  s = load("#default { finish { diffuse 1 } } sphere { 0, 1 pigment { rgb 0.5 } }");
  CHECK(s.materials[s.spheres[0].material].albedo == Rgb(0.5f));
}

TEST_CASE("layered textures show the layers under a filtering or transmitting top", "[unit]") {
  // POV-Ray layers a second texture statement over the first: a layer of colour c, filter f and
  // transmit t shows c d (1 - f - t) plus (f c + t) x the albedo under it.
  Scene s = load("camera { location -5*z look_at 0 }\n"
                 "sphere { 0, 1 texture { pigment { rgb 0.2 } }\n  texture { pigment { rgbt <0.7, 0.7, 0.7, 0.5> } } }\n"
                 "#declare L = texture { pigment { rgb 1 } finish { diffuse 1 } }\n"
                 "  texture { pigment { checker rgbf <1, 0.5, 0, 1>, rgb 0.25 } finish { diffuse 1 } }\n"
                 "sphere { 3*x, 1 texture { L } }\n"
                 "sphere { 6*x, 1 texture { pigment { rgb 0.3 } } finish { diffuse 0.5 } }");
  const Material& a = s.materials[s.spheres[0].material];
  CHECK(a.albedo.g == Approx(0.7 * 0.6 * 0.5 + 0.5 * 0.2 * 0.6));  // POV-Ray's default diffuse 0.6
  CHECK_FALSE(a.dielectric);  // the layers are an opaque surface
  const Material& b = s.materials[s.spheres[1].material];
  REQUIRE(b.texture >= 0);
  // A sphere's centre does not move its texture: at x = 4.3 the checker's cell is even and filters
  // white through <1, 0.5, 0>; at x = 3.3 it is odd and opaque.
  const Rgb even = albedo_at(s.textures, b.texture, Vec3(4.3f, 0.3f, 0.3f));
  const Rgb odd = albedo_at(s.textures, b.texture, Vec3(3.3f, 0.3f, 0.3f));
  INFO("even " << even.r << " " << even.g << " " << even.b << ", odd " << odd.r << " " << odd.g << " " << odd.b);
  CHECK(even == Rgb(1.0f, 0.5f, 0.0f));
  CHECK(odd == Rgb(0.25f));
  CHECK(s.materials[s.spheres[2].material].albedo == Rgb(0.3f * 0.5f));
  for (const std::string& w : s.warnings) CHECK(w.find("layered") == std::string::npos);
  // The bottom layer has nothing under it to show: its transmit stays an error.
  CHECK_THROWS_WITH(load("sphere { 0, 1 texture { pigment { checker rgbt 1, rgb 0 } } texture { pigment { rgb 1 } } }"),
                    Catch::Contains("filter or transmit"));
}

TEST_CASE("global_settings are read or reported as ignored", "[unit]") {
  Scene s = load("#version 3.7; global_settings { assumed_gamma 1.0 max_trace_level 12 adc_bailout 0 "
                 "ambient_light 0 radiosity { count 300 brightness 1 } noise_generator 2 }");
  CHECK(s.max_trace_level == 12);
  CHECK(s.adc_bailout == 0.0f);
  int ignored = 0;
  for (const auto& w : s.warnings) ignored += w.find("ignored") != std::string::npos;
  CHECK(ignored == 3);  // ambient_light, radiosity, noise_generator
}

TEST_CASE("photons in global_settings and a light and an object are read and skipped with one warning", "[unit]") {
  Scene s = load("global_settings { photons { spacing 0.02 count 2000 gather 20, 100 media 100, 2 jitter 0.4 "
                 "max_trace_level 3 adc_bailout 0.01 save_file \"a.ph\" autostop 0 expand_thresholds 0.2, 40 "
                 "radius 1, 2, 3, 4 } }\n"
                 "light_source { <0, 5, 0> rgb 1 photons { refraction on reflection off area_light } }\n"
                 "sphere { 0, 1 photons { target 0.5 refraction on reflection on collect off pass_through } }\n"
                 "sphere { 2*x, 1 photons { target } }");
  CHECK(s.spheres.size() == 2);
  int photons = 0;
  for (const auto& w : s.warnings) photons += w.find("photons { } skipped") != std::string::npos;
  CHECK(photons == 1);
  // Each place has its own items, as in POV-Ray 3.7's parser.
  CHECK_THROWS_WITH(load("light_source { 0, 1 photons { target } }"), Catch::Contains("unknown photons item"));
  CHECK_THROWS_WITH(load("sphere { 0, 1 photons { spacing 0.1 } }"), Catch::Contains("unknown photons item"));
  CHECK_THROWS_WITH(load("global_settings { photons { refraction on } }"), Catch::Contains("unknown photons item"));
  CHECK_THROWS_WITH(load("global_settings { photons { gather 100, 20 } }"), Catch::Contains("must not exceed"));
  CHECK_THROWS_WITH(load("global_settings { photons { media 10, 0 } }"), Catch::Contains("must be positive"));
  CHECK_THROWS_WITH(load("sphere { 0, 1 photons { refraction } }"), Catch::Contains("1:36: error: expected an expression"));
}

TEST_CASE("no_reflection and double_illuminate are skipped with a warning and no_image is refused where placed", "[unit]") {
  Scene s = load("sphere { 0, 1 no_reflection double_illuminate on }\nsphere { 2*x, 1 no_reflection off no_image off }");
  CHECK(s.spheres.size() == 2);
  int no_reflection = 0, double_illuminate = 0;
  for (const auto& w : s.warnings) {
    no_reflection += w.find("no_reflection ignored") != std::string::npos;
    double_illuminate += w.find("double_illuminate ignored") != std::string::npos;
  }
  CHECK(no_reflection == 1);  // the second sphere's is off
  CHECK(double_illuminate == 1);
  CHECK_NOTHROW(load("#declare S = sphere { 0, 1 no_image }"));
  test::check_scene_error("#declare S = sphere { 0, 1 no_image }\nobject { S }", "no_image is outside the ris subset", 1, 28);
}

TEST_CASE("includes resolve beside the including file then in include dirs", "[unit]") {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "scene_include";
  fs::create_directories(dir / "lib");
  std::ofstream(dir / "inner.inc") << "#local L = 3;\n#declare R = L * 2;\n";
  std::ofstream(dir / "lib" / "shared.inc") << "#declare S = 5;\n";
  std::ofstream(dir / "main.pov") << "#include \"inner.inc\"\n#include \"shared.inc\"\nsphere { <R, S, 0>, 1 }\n";
  LoadOptions o;
  o.include_dirs.push_back((dir / "lib").string());
  Scene s = load_scene((dir / "main.pov").string(), o);
  CHECK(s.spheres.at(0).geom.center == Vec3(6, 5, 0));
  // #local stays inside its file.
  std::ofstream(dir / "leak.pov") << "#include \"inner.inc\"\nsphere { <L, 0, 0>, 1 }\n";
  CHECK_THROWS_WITH(load_scene((dir / "leak.pov").string(), o), Catch::Contains("undeclared identifier 'L'"));
}
