// geometric: the patterns that are closed-form functions of the point (gradient, planar, onion,
// radial, leopard, spiral1, spiral2), as POV-Ray 3.7 evaluates them (docs/povray-patterns.md
// § 3).
#include <cmath>

#include "common/scene/patterns/families.hpp"

namespace ris::patterns {

namespace {
// Spirals about the z axis: the angle phi in [0, 2 pi) from POV-Ray's asin form, turbulence along x;
// spiral2 folds the spiral and the radius by triangle waves.
double spiral(const ScalarPattern& s, const DVec3& p, bool folded) {
  const double turb = s.turbulence.x != 0.0 ? s.turbulence.x * turbulence(p, s.octaves, s.generator) : 0.0;
  const double r = std::sqrt(p.x * p.x + p.y * p.y);
  double phi = 0.0;
  if (r != 0.0) phi = p.x < 0.0 ? 1.5 * kPiD - std::asin(p.y / r) : 0.5 * kPiD + std::asin(p.y / r);
  const double v = p.z + r + s.arms * phi / (2.0 * kPiD) + turb;
  return folded ? triangle_wave(r) + triangle_wave(v) : v;
}
}  // namespace

double geometric_value(const ScalarPattern& s, const DVec3& p) {
  switch (s.function) {
    case Function::Gradient: {
      const double v = glm::dot(p, s.axis);
      return v > 1.0 ? std::fmod(v, 1.0) : v;
    }
    case Function::Planar: {
      const double v = std::abs(p.y);
      return v > 1.0 ? 0.0 : 1.0 - v;
    }
    case Function::Onion: return std::fmod(glm::length(p), 1.0);
    case Function::Radial:
      if (std::abs(p.x) < 0.001 && std::abs(p.z) < 0.001) return 0.25;
      return 0.25 + (std::atan2(p.x, p.z) + kPiD) / (2.0 * kPiD);
    case Function::Leopard: {
      const double v = (std::sin(p.x) + std::sin(p.y) + std::sin(p.z)) / 3.0;
      return v * v;
    }
    case Function::Spiral1: return spiral(s, p, false);
    case Function::Spiral2: return spiral(s, p, true);
    default: return 0.0;
  }
}

}  // namespace ris::patterns
