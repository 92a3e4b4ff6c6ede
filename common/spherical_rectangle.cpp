#include "common/spherical_rectangle.hpp"

namespace ris {
namespace {

double clamp1(double x) { return std::clamp(x, -1.0, 1.0); }

}  // namespace

SphericalRectangle::SphericalRectangle(const Vec3& o, const Vec3& corner, const Vec3& ex, const Vec3& ey) {
  // Section 3: the local frame (x along ex, y along ey, z towards the rectangle's far side).
  DVec3 dex(ex), dey(ey);
  double exl = glm::length(dex), eyl = glm::length(dey);
  o_ = DVec3(o);
  if (!(exl > 0.0) || !(eyl > 0.0)) return;
  x_ = dex / exl;
  y_ = dey / eyl;
  z_ = glm::cross(x_, y_);
  DVec3 d = DVec3(corner) - o_;
  z0_ = glm::dot(d, z_);
  if (z0_ > 0.0) {
    z_ = -z_;
    z0_ = -z0_;
  }
  if (!(z0_ < 0.0)) return;  // o lies in the rectangle's plane: the rectangle subtends no solid angle
  x0_ = glm::dot(d, x_);
  y0_ = glm::dot(d, y_);
  x1_ = x0_ + exl;
  y1_ = y0_ + eyl;

  // The four vertices, the normals of the planes through o and each edge, the internal angles.
  DVec3 v00(x0_, y0_, z0_), v01(x0_, y1_, z0_), v10(x1_, y0_, z0_), v11(x1_, y1_, z0_);
  DVec3 n0 = glm::normalize(glm::cross(v00, v10));
  DVec3 n1 = glm::normalize(glm::cross(v10, v11));
  DVec3 n2 = glm::normalize(glm::cross(v11, v01));
  DVec3 n3 = glm::normalize(glm::cross(v01, v00));
  double g0 = std::acos(clamp1(-glm::dot(n0, n1)));
  double g1 = std::acos(clamp1(-glm::dot(n1, n2)));
  double g2 = std::acos(clamp1(-glm::dot(n2, n3)));
  double g3 = std::acos(clamp1(-glm::dot(n3, n0)));
  b0_ = n0.z;
  b1_ = n2.z;
  k_ = 2.0 * kPiD - g2 - g3;
  // Girard: S = sum of the internal angles - 2 pi.
  solid_angle_ = std::max(0.0, g0 + g1 - k_);
}

Vec3 SphericalRectangle::sample(Vec2 u) const {
  // Section 4.1: the x coordinate whose column [x0, xu] has solid angle u.x S.
  double au = double(u.x) * solid_angle_ + k_;
  double fu = (std::cos(au) * b0_ - b1_) / std::sin(au);
  double cu = std::copysign(1.0, fu) / std::sqrt(fu * fu + b0_ * b0_);
  cu = clamp1(cu);
  double xu = -(cu * z0_) / std::sqrt(std::max(0.0, (1.0 - cu) * (1.0 + cu)));
  if (!std::isfinite(xu)) xu = cu > 0.0 ? x1_ : x0_;
  xu = std::clamp(xu, x0_, x1_);
  // Section 4.2: a height uniform in the projection of that column (h = sin of the elevation).
  double dist = std::sqrt(xu * xu + z0_ * z0_);
  double h0 = y0_ / std::sqrt(dist * dist + y0_ * y0_);
  double h1 = y1_ / std::sqrt(dist * dist + y1_ * y1_);
  double hv = h0 + double(u.y) * (h1 - h0);
  double hv2 = hv * hv;
  double yv = hv2 < 1.0 ? hv * dist / std::sqrt(1.0 - hv2) : y1_;
  yv = std::clamp(yv, y0_, y1_);
  return Vec3(o_ + xu * x_ + yv * y_ + z0_ * z_);
}

}  // namespace ris
