// Tests of common/run/cli: the shared render options, their errors (exit 2 with a message), and the
// output checks that must reject a run before anything is rendered.
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/image/image_io.hpp"
#include "common/run/cli.hpp"
#include "common/run/output.hpp"

namespace {

struct Parsed {
  ris::Cli::Status status;
  std::string message;
  ris::RenderOptions options;
};

Parsed parse_render(const std::vector<std::string>& args) {
  Parsed p;
  ris::Cli cli("ch99_test", "test program");
  cli.add_render_options(&p.options);
  p.status = cli.try_parse(args, &p.message);
  return p;
}

std::string scratch_dir() {
  std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/cli";
  std::filesystem::create_directories(dir);
  return dir;
}

std::string touch(const std::string& name) {
  std::string path = scratch_dir() + "/" + name;
  std::ofstream(path) << "// scene\n";
  return path;
}

}  // namespace

TEST_CASE("render options parse", "[unit]") {
  std::string scene = touch("scene.pov");
  Parsed p = parse_render({"--size", "64x32", "--spp=7", "--seed", "18446744073709551615", "--threads",
                           "2", "--out", "a.png", "--out", "b.exr", "--quiet", "--time", "1.5",
                           "--include", "inc", scene});
  REQUIRE(p.status == ris::Cli::Status::Ok);
  CHECK(p.options.width == 64);
  CHECK(p.options.height == 32);
  CHECK(p.options.spp == 7u);
  CHECK(p.options.spp_given);
  CHECK(p.options.seed == 18446744073709551615ull);
  CHECK(p.options.threads == 2);
  CHECK(p.options.outputs == std::vector<std::string>{"a.png", "b.exr"});
  CHECK(p.options.quiet);
  CHECK(p.options.time_budget == 1.5);
  CHECK(p.options.include_dirs == std::vector<std::string>{"inc"});
  CHECK(p.options.scene == scene);

  Parsed d = parse_render({scene});
  REQUIRE(d.status == ris::Cli::Status::Ok);
  CHECK(d.options.width == 320);
  CHECK(d.options.height == 240);
  CHECK(d.options.spp == 16u);
  CHECK_FALSE(d.options.spp_given);
}

TEST_CASE("chapter options and help", "[unit]") {
  ris::Cli cli("ch07_mis", "direct light by MIS");
  std::string strategy = "mis";
  float beta = 2;
  int depth = 5;
  bool per_bounce = false;
  cli.add_choice("strategy", {"light", "bsdf", "mis"}, &strategy, "the strategy");
  cli.add_float("beta", &beta, "power heuristic exponent", 0.0f, 100.0f);
  cli.add_int("--max-depth", &depth, "scattering events", 0, 1000);
  cli.add_flag("per-bounce", &per_bounce, "one image per bounce");
  std::string message;
  REQUIRE(cli.try_parse({"--strategy", "bsdf", "--beta=3.5", "--max-depth", "0", "--per-bounce"},
                        &message) == ris::Cli::Status::Ok);
  CHECK(strategy == "bsdf");
  CHECK(beta == 3.5f);
  CHECK(depth == 0);
  CHECK(per_bounce);
  CHECK(cli.given("beta"));
  CHECK(cli.given("--max-depth"));

  ris::Cli help("ch07_mis", "direct light by MIS");
  help.add_choice("strategy", {"light", "bsdf", "mis"}, &strategy, "the strategy");
  REQUIRE(help.try_parse({"--help"}, &message) == ris::Cli::Status::Help);
  CHECK(message.find("usage: ch07_mis") != std::string::npos);
  CHECK(message.find("--strategy light|bsdf|mis") != std::string::npos);
}

TEST_CASE("bad options give clear messages", "[unit]") {
  std::string scene = touch("scene.pov");
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  std::vector<Case> cases = {
      {{"--spp", "0", scene}, "--spp: '0' is outside"},
      {{"--spp", "abc", scene}, "--spp: 'abc' is not a non-negative integer"},
      {{"--spp", "-3", scene}, "--spp: '-3' is not a non-negative integer"},
      {{"--spp", "12x", scene}, "'12x' is not"},
      {{"--size", "100", scene}, "--size: '100' is not of the form WxH"},
      {{"--size", "0x10", scene}, "must be in [1, 65536]"},
      {{"--time", "nan", scene}, "--time: 'nan' is not a finite number"},
      {{"--time", "-1", scene}, "--time: '-1' is outside [0, 1e+07]"},
      {{"--threads", "5000", scene}, "--threads: '5000' is outside [0, 4096]"},
      {{"--bogus", scene}, "unknown option '--bogus'"},
      {{"-x", scene}, "unknown option '-x'"},
      {{"--quiet=1", scene}, "takes no value"},
      {{scene, "--spp"}, "needs a value"},
      {{"--seed", "1", "--seed", "2", scene}, "given twice"},
      {{}, "missing argument SCENE.pov"},
      {{scene, "extra.pov"}, "unexpected argument 'extra.pov'"},
      {{"--out", "x.jpg", scene}, "unknown extension"},
      {{"--ref", "r.png", scene}, "must be .exr or .pfm"},
      {{"--ref", scratch_dir() + "/missing.pfm", scene}, "no such file"},
  };
  for (const Case& c : cases) {
    Parsed p = parse_render(c.args);
    INFO("expected: " << c.expected << "\ngot: " << p.message);
    CHECK(p.status == ris::Cli::Status::Error);
    CHECK(p.message.rfind("ch99_test: error: ", 0) == 0);
    CHECK(p.message.find(c.expected) != std::string::npos);
  }
}

