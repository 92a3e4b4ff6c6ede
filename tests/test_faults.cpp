// Faults (DESIGN.md § Command line), for every chapter binary in <build>/bin that renders
// a scene (ch[0-9][0-9]_* whose usage names a SCENE):
//  - SIGINT during a render: exit 130, the image and the stats written, and the stats' sample count
//    is the count that is in the image. The image is checked pixel by pixel: a pixel sample is a
//    pure function of (pixel, sample index, seed) (sampler.hpp, Random), and the film adds a pixel's
//    samples in index order, so every pixel of the interrupted image must equal bit for bit the
//    same pixel of a fixed-count render at the stats' spp or at its max_pixel_samples, and the
//    number of pixels at the larger count must be what the stats' `samples` says. Light tracing
//    splats anywhere, so there the per-pixel splat sums must lie between the two renders'.
//  - `--time T`: the render stops within one tile's time of the budget (render.hpp): measured by
//    the stats' render seconds and by the wall clock around the whole process.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "common/image/image_io.hpp"
#include "common/run/render.hpp"
#include "tests/support/chapter_binary.hpp"

namespace fs = std::filesystem;
using ris::test::slurp;

namespace {

// Every chapter binary that renders a scene, and whether it has a --sampler option.
struct Chapter {
  std::string name;
  bool has_sampler = false;
};

std::vector<Chapter> rendering_chapters() {
  static const std::regex chapter_name("ch[0-9][0-9]_.*");
  std::vector<Chapter> list;
  for (const auto& e : fs::directory_iterator(RIS_BIN_DIR)) {
    const std::string name = e.path().filename().string();
    if (!std::regex_match(name, chapter_name) || access(e.path().c_str(), X_OK) != 0) continue;
    // One file per process: CTest may run this file's test cases in parallel.
    const std::string help_file =
        std::string(RIS_TEST_OUTPUT_DIR) + "/faults_help_" + name + "_" + std::to_string(getpid()) + ".txt";
    REQUIRE(std::system(("timeout -k 5 20 " + e.path().string() + " --help > " + help_file + " 2>&1").c_str()) == 0);
    const std::string help = slurp(help_file);
    fs::remove(help_file);
    if (help.find("SCENE") == std::string::npos) continue;
    list.push_back({name, help.find("--sampler") != std::string::npos});
  }
  return list;
}

// A child process with stdout and stderr in files.
pid_t spawn(const std::vector<std::string>& args, const std::string& out_file, const std::string& err_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::freopen(out_file.c_str(), "w", stdout);
    std::freopen(err_file.c_str(), "w", stderr);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits at most `timeout_s` for the child; kills it after that. Its exit status, or -1 when it was
// killed by a signal or had to be killed.
int wait_for(pid_t pid, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits until process `pid` catches SIGINT (bit 1 of SigCgt in /proc/PID/status), at most
// timeout_s seconds; false if it never did or ended first.
bool wait_for_sigint_handler(pid_t pid, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < timeout_s) {
    std::smatch m;
    const std::string status = slurp("/proc/" + std::to_string(pid) + "/status");
    if (std::regex_search(status, m, std::regex("SigCgt:\\s*([0-9a-fA-F]+)")) &&
        (std::stoull(m[1].str(), nullptr, 16) & (1ull << (SIGINT - 1))) != 0)
      return true;
    if (status.find("State:\tZ") != std::string::npos || status.empty()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// A number in a flat JSON text: "key": value (the first occurrence; NaN when missing).
double json_number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": ([-+0-9.eE]+)"))) return std::nan("");
  return std::stod(m[1].str());
}

const std::string kScene = std::string(RIS_SOURCE_DIR) + "/scenes/cornell_box.pov";

}  // namespace

