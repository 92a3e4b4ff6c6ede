// quartic: POV-Ray's quartic { <a0, ..., a34> } and quadric, the points where a polynomial of
// degree 4 (2) in x, y, z vanishes (docs/analytic-oracles.md § D.15). The 35 coefficients are in
// POV-Ray's order: the terms x^i y^j z^k of degree <= 4 with i, then j, then k descending
// (x^4, x^3 y, x^3 z, x^3, x^2 y^2, ..., z, 1). A ray o + t d makes every term a polynomial in t;
// their sum is a quartic in t (in double), solved by poly_roots.hpp with each coefficient's
// error bound. The normal is the gradient; inside is where the polynomial is negative (POV-Ray's
// Inside_Poly). The surface may be unbounded: it enters the BVH only cut by the region it is
// clipped to (clipped_by, bounded_by or a CSG parent), as a plane does.
#pragma once

#include <array>
#include <memory>

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"

namespace ris {

inline constexpr int kQuarticTerms = 35;
using QuarticCoefficients = std::array<double, kQuarticTerms>;

// The exponents (i, j, k) of x, y, z of term `index` in POV-Ray's order.
struct QuarticTerm {
  int i, j, k;
};
const std::array<QuarticTerm, kQuarticTerms>& quartic_terms();

// quadric { <A, B, C>, <D, E, F>, <G, H, I>, J }: A x^2 + B y^2 + C z^2 + D xy + E xz + F yz +
// G x + H y + I z + J as the 35 quartic coefficients.
QuarticCoefficients quadric_coefficients(const DVec3& abc, const DVec3& def, const DVec3& ghi,
                                         double j);

struct Quartic {
  // Shared: the coefficients are many, and a primitive is copied by value.
  std::shared_ptr<const QuarticCoefficients> c;

  // The polynomial at p, and its gradient (when asked).
  double value(const DVec3& p, DVec3* gradient = nullptr) const;
  // Unbounded: cut by the clip region (ShapePrimitive::world_bounds).
  Aabb bounds() const { return {Vec3(-kInfinity), Vec3(kInfinity)}; }
  // Inside: the polynomial <= 0 (the boundary counts).
  bool inside(const DVec3& p) const { return value(p) <= 0.0; }
  // The nearest hit in (0, tmax): ng along the gradient (outward), uv = (0, 0).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;
};

}  // namespace ris
