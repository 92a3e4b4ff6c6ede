// ch12's second way to measure a light path (--camera-connection lens-hit), beside the
// connections of light_tracing.hpp.
//
// Slide 28's other way to measure, "only when photons hit the measurement device": no
// connections; a light path counts where one of its segments crosses the
// thin lens's aperture, a disc of radius r = aperture/4 around the camera's location facing the
// scene, travelling toward the camera. The particle's power beta is then splatted with W_e
// alone: the particle estimate of the measurement integral of W_e L cos dw dA_lens is the sum of
// beta W_e over the crossings (Veach 1997, 4.A: particles distributed with density L cos per unit
// area and solid angle), with
//     W_e = d^2 / (A A_lens cos^4 theta)       (connect_to_camera's importance, normalised the same)
// The lens is a sensor, not a surface: a crossing particle flies on. Every segment counts, mirrors
// and glass included (a path light -> ... -> glass -> lens is measured), but a pinhole, of area 0,
// is never hit, and a lens is hit rarely: the same image, far noisier.

#pragma once

#include <cmath>

#include "common/camera/camera.hpp"
#include "common/math.hpp"
#include "common/ray.hpp"

namespace ris::ch12 {

// Where a ray segment, from ray.origin along ray.dir up to ray parameter t_end (its next hit, or
// infinity), crosses the plane through `point` with normal `normal` from the normal's side; false
// when it runs parallel to the plane, away from its front, or ends before it.
inline bool crosses_front(const Ray& ray, float t_end, const Vec3& point, const Vec3& normal,
                          Vec3* crossing) {
  const float toward = glm::dot(ray.dir, normal);
  if (!(toward < 0.0f)) return false;
  const float t = glm::dot(point - ray.origin, normal) / toward;
  if (!(t > 0.0f && t < t_end)) return false;
  *crossing = ray.origin + t * ray.dir;
  return true;
}

// A light path's segment through the lens (--camera-connection lens-hit): the film position of the
// thin-lens camera ray that retraces it, and the importance W_e (normalised over the whole film,
// like CameraConnection::weight: the splat goes to Film::splat_image(W H / light paths)).
struct LensHit {
  Vec2 film{0.0f};
  float importance = 0.0f;
};

// Does `ray` cross the lens, from the scene's side, before t_end? The crossing p
// must lie within the lens radius of the camera's location, in the lens plane (perpendicular to
// D, through the location), and the camera ray from p back along -ray.dir must land on the film.
inline bool hits_lens(const CameraDesc& cam, int width, int height, const Ray& ray, float t_end,
                      LensHit* hit) {
  if (!cam.has_lens()) return false;
  const Vec3 axis = glm::normalize(cam.direction);
  Vec3 p;
  if (!crosses_front(ray, t_end, cam.location, axis, &p)) return false;
  const Vec3 from_centre = p - cam.location;
  const float r = cam.lens_radius();
  if (!(glm::dot(from_centre, from_centre) <= r * r)) return false;
  const Vec3 travel = glm::normalize(ray.dir);
  if (!project_to_film_through_lens(cam, width, height, p, p - travel, &hit->film)) return false;
  const FilmPlane plane = film_plane(cam);
  const float cos_cam = -glm::dot(travel, plane.n);
  if (!(cos_cam > 0.0f)) return false;
  const float cos2 = cos_cam * cos_cam;
  hit->importance = plane.distance * plane.distance / (plane.area * kPi * r * r * cos2 * cos2);
  return std::isfinite(hit->importance) && hit->importance > 0.0f;
}

}  // namespace ris::ch12