TEST_CASE("SIGINT writes the image and stats with the true sample count and exits 130", "[unit]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/faults_sigint";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const int w = 48, h = 36;
  for (const Chapter& c : rendering_chapters()) {
    INFO(c.name);
    std::vector<std::string> base = {ris::test::bin(c.name), "--quiet", "--size", std::to_string(w) + "x" +
                                     std::to_string(h), "--seed", "7", "--threads", "2"};
    if (c.has_sampler) base.insert(base.end(), {"--sampler", "random"});
    // Bidirectional path tracing (ch13) adds camera paths' means and splats in one image: its
    // strategies' images (--strategies-out) are each of one kind and are checked one by one.
    const bool strategies = c.name == "ch13_bidirectional";
    if (strategies) base.insert(base.end(), {"--max-depth", "3"});
    auto strategies_dir = [&](const std::string& run) { return dir + "/" + c.name + "_strategies_" + run; };
    const std::string image = dir + "/" + c.name + ".pfm", stats = dir + "/" + c.name + ".json";
    std::vector<std::string> args = base;
    if (strategies) args.insert(args.end(), {"--strategies-out", strategies_dir("interrupted")});
    args.insert(args.end(), {"--spp", "1000000", "--out", image, "--stats", stats, kScene});
    // SIGINT once the handler is installed (the render is about to start), and a little later.
    // An interrupt before every pixel has one sample is a true outcome too (spp 0), but then
    // nothing below can be compared: on a loaded machine the interrupt comes later and later.
    std::string json, summary;
    for (const int delay_ms : {300, 1500, 6000}) {
      const pid_t pid = spawn(args, dir + "/" + c.name + ".out", dir + "/" + c.name + ".err");
      REQUIRE(pid > 0);
      REQUIRE(wait_for_sigint_handler(pid, 30));
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      kill(pid, SIGINT);
      const int status = wait_for(pid, 30);
      INFO("stderr: " << slurp(dir + "/" + c.name + ".err"));
      REQUIRE(status == 130);
      json = slurp(stats);
      summary = slurp(dir + "/" + c.name + ".out");
      CHECK(json.find("\"interrupted\": true") != std::string::npos);
      CHECK(summary.find("(interrupted)") != std::string::npos);
      if (json_number(json, "spp") >= 1) break;
    }
    const double spp = json_number(json, "spp"), max_spp = json_number(json, "max_pixel_samples");
    const double samples = json_number(json, "samples");
    REQUIRE(spp >= 1);
    REQUIRE(max_spp >= spp);
    CHECK(max_spp < 1000000);
    CHECK(summary.find(", " + std::to_string(static_cast<long long>(spp)) + " spp,") != std::string::npos);
    const ris::Image got = ris::read_image(image);
    REQUIRE(got.width() == w);
    REQUIRE(got.height() == h);

    // The same pixels from fixed-count renders at both counts.
    std::vector<ris::Image> ref;
    for (double n : {spp, max_spp}) {
      const std::string ref_path = dir + "/" + c.name + "_ref" + std::to_string(static_cast<long long>(n)) + ".pfm";
      std::vector<std::string> ref_args = base;
      if (strategies) ref_args.insert(ref_args.end(), {"--strategies-out", strategies_dir(std::to_string(ref.size()))});
      ref_args.insert(ref_args.end(), {"--spp", std::to_string(static_cast<long long>(n)), "--out", ref_path, kScene});
      REQUIRE(wait_for(spawn(ref_args, dir + "/ref.out", dir + "/ref.err"), 120) == 0);
      ref.push_back(ris::read_image(ref_path));
    }
    CHECK(samples >= spp * w * h);
    CHECK(samples <= max_spp * w * h);
    if (strategies) {
      // Strategies with t >= 2 are means of the camera paths of each pixel: every pixel is one of
      // the two fixed-count renders'. Those with t = 1 are splat sums: between the two.
      int neither = 0, outside = 0;
      for (int n = 2; n <= 5; ++n)
        for (int s_light = 0; s_light < n; ++s_light) {
          const std::string file = "/s" + std::to_string(s_light) + "_t" + std::to_string(n - s_light) + ".pfm";
          const ris::Image part = ris::read_image(strategies_dir("interrupted") + file);
          const ris::Image lo = ris::read_image(strategies_dir("0") + file), hi = ris::read_image(strategies_dir("1") + file);
          const double scale = samples / (double(w) * h);
          for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
              if (n - s_light >= 2) {
                neither += !(part.at(x, y) == lo.at(x, y) || part.at(x, y) == hi.at(x, y));
                continue;
              }
              for (int k = 0; k < 3; ++k) {
                const double sum = part.at(x, y)[k] * scale, s_lo = lo.at(x, y)[k] * spp, s_hi = hi.at(x, y)[k] * max_spp;
                outside += sum < s_lo * (1 - 1e-5) - 1e-30 || sum > s_hi * (1 + 1e-5) + 1e-30;
              }
            }
        }
      CHECK(neither == 0);
      CHECK(outside == 0);
      continue;
    }
    if (json.find("\"nonfinite_splats\"") != std::string::npos) {
      // Light tracing (ch12): the image is the splat sums times W H / samples (film.hpp), and a
      // pixel's splats come from light paths anywhere. Splats are non-negative, so the sums the
      // interrupted image implies lie between those of the two fixed-count renders.
      int outside = 0;
      const double scale = samples / (double(w) * h);
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int k = 0; k < 3; ++k) {
            const double sum = got.at(x, y)[k] * scale, lo = ref[0].at(x, y)[k] * spp, hi = ref[1].at(x, y)[k] * max_spp;
            outside += sum < lo * (1 - 1e-5) - 1e-30 || sum > hi * (1 + 1e-5) + 1e-30;
          }
      CHECK(outside == 0);
      continue;
    }
    long long at_low = 0, at_high = 0, at_both = 0, neither = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const ris::Rgb v = got.at(x, y);
        const bool low = v == ref[0].at(x, y), high = v == ref[1].at(x, y);
        if (low && high) ++at_both;  // e.g. an emitter seen directly: the same at any count
        else if (low) ++at_low;
        else if (high) ++at_high;
        else ++neither;
      }
    INFO("spp " << spp << ", max " << max_spp << ": pixels at the low count " << at_low << ", high " << at_high
                << ", either " << at_both << ", neither " << neither);
    CHECK(neither == 0);
    const double counted = static_cast<double>(at_low + at_both) * spp + static_cast<double>(at_high) * max_spp;
    CHECK(samples >= counted);
    CHECK(samples <= counted + static_cast<double>(at_both) * (max_spp - spp));
  }
}

