// camera_sample: the one camera sample every chapter draws. A pixel sample's camera ray is built
// from a film position (the chapter's: its pixel filter), a lens point and a shutter time; this
// module draws the last two, each only when the scene calls for it and the chapter simulates it
// (DESIGN.md promise 3), places a moving camera where it is at that time, and builds the ray.
//
// The pieces are exercises: chapter 01's camera_ray (camera_ray.cpp), chapter 05's thin_lens_ray
// (thin_lens.cpp) and chapter 06's shutter_time (shutter_time.cpp); this module composes them.
//
// The measuring equation over the lens and the shutter (the lecture's slides 16, 19 and 21):
//     I_j = integral over shutter, lens and film of  W(x - c_j) L(x, l, t) dx dl dt,
// one lens point l uniform on the aperture (the Lens dimension, thin_lens.cpp's concentric map)
// and one time t uniform over the open shutter [0, 1] (the Time dimension: the shutter is a box in
// time, weight 1) per camera ray. The camera is the scene's at time t (Scene::camera_at_time: a
// camera whose placement goes through `clock` moves), and the ray carries t, so World intersects
// every moving shape where it is then.
//
// A chapter simulates only the effects of its own and earlier chapters (DESIGN.md "Chapters"): its
// main declares its chapter (CameraEffects::of_chapter), and a scene that calls for a later effect
// is rendered without it, with one warning each (ChapterRun::camera_rays): before chapter 05 an
// aperture is rendered as a pinhole, before chapter 06 a moving scene at shutter time 0 (the
// camera and every shape as they are at clock = 0). Neither sample dimension is drawn then.
#pragma once

#include <string>
#include <vector>

#include "common/camera/camera.hpp"
#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/sampler.hpp"
#include "common/scene/scene.hpp"

namespace ris {

// What a chapter simulates of the camera, where the scene calls for it.
struct CameraEffects {
  bool lens = true;     // depth of field: a lens point per ray when the camera has an aperture
  bool shutter = true;  // motion blur: a shutter time per ray when something moves

  // What chapter `chapter` simulates: the effects of that chapter and the earlier ones (the thin
  // lens is chapter 05's subject, the shutter chapter 06's).
  static constexpr CameraEffects of_chapter(int chapter) {
    return {.lens = chapter >= 5, .shutter = chapter >= 6};
  }
};

// The time of one camera ray, uniform over the open shutter [0, 1] (the Time dimension), and in
// *camera the scene's camera as it is at that time. Call it only when something moves. Chapter 06's
// exercise shutter_time (shutter_time.cpp).
float shutter_time(const Scene& scene, Sampler& sampler, CameraDesc* camera);

// One camera sample: the camera at the sample's time, its lens sample and its time.
struct CameraSample {
  CameraDesc camera;
  Vec2 lens{0.5f};    // in [0, 1)^2; the lens centre when no lens point is drawn
  float time = 0.0f;  // in [0, 1); 0 when no time is drawn
};

// The camera of a chapter's image: the film size, the camera at time 0, and which samples to draw.
struct CameraRays {
  const Scene* scene =
      nullptr;        // places a moving camera (camera_at_time); nullptr: `camera` always
  CameraDesc camera;  // at shutter time 0
  int width = 0, height = 0;
  bool lens = false;  // draw a lens point (the camera has an aperture and the chapter simulates it)
  bool shutter = false;  // draw a shutter time (something moves and the chapter simulates it)

  // The shutter time (shutter_time, when `shutter`) and the camera at that time, lens centred.
  // Light tracing (ch12) draws its own lens point for each connection.
  CameraSample at_shutter_time(Sampler& sampler) const;
  // at_shutter_time and a lens point (Lens dimension, when `lens`).
  CameraSample sample(Sampler& sampler) const;
  // The camera ray through continuous film position film_pos of sample(): generate_ray, a pinhole
  // ray unless the lens is simulated.
  Ray ray(Vec2 film_pos, Sampler& sampler) const;
};

// The camera rays of `scene` at width x height, simulating what `simulated` allows of what the
// scene calls for: a lens when its camera has an aperture, a shutter when something moves. Each
// effect the scene calls for and the chapter leaves out is described in *left_out (if given), as
// "the camera has an aperture ...".
CameraRays camera_rays(const Scene& scene, int width, int height, CameraEffects simulated = {},
                       std::vector<std::string>* left_out = nullptr);

// A camera that stands still over the shutter (tests, and scenes built in code): a lens point only
// when it has an aperture, no time.
CameraRays fixed_camera_rays(const CameraDesc& camera, int width, int height);

}  // namespace ris
