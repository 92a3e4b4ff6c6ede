// mis_direct: chapter 07's idea in one header. Direct light at the first hit x computed three
// ways: by sampling the emitters, by sampling the BSDF, and by both, combined by multiple
// importance sampling (the lecture's slides 3-9: two techniques, the balance, power, cutoff and
// maximum heuristics, the orthogonal surfaces and Veach's plates; Veach and Guibas 1995; Veach
// 1997, ch. 9).
//
// The integral is chapter 03's: the light reflected at x that comes straight from the emitters,
//     L_r(x, wo) = integral over the sphere of  f(wo, wi) Le(y(wi), -wi) V(x, y) |cos theta_i| dwi.
// Slide 3 ("different probabilities" for the same integral) gives two sampling techniques for wi:
//   light  (ch03) a light by the selection pmf, a point y on it: p_L(wi) per steradian. Good for
//          small lights on rough surfaces; slide 8: "small contribution for large light sources
//          and highly specular surfaces" (the sampled wi misses the narrow lobe);
//   bsdf   (ch04) wi from the BSDF's lobes, the ray traced to the emitter it hits: p_B(wi). Good
//          for sharp lobes and large lights; slide 8: "no contribution if light source is not hit".
// Each alone is unbiased: F_t = f Le V |cos| / p_t(wi), wi drawn from p_t.
//
// Slide 4 combines n_L light and n_B BSDF samples with weights w_t (the multi-sample model,
// Veach 1997, eq. 9.3):
//     F = sum_{k<n_L} w_L(wi_k) f Le V |cos| / (n_L p_L(wi_k))
//       + sum_{j<n_B} w_B(wi_j) f Le V |cos| / (n_B p_B(wi_j)),
// unbiased when w_L + w_B = 1 wherever f Le != 0 and w_t = 0 where p_t = 0 (9.2.1). The weights
// are a posteriori, heuristics of q_t = n_t p_t(wi) (common/mis/mis.hpp, computed on ratios so that a
// pdf of 0 or 1e30 gives a finite weight):
//   balance (slide 5)  w_t = q_t / (q_L + q_B)
//   power   (slide 6)  w_t = q_t^beta / (q_L^beta + q_B^beta)            (--beta, default 2)
//   cutoff  (slide 6)  balance over the q >= alpha q_max, 0 for the others  (--alpha, 0.1)
//   maximum (slide 6)  1 for the largest q_t, 0 for the other
// So every sample needs both pdfs: its own technique's and the one the other technique would
// have produced the same direction with.
// The one-sample model (Veach 1997, 9.2.4) takes a single sample: the light technique with
// probability c_L = n_L / (n_L + n_B), else the BSDF, and F = w_t f Le V |cos| / (c_t p_t), the
// weights on q_t = c_t p_t.
// Slides 7 and 9 compare the heuristics on two orthogonal surfaces and on Veach's plates.
//
// What only one technique can produce keeps weight 1 (9.2.1 with p_other = 0): delta lights
// (POV light_source, ris.inc PointLight) for light sampling; emitters the light sampler cannot
// sample (infinite emissive planes) for BSDF sampling; and what is seen through delta lobes
// (perfect mirrors, glass), which the camera path follows as in ch04 (mis_radiance.hpp: the
// pixel sample, the delta chain, DirectLight::estimate at each of its vertices).
#pragma once

#include "common/bsdf/bsdf.hpp"
#include "common/lights/light_sample_estimate.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/mis/mis.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch07 {

enum class Strategy { Light, Bsdf, Mis };

struct MisOptions {
  Strategy strategy = Strategy::Mis;
  MisParams params{Heuristic::Power, 2.0f, 0.1f};
  int light_samples = 1;    // n_L per pixel sample and vertex (ignored by --strategy bsdf)
  int bsdf_samples = 1;     // n_B (ignored by --strategy light)
  bool one_sample = false;  // MIS only: one sample per vertex, the technique chosen by c_L

  // The sample counts the strategy really takes: a single strategy is MIS with n_other = 0.
  int n_light() const { return strategy == Strategy::Bsdf ? 0 : light_samples; }
  int n_bsdf() const { return strategy == Strategy::Light ? 0 : bsdf_samples; }
  // One-sample MIS: the probability c_L of choosing the light technique.
  float c_light() const {
    return static_cast<float>(light_samples) / static_cast<float>(light_samples + bsdf_samples);
  }
};

// w_self of a sample of technique `self` (pdf_self per steradian) that the other technique would
// have produced with pdf_other: the heuristic on q_t = n_t p_t, where n_t is the technique's
// sample count (multi-sample) or its choice probability c_t (one-sample). A technique with count
// 0 is not used, and a delta-light sample (delta_self) cannot come from the other: weight 1.
inline float technique_weight(const MisParams& params, float n_self, float pdf_self, float n_other,
                              float pdf_other, bool delta_self) {
  // BEGIN EXERCISE technique_weight
  // Task: 1 for a delta sample or when the other technique takes no samples; otherwise the
  // heuristic's weight (mis_weight_2) on q_self = n_self pdf_self and q_other = n_other pdf_other.
  if (delta_self || n_other <= 0.0f) return 1.0f;
  return mis_weight_2(params, n_self * pdf_self, n_other * pdf_other);
  // END EXERCISE
}

// One sample of one technique at a vertex, before its weight and its 1/n_t (or 1/c_t): the
// unweighted f Le V |cos| / p_t and both techniques' pdfs per steradian of its direction.
struct TechniqueSample {
  Rgb value{0.0f};
  float pdf_light = 0.0f, pdf_bsdf = 0.0f;
  bool delta = false;  // a delta light: only light sampling can produce it
  bool valid = false;  // false: it carries nothing (missed, blocked, below the horizon)
};

