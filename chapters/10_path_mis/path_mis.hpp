// path_mis: chapter 10's idea in one header. The reference path tracer: at every vertex of a path
// both next-event estimation (a light sample and its shadow ray) and BSDF sampling (the ray that
// extends the path) estimate the light arriving there, and multiple importance sampling combines
// the two (Veach 1997, 9.2 and 9.4; the lecture's slide 8, "combination of estimators", applied at
// every vertex of the path tracer of slides 24 and 26-27, next-event estimation).
//
// The measurement of one pixel sample is the Neumann series of the rendering equation
//     L = Le + T Le + T^2 Le + ...,     T L (x, wo) = integral f(wo, wi) L(y(x, wi), -wi) |cos| dwi,
// truncated at K = --max-depth scattering events (DESIGN.md: K = 0 shows the emitters seen
// directly, K = 1 is direct light; in a closed enclosure of albedo r the answer is Le (1 + ... +
// r^K)). A path x0 (camera), x1, x2, ... carries the throughput beta = prod f |cos| / pdf_sa of its
// BSDF-sampled segments. At every vertex x_k (k <= K - 1 scatterings behind it) two strategies
// reach the emitters with one more scattering event:
//   light sampling  a light chosen by power or uniformly and a point on it
//                   (common/lights/lights.hpp),
//                   pdf p_light; contribution beta f(wo, wi) L |cos| V / p_light, weight w_light;
//   BSDF sampling   the direction that also extends the path, pdf p_bsdf; when the ray hits an
//                   emitter the contribution is beta' Le (beta' includes the new segment), weight
//                   w_bsdf.
// Both estimate the same integral, so any weights with w_light + w_bsdf = 1 wherever f Le != 0
// keep the sum unbiased (Veach 1997, 9.2.1, the multi-sample model with n_light = n_bsdf = 1):
//     w_s = h(p_s, p_other)   (common/mis/mis.hpp: balance, power (default, beta 2), cutoff,
// maximum). Both pdfs are per steradian at x_k: p_light of the light sample's direction includes
// the selection pmf; when a BSDF ray hits an emitter, Lights::pdf_sa gives the p_light with which
// light sampling would have produced that very direction.
//
// Delta cases take weight 1 for the only strategy that produces them (Veach 1997, 9.2.4; pbrt-v4
// IsDeltaLight): a delta light (POV light_source, area_light lightlets, ris.inc PointLight) is
// reached by light sampling only; a direction chosen by a delta lobe (mirror, glass) is reached by
// BSDF sampling only, so the emitter found after it counts in full, as does the emitter the camera
// ray sees (k = 0, no strategy competes) and an emitter that is no light (an infinite emissive
// plane: Lights cannot sample it). This is ch09's "must not be counted twice" done smoothly: ch09
// gives the BSDF-sampled hit weight 0, ch10 gives it w_bsdf.
//
// Termination is --max-depth only (roulette is chapter 11). Everything the scene calls for is
// simulated: a lens sample with an aperture, a time per camera path when something moves (the
// shadow and BSDF rays keep it), glossy, mirror and glass lobes, point and area lights, emissive
// surfaces. Glass carries radiance, so refraction scales it by 1/eta^2 (Transport::Radiance).
#pragma once

#include <cstdint>

#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/path_throughput.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/light_sample_estimate.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/mis/emission_weight.hpp"
#include "common/mis/mis.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch10 {

inline constexpr int kDefaultMaxDepth = 32;  // DESIGN.md's default for the path tracers
inline constexpr int kMaxDepthLimit = 1 << 16;

// The receiver point of both strategies at the hit h: p moved robustly to wo's side (the side the
// non-delta lobes reflect on), so a vertex that lies on an emitter (the furnace's wall) is clearly
// inside or outside it. Light sampling and the MIS weight of the BSDF hit must use the same point;
// the shadow ray (shadow_ray) and the continuation (extend_ray, shapes/hit.hpp) start from it
// when they leave on wo's side.
inline Vec3 receiver(const SurfaceHit& h, const Vec3& wo) { return spawn_origin(h.hit, wo); }

// Next-event estimation at the receiver x of hit h (outgoing direction wo) with its MIS weight:
// one light sample, one shadow ray. Returns f L |cos| V w_light / p_light (the caller multiplies
// by beta).
inline Rgb light_sample_mis(const World& world, const Lights& lights, const MisParams& mis,
                            const SurfaceHit& h, const Vec3& x, const Bsdf& bsdf, const Vec3& wo,
                            Sampler& sampler, uint64_t* rays) {
  const float u_select = sampler.get_1d(SampleUse::LightSelect);
  const Vec2 u = sampler.get_2d(SampleUse::Light);
  // ch03's light sample (common/lights/light_sample_estimate.hpp), weighted against BSDF sampling.
  const LightSampleEstimate e =
      estimate_light_sample(world, lights, h.hit, x, bsdf, wo, u_select, u);
  *rays += e.shadow_ray;
  if (!e.visible) return Rgb(0.0f);
  const float w = e.light.delta ? 1.0f : mis_weight_2(mis, e.light.pdf_sa, e.pdf_bsdf);
  return e.value * w;
}

// One pixel sample: the camera ray (box filter; a lens sample only with an aperture, a time only
// when something moves), then the path.
struct PathMis {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // a lens point and a shutter time where the scene calls for them
  int max_depth = kDefaultMaxDepth;
  MisParams mis;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const Vec2 film_pos = filter_film_position(FilterKind::Box, px, py, s.get_2d(SampleUse::Pixel));
    return radiance(camera.ray(film_pos, s), ctx);
  }

  Rgb radiance(Ray ray, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    Rgb L(0.0f), beta(1.0f);
    PrevVertex prev;  // the camera: what it sees directly counts in full
    for (int depth = 0;; ++depth) {
      ++ctx.rays;
      SurfaceHit hit;
      if (!world.intersect(ray, &hit)) {
        // The environment (background / sky_sphere, black by default) is no light that
        // next-event estimation samples: BSDF sampling is the only strategy that finds it, so
        // its MIS weight is 1.
        L += beta * world.scene().environment_radiance(glm::normalize(ray.dir));
        break;
      }
      const Vec3 wo = -glm::normalize(ray.dir);

      // --- emission: Le at x_k, weighted against light sampling from x_{k-1} ---
      const Rgb le = emitted_radiance(hit);
      if (max_component(le) > 0.0f) L += beta * le * bsdf_hit_weight(mis, lights, prev, hit, -wo);
      if (depth >= max_depth) break;  // K scattering events reached

      const Bsdf bsdf(*hit.material, hit.ns, hit.hit.ng);
      const Vec3 x = receiver(hit, wo);
      // --- light sampling (next-event estimation) with its MIS weight ---
      if (bsdf.has_non_delta() && !lights.empty())
        L += beta * light_sample_mis(world, lights, mis, hit, x, bsdf, wo, s, &ctx.rays);

      // --- BSDF sampling: the direction that extends the path ---
      const Vec2 u = s.get_2d(SampleUse::Bsdf);
      const float u_lobe = s.get_1d(SampleUse::Bsdf);
      BsdfSample bs;
      if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &bs)) break;

      // --- throughput update (its MIS weight is applied where the ray finds emission) ---
      if (!update_throughput(bs, &beta)) break;  // a NaN goes on, to be counted by the film
      prev.p = x;
      prev.pdf_sa = bs.pdf_sa;
      prev.specular = bs.delta;
      ray = extend_ray(hit.hit, x, wo, bs.wi);
    }
    return L;
  }
};

}  // namespace ris::ch10
