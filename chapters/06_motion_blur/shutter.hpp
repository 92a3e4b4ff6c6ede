// shutter: chapter 06's idea in one header. A camera with a shutter integrates over time.
//
// The measuring equation gains the time dimension (motion blur, the lecture's slide 21): with the
// shutter open over [0, 1] (POV-Ray's `clock`, DESIGN.md "Motion"), pixel j measures
//     I_j = integral over [0, 1] and the film (and the lens) of  W(x - c_j) L(x, l, t) dx dl dt,
// L(x, l, t) being the radiance the camera ray of time t sees in the scene as it is at time t
// (Cook, Porter and Carpenter 1984, distribution ray tracing: one time per ray). Each camera ray
// gets a time t uniform over the shutter from the sampler's Time dimension; the camera is evaluated
// at t (a moving camera), the ray carries t and World intersects every moving shape where it is at
// t. Every other chapter that simulates the shutter draws the same sample through the camera
// sample of common/camera/camera_sample.hpp (CameraRays), so chapters 07 on blur a moving camera
// and moving shapes as this one does (tests/test_moving_camera.cpp); the chapters before this one
// render a moving scene at shutter time 0.
//
// What it does to the image (docs/analytic-oracles.md § A.8): an emitter of width w sliding
// by D over the shutter covers each pixel for a fraction of the time, and the pixel's value is that
// time-averaged coverage; inside the swept band it is L w / D, and pixels it never reaches stay 0.
// A camera moving by -D over a static scene shows the same image as the scene moving by +D.
//
// Chapter 06 is everything distribution ray tracing has so far: the pixel filter of chapter 02
// (filter importance sampling, weight 1), the thin lens of chapter 05 when the camera has an
// aperture (common/camera's generate_ray: thin_lens_ray), and the shutter. Each is sampled only when the
// scene calls for it: a static scene draws no time, a pinhole camera no lens point, and costs no
// more than chapter 02 (bench/bench_effects.cpp). Shading is kept at chapter 02's first-hit eye
// light (rho |cos theta| + Le, black background); light transport arrives in chapters 03 and 10.
#pragma once

#include <cmath>

#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/scene/scene.hpp"
#include "common/world.hpp"

namespace ris::ch06 {

// The exercise shutter_time is the time of one camera ray, uniform over the open shutter [0, 1]
// (the sampler's Time dimension), and the camera as it is at that time (Scene::camera_at_time). It
// is in common/camera/shutter_time.cpp because every chapter that simulates the shutter draws its
// times with it (CameraRays::at_shutter_time); ShutterRadiance below draws one per camera ray.

// L(x, l, t) of the scene for a film position: a time only when something moves (shutter_time),
// then a lens point only when the camera has a lens (CameraRays::sample draws both).
struct ShutterRadiance {
  const World& world;
  CameraRays camera;  // camera_rays(scene, w, h): the lens and the shutter where the scene has them

  Rgb operator()(Vec2 film_pos, ThreadContext& ctx) const {
    const CameraSample c = camera.sample(ctx.sampler);  // shutter_time, then the lens point
    const Ray ray = generate_ray(c.camera, camera.width, camera.height, film_pos, c.lens, c.time);
    ++ctx.rays;
    SurfaceHit hit;
    if (!world.intersect(ray, &hit)) return Rgb(0.0f);
    return eye_light_radiance(hit, ray.dir);
  }
};

// One sample of pixel (px, py): a film position from the filter (Pixel dimension), then time and
// lens.
struct MotionBlur {
  ShutterRadiance radiance;
  FilterKind filter = FilterKind::Box;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    return radiance(filter_film_position(filter, px, py, ctx.sampler.get_2d(SampleUse::Pixel)),
                    ctx);
  }
};

}  // namespace ris::ch06
