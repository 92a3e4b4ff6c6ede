// The showcase report in a real browser: tools/report.py writes a page from a tiny
// fixture of runs, and tools/check_report.py loads it in headless Chromium. A good fixture passes
// and carries the "what accuracy costs in time" summary with the numbers worked out below; a
// fixture whose image was deleted after the page was written, whose section id is not chNN_name,
// or whose summary lost a chapter's line, must fail.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "common/image/film.hpp"
#include "common/image/metrics.hpp"
#include "common/math.hpp"
#include "common/run/render.hpp"

namespace fs = std::filesystem;

namespace {

// Two runs of one rendering chapter, each with a PNG, a convergence curve and three seeds that
// measured the same, against a reference of RMSE 0.001. Efficiency = 1/(rmse^2 seconds) at the last
// point: run "area" 1/(0.1^2 x 1) = 100, run "solid-angle" 1/(0.05^2 x 2) = 200, so solid-angle wins
// by 2x; its curve falls from 0.1 at 0.5 s to 0.05 at 2 s, slope -0.5, so halving its error takes
// 2^2 = 4 times its 2 s: 8 s. (The reference's noise, removed, changes these by 1e-4.)
constexpr const char* kFixture = R"PY(
import json, os, sys
sys.path.insert(0, os.path.join(sys.argv[1], "tools"))
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import report, showcase
out, chapter_id = sys.argv[2], sys.argv[3]
reference = os.path.join(out, "references", "fixture.exr")
os.makedirs(os.path.dirname(reference))
with open(os.path.join(out, "references", "fixture.json"), "w") as f:
    json.dump({"spp": 64, "noise_rmse": 0.001, "program": "ch03_area_lights"}, f)
curves = {"area": [(0.25, 0.2), (1.0, 0.1)], "solid-angle": [(0.5, 0.1), (2.0, 0.05)]}
runs = []
for i, (name, pts) in enumerate(curves.items()):
    png = os.path.join(out, chapter_id, name + ".png")
    os.makedirs(os.path.dirname(png), exist_ok=True)
    plt.imsave(png, np.full((12, 16, 3), 0.3 + 0.4 * i))
    stats = {"spp": 4, "seconds": pts[-1][0], "effects": ["area_lights"], "nonfinite_samples": 0,
             "error": {"rmse": pts[-1][1]},
             "convergence": [{"spp": 1 << k, "seconds": t, "rmse": e}
                             for k, (t, e) in enumerate(pts)]}
    runs.append(showcase.RunResult(name, "scenes/fixture.pov", stats=stats, images=[png], reference=reference,
                                   replicas=[stats] * 3))
chapter = showcase.Chapter(id=chapter_id, title="fixture", what="a fixture of two runs", runs=[])
unbuilt = showcase.Chapter(id="ch99_unbuilt", title="unbuilt", what="a chapter whose binary is missing", runs=[])
print(report.write_index([(chapter, runs), (unbuilt, [])], out))
)PY";

struct Result {
  int status = -1;
  std::string output;
};

// Runs a shell command, its stdout and stderr captured to a file beside the fixture.
Result run(const std::string& command, const fs::path& log) {
  Result r;
  const int raw = std::system((command + " > '" + log.string() + "' 2>&1").c_str());
  r.status = raw != -1 && WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  r.output = text.str();
  return r;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

// Writes the fixture page into a fresh directory RIS_TEST_OUTPUT_DIR/name and returns that
// directory.
fs::path make_fixture(const std::string& name, const std::string& chapter_id) {
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path script = dir / "fixture.py";
  std::ofstream(script) << kFixture;
  const Result r = run(python() + " '" + script.string() + "' '" + RIS_SOURCE_DIR + "' '" +
                           dir.string() + "' " + chapter_id,
                       dir / "fixture.log");
  INFO(r.output);
  REQUIRE(r.status == 0);
  REQUIRE(fs::exists(dir / "index.html"));
  return dir;
}

Result check_report(const fs::path& dir) {
  INFO("needs Debian's chromium (./ris test installs it: PKGS_TEST)");
  REQUIRE(fs::exists("/usr/bin/chromium"));
  return run(python() + " '" + RIS_SOURCE_DIR + "/tools/check_report.py' '" +
                 (dir / "index.html").string() + "'",
             dir / "check.log");
}

}  // namespace

