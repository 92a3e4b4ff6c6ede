// The SDL lexer, expressions (precedence, POV-Ray's promotion rules, functions, relations inside
// parentheses), colours (rgb/rgbf/rgbt/rgbft/srgb/keyword forms) and the built-in colors.inc table.
// Values are read back through the camera location (a 3-vector taken exactly as written when no
// look_at is given) and through materials (albedo = pigment x diffuse).
#include <catch2/catch.hpp>

#include <fstream>
#include <regex>
#include <sstream>

#include "common/scene/colors.hpp"
#include "common/scene/lexer.hpp"
#include "common/scene/loader.hpp"

using namespace ris;

namespace {
Vec3 vec_of(const std::string& expr, const std::string& prelude = "") {
  return load_scene_from_string(prelude + "\ncamera { location " + expr + " }", "expr.pov").camera.location;
}
float float_of(const std::string& expr, const std::string& prelude = "") { return vec_of("<" + expr + ", 0, 0>", prelude).x; }

// The pigment of a one-sphere scene, read back through diffuse 1 and emission 1 (exact copies).
Material material_of(const std::string& texture_items, const std::string& prelude = "") {
  Scene s = load_scene_from_string(prelude + "\nsphere { 0, 1 " + texture_items + " }", "mat.pov");
  return s.materials.at(s.spheres.at(0).material);
}
}  // namespace

TEST_CASE("lexer gives positions numbers and nested comments", "[unit]") {
  auto file = std::make_shared<sdl::SourceFile>();
  file->path = "t.pov";
  file->text = "/* a /* nested */ still comment */ sphere\n  { 1. .5 1e-3 2E+2 // end\n #declare \"s\" <= }";
  auto t = sdl::tokenize(file);
  REQUIRE(t.size() == 11);
  CHECK(t[0].text == "sphere");
  CHECK(t[0].pos.line == 1);
  CHECK(t[0].pos.col == 36);
  CHECK(t[1].is_punct("{"));
  CHECK(t[1].pos.line == 2);
  CHECK(t[1].pos.col == 3);
  CHECK(t[2].number == 1.0);
  CHECK(t[3].number == 0.5);
  CHECK(t[4].number == 1e-3);
  CHECK(t[5].number == 200.0);
  CHECK(t[6].kind == sdl::Token::Kind::Directive);
  CHECK(t[6].text == "declare");
  CHECK(t[7].kind == sdl::Token::Kind::String);
  CHECK(t[8].text == "<=");
  CHECK(t[9].is_punct("}"));
  CHECK(t[10].kind == sdl::Token::Kind::End);
}

TEST_CASE("arithmetic precedence and associativity", "[unit]") {
  CHECK(float_of("1 + 2 * 3") == 7.0f);
  CHECK(float_of("(1 + 2) * 3") == 9.0f);
  CHECK(float_of("2 - 3 - 4") == -5.0f);
  CHECK(float_of("12 / 3 / 2") == 2.0f);
  CHECK(float_of("-2 * -3") == 6.0f);
  CHECK(float_of("+4 - -1") == 5.0f);
  CHECK(float_of("10 / 4") == 2.5f);
}

TEST_CASE("float to vector promotion and padding", "[unit]") {
  CHECK(vec_of("<1, 2, 3> - 4") == Vec3(-3, -2, -1));
  CHECK(vec_of("4 - <1, 2, 3>") == Vec3(3, 2, 1));
  CHECK(vec_of("<1, 2, 3> * <2, 2, 2>") == Vec3(2, 4, 6));
  CHECK(vec_of("<1, 2> + <1, 2, 3>") == Vec3(2, 4, 3));  // the short vector is padded with zeros
  CHECK(vec_of("<1, 2>") == Vec3(1, 2, 0));
  CHECK(vec_of("2") == Vec3(2, 2, 2));  // a float where a vector is wanted: all components
  CHECK(vec_of("2 * x + y - z") == Vec3(2, 1, -1));
  CHECK(vec_of("<1, 2, 3> / 2") == Vec3(0.5f, 1, 1.5f));
}

TEST_CASE("built-in functions and constants", "[unit]") {
  CHECK(float_of("sqrt(16)") == 4.0f);
  CHECK(float_of("pow(2, 10)") == 1024.0f);
  CHECK(float_of("vlength(<3, 4, 0>)") == 5.0f);
  CHECK(float_of("vdot(<1, 2, 3>, <4, 5, 6>)") == 32.0f);
  CHECK(vec_of("vcross(x, y)") == Vec3(0, 0, 1));
  CHECK(vec_of("vcross(z, x)") == Vec3(0, 1, 0));
  CHECK(vec_of("vnormalize(<0, 3, 4>)") == Vec3(0, 0.6f, 0.8f));
  CHECK(float_of("radians(180)") == Approx(kPi));
  CHECK(float_of("degrees(pi)") == Approx(180.0f));
  CHECK(float_of("sin(pi / 2) + cos(0) + tan(0)") == 2.0f);
  CHECK(float_of("abs(-3)") == 3.0f);
  CHECK(float_of("min(4, 2, 3) + max(1, 7)") == 9.0f);
  CHECK(float_of("image_width / image_height") == Approx(320.0f / 240.0f));
}

TEST_CASE("components relations and the conditional inside parentheses", "[unit]") {
  CHECK(float_of("<1, 2, 3>.y") == 2.0f);
  CHECK(float_of("C.blue + C.red", "#declare C = rgb <0.25, 0.5, 0.75>;") == 1.0f);
  CHECK(float_of("(1 < 2 ? 5 : 6)") == 5.0f);
  CHECK(float_of("(2 >= 3 ? 5 : 6)") == 6.0f);
  CHECK(float_of("(1 = 1) + (1 != 1) + (1 & 0) + (1 | 0) + (2 <= 2)") == 3.0f);
  CHECK(float_of("(!0)") == 1.0f);
  CHECK(float_of("true + on + yes + false + off + no") == 3.0f);
}

