// thin_lens: chapter 05's idea in one header. A camera with an aperture integrates over its lens.
//
// The measuring equation gains a dimension (the thin lens, the lecture's slide 19): pixel j
// measures
//     I_j = integral over the film and the lens of  W(x - c_j) L(x, l) dx dl / A_lens,
// where L(x, l) is the radiance along the ray from lens point l towards the point the pinhole ray
// through film position x meets on the plane of focus (pbrt-v4 cameras.cpp, "Modify ray for depth
// of field"; Cook, Porter and Carpenter 1984, distribution ray tracing). The lens point is uniform
// on a disc of radius r = aperture / 4 (POV-Ray's `aperture` a, measured: DESIGN.md), drawn with
// the concentric map of Shirley and Chiu 1997 from the sampler's Lens dimension.
//
// What it does to the image (docs/analytic-oracles.md § A.7): every point of the plane of
// focus, at distance f_d = |focal_point - location| along the view direction, is sharp (all lens
// rays through it come from one film point). A point at depth z spreads into a uniform disc, the
// circle of confusion, of radius
//     R = r |z - f_d| / (z f_d)                        in film units (image plane at distance 1),
//     R_px = R (H / 2) / tan(fov_y / 2)                in pixels,
// and keeps its flux: the lens only redistributes the light of the point over the disc.
//
// The pixel filter is chapter 02's (filter importance sampling, weight 1 per sample). Shading is
// kept trivial so the image is about the lens: L = rho |cos theta| + Le at the first hit, black on
// a miss (chapter 02's eye light). Light transport arrives in chapters 03 and 10.
//
// Simulate only what the scene asks for: without an aperture (or with `aperture 0`) the lens
// dimension is never drawn and the ray is the pinhole ray, bit for bit.
#pragma once

#include <cmath>

#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/world.hpp"

namespace ris::ch05 {

// The exercise thin_lens_ray is the thin-lens camera ray through film position film_pos (continuous
// pixel coordinates) from lens sample lens_u in [0,1)^2: the pinhole ray through the lens centre
// (film_direction, chapter 01's camera) meets the plane of focus in p_focus, and the ray runs from
// the lens point (lens_point: the concentric map above) to p_focus. It is in
// common/camera/thin_lens.cpp because every chapter that simulates the lens builds its rays with
// it (common/camera/camera.cpp's generate_ray); LensRadiance below calls it.

// L(x, l) of the scene, given the film position; draws the lens sample only when the camera has a
// lens (CameraRays::sample; no shutter time: motion blur is chapter 06). Tests call it with their
// own film positions.
struct LensRadiance {
  const World& world;
  CameraRays camera;  // the lens where the camera has one, no shutter: CameraEffects::of_chapter(5)

  Rgb operator()(Vec2 film_pos, ThreadContext& ctx) const {
    const CameraSample c = camera.sample(ctx.sampler);
    const Ray ray = thin_lens_ray(c.camera, camera.width, camera.height, film_pos, c.lens);
    ++ctx.rays;
    SurfaceHit hit;
    if (!world.intersect(ray, &hit)) return Rgb(0.0f);
    return eye_light_radiance(hit, ray.dir);
  }
};

// One sample of pixel (px, py): a film position from the filter (Pixel dimension), then the lens.
struct DepthOfField {
  LensRadiance radiance;
  FilterKind filter = FilterKind::Box;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    return radiance(filter_film_position(filter, px, py, ctx.sampler.get_2d(SampleUse::Pixel)),
                    ctx);
  }
};

}  // namespace ris::ch05
