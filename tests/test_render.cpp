// Tests of common/run/render: a synthetic render of an analytic integrand per pixel (bit-identical for
// any thread count, tile order and tile size; its mean within a z-test of the closed form), the time
// budget, SIGINT, exceptions, and no allocation per sample.
#include <catch2/catch.hpp>

#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <cstdlib>
#include <new>
#include <random>
#include <mutex>
#include <set>
#include <thread>

#include "common/image/image_io.hpp"
#include "common/run/json.hpp"
#include "common/run/output.hpp"
#include "common/run/render.hpp"
#include "common/run/stats.hpp"

// Counts every allocation of the test program (for "nothing allocates per sample"). The replaced
// operator new uses malloc, so the replaced delete frees with free (GCC cannot see they match).
// AddressSanitizer replaces operator new itself: under it the count is not kept.
static std::atomic<uint64_t> g_allocations{0};
#ifndef __SANITIZE_ADDRESS__
#define RIS_COUNT_ALLOCATIONS 1
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace {

constexpr int kW = 40, kH = 24;

// The integrand over the film at continuous position (X, Y): r = X Y / (W H), g = (X / W)^2, b = 1.
// Pixel integrals: r = (x + 1/2)(y + 1/2) / (W H), g = ((x + 1)^3 - x^3) / (3 W^2), b = 1;
// image means: 1/4, 1/3, 1.
ris::Rgb integrand(ris::Vec2 p) {
  return ris::Rgb(p.x * p.y / (kW * kH), ris::sqr(p.x / kW), 1.0f);
}

ris::Rgb pixel_sample(int px, int py, ris::ThreadContext& ctx) {
  ris::Vec2 u = ctx.sampler.get_2d(ris::SampleUse::Pixel);
  ++ctx.rays;
  return integrand(ris::Vec2(px + u.x, py + u.y));
}

void spin(std::chrono::microseconds duration) {
  auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
  }
}

ris::RenderSettings quiet_settings(uint32_t spp, int threads) {
  ris::RenderSettings s;
  s.spp = spp;
  s.threads = threads;
  s.progress = false;
  return s;
}

bool same_bits(const ris::Film& a, const ris::Film& b) {
  for (int y = 0; y < a.height(); ++y)
    for (int x = 0; x < a.width(); ++x) {
      const ris::FilmPixel &p = a.pixel(x, y), &q = b.pixel(x, y);
      if (p.stats.count != q.stats.count || p.stats.mean != q.stats.mean || p.stats.m2 != q.stats.m2) return false;
    }
  return true;
}

}  // namespace

TEST_CASE("synthetic render is bit-identical for any threads and tile order", "[unit]") {
  for (ris::SamplerKind kind : {ris::SamplerKind::Random, ris::SamplerKind::Stratified, ris::SamplerKind::Sobol}) {
    INFO("sampler " << ris::sampler_kind_name(kind));
    ris::RenderSettings s = quiet_settings(13, 1);
    s.sampler = kind;
    ris::Film one(kW, kH);
    ris::RenderResult r1 = ris::render(s, one, pixel_sample);
    CHECK(r1.spp == 13);
    CHECK(r1.samples == uint64_t(13) * kW * kH);
    CHECK(r1.rays == r1.samples);
    CHECK(r1.passes == 5);  // 1 + 1 + 2 + 4 + 5

    s.threads = 2;
    ris::Film two(kW, kH);
    ris::render(s, two, pixel_sample);
    CHECK(same_bits(one, two));

    s.threads = 3;
    s.tile_order = {5, 4, 3, 2, 1, 0};  // 40x24 in 16x16 tiles: 3 x 2 tiles
    ris::Film reversed(kW, kH);
    ris::render(s, reversed, pixel_sample);
    CHECK(same_bits(one, reversed));

    s.tile_size = 7;  // 6 x 4 tiles, shuffled
    s.tile_order.resize(24);
    std::iota(s.tile_order.begin(), s.tile_order.end(), 0u);
    std::shuffle(s.tile_order.begin(), s.tile_order.end(), std::mt19937(5));
    ris::Film shuffled(kW, kH);
    ris::render(s, shuffled, pixel_sample);
    CHECK(same_bits(one, shuffled));

    s.seed = 2;
    ris::Film other_seed(kW, kH);
    ris::render(s, other_seed, pixel_sample);
    CHECK_FALSE(same_bits(one, other_seed));
  }
  ris::RenderSettings bad = quiet_settings(1, 1);
  bad.tile_order = {0, 0, 1, 2, 3, 4};
  ris::Film film(kW, kH);
  CHECK_THROWS_AS(ris::render(bad, film, pixel_sample), std::invalid_argument);
}