TEST_CASE("report fixture loads in Chromium with every image and the summary", "[report][unit]") {
  const fs::path dir = make_fixture("report_good", "ch03_area_lights");
  const std::string page = read_file(dir / "index.html");
  // The summary row (one scene): best strategy, its efficiency 200 and 2x the runner-up's over 3
  // seeds (all alike: sd 0), error 0.05 in 2 s, slope -0.5, so 8 s to halve the error.
  const std::string row =
      "fixture</td><td class=\"text\"><b>solid-angle</b></td>"
      "<td><span title=\"3 seeds, min 200, max 200\">200 &plusmn; 0</span></td>"
      "<td><span title=\"3 seeds, min 2, max 2\">2 &plusmn; 0</span></td><td>0.05</td><td>2</td><td>-0.5</td>"
      "<td><span title=\"3 seeds, min 8, max 8\">8 &plusmn; 0</span></td>";
  INFO(page.substr(page.find("<table id=\"summary\">"), 3000));
  CHECK(page.find(row) != std::string::npos);
  // Each run's errors: as measured, the reference's own RMSE, corrected (not flagged: 0.001 < 0.05 / 4).
  CHECK(page.find("<td>0.05</td><td>0.001</td><td>0.04999</td>") != std::string::npos);
  CHECK(page.find("class=\"flag\"") == std::string::npos);
  // Every chapter has its line in the summary, also one that measured nothing.
  CHECK(page.find("<a href=\"#ch99_unbuilt\">ch99_unbuilt</a></td><td class=\"text\">-</td>") != std::string::npos);
  CHECK(page.find("preview quality") != std::string::npos);
  CHECK(page.find("not run: the binary was not built</td>") != std::string::npos);
  fs::remove(dir / "screenshot.png");
  const Result r = check_report(dir);
  INFO(r.output);
  CHECK(r.status == 0);
  // Two run images and the RMSE-vs-time plot, each seen loaded by the browser.
  CHECK(r.output.find("3 images, 0 failures") != std::string::npos);
  CHECK(fs::file_size(dir / "screenshot.png") > 0);
}

// One browser run for the three ways a page can be broken (each Chromium start costs seconds).
TEST_CASE("check_report fails on a missing image a bad section id and a chapter missing in the summary",
          "[report][unit]") {
  const fs::path dir = make_fixture("report_broken", "chapter3");
  fs::remove(dir / "chapter3" / "area.png");
  // The summary's line of ch99_unbuilt loses its link: the section is no longer in the summary.
  std::string page = read_file(dir / "index.html");
  const std::string link = "<a href=\"#ch99_unbuilt\">ch99_unbuilt</a>";
  const size_t at = page.find(link, page.find("<table id=\"summary\">"));
  REQUIRE(at != std::string::npos);
  page.replace(at, link.size(), "ch99_unbuilt");
  std::ofstream(dir / "index.html") << page;
  const Result r = check_report(dir);
  INFO(r.output);
  CHECK(r.status == 1);
  CHECK(r.output.find("image did not load: chapter3/area.png") != std::string::npos);
  CHECK(r.output.find("image did not load: chapter3/solid-angle.png") == std::string::npos);
  CHECK(r.output.find("section id 'chapter3' is not of the form chNN_name") != std::string::npos);
  CHECK(r.output.find("section ch99_unbuilt has no line in the summary table") != std::string::npos);
  CHECK(r.output.find("section chapter3 has no line") == std::string::npos);
  CHECK(r.output.find("3 failures") != std::string::npos);
}

