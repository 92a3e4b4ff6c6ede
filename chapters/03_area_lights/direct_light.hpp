// direct_light: chapter 03's idea in one header. Direct light only, soft shadows.
//
// The reflected radiance at the first hit x, seen along wo, with only light that arrives straight
// from the emitters (the rendering equation truncated at one bounce, K = 1 in DESIGN.md's depth
// convention; sampling the light source, the lecture's slides 3 and 26):
//     L(x, wo) = Le(x, wo) + integral over the hemisphere of  f(wo, wi) Le(y(wi), -wi) |cos
//     theta_x| dwi,
// where y(wi) is the emitter point seen from x along wi (or nothing when something is in between:
// the shadow). Estimated with N light samples (--light-samples N), each chosen by the Lights module
// (common/lights/lights.hpp) and each term computed by estimate_light_sample
// (common/lights/light_sample_estimate.hpp, the chapter's exercise; chapters 07-13 take their light
// samples with it too):
//     L ~ Le(x, wo) + 1/N sum_k  f(wo, wi_k) L_k |cos theta_k| V(x, y_k) / pdf_sa(wi_k),
// where pdf_sa is the solid-angle density of the whole choice: a light picked by power or uniformly
// (pmf, --light-selection), then a point on it
//   - by area, converted with pdf_sa = pdf_area r^2 / cos theta_y (Veach 1997, 8.2.2: the variance
//     grows like 1/r^2 near the light, docs/analytic-oracles.md § D.7), or
//   - by solid angle: the spherical rectangle (Urena et al. 2013) for RectLights, the cone a sphere
//     subtends for SphereLights (pbrt-v4 12.2; the lecture samples by area only), which
//     spreads samples over what x actually sees and so has no 1/r^2 blow-up.
// V is one shadow ray per sample (World::occluded on shadow_ray: both ends offset robustly, no epsilons).
// The soft shadow is the fraction of the light each receiver sees, and it arises on its own: every
// sample tests visibility and multiplies it into its own f cos L / pdf. POV-Ray's area_light
// instead multiplies the *average* visibility by the *average* shading (docs/povray-semantics.md
// § 3), which is wrong in the penumbra when the shading varies over the light; here each lightlet
// of a POV area_light is a delta light of its own, with its own shadow ray.
//
// Delta lights (POV light_source, ris.inc PointLight) give L_k = the irradiance at normal incidence
// and pdf_sa = the pmf; the same estimator applies. Delta lobes of the BSDF (mirror, glass) cannot
// be reached by a light sample (f is a Dirac delta, the chance that a sampled wi hits it is 0), so
// they contribute nothing to direct light here; they arrive with BSDF sampling in ch04, ch07, ch10.
//
// The camera ray is the scene's pinhole (or orthographic) camera at shutter time 0: depth of field
// (chapter 05) and motion blur (chapter 06) come later; a scene that calls for them is rendered
// without them, with a warning (CameraEffects::of_chapter(3), common/camera/camera_sample.hpp).
#pragma once

#include <cstdint>

#include "common/bsdf/bsdf.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/light_sample_estimate.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch03 {

// The direct light reflected at the hit h toward wo (unit, pointing away from the surface):
// n_samples light samples, each with its own shadow ray. Adds the shadow rays traced to *rays.
inline Rgb direct_light(const World& world, const Lights& lights, const SurfaceHit& h,
                        const Vec3& wo, int n_samples, Sampler& sampler, uint64_t* rays) {
  const Bsdf bsdf(*h.material, h.ns, h.hit.ng);
  if (lights.empty() || !bsdf.has_non_delta() || n_samples <= 0) return Rgb(0.0f);
  Rgb sum(0.0f);
  // Lights are sampled as seen from the shadow ray's robust origin on wo's side, not from hit.p
  // itself: on an emitter (a point of a sphere light), rounding decides whether hit.p lies inside
  // or outside the sphere, and the wrong answer loses samples (a biased furnace).
  const Vec3 x = offset_ray_origin(h.hit.p, h.hit.p_error, h.hit.ng, wo);
  for (int k = 0; k < n_samples; ++k) {
    const float u_select = sampler.get_1d(SampleUse::LightSelect);
    const Vec2 u = sampler.get_2d(SampleUse::Light);
    // One term f L |cos| V / pdf_sa of the sum (the exercise: common/lights/light_sample_estimate.hpp).
    const LightSampleEstimate e =
        estimate_light_sample(world, lights, h.hit, x, bsdf, wo, u_select, u);
    *rays += e.shadow_ray;
    sum += e.value;
  }
  return sum / static_cast<float>(n_samples);
}

// One pixel sample: a camera ray through a film position drawn from the pixel filter (box unless
// told; filter importance sampling, common/image/filter.hpp), its first hit, emission seen directly
// plus direct light.
struct DirectLighting {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // a pinhole at time 0: camera_rays(scene, w, h, CameraEffects::of_chapter(3))
  int light_samples = 1;
  FilterKind filter = FilterKind::Box;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const Vec2 film_pos = filter_film_position(filter, px, py, s.get_2d(SampleUse::Pixel));
    const Ray ray = camera.ray(film_pos, s);
    ++ctx.rays;
    SurfaceHit hit;
    if (!world.intersect(ray, &hit)) return Rgb(0.0f);  // POV-Ray's default background: black
    const Vec3 wo = -glm::normalize(ray.dir);
    return emitted_radiance(hit) + direct_light(world, lights, hit, wo, light_samples, s, &ctx.rays);
  }
};

}  // namespace ris::ch03