TEST_CASE("declare and local of values and redeclaration uses the old value", "[unit]") {
  CHECK(float_of("A", "#declare A = 2; #declare A = A * 3;") == 6.0f);
  CHECK(vec_of("V + 1", "#local V = <1, 2, 3>;") == Vec3(2, 3, 4));
  CHECK(float_of("B", "#declare A = 1; #declare B = A; #declare A = 5;") == 1.0f);
}

TEST_CASE("colour keyword forms fill rgb filter and transmit as POV-Ray", "[unit]") {
  Material m = material_of("pigment { rgb <0.5, 0.25, 1> } finish { diffuse 1 }");
  CHECK(m.albedo == Rgb(0.5f, 0.25f, 1.0f));
  CHECK_FALSE(m.dielectric);
  m = material_of("pigment { color red 0.2 green 0.3 } finish { diffuse 1 }");
  CHECK(m.albedo == Rgb(0.2f, 0.3f, 0.0f));
  // srgb decodes: 0.5 -> ((0.5 + 0.055) / 1.055)^2.4
  m = material_of("pigment { srgb 0.5 } finish { diffuse 1 }");
  CHECK(m.albedo.g == Approx(std::pow((0.5 + 0.055) / 1.055, 2.4)).epsilon(1e-6));
  // rgbf 1: all filter; the tint is filter x pigment.
  m = material_of("pigment { rgbf <1, 0.5, 1, 1> } finish { diffuse 1 }");
  CHECK(m.dielectric);
  CHECK(m.transmission == Rgb(1, 0.5f, 1));
  CHECK(m.albedo == Rgb(0.0f));
  // rgbt: the fourth component is transmit (untinted).
  m = material_of("pigment { rgbt <1, 0.5, 1, 0.5> } finish { diffuse 1 }");
  CHECK(m.transmission == Rgb(0.5f));
  m = material_of("pigment { rgbft <1, 1, 1, 0.25, 0.5> } finish { diffuse 1 }");
  CHECK(m.transmission == Rgb(0.75f));
  // Manual 3.3.1.7.6: `color 0.4` sets filter and transmit to 0.4 too; `rgb 0.4` does not.
  m = material_of("pigment { color 0.4 } finish { diffuse 1 }");
  CHECK(m.dielectric);
  CHECK(m.transmission.r == Approx(0.4 * 0.4 + 0.4));
  m = material_of("pigment { rgb 0.4 } finish { diffuse 1 }");
  CHECK_FALSE(m.dielectric);
  CHECK(m.albedo == Rgb(0.4f));
  // Colour arithmetic is 5-vector arithmetic.
  m = material_of("pigment { C * 0.5 + rgb 0.25 } finish { diffuse 1 }", "#declare C = rgb <1, 0.5, 0>;");
  CHECK(m.albedo == Rgb(0.75f, 0.5f, 0.25f));
}

TEST_CASE("colors.inc is built in with POV-Ray's values", "[unit]") {
  std::string prelude = "#include \"colors.inc\"";
  CHECK(material_of("pigment { Red } finish { diffuse 1 }", prelude).albedo == Rgb(1, 0, 0));
  CHECK(material_of("pigment { Gray50 } finish { diffuse 1 }", prelude).albedo == Rgb(0.5f));
  CHECK(material_of("pigment { DimGray } finish { diffuse 1 }", prelude).albedo == Rgb(0.329412f));
  CHECK(material_of("pigment { Clear } finish { diffuse 1 }", prelude).transmission == Rgb(1.0f));
  CHECK(sdl::colors_inc_table().size() == 130);
}

TEST_CASE("colors.inc table matches the installed file", "[unit]") {
  const char* path = "/usr/share/povray-3.7/include/colors.inc";
  std::ifstream in(path);
  if (!in) {
    WARN("colors.inc not installed; only the built-in spot checks ran");
    return;
  }
  std::stringstream text;
  text << in.rdbuf();
  // Evaluate every plain `#declare NAME = ...;` of the real file with our parser, one at a time,
  // in file order, and compare with the table.
  std::regex decl(R"(#declare\s+(\w+)\s*=\s*([^;]*);)");
  std::string prelude;
  int checked = 0;
  std::string s = text.str();
  for (auto it = std::sregex_iterator(s.begin(), s.end(), decl); it != std::sregex_iterator(); ++it) {
    std::string name = (*it)[1], rhs = (*it)[2];
    if (name == "Colors_Inc_Temp") continue;
    prelude += "#declare " + name + " = " + rhs + ";\n";
    const sdl::NamedColor* entry = nullptr;
    for (const auto& c : sdl::colors_inc_table())
      if (c.name == name) entry = &c;
    REQUIRE(entry != nullptr);
    // emission = pigment x emission, whatever the pigment transmits
    Material m = material_of("pigment { " + name + " } finish { diffuse 0 emission 1 }", prelude);
    INFO(name);
    CHECK(m.emission.r == Approx(entry->rgbft[0]));
    CHECK(m.emission.g == Approx(entry->rgbft[1]));
    CHECK(m.emission.b == Approx(entry->rgbft[2]));
    CHECK(m.dielectric == (entry->rgbft[3] + entry->rgbft[4] > 0));
    ++checked;
  }
  CHECK(checked == 130);
}
