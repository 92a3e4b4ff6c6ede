// mis_radiance: chapter 07's pixel sample around the estimators of mis_direct.hpp. The camera
// ray (box filter, or the pixel centre), the emission it sees, and direct light by the chosen
// strategy at every vertex of the delta chain: mirrors and glass are followed as in ch04, with
// weight 1, since no light sample lands in a Dirac lobe.
#pragma once

#include "chapters/07_mis/mis_direct.hpp"
#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/delta_step.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch07 {

// The delta bounces the camera path follows, as in ch04: a cap, since two facing mirrors never
// end a path (the README measures what it loses).
inline constexpr int kMaxDeltaBounces = 8;

// The chapter's pixel sample: the camera ray, the emission it sees, and direct light by the
// chosen strategy at every vertex of the delta chain (mirrors and glass followed with weight 1).
struct MisRadiance {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // a lens point and a shutter time where the scene calls for them
  MisOptions options;
  // Every sample through the pixel's centre (--film-position center): a pixel's variance is then
  // the direct-light estimator's alone, without the pixel integral's.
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
      Rgb weight;
      if (!sample_delta_step(hit, wo, ctx.sampler, &weight, &ray)) break;
      throughput *= weight;
      if (max_component(throughput) <= 0.0f) break;
    }
    return L;
  }
};

}  // namespace ris::ch07
