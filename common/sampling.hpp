// sampling: warps from uniform [0,1)^2 to the distributions a renderer draws from, each as a
// sample / pdf / invert triple (pbrt-v4, ch. A.5; Shirley and Chiu 1997; Malley's method).
// Directions are in the local frame where the normal or lobe axis is +z; a pdf's name says its
// measure: pdf_sa (per steradian), pdf_area (per unit area). invert_*(sample_*(u)) == u, and every
// invert_* returns a u in [0, 1)^2 (clamped) for any point of the warp's support.
//
// Robustness (docs/analytic-oracles.md § D.6, D.8): every warp accepts any u in [0,1)^2 (including
// 0 and corners) and returns a finite unit direction. The cosine hemisphere and the Phong lobe can
// return a direction with z = 0 at the boundary; its pdf is then 0 and the caller must reject the
// sample (`if (pdf == 0) skip`). Sines come from (1 - c)(1 + c), cones are parameterised by 1 - cos
// and Phong lobes sample cos = exp(log(1 - u)/(n + 1)) with 1 - cos = -expm1(...), so exponents up
// to 1e6 and cones down to r/d = 1e-5 stay accurate.
#pragma once

#include "common/math.hpp"

namespace ris {

// Concentric map of the square onto the unit disk (Shirley and Chiu 1997): pdf 1/pi per unit area.
Vec2 sample_concentric_disk(Vec2 u);
float pdf_area_concentric_disk();
Vec2 invert_concentric_disk(Vec2 p);

// Uniform on the hemisphere z >= 0: 1/(2 pi).
Vec3 sample_uniform_hemisphere(Vec2 u);
float pdf_sa_uniform_hemisphere();
Vec2 invert_uniform_hemisphere(Vec3 w);

// Uniform on the sphere: 1/(4 pi).
Vec3 sample_uniform_sphere(Vec2 u);
float pdf_sa_uniform_sphere();
Vec2 invert_uniform_sphere(Vec3 w);

// Cosine-weighted hemisphere (Malley's method on the concentric disk): cos(theta)/pi, 0 below z = 0.
Vec3 sample_cosine_hemisphere(Vec2 u);
// Inline, as area_to_solid_angle below: each path vertex calls them from the BSDF and the lights.
inline float pdf_sa_cosine_hemisphere(float cos_theta) { return cos_theta > 0 ? cos_theta * kInvPi : 0.0f; }
Vec2 invert_cosine_hemisphere(Vec3 w);

// Uniform in the cone around +z of half-angle theta_max, given one_minus_cos_max = 1 - cos(theta_max)
// in (0, 2] (no cancellation for tiny cones): pdf 1/(2 pi (1 - cos theta_max)) inside, 0 outside.
Vec3 sample_uniform_cone(Vec2 u, float one_minus_cos_max);
float pdf_sa_uniform_cone(float one_minus_cos_max);
Vec2 invert_uniform_cone(Vec3 w, float one_minus_cos_max);
// 1 - cos(theta) from sin^2(theta) for theta <= pi/2, exactly: s / (1 + sqrt(1 - s)) (no cancellation;
// replaces pbrt's Taylor branch). For a sphere of radius r seen from distance d: s = (r/d)^2.
float one_minus_cos_from_sin2(float sin2_theta);
// 1 - w.z for a unit vector, from its x and y: (x^2 + y^2)/(1 + z) when z > 0 (accurate near +z).
float one_minus_cos_theta(Vec3 w);

// Uniform on a triangle, as barycentrics (b0, b1), b2 = 1 - b0 - b1 (b0 = 1 - sqrt(u0),
// b1 = u1 sqrt(u0)); the pdf is 1/area per unit area of the triangle.
Vec2 sample_uniform_triangle(Vec2 u);
float pdf_area_uniform_triangle(float area);
Vec2 invert_uniform_triangle(Vec2 b);

// Modified Phong lobe cos^n(alpha) about +z (Lafortune and Willems 1994): pdf_sa =
// (n + 1)/(2 pi) cos^n(alpha) on the upper hemisphere of the lobe axis, 0 below. n >= 0.
Vec3 sample_phong_lobe(Vec2 u, float n);
float pdf_sa_phong_lobe(float cos_alpha, float n);
// The same pdf from 1 - cos(alpha) (see one_minus_cos_theta): accurate for n up to 1e6, where cos
// itself has too few float digits near 1.
float pdf_sa_phong_lobe_from_one_minus_cos(float one_minus_cos_alpha, float n);
Vec2 invert_phong_lobe(Vec3 w, float n);

// The one conversion of a pdf per unit area at a point on a light (or surface) to a pdf per
// steradian at the receiver: pdf_area * dist^2 / |cos theta_light| (pbrt-v4 eq. 4.9).
// A grazing light point (cos = 0) gives +inf (the sample carries no energy); pdf_area = 0 gives 0.
inline float area_to_solid_angle(float pdf_area, float dist2, float abs_cos_at_light) {
  if (pdf_area == 0) return 0.0f;
  if (abs_cos_at_light == 0) return kInfinity;
  return pdf_area * dist2 / abs_cos_at_light;
}

}  // namespace ris
