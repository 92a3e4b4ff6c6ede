// camera_ray: POV-Ray's pinhole and orthographic camera ray (docs/povray-semantics.md § 5), chapter
// 01's exercise in two parts: the film offset and the ray of the projection. Its idea is told in
// chapters/01_ray_casting/ray_casting.hpp; every chapter's camera builds its rays with it
// (generate_ray in camera.cpp, thin_lens_ray from the film direction).
#include <stdexcept>  // the student copy replaces the exercise by a throw

#include "common/camera/camera.hpp"

namespace ris {

Vec3 film_offset(const CameraDesc& cam, int width, int height, Vec2 film_pos) {
  // BEGIN EXERCISE ch01/camera_ray-1
  // F = (u/W - 1/2) R + (1/2 - v/H) U: u to the right, v down (row 0 at the top of the image).
  const float fu = film_pos.x / static_cast<float>(width) - 0.5f;
  const float fv = 0.5f - film_pos.y / static_cast<float>(height);
  return fu * cam.right + fv * cam.up;
  // END EXERCISE
}

Ray camera_ray(const CameraDesc& cam, int width, int height, Vec2 film_pos) {
  const Vec3 film = film_offset(cam, width, height, film_pos);
  Ray ray;
  // BEGIN EXERCISE ch01/camera_ray-2
  // The ray of the camera's projection through the film offset: unit direction, time 0.
  if (cam.projection == CameraDesc::Projection::Orthographic) {
    ray.origin = cam.location + film;
    ray.dir = glm::normalize(cam.direction);
  } else {
    ray.origin = cam.location;
    ray.dir = glm::normalize(cam.direction + film);
  }
  ray.tmax = kInfinity;
  ray.time = 0.0f;
  // END EXERCISE
  return ray;
}

}  // namespace ris
