// Bad input: every malformed-input class gives a SceneError with the right place and a message that
// names the problem, never a crash, a hang or a silent skip; ris_scene exits 2 and writes nothing.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/scene/loader.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
using test::check_scene_error;
void check_error(const std::string& text, const std::string& words, int line, int col) {
  check_scene_error(text, words, line, col);
}
SceneError error_of(const std::string& text) { return test::scene_error_of(text); }
}  // namespace

TEST_CASE("every number must be finite", "[unit]") {
  check_error("#declare A = 1/0;", "division by zero", 1, 15);
  check_error("#declare A = 1e999;", "out of range", 1, 14);
  check_error("sphere { 0, sqrt(-1) }", "sqrt of a negative", 1, 13);
  check_error("#declare A = pow(10, 400);", "not a finite number", 1, 14);
  check_error("#declare A = log(0);", "log of a number", 1, 14);
  check_error("#declare A = <1, 2, 3> / <1, 0, 1>;", "division by zero", 1, 24);
  check_error("#declare A = vnormalize(<0, 0, 0>);", "zero vector", 1, 14);
  check_error("#declare A = 1e300 * 1e300;", "not a finite number", 1, 20);
}

TEST_CASE("unknown keywords and unsupported constructs are named", "[unit]") {
  check_error("foo { }", "undeclared identifier 'foo'", 1, 1);
  check_error("\n  difference { box { 0, 1 } mesh { triangle { 0, x, y } } }", "has no inside", 2, 29);
  check_error("cubic { <1, 0, 0> }", "cubic", 1, 1);
  check_error("torus { 1, 0 }", "minor radius must be positive", 1, 12);
  check_error("torus { -1, 0.5 }", "major radius must not be negative", 1, 9);
  check_error("torus { 1, 0.2 pigment { rgb 1 } finish { emission 1 } }", "emitting torus", 1, 1);
  check_error("quadric { <1, 1, 1>, <0, 0, 0>, <0, 0, 0>, -1 }", "unbounded quadric needs bounded_by", 1, 1);
  check_error("quartic { <1, 2, 3> }", "35 coefficients, not 3", 1, 11);
  check_error("superellipsoid { <0, 1> }", "exponents <e, n> must lie in", 1, 18);
  check_error("intersection { box { 0, 1 } superellipsoid { <1, 1> } }", "has no inside", 1, 29);
  check_error("cylinder { 0, 0, 1 }", "the same point", 1, 1);
  check_error("cylinder { 0, y, 0 }", "radius must be positive", 1, 18);
  check_error("cone { 0, 0, y, 0 }", "positive radius at one end", 1, 1);
  check_error("cone { 0, -1, y, 0 }", "must not be negative", 1, 11);
  check_error("cylinder { 0, y, 1 pigment { rgb 1 } finish { emission 1 } }", "emitting cylinder", 1, 1);
  check_error("#if (1) sphere { 0, 1 }", "#if has no #end before the end of the file", 1, 1);
  check_error("#macro M() sphere { 0, 1 }", "#macro has no #end before the end of the file", 1, 1);
  check_error("sphere { 0, 1 pigment { cells } }", "pigment pattern 'cells'", 1, 25);
  check_error("sphere { 0, 1 finish { irid { 0.3 } } }", "irid", 1, 24);
  check_error("camera { fisheye }", "fisheye", 1, 10);
  check_error("light_source { 0, 1 photons {\n  target } }", "unknown photons item 'target'", 2, 3);
  check_error("sphere { 0, 1 frobnicate }", "expected an object modifier", 1, 15);
  check_error("sky_sphere { pigment { cells } }", "pigment pattern 'cells'", 1, 24);
  check_error("sky_sphere { pigment { checker } translate clock * x }", "sky would move", 1, 1);
  check_error("RectLight(0, x, z, 1)", "#include \"ris.inc\"", 1, 1);
  check_error("#include \"no_such_file.inc\"", "not found", 1, 10);
  check_error("global_settings { max_trace_level 1.5 }", "whole number", 1, 35);
  CHECK_THROWS_WITH(load_scene(RIS_TEST_OUTPUT_DIR), Catch::Contains("not a readable scene file"));
}

