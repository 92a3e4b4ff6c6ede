// Every scene in scenes/ with every chapter binary in <build>/bin that renders scenes:
// at 32x24 and 2 spp the stats report nonfinite_samples 0 and the linear image has no NaN or Inf
// pixel. A chapter may refuse a scene it cannot render (say, light tracing through an
// orthographic camera), but only with exit 2, an error message and nothing written.
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "common/image/image_io.hpp"
#include "tests/support/chapter_binary.hpp"

namespace fs = std::filesystem;
using ris::test::bin;
using ris::test::slurp;

TEST_CASE("every scene renders with no nonfinite sample in every chapter or is refused cleanly", "[stability]") {
  static const std::regex chapter_name("ch[0-9][0-9]_.*");
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/nonfinite_scenes";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<fs::path> scenes;
  for (const auto& e : fs::directory_iterator(fs::path(RIS_SOURCE_DIR) / "scenes"))
    if (e.path().extension() == ".pov") scenes.push_back(e.path());
  REQUIRE(scenes.size() >= 10);
  int chapters = 0;
  for (const auto& e : fs::directory_iterator(RIS_BIN_DIR)) {
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, chapter_name) || access(e.path().c_str(), X_OK) != 0) continue;
    const std::string help = dir + "/" + name + "_help.txt";
    REQUIRE(std::system(("timeout -k 5 20 " + bin(name) + " --help > " + help + " 2>&1").c_str()) == 0);
    if (slurp(help).find("SCENE") == std::string::npos) continue;
    ++chapters;
    int rendered = 0;
    for (const fs::path& scene : scenes) {
      const std::string stem = dir + "/" + name + "_" + scene.stem().string();
      const std::string cmd = "timeout -k 5 60 " + bin(name) + " --quiet --size 32x24 --spp 2 --threads 2 --out " +
                              stem + ".pfm --stats " + stem + ".json " + scene.string() + " > /dev/null 2> " +
                              stem + ".err";
      const int raw = std::system(cmd.c_str());
      const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
      const std::string err = slurp(stem + ".err");
      INFO(name << " " << scene.filename().string() << ": exit " << status << ", stderr: " << err);
      REQUIRE((status == 0 || status == 2));
      if (status == 2) {
        CHECK(err.find("error: ") != std::string::npos);
        CHECK(!fs::exists(stem + ".pfm"));
        CHECK(!fs::exists(stem + ".json"));
        continue;
      }
      ++rendered;
      const std::string json = slurp(stem + ".json");
      CHECK(json.find("\"nonfinite_samples\": 0,") != std::string::npos);
      const ris::Image image = ris::read_image(stem + ".pfm");
      CHECK(image.nonfinite_pixels() == 0);
      CHECK(err.find("NaN") == std::string::npos);
    }
    INFO(name << " rendered " << rendered << " of " << scenes.size() << " scenes");
    CHECK(rendered >= 1);
  }
  CHECK(chapters >= 6);
}
