// fresnel: reflection and refraction at a smooth interface between two dielectrics (Hecht, Optics,
// 4.6.2; pbrt-v4 9.3). Directions live in a local frame whose +z is the normal on the side of the
// incident direction; eta = eta_t / eta_i is the ratio of the index on the far side (where a
// refracted ray goes) to the index on the near side (where the incident direction points).
#pragma once

#include "common/math.hpp"

namespace ris {

// The exact unpolarised Fresnel reflectance F = (r_s^2 + r_p^2) / 2 for light arriving at cosine
// cos_i in [0, 1] (clamped) with relative index eta > 0. F = 1 under total internal reflection
// (sin^2 theta_t = sin^2 theta_i / eta^2 >= 1); F = ((eta - 1)/(eta + 1))^2 at normal incidence.
float fresnel_dielectric(float cos_i, float eta);

// The refracted direction of wo (local frame, wo.z > 0, unit) by Snell's law
// eta_i sin(theta_i) = eta_t sin(theta_t): wt = -wo / eta + (cos_i / eta - cos_t) z, a unit vector
// with wt.z < 0. Returns false under total internal reflection (wt untouched).
bool refract(const Vec3& wo, float eta, Vec3* wt);

// The mirror direction of wo about +z.
inline Vec3 reflect_local(const Vec3& wo) { return Vec3(-wo.x, -wo.y, wo.z); }

}  // namespace ris
