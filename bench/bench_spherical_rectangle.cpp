// bench_spherical_rectangle: the cost of one light sample by the spherical rectangle (common/
// spherical_rectangle.hpp), in nanoseconds per call: the setup (SphericalRectangle's constructor,
// the solid angle included), the solid angle alone (rectangle_solid_angle, the MIS pdf), one
// sample, and the half-angle's atan2 (polar_angle against libm's float atan2f, which it replaced).
// A path tracer uses each result at once (the sample becomes the shadow ray), so every call here
// depends on the one before (a chain through a negligible perturbation of the input): the
// figures are latencies, what a path vertex waits, not throughputs. The receivers are random
// points of a Cornell-box-sized room below its ceiling light (scenes/cornell_box.pov's size).
// Each figure is the best of --repeat runs. Usage: bench_spherical_rectangle [--repeat N]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "common/lights/spherical_rectangle.hpp"
#include "common/rng.hpp"

using namespace ris;

namespace {

constexpr int kPoints = 4096;  // inputs cycled through (they stay in the L1 cache)
constexpr int kRounds = 500;   // calls per figure: kPoints * kRounds

// The best time per call of `chain` (run over kRounds x kPoints calls) over `repeat` runs, in ns.
template <typename Chain>
double best_ns(int repeat, Chain chain) {
  double best = INFINITY;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    chain();
    const auto t1 = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count() /
                              (double(kRounds) * kPoints));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 7;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::fprintf(stderr, "usage: bench_spherical_rectangle [--repeat N]\n");
      return 2;
    }
  }
  // The Cornell box's light (213..343 x 227..332 at y = 548.7) and receivers in the room below.
  const RectangleFrame light =
      rectangle_frame(Vec3(213.0f, 548.7f, 227.0f), Vec3(130.0f, 0, 0), Vec3(0, 0, 105.0f));
  Pcg32 rng(1, 0);
  std::vector<Vec3> receivers(kPoints);
  std::vector<Vec2> us(kPoints);
  std::vector<double> ys(kPoints), xs(kPoints);
  for (int i = 0; i < kPoints; ++i) {
    receivers[i] =
        Vec3(555.0f, 540.0f, 555.0f) * Vec3(rng.next_float(), rng.next_float(), rng.next_float());
    us[i] = Vec2(rng.next_float(), rng.next_float());
    ys[i] = 2.0 * rng.next_double() + 1e-6;  // the half-angle's arguments: y > 0, x of any sign
    xs[i] = 4.0 * rng.next_double() - 2.0;
  }
  // `sink` carries each result into the next input (times 0 in effect, but not to the compiler).
  volatile double tiny = 1e-300;
  double sink = 0.0;
  const double setup = best_ns(repeat, [&] {
    for (int k = 0; k < kRounds; ++k)
      for (int i = 0; i < kPoints; ++i) {
        const SphericalRectangle sr(receivers[i] + Vec3(float(sink * tiny)), light);
        sink = sr.solid_angle();
      }
  });
  const double solid_angle = best_ns(repeat, [&] {
    for (int k = 0; k < kRounds; ++k)
      for (int i = 0; i < kPoints; ++i)
        sink = rectangle_solid_angle(receivers[i] + Vec3(float(sink * tiny)), light);
  });
  const SphericalRectangle seen(receivers[0], light);
  const double sample = best_ns(repeat, [&] {
    for (int k = 0; k < kRounds; ++k)
      for (int i = 0; i < kPoints; ++i) sink = seen.sample(us[i] + Vec2(float(sink * tiny))).x;
  });
  const double polar = best_ns(repeat, [&] {
    for (int k = 0; k < kRounds; ++k)
      for (int i = 0; i < kPoints; ++i) sink = polar_angle(ys[i] + sink * tiny, xs[i]);
  });
  const double atan2f = best_ns(repeat, [&] {
    for (int k = 0; k < kRounds; ++k)
      for (int i = 0; i < kPoints; ++i)
        sink = std::atan2(static_cast<float>(ys[i] + sink * tiny), static_cast<float>(xs[i]));
  });
  std::printf("bench_spherical_rectangle: ns per call (a dependent chain), best of %d\n", repeat);
  std::printf("setup (constructor)      %6.1f\n", setup);
  std::printf("solid angle alone        %6.1f\n", solid_angle);
  std::printf("sample                   %6.1f\n", sample);
  std::printf("polar_angle              %6.1f\n", polar);
  std::printf("libm atan2f (float)      %6.1f\n", atan2f);
  return sink == 12345.0 ? 1 : 0;  // keeps the chains alive
}