TEST_CASE("syntax errors point at the offending token", "[unit]") {
  check_error("sphere { 0, 1 2 }", "expected an object modifier or '}', found number 2", 1, 15);
  check_error("sphere { 0, 1", "found end of file", 1, 14);
  check_error("sphere { <1, 2, 3, 4, 5, 6>, 1 }", "2 to 5 components", 1, 10);
  check_error("sphere { <1, 2 1 }", "expected ',' or '>' in a vector, found '}'", 1, 18);
  check_error("#declare = 3;", "identifier to declare", 1, 10);
  check_error("#declare x = 3;", "reserved word", 1, 10);
  check_error("box { 0, 1 } @", "unexpected character '@'", 1, 14);
  check_error(std::string("box { 0, 1 }\n\0", 14), "NUL byte", 2, 1);
  check_error("/* open /* nested */ still open", "unterminated comment", 1, 1);
  check_error("#include \"abc", "unterminated string", 1, 10);
  check_error("#declare A = sphere { 0, 1 }\nA", "object { A }", 2, 1);
  check_error("#declare A = 1; object { A }", "not an object", 1, 26);
}

TEST_CASE("counts and indices are checked", "[unit]") {
  check_error("polygon { 4, <0,0>, <1,0>, <1,1> }", "4 points announced, 3 given", 1, 34);
  check_error("polygon { 2, <0,0>, <1,0> }", "whole number in [3", 1, 11);
  check_error("mesh2 { vertex_vectors { 3, 0, x, y } face_indices { 1, <0, 1, 3> } }", "not an index in [0, 3)", 1, 57);
  check_error("mesh2 { vertex_vectors { 3, 0, x, y } face_indices { 1, <0, 1, -1> } }", "not an index", 1, 57);
  check_error("mesh2 { vertex_vectors { 3, 0, x, y } face_indices { 1, <0, 1, 0.5> } }", "not an index", 1, 57);
  check_error("mesh2 { vertex_vectors { 3, 0, x } face_indices { 1, <0, 1, 2> } }", "3 items announced, 2 given", 1, 34);
  check_error("mesh2 { vertex_vectors { 2, 0, x, y } face_indices { 1, <0, 1, 1> } }", "more items than announced", 1, 33);
  check_error("mesh2 { vertex_vectors { 3, 0, x, y } normal_vectors { 1, z } face_indices { 1, <0, 1, 2> } "
              "normal_indices { 1, <0, 0, 1> } }", "normal index 1.000000 is not an index in [0, 1)", 1, 113);
  check_error("mesh2 { vertex_vectors { 3, 0, x, y } face_indices { 1e9, <0, 1, 2> } }", "whole number", 1, 54);
  check_error("light_source { 0, 1 area_light x, z, 0, 4 }", "whole number in [1, 1024]", 1, 38);
}

TEST_CASE("bad input inside a mesh's plain vectors is located on its line and column", "[unit]") {
  // The vertex lists are read straight from the text when they are plain numbers; anything else
  // falls back to the expression parser, which must still name the place.
  // The second vertex spans two lines: the fast path counts the lines it reads.
  const std::string head = "mesh2 {\n vertex_vectors { 3,\n  <0, 0, 0>,\n  <1,\n 0, 0>,\n";
  const std::string tail = "\n }\n face_indices { 1, <0, 1, 2> }\n}\n";
  check_error(head + "  <0, 1e999, 0>" + tail, "out of range", 6, 7);
  check_error(head + "  <0, 1 0 0 0 0>" + tail, "expected ',' or '>'", 6, 15);
  check_error(head + "  <0, 1, 0 >>" + tail, "", 6, 13);
  check_error(head + "  <0, 1, q>" + tail, "q", 6, 10);
  check_error("mesh2 {\n vertex_vectors { 3, <0, 0, 0>, <1, 0, 0>, <0, 1, 0> }\n face_indices { 1,\n  <0, 1, 3> }\n}",
              "not an index in [0, 3)", 4, 3);
}