TEST_CASE("synthetic render mean passes a z-test against the closed form", "[analytic]") {
  ris::RenderSettings s = quiet_settings(64, 2);
  ris::Film film(kW, kH);
  ris::render(s, film, pixel_sample);
  ris::Image mean = film.mean_image(), var = film.variance_of_mean_image();
  // The image mean and its standard error from the per-pixel variances of the mean.
  ris::DVec3 est = mean.mean(), var_sum(0.0);
  for (const ris::Rgb& v : var.pixels()) var_sum += ris::DVec3(v);
  ris::DVec3 se = glm::sqrt(var_sum) / double(kW * kH);
  ris::DVec3 exact(0.25, 1.0 / 3.0, 1.0);
  for (int c = 0; c < 2; ++c) {
    INFO("channel " << c << ": " << est[c] << " vs " << exact[c] << ", se " << se[c]);
    REQUIRE(se[c] > 0);
    CHECK(std::abs(est[c] - exact[c]) < 4.5 * se[c]);
  }
  CHECK(est.z == 1.0);
  CHECK(var_sum.z == 0.0);
  // One pixel at full spp in detail: its mean within 4.5 standard errors of its own integral.
  int x = 31, y = 17;
  double pixel_r = (x + 0.5) * (y + 0.5) / (kW * kH), pixel_g = (std::pow(x + 1.0, 3) - std::pow(x, 3)) / (3.0 * kW * kW);
  CHECK(std::abs(mean.at(x, y).r - pixel_r) < 4.5 * std::sqrt(var.at(x, y).r));
  CHECK(std::abs(mean.at(x, y).g - pixel_g) < 4.5 * std::sqrt(var.at(x, y).g));
}

