// POV-Ray's continuous patterns (common/scene/patterns/): values against POV-Ray 3.7's own at four
// points (docs/povray-patterns.md § 8: `function { pattern { ... } }` printed by #debug),
// through the scene loader and the albedo a texture gives (a black-to-white map, diffuse 1); the
// noise's range and continuity; closed forms of the geometric patterns; average's weighted mean.
#include <catch2/catch.hpp>

#include <cmath>

#include "common/rng.hpp"
#include "common/scene/loader.hpp"
#include "common/scene/patterns/noise.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
// The red albedo of `pigment` at p: the pattern's value where the map is the identity on [0, 1].
struct Textured {
  explicit Textured(const std::string& pigment, const std::string& map = "color_map { [0 rgb 0] [1 rgb 1] }")
      : scene(load_scene_from_string("plane { y, 0 pigment { " + pigment + " " + map + " } finish { diffuse 1 } }",
                                     "p.pov")) {}
  float at(const DVec3& p) const { return albedo_at(scene.textures, scene.materials.at(1).texture, Vec3(p)).r; }
  Scene scene;
};

const DVec3 kPoints[4] = {{0.3, 0.7, 0.1}, {-1.25, 2.5, -3.75}, {10.1, -0.2, 5.5}, {0.5, 0.5, 0.5}};

using Cases = std::vector<std::pair<std::string, std::array<double, 4>>>;
// Each pigment's value at the four points against POV-Ray's. The hit point is a float (10.1 is off
// by 4e-7): with turbulence the value moves by 2e-6, so 1e-5 bounds the difference.
void check_values(const Cases& cases, const DVec3 (&points)[4]) {
  for (const auto& [pigment, expected] : cases) {
    const Textured t(pigment);
    for (int i = 0; i < 4; ++i) {
      INFO(pigment << " at point " << i);
      CHECK(t.at(points[i]) == Approx(expected[i]).margin(1e-5));
    }
  }
}
}  // namespace

TEST_CASE("every continuous pattern gives POV-Ray's value at its check points", "[unit]") {
  const Cases cases = {
      {"bozo", {0.395001395, 0.565737269, 0.552333827, 0.473142170}},
      {"granite", {0.719502259, 0.246541710, 0.532434169, 0.730187856}},
      {"wrinkles", {0.461333204, 0.554431617, 0.592783661, 0.570481056}},
      {"wood turbulence 0.3", {0.669563264, 0.955034581, 0.938976991, 0.554771077}},
      {"marble turbulence 0.7", {0.125730086, 0.959033410, 0.159692304, 0.584153293}},
      {"agate", {0.985841296, 0.976414330, 0.372862212, 0.645019985}},
      {"bozo turbulence <0.5, 0.3, 0.2> octaves 4 omega 0.6 lambda 2.5", {0.354758382, 0.542406904, 0.550847096, 0.446367429}},
      {"bozo noise_generator 1", {0.253942565, 0.602485681, 0.575123666, 0.413460471}},
      {"bozo noise_generator 3", {0.507016503, 0.565691938, 0.831559743, 0.672103844}},
      {"ripples", {0.280421520, 0.445632764, 0.557551792, 0.225789603}},
      {"waves", {0.681625912, 0.410510632, 0.337411891, 0.649705146}},
      {"spiral1 3", {0.336471446, 0.467079203, 0.684732981, 0.664173562}},
      {"spiral2 2 turbulence 0.2", {0.153189382, 0.459022339, 0.025758393, 0.218735681}},
      {"dents", {0.061630528, 0.181069111, 0.168501948, 0.105919269}},
      {"leopard", {0.120078723, 0.005429177, 0.259855361, 0.229848847}},
      {"radial frequency 3 phase 0.2 sine_wave", {0.643549481, 0.803002860, 0.381417347, 0.054468221}},
      {"onion scallop_wave", {0.665743325, 0.849221425, 0.999976683, 0.408576233}},
      {"planar cubic_wave", {0.216000000, 0.000000000, 0.896000000, 0.500000000}},
      {"granite turbulence 0.4 noise_generator 1", {0.203630075, 0.448071221, 0.455881557, 0.449001954}},
      {"wood", {0.476845379, 0.409870056, 0.203760008, 0.585786438}},
      {"gradient <1, 2, 0> poly_wave 2", {0.578000000, 0.458398034, 0.114224989, 0.450000000}},
      {"crackle", {0.157559539, 0.292647850, 0.229587273, 0.540541911}},
      {"crackle form <1, 0, 0>", {0.551982776, 0.291185946, 0.327453339, 0.263630205}},
      {"crackle metric 1", {0.243861090, 0.412479790, 0.418396124, 0.739729359}},
      {"crackle metric 3 offset 0.2", {0.135726123, 0.234431479, 0.164212368, 0.446697671}},
      {"crackle solid", {0.432515687, 0.594811726, 0.478974096, 0.432515687}},
      {"crackle offset 0.3 form <0.5, 0.5, 0.3>", {0.982002799, 0.836178449, 0.832351389, 0.917515280}},
      {"crackle turbulence 0.3", {0.245600448, 0.282855920, 0.164032684, 0.491264189}},
  };
  check_values(cases, kPoints);
}

