// families: the pattern functions of scalar_pattern by family, each in a file of its own
// (geometric.cpp, noise_patterns.cpp, ripples.cpp, crackle.cpp, mandel.cpp); POV-Ray's formulas (docs/povray-patterns.md).
#pragma once

#include "common/scene/patterns/scalar_pattern.hpp"

namespace ris::patterns {

// POV-Ray's sin(2 pi v), evaluated from v's fractional part as POV-Ray's `cycloidal` does.
double cycloidal(double v);
// 0 -> 1 -> 0 over each unit: 2 frac(v) below a half, 2 (1 - frac(v)) above.
double triangle_wave(double v);

double geometric_value(const ScalarPattern& s, const DVec3& p);  // gradient ... spiral2
double noise_value(const ScalarPattern& s, const DVec3& p);      // bozo ... wood
double ripples_value(const ScalarPattern& s, const DVec3& p);    // ripples, waves
double crackle_value(const ScalarPattern& s, const DVec3& p);    // crackle.cpp
double mandel_value(const ScalarPattern& s, const DVec3& p);     // mandel.cpp

}  // namespace ris::patterns
