#include "common/run/render.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <exception>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/image/metrics.hpp"

namespace ris {

namespace {

std::atomic<bool> g_interrupt{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the SIGINT handler needs a lock-free flag");

extern "C" void on_sigint(int) { g_interrupt.store(true, std::memory_order_relaxed); }

using Clock = std::chrono::steady_clock;

// The progress bar on stderr: "[=========>          ]  45%  3.2 s  ETA 4.1 s".
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled && isatty(STDERR_FILENO)) {}
  void draw(double fraction, double seconds) {
    if (!enabled_) return;
    fraction = std::clamp(fraction, 0.0, 1.0);
    constexpr int kWidth = 30;
    int filled = static_cast<int>(fraction * kWidth);
    std::string bar(filled, '=');
    if (filled < kWidth) bar += '>' + std::string(kWidth - filled - 1, ' ');
    char eta[32] = "";
    if (fraction > 0) std::snprintf(eta, sizeof eta, "  ETA %.1f s", seconds * (1 - fraction) / fraction);
    std::fprintf(stderr, "\r[%s] %3d%%  %.1f s%s\033[K", bar.c_str(), static_cast<int>(fraction * 100),
                 seconds, eta);
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fputs("\r\033[K", stderr);
  }

 private:
  bool enabled_;
};

std::vector<uint32_t> checked_tile_order(const std::vector<uint32_t>& requested, uint32_t tiles) {
  std::vector<uint32_t> order(tiles);
  std::iota(order.begin(), order.end(), 0u);
  if (requested.empty()) return order;
  std::vector<uint32_t> sorted = requested;
  std::sort(sorted.begin(), sorted.end());
  if (sorted != order) throw std::invalid_argument("render: tile_order is not a permutation of the tiles");
  return requested;
}

// The true sample counts from the film and the summed per-thread counters.
void update_counts(const Film& film, const std::vector<ThreadContext>& contexts, RenderResult* r) {
  r->spp = film.min_pixel_samples();
  r->max_pixel_samples = 0;
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      const FilmPixel& p = film.pixel(x, y);
      r->max_pixel_samples = std::max(r->max_pixel_samples, p.stats.count + p.nonfinite);
    }
  r->nonfinite = film.nonfinite_samples();
  r->samples = film.samples() + r->nonfinite;
  r->rays = 0;
  for (const ThreadContext& ctx : contexts) r->rays += ctx.rays;
}

}  // namespace

void install_interrupt_handler() {
  struct sigaction action {};
  action.sa_handler = on_sigint;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second SIGINT takes the default action: the program ends
  sigaction(SIGINT, &action, nullptr);
}

bool interrupt_requested() { return g_interrupt.load(std::memory_order_relaxed); }
void clear_interrupt() { g_interrupt.store(false, std::memory_order_relaxed); }
int exit_status(const RenderResult& result) { return result.interrupted ? 130 : 0; }

RenderSettings render_settings(const RenderOptions& options, SamplerKind sampler) {
  RenderSettings s;
  s.spp = options.spp;
  s.time_budget = options.time_budget;
  s.max_spp = options.time_budget > 0 && options.spp_given ? options.spp : 0;
  s.seed = options.seed;
  s.threads = options.threads;
  s.sampler = sampler;
  s.progress = !options.quiet;
  return s;
}

