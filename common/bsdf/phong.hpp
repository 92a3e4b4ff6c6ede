// phong: the energy-conserving modified Phong lobe (Lafortune and Willems 1994, "Using the modified
// Phong reflectance model for physically based rendering", KU Leuven CW197), with Ks = 1:
//   f(wo, wi) = (n + 2) / (2 pi) cos^n(alpha),  alpha = angle between wi and the mirror of wo,
// sampled by its own lobe p(wi) = (n + 1) / (2 pi) cos^n(alpha) about the mirror direction
// (common/sampling.hpp). Lobe samples below the horizon are discarded, so the pdf integrates to
// the fraction of the lobe above the surface (docs/analytic-oracles.md § A.9, the 'frac' column).
// Everything is in the local shading frame (+z the normal on wo's side, wo.z > 0).
//
// Precision (docs/analytic-oracles.md § D.8): cos^n(alpha) is exp(n log1p(-(1 - cos alpha))) with
// 1 - cos alpha = |wi - r|^2 / 2, which keeps its relative accuracy for nearly parallel vectors
// (and even for slightly non-unit ones), so exponents of 1e4 to 1e6 stay finite and consistent.
#pragma once

#include <cmath>

#include "common/bsdf/fresnel.hpp"
#include "common/math.hpp"

namespace ris {

// 1 - cos(alpha) between wi and the mirror direction of wo.
inline float phong_one_minus_cos(const Vec3& wo, const Vec3& wi) {
  const Vec3 d = wi - reflect_local(wo);
  return 0.5f * glm::dot(d, d);
}
// cos^n(alpha) for wi.z > 0 and cos(alpha) > 0, else 0: the one transcendental factor that f and
// the pdf share (a vertex that needs both, as next-event estimation and the lobe mixture do,
// computes it once; the values are the same bits as phong_f's and phong_pdf_sa's). Inline: the
// BSDF evaluates it at every vertex of a glossy surface.
inline float phong_cos_n(const Vec3& wo, const Vec3& wi, float n) {
  if (wi.z <= 0) return 0.0f;
  const float t = phong_one_minus_cos(wo, wi);
  if (t >= 1) return 0.0f;
  return std::exp(n * std::log1p(-t));
}
inline float phong_f_from_cos_n(float cos_n, float n) { return (n + 2) * kInv2Pi * cos_n; }
inline float phong_pdf_sa_from_cos_n(float cos_n, float n) { return (n + 1) * kInv2Pi * cos_n; }
// f / Ks: (n + 2)/(2 pi) cos^n(alpha) for wi.z > 0 and cos(alpha) > 0, else 0.
float phong_f(const Vec3& wo, const Vec3& wi, float n);
// The pdf per steradian of sample_phong: (n + 1)/(2 pi) cos^n(alpha) for wi.z > 0, else 0.
float phong_pdf_sa(const Vec3& wo, const Vec3& wi, float n);

struct PhongSample {
  Vec3 wi{0.0f};
  float weight = 0;  // f cos(theta_i) / pdf with Ks = 1: (n + 2)/(n + 1) cos(theta_i)
  float pdf_sa = 0;
};
// Draws wi from the lobe about the mirror of wo; false when it lands on or below the horizon.
bool sample_phong(const Vec3& wo, float n, Vec2 u, PhongSample* s);

}  // namespace ris