TEST_CASE("nesting include depth and token length are bounded", "[unit]") {
  std::string deep = "#declare A = " + std::string(5000, '(') + "1" + std::string(5000, ')') + ";";
  CHECK(error_of(deep).message().find("nesting deeper than") != std::string::npos);
  std::string unions;
  for (int i = 0; i < 300; ++i) unions += "union { ";
  CHECK(error_of(unions).message().find("nesting deeper than") != std::string::npos);
  std::string minus = "#declare A = " + std::string(100000, '-') + "1;";
  CHECK(error_of(minus).message().find("nesting deeper than") != std::string::npos);
  check_error("#declare " + std::string(300, 'a') + " = 1;", "identifier longer than", 1, 10);
  // Shared subexpressions and shared objects can grow exponentially: both are bounded.
  std::string doubling = "#declare A = clock;\n";
  for (int i = 0; i < 40; ++i) doubling += "#declare A = A + A;\n";
  CHECK(error_of(doubling).message().find("expression too large") != std::string::npos);
  std::string objects = "#declare O0 = sphere { 0, 1 }\n";
  for (int i = 1; i < 40; ++i)
    objects += "#declare O" + std::to_string(i) + " = union { object { O" + std::to_string(i - 1) + " } object { O" +
               std::to_string(i - 1) + " } }\n";
  CHECK(error_of(objects).message().find("more than 2^24 primitives") != std::string::npos);
  check_error("#declare A = " + std::string(300, '1') + ";", "number longer than", 1, 14);

  namespace fs = std::filesystem;
  fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "scene_errors";
  fs::create_directories(dir);
  std::ofstream(dir / "self.inc") << "#include \"self.inc\"\n";
  std::ofstream(dir / "main.pov") << "#version 3.7;\n#include \"self.inc\"\n";
  try {
    load_scene((dir / "main.pov").string());
    FAIL("self-inclusion loaded");
  } catch (const SceneError& e) {
    CHECK(e.message().find("#include nested deeper than 16") != std::string::npos);
    CHECK(e.include_chain().size() == 16);
    CHECK(e.include_chain().back().find("main.pov:2") != std::string::npos);
  }
}

TEST_CASE("only transforms sphere placement and the camera may use clock", "[unit]") {
  check_error("box { <clock, 0, 0>, 1 }", "changes with clock", 1, 7);
  check_error("sphere { 0, 1 pigment { rgb clock } }", "changes with clock", 1, 29);
  check_error("light_source { 0, 1 translate clock*x }", "moving lights are not supported", 1, 1);
  CHECK_NOTHROW(load_scene_from_string("box { <clock*0, 0, 0>, 1 }", "ok.pov"));  // constant: fine
  check_error("sphere { 0, 1 scale <1, 0, 1> }", "scale by 0", 1, 15);
  check_error("sphere { 0, -1 }", "radius must be a positive", 1, 1);
  check_error("camera { location 0 look_at 0 }", "look_at is the camera location", 1, 21);
  check_error("camera { location <0, 5, 0> right 0 look_at 0 }", "parallel to sky and right is a zero vector", 1, 37);
  check_error("#include \"ris.inc\"\nRectLight(0, x, 2*x, 1)", "parallel", 2, 1);
}

TEST_CASE("errors print as FILE LINE COL with the line a caret and the include chain", "[unit]") {
  SceneError e = error_of("#version 3.7;\nsphere { 0, 1 }\n  box { 0, 1/0 }\n");
  std::string text = format_scene_error(e);
  CHECK(text == "bad.pov:3:13: error: division by zero\n  \x20 box { 0, 1/0 }\n              ^\n");

  namespace fs = std::filesystem;
  fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "scene_errors";
  fs::create_directories(dir);
  std::ofstream(dir / "broken.inc") << "#declare Ok = 1;\n#declare Bad = sqrt(-Ok);\n";
  std::ofstream(dir / "includer.pov") << "#version 3.7;\n#include \"broken.inc\"\n";
  try {
    load_scene((dir / "includer.pov").string());
    FAIL("broken include loaded");
  } catch (const SceneError& err) {
    std::string shown = format_scene_error(err);
    CHECK(shown.find("broken.inc:2:16: error: sqrt of a negative number") != std::string::npos);
    CHECK(shown.find("  included from " + (dir / "includer.pov").string() + ":2\n") != std::string::npos);
  }
}

