// glossy: chapter 04's idea in one header. Light reflected by a glossy surface, estimated by
// sampling directions from the BSDF (glossy reflection in distribution ray tracing, the lecture's
// slides 17-18).
//
// The reflected radiance at x toward the camera (the rendering equation, one bounce):
//     L_r(x, wo) = integral over the hemisphere of  f(wo, wi) Le(x <- wi) |cos theta_i| dwi,
// with f the modified Phong lobe f = Ks (n + 2)/(2 pi) cos^n(alpha), alpha the angle between wi and
// the mirror direction of wo (Lafortune and Willems 1994), plus Lambert's albedo / pi. Its Monte
// Carlo estimate with N directions wi_k drawn from a pdf p (Veach 1997, 2.4 and 9.1):
//     L_r ~ (1/N) sum_k  f(wo, wi_k) Le(wi_k) |cos theta_k| / p(wi_k).
// Every p that is > 0 wherever f |cos| is gives the right mean; the chapter compares three:
//   lobe     the Bsdf's own sample(): cos alpha = u^(1/(n+1)) about the mirror direction (and the
//            cosine lobe for the diffuse part, chosen by lobe weight). The weight f |cos| / p is
//            (n+2)/(n+1) |cos theta_i| for a pure Phong lobe, so the sharper the lobe, the bigger
//            the gain. Samples that land below the horizon have weight 0 (docs/analytic-oracles.md
//            § A.9: 19 % of them at n = 100 and 85 degrees): this loss is what makes A(theta_o) <
//            Ks.
//   cosine   p = cos theta / pi over the hemisphere on wo's side: exact for Lambert, poor for a
//            lobe that is narrower than the cosine.
//   uniform  p = 1 / (2 pi): the naive baseline.
// Each sampled ray is traced to the closest surface and picks up the emission Le seen there (area
// lights and emissive surfaces). Delta lights (point lights, POV-Ray area_light grids) cannot be
// hit by a BSDF ray and stay dark here: chapter 07 adds light sampling and combines the two by MIS.
// A sampled ray that hits a non-emitting surface contributes 0: one bounce, no interreflection.
//
// Perfect mirrors and glass are delta lobes: no pdf over directions can sample them, so the camera
// path follows them instead. At every vertex the non-delta lobes are estimated as above and the
// delta part (Bsdf::sample of the material's mirror/glass lobes only, reflect or refract chosen by
// Fresnel) continues the camera ray, up to kMaxMirrorBounces delta bounces, so emitters and glossy
// surfaces seen in mirrors appear. A chain longer than that ends black.
//
// Cook's distribution ray tracing continues every sampled ray (--branch N, BranchingRadiance
// below): at every vertex with a non-delta lobe it traces N directions and estimates the light
// arriving along each the same way, recursively, up to K scattering events (--max-depth K):
//     L(x, wo) ~ Le(x, wo) + (1/N) sum_k  f(wo, wi_k) |cos theta_k| / p(wi_k)  L(y_k, -wi_k),
// with L(y_k, -wi_k) again such an estimate, and only Le at the K-th vertex. Its expected value
// is the same for every N (each level is an unbiased estimate of its integral: the K-truncated
// Neumann series, BSDF sampling only), but a camera ray whose every sample hits a surface casts
// 1 + N + N^2 + ... + N^K rays, most of them at the deepest vertices, which carry the least light
// (a path of k bounces carries at most albedo^k). This is the combinatoric explosion of the
// lecture's slide 23 ("deeper rays contribute less: more work for less value"): at equal time
// branch 1, path tracing (Kajiya 1986, slide 24), spends the rays on more pixel samples instead,
// which reduce the variance of every level at once, the pixel's and the first hit's included.
#pragma once

#include <optional>
#include <string>

#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/delta_step.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/sampling.hpp"
#include "common/world.hpp"

