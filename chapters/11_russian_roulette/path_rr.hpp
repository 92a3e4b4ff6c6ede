// path_rr: chapter 11's path tracer. Next-event estimation and BSDF sampling combined by multiple
// importance sampling at every vertex (the shape of chapter 10), with the path's end decided by
// Russian roulette (common/roulette/roulette.hpp) instead of, or in addition to, a fixed depth.
//
// The estimator of the measurement (the rendering equation as a Neumann series, Kajiya 1986;
// Veach 1997, 8.2 and 10.2; the lecture's slide 24, "randomly decide to absorb"): along one path
// x1 x2 ... from the camera,
//     L ~ Le(x1) + sum_k beta_k [ NEE_k + w_bsdf Le(x_{k+1}) ],
// beta_k the throughput prod f |cos| / pdf_sa of the directions sampled so far (divided by every
// survival probability q of the roulette), NEE_k one light sample at x_k weighted by the heuristic
// (--heuristic, default the power heuristic, Veach 1997, 9.2.4) w_light, and the emission found by
// the BSDF ray weighted by w_bsdf, so that the two strategies for the same light count it once
// (w_light + w_bsdf = 1). Delta lights (only NEE reaches them) and delta lobes (mirror, glass: only
// the BSDF ray follows them) have weight 1. With survival_in_mis the BSDF strategy's pdf in both
// weights is q p_bsdf (common/roulette/roulette.hpp).
//
// Depth (DESIGN.md): --max-depth K keeps paths with at most K scattering events. The camera ray's
// hit is vertex 1; its light sample and its BSDF ray are scattering event 1. The roulette decision
// of vertex k is taken after its BSDF sample and before the ray is traced: a killed path keeps what
// it has (its light sample included) and loses only its continuation.
#pragma once

#include <cstdint>
#include <functional>

#include "chapters/11_russian_roulette/efficiency_roulette.hpp"
#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/path_throughput.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/film.hpp"
#include "common/image/filter.hpp"
#include "common/lights/light_sample_estimate.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/mis/emission_weight.hpp"
#include "common/mis/mis.hpp"
#include "common/rng.hpp"
#include "common/roulette/roulette.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch11 {

struct PathTracerRR {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // a lens point and a shutter time where the scene calls for them
  int max_depth = 1000;
  RouletteParams roulette;
  MisParams mis{Heuristic::Power, 2.0f, 0.1f};
  const EfficiencyMap* efficiency = nullptr;  // --rr efficiency: delta per block
  PilotStats* pilot = nullptr;                // the pilot pass: per-pixel sums to fill

