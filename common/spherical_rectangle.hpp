// spherical_rectangle: uniform sampling of the solid angle a rectangle subtends from a point, after
// Urena, Fajardo and King, "An Area-Preserving Parametrization for Spherical Rectangles", EGSR 2013
// (Computer Graphics Forum 32(4)), sections 3 and 4. The rectangle is projected onto the unit
// sphere around the reference point; its solid angle S is the spherical excess of the four
// internal angles (Girard's theorem), u.x picks the sub-rectangle [x0, xu] of area u.x S
// (a closed-form inversion, eq. 4-6), u.y a height uniform in the projected area of that column.
//
// Precision: everything is evaluated in double. The solid angle, a difference of angles near pi/2,
// has an absolute error of about 1e-15 sr (measured relative error 9e-8 at 1e-8 sr, 5e-6 at 1e-10)
// and stays accurate to within 1e-4 of 2 pi (a point next to the rectangle's plane). Outside
// kMinSolidAngle..kMaxSolidAngle the caller should sample by area instead (pbrt-v4, which works in
// float, uses the method only for 3e-4 < S < 6.22 sr; tests/test_spherical_rectangle.cpp measures
// our range against the Van Oosterom-Strackee solid angle).
#pragma once

#include "common/math.hpp"

namespace ris {

class SphericalRectangle {
 public:
  static constexpr double kMinSolidAngle = 1e-8;
  static constexpr double kMaxSolidAngle = 2.0 * kPiD - 1e-6;

  // The rectangle with corner `corner` and perpendicular edges ex, ey, seen from o. A point in the
  // rectangle's plane (z0 = 0) or a degenerate rectangle gives solid_angle() = 0.
  SphericalRectangle(const Vec3& o, const Vec3& corner, const Vec3& ex, const Vec3& ey);

  double solid_angle() const { return solid_angle_; }
  // Usable when the solid angle is within the precise range above.
  bool usable() const { return solid_angle_ >= kMinSolidAngle && solid_angle_ <= kMaxSolidAngle; }
  // The point of the rectangle seen in the direction of the sample; uniform per steradian with
  // pdf_sa = 1 / solid_angle(). Requires solid_angle() > 0.
  Vec3 sample(Vec2 u) const;

 private:
  DVec3 o_, x_, y_, z_;
  double x0_ = 0, y0_ = 0, z0_ = 0, x1_ = 0, y1_ = 0;
  double b0_ = 0, b1_ = 0, k_ = 0;
  double solid_angle_ = 0;
};

}  // namespace ris