TEST_CASE("crackle finds the nearest points two cells away as POV-Ray does", "[unit]") {
  // Points (exact in float) whose nearest or second nearest cell point lies in a cell two steps
  // away along an axis: the 27 adjacent cells alone would give 0.5895, 0.2287 and 0.0969 (found by
  // a scan of 2e6 points against a copy that searches those alone). POV-Ray 3.7.0's values.
  const Textured t("crackle");
  CHECK(t.at({8.03125, -4.75, 9.578125}) == Approx(0.577117532).margin(1e-6));
  CHECK(t.at({-3.890625, 11.046875, -9.109375}) == Approx(0.200576817).margin(1e-6));
  CHECK(t.at({-18.890625, -9.953125, 3.984375}) == Approx(0.084006237).margin(1e-6));
  // Far out (a pattern space scaled by 1e-30) the cell index is held where an int holds it.
  const float far = Textured("crackle scale 1e-30").at({0.5, -0.25, 2});
  CHECK((far >= 0.0f && far <= 1.0f));
}

TEST_CASE("mandel gives POV-Ray's value inside and outside the set for each type", "[unit]") {
  // Points inside the set, near its boundary and outside it (c = x + i y); the values printed by
  // POV-Ray 3.7.0 (docs/povray-patterns.md § 8) with its exterior and interior types and factors.
  // The exterior point is exact in float (the hit point is one): the escape value is sensitive to c.
  const DVec3 points[4] = {{-0.5, 0.1, 0.2}, {0.26, 0.5, -1}, {-0.75, 0.12, 3}, {0.3125, 0.625, 0}};
  const Cases cases = {
      {"mandel 25", {1.0, 1.0, 1.0, 0.32}},
      {"mandel 50 interior 1, 1 exterior 2, 0.3", {0.260000000, 0.117561280, 0.898481105, 0.057114030}},
      {"mandel 40 interior 2, 0.5 exterior 6, 0.2", {0.816029798, 0.113138040, 0.597397833, 0.570429549}},
      {"mandel 60 interior 6, 2 exterior 1, 5", {0.142016632, 0.489651289, 0.416666667, 0.133333333}},
      {"mandel 60 interior 3, 1 exterior 2, 1", {0.057607714, 0.467807888, 0.661603682, 0.190380100}},
      {"mandel 100 interior 4, 1 exterior 0, 0.25", {0.135379337, 0.053171085, 0.25, 0.25}},
      {"mandel 100 interior 5, 3 exterior 3, 0.1", {0.009955946, 0.656576884, 0.703224122, 0.284578674}},
      {"mandel 100 interior 0, 0.7 exterior 4, 0.1", {0.7, 0.7, 0.011451207, 0.003624458}},
      {"mandel 100 exterior 5, 0.1", {1.0, 1.0, 0.880759220, 0.809850218}},
  };
  check_values(cases, points);
  test::check_scene_error("plane { y, 0 pigment { mandel 10 exterior 7, 1 } }", "exterior type must be", 1, 43);
  test::check_scene_error("plane { y, 0 pigment { mandel 10 exponent 3 } }", "exponents other than 2", 1, 43);
  test::check_scene_error("plane { y, 0 pigment { crackle metric 0 } }", "metric must be positive", 1, 39);
}

TEST_CASE("noise stays between 0 and 1 and is continuous and is POV-Ray's lattice", "[unit]") {
  using patterns::NoiseGenerator;
  Pcg32 rng(11, 3);
  double lo = 1, hi = 0, sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const DVec3 p(200 * rng.next_float() - 100, 200 * rng.next_float() - 100, 200 * rng.next_float() - 100);
    const double v = patterns::noise(p, NoiseGenerator::RangeCorrected);
    lo = std::min(lo, v), hi = std::max(hi, v), sum += v;
    // Lipschitz: a step of 1e-6 changes the noise by far less than 1e-4 (no jump at cell faces).
    CHECK(std::abs(patterns::noise(p + DVec3(1e-6, -1e-6, 1e-6), NoiseGenerator::RangeCorrected) - v) < 1e-4);
  }
  CHECK(lo >= 0.0);
  CHECK(hi <= 1.0);
  CHECK(hi - lo > 0.7);  // the noise spans most of its range
  INFO("mean " << sum / n);
  CHECK(std::abs(sum / n - 0.5) < 0.05);
  // At a lattice point every corner's weight but one is 0: the value is that corner's constant term.
  // Integer points across the origin (POV-Ray's floor for negative x, the offset of 10000) agree
  // with POV-Ray's.
  CHECK(Textured("bozo").at(DVec3(0, 0, 0)) == Approx(0.298322439).margin(2e-6));
  CHECK(Textured("bozo").at(DVec3(-1, 2, -3)) == Approx(0.587997699).margin(2e-6));
}

