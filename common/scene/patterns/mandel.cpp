// mandel: POV-Ray 3.7's Mandelbrot pattern (docs/povray-patterns.md § 11). The point's x and y are
// the complex number c; z <- z^2 + c from z = c runs for at most `mandel N` iterations. A point
// whose |z| passes 2 is exterior, one that stays is interior; each gets a value by its type and
// factor (POV-Ray's fractal_exterior_color and fractal_interior_color).
#include <cmath>

#include "common/scene/patterns/families.hpp"

namespace ris::patterns {

double mandel_value(const ScalarPattern& s, const DVec3& p) {
  const double x = p.x, y = p.y;
  double a = x, b = y, a2 = a * a, b2 = b * b;
  double min_dist2 = a2 + b2;
  const int n = s.mandel_iterations;
  for (int i = 0; i < n; ++i) {
    b = 2.0 * a * b + y;
    a = a2 - b2 + x;
    a2 = a * a, b2 = b * b;
    const double dist2 = a2 + b2;
    min_dist2 = std::min(min_dist2, dist2);
    if (dist2 > 4.0) {
      const double f = s.exterior_factor;
      switch (s.exterior_type) {
        case 0: return f;
        case 1: return static_cast<double>(i) / n;  // the factor is not used
        case 2: return a * f;
        case 3: return b * f;
        case 4: return a2 * f;
        case 5: return b2 * f;
        default: return std::sqrt(a2 + b2) * f;
      }
    }
  }
  const double f = s.interior_factor;
  switch (s.interior_type) {
    case 0: return f;
    case 1: return std::sqrt(min_dist2) * f;
    case 2: return a * f;
    case 3: return b * f;
    case 4: return a2 * f;
    case 5: return b2 * f;
    default: return a2 + b2 * f;  // POV-Ray 3.7's own precedence: the factor weighs b^2 alone
  }
}

}  // namespace ris::patterns