// tools/references.py's cache, with a stand-in renderer (a shell script that logs its calls): a
// reference is rendered once, reused while the renderer, the scene (with the files it #includes)
// and the arguments are unchanged, and rendered again when any of them changes.
namespace {

constexpr const char* kFakeRenderer = R"SH(#!/bin/sh
echo "$@" >> "$(dirname "$0")/calls.log"
[ -n "${RIS_FAKE_FAIL:-}" ] && { echo "scene.pov:1:1: error: fake failure" >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in --out|--stats) printf '{"spp": 3}' > "$2"; shift 2 ;; *) shift ;; esac
done
)SH";

int count_lines(const fs::path& path) {
  std::ifstream in(path);
  int n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

}  // namespace

TEST_CASE("references are cached by renderer scene and arguments", "[report][unit]") {
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / "references_cache";
  fs::remove_all(dir);
  fs::create_directories(dir / "bin");
  fs::create_directories(dir / "scenes");
  const fs::path renderer = dir / "bin" / "fake_renderer";
  std::ofstream(renderer) << kFakeRenderer;
  fs::permissions(renderer, fs::perms::owner_all);
  std::ofstream(dir / "scenes" / "a.pov") << "#include \"shared.inc\"\nsphere { 0, 1 }\n";
  std::ofstream(dir / "scenes" / "b.pov") << "box { 0, 1 }\n";
  std::ofstream(dir / "scenes" / "shared.inc") << "#declare R = 1;\n";
  const fs::path calls = dir / "bin" / "calls.log";
  const auto references = [&](const std::string& extra) {
    return run(python() + " '" + RIS_SOURCE_DIR + "/tools/references.py' --bin '" +
                   (dir / "bin").string() + "' --renderer fake_renderer --max-depth 0 --scenes '" +
                   (dir / "scenes").string() + "' --out '" + (dir / "cache").string() + "' " + extra,
               dir / "references.log");
  };
  Result r = references("--spp 8");
  INFO(r.output);
  REQUIRE(r.status == 0);
  CHECK(r.output.find("2 rendered, 0 reused") != std::string::npos);
  CHECK(count_lines(calls) == 2);
  CHECK(fs::exists(dir / "cache" / "a.exr"));
  CHECK(read_file(dir / "cache" / "manifest.json").find("\"renderer\": \"fake_renderer\"") !=
        std::string::npos);

  r = references("--spp 8");
  CHECK(r.output.find("0 rendered, 2 reused") != std::string::npos);
  CHECK(count_lines(calls) == 2);

  // A change in a file the scene includes renders that scene again, and only that one.
  std::ofstream(dir / "scenes" / "shared.inc") << "#declare R = 2;\n";
  r = references("--spp 8");
  CHECK(r.output.find("a: rendered") != std::string::npos);
  CHECK(r.output.find("b: reused") != std::string::npos);

  // Other arguments, or another renderer binary, render everything again.
  r = references("--spp 16");
  CHECK(r.output.find("2 rendered, 0 reused") != std::string::npos);
  std::ofstream(renderer, std::ios::app) << "# changed\n";
  r = references("--spp 16");
  CHECK(r.output.find("2 rendered, 0 reused") != std::string::npos);
  CHECK(count_lines(calls) == 7);

  // A failing renderer is a clear error (exit 2), and leaves no stale entry or image behind.
  r = run("RIS_FAKE_FAIL=1 " + python() + " '" + RIS_SOURCE_DIR + "/tools/references.py' --bin '" +
              (dir / "bin").string() + "' --renderer fake_renderer --max-depth 0 --scenes '" +
              (dir / "scenes").string() + "' --out '" + (dir / "cache").string() +
              "' --spp 32 --only b",
          dir / "fail.log");
  CHECK(r.status == 2);
  CHECK(r.output.find("fake failure") != std::string::npos);
  CHECK(read_file(dir / "cache" / "manifest.json").find("\"b\"") == std::string::npos);
  CHECK(!fs::exists(dir / "cache" / "b.exr"));  // no stale image for a --ref to pick up
  CHECK(fs::exists(dir / "cache" / "a.exr"));
  r = references("--only nothing");
  CHECK(r.status == 2);
  CHECK(r.output.find("no scene") != std::string::npos);
}

