// shutter_time: the time of a camera ray and the camera at that time, chapter 06's exercise. Its
// idea is told in chapters/06_motion_blur/shutter.hpp; every chapter that simulates the shutter
// draws its times with it (CameraRays::at_shutter_time in camera_sample.cpp).
#include <stdexcept>  // the student copy replaces the exercise by a throw

#include "common/camera/camera_sample.hpp"

namespace ris {

float shutter_time(const Scene& scene, Sampler& sampler, CameraDesc* camera) {
  float t = 0.0f;
  // BEGIN EXERCISE ch06/shutter_time
  // One uniform time per ray (the shutter is a box filter in time: weight 1 over [0, 1]); the
  // camera is placed where it is at that instant.
  t = sampler.get_1d(SampleUse::Time);
  *camera = scene.camera_at_time(t);
  // END EXERCISE
  return t;
}

}  // namespace ris
