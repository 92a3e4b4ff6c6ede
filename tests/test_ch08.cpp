// Chapter 08, path tracing with BSDF sampling only: the furnace's truncated Neumann series, which
// this chapter computes exactly (the Lambert weight is the albedo, so every path carries exactly
// r^j Le); the per-bounce images summing to the full image; delta lights (which it cannot see);
// thread determinism; the binary's command line and every repository scene. The floor under lights
// against closed forms is in test_ch09.cpp, for both chapters.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "chapters/08_path_tracing/path_tracing.hpp"
#include "common/image/film.hpp"
#include "common/image/image_io.hpp"
#include "common/scene/loader.hpp"
#include "tests/support/chapter_binary.hpp"

using namespace ris;

namespace {

using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

std::string out_dir(const std::string& name) {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/ch08_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Image render_furnace(int max_depth, uint64_t* nonfinite) {
  const Scene scene = load_scene(std::string(RIS_SOURCE_DIR) + "/scenes/furnace.pov");
  const World world(scene, 2);
  const ch08::PathTracer tracer{world, fixed_camera_rays(scene.camera, 12, 9), max_depth};
  RenderSettings rs;
  rs.spp = 8;
  rs.threads = 2;
  rs.progress = false;
  Film film(12, 9);
  const RenderResult r = render(rs, film, std::cref(tracer));
  *nonfinite = r.nonfinite;
  return film.mean_image();
}

}  // namespace

TEST_CASE("ch08 in the furnace gives exactly Le (1 + r + ... + r^K) at K = 0 1 3 and 32",
          "[analytic][exercise][ch08][ex_throughput_update]") {
  // scenes/furnace.pov: r = 0.5, Le = 1 on the whole closed sphere. Lambert's BSDF weight is
  // exactly r, and every ray hits the sphere, so every sample is the truncated series itself: the
  // test is exact (the sums 1, 1.5, 1.875 are exact in float; K = 32 is 2 - 2^-32).
  for (int k : {0, 1, 3, 32}) {
    uint64_t nonfinite = 1;
    const Image img = render_furnace(k, &nonfinite);
    CHECK(nonfinite == 0);
    const double expected = (1 - std::pow(0.5, k + 1)) / (1 - 0.5);
    int wrong = 0;
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x)
        for (int c = 0; c < 3; ++c) wrong += std::abs(img.at(x, y)[c] - expected) > 1e-6 * expected;
    INFO("K = " << k << " expected " << expected << " pixel (0, 0) " << img.at(0, 0).r);
    CHECK(wrong == 0);
  }
}

TEST_CASE("ch08 per-bounce images sum to the full image and bounce 0 is the emission seen",
          "[unit][ch08]") {
  const std::string dir = out_dir("per_bounce");
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  const std::string common = bin("ch08_path_tracing") + " --quiet --size 40x30 --spp 8 --seed 3 ";
  REQUIRE(run(common + "--max-depth 3 --per-bounce --out " + dir + "/full.pfm --out " + dir +
              "/full.png " + scene) == 0);
  REQUIRE(run(common + "--max-depth 0 --out " + dir + "/direct.pfm " + scene) == 0);
  for (int j = 0; j <= 3; ++j)
    CHECK(std::filesystem::exists(dir + "/full_bounce" + std::to_string(j) + ".png"));
  CHECK_FALSE(std::filesystem::exists(dir + "/full_bounce4.pfm"));
  const Image full = read_image(dir + "/full.pfm");
  Image sum(full.width(), full.height());
  double term_means[4] = {0, 0, 0, 0};
  for (int j = 0; j <= 3; ++j) {
    const Image term = read_image(dir + "/full_bounce" + std::to_string(j) + ".pfm");
    REQUIRE(term.width() == full.width());
    for (int y = 0; y < full.height(); ++y)
      for (int x = 0; x < full.width(); ++x) {
        sum.at(x, y) += term.at(x, y);
        term_means[j] += term.at(x, y).r;
      }
  }
  // The same samples: the sum differs only by the rounding of the per-film means (double, stored as
  // float), a few float ulps.
  double max_rel = 0;
  for (int y = 0; y < full.height(); ++y)
    for (int x = 0; x < full.width(); ++x)
      for (int c = 0; c < 3; ++c)
        max_rel = std::max(max_rel, std::abs(double(sum.at(x, y)[c]) - full.at(x, y)[c]) /
                                        (1e-30 + std::abs(double(full.at(x, y)[c]))));
  INFO("max relative difference " << max_rel);
  CHECK(max_rel < 1e-5);
  // Every term carries light in the Cornell box (its walls see the lamp after 1, 2, 3 bounces).
  for (int j = 0; j <= 3; ++j) CHECK(term_means[j] > 0);
  // Bounce 0 is what --max-depth 0 renders: the same camera rays, the emitters they hit.
  CHECK(slurp(dir + "/full_bounce0.pfm") == slurp(dir + "/direct.pfm"));
}

