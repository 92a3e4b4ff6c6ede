// bidirectional: chapter 13's idea in one header. Bidirectional path tracing (Veach and Guibas
// 1994; Lafortune and Willems 1993; Veach 1997, ch. 10): the gathering solution (ch08-ch11, start
// at the camera) and the shooting solution (ch12, start at the lights) of the lecture's summary
// (slide 28) in one estimator, joined by multiple importance sampling (ch07, ch10).
//
// The subpaths. Per pixel sample, two random walks (subpaths.hpp): a camera subpath z_0 (the lens)
// z_1 z_2 ... and a light subpath y_0 (on a light) y_1 y_2 ..., each of at most --max-depth
// scattering events and ended early, optionally, by Russian roulette (common/roulette/).
//
// The strategies (connections.hpp). Strategy (s, t) takes y_0 .. y_{s-1} and z_0 .. z_{t-1} and
// joins y_{s-1} to z_{t-1}: a path x_0 .. x_{n-1} of n = s + t vertices (x_0 = y_0 on the light,
// x_{n-1} = z_0 the lens), n - 2 <= K scattering events, so a path can come from n strategies:
//   s = 0   the camera walk hits an emitter            (path tracing, ch08)
//   s = 1   next-event estimation at z_{t-1}             (ch09; with s = 0 and MIS: ch10)
//   t = 1   y_{s-1} connected to the lens and splatted (light tracing, ch12)
//   else    y_{s-1} and z_{t-1} joined by a shadow ray  (new here)
// Each strategy alone is an unbiased estimator C_{s,t} = f(x) / p_{s,t}(x) of the paths it can
// make ("complete" where no delta lobe or delta light is in the way).
//
// The estimator. Together the strategies would count each path n times; the weights of a path's
// strategies sum to 1 (Veach 1997, 9.2.1), so
//     I = sum_{n >= 2} sum_{s + t = n} w_{s,t}(x) C_{s,t}(x)                       (Bidirectional)
//
// The weight (strategy_weight, the exercise). Strategy i makes x_0 .. x_{i-1} by the light walk
// and x_i .. x_{n-1} by the camera walk, with density per unit area at every vertex
//     p_i = p_L(x_0) ... p_L(x_{i-1})  p_E(x_i) ... p_E(x_{n-1}),
// p_L(x_j) made from x_{j-1} (and x_{j-2}), p_E(x_j) from x_{j+1} (and x_{j+2}), p_E(x_{n-1}) = 1
// (the lens point is the same factor in every strategy). The weight of strategy s is the heuristic
// (--heuristic balance, power, cutoff or maximum, common/mis/mis.hpp) of the n values n_i p_i with
// n_i = 1 (one light path per pixel sample covers the film as the camera paths do):
//     w_s = h(p_s; p_0, ..., p_{n-1}),     p_{i+1} / p_i = p_L(x_i) / p_E(x_i)
// h needs only the ratios p_i / p_s, which follow one vertex at a time: no long product over- or
// underflows. Strategy 1 on n >= 3 vertices is next-event estimation: its x_0 has the density of
// Lights::sample from x_1, p_L(x_0) times nee_over_emission (so strategies 0 and 1 weigh each other
// as ch10's BSDF hit and light sample do). A strategy that cannot make the path gets 0
// (strategy_possible): a join never ends on a delta vertex (left through a mirror or glass lobe, a
// point light, an orthographic camera), strategy 0 never hits a point light, and only lights that
// emit rays start a light walk (not POV-Ray's light_source). A delta lobe's Dirac is stored as
// 1 per steradian and converted to area like any density (kDeltaPdfSa, subpaths.hpp): it cancels
// in the ratios, its conversion to area does not. The densities are functions of the vertices'
// positions alone, so every strategy of a path evaluates the same numbers and the weights sum to 1
// to float rounding.
//
// The film: strategies with t >= 2 add to this pixel sample's pixel; t = 1 lands anywhere and is
// splatted (Film::splat; film_image scales the splats by W H / samples, strategy_images.hpp), and
// its density includes the camera's over the whole film (perspective_pdf_sa). --strategy S,T
// renders only (S, T), unweighted; --strategies-out writes every strategy's image (StrategyImages,
// Veach 1997, Fig. 10.3).
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>  // the exercise stub throws std::logic_error
#include <vector>

