// ripples: ripples and waves, sums of POV-Ray's ten spherical waves about the wave_sources
// (docs/povray-patterns.md § 5). Both use frequency and phase inside the waves, and
// POV-Ray applies them a second time to the value, as every pattern's.
#include <cmath>

#include "common/scene/patterns/families.hpp"

namespace ris::patterns {

double ripples_value(const ScalarPattern& s, const DVec3& p) {
  const std::vector<WaveSource>& sources = wave_sources();
  const bool own_frequencies = s.function == Function::Waves;
  double sum = 0.0;
  for (const WaveSource& w : sources) {
    double d = glm::length(p - w.position);
    if (d == 0.0) d = 1.0;
    if (own_frequencies) sum += cycloidal(d * s.frequency * w.frequency + s.phase) / w.frequency;
    else sum += cycloidal(d * s.frequency + s.phase);
  }
  const double n = static_cast<double>(sources.size());
  return own_frequencies ? 0.2 * (2.5 + sum / n) : 0.5 * (1.0 + sum / n);
}

}  // namespace ris::patterns
