// spline_curve: the plane curves of POV-Ray's prism (in x, z) and lathe (in radius, height),
// docs/povray-shapes.md § 1 and § 2. A curve is a list of segments, each a cubic polynomial in its
// parameter w in [0, 1] with the coefficients of POV-Ray's linear, quadratic, cubic (Catmull-Rom)
// or Bezier (Bernstein) spline; the even-odd crossing count says which points it holds.
#pragma once

#include <cstddef>
#include <vector>

#include "common/math.hpp"

namespace ris {

enum class SplineKind { Linear, Quadratic, Cubic, Bezier };

// One segment: f(w) = c[0] + c[1] w + c[2] w^2 + c[3] w^3 in the plane, running from `start`
// (f(0)) to `end` (f(1)) as the points gave them, and the sign that turns (f'_2, -f'_1) outward.
struct CurveSegment {
  glm::dvec2 c[4];
  glm::dvec2 start, end;
  glm::dvec2 lo, hi;  // the segment's bounding rectangle (set_bounds)
  double outward = 1.0;
  glm::dvec2 at(double w) const { return ((c[3] * w + c[2]) * w + c[1]) * w + c[0]; }
  glm::dvec2 tangent(double w) const { return (3.0 * c[3] * w + 2.0 * c[2]) * w + c[1]; }
  // lo, hi: the ends and the extremes where a coordinate's derivative vanishes inside (0, 1).
  void set_bounds();
};

// The segment of the spline from point i (the table of docs/povray-shapes.md § 1): linear
// p[i] -> p[i+1]; quadratic p[i+1] -> p[i+2]; cubic p[i+1] -> p[i+2]; Bezier p[i] -> p[i+3].
CurveSegment spline_segment(SplineKind kind, const std::vector<glm::dvec2>& p, size_t i);

// Crossings of the ray from q along +first coordinate with segments [begin, end): each segment
// is cut where its second coordinate is extreme, and a piece crosses q's line when "second < q's"
// differs at its two ends (the ends of a segment taken from the points themselves, so two segments
// agree at the point they share and a touching curve counts twice or not at all).
int crossings(const std::vector<CurveSegment>& segs, size_t begin, size_t end, const glm::dvec2& q);

// Twice the signed area swept by segments [begin, end) about the origin (Green: the integral of
// f_1 f_2' - f_2 f_1' dw; its degree is 5, so 3-point Gauss-Legendre is exact): positive for a
// counter-clockwise closed curve.
double twice_area(const std::vector<CurveSegment>& segs, size_t begin, size_t end);

}  // namespace ris
