// Many samples into one pixel without drift, end to end (docs/analytic-oracles.md § D.11):
// ch03_area_lights renders a 1 x 1 image of an emitter of radiance 0.1 (not a binary fraction) that
// fills the view, with 10^6 samples. Every sample is 0.1f, so the pixel must be 0.1f exactly: a
// float sum would have drifted by percents (at 1e5 its ulp is 0.008), the film's double sum does
// not. The stats must count every sample. (test_film.cpp puts 1e7 varying samples into one pixel of
// the Film itself; through the binary 1e7 samples in one pixel take 30 s, because render() starts
// its threads for every pass of at most 64 samples.)
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/image/image_io.hpp"
#include "tests/support/chapter_binary.hpp"

namespace fs = std::filesystem;
using ris::test::bin;
using ris::test::run;
using ris::test::slurp;

TEST_CASE("1e6 samples of a constant emitter into one pixel give its radiance exactly", "[stability][ch03]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/stability_accumulation";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/wall.pov")
      << "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
         "camera { orthographic location <0, 0, -5> look_at <0, 0, 0> right x*2 up y*2 }\n"
         "polygon { 5, <-3, -3, 0>, <3, -3, 0>, <3, 3, 0>, <-3, 3, 0>, <-3, -3, 0>\n"
         "  texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 0.1 } } }\n";
  REQUIRE(run(bin("ch03_area_lights") + " --quiet --size 1x1 --spp 1000000 --threads 1 --out " + dir +
              "/wall.pfm --stats " + dir + "/wall.json " + dir + "/wall.pov") == 0);
  const ris::Image image = ris::read_image(dir + "/wall.pfm");
  REQUIRE(image.width() == 1);
  const std::string json = slurp(dir + "/wall.json");
  CHECK(json.find("\"samples\": 1000000,") != std::string::npos);
  CHECK(json.find("\"nonfinite_samples\": 0,") != std::string::npos);
  for (int c = 0; c < 3; ++c) CHECK(image.at(0, 0)[c] == 0.1f);
}
