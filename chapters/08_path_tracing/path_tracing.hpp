// path_tracing: chapter 08's idea in one header. Kajiya's path tracer with BSDF sampling only.
//
// The rendering equation in operator form (the lecture's slides 11-12; Kajiya 1986, eq. 1):
//     L = Le + T L,   T X(x, wo) = integral of f(wo, wi) X(y(x, wi), -wi) |cos theta_i| dwi,
// with y(x, wi) the first surface seen from x along wi. Its formal solution is the Neumann series
//     L = (1 - T)^-1 Le = Le + T Le + T^2 Le + ...        (converges since ||T|| < 1),
// term j being the light that was scattered exactly j times ("j = 0: direct emission, j = 1: light
// reflected once, ..."). A path tracer estimates all terms at once with one random walk per pixel
// sample (slide 24, "trace only a single ray per hit point"; Veach 1997, 8.2): at vertex x_j with
// throughput
//     beta_j = prod_{i<j} f(x_i) |cos theta_i| / pdf_sa(wi_i)
// it adds the emission beta_j Le(x_j -> x_{j-1}) (slide 12, "add emission term when having reached
// a light source") as the estimate of term j, then samples the BSDF for the next direction
// (Bsdf::sample returns f |cos| / pdf_sa as its weight, so beta_{j+1} = beta_j * weight) and goes
// on. Every emitter that a path hits counts: this chapter has no other way of finding light.
//
// Depth (DESIGN.md): --max-depth K keeps the paths with at most K scattering events, so the walk
// adds the emission of vertices x_0 .. x_K and stops; K = 0 shows the emitters seen directly,
// K = 1 is direct light (by BSDF sampling, as in ch04). In a closed furnace of albedo r (Lambert:
// the BSDF weight is exactly r) every term is exactly r^j Le: the image is exactly
// Le (1 + r + ... + r^K), with no variance at all (docs/analytic-oracles.md § A.5).
//
// What it cannot do: delta lights (POV light_source, ris.inc PointLight, the lightlets of a POV
// area_light) are points that a sampled direction hits with probability 0, so they light nothing
// here (main.cpp warns when the scene has no other light); chapter 09 reaches them by next-event
// estimation. Small bright emitters are found rarely, hence the noise that ch09 removes.
//
// Per bounce (--per-bounce): the emission added at vertex j is also handed to terms[j], so that the
// image of each Neumann term is the mean of the same samples: the terms add up to the full image.
#pragma once

#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/path_throughput.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch08 {

inline constexpr int kDefaultMaxDepth = 32;  // no roulette: that is chapter 11's subject

struct PathTracer {
  const World& world;
  CameraRays camera;  // a lens point and a shutter time where the scene calls for them
  int max_depth = kDefaultMaxDepth;  // K: at most K scattering events

  // One pixel sample: the camera ray through a film position drawn from the box filter (filter
  // importance sampling, common/image/filter.hpp), then the walk. terms (or null): max_depth + 1
  // accumulators, terms[j] += the estimate of T^j Le; the return value is their sum.
  Rgb sample(int px, int py, ThreadContext& ctx, Rgb* terms) const {
    const Vec2 film_pos =
        filter_film_position(FilterKind::Box, px, py, ctx.sampler.get_2d(SampleUse::Pixel));
    const Ray ray = camera.ray(film_pos, ctx.sampler);
    return radiance(ray, ctx.sampler, &ctx.rays, terms);
  }
  Rgb operator()(int px, int py, ThreadContext& ctx) const { return sample(px, py, ctx, nullptr); }

  // The radiance arriving along ray (unit direction): one random walk. Counts its rays in *rays.
  Rgb radiance(Ray ray, Sampler& sampler, uint64_t* rays, Rgb* terms) const {
    Rgb L(0.0f);
    Rgb beta(1.0f);                  // the path throughput: the product of the BSDF weights so far
    for (int depth = 0;; ++depth) {  // depth = scattering events before this vertex
      ++*rays;
      SurfaceHit hit;
      if (!world.intersect(ray, &hit)) break;  // POV-Ray's default background: black
      const Vec3 wo = -ray.dir;

      // -- Emission: the estimate of the Neumann term T^depth Le (slide 12)
      const Rgb emitted = beta * emitted_radiance(hit);
      L += emitted;
      if (terms) terms[depth] += emitted;
      if (depth == max_depth) break;

      // -- BSDF sampling: the next direction, in proportion to f |cos| where the Bsdf can
      const Bsdf bsdf(*hit.material, hit.ns, hit.hit.ng);
      const Vec2 u = sampler.get_2d(SampleUse::Bsdf);
      const float u_lobe = sampler.get_1d(SampleUse::Bsdf);
      BsdfSample s;
      if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &s)) break;

      // -- Throughput update: beta_{j+1} = beta_j f |cos| / pdf_sa (Veach 1997, 8.2)
      // (the exercise: common/bsdf/path_throughput.hpp; a NaN weight is not stopped here: it reaches
      // the film, which counts it)
      if (!update_throughput(s, &beta)) break;
      ray = spawn_ray(hit.hit, s.wi);
    }
    return L;
  }
};

}  // namespace ris::ch08
