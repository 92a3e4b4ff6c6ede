// Every chapter that samples lights refuses, before any work, a scene whose emitters Lights cannot
// sample for it (common/run/chapter_scene.hpp load_chapter_lights): "PROGRAM: error: SCENE: why", exit
// 2, nothing written. Here an emissive sphere that moves over the shutter. And each takes
// --light-selection power|uniform and names the choice in its stats.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdlib>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/support/chapter_binary.hpp"

TEST_CASE("chapters that sample lights refuse a moving emitter with exit 2 and write nothing", "[unit]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "chapter_lights";
  fs::create_directories(dir);
  const fs::path scene = dir / "moving_emitter.pov";
  std::ofstream(scene) << "#version 3.7;\ncamera { location -5*z look_at 0 }\n"
                          "sphere { 0, 1 texture { pigment { rgb 1 } finish { ambient 0 diffuse 0 emission 1 } }"
                          " translate clock*x }\n"
                          "plane { y, -1 texture { pigment { rgb 0.5 } finish { ambient 0 diffuse 1 } } }\n";
  for (const char* program : {"ch03_area_lights", "ch07_mis", "ch09_next_event", "ch10_path_mis",
                              "ch11_russian_roulette", "ch12_light_tracing", "ch13_bidirectional"}) {
    INFO(program);
    const fs::path out = dir / (std::string(program) + ".pfm"), err = dir / (std::string(program) + ".err");
    fs::remove(out);
    const std::string cmd = ris::test::bin(program) + " --size 8x8 --spp 1 --out " + out.string() + " " +
                            scene.string() + " > /dev/null 2> " + err.string();
    const int status = std::system(cmd.c_str());
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    CHECK(!fs::exists(out));
    const std::string message = ris::test::slurp(err.string());
    CHECK(message.find(std::string(program) + ": error: " + scene.string() + ": emissive sphere 0: it moves") !=
          std::string::npos);
  }
}

TEST_CASE("chapters that sample lights take --light-selection and name it in the stats' strategy", "[unit]") {
  // --light-selection power|uniform is parsed once (Cli::add_light_selection) for the seven chapters
  // and reaches the stats through ChapterRun: the default is power; another value exits 2 with
  // nothing written.
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "chapter_light_selection";
  fs::create_directories(dir);
  const std::string scene = std::string(RIS_SOURCE_DIR) + "/scenes/veach_mis.pov";
  for (const char* program : {"ch03_area_lights", "ch07_mis", "ch09_next_event", "ch10_path_mis",
                              "ch11_russian_roulette", "ch12_light_tracing", "ch13_bidirectional"}) {
    for (const char* selection : {"", "power", "uniform", "luminance"}) {
      INFO(program << " --light-selection '" << selection << "'");
      const fs::path stats = dir / (std::string(program) + "_" + selection + ".json");
      fs::remove(stats);
      const std::string option = *selection ? std::string(" --light-selection ") + selection : "";
      // ch03 and ch07 compute direct light only: no --max-depth.
      const bool paths = std::string(program) != "ch03_area_lights" && std::string(program) != "ch07_mis";
      const std::string cmd = ris::test::bin(program) + " --quiet --size 12x8 --spp 1" +
                              (paths ? " --max-depth 2" : "") + option + " --stats " + stats.string() + " " +
                              scene + " > /dev/null 2>&1";
      const int status = std::system(cmd.c_str());
      REQUIRE(WIFEXITED(status));
      if (std::string(selection) == "luminance") {
        CHECK(WEXITSTATUS(status) == 2);
        CHECK(!fs::exists(stats));
        continue;
      }
      REQUIRE(WEXITSTATUS(status) == 0);
      const std::string expected = std::string("\"light_selection\": \"") + (*selection ? selection : "power") + "\"";
      CHECK(ris::test::slurp(stats.string()).find(expected) != std::string::npos);
    }
  }
}
