// sampling: the warps of sampling.hpp. Forward maps follow pbrt-v4 A.5 and Shirley and Chiu 1997;
// the precision rules are those of docs/analytic-oracles.md § D.6 and D.8.
#include "common/sampling.hpp"

#include <algorithm>
#include <cmath>

namespace ris {

namespace {

constexpr float kPiOver4 = kPi / 4;
constexpr float kPiOver2 = kPi / 2;

// The concentric map in polar form: a signed radius and an angle (Shirley and Chiu 1997, eq. 4).
struct SignedPolar {
  float r, phi;
};
SignedPolar concentric_polar(Vec2 u) {
  const float a = 2 * u.x - 1, b = 2 * u.y - 1;
  if (a == 0 && b == 0) return {0, 0};
  if (std::abs(a) > std::abs(b)) return {a, kPiOver4 * (b / a)};
  return {b, kPiOver2 - kPiOver4 * (a / b)};
}

// A point at (signed) radius r and angle phi, with the height z = sqrt(1 - r^2) computed as
// sqrt((1 - |r|)(1 + |r|)) so it does not cancel near the rim.
Vec3 lift(float r, float phi, float z) { return Vec3(r * std::cos(phi), r * std::sin(phi), z); }

// The azimuth of w as a fraction of a turn in [0, 1).
float azimuth_fraction(Vec3 w) {
  float phi = std::atan2(w.y, w.x);
  if (phi < 0) phi += 2 * kPi;
  return std::min(phi * kInv2Pi, kOneMinusEpsilon);
}

// Inverse maps return u in [0, 1)^2 like the sampler: rounding at the rim or the pole may not
// push a coordinate to 1 or below 0.
Vec2 clamp_unit(Vec2 u) {
  return Vec2(std::clamp(u.x, 0.0f, kOneMinusEpsilon), std::clamp(u.y, 0.0f, kOneMinusEpsilon));
}

// sin(theta) from 1 - cos(theta): sqrt((1 - c)(1 + c)) = sqrt(t (2 - t)), no cancellation.
float sin_from_one_minus_cos(float t) { return safe_sqrt(t * (2 - t)); }

}  // namespace

// --- disk ----------------------------------------------------------------------------------------

Vec2 sample_concentric_disk(Vec2 u) {
  const SignedPolar p = concentric_polar(u);
  return Vec2(p.r * std::cos(p.phi), p.r * std::sin(p.phi));
}

float pdf_area_concentric_disk() { return kInvPi; }

Vec2 invert_concentric_disk(Vec2 p) {
  // In the wedge |x| >= |y| the point is a (cos phi, sin phi) with phi = (pi/4) b/a in
  // [-pi/4, pi/4], so a carries the sign of x and tan(phi) = y/x; the other wedge is symmetric.
  const float r = std::hypot(p.x, p.y);
  if (r == 0) return Vec2(0.5f);
  float a, b;
  if (std::abs(p.x) >= std::abs(p.y)) {
    a = std::copysign(r, p.x);
    b = a * std::atan(p.y / p.x) / kPiOver4;
  } else {
    b = std::copysign(r, p.y);
    a = b * std::atan(p.x / p.y) / kPiOver4;
  }
  return clamp_unit(Vec2((a + 1) / 2, (b + 1) / 2));
}

// --- hemisphere and sphere -----------------------------------------------------------------------

Vec3 sample_uniform_hemisphere(Vec2 u) {
  const float z = u.x;
  return lift(sin_from_one_minus_cos(1 - z), 2 * kPi * u.y, z);
}

float pdf_sa_uniform_hemisphere() { return kInv2Pi; }

Vec2 invert_uniform_hemisphere(Vec3 w) { return clamp_unit(Vec2(w.z, azimuth_fraction(w))); }

Vec3 sample_uniform_sphere(Vec2 u) {
  // z = 1 - 2 u0 and sin = 2 sqrt(u0 (1 - u0)) exactly.
  return lift(2 * std::sqrt(u.x * (1 - u.x)), 2 * kPi * u.y, 1 - 2 * u.x);
}

float pdf_sa_uniform_sphere() { return kInv4Pi; }

Vec2 invert_uniform_sphere(Vec3 w) { return clamp_unit(Vec2((1 - w.z) / 2, azimuth_fraction(w))); }

// --- cosine hemisphere ---------------------------------------------------------------------------

Vec3 sample_cosine_hemisphere(Vec2 u) {
  // Malley's method: lift a uniform disk point to the hemisphere.
  const SignedPolar p = concentric_polar(u);
  const float r = std::abs(p.r);
  return lift(p.r, p.phi, std::sqrt(std::max(0.0f, (1 - r) * (1 + r))));
}

Vec2 invert_cosine_hemisphere(Vec3 w) { return invert_concentric_disk(Vec2(w.x, w.y)); }

// --- cone ----------------------------------------------------------------------------------------

Vec3 sample_uniform_cone(Vec2 u, float one_minus_cos_max) {
  // 1 - cos(theta) is uniform in [0, 1 - cos(theta_max)] (pbrt-v4 SampleUniformCone), kept as
  // 1 - cos so that tiny cones keep their digits.
  const float t = u.x * one_minus_cos_max;
  return lift(sin_from_one_minus_cos(t), 2 * kPi * u.y, 1 - t);
}

float pdf_sa_uniform_cone(float one_minus_cos_max) { return kInv2Pi / one_minus_cos_max; }

Vec2 invert_uniform_cone(Vec3 w, float one_minus_cos_max) {
  return clamp_unit(Vec2(one_minus_cos_theta(w) / one_minus_cos_max, azimuth_fraction(w)));
}

float one_minus_cos_from_sin2(float sin2_theta) {
  return sin2_theta / (1 + safe_sqrt(1 - sin2_theta));
}

float one_minus_cos_theta(Vec3 w) {
  if (w.z <= 0) return 1 - w.z;
  return (w.x * w.x + w.y * w.y) / (1 + w.z);
}

// --- triangle ------------------------------------------------------------------------------------

Vec2 sample_uniform_triangle(Vec2 u) {
  const float s = std::sqrt(u.x);
  return Vec2(1 - s, u.y * s);
}

float pdf_area_uniform_triangle(float area) { return 1 / area; }

Vec2 invert_uniform_triangle(Vec2 b) {
  const float s = 1 - b.x;
  return clamp_unit(Vec2(s * s, s > 0 ? b.y / s : 0.0f));
}

// --- modified Phong lobe -------------------------------------------------------------------------

Vec3 sample_phong_lobe(Vec2 u, float n) {
  // cos(alpha) = (1 - u0)^(1/(n+1)) (inverting the cdf 1 - cos^(n+1)), evaluated as exp(e) and
  // 1 - cos as -expm1(e) with e = log1p(-u0)/(n + 1): exact digits for n up to 1e6 (D.8).
  // 1 - u0 >= 2^-24, so cos > 0 for every n >= 0 and the pdf never vanishes at a sample.
  const float e = std::log1p(-u.x) / (n + 1);
  const float t = -std::expm1(e);
  return lift(sin_from_one_minus_cos(t), 2 * kPi * u.y, std::exp(e));
}

float pdf_sa_phong_lobe(float cos_alpha, float n) {
  if (cos_alpha <= 0) return 0.0f;
  return (n + 1) * kInv2Pi * std::pow(cos_alpha, n);
}

float pdf_sa_phong_lobe_from_one_minus_cos(float one_minus_cos_alpha, float n) {
  if (one_minus_cos_alpha >= 1) return 0.0f;
  return (n + 1) * kInv2Pi * std::exp(n * std::log1p(-one_minus_cos_alpha));
}

Vec2 invert_phong_lobe(Vec3 w, float n) {
  const float t = one_minus_cos_theta(w);
  const float u0 = t >= 1 ? 1.0f : -std::expm1((n + 1) * std::log1p(-t));
  return clamp_unit(Vec2(u0, azimuth_fraction(w)));
}

}  // namespace ris