#include "chapters/13_bidirectional/connections.hpp"
#include "chapters/13_bidirectional/strategy_images.hpp"
#include "chapters/13_bidirectional/subpaths.hpp"
#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/film.hpp"
#include "common/image/filter.hpp"
#include "common/lights/lights.hpp"
#include "common/mis/mis.hpp"
#include "common/roulette/roulette.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/world.hpp"

namespace ris::ch13 {

inline constexpr int kDefaultMaxDepth = 32;     // as ch10: the references' depth
inline constexpr int kMaxDepthLimit = 1 << 10;  // the subpaths are arrays of K + 2 vertices

struct Options {
  int max_depth = kDefaultMaxDepth;  // K: at most K scattering events per path
  MisParams mis;
  // Albedo roulette by default: a pixel sample makes about s x t joins, so short subpaths pay
  // (README: 3x the efficiency of throughput roulette on the Cornell box).
  RouletteParams roulette{RouletteMode::Albedo, 0.3f, 0.01f, 1};
  int only_s = -1, only_t = -1;  // --strategy S,T: render only (S, T), unweighted
  bool single() const { return only_s >= 0; }
};

// Can strategy i (0 <= i < n) make the path at all?
inline bool strategy_possible(const PathDensities& path, int i) {
  if (i == 0) return path.light_hittable;
  if (path.delta[i - 1] || path.delta[i]) return false;
  if (i == 1 && path.n >= 3) return path.light_samplable;
  return path.light_emits;
}

// The MIS weight of strategy s (0 <= s < path.n) with the heuristic `mis`. ratio (double) and
// q (float) are scratch arrays of at least path.n entries.
inline float strategy_weight(const MisParams& mis, const PathDensities& path, int s, double* ratio,
                             float* q) {
  const int n = path.n;
  // BEGIN EXERCISE mis_weight
  // Task: fill ratio[i] = p_i / p_s for every strategy i < n, one vertex at a time from ratio[s] =
  // 1 (p_{i+1} / p_i = p_L(x_i) / p_E(x_i)), scale ratio[1] by nee_over_emission when n >= 3, put
  // q[i] = ratio[i] where strategy_possible and 0 elsewhere, and return the heuristic's weight of
  // s over the n values.
  ratio[s] = 1.0;
  for (int i = s + 1; i < n; ++i)
    ratio[i] = ratio[i - 1] * path.pdf_light[i - 1] / path.pdf_camera[i - 1];
  for (int i = s - 1; i >= 0; --i) ratio[i] = ratio[i + 1] * path.pdf_camera[i] / path.pdf_light[i];
  if (n >= 3) ratio[1] *= path.nee_over_emission;
  for (int i = 0; i < n; ++i)
    q[i] = strategy_possible(path, i) ? static_cast<float>(ratio[i]) : 0.0f;
  return mis_weight(mis, s, std::span<const float>(q, static_cast<size_t>(n)));
  // END EXERCISE
}

// The render loop's sample function, the estimator I: one camera subpath and one light subpath per
// pixel sample, every strategy (s, t) of every path they make, weighted. Splats go into `film`
// (the render loop's own film); with `images`, every strategy's contribution also into its own.
class Bidirectional {
 public:
  // camera: the image, a lens point only with an aperture, a shutter time (and the camera then)
  // only when something moves (common/camera/camera_sample.hpp).
  Bidirectional(const World& world, const Lights& lights, const CameraRays& camera,
                const Options& o, Film* film, StrategyImages* images, int threads)
      : options_(o),
        walks_{world, lights, o.roulette},
        connections_{world, lights, camera.width, camera.height, !o.single()},
        camera_(camera),
        film_(film),
        images_(images) {
    camera_vertices_ = o.single() ? o.only_t : o.max_depth + 2;  // z_0 .. z_{K+1}
    light_vertices_ =
        o.single() ? (o.only_t == 1 || o.only_s >= 2 ? o.only_s : 0) : o.max_depth + 1;
    for (int i = 0; i < threads; ++i)
      scratch_.emplace_back(camera_vertices_, light_vertices_, images ? images->count() : 0);
  }

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Scratch& sc = scratch_[static_cast<size_t>(ctx.thread_index)];
    Sampler& s = ctx.sampler;
    // The camera ray (box filter; the camera sample: the light subpath and every connection keep
    // its time and its camera).
    const Vec2 film_pos = filter_film_position(FilterKind::Box, px, py, s.get_2d(SampleUse::Pixel));
    const CameraSample shot = camera_.sample(s);
    const CameraDesc& cam = shot.camera;
    const Ray ray =
        generate_ray(cam, camera_.width, camera_.height, film_pos, shot.lens, shot.time);