// What the report prints beside every error (tools/reference_check.py): the reference's own noise,
// estimated from its per-pixel variance (RenderResult::noise_mse, stats "noise_rmse"). A synthetic
// image of known noise: pixel (x, y) is mu(x, y) plus Gaussian noise of standard deviation sigma in
// each channel (Box-Muller from the sampler), so the mean of n samples has variance sigma^2 / n.
namespace {

constexpr int kNoiseW = 64, kNoiseH = 48;
constexpr double kValues = 3.0 * kNoiseW * kNoiseH;  // pixels x channels

double mu(int x, int y) { return 0.25 + 0.5 * (x + 2 * y) / (kNoiseW + 2 * kNoiseH); }

ris::SampleFunction gaussian(double sigma) {
  return [sigma](int x, int y, ris::ThreadContext& ctx) {
    ris::Rgb L;
    for (int c = 0; c < 3; ++c) {
      const ris::Vec2 u = ctx.sampler.get_2d(ris::SampleUse::Other);
      const double g = std::sqrt(-2.0 * std::log(1.0 - u.x)) * std::cos(2.0 * ris::kPiD * u.y);
      L[c] = static_cast<float>(mu(x, y) + sigma * g);
    }
    return L;
  };
}

ris::RenderResult render_noise(double sigma, uint32_t spp, uint64_t seed, ris::Film* film) {
  ris::RenderSettings s;
  s.spp = spp;
  s.seed = seed;
  s.threads = 2;
  s.progress = false;
  return ris::render(s, *film, gaussian(sigma));
}

}  // namespace

TEST_CASE("noise_rmse estimates a synthetic image's known noise and the MSE against a noisy reference less that noise is the run's own",
          "[report][analytic]") {
  // The reference: sigma 0.5, 16 spp, so Var[pixel mean] = 0.25 / 16 in every channel; a run of 4
  // spp of the same noise. A reference of only 4x the run's samples, so that its noise inflates
  // the measured MSE by a quarter, far beyond the measurement's standard error.
  const double sigma_ref = 0.5, sigma_run = 0.5;
  const uint32_t n_ref = 16, n_run = 4;
  const double var_ref = sigma_ref * sigma_ref / n_ref, var_run = sigma_run * sigma_run / n_run;
  ris::Film ref_film(kNoiseW, kNoiseH), run_film(kNoiseW, kNoiseH);
  const ris::RenderResult ref = render_noise(sigma_ref, n_ref, 7, &ref_film);
  REQUIRE(ref.noise_mse.has_value());
  // Each s^2 / n has mean var_ref and variance 2 var_ref^2 / (n - 1) (Gaussian samples): the
  // mean of the kValues of them is within a z of 4 of var_ref.
  const double se_noise = var_ref * std::sqrt(2.0 / ((n_ref - 1) * kValues));
  INFO("noise_mse " << *ref.noise_mse << ", expected " << var_ref << " +- " << se_noise);
  CHECK(std::abs(*ref.noise_mse - var_ref) < 4 * se_noise);

  // The reference's actual squared error against mu, mean of kValues squares of N(0, var_ref):
  // what noise_mse claims to estimate.
  ris::Image exact(kNoiseW, kNoiseH);
  for (int y = 0; y < kNoiseH; ++y)
    for (int x = 0; x < kNoiseW; ++x) exact.at(x, y) = ris::Rgb(static_cast<float>(mu(x, y)));
  const ris::Image ref_image = ref_film.mean_image();
  const double ref_true_mse = ris::compute_error(ref_image, exact).mse;
  const double se_true = var_ref * std::sqrt(2.0 / kValues);
  INFO("reference MSE against its expectation " << ref_true_mse);
  CHECK(std::abs(ref_true_mse - *ref.noise_mse) < 4 * std::hypot(se_true, se_noise));

  // The run measured against the noisy reference: E[MSE] = var_run + var_ref, inflated by
  // the reference's noise; less noise_mse it estimates var_run, the run's true MSE.
  const ris::RenderResult run = render_noise(sigma_run, n_run, 1, &run_film);
  const double measured = ris::compute_error(run_film.mean_image(), ref_image).mse;
  const double tau2 = var_run + var_ref;
  const double se_measured = tau2 * std::sqrt(2.0 / kValues);
  INFO("measured MSE " << measured << ", expected " << tau2 << " +- " << se_measured);
  CHECK(std::abs(measured - tau2) < 4 * se_measured);
  const double corrected = measured - *ref.noise_mse;
  INFO("corrected MSE " << corrected << ", the run's own " << var_run);
  CHECK(std::abs(corrected - var_run) < 4 * std::hypot(se_measured, se_noise));
  // The correction matters here: uncorrected, the run's MSE is a quarter too high (13 standard errors).
  CHECK(std::abs(measured - var_run) > 8 * se_measured);
  REQUIRE(run.noise_mse.has_value());
  CHECK(std::abs(*run.noise_mse - var_run) < 4 * var_run * std::sqrt(2.0 / ((n_run - 1) * kValues)));
}