TEST_CASE("convergence points are recorded after every pass", "[unit]") {
  ris::Image reference(kW, kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      reference.at(x, y) = ris::Rgb((x + 0.5f) * (y + 0.5f) / (kW * kH),
                                    float((std::pow(x + 1.0, 3) - std::pow(x, 3)) / (3.0 * kW * kW)), 1.0f);
  ris::RenderSettings s = quiet_settings(32, 2);
  s.reference = &reference;
  int callbacks = 0;
  ris::Film film(kW, kH);
  ris::RenderResult r = ris::render(s, film, pixel_sample, [&](const ris::RenderResult& so_far, const ris::Film&) {
    ++callbacks;
    CHECK(so_far.spp == so_far.convergence.back().spp);
  });
  REQUIRE(r.convergence.size() == 6);  // 1 2 4 8 16 32
  CHECK(callbacks == 6);
  for (size_t i = 0; i < r.convergence.size(); ++i) CHECK(r.convergence[i].spp == (1u << i));
  // RMSE falls like 1/sqrt(spp): from 1 to 32 spp by about sqrt(32) = 5.7.
  CHECK(r.convergence.front().rmse > 3 * r.convergence.back().rmse);
  ris::Image small(4, 4);
  s.reference = &small;
  CHECK_THROWS_AS(ris::render(s, film, pixel_sample), std::invalid_argument);
}

TEST_CASE("time budget stops within one tile's time", "[unit]") {
  // Every sample spins 50 us. The longest tile is measured (on a loaded machine it is longer than
  // 16 pixels x pass size x 50 us), as the time from a thread's first sample in a tile to its last.
  ris::RenderSettings s = quiet_settings(16, 2);
  s.time_budget = 0.3;
  s.tile_size = 4;
  using Seconds = std::chrono::duration<double>;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<int> current_tile(2, -1);
  std::vector<double> tile_start(2, 0.0), longest(2, 0.0);
  uint64_t last_pass = 0, previous = 0;
  ris::Film film(16, 16);
  ris::RenderResult r = ris::render(
      s, film,
      [&](int px, int py, ris::ThreadContext& ctx) {
        spin(std::chrono::microseconds(50));
        int t = ctx.thread_index, tile = (py / 4) * 4 + px / 4;
        double now = Seconds(std::chrono::steady_clock::now() - t0).count();
        if (tile != current_tile[t]) {
          current_tile[t] = tile;
          tile_start[t] = now;
        }
        longest[t] = std::max(longest[t], now - tile_start[t]);
        return pixel_sample(px, py, ctx);
      },
      [&](const ris::RenderResult& so_far, const ris::Film&) {
        last_pass = so_far.max_pixel_samples - previous;
        previous = so_far.max_pixel_samples;
        current_tile.assign(2, -1);
      });
  double tile_seconds = std::max(longest[0], longest[1]);
  INFO("seconds " << r.seconds << ", last pass " << last_pass << " spp, longest tile " << tile_seconds << " s");
  CHECK(r.budget_spent);
  CHECK_FALSE(r.interrupted);
  CHECK(r.seconds >= s.time_budget);
  CHECK(r.seconds <= s.time_budget + tile_seconds + 0.02);  // 20 ms for waking and joining threads
  CHECK(r.passes >= 2);  // the budget is far more than one pass
  CHECK(r.samples == film.samples());
  CHECK(r.max_pixel_samples - r.spp <= last_pass);

  // With --spp as a cap the budget is not reached.
  s.max_spp = 3;
  s.time_budget = 100;
  ris::Film capped(16, 16);
  ris::RenderResult c = ris::render(s, capped, pixel_sample);
  CHECK(c.spp == 3);
  CHECK(c.max_pixel_samples == 3);
  CHECK_FALSE(c.budget_spent);
}

TEST_CASE("SIGINT finishes the tiles in flight and reports the true count", "[unit]") {
  ris::clear_interrupt();
  ris::install_interrupt_handler();
  ris::RenderSettings s = quiet_settings(100000, 2);
  s.tile_size = 8;
  std::thread raiser([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    std::raise(SIGINT);
  });
  ris::Film film(kW, kH);
  ris::RenderResult r = ris::render(s, film, [](int px, int py, ris::ThreadContext& ctx) {
    spin(std::chrono::microseconds(2));
    return pixel_sample(px, py, ctx);
  });
  raiser.join();
  CHECK(ris::interrupt_requested());
  CHECK(r.interrupted);
  CHECK(ris::exit_status(r) == 130);
  CHECK(r.spp < 100000);
  CHECK(r.spp >= 1);
  // The film holds exactly what the result says: whole tiles of one cut pass on top of whole passes.
  uint64_t total = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      uint64_t n = film.pixel(x, y).stats.count;
      total += n;
      CHECK((n == r.spp || n == r.max_pixel_samples));
      CHECK(n == film.pixel(x & ~7, y & ~7).stats.count);  // the same for a whole 8x8 tile
    }
  CHECK(total == r.samples);
  CHECK(film.mean_image().at(3, 5).b == 1.0f);

  // What the chapter then writes: the partial image, and stats with the true counts; exit 130.
  ris::RenderOptions opt;
  opt.width = kW;
  opt.height = kH;
  opt.scene = "synthetic.pov";
  std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/render";
  std::filesystem::create_directories(dir);
  opt.outputs = {dir + "/partial.pfm", dir + "/partial.png"};
  opt.stats = dir + "/partial.json";
  ris::ChapterOutput out("ch99_test", opt);
  CHECK(ris::write_outputs(out, film.mean_image(), r, nullptr) == 130);
  ris::Image back = ris::read_image(opt.outputs[0]);
  CHECK(back.pixels() == film.mean_image().pixels());
  std::ifstream in(opt.stats);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(json.find("\"interrupted\": true") != std::string::npos);
  CHECK(json.find("\"spp\": " + std::to_string(r.spp) + ",") != std::string::npos);
  CHECK(json.find("\"samples\": " + std::to_string(r.samples) + ",") != std::string::npos);
  ris::clear_interrupt();
  std::signal(SIGINT, SIG_DFL);
  CHECK_FALSE(ris::interrupt_requested());
}

