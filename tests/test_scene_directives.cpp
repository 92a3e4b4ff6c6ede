// The language directives (#if #ifdef #ifndef #elseif #else, #while, #for, #switch #case #range
// #break, #macro, #undef, #debug #warning #error), arrays, strings and user functions: each through
// the values it leaves in the scene model (the camera location, a count of spheres), as POV-Ray 3.7
// evaluates them; the step budget and the errors, with their positions.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/scene/loader.hpp"
#include "common/scene/parser.hpp"
#include "tests/support/scene_error.hpp"

using namespace ris;

namespace {
Vec3 vec_of(const std::string& expr, const std::string& prelude = "") {
  return load_scene_from_string(prelude + "\ncamera { location " + expr + " }", "d.pov").camera.location;
}
float float_of(const std::string& expr, const std::string& prelude = "") { return vec_of("<" + expr + ", 0, 0>", prelude).x; }
size_t spheres(const std::string& text) { return load_scene_from_string(text, "d.pov").spheres.size(); }

using test::check_scene_error;
SceneError error_of(const std::string& text, const LoadOptions& options = {}) { return test::scene_error_of(text, options); }
void check_error(const std::string& text, const std::string& words, int line, int col) {
  check_scene_error(text, words, line, col);
}

bool povray_includes_installed() { return std::filesystem::exists("/usr/share/povray-3.7/include/colors.inc"); }
}  // namespace

TEST_CASE("if elseif else and ifdef choose one branch and skip the others", "[unit]") {
  const std::string chain = "#if (A < 0) #declare R = 1; #elseif (A = 0) #declare R = 2; #elseif (A < 5) "
                            "#declare R = 3; #else #declare R = 4; #end";
  CHECK(float_of("R", "#declare A = -1; " + chain) == 1.0f);
  CHECK(float_of("R", "#declare A = 0; " + chain) == 2.0f);
  CHECK(float_of("R", "#declare A = 3; " + chain) == 3.0f);
  CHECK(float_of("R", "#declare A = 9; " + chain) == 4.0f);
  // Nested blocks in a skipped branch are skipped whole, their #else and #end included.
  CHECK(float_of("R", "#if (0) #if (1) #declare R = 1; #else #declare R = 2; #end #else #declare R = 3; #end") == 3.0f);
  // POV-Ray's truth: |x| > 1e-10.
  CHECK(float_of("R", "#declare R = 0; #if (1e-11) #declare R = 1; #end") == 0.0f);
  CHECK(float_of("R", "#declare R = 0; #if (-1e-9) #declare R = 1; #end") == 1.0f);
  CHECK(float_of("R", "#declare R = 0; #ifdef (A) #declare R = 1; #end") == 0.0f);
  CHECK(float_of("R", "#declare A = 0; #ifdef (A) #declare R = 1; #else #declare R = 2; #end") == 1.0f);
  CHECK(float_of("R", "#declare R = 0; #ifndef (A) #declare R = 5; #end") == 5.0f);
  CHECK(float_of("R", "#declare A = 1; #undef A #ifdef (A) #declare R = 1; #else #declare R = 2; #end") == 2.0f);
  // Directives run inside objects, where POV-Ray runs them.
  CHECK(spheres("sphere { 0, #if (1) 1 #else 2 #end } #if (0) sphere { 0, 1 } #end") == 1);
  CHECK(load_scene_from_string("sphere { 0, #if (0) 1 #else 2 #end }", "d.pov").spheres.at(0).geom.radius == 2.0f);
}

TEST_CASE("a declaration ends before the directive that follows its value", "[unit]") {
  // POV-Ray reads the lookahead after a complete value as written: A exists when B's value is read.
  CHECK(float_of("B", "#declare A = 2 #declare B = A + 1;") == 3.0f);
  CHECK(float_of("B", "#declare A = rgb 2 #declare B = A.red * 2;") == 4.0f);
}

TEST_CASE("while and for loops repeat their body", "[unit]") {
  CHECK(spheres("#declare I = 0; #while (I < 7) sphere { <I, 0, 0>, 0.5 } #declare I = I + 1; #end") == 7);
  CHECK(spheres("#declare I = 0; #while (I < 0) sphere { 0, 1 } #end") == 0);
  CHECK(spheres("#for (K, 1, 4) sphere { <K, 0, 0>, 0.5 } #end") == 4);
  CHECK(spheres("#for (K, 3, 1, -0.5) sphere { <K, 0, 0>, 0.1 } #end") == 5);  // 3 2.5 2 1.5 1
  CHECK(spheres("#for (K, 1, 0) sphere { 0, 1 } #end") == 0);
  CHECK(float_of("S", "#declare S = 0; #for (I, 1, 10) #declare S = S + I; #end") == 55.0f);
  // Nested loops, each with its own counter.
  CHECK(spheres("#for (I, 0, 2) #for (J, 0, 3) sphere { <I, J, 0>, 0.1 } #end #end") == 12);
  // #break leaves the innermost loop, the #if around it included.
  CHECK(float_of("S", "#declare S = 0; #for (I, 1, 10) #if (I = 4) #break #end #declare S = S + I; #end") == 6.0f);
}

