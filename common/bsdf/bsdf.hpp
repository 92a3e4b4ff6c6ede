// bsdf: how a surface point scatters light, the sum of the lobes of its Material (DESIGN.md
// "Meaning"; docs/povray-semantics.md § 7):
//   Lambert      f = albedo / pi
//   modified Phong  f = Ks (n + 2)/(2 pi) cos^n(alpha)      (common/bsdf/phong.hpp)
//   mirror       a delta lobe of reflectance R, or R F(theta) with `fresnel` (ior of the interior)
//   dielectric   a smooth interface of index ior: Fresnel reflection F, refraction (1 - F) T
// For a dielectric the `reflection` finish is not added again: its Fresnel reflection is the
// physical form of POV-Ray's glass recipe `reflection { 0, 1 fresnel } conserve_energy`.
//
// Conventions. wo points away from the surface towards the previous path vertex, wi away from the
// surface; both unit, in world space. eval() is f(wo, wi) without the cosine; the cosine the
// integrator multiplies by is abs_cos(wi), against the shading normal.
// - Sides: an opaque surface is two-sided and shades the side wo is on, as POV-Ray does (the
//   normals are flipped to wo's side). The geometric normal decides the sides: reflection lobes
//   give 0 when wo and wi lie on opposite sides of it (no light leaks through shading normals),
//   and so does wo exactly in the tangent plane. A dielectric is entered when wo is on the side
//   the geometric normal points to (the front), and left otherwise.
// - Sampling: sample() picks a lobe with probability proportional to its weight (an estimate of
//   its albedo at wo), then a direction from that lobe. A non-delta direction has the mixture pdf
//   sum_k P(k) p_k(wi) over the non-delta lobes, and its weight is eval |cos| / pdf_sa (the
//   one-sample balance heuristic over lobes, Veach 1997, 9.2.4); with a single non-delta lobe the
//   weight is that lobe's closed form (Lambert: exactly albedo / P). A delta lobe (mirror,
//   dielectric) is flagged: its pdf_sa is the discrete probability of choosing it (lobe times
//   reflect/refract), not a density, so MIS must give it weight 1.
// - Transport (Veach 1997, 5.2): refraction compresses solid angle by (eta_i/eta_t)^2, so
//   radiance carried by a camera path (Transport::Radiance) is scaled by 1/eta^2 with
//   eta = eta_t/eta_i as seen from wo (entering glass of ior 1.5: 1/2.25). Importance carried by a
//   light path (Transport::Importance, ch12) uses the adjoint BSDF f*(wo, wi) = f(wi, wo), which
//   has no such factor. Lambert and Phong are symmetric, so their adjoint is themselves. (The
//   adjoint correction for shading normals, Veach 5.3, is not applied here.)
#pragma once

#include <array>

#include "common/math.hpp"
#include "common/scene/scene.hpp"

namespace ris {

enum class Transport { Radiance, Importance };

struct BsdfSample {
  Vec3 wi{0.0f};
  Rgb weight{0.0f};   // f |cos| / pdf_sa; delta lobes: the lobe's reflectance / its choice probability
  float pdf_sa = 0;   // per steradian; delta lobes: the discrete probability of this choice
  bool delta = false;
};

// A material split into its smooth lobes (Lambert, modified Phong: what light sampling and MIS
// estimate) and its delta lobes (perfect mirror, smooth dielectric: what a path can only follow).
// A Bsdf is the sum of its lobes, so the two parts add up to the whole (ch04, ch07).
inline Material smooth_lobes(Material m) {
  m.mirror = Rgb(0.0f);
  m.mirror_fresnel = false;
  m.dielectric = false;
  m.transmission = Rgb(0.0f);
  return m;
}
inline Material delta_lobes(Material m) {
  m.albedo = Rgb(0.0f);
  m.phong_ks = 0.0f;
  return m;
}

class Bsdf {
 public:
  // A surface that scatters nothing (no lobes), so that path vertices can be kept in arrays.
  Bsdf() = default;
  // Throws std::invalid_argument for a Phong exponent < 0 or an ior <= 0 (or NaN).
  Bsdf(const Material& m, const Vec3& shading_normal, const Vec3& geometric_normal);

  // f(wo, wi) of the non-delta lobes, without the cosine.
  Rgb eval(const Vec3& wo, const Vec3& wi) const;
  // The pdf per steradian with which sample() returns the non-delta direction wi.
  float pdf_sa(const Vec3& wo, const Vec3& wi) const;
  // eval(wo, wi) and, into *pdf_sa, pdf_sa(wo, wi): next-event estimation needs both, and they
  // share the frame change and the lobe probabilities.
  Rgb eval(const Vec3& wo, const Vec3& wi, float* pdf_sa) const;
  // u drives the direction (and the reflect/refract choice), u_lobe the choice of lobe; both in
  // [0, 1). Returns false when nothing is sampled (no lobe at wo, a direction below the horizon
  // or on the wrong side of the geometric normal); *s is then unspecified.
  bool sample(const Vec3& wo, Vec2 u, float u_lobe, Transport mode, BsdfSample* s) const;

  bool has_non_delta() const { return has_non_delta_; }
  bool is_delta_only() const { return !has_non_delta_ && has_delta_; }
  // A cheap reflectance estimate at wo, per channel (albedo + Ks + mirror + Fresnel-split glass),
  // for Russian roulette by albedo; Phong's loss at grazing angles is not subtracted.
  Rgb albedo_hint(const Vec3& wo) const;

  const Vec3& shading_normal() const { return frame_.n; }
  float abs_cos(const Vec3& wi) const { return std::abs(glm::dot(frame_.n, wi)); }

 private:
  enum Lobe { kDiffuse, kPhong, kMirror, kGlass, kLobes };
  using LobePmf = std::array<float, kLobes>;

  // wo in the local frame mirrored to wo's side (z > 0 there); side = +1 front, -1 back, 0 in the
  // plane of the geometric normal.
  struct Local {
    Vec3 wo{0.0f};
    float side = 0;
  };
  Local to_local(const Vec3& wo) const;
  Vec3 local_dir(const Vec3& w, float side) const;
  Vec3 world_dir(const Vec3& w, float side) const;
  // Index ratio eta_t / eta_i of the glass as seen from `side`.
  float glass_eta(float side) const { return side > 0 ? m_.ior : 1.0f / m_.ior; }
  float mirror_scale(float cos_o) const;
  LobePmf lobe_pmf(const Local& l) const;
  Rgb eval_local(const Vec3& wo, const Vec3& wi, const LobePmf& pmf, float* pdf) const;
  bool sample_glass(const Local& l, float u, float p_lobe, Transport mode, BsdfSample* s) const;

  Material m_;
  Frame frame_;  // around the shading normal, on the geometric normal's side
  Vec3 ng_{0.0f, 0.0f, 1.0f};
  float diffuse_weight_ = 0;  // the lobe weights that do not depend on wo: mean albedo, Ks
  int single_lobe_ = -1;      // the only lobe the material has, or -1 (then lobe_pmf normalises)
  int non_delta_lobes_ = 0;
  bool has_non_delta_ = false, has_delta_ = false;
};

}  // namespace ris
