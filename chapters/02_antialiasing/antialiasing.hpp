// antialiasing: chapter 02's idea in one header. A pixel is an integral, not a point.
//
// The measuring equation (the lecture's slide 16): pixel j measures
//     I_j = integral over the film of  W(x - c_j) L(x) dx,
// with c_j the pixel centre, W the pixel (reconstruction) filter, integral W = 1, and L(x) the
// radiance arriving along the camera ray through film position x. Chapter 01 took W = the box over
// the pixel and one sample: every edge is a staircase of 0-or-1 pixels. Here the pixel integral is
// estimated with N samples, and the chapter varies the two things that decide its error:
//
// 1. Where the N film positions go (the sampler, common/sampler.hpp): independent uniform samples
//    ("random") give a mean whose RMSE falls as N^-1/2 for any integrand; jittered strata
//    ("stratified") and Owen-scrambled Sobol points ("sobol") spread them evenly, and for a pixel
//    crossed by an edge, where only the strata the edge passes through contribute variance (about
//    sqrt(N) of the N), the RMSE falls as N^-3/4 (Mitchell 1996, "Consequences of stratified
//    sampling in graphics"; Owen 1997 for scrambled nets). tests/test_ch02.cpp measures the slopes.
// 2. Which W (common/image/filter.hpp): box, tent (radius 1 pixel) or a truncated Gaussian
//    (sigma 1/2, radius 3 sigma). Wider filters blur slightly but suppress the aliasing of the
//    box. They are applied by filter importance sampling (Ernst et al. 2006): the film position is
//        x = c_j + d,  d ~ W,   and the estimate  W(d) L(x) / pdf_area(d) = L(x),
//    so every sample has weight 1 and the pixel value is the plain mean of its N samples.
//    Samples of neighbouring pixels overlap (the tent's footprint is 2 x 2 pixels) but each is
//    counted only by the pixel it was drawn for: no splatting, no weight normalisation.
//
// What the camera ray shows is kept trivial, because this chapter is about the pixel integral and
// not about light: L = rho |cos theta| + Le at the first hit (chapter 01's eye light for Lambertian
// albedo rho; theta between the shading normal and the ray, so that boxes stand out from the walls
// behind them), black where the ray misses. Mirrors and glass show only their diffuse albedo. The
// camera is the pinhole at shutter time 0 (no lens, no time sample: depth of field and motion blur
// are chapters 05 and 06; the program says so in a warning when the scene has them).
#pragma once

#include <cmath>

#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/world.hpp"

namespace ris::ch02 {

// The film position of one pixel sample of pixel (px, py): the pixel centre plus an offset drawn
// from the filter by the sampler's Pixel dimension (filter importance sampling, weight 1).
inline Vec2 film_position(int px, int py, FilterKind filter, Sampler& sampler) {
  return filter_film_position(filter, px, py, sampler.get_2d(SampleUse::Pixel));
}

// One pixel sample of the pixel integral: L at an FIS film position. `radiance` is any function
// of the film position (Vec2, ThreadContext&) -> Rgb: the scene below, or a 2D integrand in tests.
// The render loop (common/run/render.hpp) averages these samples per pixel: the estimate of I_j.
template <typename Radiance>
struct PixelIntegral {
  Radiance radiance;
  FilterKind filter = FilterKind::Box;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    return radiance(film_position(px, py, filter, ctx.sampler), ctx);
  }
};

// L(x) of the scene: the pinhole camera ray through film position x and its closest hit.
struct SceneRadiance {
  const World& world;
  CameraRays
      camera;  // a pinhole at time 0: camera_rays(scene, w, h, CameraEffects::of_chapter(2))

  Rgb operator()(Vec2 film_pos, ThreadContext& ctx) const {
    const Ray ray = camera.ray(film_pos, ctx.sampler);
    ++ctx.rays;
    SurfaceHit hit;
    if (!world.intersect(ray, &hit)) return Rgb(0.0f);  // POV-Ray's default background: black
    return eye_light_radiance(hit, ray.dir);
  }
};

using SceneAntialiaser = PixelIntegral<SceneRadiance>;

}  // namespace ris::ch02