TEST_CASE("ch08 cannot see delta lights: a scene lit by a PointLight is black with a warning",
          "[unit][ch08]") {
  const std::string dir = out_dir("delta");
  {
    std::ofstream f(dir + "/point.pov");
    f << "#version 3.7;\n#include \"ris.inc\"\n"
         "camera { location <0, 2, -3> look_at <0, 0, 0> }\n"
         "plane { y, 0 texture { pigment { rgb 0.8 } finish { diffuse 1 } } }\n"
         "PointLight(<0, 1, 0>, 5)\nlight_source { <1, 2, 0>, rgb 1 }\n";
  }
  const int status =
      std::system((bin("ch08_path_tracing") + " --quiet --size 16x12 --spp 2 --stats " + dir +
                   "/point.json --out " + dir + "/point.pfm " + dir + "/point.pov > /dev/null 2> " +
                   dir + "/stderr.txt")
                      .c_str());
  REQUIRE(status == 0);
  CHECK(slurp(dir + "/stderr.txt").find("warning: the scene has only delta lights") !=
        std::string::npos);
  const std::string json = slurp(dir + "/point.json");
  const Image img = read_image(dir + "/point.pfm");
  int lit = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) lit += max_component(img.at(x, y)) != 0.0f;
  CHECK(lit == 0);
  CHECK(json.find("point_lights") == std::string::npos);
  // The Cornell box has an area light: no warning there.
  const std::string cornell = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  REQUIRE(std::system((bin("ch08_path_tracing") + " --quiet --size 8x6 --spp 1 " + cornell +
                       " > /dev/null 2> " + dir + "/stderr2.txt")
                          .c_str()) == 0);
  CHECK(slurp(dir + "/stderr2.txt").find("warning") == std::string::npos);
}

TEST_CASE("ch08 images and per-bounce images are bit-identical for 1 and 2 threads",
          "[unit][ch08]") {
  const std::string dir = out_dir("threads");
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/glass.pov";
  for (int t = 1; t <= 2; ++t)
    REQUIRE(run(bin("ch08_path_tracing") + " --quiet --size 40x30 --spp 3 --seed 5 --max-depth 4 " +
                "--per-bounce --threads " + std::to_string(t) + " --out " + dir + "/t" +
                std::to_string(t) + ".pfm " + scene) == 0);
  for (const std::string suffix : {"", "_bounce0", "_bounce2", "_bounce4"}) {
    const std::string a = slurp(dir + "/t1" + suffix + ".pfm"),
                      b = slurp(dir + "/t2" + suffix + ".pfm");
    INFO("image t?" << suffix);
    CHECK(a.size() > 40 * 30 * 12);
    CHECK(a == b);
  }
}

TEST_CASE("ch08 exits 2 on a bad option or a bad scene and writes nothing", "[unit][ch08]") {
  const std::string dir = out_dir("bad");
  {
    std::ofstream bad(dir + "/bad.pov");
    bad << "#version 3.7;\nsphere { <0, 0, 0>, }\n";
  }
  const std::string good = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";
  const std::string outs = " --per-bounce --out " + dir + "/a.png --stats " + dir + "/a.json ";
  CHECK(run(bin("ch08_path_tracing") + outs + dir + "/bad.pov") == 2);
  CHECK(run(bin("ch08_path_tracing") + outs + dir + "/missing.pov") == 2);
  CHECK(run(bin("ch08_path_tracing") + " --max-depth -1" + outs + good) == 2);
  CHECK(run(bin("ch08_path_tracing") + " --max-depth two" + outs + good) == 2);
  CHECK(run(bin("ch08_path_tracing") + " --per-bounce=yes" + outs + good) == 2);
  CHECK(run(bin("ch08_path_tracing") + " --max-depth 65" + outs + good) == 2);
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    files += e.path().filename() != "bad.pov";
  CHECK(files == 0);
}

TEST_CASE("ch08 renders every scene with no nonfinite samples and names its strategy",
          "[unit][ch08]") {
  const std::filesystem::path dir = std::filesystem::path(RIS_SOURCE_DIR) / "scenes";
  int scenes = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".pov") continue;
    const std::string stats =
        std::string(RIS_TEST_OUTPUT_DIR) + "/ch08_scene_" + entry.path().stem().string() + ".json";
    INFO(entry.path().string());
    REQUIRE(run(bin("ch08_path_tracing") +
                " --quiet --size 32x24 --spp 2 --threads 2 --max-depth 8 " + "--stats " + stats +
                " " + entry.path().string()) == 0);
    const std::string json = slurp(stats);
    CHECK(json.find("\"nonfinite_samples\": 0") != std::string::npos);
    CHECK(json.find("\"max_depth\": 8") != std::string::npos);
    CHECK(json.find("\"sampling\": \"bsdf\"") != std::string::npos);
    ++scenes;
  }
  CHECK(scenes >= 5);
}
