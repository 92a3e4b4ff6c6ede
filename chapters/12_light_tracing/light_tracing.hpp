// ch12 light tracing: the shooting solution (the lecture's slide 28, "Summary: Random Walk
// Methods"; docs/lecture-map.md). Path tracing *gathers*: it starts at the measuring device and
// measures where the path meets the lights. Light tracing *shoots*: it starts at the lights, "choose power per
// sample", propagates the light by the emission functions and the BSDFs, and measures "by
// connecting from hit point to measurement device ... at every hit point".
//
// The measurement of pixel j is I_j = integral of W_j(x -> cam) L(x -> cam) over the paths that
// end on the camera (Veach 1997, 4.A and 8.1). Light tracing estimates every I_j at once from one
// light path y0 y1 ... yk:
//   y0        a light chosen by power (or uniformly), a point by area, a cosine direction
//             (Lights::sample_emission): beta = Le |cos| / (pdf_area pdf_sa) is the power the
//             particle carries;
//   y_i       the next hit; its connection to a point on the lens adds to the pixel it lands in
//               beta f(y_i; w_cam <- w_in) |n_g . w_cam| W_e(p_lens, w) cos_cam / (d^2 p_lens)
//             (the camera's importance W_e: Veach 1997, 8.1; pbrt-v4 PerspectiveCamera::We/SampleWi);
//   continue  by sampling the adjoint BSDF (Transport::Importance: no 1/eta^2 at refraction, Veach
//             1997, 5.2) with Veach's correction for shading normals (1997, 5.3, eq. 5.19).
// The film is the sum of all splats divided by the number of light paths, per unit of the film's
// normalised importance: Film::splat_image(W H / paths) (see connect_to_camera's weight).
//
// What it cannot do: a connection needs a non-delta BSDF at y_i, and the camera is a point (or a
// lens), so a path that reaches the camera through a chain of perfect mirrors or glass
// (specular ... camera) is never counted: mirrors and glass seen directly are black. Caustics
// (light -> specular -> diffuse -> camera) are easy, the reverse of path tracing.
//
// The other way to measure, --camera-connection lens-hit (slide 28: "only when photons hit the
// measurement device"): a light path counts where it crosses the lens (lens_hit.hpp).

#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "chapters/12_light_tracing/lens_hit.hpp"
#include "common/bsdf/bsdf.hpp"
#include "common/camera/camera.hpp"
#include "common/camera/camera_connection.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/film.hpp"
#include "common/lights/emission.hpp"
#include "common/lights/lights.hpp"
#include "common/math.hpp"
#include "common/roulette/roulette_decision.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/scene/scene.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/offset.hpp"
#include "common/world.hpp"

