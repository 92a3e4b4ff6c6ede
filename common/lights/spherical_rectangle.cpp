#include "common/lights/spherical_rectangle.hpp"

namespace ris {

// atan t = t g(t^2) on [0, 1]: g a near-minimax polynomial of degree 9 (mpmath chebyfit of
// atan(sqrt(s)) / sqrt(s) on s in [0, 1]; |g / that - 1| <= 2.84e-9 with these double
// coefficients), evaluated by Estrin's scheme (the pairs and the powers s^2, s^4, s^8 side by
// side, not Horner's chain of nine multiply-adds). The other octants by atan t = pi/2 - atan(1/t)
// and x -> -x. It replaced libm's float atan2f, three calls deep: 4 % of ch10's time on the
// Cornell box, polar_angle takes 2 %.
double polar_angle(double y, double x) {
  if (!std::isfinite(x) || !std::isfinite(y)) return std::atan2(y, x);
  const double ax = std::abs(x), ay = std::abs(y);
  const bool steep = ay > ax;  // beyond 45 degrees from the x axis
  const double hi = steep ? ay : ax;
  if (hi == 0.0) return std::atan2(y, x);  // the signed zeros
  const double t = (steep ? ax : ay) / hi, s = t * t, s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
  constexpr double c[10] = {0.9999999971605454,    -0.3333327629198255,   0.19998075281148714,
                            -0.14260016082820906,  0.10932341501303093,   -0.08349724968301601,
                            0.05708955593030619,   -0.030351864785781172, 0.010487649254949306,
                            -0.0017011700640685973};
  const double g = (c[0] + c[1] * s) + s2 * (c[2] + c[3] * s) +
                   s4 * ((c[4] + c[5] * s) + s2 * (c[6] + c[7] * s)) + s8 * (c[8] + c[9] * s);
  double a = t * g;
  if (steep) a = 0.5 * kPiD - a;
  if (x < 0.0) a = kPiD - a;
  return std::copysign(a, y);
}

namespace {

// Section 3: the reference point's offset d = corner - o in the rectangle's frame. The
// rectangle spans [x0, x1] x [y0, y1] at height z0 (z0 is made negative by the caller's choice of
// the z axis pointing away from o).
struct LocalRect {
  double x0, y0, z0, x1, y1;
};

LocalRect local_rect(const DVec3& o, const RectangleFrame& r, const DVec3& z) {
  const DVec3 d = r.corner - o;
  const double x0 = glm::dot(d, r.x), y0 = glm::dot(d, r.y);
  return {x0, y0, glm::dot(d, z), x0 + r.width, y0 + r.height};
}

// Van Oosterom and Strackee (1983): a triangle (a, b, c) seen from the origin subtends
// Omega = 2 atan2(N, D), N = |a . (b x c)|, D = |a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|.
// The rectangle is the triangles (v00, v10, v11) and (v00, v11, v01); for both the triple product
// is |z0| w h, computed from the edge lengths without cancellation. The two half-angles are added
// in one atan2: tan(t1 + t2) has sine N (D1 + D2) and cosine D1 D2 - N^2 (both over |..|^2), and
// t1 + t2 = S / 2 < pi, so atan2 gives it back.
// Everything is in double, the atan2 too (polar_angle: a polynomial, relative error below 3e-9,
// cheaper than libm's float atan2f, which it replaced): S has the relative error of polar_angle.
// No cancellation for small S: both arguments keep their relative precision.
// r00 and r01 (the lengths of v00 and v01) are returned for the sampling setup.
double solid_angle_local(const LocalRect& l, double width, double height, double* r00_out = nullptr,
                         double* r01_out = nullptr) {
  const double zz = l.z0 * l.z0;
  auto dot = [zz](double xa, double ya, double xb, double yb) { return xa * xb + ya * yb + zz; };
  const double r00 = std::sqrt(dot(l.x0, l.y0, l.x0, l.y0)), r10 = std::sqrt(dot(l.x1, l.y0, l.x1, l.y0));
  const double r11 = std::sqrt(dot(l.x1, l.y1, l.x1, l.y1)), r01 = std::sqrt(dot(l.x0, l.y1, l.x0, l.y1));
  if (r00_out) *r00_out = r00;
  if (r01_out) *r01_out = r01;
  const double d00_11 = dot(l.x0, l.y0, l.x1, l.y1);
  const double d1 = r00 * r10 * r11 + dot(l.x0, l.y0, l.x1, l.y0) * r11 + d00_11 * r10 + dot(l.x1, l.y0, l.x1, l.y1) * r00;
  const double d2 = r00 * r11 * r01 + d00_11 * r01 + dot(l.x0, l.y0, l.x0, l.y1) * r11 + dot(l.x1, l.y1, l.x0, l.y1) * r00;
  const double n = std::abs(l.z0) * width * height;
  return std::max(0.0, 2.0 * polar_angle(n * (d1 + d2), d1 * d2 - n * n));
}

}  // namespace

RectangleFrame rectangle_frame(const Vec3& corner, const Vec3& ex, const Vec3& ey) {
  RectangleFrame r;
  r.corner = DVec3(corner);
  const DVec3 dex(ex), dey(ey);
  const double w = glm::length(dex), h = glm::length(dey);
  if (!(w > 0.0) || !(h > 0.0) || !std::isfinite(w) || !std::isfinite(h)) return r;
  r.width = w;
  r.height = h;
  r.x = dex / w;
  r.y = dey / h;
  r.z = glm::cross(r.x, r.y);
  return r;
}

double rectangle_solid_angle(const Vec3& o, const RectangleFrame& r) {
  if (!(r.width > 0.0)) return 0.0;
  const LocalRect l = local_rect(DVec3(o), r, r.z);
  if (l.z0 == 0.0 || !std::isfinite(l.z0)) return 0.0;
  return solid_angle_local(l, r.width, r.height);
}

SphericalRectangle::SphericalRectangle(const Vec3& o, const Vec3& corner, const Vec3& ex, const Vec3& ey)
    : SphericalRectangle(o, rectangle_frame(corner, ex, ey)) {}

SphericalRectangle::SphericalRectangle(const Vec3& o, const RectangleFrame& r) {
  o_ = DVec3(o);
  if (!(r.width > 0.0)) return;
  // Section 3: the local frame, z towards the rectangle's far side (z0 < 0).
  x_ = r.x;
  y_ = r.y;
  z_ = r.z;
  LocalRect l = local_rect(o_, r, z_);
  if (l.z0 > 0.0) {
    z_ = -z_;
    l.z0 = -l.z0;
  }
  if (!(l.z0 < 0.0)) return;  // o lies in the rectangle's plane: the rectangle subtends no solid angle
  x0_ = l.x0;
  y0_ = l.y0;
  z0_ = l.z0;
  x1_ = l.x1;
  y1_ = l.y1;
  double r00 = 0, r01 = 0;
  solid_angle_ = solid_angle_local(l, r.width, r.height, &r00, &r01);

  // The normals of the planes through o and the edges y = y0, x = x1, y = y1, x = x0 are
  // n0 ~ (0, z0, -y0), n1 ~ (-z0, 0, x1), n2 ~ (0, -z0, y1), n3 ~ (z0, 0, -x0) (the paper's
  // section 3), so the internal angle between consecutive ones, gamma_i = acos(-n_i . n_i+1), has
  // cos gamma_i = -n_i.z n_i+1.z and sin gamma_i = |z0| |v| / (|n_i| |n_i+1|), v the vertex the two
  // edges share: 1 - (n_i.z n_i+1.z)^2 simplifies to that without a subtraction.
  const double zz = z0_ * z0_;
  const double a = std::sqrt(y1_ * y1_ + zz), b = std::sqrt(x0_ * x0_ + zz), c = std::sqrt(y0_ * y0_ + zz);
  b0_ = -y0_ / c;             // n0.z
  one_minus_b0sq_ = zz / (c * c);
  b1_ = y1_ / a;              // n2.z
  const double n3z = -x0_ / b;
  const double cos_g2 = -b1_ * n3z, sin_g2 = -z0_ * r01 / (a * b);
  const double cos_g3 = -n3z * b0_, sin_g3 = -z0_ * r00 / (b * c);
  // k = 2 pi - gamma_2 - gamma_3, the angle the inversion of section 4.1 starts from.
  cos_k_ = cos_g2 * cos_g3 - sin_g2 * sin_g3;
  sin_k_ = -(sin_g2 * cos_g3 + cos_g2 * sin_g3);
}

Vec3 SphericalRectangle::sample(Vec2 u) const {
  // Section 4.1: the x coordinate whose column [x0, xu] has solid angle u.x S, from
  // au = phi + k, phi = u.x S: (cos au, sin au) is (cos k, sin k) rotated by phi, with
  // 1 - cos phi = 2 sin^2(phi / 2). A float sincos is enough: its relative error (1e-7) moves
  // the sample by 1e-7 of phi, as a change of u.x by 1e-7 would. (A double polynomial in its
  // place measured no faster: libm's sincosf is a short FMA kernel, unlike its atan2f.)
  const double phi = double(u.x) * solid_angle_;
  const float half = static_cast<float>(0.5 * phi);
  const double sh = std::sin(half), ch = std::cos(half);
  const double sin_phi = 2.0 * sh * ch, vers_phi = 2.0 * sh * sh;
  const double cos_au = cos_k_ - (cos_k_ * vers_phi + sin_k_ * sin_phi);
  const double sin_au = sin_k_ + (cos_k_ * sin_phi - sin_k_ * vers_phi);
  // The paper's fu = (cos(au) b0 - b1) / sin(au), cu = sign(fu) / sqrt(fu^2 + b0^2) and
  // xu = -cu z0 / sqrt(1 - cu^2) simplify to xu = -sign(fu) z0 / sqrt(fu^2 - (1 - b0^2)), with
  // 1 - b0^2 = z0^2 / (y0^2 + z0^2) exact; multiplied through by sin(au): one sqrt, one division.
  const double num = cos_au * b0_ - b1_;
  const double den2 = num * num - one_minus_b0sq_ * sin_au * sin_au;
  double xu = -z0_ * std::copysign(1.0, num) * sin_au / std::sqrt(std::max(0.0, den2));
  if (!std::isfinite(xu)) xu = std::copysign(1.0, num * sin_au) > 0.0 ? x1_ : x0_;
  xu = std::clamp(xu, x0_, x1_);
  // Section 4.2: a height uniform in the projection of that column (h = sin of the elevation).
  const double dist2 = xu * xu + z0_ * z0_;
  const double h0 = y0_ / std::sqrt(dist2 + y0_ * y0_);
  const double h1 = y1_ / std::sqrt(dist2 + y1_ * y1_);
  const double hv = h0 + double(u.y) * (h1 - h0);
  const double hv2 = hv * hv;
  double yv = hv2 < 1.0 ? hv * std::sqrt(dist2 / (1.0 - hv2)) : y1_;
  yv = std::clamp(yv, y0_, y1_);
  return Vec3(o_ + xu * x_ + yv * y_ + z0_ * z_);
}

}  // namespace ris