TEST_CASE("ris_scene exits 2 on a bad scene and prints the error", "[unit]") {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "scene_errors";
  fs::create_directories(dir);
  fs::path bad = dir / "cli_bad.pov", out = dir / "cli_out.txt", err = dir / "cli_err.txt";
  std::ofstream(bad) << "sphere { 0, 1 }\nmerge { }\n";
  std::string cmd = std::string(RIS_BIN_DIR) + "/ris_scene --json " + bad.string() + " > " + out.string() + " 2> " +
                    err.string();
  int status = std::system(cmd.c_str());
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 2);
  std::ifstream e(err);
  std::stringstream msg;
  msg << e.rdbuf();
  CHECK(msg.str().find(bad.string() + ":2:1: error: merge has no objects") != std::string::npos);
  CHECK(fs::file_size(out) == 0);
  // A bad command line names itself as an error, exit 2, nothing on stdout.
  for (const std::string args : {"--size 0x5 ", "--bogus ", "--include", ""}) {
    const std::string line = std::string(RIS_BIN_DIR) + "/ris_scene " + args + (args == "--include" ? "" : bad.string()) +
                             (args.empty() ? " " + bad.string() : "") + " > " + out.string() + " 2> " + err.string();
    status = std::system(line.c_str());
    INFO(line);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    std::ifstream e2(err);
    std::stringstream m2;
    m2 << e2.rdbuf();
    CHECK(m2.str().rfind("ris_scene: error: ", 0) == 0);
    CHECK(fs::file_size(out) == 0);
  }
}

TEST_CASE("the fuzz seed corpus loads or fails cleanly", "[unit]") {
  namespace fs = std::filesystem;
  int files = 0, failed = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(RIS_SOURCE_DIR) / "tests" / "fuzz" / "corpus")) {
    ++files;
    try {
      load_scene(entry.path().string());
    } catch (const SceneError& e) {
      ++failed;
      CHECK(format_scene_error(e).find(": error: ") != std::string::npos);
    }
  }
  CHECK(files >= 6);
  CHECK(failed == 1);  // bad.pov, on purpose
}

TEST_CASE("values beyond float range are refused where they are written", "[unit]") {
  // Finite as double, infinite as the scene model's float: refused at the value or at the object
  // (for products and for placements through transforms), never an inf in the scene.
  check_error("sphere { 0, 1 finish { emission 1e39 } }", "beyond the float range", 1, 33);
  check_error("sphere { 0, 1 finish { phong 0.5 phong_size 1e40 } }", "phong_size is 1e+40", 1, 45);
  check_error("#include \"ris.inc\"\nRectLight(0, x, z, 1e39)", "the radiance: red is 1e+39", 2, 20);
  check_error("sphere { 0, 1 pigment { rgb <1, 2e38, 1> * 2 } }", "green is 4e+38", 1, 25);
  check_error("sphere { 0, 1 pigment { rgb 1e20 } finish { emission 1e20 } }",
              "the emission (pigment x emission) is 1e+40", 1, 1);
  check_error("sphere { 0, 1 pigment { rgb 1e30 } finish { diffuse 1e10 } }", "the albedo", 1, 1);
  check_error("\ntriangle { 0, x, <0, 1e39, 0> }", "beyond the float range", 2, 1);
  check_error("union { sphere { 0, 1 } translate 1e30 scale 1e10 }", "beyond the float range", 1, 9);
  check_error("box { 0, 1 scale 1e200 scale 1e200 }", "beyond the float range", 1, 1);
  check_error("light_source { 0, rgb 1e39 }", "the light colour: red is 1e+39", 1, 19);
  check_error("camera { location <0, 0, -1e39> look_at 0 }", "beyond the float range", 1, 1);
  // A clock-dependent placement is checked at the shutter probe times too.
  check_error("sphere { 0, 1 translate x*1e39*clock }", "beyond the float range", 1, 1);
}