namespace ris::ch12 {

// How a light path is measured (--camera-connection): every vertex connected to a lens point, or
// only the segments that hit the lens.
enum class CameraConnectionMode { Vertex, LensHit };

// Light paths are rouletted from this many scattering events on: survive with the path's throughput
// (beta over the emitted beta, its largest channel, at most 1), survivors weighted by 1/q, so the
// estimate stays unbiased (Arvo and Kirk 1990; roulette, the lecture's slide 13). Without it a
// closed room never ends. From 3 on, as in Ize's homework (docs/analytic-oracles.md § C.3), so that
// the first bounces, which carry most of the light, are never rouletted. It is not the most
// efficient start: 1 / (pixel variance over 8 seeds x rays) relative to 3, at 16 light paths per
// pixel, was 1.05 / 0.85 / 0.70 for a start at 1 / 5 / 8 on cornell_box (64x48), 1.12 / 0.76 for
// 1 / 5 in the furnace (32x24), and 1.00 / 1.00 on glass (64x48), each to about 2 %.
inline constexpr int kRouletteDepth = 3;

inline bool is_black(const Rgb& c) { return c.r == 0.0f && c.g == 0.0f && c.b == 0.0f; }

// The emitted particle of a light path: a light by the selection pmf, a point on it by area, a
// cosine direction (Lights::sample_emission), and for a closed emitter its side. False when there
// is nothing to emit.
inline bool sample_particle(const Lights& lights, Sampler& s, EmissionSample* e, bool* closed) {
  const float u_select = s.get_1d(SampleUse::LightSelect);
  const Vec2 u_pos = s.get_2d(SampleUse::Light), u_dir = s.get_2d(SampleUse::Light);
  if (!lights.sample_emission(u_select, u_pos, u_dir, e)) return false;
  *closed = is_closed(lights.light(e->light));
  if (*closed) choose_closed_side(s.get_1d(SampleUse::Other), e);
  return true;
}

// The particle's first ray: from its point, moved robustly off the emitter's surface (its rounding
// bound, light_point_error; a point light's position as it is), along its direction.
inline Ray particle_ray(const Lights& lights, const EmissionSample& e, float time) {
  Ray ray;
  ray.origin = e.delta_position ? e.p
                                : offset_ray_origin(e.p, light_point_error(lights.light(e.light), e.p), e.n, e.dir);
  ray.dir = e.dir;
  ray.tmax = kInfinity;
  ray.time = time;
  return ray;
}

// The light tracer as the render loop's sample function: each pixel sample traces ONE light path
// (its random numbers come from that pixel sample's sampler, so the image is a pure function of the
// seed) and splats every connection into `film`; it returns black, or NaN when the path carried a
// non-finite value (the render loop counts it; nothing of that path is splatted).
class LightTracer {
 public:
  // camera: the image, and a shutter time per path when something moves (at_shutter_time; DESIGN.md
  // promise 3). film: where the connections are splatted (the same film the render loop adds the
  // black samples to). max_depth: the most scattering events of a path (0: only emitters seen
  // directly). mode: connect every vertex to the camera, or count the segments that hit the lens.
  LightTracer(const World& world, const Lights& lights, const CameraRays& camera, int max_depth,
              Film* film, CameraConnectionMode mode = CameraConnectionMode::Vertex)
      : world_(world),
        lights_(lights),
        camera_(camera),
        width_(camera.width),
        height_(camera.height),
        max_depth_(max_depth),
        film_(film),
        lens_hits_(mode == CameraConnectionMode::LensHit) {}