// Direct light at the vertex h seen along wo (unit, away from the surface); bsdf holds the smooth
// lobes of h's material.
class DirectLight {
 public:
  // Where light samples are seen from: the shadow ray's robust origin on wo's side (on a sphere
  // light, hit.p itself is inside or outside the sphere as rounding decides).
  static Vec3 light_origin(const SurfaceHit& h, const Vec3& wo) {
    return offset_ray_origin(h.hit.p, h.hit.p_error, h.hit.ng, wo);
  }

  DirectLight(const World& world, const Lights& lights, const MisOptions& options)
      : world_(world), lights_(lights), options_(options) {}

  // The light technique (ch03's estimator, common/lights/light_sample_estimate.hpp), with p_B of its wi.
  TechniqueSample sample_light(const SurfaceHit& h, const Bsdf& bsdf, const Vec3& wo,
                               ThreadContext& ctx) const {
    TechniqueSample t;
    const float u_select = ctx.sampler.get_1d(SampleUse::LightSelect);
    const Vec2 u = ctx.sampler.get_2d(SampleUse::Light);
    if (lights_.empty()) return t;
    const LightSampleEstimate e =
        estimate_light_sample(world_, lights_, h.hit, light_origin(h, wo), bsdf, wo, u_select, u);
    ctx.rays += e.shadow_ray;
    if (!e.visible) return t;
    t.value = e.value;
    t.pdf_light = e.light.pdf_sa;
    t.delta = e.light.delta;
    t.pdf_bsdf = e.light.delta ? 0.0f : e.pdf_bsdf;
    t.valid = true;
    return t;
  }

  // The BSDF technique (ch04): a direction from the lobes, the ray traced, the emission it finds,
  // with p_L of the emitter point it hit.
  TechniqueSample sample_bsdf(const SurfaceHit& h, const Bsdf& bsdf, const Vec3& wo,
                              ThreadContext& ctx) const {
    TechniqueSample t;
    const Vec2 u = ctx.sampler.get_2d(SampleUse::Bsdf);
    const float u_lobe = ctx.sampler.get_1d(SampleUse::Bsdf);
    BsdfSample s;
    if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &s) || s.delta || !(s.pdf_sa > 0.0f))
      return t;
    if (max_component(s.weight) <= 0.0f) return t;
    ++ctx.rays;
    SurfaceHit seen;
    if (!world_.intersect(spawn_ray(h.hit, s.wi), &seen)) return t;
    const Rgb le = emitted_radiance(seen);
    if (max_component(le) <= 0.0f) return t;
    t.value = s.weight * le;
    t.pdf_bsdf = s.pdf_sa;
    // BEGIN EXERCISE light_pdf_of_hit
    // Task: t.pdf_light, the pdf per steradian with which the light technique, sampling from
    // light_origin(h, wo), would have chosen the emitter point `seen` (Lights::light_of,
    // Lights::pdf_sa); 0 for an emitter that Lights cannot sample (then this sample keeps weight 1).
    const int light = lights_.light_of(seen.shape);
    t.pdf_light = light < 0 ? 0.0f : lights_.pdf_sa(light, light_origin(h, wo), seen.hit.p, seen.hit.ng, s.wi);
    // END EXERCISE
    t.valid = true;
    return t;
  }

  // The estimate of the chosen strategy: one-sample MIS, or the multi-sample sum F above (which,
  // with n_B = 0 or n_L = 0, is light or BSDF sampling alone).
  Rgb estimate(const SurfaceHit& h, const Bsdf& bsdf, const Vec3& wo, ThreadContext& ctx) const {
    const MisParams& p = options_.params;
    const int n_l = options_.n_light(), n_b = options_.n_bsdf();
    Rgb sum(0.0f);
    if (options_.strategy == Strategy::Mis && options_.one_sample) {
      const float c_l = options_.c_light(), c_b = 1.0f - c_l;
      // BEGIN EXERCISE one_sample_mis
      // Task: choose the light technique with probability c_l (1D sample SampleUse::Other), take
      // one sample of it and return w value / c with w on q_t = c_t p_t (technique_weight).
      if (ctx.sampler.get_1d(SampleUse::Other) < c_l) {
        const TechniqueSample t = sample_light(h, bsdf, wo, ctx);
        if (!t.valid) return sum;
        return t.value * (technique_weight(p, c_l, t.pdf_light, c_b, t.pdf_bsdf, t.delta) / c_l);
      }
      const TechniqueSample t = sample_bsdf(h, bsdf, wo, ctx);
      if (!t.valid) return sum;
      return t.value * (technique_weight(p, c_b, t.pdf_bsdf, c_l, t.pdf_light, false) / c_b);
      // END EXERCISE
    }
    const float nl = static_cast<float>(n_l), nb = static_cast<float>(n_b);
    // BEGIN EXERCISE multi_sample_mis
    // Task: n_l light samples and n_b BSDF samples; add each one's value times its weight
    // (technique_weight on q_t = n_t p_t) divided by its technique's count n_t.
    for (int k = 0; k < n_l; ++k) {
      const TechniqueSample t = sample_light(h, bsdf, wo, ctx);
      if (t.valid)
        sum += t.value * (technique_weight(p, nl, t.pdf_light, nb, t.pdf_bsdf, t.delta) / nl);
    }
    for (int k = 0; k < n_b; ++k) {
      const TechniqueSample t = sample_bsdf(h, bsdf, wo, ctx);
      if (t.valid)
        sum += t.value * (technique_weight(p, nb, t.pdf_bsdf, nl, t.pdf_light, false) / nb);
    }
    // END EXERCISE
    return sum;
  }

 private:
  const World& world_;
  const Lights& lights_;
  MisOptions options_;
};

}  // namespace ris::ch07