TEST_CASE("loops macros and array subscripts longer than the lexer token window read every token again", "[unit]") {
  // A file's tokens are made as they are read and the ones behind are dropped; what a loop's #end, a
  // macro call or a look-ahead over array subscripts reads again must stay. Each construct below is
  // far longer than the window, and gives the value of the same text written out.
  std::string sum = "0";  // 0 + 1 + 1 ... : 300 ones, about 600 tokens
  for (int k = 0; k < 300; ++k) sum += " + 1";
  // A loop body: the sphere's plain vector <1, 2, 3> is read from tokens, not straight from the
  // text, when the loop goes round again.
  const std::string loop = "#declare I = 0; #declare S = 0; #while (I < 3) sphere { <1, 2, 3>, 0.5 } #declare S = S + " +
                           sum + "; #declare I = I + 1; #end";
  const Scene looped = load_scene_from_string(loop, "d.pov");
  REQUIRE(looped.spheres.size() == 3);
  for (const auto& s : looped.spheres) CHECK(s.geom.center == Vec3(1, 2, 3));
  CHECK(float_of("S", loop) == 900.0f);
  // A long #while condition is read again at every #end.
  CHECK(float_of("S", "#declare S = 0; #while (S < " + sum + ") #declare S = S + 100; #end") == 300.0f);
  CHECK(float_of("S", "#declare S = 0; #for (K, 1, 4) #declare S = S + " + sum + "; #end") == 1200.0f);
  // A macro body, recorded while the file streams past it.
  CHECK(float_of("Long(2) + Long(3)", "#macro Long(A) (A + " + sum + ") #end") == 605.0f);
  // An array element whose subscript is long: at_string_start reads it ahead and puts it back.
  CHECK(float_of("B", "#declare A = array[1] { 7 }; #declare B = A[" + sum + " - 300];") == 7.0f);
  // A mesh2 of plain vectors in a loop: every round gives the same triangles.
  const Scene meshes = load_scene_from_string("#for (K, 1, 2) mesh2 { vertex_vectors { 3, <0, 0, 0>, <1, 0, 0>, "
                                              "<0, 0, 1> } face_indices { 1, <0, 1, 2> } } #end", "d.pov");
  REQUIRE(meshes.triangles.size() == 2);
}

TEST_CASE("switch runs from the first matching clause to break falling through", "[unit]") {
  const std::string sw = "#switch (V) #case (1) #declare R = 10; #break #case (2) #declare R = 20; "
                         "#case (3) #declare R = R + 30; #break #range (4, 6) #declare R = 40; #break "
                         "#else #declare R = 50; #end";
  CHECK(float_of("R", "#declare V = 1; " + sw) == 10.0f);
  CHECK(float_of("R", "#declare V = 2; " + sw) == 50.0f);  // 20, then falls through: + 30
  CHECK(float_of("R", "#declare V = 3; #declare R = 1; " + sw) == 31.0f);
  CHECK(float_of("R", "#declare V = 5.5; " + sw) == 40.0f);
  CHECK(float_of("R", "#declare V = 7; " + sw) == 50.0f);
  CHECK(float_of("R", "#declare R = 0; #switch (9) #case (1) #declare R = 1; #end") == 0.0f);
}