TEST_CASE("geometric patterns take their closed forms", "[unit]") {
  const Textured planar("planar"), onion("onion"), radial("radial"), leopard("leopard"), gradient("gradient y");
  CHECK(planar.at({0, 0.25, 0}) == Approx(0.75));   // 1 - |y|
  CHECK(planar.at({5, -0.5, 2}) == Approx(0.5));
  CHECK(planar.at({0, 1.5, 0}) == 0.0f);            // 0 beyond |y| = 1
  CHECK(onion.at({0.6, 0, 0.8}) == Approx(0.0).margin(1e-6));  // |p| = 1: frac 0
  CHECK(onion.at({0, 1.5, 0}) == Approx(0.5));
  CHECK(radial.at({0, 0, 1}) == Approx(0.75));      // 0.25 + (atan2(x, z) + pi) / 2 pi
  CHECK(radial.at({1, 0, 0}) == Approx(1.0));     // 1.0 stays: POV-Ray wraps modulo 1.00001
  CHECK(radial.at({0, 0, -1}) == Approx(0.25).margin(1e-4));  // 1.25 wraps to 0.24999
  CHECK(radial.at({-1, 0, 0}) == Approx(0.5));
  const double s = std::sin(1.0);
  CHECK(leopard.at({1, 1, 1}) == Approx(s * s));    // ((sin x + sin y + sin z) / 3)^2
  CHECK(gradient.at({0, 2.25, 0}) == Approx(0.25));
  // The waves: frequency 2 and phase 0.25 of a ramp, then the shapes.
  CHECK(Textured("gradient x frequency 2 phase 0.25").at({0.2, 0, 0}) == Approx(0.65));
  CHECK(Textured("gradient x triangle_wave").at({0.8, 0, 0}) == Approx(0.4));
  CHECK(Textured("gradient x sine_wave").at({0.25, 0, 0}) == Approx(1.0));
  CHECK(Textured("gradient x cubic_wave").at({0.25, 0, 0}) == Approx(0.15625));
  CHECK(Textured("gradient x scallop_wave").at({0.5, 0, 0}) == Approx(std::sin(kPiD / 2)));
  CHECK(Textured("gradient x poly_wave 3").at({0.5, 0, 0}) == Approx(0.125));
}

TEST_CASE("a pattern without a colour map takes POV-Ray's default map", "[unit]") {
  // bozo: white below 0.4, green to 0.6, blue to 0.8, red above; wood: two browns at 0.6.
  const Textured bozo("bozo", "");
  CHECK(bozo.at(kPoints[0]) == Approx(1.0));       // 0.395 < 0.4: white
  const Textured wood("wood", "");
  CHECK(wood.at({0, 0.2, 0}) == Approx(0.666));    // triangle wave of 0.2: 0.4, the first brown
  CHECK(wood.at({0, 0.4, 0}) == Approx(0.4));      // 0.8: the second
  CHECK(Textured("gradient x", "").at({0.3, 0, 0}) == Approx(0.3));  // black to white
}

TEST_CASE("a map with decreasing keys is searched as POV-Ray searches it", "[unit]") {
  // The first key >= v ends the search: 0.92 lies between 0 and 0.95; 0.97 between 0.9 and 1.
  const Textured t("gradient x", "color_map { [0 rgb 0] [0.95 rgb 1] [0.9 rgb 0.5] [1 rgb 0] }");
  CHECK(t.at({0.92, 0, 0}) == Approx(0.92 / 0.95));
  CHECK(t.at({0.97, 0, 0}) == Approx(0.5 - 0.5 * 0.7));
  CHECK(t.at({0.95, 0, 0}) == Approx(1.0));  // on a key: that entry
}

TEST_CASE("average is the weighted mean of its pigments", "[unit]") {
  const Textured avg("average", "pigment_map { [1 rgb 1] [3 pigment { checker rgb 0, rgb 0.5 }] }");
  CHECK(avg.at({0.5, 0, 0.5}) == Approx(0.25));   // (1 x 1 + 3 x 0) / 4
  CHECK(avg.at({1.5, 0, 0.5}) == Approx(0.625));  // (1 x 1 + 3 x 0.5) / 4
  CHECK(avg.scene.materials.at(1).albedo.r == Approx(0.4375));  // the mean: (1 + 3 x 0.25) / 4
  test::check_scene_error("plane { y, 0 pigment { average pigment_map { [-1 rgb 1] [1 rgb 0] } } }",
                          "weights must not be negative", 1, 44);
}

TEST_CASE("a map colour above 1 is clamped to a physical albedo with one warning", "[unit]") {
  const Scene s = load_scene_from_string(
      "plane { y, 0 pigment { bozo color_map { [0 rgb 2] [1 rgb 3] } } finish { diffuse 1 } }\n"
      "sphere { 0, 1 pigment { wood color_map { [0 rgb 5] [1 rgb 0] } } finish { diffuse 1 } }",
      "p.pov");
  CHECK(albedo_at(s.textures, s.materials.at(1).texture, Vec3(0.3f, 0.0f, 0.1f)).r == 1.0f);
  int clamp_warnings = 0;
  for (const std::string& w : s.warnings) clamp_warnings += w.find("exceeds 1") != std::string::npos;
  CHECK(clamp_warnings == 1);
}
