// mis_direct: chapter 07's idea in one header. Direct light computed three ways: by sampling the
// emitters, by sampling the BSDF, and by combining both with multiple importance sampling (the
// lecture's slides 3-9: two techniques, the balance, power, cutoff and maximum heuristics, the
// orthogonal surfaces and Veach's plates; Veach and Guibas 1995; Veach 1997, ch. 9).
//
// The quantity is the same as in chapter 03: the reflected radiance at the first hit x, with light
// straight from the emitters (K = 1 in DESIGN.md's depth convention),
//     L_r(x, wo) = integral over the sphere of  f(wo, wi) Le(y(wi), -wi) V(x, y) |cos theta_i| dwi.
// Two sampling techniques for wi (the lecture's slide 3, "Different Probabilities"):
//   light  (ch03) a light chosen by power or uniformly (--light-selection), a point y on it (by
//          area or by solid angle): the pdf p_L(wi) per steradian includes the selection pmf;
//          good for small lights and rough surfaces, poor for big lights seen in sharp lobes
//          (slide 8: "small contribution for large light sources and highly specular surfaces");
//   bsdf   (ch04) wi from the BSDF's own sample(), the ray traced to what it hits: p_B(wi) the
//          lobe mixture's pdf; good for sharp lobes and big lights, poor for small lights on rough
//          surfaces (slide 8: "no contribution if light source is not hit").
// The multi-sample MIS estimator (Veach 1997, eq. 9.3) with n_L light and n_B BSDF samples:
//     F = sum_{k<n_L} w_L(wi_k) f Le V |cos| / (n_L p_L(wi_k))
//       + sum_{j<n_B} w_B(wi_j) f Le |cos| / (n_B p_B(wi_j)),
// unbiased when w_L + w_B = 1 wherever f Le != 0 and w_t = 0 where p_t = 0 (Veach 1997, 9.2.1).
// The weights come from common/mis/mis.hpp on q_t = n_t p_t(wi) (slide 5, balance; slide 6, power,
// cutoff, maximum), computed on ratios so that a pdf of 0 or 1e30 gives a finite weight.
// The one-sample model (Veach 1997, 9.2.4) picks the light technique with probability
// c_L = n_L / (n_L + n_B), else the BSDF, and weights on q_t = c_t p_t:  F = w_t f Le |cos| / (c_t
// p_t).
//
// What only one technique can produce keeps weight 1 (Veach 1997, 9.2.1 with p_other = 0):
//  - delta lights (POV light_source, ris.inc PointLight): a BSDF ray never hits them;
//  - emitters the light sampler cannot sample (infinite emissive planes): only BSDF rays see them;
//  - delta lobes (perfect mirrors, glass): no light sample lands in a Dirac lobe, so, as in ch04,
//    the camera path follows them and emission seen through them counts with weight 1.
//
// The camera ray: box filter (or the pixel centre, for comparing the direct-light estimators
// alone); a lens sample only with an aperture, a time sample only when something moves (DESIGN.md
// promise 3).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/bsdf/bsdf.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/mis/mis.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch07 {

enum class Strategy { Light, Bsdf, Mis };

inline std::optional<Strategy> parse_strategy(const std::string& name) {
  if (name == "light") return Strategy::Light;
  if (name == "bsdf") return Strategy::Bsdf;
  if (name == "mis") return Strategy::Mis;
  return std::nullopt;
}
inline const char* strategy_name(Strategy s) {
  return s == Strategy::Light ? "light" : s == Strategy::Bsdf ? "bsdf" : "mis";
}

struct MisOptions {
  Strategy strategy = Strategy::Mis;
  MisParams params{Heuristic::Power, 2.0f, 0.1f};
  int light_samples = 1;    // n_L per pixel sample and vertex (ignored by --strategy bsdf)
  int bsdf_samples = 1;     // n_B (ignored by --strategy light)
  bool one_sample = false;  // MIS only: one sample per vertex, the technique chosen by c_L

  // The sample counts the strategy really takes.
  int n_light() const { return strategy == Strategy::Bsdf ? 0 : light_samples; }
  int n_bsdf() const { return strategy == Strategy::Light ? 0 : bsdf_samples; }
  // One-sample MIS: the probability of choosing the light technique.
  float c_light() const {
    return static_cast<float>(light_samples) / static_cast<float>(light_samples + bsdf_samples);
  }
};

// Delta bounces the camera path follows (mirror in mirror, into and out of glass), as in ch04; a
// cap, since two facing mirrors never end a path. Measured on scenes/glass.pov (96x72, 64 spp,
// seed 1) against a cap of 64: a cap of 4 loses 1.2 % of the image's mean, 8 loses 4e-5 (6 of
// 6912 pixels differ; the image mean's standard error is 2 %), 32 nothing; smallpt.pov is the same
// image at 8 and 64. The cost of 64 over 8 is 0.01 % more rays.
inline constexpr int kMaxDeltaBounces = 8;

// The material split into what direct-light sampling estimates (Lambert and Phong) and the delta
// lobes that the camera path follows (mirror, glass): smooth_lobes and delta_lobes (common/bsdf/bsdf.hpp).

