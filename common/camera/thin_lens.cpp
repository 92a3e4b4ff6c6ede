// thin_lens: the camera's lens (pbrt-v4 cameras.cpp, "Modify ray for depth of field"; POV-Ray's
// JitterCameraRay for the lens axes). The thin-lens ray is chapter 05's exercise; its idea is told
// in chapters/05_depth_of_field/thin_lens.hpp, and every chapter that simulates the lens builds its
// rays with it (generate_ray in camera.cpp).
#include <stdexcept>  // the student copy replaces the exercise by a throw

#include "common/camera/camera.hpp"
#include "common/sampling.hpp"

namespace ris {

Vec3 lens_point(const CameraDesc& cam, Vec2 lens_u) {
  if (!cam.has_lens()) return cam.location;
  // POV-Ray's lens axes (JitterCameraRay): X = normalize(up x direction), Y = direction x X.
  Vec3 ax = glm::normalize(glm::cross(cam.up, cam.direction));
  Vec3 ay = glm::normalize(glm::cross(cam.direction, ax));
  Vec2 disk = sample_concentric_disk(lens_u) * cam.lens_radius();
  return cam.location + disk.x * ax + disk.y * ay;
}

Ray thin_lens_ray(const CameraDesc& cam, int width, int height, Vec2 film_pos, Vec2 lens_u) {
  if (!cam.has_lens()) return camera_ray(cam, width, height, film_pos);
  Ray ray;
  // BEGIN EXERCISE ch05/thin_lens_ray
  // The pinhole ray d (through the lens centre) meets the plane of focus, perpendicular to the view
  // direction D at distance f_d, at p_focus = location + d f_d / (d . D/|D|). The ray from the lens
  // point l to p_focus sees p_focus whatever l is: the plane of focus is sharp.
  const Vec3 d = film_direction(cam, width, height, film_pos);
  const Vec3 view = glm::normalize(cam.direction);
  const Vec3 p_focus = cam.location + d * (cam.focal_distance / glm::dot(d, view));
  const Vec3 lens = lens_point(cam, lens_u);
  ray.origin = lens;
  ray.dir = glm::normalize(p_focus - lens);
  // END EXERCISE
  return ray;
}

}  // namespace ris
