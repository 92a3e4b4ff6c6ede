// min_extent() and max_extent() (common/scene/parse_extent.cpp): the bounding boxes POV-Ray 3.7
// computes, against the values its own `#debug vstr(3, min_extent(O), ...)` prints for the same
// declarations (povray 3.7.0.10, `povray +W8 +H8 -D`), read back through the camera location.
#include <catch2/catch.hpp>

#include <array>

#include "common/scene/loader.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
Vec3 extent(const std::string& fn, const std::string& object) {
  return load_scene_from_string("#declare O = " + object + "\ncamera { location " + fn + "(O) }", "e.pov").camera.location;
}
}  // namespace

TEST_CASE("min_extent and max_extent give POV-Ray's bounding boxes", "[unit]") {
  struct Case {
    const char* object;
    std::array<float, 6> box;  // min x y z, max x y z as POV-Ray prints them
  };
  const Case cases[] = {
      {"sphere { <1, 2, 3>, 0.5 }", {0.5f, 1.5f, 2.5f, 1.5f, 2.5f, 3.5f}},
      {"sphere { <1, 2, 3>, 0.5 rotate 30*z scale 2 translate 0.1 }",
       {-1.167949200f, 3.564101696f, 5.099999905f, 0.832050800f, 5.564101696f, 7.099999905f}},
      {"sphere { <1, 0, 0>, 1 scale <1, 2, 3> rotate 45*y }",
       {-2.121320248f, -2.0f, -3.535533905f, 3.535533905f, 2.0f, 2.121320248f}},
      {"sphere { <1, 2, 3>, 0.5 scale <1, 1, 2> rotate 30*z }",
       {-0.816987276f, 1.549038053f, 5.0f, 0.549038172f, 2.915063381f, 7.0f}},
      {"box { <-1, -2, -3>, <1, 0.5, 0.25> }", {-1.0f, -2.0f, -3.0f, 1.0f, 0.5f, 0.25f}},
      {"box { 0, 1 rotate <30, 40, 50> translate <0.3, 0.2, 0.1> }",
       {-0.156825989f, 0.200000003f, -0.542787611f, 1.533246875f, 1.694736958f, 1.146436214f}},
      {"union { sphere { 0, 1 } box { <2, 0, 0>, <3, 4, 0.5> } rotate 20*x }",
       {-1.0f, -1.281712770f, -1.281712770f, 3.0f, 4.100790977f, 2.307773113f}},
      {"intersection { sphere { 0, 1 } box { <0, 0, 0>, <3, 4, 0.5> } }", {0, 0, 0, 1.0f, 1.0f, 0.5f}},
      {"intersection { sphere { 0, 1 } box { <0, 0, 0>, <3, 4, 0.5> inverse } }", {-1, -1, -1, 1, 1, 1}},
      {"difference { box { -1, 1 } sphere { 0, 1.2 } }", {-1, -1, -1, 1, 1, 1}},
      {"cylinder { <0, 0, 0>, <0, 2, 0>, 0.5 }", {-0.5f, 0.0f, -0.5f, 0.5f, 2.0f, 0.5f}},
      {"cylinder { <1, 0, 0>, <0, 2, 1>, 0.3 }",
       {-0.384494901f, -0.206969380f, -0.367423475f, 1.384494901f, 2.206969261f, 1.367423534f}},
      {"cone { <0, 0, 0>, 1, <0, 2, 0>, 0.25 }", {-1, 0, -1, 1, 2, 1}},
      {"cone { <1, 0, 0>, 0.2, <0, 2, 1>, 0.6 }",
       {-0.671010256f, -0.457979560f, -0.734846890f, 1.671010256f, 2.457979679f, 1.734847069f}},
      {"torus { 2, 0.5 rotate 90*x translate y }", {-2.5f, -1.5f, -0.5f, 2.5f, 3.5f, 0.5f}},
      {"object { union { sphere { 0, 1 } box { <2, 0, 0>, <3, 4, 0.5> } rotate 20*x } scale 0.5 translate -x }",
       {-1.5f, -0.640856385f, -0.640856385f, 0.5f, 2.050395489f, 1.153886557f}},
      {"mesh { triangle { <0, 0, 0>, <1, 0, 0>, <0, 1, 2> } rotate 10*y }",
       {0.0f, 0.0f, -0.173648179f, 1.332104087f, 1.0f, 1.969615459f}},
  };
  for (const Case& c : cases) {
    INFO(c.object);
    const Vec3 lo = extent("min_extent", c.object), hi = extent("max_extent", c.object);
    for (int i = 0; i < 3; ++i) {
      CHECK(lo[i] == Approx(c.box[i]).margin(2e-6));
      CHECK(hi[i] == Approx(c.box[3 + i]).margin(2e-6));
    }
  }
}

TEST_CASE("min_extent of what ris cannot bound is refused and of text it leaves out is empty", "[unit]") {
  const Scene s = load_scene_from_string("#declare T = text { ttf \"timrom.ttf\" \"Hi\" 1, 0 }\n"
                                         "camera { location max_extent(T) }", "t.pov");
  CHECK(s.camera.location == Vec3(0.0f));
  bool warned = false;
  for (const std::string& w : s.warnings) warned = warned || w.find("text object") != std::string::npos;
  CHECK(warned);
  test::check_scene_error("#declare Q = superellipsoid { <1, 1> }\n#declare A = min_extent(Q);",
                          "min_extent and max_extent of a superellipsoid", 2, 14);
  test::check_scene_error("#declare A = min_extent(3);", "needs a declared object", 1, 25);
}