TEST_CASE("an output that is a directory or an input is rejected", "[unit]") {
  std::string dir = scratch_dir();
  std::string scene = touch("scene.pov");
  std::string ref = touch("ref.pfm");
  std::string subdir = dir + "/out.png";
  std::filesystem::create_directories(subdir);
  struct Case {
    std::vector<std::string> args;
    std::string expected;
  };
  std::vector<Case> cases = {
      {{"--out", subdir, scene}, "is a directory"},
      {{"--out", dir + "/", scene}, "is a directory"},
      {{"--out", dir + "/nowhere/a.png", scene}, "does not exist"},
      {{"--ref", ref, "--out", ref, scene}, "is the reference image"},
      {{"--ref", ref, "--out", dir + "/../cli/ref.pfm", scene}, "is the reference image"},
      {{"--stats", scene, scene}, "--stats " + scene + ": is the input scene"},
      {{"--out", dir + "/a.pfm", "--out", dir + "/a.pfm", scene}, "given twice"},
  };
  for (const Case& c : cases) {
    Parsed p = parse_render(c.args);
    INFO("expected: " << c.expected << "\ngot: " << p.message);
    CHECK(p.status == ris::Cli::Status::Error);
    CHECK(p.message.find(c.expected) != std::string::npos);
  }
  // The scene file with a renderable extension is refused as an output too.
  std::string pfm_scene = touch("scene_as.pfm");
  Parsed p = parse_render({"--out", pfm_scene, pfm_scene});
  CHECK(p.status == ris::Cli::Status::Error);
  CHECK(p.message.find("is the input scene") != std::string::npos);
}

TEST_CASE("parse exits 2 on a bad option or reference and 0 on help", "[unit]") {
  auto run_child = [](std::vector<std::string> args, std::string* err) {
    std::string err_path = scratch_dir() + "/stderr.txt";
    std::fflush(nullptr);
    pid_t pid = fork();
    if (pid == 0) {
      std::FILE* f = std::freopen(err_path.c_str(), "w", stderr);
      std::FILE* o = std::freopen("/dev/null", "w", stdout);
      if (f == nullptr || o == nullptr) _exit(99);
      ris::RenderOptions options;
      ris::Cli cli("ch99_test", "test program");
      cli.add_render_options(&options);
      std::vector<char*> argv;
      std::string name = "ch99_test";
      argv.push_back(name.data());
      for (std::string& a : args) argv.push_back(a.data());
      cli.parse(static_cast<int>(argv.size()), argv.data());
      ris::load_reference_or_exit(cli.program(), options);
      _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    std::ifstream in(err_path);
    err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  std::string err;
  CHECK(run_child({"--spp", "zero", "scene.pov"}, &err) == 2);
  CHECK(err.find("ch99_test: error: --spp: 'zero'") != std::string::npos);
  CHECK(run_child({"--help"}, &err) == 0);
  CHECK(err.empty());

  // A reference of the wrong size, or a broken one, is refused before rendering.
  std::string ref = scratch_dir() + "/ref4x4.pfm";
  ris::write_image(ref, ris::Image(4, 4, ris::Rgb(0.5f)));
  CHECK(run_child({"--size", "8x8", "--ref", ref, "scene.pov"}, &err) == 2);
  CHECK(err.find("ch99_test: error: --ref " + ref + ": the reference is 4x4 but --size is 8x8") !=
        std::string::npos);
  CHECK(run_child({"--size", "4x4", "--ref", ref, "scene.pov"}, &err) == 0);
  std::string broken = touch("broken.pfm");
  CHECK(run_child({"--size", "4x4", "--ref", broken, "scene.pov"}, &err) == 2);
  CHECK(err.find("not a PFM file") != std::string::npos);
}
