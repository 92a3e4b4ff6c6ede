// bench_effects: what "simulate only what the scene calls for" costs. The same static pinhole scene
// (scenes/cornell_box.pov, eye-light shading) rendered by chapter 02's pixel integral and by
// chapter 06's full distribution ray tracer (filter, lens when present, shutter when something
// moves) with the same sampler, seed, spp and size, alternating the two, best of N repetitions (the
// machine is shared). The two images must be bit-identical; the ratio of the times is chapter 06's
// overhead (the target: at most 5%). Usage (from the repository root): bench_effects
// [--repeat N] [--spp N] [--threads N] [--scene FILE]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include "chapters/02_antialiasing/antialiasing.hpp"
#include "chapters/06_motion_blur/shutter.hpp"
#include "common/image/film.hpp"
#include "common/scene/loader.hpp"

using namespace ris;

namespace {

using Clock = std::chrono::steady_clock;

template <typename F>
double time_render(const RenderSettings& rs, Film& film, const F& f) {
  const auto t0 = Clock::now();
  render(rs, film, std::cref(f));
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 7, threads = 1;
  uint32_t spp = 16;
  std::string scene_path = "scenes/cornell_box.pov";
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--repeat"))
      repeat = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--spp"))
      spp = static_cast<uint32_t>(std::atoi(argv[i + 1]));
    else if (!std::strcmp(argv[i], "--threads"))
      threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--scene"))
      scene_path = argv[i + 1];
  }
  if (repeat < 1 || spp < 1 || threads < 1) {
    std::fprintf(stderr,
                 "bench_effects: usage: bench_effects [--repeat N] [--spp N] [--threads N] "
                 "[--scene FILE]\n");
    return 2;
  }
  constexpr int kW = 320, kH = 240;
  LoadOptions lo;
  lo.image_width = kW;
  lo.image_height = kH;
  Scene scene;
  try {
    scene = load_scene(scene_path, lo);
  } catch (const SceneError& e) {
    std::fprintf(stderr, "%s", format_scene_error(e).c_str());
    return 2;
  }
  if (scene.effects.motion_blur || scene.camera.has_lens()) {
    std::fprintf(stderr, "bench_effects: %s is not a static pinhole scene\n", scene_path.c_str());
    return 2;
  }
  const World world(scene, threads);
  const ch02::SceneAntialiaser ch02_sample{
      ch02::SceneRadiance{world, camera_rays(scene, kW, kH, CameraEffects::of_chapter(2))},
      FilterKind::Box};
  const ch06::MotionBlur ch06_sample{ch06::ShutterRadiance{world, camera_rays(scene, kW, kH)},
                                     FilterKind::Box};
  RenderSettings rs;
  rs.spp = spp;
  rs.threads = threads;
  rs.sampler = SamplerKind::Sobol;
  rs.seed = 1;
  rs.progress = false;
  double best02 = 1e30, best06 = 1e30;
  bool identical = true;
  for (int r = 0; r < repeat; ++r) {
    Film a(kW, kH), b(kW, kH);
    best02 = std::min(best02, time_render(rs, a, ch02_sample));
    best06 = std::min(best06, time_render(rs, b, ch06_sample));
    for (int y = 0; y < kH; ++y)
      for (int x = 0; x < kW; ++x)
        identical = identical && a.pixel(x, y).stats.mean == b.pixel(x, y).stats.mean;
  }
  std::printf("bench_effects: %s %dx%d, %u spp, sobol, %d thread(s), best of %d\n",
              scene_path.c_str(), kW, kH, spp, threads, repeat);
  std::printf(
      "  ch02 pixel integral   %8.3f s\n  ch06 static scene     %8.3f s\n  overhead              "
      "%+7.2f %%\n",
      best02, best06, 100.0 * (best06 / best02 - 1.0));
  std::printf("  images bit-identical  %s\n", identical ? "yes" : "NO");
  return identical ? 0 : 1;
}
