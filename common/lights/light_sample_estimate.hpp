// light_sample_estimate: one light sample of direct light at a receiver, the estimator of
// chapter 03 (its exercise; the lecture's slide 26, sampling the light source). Chapter 03 averages
// N of them; chapter 07 weights each against BSDF sampling; chapters 09-11 and 13 take one at every
// vertex of a path (next-event estimation).
//
// A light is chosen by the selection pmf and a point y on it (Lights::sample, common/lights/lights.hpp);
// its pdf_sa is the solid-angle density at the receiver x of that whole choice. The sample's value
//     f(wo, wi) Le(y, -wi) |cos theta_i| V(x, y) / pdf_sa(wi)
// has expectation the reflected direct light (one term of the sum the chapters average). The
// shadow ray V starts at x, the hit point moved robustly to wo's side (shadow_ray: both ends
// offset, no epsilons).
#pragma once

#include "common/bsdf/bsdf.hpp"
#include "common/lights/lights.hpp"
#include "common/math.hpp"
#include "common/world.hpp"

namespace ris {

struct LightSampleEstimate {
  LightSample light;     // the sample: wi, Le, pdf_sa (selection pmf included), delta
  float pdf_bsdf = 0.0f; // the BSDF's pdf_sa of wi, for an MIS weight against BSDF sampling
  Rgb value{0.0f};       // f Le |cos theta_i| / pdf_sa when the light is visible, else 0
  bool shadow_ray = false;  // a shadow ray was traced (the caller counts it)
  bool visible = false;     // it found the light unblocked: value is the sample's estimate
};

// One light sample at the receiver x = offset_ray_origin(hit.p, hit.p_error, hit.ng, wo) of the
// surface `hit` seen along wo (unit, away from the surface); bsdf holds the lobes that light
// sampling estimates. u_select chooses the light, u the point on it.
inline LightSampleEstimate estimate_light_sample(const World& world, const Lights& lights,
                                                 const Hit& hit, const Vec3& x, const Bsdf& bsdf,
                                                 const Vec3& wo, float u_select, Vec2 u) {
  LightSampleEstimate e;
  LightSample& ls = e.light;
  // BEGIN EXERCISE ch03/direct_light
  // Task: sample a light from x (Lights::sample; n_x = 0: either side may be lit, Bsdf::eval is 0
  // across the geometric normal), evaluate f and its pdf (Bsdf::eval(wo, wi, &e.pdf_bsdf)), trace
  // the shadow ray (shadow_ray(hit, x, wo, ls); set e.shadow_ray) when f is not 0, and when it is
  // not blocked set e.visible and e.value = f L |cos| / pdf_sa.
  if (!lights.sample(x, Vec3(0.0f), u_select, u, &ls)) return e;
  const Rgb f = bsdf.eval(wo, ls.wi, &e.pdf_bsdf);
  if (max_component(f) <= 0.0f) return e;
  e.shadow_ray = true;
  if (world.occluded(shadow_ray(hit, x, wo, ls))) return e;
  e.visible = true;
  e.value = f * ls.L * (bsdf.abs_cos(ls.wi) / ls.pdf_sa);
  // END EXERCISE
  return e;
}

}  // namespace ris
