// bidirectional: chapter 13's idea in one header. Bidirectional path tracing (Veach and Guibas
// 1994; Lafortune and Willems 1993; Veach 1997, ch. 10): the gathering solution (ch08-ch11, start
// at the camera) and the shooting solution (ch12, start at the lights) of the lecture's summary
// (slide 28) in one estimator, joined by multiple importance sampling (ch07, ch10).
//
// Per pixel sample, two random walks (subpaths.hpp): a camera subpath z_0 (the lens) z_1 z_2 ...
// and a light subpath y_0 (on a light) y_1 y_2 ..., each of at most --max-depth scattering events
// and ended early, optionally, by Russian roulette (common/roulette/roulette.hpp). Then every prefix pair
// is joined (connections.hpp): strategy (s, t) takes y_0 .. y_{s-1} and z_0 .. z_{t-1} and makes a
// path of n = s + t vertices, so a path of n vertices (n - 2 scattering events, at most K =
// --max-depth) can come from any of its n strategies s = 0 .. n - 1 (t = n - s >= 1):
//   s = 0   the camera walk hits an emitter            (path tracing, ch08)
//   s = 1   next-event estimation at z_{t-1}             (ch09; with s = 0 and MIS: ch10)
//   t = 1   y_{s-1} connected to the lens and splatted (light tracing, ch12)
//   else    y_{s-1} and z_{t-1} joined by a shadow ray  (the inner connections)
// Each strategy alone is an unbiased estimator of the paths it can make (all of them, where no
// delta lobe or delta light is in the way: "complete" strategies). Together each path would be
// counted n times, so strategy s gets the weight w_{s,t}(x) of the heuristic over the n densities
// with which the strategies make that path (strategy_weight.hpp: --heuristic balance, power,
// cutoff or maximum, computed from the ratios of consecutive densities, Veach's recursive form).
// The weights of a path sum to 1, so the sum over (s, t) of w C_{s,t} is unbiased:
//     I = sum_{n >= 2} sum_{s + t = n} w_{s,t} C_{s,t},      C_{s,t} = f(x) / p_{s,t}(x).
// Delta lobes (mirror, glass) and delta lights (point lights, POV light_source) are handled as in
// ch10 and ch12: a connection never ends on a delta vertex, and the strategies that are left
// share the path (a caustic seen directly, light -> glass -> floor -> camera, is left to the t = 1
// and t = 2 strategies that reach the floor from the light side; a mirror seen directly to s = 0
// and s = 1).
//
// The film: strategies with t >= 2 add to this pixel sample's pixel (the value returned to the
// render loop, averaged over the pixel's samples); t = 1 lands anywhere on the film and is
// splatted (Film::splat). Light paths are one per pixel sample, W H per pass, so the splat sum is
// scaled by W H / samples (film_image), as ch12 does; their MIS weights take the camera's density
// over the whole film (perspective_pdf_sa), so that one light path per pixel sample competes with
// one camera path per pixel sample (n_i = 1 for every strategy).
//
// With --strategy S,T only that strategy is rendered, unweighted (a complete one converges to the
// same image of paths of S + T vertices as the sum over its row's weighted strategies); with
// --strategies-out DIR every strategy's weighted and unweighted image is written as well (Veach
// 1997, Fig. 10.3; StrategyImages).
#pragma once

#include <cstdint>
#include <vector>

#include "chapters/13_bidirectional/connections.hpp"
#include "chapters/13_bidirectional/strategy_images.hpp"
#include "chapters/13_bidirectional/subpaths.hpp"
#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/film.hpp"
#include "common/image/filter.hpp"
#include "common/image/image.hpp"
#include "common/lights/lights.hpp"
#include "common/mis/mis.hpp"
#include "common/roulette/roulette.hpp"
#include "common/run/cli.hpp"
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

// The image of a film that holds a render loop's means (the t >= 2 strategies) and splats (t = 1)
// of `samples` pixel samples: mean + splat sums x W H / samples.
inline Image film_image(const Film& film, uint64_t samples) {
  Image image = film.mean_image();
  const double pixels = static_cast<double>(film.width()) * film.height();
  const Image splats = film.splat_image(samples > 0 ? pixels / static_cast<double>(samples) : 0.0);
  for (size_t i = 0; i < image.pixel_count(); ++i) image.pixels()[i] += splats.pixels()[i];
  return image;
}

// The render loop's sample function: one camera subpath and one light subpath per pixel sample,
// every strategy of every path they make, weighted. Splats go into `film` (the render loop's own
// film); with `images`, every strategy's contribution also into its own films.
class Bidirectional {
 public:
  // camera: the image, a lens point only with an aperture, a shutter time (and the camera then)
  // only when something moves (common/camera/camera_sample.hpp).
  Bidirectional(const World& world, const Lights& lights, const CameraRays& camera, const Options& o,
                Film* film, StrategyImages* images, int threads)
      : world_(world),
        options_(o),
        walks_{world, lights, o.roulette},
        connections_{world, lights, camera.width, camera.height, o.mis, !o.single()},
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
    const float time = shot.time;
    const Ray ray = generate_ray(cam, camera_.width, camera_.height, film_pos, shot.lens, time);

    // --- the two subpaths
    const Vertex* z = sc.camera.data();
    const Vertex* y = sc.light.data();
    const int nz = walks_.camera_walk(cam, ray, camera_vertices_, sc.camera.data(), s, &ctx.rays);
    const int ny = walks_.light_walk(time, light_vertices_, sc.light.data(), s, &ctx.rays);

    // --- every strategy (s, t) of n = s + t vertices, n - 2 <= K scattering events
    if (images_) images_->start(sc.image_values);
    Rgb L(0.0f);
    for (int t = 1; t <= nz; ++t) {
      for (int k = 0; k <= ny || (k == 1 && t >= 2);
           ++k) {  // k = s; s = 1, t >= 2 needs no light walk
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
        const Rgb weighted = c.value * c.weight;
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
  struct Scratch {
    std::vector<Vertex> camera, light;
    WeightScratch weights;
    StrategyValues image_values;
    Scratch(int camera_vertices, int light_vertices, int strategies)
        : camera(static_cast<size_t>(camera_vertices)),
          light(static_cast<size_t>(light_vertices)),
          weights(camera_vertices + light_vertices),
          image_values(strategies) {}
  };

  const World& world_;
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
