// spline_textbook: the point at w of segment k of POV-Ray's splines by their textbook definitions,
// independent of the coefficients of common/shapes/spline_curve: de Casteljau for Bezier (points
// 4k .. 4k+3), Catmull-Rom for cubic (k .. k+3, through k+1 and k+2), the parabola through k+1
// and k+2 with the tangent (p[k+2] - p[k]) / 2 at k+1 for quadratic, the line from k to k+1.
#pragma once

#include <vector>

#include "common/math.hpp"
#include "common/shapes/spline_curve.hpp"

namespace ris::test {

inline glm::dvec2 textbook_spline_point(SplineKind kind, const std::vector<glm::dvec2>& points, int k, double w) {
  using DVec2 = glm::dvec2;
  switch (kind) {
    case SplineKind::Bezier: {
      const DVec2* q = &points[4 * k];
      const DVec2 a = glm::mix(q[0], q[1], w), b = glm::mix(q[1], q[2], w), d = glm::mix(q[2], q[3], w);
      return glm::mix(glm::mix(a, b, w), glm::mix(b, d, w), w);
    }
    case SplineKind::Cubic: {
      const DVec2* q = &points[k];
      return 0.5 * (2.0 * q[1] + (-q[0] + q[2]) * w + (2.0 * q[0] - 5.0 * q[1] + 4.0 * q[2] - q[3]) * w * w +
                    (-q[0] + 3.0 * q[1] - 3.0 * q[2] + q[3]) * w * w * w);
    }
    case SplineKind::Quadratic: {
      const DVec2* q = &points[k];
      return q[1] + 0.5 * (q[2] - q[0]) * w + 0.5 * (q[0] - 2.0 * q[1] + q[2]) * w * w;
    }
    case SplineKind::Linear: break;
  }
  return glm::mix(points[k], points[k + 1], w);
}

}  // namespace ris::test
