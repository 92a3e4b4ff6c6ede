// camera_sample: the one camera sample every chapter draws. A pixel sample's camera ray is built
// from a film position (the chapter's: its pixel filter), a lens point and a shutter time; this
// module draws the last two, each only when the scene calls for it and the chapter simulates it
// (DESIGN.md promise 3), places a moving camera where it is at that time, and builds the ray.
//
// Chapters 01, 05 and 06 derive their own piece of it as an exercise (camera_ray, thin_lens_ray,
// shutter_time) and build their rays with it; this is the reference every other chapter uses.
//
// The measuring equation over the lens and the shutter (the lecture's slides 16, 19 and 21):
//     I_j = integral over shutter, lens and film of  W(x - c_j) L(x, l, t) dx dl dt,
// one lens point l uniform on the aperture (the Lens dimension, common/camera/camera.hpp's concentric
// map) and one time t uniform over the open shutter [0, 1] (the Time dimension: the shutter is a
// box in time, weight 1) per camera ray. The camera is the scene's at time t
// (Scene::camera_at_time: a camera whose placement goes through `clock` moves), and the ray carries
// t, so World intersects every moving shape where it is then. Chapters 01 and 02 leave out the lens
// and the shutter, chapter 05 the shutter (their subjects come later): ChapterRun::camera_rays says
// so in a warning.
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
};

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

  // The shutter time (Time dimension, when `shutter`) and the camera at that time, lens centred.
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
