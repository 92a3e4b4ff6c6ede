#include "common/scene/patterns/scalar_pattern.hpp"

#include <cmath>

#include "common/scene/patterns/families.hpp"

namespace ris::patterns {

double cycloidal(double v) {
  if (v >= 0.0) return std::sin((v - std::floor(v)) * 2.0 * kPiD);
  return -std::sin(-(v + std::floor(-v)) * 2.0 * kPiD);
}

double triangle_wave(double v) {
  const double offset = v >= 0.0 ? v - std::floor(v) : v + 1.0 + std::floor(std::abs(v));
  return offset >= 0.5 ? 2.0 * (1.0 - offset) : 2.0 * offset;
}

double raw_value(const ScalarPattern& s, const DVec3& p) {
  switch (s.function) {
    case Function::Gradient:
    case Function::Planar:
    case Function::Onion:
    case Function::Radial:
    case Function::Leopard:
    case Function::Spiral1:
    case Function::Spiral2: return geometric_value(s, p);
    case Function::Ripples:
    case Function::Waves: return ripples_value(s, p);
    case Function::Crackle: return crackle_value(s, p);
    case Function::Mandel: return mandel_value(s, p);
    default: return noise_value(s, p);
  }
}

DVec3 turbulence_warp(const ScalarPattern& s, const DVec3& p) {
  // Wood and marble use the turbulence in their own formulas; POV-Ray skips the warp for them.
  if (s.turbulence == DVec3(0.0) || s.function == Function::Wood || s.function == Function::Marble) return p;
  return p + dturbulence(p, s.octaves) * s.turbulence;
}

double pattern_value(const ScalarPattern& s, const DVec3& p) {
  double v = raw_value(s, turbulence_warp(s, p));
  // POV-Ray's frequency and phase: modulo 1.00001 (its constant), negative values wrapped into [0, 1).
  if (s.frequency != 0.0) v = std::fmod(v * s.frequency + s.phase, 1.00001);
  if (v < 0.0) v -= std::floor(v);
  switch (s.wave) {
    case Wave::Ramp: return v;
    case Wave::Sine: return (1.0 + cycloidal(v)) * 0.5;
    case Wave::Triangle: return triangle_wave(v);
    case Wave::Scallop: return std::abs(cycloidal(v * 0.5));
    case Wave::Cubic: return v * v * (3.0 - 2.0 * v);
    case Wave::Poly: return std::pow(v, s.exponent);
  }
  return v;
}

}  // namespace ris::patterns