    // --- the two subpaths
    const Vertex* z = sc.camera.data();
    const Vertex* y = sc.light.data();
    const int nz = walks_.camera_walk(cam, ray, camera_vertices_, sc.camera.data(), s, &ctx.rays);
    const int ny = walks_.light_walk(shot.time, light_vertices_, sc.light.data(), s, &ctx.rays);

    // --- every strategy (s, t) = (k, t) of n = k + t vertices, n - 2 <= K scattering events
    if (images_) images_->start(sc.image_values);
    Rgb L(0.0f);
    for (int t = 1; t <= nz; ++t) {
      for (int k = 0; k <= ny || (k == 1 && t >= 2); ++k) {  // k = 1, t >= 2: no light walk needed
        if (k + t < 2 || k + t - 2 > options_.max_depth) continue;
        if (options_.single() && (k != options_.only_s || t != options_.only_t)) continue;
        Contribution c;
        if (k == 0)
          c = connections_.emitter_hit(z, t, sc.weights);
        else if (t == 1)
          c = connections_.camera_hit(y, k, cam, s, &ctx.rays, sc.weights);
        else if (k == 1)
          c = connections_.light_sample(z, t, s, &ctx.rays, sc.weights);
        else
          c = connections_.join(y, k, z, t, &ctx.rays, sc.weights);
        if (carries_nothing(c.value)) continue;
        // w_{s,t} C_{s,t}
        const float w = options_.single()
                            ? 1.0f
                            : strategy_weight(options_.mis, c.path, k, sc.weights.ratio.data(),
                                              sc.weights.q.data());
        const Rgb weighted = c.value * w;
        if (t == 1)
          film_->splat(c.film, weighted);
        else
          L += weighted;
        if (images_) images_->add(sc.image_values, k, t, c.value, weighted, c.film);
      }
    }
    if (images_) images_->finish(sc.image_values, px, py);
    return L;
  }

 private:
  struct Scratch {  // one render thread's arrays
    std::vector<Vertex> camera, light;
    WeightScratch weights;
    StrategyValues image_values;
    Scratch(int camera_vertices, int light_vertices, int strategies)
        : camera(static_cast<size_t>(camera_vertices)),
          light(static_cast<size_t>(light_vertices)),
          weights(camera_vertices + light_vertices),
          image_values(strategies) {}
  };

  Options options_;
  Walks walks_;
  Connections connections_;
  CameraRays camera_;
  Film* film_;
  StrategyImages* images_;
  int camera_vertices_ = 0, light_vertices_ = 0;
  mutable std::vector<Scratch> scratch_;  // one per render thread, indexed by ctx.thread_index
};

}  // namespace ris::ch13