TEST_CASE("macros take parameters return values and objects and recurse", "[unit]") {
  CHECK(float_of("Sq(3) + 1", "#macro Sq(X) (X * X) #end") == 10.0f);
  CHECK(float_of("F(5)", "#macro F(N) #if (N <= 1) 1 #else N * F(N - 1) #end #end") == 120.0f);
  CHECK(spheres("#macro Ball(P, R) sphere { P, R } #end Ball(0, 1) Ball(x, 0.5) union { Ball(y, 1) Ball(z, 1) }") == 4);
  // #local lives in the macro; #declare on an identifier the caller passed changes it (POV-Ray's
  // pass by reference), on a new name declares a global.
  CHECK(float_of("A", "#macro Set(P) #local T = 7; #declare P = T; #end #declare A = 1; Set(A)") == 7.0f);
  CHECK(float_of("G", "#macro M() #declare G = 3; #end M()") == 3.0f);
  CHECK(float_of("T", "#declare T = 1; #macro M() #local T = 9; #end M()") == 1.0f);
  // A loop counter declared local to the macro and advanced with #declare stays the macro's.
  CHECK(spheres("#macro Row(N) #local I = 0; #while (I < N) sphere { <I, 0, 0>, 0.1 } #declare I = I + 1; #end "
                "#end Row(3) Row(2)") == 5);
  // Optional parameters may be left out or passed an undeclared identifier.
  CHECK(float_of("M(2)", "#macro M(A, optional B) #ifdef (B) A + B #else A #end #end") == 2.0f);
  CHECK(float_of("M(2, 3)", "#macro M(A, optional B) #ifdef (B) A + B #else A #end #end") == 5.0f);
  CHECK(float_of("M(2, Nothing)", "#macro M(A, optional B) #ifdef (B) A + B #else A #end #end") == 2.0f);
  // #break returns from the macro.
  CHECK(float_of("R", "#macro M() #declare R = 1; #break #declare R = 2; #end M()") == 1.0f);
}

TEST_CASE("arrays hold values and objects with row-major subscripts", "[unit]") {
  CHECK(float_of("A[2]", "#declare A = array[3] { 4, 5, 6 }") == 6.0f);
  CHECK(float_of("A[1][2]", "#declare A = array[2][3] { {1, 2, 3}, {4, 5, 6} }") == 6.0f);
  CHECK(float_of("A[1] + dimension_size(A, 1) + dimensions(A)", "#declare A = array[4]; #declare A[1] = 7;") ==
        12.0f);
  CHECK(vec_of("V[0] + V[1]", "#declare V = array[2] { x, <0, 2, 0> }") == Vec3(1, 2, 0));
  CHECK(spheres("#declare O = array[2] { sphere { 0, 1 }, sphere { x, 1 } } object { O[0] } object { O[1] }") == 2);
  CHECK(float_of("R", "#declare A = array[2]; #declare R = 0; #ifdef (A[1]) #declare R = 1; #end") == 0.0f);
  CHECK(float_of("B[0]", "#declare A = array[1] { 1 }; #declare B = A; #declare A[0] = 5;") == 1.0f);  // a copy
}

TEST_CASE("strings with escapes and the string functions", "[unit]") {
  CHECK(float_of("strlen(concat(\"ab\", \"c\", str(12.5, 0, 1)))") == 7.0f);  // "abc12.5"
  CHECK(float_of("strlen(\"a\\\"b\\n\")") == 4.0f);                          // a " b newline
  CHECK(float_of("strlen(str(3, 5, 0)) + strlen(str(3, -5, 2))") == 10.0f);  // "    3", "03.00"
  CHECK(float_of("val(substr(\"x=42.5;\", 3, 4))") == 42.5f);
  CHECK(float_of("asc(chr(65)) + strcmp(\"a\", \"b\") + strcmp(strupr(\"ab\"), \"AB\")") == 64.0f);
  CHECK(float_of("strlen(vstr(3, <1, 2, 3>, \", \", 0, 0))") == 7.0f);  // "1, 2, 3"
  CHECK(float_of("strlen(S)", "#declare S = array[2] { \"abc\", \"de\" }; #declare S = S[0];") == 3.0f);
}

TEST_CASE("user functions and POV-Ray's numeric built-ins", "[unit]") {
  CHECK(float_of("F(2, 3)", "#declare F = function(a, b) { a * b + 1 }") == 7.0f);
  CHECK(float_of("G(1, 2, 3)", "#declare G = function { x + 2 * y + 3 * z }") == 14.0f);
  CHECK(float_of("H(3)", "#declare F = function(a) { a * a } #declare H = function(b) { F(b) + (b < 0 ? 1 : 2) }") ==
        11.0f);
  CHECK(float_of("log(1000) + ln(1)") == Approx(3.0f));  // log is base 10 in POV-Ray
  CHECK(float_of("div(7, 2) + mod(7, 2) + select(-1, 10, 20) + select(0, 1, 2, 3)") == 16.0f);
  CHECK(float_of("bitwise_and(6, 3) + bitwise_or(4, 1) + bitwise_xor(5, 1)") == 11.0f);
  // vrotate turns as `rotate` does: rotate y*90 takes x to -z; vaxis_rotate about y alike.
  CHECK(glm::length(vec_of("vrotate(x, <0, 90, 0>)") - Vec3(0, 0, -1)) < 1e-6f);
  CHECK(glm::length(vec_of("vaxis_rotate(x, y, 90)") - Vec3(0, 0, -1)) < 1e-6f);
  CHECK(glm::length(vec_of("vaxis_rotate(y, x, 90)") - Vec3(0, 0, 1)) < 1e-6f);
  check_error("#declare F = function { internal(3) } #declare A = F(1, 2, 3);", "internal function", 1, 52);
}

