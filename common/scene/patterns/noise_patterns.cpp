// noise_patterns: the patterns built on POV-Ray's noise and turbulence (bozo, dents, granite,
// wrinkles, agate, marble, wood), as POV-Ray 3.7 evaluates them (docs/povray-patterns.md
// § 4).
#include <algorithm>
#include <cmath>

#include "common/scene/patterns/families.hpp"

namespace ris::patterns {

namespace {
// One octave of granite and wrinkles: the noise, or for generators 2 and 3 the noise stretched to
// 2n - 0.5 and clipped to [0, 1] (POV-Ray's range correction of the octave sums).
double stretched(const DVec3& p, NoiseGenerator g) {
  const double n = noise(p, g);
  return g == NoiseGenerator::Original ? n : std::clamp(2.0 * n - 0.5, 0.0, 1.0);
}

double granite(const DVec3& p, NoiseGenerator g) {
  double sum = 0.0, freq = 1.0;
  for (int i = 0; i < 6; ++i, freq *= 2.0) {
    const double n = noise(p * (4.0 * freq), g);
    const double t = g == NoiseGenerator::Original ? std::abs(0.5 - n) : std::min(0.5, std::abs(1.0 - 2.0 * n));
    sum += t / freq;
  }
  return sum;
}

double wrinkles(const DVec3& p, NoiseGenerator g) {
  double value = stretched(p, g), lambda = 2.0, omega = 0.5;
  for (int i = 1; i < 10; ++i, lambda *= 2.0, omega *= 0.5) value += omega * stretched(p * lambda, g);
  return value / 2.0;
}

// Wood: rings about the z axis; turbulence moves x and y by a sine of the turbulent point.
double wood(const ScalarPattern& s, const DVec3& p) {
  DVec3 q(p.x, p.y, 0.0);
  if (s.turbulence != DVec3(0.0)) {
    const DVec3 d = dturbulence(p, s.octaves);
    q.x += cycloidal((p.x + d.x) * s.turbulence.x);
    q.y += cycloidal((p.y + d.y) * s.turbulence.y);
  }
  return glm::length(q);
}

double agate(const ScalarPattern& s, const DVec3& p) {
  const double turb = s.agate_turb * turbulence(p, s.octaves, s.generator);
  const double n = 0.5 * (cycloidal(1.3 * turb + 1.1 * p.z) + 1.0);
  return n < 0.0 ? 0.0 : std::pow(std::min(1.0, n), 0.77);
}
}  // namespace

double noise_value(const ScalarPattern& s, const DVec3& p) {
  switch (s.function) {
    case Function::Bozo: return noise(p, s.generator);
    case Function::Dents: {
      const double n = noise(p, s.generator);
      return n * n * n;
    }
    case Function::Granite: return granite(p, s.generator);
    case Function::Wrinkles: return wrinkles(p, s.generator);
    case Function::Agate: return agate(s, p);
    case Function::Marble:
      return p.x + (s.turbulence.x != 0.0 ? s.turbulence.x * turbulence(p, s.octaves, s.generator) : 0.0);
    case Function::Wood: return wood(s, p);
    default: return 0.0;
  }
}

}  // namespace ris::patterns
