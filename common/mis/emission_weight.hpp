// emission_weight: the MIS weight of the emission a BSDF-sampled ray finds, in a path tracer that
// also samples the lights at every vertex (chapter 10's exercise; chapter 11's path tracer calls it
// too). Veach 1997, 9.2 and 9.4; the lecture's slides 26-27 (next-event estimation; emission
// counted twice unless weighted), docs/lecture-map.md.
//
// At vertex x_{k-1} two strategies reach an emitter point y with one more scattering event: the
// light sample (pdf p_light per steradian at x_{k-1}, selection pmf included) and the BSDF ray
// (pdf p_bsdf). When the BSDF ray hits y, its emission counts with w_bsdf = h(p_bsdf, p_light)
// (common/mis/mis.hpp), p_light being the pdf with which light sampling at x_{k-1} would have
// chosen y: then w_light + w_bsdf = 1 and the light counts once. Only one strategy produces what a
// delta lobe (mirror, glass) or the camera ray sees, and an emitter that is not one of the lights
// (an infinite emissive plane): that emission counts in full, weight 1.
#pragma once

#include "common/lights/lights.hpp"
#include "common/math.hpp"
#include "common/mis/mis.hpp"
#include "common/world.hpp"

namespace ris {

// How the previous vertex extended the path, for the weight of the emission found at its end.
// The path loops set its fields one by one: GCC 12 builds `prev = PrevVertex{...}` as a temporary
// whose 16-byte reload cannot be forwarded from its two narrower stores, a stall per vertex.
struct PrevVertex {
  Vec3 p{0.0f};        // x_{k-1}, as the receiver light sampling used there
  float pdf_sa = 0.0f; // the BSDF's pdf of the direction taken (per steradian)
  bool specular = true;  // a delta lobe chose it, or it is the camera: the emission counts in full
};

// The MIS weight of emission Le found by a BSDF-sampled ray from prev along wi at `hit`
// (Veach 1997, 9.2): w_bsdf = h(p_bsdf, p_light), with p_light the pdf with which next-event
// estimation at prev.p would have chosen this point of this light. 1 after a delta lobe or the
// camera, and for emitters that light sampling cannot reach.
inline float bsdf_hit_weight(const MisParams& mis, const Lights& lights, const PrevVertex& prev,
                             const SurfaceHit& hit, const Vec3& wi) {
  // BEGIN EXERCISE ch10/bsdf_hit_weight
  // Task: return 1 when prev is specular or the emitter is not one of the lights (light_of < 0);
  // otherwise the heuristic's weight of the BSDF strategy against light sampling's pdf_sa at prev.p.
  if (prev.specular) return 1.0f;
  const int light = lights.light_of(hit.shape);
  if (light < 0) return 1.0f;
  const float pdf_light = lights.pdf_sa(light, prev.p, hit.hit.p, hit.hit.ng, wi);
  return mis_weight_2(mis, prev.pdf_sa, pdf_light);
  // END EXERCISE
}

}  // namespace ris
