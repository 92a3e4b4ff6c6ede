// superellipsoid: POV-Ray's superellipsoid { <e, n> }, the surface
//   (|x|^(2/e) + |y|^(2/e))^(e/n) + |z|^(2/n) = 1
// (Barr's superquadric, IEEE CG&A 1981; docs/analytic-oracles.md § D.14), tessellated into
// triangles at load: its ray equation has no closed form and POV-Ray itself searches it
// numerically. The vertices lie on the surface at a grid of the parametric angles,
//   x = c(v)^n c(u)^e, y = c(v)^n s(u)^e, z = s(v)^n  (signed powers),
// each with the surface's own normal (Barr's dual form, exponents 2 - e and 2 - n) as its shading
// normal. The tessellation error (the largest distance of a triangle from the surface, measured by
// tests/test_superellipsoid.cpp) is stated there and in DESIGN.md.
#pragma once

#include <array>
#include <vector>

#include "common/math.hpp"

namespace ris {

struct SuperellipsoidMesh {
  std::vector<DVec3> points;
  std::vector<DVec3> normals;             // unit, one per point; (0, 0, 0) where undefined
  std::vector<std::array<int, 3>> faces;  // counter-clockwise seen from outside
};

inline constexpr int kSuperellipsoidSegments = 64;  // around z; half as many from pole to pole

// The surface's mesh for exponents e, n > 0 (the caller checks them).
SuperellipsoidMesh tessellate_superellipsoid(double e, double n,
                                             int segments = kSuperellipsoidSegments);

// The implicit function's value minus 1 at p (0 on the surface, < 0 inside).
double superellipsoid_value(double e, double n, const DVec3& p);

}  // namespace ris
