// filter: the pixel filters of filter.hpp as inverse-CDF warps, per axis, in double where the
// Gaussian needs it (erf and its inverse), returned as float offsets in pixels.
#include "common/image/filter.hpp"

#include <algorithm>
#include <cmath>

namespace ris {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrtPi = 1.77245385090551602730;

// erf(r / (s sqrt 2)): the mass of the untruncated Gaussian inside the support.
double gaussian_mass() { return std::erf(kGaussianRadius / (kGaussianSigma * kSqrt2)); }

// The inverse error function on (-1, 1): Winitzki's closed-form approximation (2008, relative error
// about 2e-3) refined by Newton's method on erf(y) - z, whose derivative is 2/sqrt(pi) exp(-y^2).
// The ch02 Gaussian only needs |z| <= erf(3/sqrt 2) = 0.9973, where three steps reach double
// precision.
double erf_inv(double z) {
  constexpr double a = 0.147;
  const double l = std::log((1.0 - z) * (1.0 + z));
  const double t = 2.0 / (kPi * a) + 0.5 * l;
  double y = std::copysign(std::sqrt(std::sqrt(t * t - l / a) - t), z);
  for (int i = 0; i < 3; ++i) y -= (std::erf(y) - z) / (2.0 / kSqrtPi * std::exp(-y * y));
  return y;
}

float clamp_u(double u) { return std::clamp(static_cast<float>(u), 0.0f, kOneMinusEpsilon); }

// The tent's inverse CDF: F(x) = (1 + x)^2 / 2 on [-1, 0] and 1 - (1 - x)^2 / 2 on [0, 1].
float sample_tent(float u) {
  // BEGIN EXERCISE ch02/tent_filter_sample
  // Invert F(x) for u below and above 1/2 (each half holds probability 1/2).
  if (u < 0.5f) return std::sqrt(2.0f * u) - 1.0f;
  return 1.0f - std::sqrt(2.0f * (1.0f - u));
  // END EXERCISE
}

}  // namespace

float filter_radius(FilterKind kind) {
  switch (kind) {
    case FilterKind::Box:
      return kBoxRadius;
    case FilterKind::Tent:
      return kTentRadius;
    case FilterKind::Gaussian:
      return kGaussianRadius;
  }
  return kBoxRadius;
}

double filter_value_1d(FilterKind kind, double x) {
  if (!(std::abs(x) <= filter_radius(kind))) return 0.0;
  switch (kind) {
    case FilterKind::Box:
      return 1.0;
    case FilterKind::Tent:
      return 1.0 - std::abs(x);
    case FilterKind::Gaussian: {
      const double s = kGaussianSigma;
      return std::exp(-x * x / (2 * s * s)) / (s * kSqrt2 * kSqrtPi * gaussian_mass());
    }
  }
  return 0.0;
}

float sample_filter_1d(FilterKind kind, float u) {
  const float r = filter_radius(kind);
  switch (kind) {
    case FilterKind::Box:
      return u - 0.5f;
    case FilterKind::Tent:
      return sample_tent(u);
    case FilterKind::Gaussian: {
      // x = s sqrt 2 erfinv((2u - 1) m): the CDF (1 + erf(x / (s sqrt 2)) / m) / 2 inverted.
      const double x = kGaussianSigma * kSqrt2 * erf_inv((2.0 * u - 1.0) * gaussian_mass());
      return std::clamp(static_cast<float>(x), -r, r);
    }
  }
  return 0.0f;
}

float invert_filter_1d(FilterKind kind, float x) {
  const double d = std::clamp(static_cast<double>(x), -static_cast<double>(filter_radius(kind)),
                              static_cast<double>(filter_radius(kind)));
  switch (kind) {
    case FilterKind::Box:
      return clamp_u(d + 0.5);
    case FilterKind::Tent:
      return clamp_u(d < 0 ? 0.5 * (1 + d) * (1 + d) : 1 - 0.5 * (1 - d) * (1 - d));
    case FilterKind::Gaussian:
      return clamp_u(0.5 * (1 + std::erf(d / (kGaussianSigma * kSqrt2)) / gaussian_mass()));
  }
  return 0.0f;
}

double filter_value(FilterKind kind, Vec2 offset) {
  return filter_value_1d(kind, offset.x) * filter_value_1d(kind, offset.y);
}

Vec2 sample_filter(FilterKind kind, Vec2 u) {
  return Vec2(sample_filter_1d(kind, u.x), sample_filter_1d(kind, u.y));
}

Vec2 invert_filter(FilterKind kind, Vec2 offset) {
  return Vec2(invert_filter_1d(kind, offset.x), invert_filter_1d(kind, offset.y));
}

std::optional<FilterKind> parse_filter_kind(std::string_view name) {
  if (name == "box") return FilterKind::Box;
  if (name == "tent") return FilterKind::Tent;
  if (name == "gaussian") return FilterKind::Gaussian;
  return std::nullopt;
}

const char* filter_kind_name(FilterKind kind) {
  switch (kind) {
    case FilterKind::Box:
      return "box";
    case FilterKind::Tent:
      return "tent";
    case FilterKind::Gaussian:
      return "gaussian";
  }
  return "box";
}

}  // namespace ris
