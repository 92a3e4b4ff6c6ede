// fresnel: the Fresnel equations for a dielectric interface (Hecht, Optics, eqs. 4.34, 4.40).
#include "common/bsdf/fresnel.hpp"

#include <stdexcept>  // the student copy replaces the exercise by a throw

namespace ris {

float fresnel_dielectric(float cos_i, float eta) {
  // BEGIN EXERCISE ch04/fresnel
  // Amplitude coefficients for s (perpendicular) and p (parallel) polarisation; unpolarised light
  // reflects the mean of their squares. sin^2 comes from (1 - c)(1 + c): no cancellation at c ~ 1.
  const float c_i = std::clamp(cos_i, 0.0f, 1.0f);
  const float sin2_t = (1 - c_i) * (1 + c_i) / (eta * eta);
  if (sin2_t >= 1) return 1.0f;  // total internal reflection
  const float c_t = std::sqrt(1 - sin2_t);
  const float r_s = (c_i - eta * c_t) / (c_i + eta * c_t);
  const float r_p = (eta * c_i - c_t) / (eta * c_i + c_t);
  return 0.5f * (r_s * r_s + r_p * r_p);
  // END EXERCISE
}

bool refract(const Vec3& wo, float eta, Vec3* wt) {
  const float c_i = wo.z;
  const float sin2_t = (1 - c_i) * (1 + c_i) / (eta * eta);
  if (sin2_t >= 1) return false;
  const float c_t = std::sqrt(1 - sin2_t);
  *wt = Vec3(-wo.x / eta, -wo.y / eta, -c_t);
  return true;
}

}  // namespace ris
