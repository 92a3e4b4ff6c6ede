// spherical_rectangle: uniform sampling of the solid angle a rectangle subtends from a point, after
// Urena, Fajardo and King, "An Area-Preserving Parametrization for Spherical Rectangles", EGSR 2013
// (Computer Graphics Forum 32(4)), sections 3 and 4. The rectangle is projected onto the unit
// sphere around the reference point; its solid angle S is the spherical excess of the four
// internal angles (Girard's theorem), u.x picks the sub-rectangle [x0, xu] of area u.x S
// (a closed-form inversion, eq. 4-6), u.y a height uniform in the projected area of that column.
//
// Cost. The paper's algorithm takes four acos (the internal angles) per construction and a sin
// and cos per sample. Here no angle is ever formed:
//  - the solid angle is Van Oosterom and Strackee's (1983) formula for the two triangles of the
//    rectangle, tan(S_i / 2) = N / D_i, with both half-angles added in one atan2 (polar_angle, a
//    polynomial in double, relative error 3e-9; rectangle_solid_angle); in the rectangle's frame
//    the triple product N = |z0| w h is exact, so S keeps that precision even for a tiny or
//    far-off rectangle;
//  - the angle k = 2 pi - gamma_2 - gamma_3 the inversion starts from is kept as (cos k, sin k),
//    from the internal angles' cosines (products of the edge-plane normals' z) and sines (closed
//    forms without cancellation, see the .cpp);
//  - a sample rotates (cos k, sin k) by phi = u.x S: one float sincos of phi / 2, with the
//    versine 2 sin^2(phi / 2) in place of 1 - cos(phi), which has no cancellation for small phi.
//
// Precision: the rest is evaluated in double. The solid angle has a relative error below 3e-9
// from 1e-10 sr to 2 pi (tests/test_spherical_rectangle.cpp measures it against Van Oosterom-
// Strackee in the world frame, from 1e-8 sr to within 1e-4 of 2 pi; a float atan2 gave 5e-8, the
// acos form before it 1e-15 sr absolute, 9e-8 relative at 1e-8 sr). The sampling map is limited
// by cos(au) and sin(au), known to about 1e-16 absolute against a column of width S:
// kMinSolidAngle = 1e-9 keeps that within 1e-7 of the light's size, far below the float rounding
// of the point returned. Outside kMinSolidAngle..kMaxSolidAngle the caller should sample by area
// instead (pbrt-v4, which works in float, uses the method only for 3e-4 < S < 6.22 sr).
#pragma once

#include "common/math.hpp"

namespace ris {

// A rectangle corner + s ex + t ey (s, t in [0, 1], ex perpendicular to ey) with its unit frame,
// computed once per light: x = ex / |ex|, y = ey / |ey|, z = x cross y. width = 0 when degenerate.
struct RectangleFrame {
  DVec3 corner{0.0}, x{1, 0, 0}, y{0, 1, 0}, z{0, 0, 1};
  double width = 0, height = 0;
};
RectangleFrame rectangle_frame(const Vec3& corner, const Vec3& ex, const Vec3& ey);

// The solid angle the rectangle subtends at o (0 when o is in its plane or it is degenerate), the
// same value SphericalRectangle(o, r).solid_angle() returns, for MIS pdfs without the sampling setup.
double rectangle_solid_angle(const Vec3& o, const RectangleFrame& r);

// atan2(y, x) in double with a relative error below 3e-9 (a polynomial: no libm call), the same
// quadrants and signs; the solid angle's half-angle (inf and NaN go to std::atan2).
double polar_angle(double y, double x);

class SphericalRectangle {
 public:
  static constexpr double kMinSolidAngle = 1e-9;
  static constexpr double kMaxSolidAngle = 2.0 * kPiD - 1e-6;
  static bool usable(double solid_angle) { return solid_angle >= kMinSolidAngle && solid_angle <= kMaxSolidAngle; }

  // The rectangle with corner `corner` and perpendicular edges ex, ey, seen from o. A point in the
  // rectangle's plane (z0 = 0) or a degenerate rectangle gives solid_angle() = 0.
  SphericalRectangle(const Vec3& o, const Vec3& corner, const Vec3& ex, const Vec3& ey);
  SphericalRectangle(const Vec3& o, const RectangleFrame& r);

  double solid_angle() const { return solid_angle_; }
  // Usable when the solid angle is within the precise range above.
  bool usable() const { return usable(solid_angle_); }
  // The point of the rectangle seen in the direction of the sample; uniform per steradian with
  // pdf_sa = 1 / solid_angle(). Requires solid_angle() > 0.
  Vec3 sample(Vec2 u) const;

 private:
  DVec3 o_, x_, y_, z_;
  double x0_ = 0, y0_ = 0, z0_ = 0, x1_ = 0, y1_ = 0;
  double b0_ = 0, b1_ = 0, one_minus_b0sq_ = 0, cos_k_ = 1, sin_k_ = 0;
  double solid_angle_ = 0;
};

}  // namespace ris