  Rgb operator()(int, int, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    // The path's shutter time and the camera then; its lens points are drawn per connection.
    const CameraSample shot = camera_.at_shutter_time(s);
    const CameraDesc& cam = shot.camera;
    const float time = shot.time;
    // Lens samples only when the camera has an aperture.
    auto lens_sample = [&] { return cam.has_lens() ? s.get_2d(SampleUse::Lens) : Vec2(0.5f); };
    bool finite = true;
    auto splat = [&](Vec2 film_pos, const Rgb& value) {
      if (is_finite(value)) film_->splat(film_pos, value);
      else finite = false;
    };

    // --- The emitted particle: a light by the selection pmf, a point by area, a cosine direction.
    EmissionSample e;
    bool closed = false;
    if (!sample_particle(lights_, s, &e, &closed)) return Rgb(0.0f);

    // --- Depth 0: the emitter seen directly, y0 connected to the lens (density pdf_area of y0).
    if (!lens_hits_ && !e.delta_position && max_depth_ >= 0) {
      CameraConnection c;
      if (connect_to_camera(cam, width_, height_, e.p, lens_sample(), &c)) {
        const Rgb le = closed ? lights_.light(e.light).le : lights_.le(e.light, e.n, c.wi);
        const float cos_light = std::abs(glm::dot(e.n, c.wi));
        if (!is_black(le) && cos_light > 0.0f) {
          // From the lens toward y0, ending at y0 moved robustly off the emitter's surface toward
          // the lens (its rounding bound, light_point_error): far from the origin that bound
          // exceeds any fixed fraction of the segment, and the emitter would shadow itself.
          const Vec3 end = offset_ray_origin(e.p, light_point_error(lights_.light(e.light), e.p), e.n, c.p_lens - e.p);
          const Ray shadow = segment_ray(c.p_lens, end, time);
          ++ctx.rays;
          if (!world_.occluded(shadow)) splat(c.film, le * (cos_light * c.weight / e.pdf_area));
        }
      }
    }
    if (max_depth_ == 0 && !lens_hits_)
      return finite ? Rgb(0.0f) : Rgb(std::numeric_limits<float>::quiet_NaN());

    // --- Depth 1 and on: the particle's power, carried along its path.
    const Rgb beta0 = emitted_power(e);
    Rgb beta = beta0;
    Ray ray = particle_ray(lights_, e, time);

    // Lens hits measure the segment that leaves y_(depth-1), after depth - 1 scattering events,
    // so they trace one segment more: the one after the K-th scattering event.
    const int last_segment = lens_hits_ ? max_depth_ + 1 : max_depth_;
    for (int depth = 1; depth <= last_segment; ++depth) {
      if (!is_finite(beta)) return Rgb(std::numeric_limits<float>::quiet_NaN());
      SurfaceHit h;
      ++ctx.rays;
      const bool hit = world_.intersect(ray, &h);
      // --- Measure: the segment hits the lens ("only when photons hit the measurement device").
      // A point light seen directly is not counted, as by vertex connection and camera rays.
      LensHit lens;
      if (lens_hits_ && !(depth == 1 && e.delta_position) &&
          hits_lens(cam, width_, height_, ray, hit ? h.hit.t : kInfinity, &lens))
        splat(lens.film, beta * lens.importance);
      if (!hit || depth > max_depth_) break;
      const Vec3 w_in = -glm::normalize(ray.dir);  // toward the previous vertex (the light side)
      const Vec3& ng = h.hit.ng;

      // --- Arrival: the adjoint's shading-normal factor |n_s . w_in| / |n_g . w_in| (Veach 5.3).
      const float cos_ng_in = std::abs(glm::dot(ng, w_in));
      if (!(cos_ng_in > 0.0f)) break;
      beta *= std::abs(glm::dot(h.ns, w_in)) / cos_ng_in;
      const Bsdf bsdf(*h.material, h.ns, ng);

      // --- Measure: connect this vertex to the camera ("at every hit point", slide 28).
      if (!lens_hits_ && bsdf.has_non_delta()) {
        CameraConnection c;
        if (connect_to_camera(cam, width_, height_, h.hit.p, lens_sample(), &c)) {
          const Rgb f = bsdf.eval(c.wi, w_in);  // radiance toward the camera from light along -w_in
          if (!is_black(f)) {
            ++ctx.rays;
            if (!world_.occluded(spawn_ray_to(h.hit, c.p_lens)))
              splat(c.film, beta * f * (std::abs(glm::dot(ng, c.wi)) * c.weight));
          }
        }
      }
      if (depth == max_depth_ && !lens_hits_) break;

      // --- Russian roulette by throughput (the decision is chapter 11's play_roulette).
      if (depth >= kRouletteDepth) {
        float q = 0.0f;
        for (int k = 0; k < 3; ++k)
          if (beta0[k] > 0.0f) q = std::max(q, beta[k] / beta0[k]);
        q = std::min(q, 1.0f);
        if (!play_roulette(q, s.get_1d(SampleUse::Roulette), &beta)) break;
      }

      // --- Propagate: sample the adjoint BSDF, with the outgoing half of Veach's correction
      // |n_g . w_out| / |n_s . w_out| (the weight carries f |n_s . w_out| / pdf).
      const Vec2 u = s.get_2d(SampleUse::Bsdf);
      const float u_lobe = s.get_1d(SampleUse::Bsdf);
      BsdfSample bs;
      if (!bsdf.sample(w_in, u, u_lobe, Transport::Importance, &bs)) break;
      const float cos_ns_out = std::abs(glm::dot(h.ns, bs.wi));
      if (!(cos_ns_out > 0.0f)) break;
      beta *= bs.weight * (std::abs(glm::dot(ng, bs.wi)) / cos_ns_out);
      if (is_black(beta)) break;
      ray = spawn_ray(h.hit, bs.wi);
    }
    return finite ? Rgb(0.0f) : Rgb(std::numeric_limits<float>::quiet_NaN());
  }

 private:
  const World& world_;
  const Lights& lights_;
  CameraRays camera_;
  int width_, height_, max_depth_;
  Film* film_;
  bool lens_hits_;
};

// The light-traced image: the splat sums over the light paths traced (one per pixel sample).
inline Image light_tracing_image(const Film& film, uint64_t light_paths) {
  const double pixels = static_cast<double>(film.width()) * film.height();
  return film.splat_image(light_paths > 0 ? pixels / static_cast<double>(light_paths) : 0.0);
}

}  // namespace ris::ch12