TEST_CASE("an exception in the sample function is rethrown after the threads end", "[unit]") {
  ris::Film film(kW, kH);
  std::atomic<int> calls{0};
  CHECK_THROWS_WITH(ris::render(quiet_settings(4, 2), film,
                                [&](int px, int, ris::ThreadContext&) -> ris::Rgb {
                                  ++calls;
                                  if (px == 20) throw std::runtime_error("bad sample");
                                  return ris::Rgb(0.0f);
                                }),
                    "bad sample");
  CHECK(calls > 0);
}

TEST_CASE("nothing allocates per sample", "[unit]") {
  // With one thread, no allocation may happen between two samples of a pass; at most one change of
  // the allocation counter per pass (the thread's start) is allowed.
  uint64_t seen = g_allocations, changes = 0;
  ris::Film film(kW, kH);
  ris::RenderResult r = ris::render(quiet_settings(16, 1), film, [&](int px, int py, ris::ThreadContext& ctx) {
    uint64_t now = g_allocations;
    changes += now != seen;
    seen = now;
    return pixel_sample(px, py, ctx);
  });
  CHECK(r.samples == uint64_t(16) * kW * kH);
  CHECK(changes <= r.passes);
#ifdef RIS_COUNT_ALLOCATIONS
  std::vector<int> probe(3);  // the counter does count
  CHECK(g_allocations > seen);
#endif
}

TEST_CASE("JSON writer output", "[unit]") {
  ris::JsonWriter j;
  j.begin_object();
  j.key("name").value("a \"quoted\"\\path\n\x01");
  j.key("list").begin_array().value(1).value(0.1).value(-2.5e-300).value(uint64_t(18446744073709551615ull)).end_array();
  j.key("empty").begin_object().end_object();
  j.key("nan").value(std::nan(""));
  j.key("inf").value(-INFINITY);
  j.key("flag").value(false);
  j.key("raw").raw("{\"x\": 1}");
  j.end_object();
  CHECK(j.str() ==
        "{\n"
        "  \"name\": \"a \\\"quoted\\\"\\\\path\\n\\u0001\",\n"
        "  \"list\": [\n    1,\n    0.1,\n    -2.5e-300,\n    18446744073709551615\n  ],\n"
        "  \"empty\": {},\n"
        "  \"nan\": null,\n"
        "  \"inf\": null,\n"
        "  \"flag\": false,\n"
        "  \"raw\": {\"x\": 1}\n"
        "}\n");
}