// The report's machinery in Python (tests/report_machinery.py, one check per test case): the
// corrected RMSE and the flag rule in closed form, a reference's noise from its twin against a
// synthetic image of known noise (z-test), the spread over seeds and the summary's row made of it,
// the quality's sizes and time budgets, the reference plan (16x the most spp of the runs, per size), and a showcase whose
// reference is too weak failing with a message while a planned one passes.
namespace {

Result machinery(const std::string& check) {
  const fs::path dir = fs::path(RIS_TEST_OUTPUT_DIR) / ("report_machinery_" + check);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return run(python() + " '" + RIS_SOURCE_DIR + "/tests/report_machinery.py' '" + RIS_SOURCE_DIR + "' '" +
                 dir.string() + "' " + check,
             dir / "log.txt");
}

}  // namespace

TEST_CASE("report machinery: corrected RMSE flag rule and spread in closed form", "[report][unit]") {
  for (const char* check : {"corrected_rmse", "flag_rule", "spread", "summary_row", "quality"}) {
    const Result r = machinery(check);
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find(std::string("ok   ") + check) != std::string::npos);
  }
}

TEST_CASE("report machinery: a reference's noise from its twin passes a z-test on a synthetic image",
          "[report][analytic]") {
  const Result r = machinery("twin_noise");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("ok   twin_noise") != std::string::npos);
}

// tools/region_error.py (where an image's error lies: in the pixels another estimator leaves black,
// or elsewhere): offsets of known size in and outside a blind block give its RMSEs and share in
// closed form; two references of known noise give its own RMSE within a z-test.
TEST_CASE("report machinery: region_error splits a known error by the blind pixels", "[report][analytic]") {
  const Result r = machinery("region_error");
  INFO(r.output);
  CHECK(r.status == 0);
  CHECK(r.output.find("ok   region_error") != std::string::npos);
}

TEST_CASE("report machinery: references are sized 16x their runs and a weaker one fails the showcase",
          "[report][unit]") {
  for (const char* check : {"sixteen_x_rule", "reference_plan", "weak_reference_fails_the_showcase"}) {
    const Result r = machinery(check);
    INFO(r.output);
    CHECK(r.status == 0);
    CHECK(r.output.find(std::string("ok   ") + check) != std::string::npos);
  }
}
