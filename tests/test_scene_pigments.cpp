// Pigment patterns (checker, hexagon, brick, gradient; the others in test_patterns.cpp) as albedo textures: each through the albedo a
// World hit carries (what every chapter shades with), at points whose entry is known, and as the
// mean over random points against the pattern's closed-form mean (a z-test on the estimator's own
// standard error). Patterns ris does not evaluate may be declared and are an error where used.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "common/world.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
// A scene of one horizontal plane y = 0 (diffuse 1) with this pigment; the albedo seen from above.
struct Floor {
  explicit Floor(const std::string& pigment, const std::string& modifiers = "")
      : scene(load_scene_from_string("plane { y, 0 pigment { " + pigment + " } finish { diffuse 1 } " + modifiers +
                                         " }",
                                     "p.pov")),
        world(scene, 1) {}
  Rgb albedo(float x, float z) const {
    Ray r;
    r.origin = Vec3(x, 1.0f, z);
    r.dir = Vec3(0.0f, -1.0f, 0.0f);
    SurfaceHit h;
    REQUIRE(world.intersect(r, &h));
    return h.material->albedo;
  }
  // The mean red albedo over n uniform points of [-L, L]^2, with its standard error.
  std::pair<double, double> mean_red(int n, float L, uint64_t seed) const {
    Pcg32 rng(seed, 1);
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) {
      const double v = albedo(L * (2 * rng.next_float() - 1), L * (2 * rng.next_float() - 1)).r;
      sum += v;
      sum2 += v * v;
    }
    const double mean = sum / n;
    return {mean, std::sqrt(std::max(0.0, sum2 / n - mean * mean) / (n - 1))};
  }
  Scene scene;
  World world;
};

// |mean - expected| within 4 standard errors (and the error is not zero: the pattern varies).
void check_mean(const Floor& f, double expected, float L = 40.0f) {
  const auto [mean, se] = f.mean_red(4000, L, 7);
  INFO("mean " << mean << " +- " << se << ", expected " << expected);
  CHECK(se > 0.0);
  CHECK(std::abs(mean - expected) < 4.0 * se);
}
}  // namespace

TEST_CASE("checker alternates unit cubes and averages its two colours", "[unit]") {
  const Floor f("checker rgb <1, 0, 0>, rgb <0, 0, 1>");
  CHECK(f.albedo(0.5f, 0.5f) == Rgb(1, 0, 0));  // floor sum 0: even, the first colour
  CHECK(f.albedo(1.5f, 0.5f) == Rgb(0, 0, 1));
  CHECK(f.albedo(-0.5f, 0.5f) == Rgb(0, 0, 1));
  CHECK(f.albedo(-0.5f, -0.5f) == Rgb(1, 0, 0));
  check_mean(f, 0.5);
  // The material keeps the mean; the hit the local albedo; the effects list says textures.
  CHECK(f.scene.materials.at(1).albedo == Rgb(0.5f, 0, 0.5f));
  const auto names = f.scene.effects.names();
  CHECK(std::find(names.begin(), names.end(), "textures") != names.end());
}

TEST_CASE("a pattern moves with its own transforms and with its object", "[unit]") {
  const Floor scaled("checker rgb 1, rgb 0 scale 2");
  CHECK(scaled.albedo(1.5f, 0.5f).r == 1.0f);  // the first cell is now [0, 2)
  CHECK(scaled.albedo(2.5f, 0.5f).r == 0.0f);
  const Floor moved("checker rgb 1, rgb 0", "translate x");
  CHECK(moved.albedo(1.5f, 0.5f).r == 1.0f);  // the object (and its pattern) moved by one cell
  // The finish's diffuse scales every entry; a texture's own transform moves its pigment.
  const Scene s = load_scene_from_string(
      "plane { y, 0 texture { pigment { checker rgb 1, rgb 0.5 } finish { diffuse 0.5 } translate x } }", "p.pov");
  World w(s, 1);
  Ray r;
  r.origin = Vec3(1.5f, 1.0f, 0.5f);
  r.dir = Vec3(0, -1, 0);
  SurfaceHit h;
  REQUIRE(w.intersect(r, &h));
  CHECK(h.material->albedo == Rgb(0.5f));
}

