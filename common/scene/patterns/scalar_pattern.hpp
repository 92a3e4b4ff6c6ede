// scalar_pattern: POV-Ray's continuous patterns, a value at a point that a colour or pigment map
// turns into an albedo (docs/povray-patterns.md). The value goes through POV-Ray's steps in order:
// the turbulence warp (for the patterns that do not use turbulence themselves), the pattern's
// function, then frequency, phase and the wave shape.
#pragma once

#include "common/math.hpp"
#include "common/scene/patterns/noise.hpp"

namespace ris::patterns {

enum class Function {
  Gradient,  // dot(p, axis)
  Planar,    // 1 - |y|, 0 outside [-1, 1]
  Onion,     // |p| mod 1
  Radial,    // the angle about y, a turn per unit
  Leopard,   // ((sin x + sin y + sin z) / 3)^2
  Spiral1,   // z + r + arms phi / 2 pi (about z)
  Spiral2,   // triangle waves of r and of spiral1's value
  Bozo,      // noise (bozo, spotted and bumps are the same pattern)
  Dents,     // noise^3
  Granite,   // six octaves of |1 - 2 noise|
  Wrinkles,  // ten octaves of noise
  Agate,     // a sine of turbulence along z
  Marble,    // x + turbulence
  Wood,      // the distance from the z axis, turbulent
  Ripples,   // ten spherical waves of one frequency
  Waves,     // ten spherical waves of their own frequencies
  Crackle,   // distances to the nearest cell points of a random lattice (crackle.cpp)
  Mandel,    // the Mandelbrot iteration of x + i y (mandel.cpp)
};

enum class Wave { Ramp, Sine, Triangle, Scallop, Cubic, Poly };

struct ScalarPattern {
  Function function = Function::Gradient;
  DVec3 axis{1.0, 0.0, 0.0};  // Gradient: the direction (its length scales the pattern)
  int arms = 0;               // Spiral1, Spiral2
  double agate_turb = 1.0;    // Agate: the turbulence's weight
  DVec3 turbulence{0.0};      // the turbulence vector (0: none)
  TurbulenceParams octaves;
  NoiseGenerator generator = NoiseGenerator::RangeCorrected;
  double frequency = 1.0, phase = 0.0;
  Wave wave = Wave::Ramp;
  double exponent = 1.0;  // Poly
  // Crackle: the weights of the three nearest distances, the Minkowski metric, the offset added to
  // each distance, and solid (the noise at the nearest cell point instead)
  DVec3 crackle_form{-1.0, 1.0, 0.0};
  double crackle_metric = 2.0, crackle_offset = 0.0;
  bool crackle_solid = false;
  // Mandel: the iterations, and the value's type (0-6) and factor outside and inside the set
  int mandel_iterations = 0;
  int exterior_type = 1, interior_type = 0;
  double exterior_factor = 1.0, interior_factor = 1.0;
};

// The pattern's function alone (no warp, no wave) at p in the pattern's space.
double raw_value(const ScalarPattern& s, const DVec3& p);

// The classic turbulence warp, p + dturbulence(p) * turbulence, where the pattern does not use the
// turbulence itself (wood and marble do); the identity without turbulence.
DVec3 turbulence_warp(const ScalarPattern& s, const DVec3& p);

// The value a map looks up: raw_value at the warped point, then frequency, phase, wave.
double pattern_value(const ScalarPattern& s, const DVec3& p);

// A colour or pigment map's entries at value v, as POV-Ray searches them (keys need not ascend):
// the last entry from its key on; else the first entry `cur` whose key is >= v, blended with the
// one before it (`prev`) by w = (v - key[prev]) / (key[cur] - key[prev]); prev = cur on a key.
struct MapLookup {
  size_t prev, cur;
  double w;  // the weight of cur
};
template <class Keys>
MapLookup search_map(const Keys& keys, double v) {
  const size_t last = keys.size() - 1;
  if (v >= keys[last]) return {last, last, 1.0};
  size_t cur = 0;
  while (v > keys[cur]) ++cur;
  if (cur == 0 || v == keys[cur]) return {cur, cur, 1.0};
  return {cur - 1, cur, (v - keys[cur - 1]) / (keys[cur] - keys[cur - 1])};
}

}  // namespace ris::patterns