TEST_CASE("seed and rand are POV-Ray's generator", "[unit]") {
  // next = next * 1812433253 + 12345 (mod 2^32), value next / (2^32 - 1).
  const double first = 12345.0 / 4294967295.0;
  const double second = static_cast<double>(12345u * 1812433253u + 12345u) / 4294967295.0;
  CHECK(float_of("rand(S)", "#declare S = seed(0);") == Approx(first));
  CHECK(float_of("B", "#declare S = seed(0); #declare A = rand(S); #declare B = rand(S);") == Approx(second));
  // Two streams are independent.
  CHECK(float_of("rand(T)", "#declare S = seed(0); #declare A = rand(S); #declare T = seed(0);") == Approx(first));
}

TEST_CASE("directive errors are reported where they are written", "[unit]") {
  check_error("#else", "#else without #if", 1, 1);
  check_error("sphere { 0, 1 }\n#end", "#end without #if", 2, 1);
  check_error("#while (0) #declare A = 1;", "#while has no #end", 1, 1);
  check_error("#if (0) #declare A = 1; #else #else #end", "does not belong to an #if", 1, 31);
  check_error("#break", "#break outside", 1, 1);
  check_error("#switch (1) sphere { 0, 1 } #end", "must be followed by #case", 1, 13);
  check_error("#macro M(A) A #end #declare B = M();", "parameter A is not optional", 1, 35);
  check_error("#macro M(A) A #end #declare B = M(1, 2);", "takes 1 parameter", 1, 36);
  check_error("#error \"stop here\"", "#error: stop here", 1, 1);
  check_error("#declare A = array[2]; #declare B = A[2];", "outside [0, 2)", 1, 39);
  check_error("#declare A = array[2]; #declare B = A[0];", "has not been assigned", 1, 37);
  check_error("#for (I, 0, 1, 0) #end", "step must not be 0", 1, 16);
  check_error("#declare A = substr(\"abc\", 3, 2);", "outside the string", 1, 28);
  check_error("#read (F, A)", "#read", 1, 1);
  check_error("#declare A = now;", "depend on when it is rendered", 1, 14);
  Scene s = load_scene_from_string("#warning concat(\"look \", str(1, 0, 0))\nsphere { 0, 1 }", "w.pov");
  bool found = false;
  for (const std::string& w : s.warnings) found = found || w.find("w.pov:1:1: warning: #warning: look 1") == 0;
  CHECK(found);
}

TEST_CASE("the step budget stops a loop that never ends at the loop", "[unit]") {
  LoadOptions small;
  small.max_steps = 100000;
  SceneError e = error_of("#declare I = 0;\n#while (1)\n  #declare I = I + 1;\n#end", small);
  CHECK(e.message().find("more than 100000 tokens") != std::string::npos);
  CHECK(e.message().find("inside this #while loop") != std::string::npos);
  CHECK(e.line() == 2);
  CHECK(e.column() == 1);
  // A macro that calls itself without end runs out of frames, at the call.
  e = error_of("#macro R() R() #end\nR()", small);
  CHECK(e.message().find("open at once") != std::string::npos);
  CHECK(e.line() == 1);
  // A finite loop well within the budget is fine; the default budget is documented.
  CHECK_NOTHROW(load_scene_from_string("#for (I, 1, 1000) #declare A = I; #end", "ok.pov", small));
  CHECK(LoadOptions{}.max_steps == sdl::kMaxSteps);
  CHECK(sdl::kMaxSteps == 50000000u);
}