TEST_CASE("gradient looks its colour map up linearly and repeats", "[unit]") {
  const Floor f("gradient x color_map { [0 rgb 0] [1 rgb 1] }");
  CHECK(f.albedo(0.25f, 3.0f).r == Approx(0.25f));
  CHECK(f.albedo(2.75f, -1.0f).r == Approx(0.75f));
  CHECK(f.albedo(-0.25f, 0.0f).r == Approx(0.75f));  // frac(-0.25) = 0.75
  check_mean(f, 0.5);
  // Constant outside the keys: [0.5, 1) is white; the mean is the map's integral, 1/8 + 1/2.
  const Floor g("gradient z color_map { [0.25 rgb 0] [0.5 rgb 1] }");
  CHECK(g.albedo(0.0f, 0.1f).r == 0.0f);
  CHECK(g.albedo(0.0f, 0.8f).r == 1.0f);
  CHECK(g.scene.materials.at(1).albedo.r == Approx(0.625f));
  check_mean(g, 0.625);
  // POV-Ray's old entry form [a b color C1 color C2] and a declared map.
  const Floor old("gradient x color_map { [0 1 color rgb 0 color rgb 1] }");
  CHECK(old.albedo(0.5f, 0.0f).r == Approx(0.5f));
  const Scene d = load_scene_from_string(
      "#declare M = color_map { [0 rgb 1] [1 rgb 0] } plane { y, 0 pigment { gradient x color_map { M } } }", "p.pov");
  CHECK(d.materials.at(1).albedo.r == Approx(0.3f));  // mean 0.5 x diffuse 0.6
}

TEST_CASE("brick is mortar between offset rows of bricks", "[unit]") {
  // Bricks 8 x 3 x 4.5 with mortar 0.5: the brick's share of space (1 - 0.5/8)(1 - 0.5/3)(1 - 0.5/4.5).
  const double share = (1 - 0.5 / 8) * (1 - 0.5 / 3) * (1 - 0.5 / 4.5);
  const Scene s = load_scene_from_string("plane { z, 2 pigment { brick rgb 0, rgb 1 } finish { diffuse 1 } }", "p.pov");
  CHECK(s.materials.at(1).albedo.r == Approx(share));
  // The wall z = 2 seen along +z: a brick at (1, 1.5), mortar at (-0.2, 1.5) (POV-Ray offsets the
  // point by mortar + 1e-3, so the joint lies at x in (-0.501, -0.001]) and between rows at y = 2.4.
  World w(s, 1);
  auto at = [&](float x, float y) {
    Ray r;
    r.origin = Vec3(x, y, 0.0f);
    r.dir = Vec3(0, 0, 1);
    SurfaceHit h;
    REQUIRE(w.intersect(r, &h));
    return h.material->albedo.r;
  };
  CHECK(at(1.0f, 1.5f) == 1.0f);
  CHECK(at(-0.2f, 1.5f) == 0.0f);
  CHECK(at(1.0f, 2.6f) == 0.0f);
  // The share of space over uniform points of a box many bricks wide (the texture itself).
  Pcg32 rng(3, 1);
  double sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i)
    sum += albedo_at(s.textures, s.materials.at(1).texture,
                     Vec3(96 * rng.next_float() - 48, 36 * rng.next_float() - 18, 54 * rng.next_float() - 27)).r;
  const double mean = sum / n, se = std::sqrt(mean * (1 - mean) / (n - 1));  // a Bernoulli mean
  INFO("mean " << mean << " +- " << se << ", expected " << share);
  CHECK(std::abs(mean - share) < 4 * se);
}

TEST_CASE("hexagon tiles x-z with three colours no two neighbours share", "[unit]") {
  const Floor f("hexagon rgb 1, rgb 0.5, rgb 0");
  CHECK(f.albedo(0.0f, 0.0f).r == 1.0f);  // the hexagon at the origin has the first colour
  CHECK(f.albedo(0.9f, 0.0f).r == 1.0f);  // a vertex is at distance 1 along x
  CHECK(f.albedo(0.0f, 0.8f).r == 1.0f);  // the flat side at sqrt(3)/2 along z
  CHECK(f.albedo(0.0f, 0.95f).r != 1.0f);
  // Across each of the six sides the colour changes.
  for (int k = 0; k < 6; ++k) {
    const float a = static_cast<float>(kPi / 6 + k * kPi / 3);
    CHECK(f.albedo(1.2f * std::cos(a), 1.2f * std::sin(a)).r != 1.0f);
  }
  check_mean(f, 0.5);
}

TEST_CASE("patterns ris does not evaluate may be declared and are an error where used", "[unit]") {
  CHECK_NOTHROW(load_scene_from_string("#declare P = pigment { cells turbulence 1 color_map { [0 rgb 1] [1 rgb 0] } }\n"
                                       "sphere { 0, 1 }",
                                       "p.pov"));
  test::check_scene_error("#declare P = pigment { cells color_map { [0 rgb 1] [1 rgb 0] } }\n"
                          "sphere { 0, 1 pigment { P } }",
                          "pigment pattern 'cells' is outside the ris subset", 1, 24);
  test::check_scene_error("plane { y, 0 pigment { checker pigment { cells }, rgb 1 } }", "'cells'", 1, 42);
  test::check_scene_error("plane { y, 0 pigment { checker rgb 1 rgbt <1, 1, 1, 0.5> } }", "filter or transmit", 1, 1);
  test::check_scene_error("plane { y, 0 pigment { checker rgb 1 rgb 0 } finish { emission 1 } }", "emitting finish", 1, 1);
  test::check_scene_error("plane { y, 0 pigment { hexagon rgb 1, rgb 0 } }", "hexagon takes 3 colours", 1, 24);
  test::check_scene_error("plane { y, 0 pigment { gradient 0 color_map { [0 rgb 1] } } }", "must not be zero", 1, 33);
  test::check_scene_error("plane { y, 0 pigment { checker rgb 1 rgb 0 } translate x * clock }", "moving object", 1, 1);
}

