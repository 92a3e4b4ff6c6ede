// The closed enclosure far from the unit scale: the furnace of scenes/furnace.pov (a
// sphere of albedo r = 0.5 emitting Le = 1, the camera inside) scaled by 1e-5, scaled by 1e-5 and
// moved 0.3 (3e4 of its own radii away from the origin), and at unit size moved 3e4 from the
// origin. ulp(3e4) is about 0.002 in float, so an enclosure 1e-5 across cannot sit 3e4 from the
// origin itself (test_world.cpp says the same of its random walks). Every chapter with
// `--max-depth` (the path tracers of chapters 08 to 12) must give the K-truncated answer
// Le (1 - r^(K+1)) / (1 - r) (DESIGN.md § Depth convention) within 2 % and no non-finite sample.
// Spawned rays that leak out of the enclosure or re-hit their own surface show as a deficit.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/chapter_binary.hpp"

namespace fs = std::filesystem;
using ris::test::bin;
using ris::test::slurp;

namespace {

// The furnace scaled by `scale` about the origin, then moved by `offset` (along <1, -1, 1>).
std::string furnace(double scale, double offset) {
  char text[1024];
  std::snprintf(text, sizeof text,
                "#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n"
                "camera { location <0.2, -0.1, 0.3> look_at <1, 0.5, 2> right x*4/3 angle 90\n"
                "  scale %.17g translate <%.17g, %.17g, %.17g> }\n"
                "sphere { <0, 0, 0>, 2 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0.5 emission 1 } }\n"
                "  scale %.17g translate <%.17g, %.17g, %.17g> }\n",
                scale, offset, -offset, offset, scale, offset, -offset, offset);
  return text;
}

struct Furnace {
  const char* name;
  double scale, offset;
};

// Renders each furnace with every chapter that has --max-depth and checks the K-truncated answer.
void check_furnaces(const std::vector<Furnace>& cases) {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/stability_enclosure_" + cases[0].name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int depth = 12;
  const double r = 0.5, expected = (1.0 - std::pow(r, depth + 1)) / (1.0 - r);
  int chapters = 0;
  for (const auto& e : fs::directory_iterator(RIS_BIN_DIR)) {
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, std::regex("ch[0-9][0-9]_.*")) || access(e.path().c_str(), X_OK) != 0) continue;
    if (std::system(("timeout 20 " + bin(name) + " --help | grep -q -- --max-depth").c_str()) != 0) continue;
    ++chapters;
    for (const Furnace& c : cases) {
      const std::string scene = dir + "/" + c.name + ".pov", stem = dir + "/" + name + "_" + c.name;
      std::ofstream(scene) << furnace(c.scale, c.offset);
      const std::string cmd = "timeout -k 5 60 " + bin(name) + " --quiet --size 32x24 --spp 8 --threads 2 --max-depth " +
                              std::to_string(depth) + " --stats " + stem + ".json " + scene + " > /dev/null 2> " +
                              stem + ".err";
      const int raw = std::system(cmd.c_str());
      const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
      INFO(name << " " << c.name << ": exit " << status << ", stderr: " << slurp(stem + ".err"));
      REQUIRE(status == 0);
      const std::string json = slurp(stem + ".json");
      CHECK(json.find("\"nonfinite_samples\": 0,") != std::string::npos);
      std::smatch m;
      REQUIRE(std::regex_search(json, m, std::regex("\"mean\": \\[\\s*([-+0-9.eE]+),")));
      const double mean = std::stod(m[1].str());
      INFO("mean " << mean << ", expected " << expected);
      CHECK(std::abs(mean - expected) <= 0.02 * expected);
    }
  }
  if (chapters == 0) WARN("no chapter with --max-depth is built yet: the furnace was not rendered");
}

}  // namespace

TEST_CASE("the furnace at unit size and scaled by 1e-5 keeps Le over 1 minus r within 2 percent", "[stability]") {
  check_furnaces({{"unit", 1, 0}, {"tiny", 1e-5, 0}});
}

// Next-event estimation far from the unit scale (measured before the fix, K = 12, expected 1.99976):
// ch09 1.576 (tiny, moved 0.3) and 1.617 (moved 3e4), ch12 1.543 and 1.605, ch10 and ch11 2.078 and
// 2.084, while ch08 (BSDF sampling only) was exact. Shadow rays toward a sampled light point moved
// only their origin: the light point's own rounding (ulp(3e4) = 0.002) exceeds kShadowEpsilon times
// the distance (2e-4), so the ray hit the light's surface just before its end. Now both ends move
// off their surfaces (shadow_ray in common/lights/lights.hpp; ch12's emitter-to-lens ray likewise).
TEST_CASE("the furnace scaled by 1e-5 and moved 0.3 or moved 3e4 keeps Le over 1 minus r within 2 percent",
          "[stability]") {
  check_furnaces({{"tiny_off", 1e-5, 0.3}, {"far", 1, 3e4}});
}
