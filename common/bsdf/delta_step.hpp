// delta_step: one step of a camera path along a mirror or glass lobe, for the chapters that follow
// delta lobes before path tracing: chapter 04's glossy and branching estimators and chapter 07's
// direct light through mirrors. No pdf over directions can sample a Dirac delta, so the path
// follows it: Bsdf::sample of the material's delta lobes only (a mirror reflects one ray; glass
// reflects or refracts, chosen by Fresnel), and the ray continues from the hit.
//
// The caller multiplies its throughput by the step's weight itself (f / the lobe's choice
// probability; chapter 08 names that product `update_throughput`, its exercise).
#pragma once

#include "common/bsdf/bsdf.hpp"
#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris {

// The delta lobes of hit's material sampled from the Bsdf dimension (two requests: a 2D and a 1D
// sample) for the direction wo toward the camera: *weight the factor the path's throughput takes,
// *next the ray it continues along. False when the lobes send nothing on.
inline bool sample_delta_step(const SurfaceHit& hit, const Vec3& wo, Sampler& sampler, Rgb* weight,
                              Ray* next) {
  const Bsdf delta(delta_lobes(*hit.material), hit.ns, hit.hit.ng);
  BsdfSample s;
  const Vec2 u = sampler.get_2d(SampleUse::Bsdf);
  const float u_lobe = sampler.get_1d(SampleUse::Bsdf);
  if (!delta.sample(wo, u, u_lobe, Transport::Radiance, &s)) return false;
  *weight = s.weight;
  *next = spawn_ray(hit.hit, s.wi);
  return true;
}

}  // namespace ris
