// render: the one pixel loop of every chapter. Parallel tiles on std::threads, progressive passes,
// a time budget, SIGINT handling, and a progress bar with ETA (only when stderr is a terminal).
//
// Determinism (DESIGN.md): the image is a pure function of (scene, options, seed) for any thread
// count and any tile order. The sampler is restarted for every pixel sample from (pixel, sample
// index, seed); a tile belongs to one thread during a pass and each pixel's samples are added to the
// film in sample-index order, so the film's double sums see the same sequence whoever computes them.
//
// Passes: samples are taken in passes of 1, 1, 2, 4, ... (at most kMaxPassSamples) samples per
// pixel, so an interrupted or time-limited render is a complete image with fewer samples, and with
// a reference the error after each pass is one convergence point {spp, seconds, rmse}.
//  - Fixed count (time_budget == 0): the passes add up to exactly `spp`.
//  - Time budget (> 0): passes continue until the budget is spent (up to max_spp when > 0). No new
//    tile is started once the budget is spent, so the render ends within one tile's time of it;
//    the pixels of the unfinished pass keep their per-pixel counts (the mean stays right) and the
//    result reports the true sample counts.
//  - SIGINT (after install_interrupt_handler): tiles in flight finish, no new tile starts; the film
//    holds what was done and RenderResult::interrupted is set (exit with 130, see exit_status).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "common/image/film.hpp"
#include "common/image/image.hpp"
#include "common/run/cli.hpp"
#include "common/sampler.hpp"

namespace ris {

// Per-thread state handed to the sample function. ctx.sampler is already started at the pixel
// sample being computed. Counters are summed over threads into the RenderResult.
// Each context has cache lines of its own (64 bytes on x86): a thread writes its context on every
// sample and every ray, and two contexts side by side in one line made the two cores pass that line
// to and fro (without the alignment ch11 on two threads spent up to 14 % more CPU time, depending
// on where the host ran the two cores).
struct alignas(64) ThreadContext {
  Sampler sampler;
  // In [0, resolve_thread_count(settings.threads)): a chapter that needs per-thread scratch memory
  // allocates one per thread before render() and indexes it with this.
  int thread_index = 0;
  uint64_t rays = 0;  // rays traced (closest hit and shadow): the chapter increments it
  ThreadContext(SamplerKind kind, uint32_t spp, uint64_t seed, int index)
      : sampler(kind, spp, seed), thread_index(index) {}
};

// One pixel sample of pixel (px, py): the radiance estimate. Must not allocate (it runs per sample)
// and must only touch ctx and read-only shared data (or Film::splat, which is thread-safe).
using SampleFunction = std::function<Rgb(int px, int py, ThreadContext& ctx)>;

struct ConvergencePoint {
  uint64_t spp;    // samples per pixel after the pass (its minimum over pixels)
  double seconds;  // render time so far (the error computation is not counted)
  double rmse;
};

inline constexpr uint32_t kMaxPassSamples = 64;
inline constexpr int kDefaultTileSize = 16;

struct RenderSettings {
  uint32_t spp = 16;         // fixed-count renders; also the sampler's stratification block size
  double time_budget = 0;    // seconds; > 0: progressive until spent
  uint32_t max_spp = 0;      // with a time budget: stop at this many samples per pixel (0: no cap)
  uint64_t seed = 1;
  int threads = 0;           // 0: all cores
  SamplerKind sampler = SamplerKind::Random;
  int tile_size = kDefaultTileSize;
  bool progress = true;      // draw the progress bar (only ever when stderr is a terminal)
  const Image* reference = nullptr;  // when set: a convergence point after every pass
  // Tests: the order in which tiles are handed out (a permutation of 0 .. tiles-1, row-major tile
  // indices); empty means row-major order.
  std::vector<uint32_t> tile_order;
};

// The settings given by the shared command-line options (--spp, --time, --seed, --threads, --quiet).
RenderSettings render_settings(const RenderOptions& options, SamplerKind sampler = SamplerKind::Random);

struct RenderResult {
  uint64_t spp = 0;          // the fewest samples any pixel received (the true spp)
  uint64_t max_pixel_samples = 0;  // the most any pixel received (differs from spp after a cut pass)
  uint64_t samples = 0;      // pixel samples taken, finite or not
  uint64_t nonfinite = 0;    // of which NaN or Inf (counted by the film)
  uint64_t rays = 0;         // summed ThreadContext::rays
  double seconds = 0;        // wall time of the render loop
  int threads = 1;           // threads used
  uint32_t passes = 0;       // passes completed or cut
  bool interrupted = false;  // stopped by SIGINT
  bool budget_spent = false; // stopped by the time budget
  std::vector<ConvergencePoint> convergence;  // only with a reference
  std::optional<double> noise_mse;  // Film::noise_mse() of the finished film: the image's own noise
};

// Called on the rendering thread after every pass, with the result so far.
using PassCallback = std::function<void(const RenderResult& so_far, const Film& film)>;

// Renders into `film` (which it does not clear: samples add to what is there). An exception thrown by
// the sample function stops the render and is rethrown here after all threads have finished.
RenderResult render(const RenderSettings& settings, Film& film, const SampleFunction& sample,
                    const PassCallback& after_pass = {});

// SIGINT: the first one sets the interrupt flag (the render stops at tile boundaries); the handler
// then resets itself, so a second SIGINT ends the program at once.
void install_interrupt_handler();
bool interrupt_requested();
void clear_interrupt();
// The process exit status of a finished render: 130 when it was interrupted, else 0.
int exit_status(const RenderResult& result);

}  // namespace ris
