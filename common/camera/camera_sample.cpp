// camera_sample: the lens point and the shutter time of a camera ray, and the ray.
#include "common/camera/camera_sample.hpp"

namespace ris {

CameraSample CameraRays::at_shutter_time(Sampler& sampler) const {
  CameraSample c;
  c.camera = camera;
  if (shutter && scene) c.time = shutter_time(*scene, sampler, &c.camera);
  return c;
}

CameraSample CameraRays::sample(Sampler& sampler) const {
  CameraSample c = at_shutter_time(sampler);
  if (lens) c.lens = sampler.get_2d(SampleUse::Lens);
  return c;
}

Ray CameraRays::ray(Vec2 film_pos, Sampler& sampler) const {
  CameraSample c = sample(sampler);
  if (!lens) c.camera.aperture = 0.0f;  // the pinhole: the lens is not simulated
  return generate_ray(c.camera, width, height, film_pos, c.lens, c.time);
}

CameraRays camera_rays(const Scene& scene, int width, int height, CameraEffects simulated,
                       std::vector<std::string>* left_out) {
  CameraRays r;
  r.scene = &scene;
  r.camera = scene.camera;
  r.width = width;
  r.height = height;
  const bool aperture = scene.camera.has_lens(), moves = scene.effects.motion_blur;
  r.lens = aperture && simulated.lens;
  r.shutter = moves && simulated.shutter;
  if (left_out) {
    if (aperture && !simulated.lens)
      left_out->push_back(
          "the camera has an aperture (depth of field); this chapter renders it as a pinhole (the "
          "thin lens is chapter 05)");
    if (moves && !simulated.shutter)
      left_out->push_back(
          "the scene moves over the shutter (motion blur: a moving camera or shape); this chapter "
          "renders it at shutter time 0 (the shutter is chapter 06)");
  }
  return r;
}

CameraRays fixed_camera_rays(const CameraDesc& camera, int width, int height) {
  CameraRays r;
  r.camera = camera;
  r.width = width;
  r.height = height;
  r.lens = camera.has_lens();
  return r;
}

}  // namespace ris
