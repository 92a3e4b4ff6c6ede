// math: the vector types every module uses, constants, and the orthonormal frame of a normal.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ris {

// Geometry and radiance are float (as in pbrt); accumulation is double (film, estimators).
using Vec2 = glm::vec2;
using Vec3 = glm::vec3;
using Vec4 = glm::vec4;
using Mat3 = glm::mat3;
using Mat4 = glm::mat4;
using DVec3 = glm::dvec3;
using Rgb = glm::vec3;  // linear radiance per RGB channel, W m^-2 sr^-1

inline constexpr float kPi = 3.14159265358979323846f;
inline constexpr float kInvPi = 0.31830988618379067154f;
inline constexpr float kInv2Pi = 0.15915494309189533577f;
inline constexpr float kInv4Pi = 0.07957747154594766788f;
inline constexpr double kPiD = 3.14159265358979323846;
inline constexpr float kInfinity = std::numeric_limits<float>::infinity();
// The largest float below 1: a sample u in [0, 1) never reaches 1.
inline constexpr float kOneMinusEpsilon = 0x1.fffffep-1f;

inline float sqr(float x) { return x * x; }
inline double sqr(double x) { return x * x; }
inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float safe_acos(float x) { return std::acos(std::clamp(x, -1.0f, 1.0f)); }
inline float safe_asin(float x) { return std::asin(std::clamp(x, -1.0f, 1.0f)); }
inline float luminance(const Rgb& c) { return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b; }
inline float max_component(const Rgb& c) { return std::max(c.r, std::max(c.g, c.b)); }
inline bool is_finite(const Rgb& c) {
  return std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b);
}

// a*b - c*d without catastrophic cancellation (Kahan's FMA trick; pbrt-v4 DifferenceOfProducts).
inline float difference_of_products(float a, float b, float c, float d) {
  float cd = c * d;
  float err = std::fma(-c, d, cd);
  float dop = std::fma(a, b, -cd);
  return dop + err;
}

// The angle between unit vectors, accurate near 0 and pi where acos(dot) is not (pbrt-v4 AngleBetween).
inline float angle_between(const Vec3& a, const Vec3& b) {
  if (glm::dot(a, b) < 0) return kPi - 2 * safe_asin(glm::length(a + b) / 2);
  return 2 * safe_asin(glm::length(b - a) / 2);
}

// An orthonormal, right-handed frame (s, t, n) around a unit normal n.
// Duff, Burgess, Christensen, Hery, Kensler, Liani, Villemin, "Building an Orthonormal Basis,
// Revisited", JCGT 6(1), 2017: branchless, stable at n = -z (copysign also handles n.z = -0.0).
struct Frame {
  Vec3 s, t, n;

  Frame() : s(1, 0, 0), t(0, 1, 0), n(0, 0, 1) {}
  explicit Frame(const Vec3& normal) : n(normal) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    s = Vec3(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    t = Vec3(b, sign + n.y * n.y * a, -n.y);
  }
  // World direction to local coordinates, where the normal is +z.
  Vec3 to_local(const Vec3& v) const { return Vec3(glm::dot(v, s), glm::dot(v, t), glm::dot(v, n)); }
  Vec3 to_world(const Vec3& v) const { return v.x * s + v.y * t + v.z * n; }
};

}  // namespace ris