TEST_CASE("the step budget counts what is read again and not a long file read once", "[unit]") {
  LoadOptions small;
  small.max_steps = 1000;
  std::string sum = "0";  // 301 numbers and 300 '+': 601 tokens
  for (int k = 0; k < 300; ++k) sum += " + 1";
  // Read once, a file longer than the budget loads (its size is bounded by --max-scene-size).
  CHECK_NOTHROW(load_scene_from_string("#declare A = " + sum + "; #declare B = " + sum + ";", "long.pov", small));
  // Read again, the same tokens count: a loop's later rounds, every call of a macro (its recorded body).
  CHECK(error_of("#for (I, 1, 3) #declare A = " + sum + "; #end", small).message().find("more than 1000 tokens") !=
        std::string::npos);
  CHECK(error_of("#macro M() #declare A = " + sum + "; #end M() M()", small).message().find("more than 1000 tokens") !=
        std::string::npos);
  // A file included inside a loop is read again at every round.
  const auto dir = std::filesystem::temp_directory_path() / ("ris_steps_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  {
    std::ofstream inc(dir / "sum.inc");
    inc << "#declare A = " << sum << ";\n";
  }
  const std::string include = "#include \"" + (dir / "sum.inc").string() + "\"";
  CHECK_NOTHROW(load_scene_from_string(include + " " + include, "inc.pov", small));
  CHECK(error_of("#for (I, 1, 2) " + include + " #end", small).message().find("more than 1000 tokens") !=
        std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the standard include files are read as they ship", "[unit]") {
  if (!povray_includes_installed()) {
    WARN("povray-includes is not installed: the include files were not read");
    return;
  }
  // colors.inc from the file (its #ifndef guard, #version save and restore, its macros) gives the
  // built-in table's values; math.inc, transforms.inc, strings.inc and arrays.inc parse and work.
  CHECK(vec_of("<Red.red, Gray50.green, DimGray.blue>", "#include \"colors.inc\"") == Vec3(1, 0.5f, 0.329412f));
  CHECK(float_of("version", "#version 3.7; #include \"colors.inc\" #include \"math.inc\"") == Approx(3.7f));
  CHECK(float_of("even(4) + odd(4) + sind(90)", "#include \"math.inc\"") == Approx(2.0f));
  CHECK(float_of("strlen(CRGBStr(<1, 0, 0>, 0, 1))", "#include \"strings.inc\"") == 28.0f);  // "color rgb <   1.0, 0.0, 0.0>"
  CHECK(glm::length(vec_of("vtransform(x, transform { rotate z * 90 })", "#include \"transforms.inc\"") -
                    Vec3(0, 1, 0)) < 1e-6f);
}

namespace {
bool warned(const Scene& s, const std::string& words) {
  for (const std::string& w : s.warnings)
    if (w.find(words) != std::string::npos) return true;
  return false;
}
}  // namespace

TEST_CASE("#write takes its items with or without commas and writes nothing", "[unit]") {
  Scene s = load_scene_from_string(
      "#fopen F \"never_written.txt\" write\n#write (F, \"a\", 1, <1, 2, 3>)\n#write (F \"b\" 2 \"\\n\")\n"
      "#fclose F\nsphere { 0, 1 }",
      "w.pov");
  CHECK(s.spheres.size() == 1);
  CHECK(warned(s, "not written"));
  CHECK_FALSE(std::filesystem::exists("never_written.txt"));
  check_error("#fopen F \"x.txt\" write #write (F, \"a\"", "unterminated #write", 1, 24);
}

TEST_CASE("a deprecated identifier is declared and warns where it is used", "[unit]") {
  const std::string decl = "#declare deprecated once \"use R2\" R = 2;\n#declare deprecated \"old\" P = pigment { rgb 1 }\n";
  CHECK(float_of("R", decl) == 2.0f);
  Scene s = load_scene_from_string(decl + "sphere { 0, R pigment { P } }", "d.pov");
  REQUIRE(s.spheres.size() == 1);
  CHECK(warned(s, "d.pov:3:25: warning: 'P': old"));
  Scene unused = load_scene_from_string(decl + "sphere { 0, 1 }", "d.pov");
  CHECK_FALSE(warned(unused, "'P': old"));
  // `deprecated` alone is an identifier like any other.
  CHECK(float_of("deprecated", "#declare deprecated = 3;") == 3.0f);
}

TEST_CASE("a directive right after an array's size runs after the array is declared", "[unit]") {
  // No ';' follows `array[N]`: the #while after it already assigns its elements.
  CHECK(float_of("A[1]", "#declare A = array[2]\n#declare H = 0;\n#while (H < 2) #declare A[H] = 10 + H; #declare H = H + 1; #end") ==
        11.0f);
}

TEST_CASE("the commas of a vector are optional as in POV-Ray", "[unit]") {
  const Vec3 v = vec_of("<A B -1>", "#declare A = 2; #declare B = 3;");
  CHECK(v.x == 2.0f);
  CHECK(v.y == 2.0f);  // B -1 is one expression: 3 - 1
  CHECK(v.z == 0.0f);
  CHECK(vec_of("<1 2 3>") == Vec3(1.0f, 2.0f, 3.0f));
}
