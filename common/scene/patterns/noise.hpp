// noise: POV-Ray 3.7's solid noise and turbulence, the source of every noise-based pattern (bozo,
// granite, wrinkles, wood and marble with turbulence ...). Values agree with POV-Ray's to rounding:
// the lattice tables are POV-Ray's (docs/povray-patterns.md § 1, § 2).
#pragma once

#include <vector>

#include "common/math.hpp"

namespace ris::patterns {

// noise_generator: 1 the original noise (range about [-0.02, 1.02], clipped to [0, 1]), 2 the
// range-corrected one (POV-Ray 3.7's default), 3 Perlin's improved gradient noise.
enum class NoiseGenerator { Original = 1, RangeCorrected = 2, Perlin = 3 };

// Scalar noise in [0, 1]: a cubic (3t^2 - 2t^3) blend of the eight lattice corners' linear functions
// a + b x + c y + d z, their coefficients looked up through POV-Ray's hash of the integer lattice.
double noise(const DVec3& p, NoiseGenerator g);

// Vector noise: each component a noise of its own (POV-Ray's DNoise), roughly in [-0.5, 0.5].
DVec3 dnoise(const DVec3& p);

// Fractal sums over octaves: octave i at p lambda^(i-1) weighted omega^(i-1) (POV-Ray's Turbulence
// and DTurbulence). The scalar sum maps each octave's noise n to 2n - 0.5 (clipped to [0, 1] for the
// first) unless the generator is the original one.
struct TurbulenceParams {
  int octaves = 6;
  float omega = 0.5f;   // POV-Ray stores omega and lambda in single precision
  float lambda = 2.0f;
};
double turbulence(const DVec3& p, const TurbulenceParams& t, NoiseGenerator g);
DVec3 dturbulence(const DVec3& p, const TurbulenceParams& t);

// POV-Ray's number_of_waves (default 10) sources of ripples and waves: unit vectors from dnoise at
// (i, 0, 0) and frequencies from POV-Ray's linear congruential generator.
struct WaveSource {
  DVec3 position;
  double frequency;
};
const std::vector<WaveSource>& wave_sources();

// POV-Ray's Hash3d: the lattice hash of the integer cell (a, b, c), each taken modulo 4096, in
// [0, 4096) (crackle's cell points are drawn by it).
int lattice_hash3(int a, int b, int c);

}  // namespace ris::patterns
