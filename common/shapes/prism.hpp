// prism: POV-Ray's prism { [linear_sweep|conic_sweep] [linear_spline|quadratic_spline|
// cubic_spline|bezier_spline] H1, H2, N, <P1>, ... [open] } (docs/povray-shapes.md § 1). A closed
// curve in the xz plane (one or more loops of spline segments, each a cubic polynomial in its
// parameter w in [0, 1]) swept along y from H1 to H2: straight up (linear sweep) or along the
// lines through the origin (conic sweep: the curve scaled by y), with the caps y = H1, y = H2.
// Inside is where a ray in the curve's plane crosses the curve an odd number of times (loops inside
// loops are holes), as POV-Ray's in_curve counts.
//
// A ray o + s d meets a segment's side where a polynomial in w of the segment's degree vanishes:
// linear sweep, the 2-D cross product of d and f(w) - o; conic sweep, the triple product of the
// line through the origin and f(w), and o x d. Its roots in [0, 1] come from poly_roots (in double,
// with each coefficient's error bound); the hit point is put back on the surface from w, the
// normal is the curve's tangent turned outward.
#pragma once

#include <memory>
#include <vector>

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/spline_curve.hpp"

namespace ris {

// The closed curve of a prism (its sub-prisms' loops together) and its bounding rectangle.
struct PrismCurve {
  std::vector<CurveSegment> segments;
  glm::dvec2 lo{0.0}, hi{0.0};
  bool closing_point_added = false;  // a linear prism left open, closed with its first point
  // Whether q is inside (an odd number of crossings of the ray from q along +x).
  bool inside(const glm::dvec2& q) const;
};

// The segments of POV-Ray's Compute_Prism from the points as written (the spline's basis, the
// start of each sub-prism where a loop closes), with each loop's outward sign from its signed area
// and how many other loops hold it. Throws std::invalid_argument with POV-Ray's reason when the
// points do not make closed loops (too few, a quadratic, cubic or Bezier loop that does not close).
PrismCurve prism_curve(SplineKind kind, const std::vector<glm::dvec2>& points);

struct Prism {
  std::shared_ptr<const PrismCurve> curve;  // shared: a primitive is copied by value
  double height1 = 0.0, height2 = 1.0;      // height1 < height2
  bool conic = false;                       // conic_sweep: the curve at height y is y f(w)
  bool open = false;                        // no caps

  Aabb bounds() const;
  // Inside: height1 <= y <= height2 and the cross-section's curve holds the point (conic: the
  // point scaled by 1/y).
  bool inside(const DVec3& p) const;
  // The nearest hit in (0, tmax): ng outward, uv = (0, 0).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
};

}  // namespace ris