// The weight of a sample of technique `self` with per-steradian pdf pdf_self, when the other
// technique would have produced the same direction with pdf pdf_other. n_self and n_other are the
// technique's sample counts (multi-sample, Veach 1997 eq. 9.3: q_t = n_t p_t) or its choice
// probabilities c_t (one-sample, 9.2.4: q_t = c_t p_t). A technique with count 0 is not used: the
// other one alone takes weight 1 (the single-strategy estimators). delta_self: the sample comes
// from a delta light, which the other technique can never produce.
inline float technique_weight(const MisParams& params, float n_self, float pdf_self, float n_other,
                              float pdf_other, bool delta_self) {
  // BEGIN EXERCISE technique_weight
  // Task: 1 for a delta sample or when the other technique takes no samples; otherwise the
  // heuristic's weight (mis_weight_2) on q_self = n_self pdf_self and q_other = n_other pdf_other.
  if (delta_self || n_other <= 0.0f) return 1.0f;
  return mis_weight_2(params, n_self * pdf_self, n_other * pdf_other);
  // END EXERCISE
}

// What one light sample or one BSDF sample at a vertex contributes, before the 1/n_t (or 1/c_t)
// factor and the MIS weight: the unweighted f Le |cos| / p_t, and both pdfs per steradian.
struct TechniqueSample {
  Rgb value{0.0f};
  float pdf_light = 0.0f, pdf_bsdf = 0.0f;
  bool delta = false;  // a delta light: only light sampling can produce it
  bool valid = false;  // false: the sample carries nothing (missed, blocked, below the horizon)
};

// Direct light at the vertex h, seen along wo (unit, away from the surface); bsdf holds the smooth
// lobes of h's material.
class DirectLight {
 public:
  // Where light samples are drawn from: the shadow ray's offset origin on wo's side. On an emitter
  // (a point of a sphere light) rounding decides whether hit.p itself is inside or outside the
  // sphere, and the wrong answer loses samples: the furnace reads 1.48 instead of 1.5 at K = 1.
  static Vec3 light_origin(const SurfaceHit& h, const Vec3& wo) {
    return offset_ray_origin(h.hit.p, h.hit.p_error, h.hit.ng, wo);
  }

  DirectLight(const World& world, const Lights& lights, const MisOptions& options)
      : world_(world), lights_(lights), options_(options) {}

  // One light sample (ch03): a light by the selection pmf, a point on it, one shadow ray.
  TechniqueSample sample_light(const SurfaceHit& h, const Bsdf& bsdf, const Vec3& wo,
                               ThreadContext& ctx) const {
    TechniqueSample t;
    const float u_select = ctx.sampler.get_1d(SampleUse::LightSelect);
    const Vec2 u = ctx.sampler.get_2d(SampleUse::Light);
    LightSample ls;
    // n_x = 0: either side may be lit; Bsdf::eval is 0 across the geometric normal. The light is
    // sampled as seen from the shadow ray's robust origin (light_origin), not from hit.p.
    const Vec3 x = light_origin(h, wo);
    if (lights_.empty() || !lights_.sample(x, Vec3(0.0f), u_select, u, &ls)) return t;
    const Rgb f = bsdf.eval(wo, ls.wi);
    if (max_component(f) <= 0.0f) return t;
    ++ctx.rays;
    if (world_.occluded(shadow_ray(h.hit, ls))) return t;
    t.value = f * ls.L * (bsdf.abs_cos(ls.wi) / ls.pdf_sa);
    t.pdf_light = ls.pdf_sa;
    t.delta = ls.delta;
    t.pdf_bsdf = ls.delta ? 0.0f : bsdf.pdf_sa(wo, ls.wi);
    t.valid = true;
    return t;
  }

  // One BSDF sample (ch04): a direction from the lobes, the ray traced, the emission it sees.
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

  // The direct-light estimate of the chosen strategy: light only, BSDF only, multi-sample MIS or
  // one-sample MIS (the header comment has the formulas).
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

// The chapter's pixel sample: the camera ray, emission seen directly, direct light by the chosen
// strategy at every vertex of the delta chain (mirrors and glass followed with weight 1).
struct MisRadiance {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // a lens point and a shutter time where the scene calls for them
  MisOptions options;
  // Every sample through the pixel's centre (--film-position center): no pixel integral, so a
  // pixel's variance is the direct-light estimator's alone (Veach's plates have lights and
  // highlights smaller than a preview pixel, whose coverage noise would swamp the comparison).
  bool pixel_center = false;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const Vec2 film =
        pixel_center ? Vec2(px + 0.5f, py + 0.5f)
                     : filter_film_position(FilterKind::Box, px, py, s.get_2d(SampleUse::Pixel));
    return radiance(camera.ray(film, s), ctx);
  }

  Rgb radiance(Ray ray, ThreadContext& ctx) const {
    const DirectLight direct(world, lights, options);
    Rgb L(0.0f), throughput(1.0f);
    for (int bounce = 0; bounce <= kMaxDeltaBounces; ++bounce) {
      ++ctx.rays;
      SurfaceHit hit;
      if (!world.intersect(ray, &hit)) break;  // POV-Ray's default background: black
      const Vec3 wo = -glm::normalize(ray.dir);
      L += throughput * emitted_radiance(hit);
      const Material& m = *hit.material;
      const Bsdf smooth(smooth_lobes(m), hit.ns, hit.hit.ng);
      if (smooth.has_non_delta()) L += throughput * direct.estimate(hit, smooth, wo, ctx);
      if (!m.is_specular()) break;
      const Bsdf delta(delta_lobes(m), hit.ns, hit.hit.ng);
      BsdfSample bs;
      const Vec2 u = ctx.sampler.get_2d(SampleUse::Bsdf);
      const float u_lobe = ctx.sampler.get_1d(SampleUse::Bsdf);
      if (!delta.sample(wo, u, u_lobe, Transport::Radiance, &bs)) break;
      throughput *= bs.weight;
      if (max_component(throughput) <= 0.0f) break;
      ray = spawn_ray(hit.hit, bs.wi);
    }
    return L;
  }
};

}  // namespace ris::ch07