TEST_CASE("negative colours and lobe parameters are refused where they are written", "[unit]") {
  check_error("sphere { 0, 1 finish { phong 0.5 phong_size -10 } }", "phong_size must not be negative", 1, 45);
  check_error("sphere { 0, 1 finish { diffuse -0.5 } }", "diffuse must not be negative", 1, 32);
  check_error("sphere { 0, 1 finish { phong -1 } }", "phong must not be negative", 1, 30);
  check_error("sphere { 0, 1 pigment { rgb -1 } }", "a pigment colour: red is -1; negative colours", 1, 25);
  check_error("sphere { 0, 1 finish { emission <1, -1, 1> } }", "emission: green is -1", 1, 33);
  check_error("sphere { 0, 1 finish { reflection -0.2 } }", "reflection: red is -0.2", 1, 35);
  check_error("light_source { <0, 5, 0>, rgb <1, 1, -1> }", "the light colour: blue is -1", 1, 27);
  check_error("light_source { 0, 1 fade_distance -2 fade_power 2 }", "fade_distance must not be negative", 1, 35);
  check_error("#include \"ris.inc\"\nPointLight(0, -10)", "the intensity: red is -10", 2, 15);
  check_error("disc { 0, y, 1, -0.5 }", "hole radius must not be negative", 1, 17);
  check_error("#declare C = rgb <0.5, -0.1, 0.5>;\nsphere { 0, 1 pigment { C } }", "green is -0.1", 2, 25);
  // Ignored values (ambient is not physical) may be anything, as in POV-Ray.
  CHECK_NOTHROW(load_scene_from_string("sphere { 0, 1 finish { ambient -0.2 } }", "ok.pov"));
}

TEST_CASE("a camera without an image plane is refused and POV-Ray's camera warnings are given", "[unit]") {
  // up parallel to direction: every ray lies in one plane.
  check_error("camera { location <0, 0, -5> direction z up z }", "linearly dependent", 1, 1);
  check_error("camera { location <0, 0, -5> right 0 }", "linearly dependent", 1, 1);
  check_error("camera { orthographic location <0, 0, -5> up <0, 0, 2> direction z }", "linearly dependent", 1, 1);
  auto warnings_of = [](const std::string& text) {
    std::string all;
    for (const std::string& w : load_scene_from_string(text, "cam.pov").warnings) all += w + "\n";
    return all;
  };
  const std::string sheared = warnings_of("camera { location 0 direction <0.2, 0, 1> }");
  CHECK(sheared.find("cam.pov:1:1: warning: camera vectors are not perpendicular") != std::string::npos);
  const std::string mirrored = warnings_of("camera { location <0, 0, -5> up z look_at 0 }");
  CHECK(mirrored.find("the image is mirrored") != std::string::npos);
  const std::string fine = warnings_of("camera { location <0, 1, -5> look_at 0 right x*4/3 }");
  CHECK(fine.find("camera") == std::string::npos);
}

TEST_CASE("an include that is a device or a directory is reported as what it is", "[unit]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "scene_errors" / "include_kinds";
  fs::create_directories(dir / "folder.inc");
  check_error("#include \"/dev/zero\"", "/dev/zero is a character device, not a file to read", 1, 10);
  check_error("#include \"" + (dir / "folder.inc").string() + "\"", "folder.inc is a directory", 1, 10);
}

TEST_CASE("a long line is quoted as a window around the column with the caret under it", "[unit]") {
  // A megabyte of one line: the message stays short and the caret stays under the offending byte.
  const std::string filler(1 << 20, ' ');
  const std::string text = "#declare A = 1;" + filler + "sphere { 0, @ }" + filler + "#declare B = 2;";
  const SceneError e = error_of(text);
  const std::string shown = format_scene_error(e);
  INFO(shown.substr(0, 400));
  CHECK(shown.size() < 400);
  const size_t first_nl = shown.find('\n'), second_nl = shown.find('\n', first_nl + 1);
  const std::string quote = shown.substr(first_nl + 1, second_nl - first_nl - 1);
  const std::string caret = shown.substr(second_nl + 1, shown.find('\n', second_nl + 1) - second_nl - 1);
  REQUIRE(caret.find('^') != std::string::npos);
  CHECK(quote.at(caret.find('^')) == '@');
  CHECK(quote.find("...") != std::string::npos);
  // A long identifier is one error with a short quote.
  const SceneError id = error_of("#declare " + std::string(1 << 20, 'a') + " = 1;");
  CHECK(format_scene_error(id).size() < 400);
}

TEST_CASE("end of file inside a block is quoted with a caret after the last token", "[unit]") {
  const SceneError e = error_of("#version 3.7;\nsphere { 0, 1\n\n\n");
  CHECK(e.line() == 2);
  CHECK(e.column() == 14);
  CHECK(format_scene_error(e) ==
        "bad.pov:2:14: error: expected an object modifier or '}', found end of file\n  sphere { 0, 1\n"
        "               ^\n");
}
