// bsdf: the lobe mixture of bsdf.hpp. Local frames: +z is the shading normal mirrored to wo's side.
#include "common/bsdf/bsdf.hpp"

#include <stdexcept>

#include "common/bsdf/fresnel.hpp"
#include "common/bsdf/phong.hpp"
#include "common/sampling.hpp"

namespace ris {

namespace {

float mean(const Rgb& c) { return (c.r + c.g + c.b) / 3; }

}  // namespace

Bsdf::Bsdf(const Material& m, const Vec3& shading_normal, const Vec3& geometric_normal)
    : m_(m), ng_(geometric_normal) {
  if (m.phong_ks > 0 && !(m.phong_n >= 0))
    throw std::invalid_argument("bsdf: the Phong exponent must be >= 0");
  if ((m.dielectric || m.mirror_fresnel) && !(m.ior > 0))
    throw std::invalid_argument("bsdf: the index of refraction must be > 0");
  frame_ = Frame(glm::dot(shading_normal, geometric_normal) < 0 ? -shading_normal : shading_normal);
  const bool diffuse = max_component(m.albedo) > 0, phong = m.phong_ks > 0;
  non_delta_lobes_ = int(diffuse) + int(phong);
  has_non_delta_ = non_delta_lobes_ > 0;
  has_delta_ = m.dielectric || max_component(m.mirror) > 0;
  diffuse_weight_ = std::max(mean(m.albedo), 0.0f);
  const bool mirror = !m.dielectric && max_component(m.mirror) > 0;
  if (int(diffuse) + int(phong) + int(mirror) + int(m.dielectric) == 1)
    single_lobe_ = diffuse ? kDiffuse : phong ? kPhong : mirror ? kMirror : kGlass;
}

// The small helpers below are `inline`: at -O2 GCC kept to_local and local_dir as calls (2.7 % of
// ch10's time in perf), each used by eval and sample on every path vertex.
inline Bsdf::Local Bsdf::to_local(const Vec3& wo) const {
  const float c = glm::dot(wo, ng_);
  Local l;
  l.side = c > 0 ? 1.0f : (c < 0 ? -1.0f : 0.0f);
  l.wo = local_dir(wo, l.side);
  return l;
}

inline Vec3 Bsdf::local_dir(const Vec3& w, float side) const {
  Vec3 v = frame_.to_local(w);
  v.z *= side;
  return v;
}

inline Vec3 Bsdf::world_dir(const Vec3& w, float side) const {
  return frame_.to_world(Vec3(w.x, w.y, w.z * side));
}

float Bsdf::mirror_scale(float cos_o) const {
  return m_.mirror_fresnel ? fresnel_dielectric(cos_o, m_.ior) : 1.0f;
}

// Lobe weights: each lobe's albedo at wo, or an upper bound of it (Phong: Ks). Nothing scatters
// when wo lies in the tangent plane or below the shading hemisphere.
// A material of one lobe (most of them: a matte wall) chooses it with probability 1 when its
// weight is positive, which is what the normalisation would give (w / w = 1), without the sums.
inline Bsdf::LobePmf Bsdf::lobe_pmf(const Local& l) const {
  LobePmf p{};
  if (l.side == 0 || !(l.wo.z > 0)) return p;
  if (single_lobe_ == kDiffuse) return diffuse_weight_ > 0 ? LobePmf{1, 0, 0, 0} : p;
  if (single_lobe_ == kPhong) return LobePmf{0, 1, 0, 0};  // it is the lobe only when Ks > 0
  p[kDiffuse] = diffuse_weight_;
  p[kPhong] = m_.phong_ks;
  if (m_.dielectric) {
    const float f = fresnel_dielectric(l.wo.z, glass_eta(l.side));
    p[kGlass] = f + (1 - f) * mean(m_.transmission);
  } else {
    p[kMirror] = mean(m_.mirror) * mirror_scale(l.wo.z);
  }
  float sum = 0;
  for (float& w : p) sum += (w = std::max(w, 0.0f));
  if (!(sum > 0)) return LobePmf{};
  for (float& w : p) w /= sum;
  return p;
}

// f of the non-delta lobes and, into *pdf, their mixture pdf under `pmf` (an empty pmf: f alone).
// The Phong lobe's cos^n, its one transcendental factor, is computed once for both.
inline Rgb Bsdf::eval_local(const Vec3& wo, const Vec3& wi, const LobePmf& pmf, float* pdf) const {
  *pdf = 0.0f;
  if (!(wo.z > 0) || !(wi.z > 0)) return Rgb(0.0f);
  Rgb f = m_.albedo * kInvPi;
  *pdf = pmf[kDiffuse] * pdf_sa_cosine_hemisphere(wi.z);
  if (m_.phong_ks > 0) {
    const float cos_n = phong_cos_n(wo, wi, m_.phong_n);
    f += Rgb(m_.phong_ks * phong_f_from_cos_n(cos_n, m_.phong_n));
    if (pmf[kPhong] > 0) *pdf += pmf[kPhong] * phong_pdf_sa_from_cos_n(cos_n, m_.phong_n);
  }
  return f;
}

Rgb Bsdf::eval(const Vec3& wo, const Vec3& wi) const {
  const Local l = to_local(wo);
  if (!has_non_delta_ || l.side * glm::dot(wi, ng_) <= 0) return Rgb(0.0f);
  float pdf;
  return eval_local(l.wo, local_dir(wi, l.side), LobePmf{}, &pdf);
}

float Bsdf::pdf_sa(const Vec3& wo, const Vec3& wi) const {
  const Local l = to_local(wo);
  if (!has_non_delta_ || l.side * glm::dot(wi, ng_) <= 0) return 0.0f;
  float pdf;
  eval_local(l.wo, local_dir(wi, l.side), lobe_pmf(l), &pdf);
  return pdf;
}

Rgb Bsdf::eval(const Vec3& wo, const Vec3& wi, float* pdf_sa) const {
  const Local l = to_local(wo);
  *pdf_sa = 0.0f;
  if (!has_non_delta_ || l.side * glm::dot(wi, ng_) <= 0) return Rgb(0.0f);
  return eval_local(l.wo, local_dir(wi, l.side), lobe_pmf(l), pdf_sa);
}

bool Bsdf::sample(const Vec3& wo, Vec2 u, float u_lobe, Transport mode, BsdfSample* s) const {
  const Local l = to_local(wo);
  const LobePmf pmf = lobe_pmf(l);
  // The lobe: the first whose cumulative probability exceeds u_lobe (the last non-empty one when
  // rounding leaves the sum a little below 1).
  int k = -1;
  float cdf = 0;
  for (int i = 0; i < kLobes; ++i) {
    if (pmf[i] <= 0) continue;
    k = i;
    cdf += pmf[i];
    if (u_lobe < cdf) break;
  }
  if (k < 0) return false;
  const float p = pmf[k];

  if (k == kGlass) return sample_glass(l, u.x, p, mode, s);
  Vec3 wi;
  s->delta = k == kMirror;
  if (k == kMirror) {
    wi = reflect_local(l.wo);
    s->weight = m_.mirror * (mirror_scale(l.wo.z) / p);
    s->pdf_sa = p;
  } else if (k == kDiffuse) {
    wi = sample_cosine_hemisphere(u);
    if (!(wi.z > 0)) return false;
    s->weight = m_.albedo / p;  // f cos / pdf = (rho/pi) cos / (cos/pi): exactly rho
    s->pdf_sa = p * pdf_sa_cosine_hemisphere(wi.z);
  } else {
    PhongSample ps;
    if (!sample_phong(l.wo, m_.phong_n, u, &ps)) return false;
    wi = ps.wi;
    s->weight = Rgb(m_.phong_ks * ps.weight / p);
    s->pdf_sa = p * ps.pdf_sa;
  }
  s->wi = world_dir(wi, l.side);
  if (l.side * glm::dot(s->wi, ng_) <= 0) return false;  // would leak through the surface
  if (!s->delta && non_delta_lobes_ > 1) {
    // The mixture of the non-delta lobes (one-sample balance heuristic over lobes).
    const Rgb f = eval_local(l.wo, wi, pmf, &s->pdf_sa);
    if (!(s->pdf_sa > 0)) return false;
    s->weight = f * (wi.z / s->pdf_sa);
  }
  return true;
}

// The smooth dielectric: reflect with probability F, else refract (pbrt-v4 9.5.1). Both choices
// are delta events; the weight is (F or (1 - F) T / eta^2) / (probability of the choice).
bool Bsdf::sample_glass(const Local& l, float u, float p_lobe, Transport mode,
                        BsdfSample* s) const {
  const float eta = glass_eta(l.side);
  const float f = fresnel_dielectric(l.wo.z, eta);
  Vec3 wi;
  s->delta = true;
  if (u < f) {
    wi = reflect_local(l.wo);
    s->weight = Rgb(1.0f / p_lobe);
    s->pdf_sa = p_lobe * f;
  } else {
    if (!refract(l.wo, eta, &wi)) return false;  // unreachable: F = 1 under total reflection
    const float scale = mode == Transport::Radiance ? 1.0f / (eta * eta) : 1.0f;
    s->weight = m_.transmission * (scale / p_lobe);
    s->pdf_sa = p_lobe * (1 - f);
  }
  s->wi = world_dir(wi, l.side);
  // Reflection must stay on wo's side of the geometric normal, refraction must cross it.
  return (wi.z > 0) == (l.side * glm::dot(s->wi, ng_) > 0) && glm::dot(s->wi, ng_) != 0;
}

Rgb Bsdf::albedo_hint(const Vec3& wo) const {
  const Local l = to_local(wo);
  if (l.side == 0 || !(l.wo.z > 0)) return Rgb(0.0f);
  Rgb a = m_.albedo + Rgb(m_.phong_ks);
  if (m_.dielectric) {
    const float f = fresnel_dielectric(l.wo.z, glass_eta(l.side));
    a += Rgb(f) + (1 - f) * m_.transmission;
  } else {
    a += m_.mirror * mirror_scale(l.wo.z);
  }
  return a;
}

}  // namespace ris