TEST_CASE("a time budget is kept within one tile's time", "[unit]") {
  const std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/faults_time";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const double budget = 0.5;
  const int threads = 2;
  for (const Chapter& c : rendering_chapters()) {
    INFO(c.name);
    const std::string stats = dir + "/" + c.name + ".json";
    // 160x120: a pass of 64 spp is 1.2M samples, much longer than a 16 x 16 tile of it.
    const std::vector<std::string> args = {ris::test::bin(c.name), "--quiet", "--size", "160x120", "--time",
                                           std::to_string(budget), "--threads", std::to_string(threads), "--stats",
                                           stats, kScene};
    const auto start = std::chrono::steady_clock::now();
    const int status = wait_for(spawn(args, dir + "/" + c.name + ".out", dir + "/" + c.name + ".err"), 60);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO("stderr: " << slurp(dir + "/" + c.name + ".err"));
    REQUIRE(status == 0);
    const std::string json = slurp(stats);
    const double seconds = json_number(json, "seconds"), sps = json_number(json, "samples_per_second");
    const double load = json_number(json, "load_seconds"), build = json_number(json, "build_seconds");
    REQUIRE(sps > 0);
    // The longest a tile can take: 16 x 16 pixels of the largest pass on one thread (a thread
    // runs at sps / threads). Each thread may finish the tile it holds when the budget runs out.
    const double tile = static_cast<double>(ris::kDefaultTileSize * ris::kDefaultTileSize) * ris::kMaxPassSamples *
                        threads / sps;
    INFO("seconds " << seconds << ", wall " << wall << ", tile " << tile << ", samples/s " << sps);
    CHECK(seconds >= budget);
    CHECK(seconds <= budget + 2 * tile + 0.2);
    // The whole process: the render, loading, the BVH, writing the stats and starting up.
    CHECK(wall <= budget + 2 * tile + load + build + 1.0);
  }
}