TEST_CASE("a sky_sphere pattern is the environment's radiance by direction", "[unit]") {
  // gradient y with the map 0 -> black, 1 -> rgb <1, 0.5, 0.25>: frac(d.y) of it; a direction
  // below the horizon (d.y < 0) wraps around to 1 + d.y, as POV-Ray's gradient does.
  const std::string sky = "sky_sphere { pigment { gradient y color_map { [0 rgb 0] [1 rgb <1, 0.5, 0.25>] } } }";
  Scene s = load_scene_from_string(sky + " sphere { 0, 1 }", "sky.pov");
  REQUIRE(s.environment_texture >= 0);
  CHECK(s.effects.environment);
  for (float e : {0.1f, 0.5f, 0.9f}) {
    const Vec3 d = glm::normalize(Vec3(std::sqrt(1.0f - e * e), e, 0.0f));
    const Rgb L = s.environment_radiance(d);
    CHECK(L.r == Approx(d.y).epsilon(1e-5));
    CHECK(L.g == Approx(0.5f * d.y).epsilon(1e-5));
    CHECK(s.environment_radiance(Vec3(d.x, -d.y, 0.0f)).r == Approx(1.0f - d.y).epsilon(1e-5));
  }
  // Turned by the sky's rotate: the gradient runs along x instead.
  Scene turned = load_scene_from_string(
      "sky_sphere { pigment { gradient y color_map { [0 rgb 0] [1 rgb 1] } } rotate -90 * z } sphere { 0, 1 }", "sky.pov");
  CHECK(turned.environment_radiance(Vec3(0.0f, 1.0f, 0.0f)).r == Approx(0.0f).margin(1e-5));
  CHECK(turned.environment_radiance(glm::normalize(Vec3(0.5f, 1.0f, 0.0f))).r ==
        Approx(glm::normalize(Vec3(0.5f, 1.0f, 0.0f)).x).epsilon(1e-4));
  // Declared and placed by name; a constant sky is a constant.
  Scene declared = load_scene_from_string("#declare S = " + sky + " sky_sphere { S } sphere { 0, 1 }", "sky.pov");
  CHECK(declared.environment_radiance(Vec3(0.0f, 0.5f, std::sqrt(0.75f))).r == Approx(0.5f).epsilon(1e-5));
  Scene flat = load_scene_from_string("sky_sphere { pigment { rgb <0.2, 0.3, 0.4> } } sphere { 0, 1 }", "sky.pov");
  CHECK(flat.environment_texture == -1);
  CHECK(flat.environment_radiance(Vec3(0.0f, -1.0f, 0.0f)).b == Approx(0.4f));
}

TEST_CASE("fog and text objects are left out with one warning each", "[unit]") {
  Scene s = load_scene_from_string(
      "#declare F = fog { distance 10 color rgb 1 }\nfog { F }\nfog { distance 3 color rgb 0.5 }\n"
      "text { ttf \"timrom.ttf\" \"ris\" 1, 0 translate x }\nunion { sphere { 0, 1 } text { ttf \"a.ttf\" \"b\" 1, 0 } }",
      "fog.pov");
  CHECK(s.spheres.size() == 1);
  CHECK(s.triangles.empty());
  int fog = 0, text = 0;
  for (const std::string& w : s.warnings) {
    fog += w.find("fog is left out") != std::string::npos;
    text += w.find("text objects are left out") != std::string::npos;
  }
  CHECK(fog == 1);
  CHECK(text == 1);
}

TEST_CASE("a texture checker alternates its two textures' albedos", "[unit]") {
  // Each cell shows its texture's pigment x its own diffuse; the lobes are the first texture's,
  // with one warning when the second's finish differs.
  const Scene s = load_scene_from_string(
      "plane { y, 0 texture { checker texture { pigment { rgb 1 } finish { diffuse 0.8 } }\n"
      "  texture { pigment { rgb 0.5 } finish { diffuse 0.4 phong 0.5 } } translate x } }",
      "p.pov");
  const Material& m = s.materials.at(1);
  REQUIRE(m.texture >= 0);
  CHECK(albedo_at(s.textures, m.texture, Vec3(1.5f, 0.0f, 0.5f)).r == Approx(0.8f));       // cell 0 (moved by x)
  CHECK(albedo_at(s.textures, m.texture, Vec3(0.5f, 0.0f, 0.5f)).r == Approx(0.5f * 0.4f));  // cell 1
  CHECK(m.albedo.r == Approx(0.5f * (0.8f + 0.2f)));
  CHECK(m.phong_ks == 0.0f);
  int warned = 0;
  for (const std::string& w : s.warnings) warned += w.find("texture checker") != std::string::npos;
  CHECK(warned == 1);
}