namespace ris::ch04 {

enum class BsdfSampling { Lobe, Cosine, Uniform };

inline std::optional<BsdfSampling> parse_bsdf_sampling(const std::string& name) {
  if (name == "lobe") return BsdfSampling::Lobe;
  if (name == "cosine") return BsdfSampling::Cosine;
  if (name == "uniform") return BsdfSampling::Uniform;
  return std::nullopt;
}

// Delta bounces the camera path follows (mirror in mirror, or into and out of a glass sphere).
inline constexpr int kMaxMirrorBounces = 8;

// The material split into the lobes sampled by the chosen strategy (Lambert and Phong) and the
// delta lobes the camera path follows (mirror, glass): smooth_lobes and delta_lobes
// (common/bsdf/bsdf.hpp); the two parts add up to the whole.

struct DirectionSample {
  Vec3 wi{0.0f};
  Rgb weight{0.0f};  // f |cos theta_i| / pdf_sa
};

// One direction of the chosen strategy at a vertex with outgoing direction wo; n_side is the
// shading normal turned to wo's side of the geometric normal. False when the sample carries
// nothing (below the horizon, or pdf 0).
inline bool sample_direction(BsdfSampling strategy, const Bsdf& bsdf, const Vec3& wo,
                             const Vec3& n_side, Vec2 u, float u_lobe, DirectionSample* d) {
  if (strategy == BsdfSampling::Lobe) {
    BsdfSample s;
    if (!bsdf.sample(wo, u, u_lobe, Transport::Radiance, &s) || s.delta || !(s.pdf_sa > 0))
      return false;
    d->wi = s.wi;
    d->weight = s.weight;
    return true;
  }
  const bool cosine = strategy == BsdfSampling::Cosine;
  const Vec3 local = cosine ? sample_cosine_hemisphere(u) : sample_uniform_hemisphere(u);
  const float pdf_sa = cosine ? pdf_sa_cosine_hemisphere(local.z) : pdf_sa_uniform_hemisphere();
  if (!(pdf_sa > 0)) return false;
  d->wi = Frame(n_side).to_world(local);
  d->weight = bsdf.eval(wo, d->wi) * (bsdf.abs_cos(d->wi) / pdf_sa);
  return true;
}

// The BSDF-sampled estimate of the light reflected at `hit` toward wo (unit), with n samples:
// (1/n) sum_k weight_k L_k, where L_k = arriving(ray_k) is the radiance that the ray leaving the
// hit along wi_k brings back, counting the rays it traces: the emission of the first surface it
// hits (one bounce: GlossyRadiance), or Cook's estimate continued from there (BranchingRadiance).
// bsdf holds the non-delta lobes.
template <typename Arriving>
Rgb bsdf_sampling_estimate(const SurfaceHit& hit, const Bsdf& bsdf, const Vec3& wo,
                           BsdfSampling strategy, int n, ThreadContext& ctx,
                           const Arriving& arriving) {
  // BEGIN EXERCISE bsdf_sampling_estimate
  // For k = 1..n: draw a direction with sample_direction (2D and 1D sample of SampleUse::Bsdf),
  // and add weight times what arriving() brings back along spawn_ray from the hit; return the
  // mean.
  const Vec3 n_side = glm::dot(wo, hit.hit.ng) >= 0.0f ? hit.ns : -hit.ns;
  Rgb sum(0.0f);
  for (int k = 0; k < n; ++k) {
    const Vec2 u = ctx.sampler.get_2d(SampleUse::Bsdf);
    const float u_lobe = ctx.sampler.get_1d(SampleUse::Bsdf);
    DirectionSample d;
    if (!sample_direction(strategy, bsdf, wo, n_side, u, u_lobe, &d)) continue;
    if (max_component(d.weight) <= 0.0f) continue;
    sum += d.weight * arriving(spawn_ray(hit.hit, d.wi));
  }
  return sum / static_cast<float>(n);
  // END EXERCISE
}

// The chapter's pixel sample: the camera ray (box filter; the pinhole at shutter time 0, depth of
// field and motion blur being chapters 05 and 06: CameraEffects::of_chapter(4)), then emission +
// BSDF-sampled reflection at every vertex of the delta chain.
struct GlossyRadiance {
  const World& world;
  CameraRays camera;  // a pinhole at time 0: camera_rays(scene, w, h, CameraEffects::of_chapter(4))
  BsdfSampling strategy = BsdfSampling::Lobe;
  int bsdf_samples = 1;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    const Vec2 film =
        filter_film_position(FilterKind::Box, px, py, ctx.sampler.get_2d(SampleUse::Pixel));
    return radiance(camera.ray(film, ctx.sampler), ctx);
  }

