// next_event: chapter 09's idea in one header. Path tracing with next-event estimation.
//
// Chapter 08's walk finds light only when a sampled direction happens to hit an emitter: rarely,
// for small lights, and never for delta lights. Next-event estimation (the lecture's slides 24,
// 26-27; Veach 1997, 8.2 and 9.1; Shirley et al. 1996) splits the integrand of the transport
// operator,
//     T L = integral of f L_e(y, -wi) |cos| dwi  +  integral of f (T L)(y, -wi) |cos| dwi,
// into its strata "light sources" and "non light sources" (slide 26), and gives each its own
// sampling strategy:
//   - emitted light: at every vertex x_j pick a light (by power or uniformly) and a point on it
//     (Lights: by solid angle or by area, --light-sampling as in ch03), trace a shadow ray, and add
//         beta_j f(wo, wi) L |cos theta| V / pdf_sa
//     (this is ch03's direct-light estimator at every vertex of the path; delta lights are reached
//     this way only, with pdf_sa = the selection pmf);
//   - reflected light: sample the BSDF for the next direction and continue the walk, as in ch08.
// The BSDF-sampled ray that then hits an emitter must add only the second stratum: its emission was
// already estimated by the light sample at x_j, so "IT MUST NOT BE COUNTED" (slide 27), otherwise
// direct light would be counted twice. Two exceptions, where no light sample covered that
// emission: the camera ray (x_0 has no predecessor to sample light from: term j = 0), and a ray
// that left a delta lobe (mirror, glass: f is a Dirac delta, so a light sample never lands on it;
// Veach 1997, 9.2.5: delta lobes take BSDF sampling alone). Emitters that Lights cannot sample
// (infinite emissive planes: Lights::light_of gives -1) are never covered by a light sample, so
// they are always counted when hit.
//
// Depth (DESIGN.md): --max-depth K keeps the paths with at most K scattering events. The light
// sample at x_j closes a path of j + 1 scattering events, so light is sampled at x_0 .. x_{K-1}:
// K = 0 shows the emitters seen directly, K = 1 is ch03's direct light (plus what a delta lobe at
// x_0 shows: the walk still samples the BSDF at x_{K-1}, and x_K adds only emission that counts).
// In the furnace (albedo r, Le, the sphere itself is the light) each light sample at x_j estimates
// r^(j+1) Le, and the image is Le (1 + r + ... + r^K) in expectation (docs/analytic-oracles.md
// § A.5).
#pragma once

#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/path_throughput.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/light_sample_estimate.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/offset.hpp"
#include "common/world.hpp"

namespace ris::ch09 {

inline constexpr int kDefaultMaxDepth = 32;  // no roulette: that is chapter 11's subject

// The light-sampled estimate of the emitted light reflected at `hit` toward wo (one light sample,
// one shadow ray): f(wo, wi) L |cos theta| V / pdf_sa, ch03's estimator
// (common/lights/light_sample_estimate.hpp). Counts the shadow ray in *rays.
inline Rgb next_event(const World& world, const Lights& lights, const SurfaceHit& hit,
                      const Bsdf& bsdf, const Vec3& wo, Sampler& sampler, uint64_t* rays) {
  const float u_select = sampler.get_1d(SampleUse::LightSelect);
  const Vec2 u = sampler.get_2d(SampleUse::Light);
  // The receiver: the hit point moved robustly to wo's side (the shadow ray's own offset). Only
  // that side can reflect toward wo, and a vertex that lies on an emitter (the furnace's sphere)
  // is then clearly inside or outside it; at hit.p itself Lights' inside test is decided by
  // rounding (measured in the furnace: 1.5 % of solid-angle samples blocked, 3.4 % of area
  // samples lost).
  const Vec3 x = offset_ray_origin(hit.hit.p, hit.hit.p_error, hit.hit.ng, wo);
  const LightSampleEstimate e =
      estimate_light_sample(world, lights, hit.hit, x, bsdf, wo, u_select, u);
  *rays += e.shadow_ray;
  return e.value;
}

struct NextEventTracer {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // a lens point and a shutter time where the scene calls for them
  int max_depth = kDefaultMaxDepth;  // K: at most K scattering events

  // One pixel sample: the camera ray through a film position drawn from the box filter (filter
  // importance sampling, common/image/filter.hpp), a lens point only with an aperture, a time only
  // when something moves (DESIGN.md promise 3).
  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const Vec2 film_pos = filter_film_position(FilterKind::Box, px, py, s.get_2d(SampleUse::Pixel));
    return radiance(camera.ray(film_pos, s), s, &ctx.rays);
  }

  // The radiance arriving along ray (unit direction): one random walk with a light sample at every
  // vertex. Counts its rays (closest hit and shadow) in *rays.
  Rgb radiance(Ray ray, Sampler& sampler, uint64_t* rays) const {
    Rgb L(0.0f);
    Rgb beta(1.0f);                  // the path throughput
    bool count_emitted = true;       // no light sample covered the emission this ray may hit
    for (int depth = 0;; ++depth) {  // depth = scattering events before this vertex
      ++*rays;
      SurfaceHit hit;
      if (!world.intersect(ray, &hit)) break;  // POV-Ray's default background: black
      const Vec3 wo = -ray.dir;

      // -- Emission: only what no light sample has estimated (slide 27)
      // BEGIN EXERCISE no_double_counting
      // Task: add beta times the emission of the hit only for the camera ray, after a delta bounce
      // (count_emitted), or when the hit emitter is one that Lights cannot sample (light_of < 0).
      if (count_emitted || lights.light_of(hit.shape) < 0) L += beta * emitted_radiance(hit);
      // END EXERCISE
      if (depth == max_depth) break;

      const Bsdf bsdf(*hit.material, hit.ns, hit.hit.ng);
      // -- Light sampling: next-event estimation closes a path of depth + 1 scattering events
      if (bsdf.has_non_delta() && !lights.empty())
        L += beta * next_event(world, lights, hit, bsdf, wo, sampler, rays);

      // -- BSDF sampling: the next direction
      const Vec2 u = sampler.get_2d(SampleUse::Bsdf);
      const float u_lobe = sampler.get_1d(SampleUse::Bsdf);
      BsdfSample s;
      if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &s)) break;

      // -- Throughput update; the next emitter counts only after a delta lobe
      if (!update_throughput(s, &beta)) break;
      count_emitted = s.delta;
      ray = spawn_ray(hit.hit, s.wi);
    }
    return L;
  }
};

}  // namespace ris::ch09