RenderResult render(const RenderSettings& s, Film& film, const SampleFunction& sample,
                    const PassCallback& after_pass) {
  if (s.tile_size < 1) throw std::invalid_argument("render: tile size must be positive");
  const int w = film.width(), h = film.height(), ts = s.tile_size;
  const uint32_t tiles_x = (w + ts - 1) / ts, tiles_y = (h + ts - 1) / ts, tiles = tiles_x * tiles_y;
  const std::vector<uint32_t> order = checked_tile_order(s.tile_order, tiles);
  const bool progressive = s.time_budget > 0;
  const uint64_t target = progressive ? s.max_spp : s.spp;  // 0: no cap
  if (s.reference != nullptr && (s.reference->width() != w || s.reference->height() != h))
    throw std::invalid_argument("render: the reference is " + std::to_string(s.reference->width()) + "x" +
                                std::to_string(s.reference->height()) + ", the film " + std::to_string(w) +
                                "x" + std::to_string(h));

  RenderResult result;
  result.threads = resolve_thread_count(s.threads);
  std::vector<ThreadContext> contexts;
  contexts.reserve(result.threads);
  for (int t = 0; t < result.threads; ++t) contexts.emplace_back(s.sampler, std::max(s.spp, 1u), s.seed, t);

  const Clock::time_point start = Clock::now();
  double paused = 0;  // time spent between passes on metrics and callbacks, not counted as render time
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count() - paused; };
  ProgressBar bar(s.progress);
  std::atomic<uint64_t> done_samples{0};
  const double total_samples = static_cast<double>(w) * h * static_cast<double>(target);
  std::atomic<bool> stop{false}, interrupted{false}, budget_spent{false};
  std::atomic<uint32_t> next_tile{0}, tiles_done{0};

  // One set of threads for the whole render (starting threads per pass cost a 1x1 image at 1e6
  // spp 2.7 s of wall time for 0.3 s of work), and the calling thread is one of them: it renders
  // with contexts[0] and draws the progress bar between its tiles. For a pass it publishes (first
  // sample index, count) under the mutex and bumps `generation`; the helpers (one fewer than
  // min(threads, tiles): a 1x1 image has none) run the pass's tiles, report in `finished` and wait
  // for the next generation or for `quit`. Everything a helper reads of a pass is written before
  // the lock is released, so it sees it.
  std::mutex mutex;
  std::condition_variable start_cv, finished_cv;
  uint64_t generation = 0, pass_first = 0, pass_n = 0;
  int finished = 0;
  bool quit = false;
  std::exception_ptr error;
  auto fail = [&] {
    std::lock_guard lock(mutex);
    if (!error) error = std::current_exception();
    stop = true;
  };

  double last_draw = -1;
  auto draw_progress = [&] {
    const double t = elapsed();
    if (t - last_draw < 0.25) return;
    last_draw = t;
    const double by_samples = target > 0 ? done_samples / total_samples : 0.0;
    bar.draw(progressive ? std::max(t / s.time_budget, by_samples) : by_samples, t);
  };

  auto run_pass = [&](ThreadContext& ctx, uint64_t first, uint64_t n, bool main_thread) {
    while (!stop.load(std::memory_order_relaxed)) {
      if (interrupt_requested()) {
        interrupted = true;
        stop = true;
      } else if (progressive && elapsed() >= s.time_budget) {
        budget_spent = true;
        stop = true;
      }
      if (stop) break;
      const uint32_t i = next_tile.fetch_add(1);
      if (i >= tiles) break;
      const int x0 = static_cast<int>(order[i] % tiles_x) * ts, y0 = static_cast<int>(order[i] / tiles_x) * ts;
      const int x1 = std::min(x0 + ts, w), y1 = std::min(y0 + ts, h);
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
          for (uint64_t k = first; k < first + n; ++k) {
            ctx.sampler.start_pixel_sample(x, y, static_cast<uint32_t>(k));
            film.add_sample(x, y, sample(x, y, ctx));
          }
      done_samples += static_cast<uint64_t>(x1 - x0) * (y1 - y0) * n;
      ++tiles_done;
      if (main_thread) draw_progress();
    }
  };
  auto helper = [&](ThreadContext& ctx) {
    uint64_t seen = 0;
    for (;;) {
      uint64_t first = 0, n = 0;
      {
        std::unique_lock lock(mutex);
        start_cv.wait(lock, [&] { return quit || generation != seen; });
        if (quit) return;
        seen = generation;
        first = pass_first;
        n = pass_n;
      }
      try {
        run_pass(ctx, first, n, false);
      } catch (...) {
        fail();
      }
      std::lock_guard lock(mutex);
      ++finished;
      finished_cv.notify_all();
    }
  };

  std::vector<std::thread> pool;
  // Ends and joins the helpers on every way out of this function (a pass's error, a throwing
  // callback, a thread that could not start).
  struct Joiner {
    std::mutex& mutex;
    std::condition_variable& cv;
    bool& quit;
    std::vector<std::thread>& pool;
    ~Joiner() {
      {
        std::lock_guard lock(mutex);
        quit = true;
      }
      cv.notify_all();
      for (std::thread& t : pool) t.join();
    }
  } joiner{mutex, start_cv, quit, pool};
  const int helpers = std::max(0, static_cast<int>(std::min<uint64_t>(contexts.size(), tiles)) - 1);
  pool.reserve(static_cast<size_t>(helpers));
  for (int t = 1; t <= helpers; ++t)  // throws: the joiner ends the others
    pool.emplace_back(helper, std::ref(contexts[static_cast<size_t>(t)]));

  uint64_t first = 0;  // sample index at which the pass starts
  while (!stop) {
    uint64_t n = std::clamp<uint64_t>(first, 1, kMaxPassSamples);
    if (target > 0) {
      if (first >= target) break;
      n = std::min(n, target - first);
    }
    {
      std::lock_guard lock(mutex);
      next_tile = 0;
      tiles_done = 0;
      finished = 0;
      pass_first = first;
      pass_n = n;
      ++generation;
    }
    if (helpers > 0) start_cv.notify_all();
    try {
      run_pass(contexts[0], first, n, true);
    } catch (...) {
      fail();
    }
    {
      std::unique_lock lock(mutex);
      while (finished < helpers) {
        finished_cv.wait_for(lock, std::chrono::milliseconds(250));
        draw_progress();
      }
      if (error) {
        bar.finish();
        std::rethrow_exception(error);
      }
    }
    if (tiles_done > 0) ++result.passes;
    first += n;

    const Clock::time_point pause_start = Clock::now();
    result.seconds = elapsed();
    result.interrupted = interrupted;
    result.budget_spent = budget_spent;
    update_counts(film, contexts, &result);
    if (s.reference != nullptr && tiles_done > 0)
      result.convergence.push_back({result.spp, result.seconds, rmse(film.mean_image(), *s.reference)});
    if (after_pass) after_pass(result, film);
    paused += std::chrono::duration<double>(Clock::now() - pause_start).count();
  }
  bar.finish();
  result.seconds = elapsed();
  update_counts(film, contexts, &result);
  result.noise_mse = film.noise_mse();
  return result;
}

}  // namespace ris