  // The emission of the first surface along r (black on a miss); one ray.
  Rgb emission_seen(const Ray& r, ThreadContext& ctx) const {
    ++ctx.rays;
    SurfaceHit seen;
    return world.intersect(r, &seen) ? emitted_radiance(seen) : Rgb(0.0f);
  }

  Rgb radiance(Ray ray, ThreadContext& ctx) const {
    Rgb L(0.0f), throughput(1.0f);
    for (int bounce = 0; bounce <= kMaxMirrorBounces; ++bounce) {
      ++ctx.rays;
      SurfaceHit hit;
      if (!world.intersect(ray, &hit)) break;  // POV-Ray's default background: black
      const Vec3 wo = -glm::normalize(ray.dir);
      L += throughput * emitted_radiance(hit);
      const Material& m = *hit.material;
      const Bsdf reflect(smooth_lobes(m), hit.ns, hit.hit.ng);
      if (reflect.has_non_delta())
        L += throughput *
             bsdf_sampling_estimate(hit, reflect, wo, strategy, bsdf_samples, ctx,
                                    [&](const Ray& r) { return emission_seen(r, ctx); });
      if (!m.is_specular()) break;
      Rgb weight;
      if (!sample_delta_step(hit, wo, ctx.sampler, &weight, &ray)) break;
      throughput *= weight;
      if (max_component(throughput) <= 0.0f) break;
    }
    return L;
  }
};

// Cook's recursive estimator, distribution ray tracing and its combinatoric explosion (slide 23):
// N BSDF directions at every vertex with a non-delta lobe, each traced and continued, one
// direction for the delta lobes (a mirror reflects one ray; glass reflects or refracts, chosen by
// Fresnel), up to max_depth scattering events (DESIGN.md's depth convention: 0 shows the emitters
// seen directly). branch = 1 is a path tracer with BSDF sampling only, bounded at max_depth.
struct BranchingRadiance {
  const World& world;
  CameraRays camera;
  BsdfSampling strategy = BsdfSampling::Lobe;
  int branch = 1;     // N: directions per non-delta vertex
  int max_depth = 3;  // K: scattering events at most

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    const Vec2 film =
        filter_film_position(FilterKind::Box, px, py, ctx.sampler.get_2d(SampleUse::Pixel));
    return radiance(camera.ray(film, ctx.sampler), 0, ctx);
  }

  // The radiance arriving along ray, after `depth` scattering events on the way from the camera.
  Rgb radiance(const Ray& ray, int depth, ThreadContext& ctx) const {
    ++ctx.rays;
    SurfaceHit hit;
    if (!world.intersect(ray, &hit)) return Rgb(0.0f);  // POV-Ray's default background: black
    Rgb L = emitted_radiance(hit);
    if (depth == max_depth) return L;
    const Vec3 wo = -glm::normalize(ray.dir);
    const Material& m = *hit.material;
    const Bsdf smooth(smooth_lobes(m), hit.ns, hit.hit.ng);
    if (smooth.has_non_delta())
      L += bsdf_sampling_estimate(hit, smooth, wo, strategy, branch, ctx,
                                  [&](const Ray& r) { return radiance(r, depth + 1, ctx); });
    Rgb weight;
    Ray next;
    if (m.is_specular() && sample_delta_step(hit, wo, ctx.sampler, &weight, &next) &&
        max_component(weight) > 0.0f)
      L += weight * radiance(next, depth + 1, ctx);
    return L;
  }
};

// The rays one camera ray casts when every direction is sampled and hits a surface (a closed
// scene of non-delta materials): 1 + N + N^2 + ... + N^K.
inline double branching_rays(int branch, int max_depth) {
  double rays = 0, level = 1;
  for (int k = 0; k <= max_depth; ++k, level *= branch) rays += level;
  return rays;
}

}  // namespace ris::ch04
