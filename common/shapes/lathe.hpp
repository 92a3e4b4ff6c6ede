// lathe: POV-Ray's lathe { [linear_spline|quadratic_spline|cubic_spline|bezier_spline] N, <P1>,
// ... } (docs/povray-shapes.md § 2). A curve in the (radius, height) plane (spline segments, each
// a cubic polynomial in its parameter w in [0, 1], the points' x the radius, y the height)
// revolved about the y axis. Inside is where the ray from the point outward along the radius
// crosses the curve an odd number of times, as POV-Ray's Inside counts (an open curve is closed,
// in effect, by the horizontal lines from its ends toward the axis).
//
// A ray o + s d meets a segment where the ray's squared distance from the axis at the height
// f_y(w) is f_x(w)^2: with g = f_y - o_y, r = d_x^2 + d_z^2, m = d_x o_x + d_z o_z,
//   r g(w)^2 + 2 d_y m g(w) + d_y^2 (o_x^2 + o_z^2 - f_x(w)^2) = 0,
// a polynomial in w of twice the segment's degree (2, 4 or 6), solved by poly_roots in double with
// each coefficient's error bound; then s = g(w) / d_y. A ray nearly horizontal (|d_y| <= 1e-6,
// where the two roots of a crossing merge within the coefficients' rounding) takes instead the
// roots of g(w) = 0 with s from the ray's quadratic in s, refined by Newton's method on both
// equations. The hit point is put back on the surface from w; the normal is the curve's tangent
// revolved and turned outward.
#pragma once

#include <memory>
#include <vector>

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/spline_curve.hpp"

namespace ris {

// The revolved curve: its segments in the (radius, height) plane, each with the sign that turns
// (f'_y, -f'_x) outward, and their bounding rectangle (the radius as written, possibly negative
// at the ends).
struct LatheCurve {
  std::vector<CurveSegment> segments;
  glm::dvec2 lo{0.0}, hi{0.0};
  double max_radius = 0.0;  // the largest |f_x| (the surface's radius)
  // Whether (rho, y) is inside: rho >= lo.x (POV-Ray's Radius1) and an odd number of crossings
  // of the ray from it along +radius.
  bool inside(const glm::dvec2& q) const;
};

// The segments of POV-Ray's Compute_Lathe from the points as written: linear N - 1, quadratic
// N - 2, cubic N - 3 (Catmull-Rom), Bezier N / 4, one per step, no loops. The outward sign comes
// from the signed area of the curve closed by the lines toward the axis. Throws
// std::invalid_argument with POV-Ray's reason when there are too few points.
LatheCurve lathe_curve(SplineKind kind, const std::vector<glm::dvec2>& points);

struct Lathe {
  std::shared_ptr<const LatheCurve> curve;  // shared: a primitive is copied by value

  Aabb bounds() const;
  bool inside(const DVec3& p) const;
  // The nearest hit in (0, tmax): ng outward, uv = (0, 0).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
};

}  // namespace ris