  // One pixel sample: the camera ray (box filter), then the path.
  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const Vec2 film_pos = filter_film_position(FilterKind::Box, px, py, s.get_2d(SampleUse::Pixel));
    const float delta = efficiency ? efficiency->delta(px, py) : 0.0f;
    uint32_t rays = 0;
    const Ray ray = camera.ray(film_pos, s);
    Rgb L(0.0f);
    if (pilot) {
      PilotPath record;
      L = radiance(ray, s, delta, &record, &rays);
      pilot->at(px, py).add(L, rays, record);
    } else {
      L = radiance(ray, s, delta, nullptr, &rays);
    }
    ctx.rays += rays;
    return L;
  }

  // Where vertex h sees the lights from, for light samples and for the MIS pdf of a BSDF hit alike:
  // the hit point moved robustly to wo's side (not hit.p, which rounding may put inside or outside
  // a sphere light the receiver lies on: lights.hpp). The shadow ray and the continuation start
  // from it when they leave on wo's side (shadow_ray, extend_ray).
  static Vec3 receiver(const SurfaceHit& h, const Vec3& wo) { return spawn_origin(h.hit, wo); }

  // The light sample at the receiver x of vertex h (scattering event of a path of throughput 1):
  // f L |cos| / pdf_sa times the MIS weight against BSDF sampling, whose pdf is q_mis p_bsdf
  // (q_mis: the survival probability with survival_in_mis, else 1), if the shadow ray is free.
  Rgb next_event(const SurfaceHit& h, const Vec3& x, const Bsdf& bsdf, const Vec3& wo, float q_mis,
                 Sampler& s, uint32_t* rays) const {
    const float u_select = s.get_1d(SampleUse::LightSelect);
    const Vec2 u = s.get_2d(SampleUse::Light);
    const LightSampleEstimate e =
        estimate_light_sample(world, lights, h.hit, x, bsdf, wo, u_select, u);
    *rays += e.shadow_ray;
    if (!e.visible) return Rgb(0.0f);
    const float w = e.light.delta ? 1.0f : mis_weight_2(mis, e.light.pdf_sa, q_mis * e.pdf_bsdf);
    return e.value * w;
  }

  // The path from `ray`. delta: this pixel's efficiency threshold; record: the pilot's decision
  // points (or null); *rays: rays traced.
  Rgb radiance(Ray ray, Sampler& s, float delta, PilotPath* record, uint32_t* rays) const {
    Rgb L(0.0f), beta(1.0f);
    PrevVertex prev;  // the camera ray: emitters seen directly count in full
    for (int vertex = 1;; ++vertex) {
      // Trace to the next vertex; the emission found there, MIS-weighted against NEE
      // (common/mis/emission_weight.hpp, chapter 10's exercise).
      ++*rays;
      SurfaceHit h;
      if (!world.intersect(ray, &h)) break;  // POV-Ray's default background: black
      const Vec3 wo = -glm::normalize(ray.dir);
      const Rgb le = emitted_radiance(h);
      if (max_component(le) > 0.0f) L += beta * le * bsdf_hit_weight(mis, lights, prev, h, -wo);
      if (vertex > max_depth) break;  // vertex k's scattering is event k

      // What the roulette decision knows of this vertex before the BSDF sample, and the survival
      // probability in the BSDF strategy's MIS pdf (survival_in_mis: only for a q known now).
      const Bsdf bsdf(*h.material, h.ns, h.hit.ng);
      DecisionPoint d;
      d.vertex = vertex;
      d.delta = delta;
      if (roulette.mode == RouletteMode::Albedo || roulette.mode == RouletteMode::AlbedoMax)
        d.albedo = roulette_albedo(roulette.mode, bsdf.albedo_hint(wo));
      const float q_mis = roulette.survival_in_mis ? survival_probability(roulette, d) : 1.0f;

      // Next-event estimation.
      const Vec3 x = receiver(h, wo);
      if (bsdf.has_non_delta() && !lights.empty())
        L += beta * next_event(h, x, bsdf, wo, q_mis, s, rays);

      // BSDF sampling: the direction of the continuation.
      BsdfSample bs;
      const Vec2 u = s.get_2d(SampleUse::Bsdf);
      const float u_lobe = s.get_1d(SampleUse::Bsdf);
      if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &bs)) break;
      if (!update_throughput(bs, &beta)) break;  // (a NaN goes on, into L: the film counts it)

      // Russian roulette on the continuation (common/roulette/roulette.hpp).
      d.beta = max_component(beta);
      const float q = survival_probability(roulette, d);
      if (q < 1.0f && !play_roulette(q, s.get_1d(SampleUse::Roulette), &beta)) break;
      if (record) record->record(L, beta, *rays);

      // x: where next_event() sampled the lights; the pdf as the emission's weight needs it.
      prev.p = x;
      prev.pdf_sa = q_mis * bs.pdf_sa;
      prev.specular = bs.delta;
      ray = extend_ray(h.hit, x, wo, bs.wi);
    }
    return L;
  }
};

// The pilot pass of --rr efficiency (efficiency_roulette.hpp): pilot_spp samples per pixel of
// `tracer` with throughput roulette and a seed hashed from settings.seed, fixed count, no
// reference. Returns the per-block deltas; *result gets the pass's time, rays and nonfinite count.
inline EfficiencyMap run_efficiency_pilot(const PathTracerRR& tracer,
                                          const RenderSettings& settings, int pilot_spp,
                                          RenderResult* result) {
  PilotStats stats(tracer.camera.width, tracer.camera.height);
  PathTracerRR pilot = tracer;
  pilot.roulette.mode = RouletteMode::Throughput;
  pilot.roulette.threshold = kPilotThreshold;
  pilot.efficiency = nullptr;
  pilot.pilot = &stats;
  RenderSettings ps = settings;
  ps.spp = static_cast<uint32_t>(pilot_spp);
  ps.time_budget = 0;
  ps.max_spp = 0;
  ps.seed = hash_u64(settings.seed, 0x9110ull);
  ps.reference = nullptr;
  ps.progress = false;
  Film film(tracer.camera.width, tracer.camera.height);
  *result = render(ps, film, std::cref(pilot));
  return EfficiencyMap(stats);
}

}  // namespace ris::ch11