TEST_CASE("stats JSON has every key of DESIGN.md", "[unit]") {
  ris::RenderResult r;
  r.spp = 4;
  r.samples = 400;
  r.rays = 2000000;
  r.seconds = 0.5;
  r.threads = 2;
  r.convergence = {{1, 0.1, 0.5}, {2, 0.2, 0.25}};
  ris::StatsInfo info;
  info.program = "ch99_test";
  info.scene = "scenes/x.pov";
  info.width = 10;
  info.height = 10;
  info.effects = {"area_lights", "glossy"};
  info.strategy = [](ris::JsonWriter& j) { j.key("heuristic").value("power"); };
  std::string json = ris::stats_json(info, r);
  for (const char* key : {"program", "scene", "width", "height", "spp", "seed", "threads", "seconds",
                          "load_seconds", "build_seconds", "rays", "mrays_per_second", "samples_per_second",
                          "mean", "nonfinite_samples", "noise_rmse", "effects", "strategy"})
    CHECK(json.find("\"" + std::string(key) + "\": ") != std::string::npos);
  CHECK(json.find("\"noise_rmse\": null,") != std::string::npos);  // unknown (no film statistics)
  CHECK(json.find("\"mrays_per_second\": 4,") != std::string::npos);
  CHECK(json.find("\"samples_per_second\": 800,") != std::string::npos);
  CHECK(json.find("\"heuristic\": \"power\"") != std::string::npos);
  CHECK(json.find("\"error\"") == std::string::npos);
  CHECK(json.find("\"convergence\"") == std::string::npos);
  info.error = ris::ErrorMetrics{0.04, 0.2, 0.3, 0.1, 0};
  json = ris::stats_json(info, r);
  CHECK(json.find("\"rmse\": 0.2,") != std::string::npos);
  CHECK(json.find("\"mae\": 0.1\n") != std::string::npos);
  CHECK(json.find("\"spp\": 2,\n      \"seconds\": 0.2,\n      \"rmse\": 0.25") != std::string::npos);
  r.noise_mse = 0.0625;
  CHECK(ris::stats_json(info, r).find("\"noise_rmse\": 0.25,") != std::string::npos);
}

TEST_CASE("outputs with a reference and failures give exit 1", "[unit]") {
  std::string dir = std::string(RIS_TEST_OUTPUT_DIR) + "/render";
  std::filesystem::create_directories(dir);
  ris::Image image(4, 2, ris::Rgb(1.0f)), reference(4, 2, ris::Rgb(0.5f));
  ris::RenderOptions opt;
  opt.width = 4;
  opt.height = 2;
  opt.stats = dir + "/ref.json";
  opt.outputs = {dir + "/ref.exr"};
  ris::RenderResult r;
  r.spp = 1;
  ris::ChapterOutput out("ch99_test", opt);
  CHECK(ris::write_outputs(out, image, r, &reference) == 0);
  std::ifstream in(opt.stats);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(json.find("\"rmse\": 0.5,") != std::string::npos);
  CHECK(json.find("\"convergence\": []") != std::string::npos);
  CHECK(ris::summary_line("ch99_test", image, r, nullptr) ==
        "ch99_test: 4x2, 1 spp, 0.000 s, 0.00 Mrays/s, mean (1, 1, 1)");

  opt.outputs = {dir + "/missing_dir/a.pfm"};
  CHECK(ris::write_outputs(out, image, r, nullptr) == 1);
  CHECK(ris::guarded_main("ch99_test", [] () -> int { throw std::runtime_error("boom"); }) == 1);
  CHECK(ris::guarded_main("ch99_test", [] { return 130; }) == 130);
}

TEST_CASE("one set of threads serves every pass", "[unit]") {
  // 4096 spp are 70 passes (1, 1, 2, ..., 32, then 63 of 64). Two tiles and 2 threads: the same
  // two kernel threads in every pass (gettid does not repeat soon, unlike std::thread::id), one of
  // them the caller. One tile: the caller renders alone.
  const pid_t caller = static_cast<pid_t>(::syscall(SYS_gettid));
  for (int width : {32, 1}) {
    std::mutex mutex;
    std::set<pid_t> tids;
    ris::Film film(width, 1);
    ris::RenderResult r = ris::render(quiet_settings(4096, 2), film, [&](int, int, ris::ThreadContext&) {
      std::lock_guard lock(mutex);
      tids.insert(static_cast<pid_t>(::syscall(SYS_gettid)));
      return ris::Rgb(1.0f);
    });
    INFO("width " << width);
    CHECK(r.samples == 4096u * static_cast<uint64_t>(width));
    CHECK(r.passes == 70);
    CHECK(tids.size() <= (width == 1 ? 1u : 2u));  // a helper may find no tile left in a pass
    CHECK(tids.count(caller) == 1);
  }
}
