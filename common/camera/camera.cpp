// camera: ray generation and its inverse for POV-Ray's perspective, orthographic and thin-lens
// cameras (docs/povray-semantics.md § 5; pbrt-v4 cameras.cpp for the thin lens and We).
#include "common/camera/camera.hpp"

#include <cmath>
#include <stdexcept>

namespace ris {

namespace {

// Solves q = s D + a R + b U (Cramer's rule, in double: the vectors need not be orthogonal).
// False when D, R, U are degenerate.
bool solve_film_basis(const CameraDesc& cam, const DVec3& q, double* s, double* a, double* b) {
  DVec3 d(cam.direction), r(cam.right), u(cam.up);
  double det = glm::dot(d, glm::cross(r, u));
  if (!(std::abs(det) > 0.0) || !std::isfinite(det)) return false;
  *s = glm::dot(q, glm::cross(r, u)) / det;
  *a = glm::dot(d, glm::cross(q, u)) / det;
  *b = glm::dot(d, glm::cross(r, q)) / det;
  return true;
}

// Film position from the film-plane coordinates fu = u/W - 0.5, fv = 0.5 - v/H; false outside.
bool to_film(double fu, double fv, int width, int height, Vec2* film_pos) {
  double u = (fu + 0.5) * width;
  double v = (0.5 - fv) * height;
  if (!(u >= 0.0 && u < width && v >= 0.0 && v < height)) return false;
  *film_pos = Vec2(static_cast<float>(u), static_cast<float>(v));
  return true;
}

}  // namespace

FilmPlane film_plane(const CameraDesc& cam) {
  const Vec3 c = glm::cross(cam.right, cam.up);
  FilmPlane f;
  f.area = glm::length(c);
  f.n = c / f.area;
  if (glm::dot(f.n, cam.direction) < 0.0f) f.n = -f.n;
  f.distance = glm::dot(cam.direction, f.n);
  return f;
}

float perspective_pdf_sa(const FilmPlane& plane, const Vec3& unit_dir) {
  const float cos_theta = glm::dot(unit_dir, plane.n);
  if (!(cos_theta > 0.0f)) return 0.0f;
  return plane.distance * plane.distance / (plane.area * cos_theta * cos_theta * cos_theta);
}

CameraDesc make_look_at_camera(const Vec3& location, const Vec3& look_at, const Vec3& sky,
                               float angle_deg, float aspect) {
  Vec3 forward = look_at - location;
  Vec3 side = glm::cross(sky, forward);
  if (!(glm::length(forward) > 0.0f) || !(glm::length(side) > 0.0f) || !(angle_deg > 0.0f) ||
      !(angle_deg < 180.0f) || !(aspect > 0.0f)) {
    throw std::invalid_argument(
        "make_look_at_camera: look_at must differ from location, sky must not be parallel to the "
        "view, 0 < angle < 180 and aspect > 0");
  }
  CameraDesc cam;
  cam.location = location;
  Vec3 d = glm::normalize(forward);
  Vec3 r = glm::normalize(side);
  cam.direction = d * (aspect / (2.0f * std::tan(angle_deg * kPi / 360.0f)));
  cam.right = r * aspect;
  cam.up = glm::cross(d, r);
  cam.focal_distance = glm::length(cam.direction);
  return cam;
}

CameraDesc make_orthographic_camera(const Vec3& location, const Vec3& direction, const Vec3& right,
                                    const Vec3& up) {
  CameraDesc cam;
  cam.projection = CameraDesc::Projection::Orthographic;
  cam.location = location;
  cam.direction = direction;
  cam.right = right;
  cam.up = up;
  cam.focal_distance = glm::length(direction);
  return cam;
}

Vec3 film_direction(const CameraDesc& cam, int width, int height, Vec2 film_pos) {
  if (cam.projection == CameraDesc::Projection::Orthographic) return cam.direction;
  return cam.direction + film_offset(cam, width, height, film_pos);
}

Ray generate_ray(const CameraDesc& cam, int width, int height, Vec2 film_pos, Vec2 lens_u, float time) {
  Ray ray = cam.has_lens() ? thin_lens_ray(cam, width, height, film_pos, lens_u)
                           : camera_ray(cam, width, height, film_pos);
  ray.time = time;
  return ray;
}

bool project_to_film(const CameraDesc& cam, int width, int height, const Vec3& world_point,
                     Vec2* film_pos) {
  double s = 0.0, a = 0.0, b = 0.0;
  DVec3 q = DVec3(world_point) - DVec3(cam.location);
  if (!solve_film_basis(cam, q, &s, &a, &b) || !(s > 0.0)) return false;
  if (cam.projection == CameraDesc::Projection::Orthographic) return to_film(a, b, width, height, film_pos);
  // q = s (D + fu R + fv U): the pinhole ray through the film point (fu, fv), scaled by s > 0.
  return to_film(a / s, b / s, width, height, film_pos);
}

bool project_to_film_through_lens(const CameraDesc& cam, int width, int height,
                                  const Vec3& lens_pos, const Vec3& world_point, Vec2* film_pos) {
  if (!cam.has_lens()) return project_to_film(cam, width, height, world_point, film_pos);
  // The lens lies in the plane through `location` perpendicular to D, the focal plane at
  // focal_distance along D; the ray from lens_pos towards world_point crosses it at p_focus.
  Vec3 axis = glm::normalize(cam.direction);
  Vec3 w = world_point - lens_pos;
  float along = glm::dot(w, axis);
  if (!(along > 0.0f)) return false;
  Vec3 p_focus = lens_pos + w * (cam.focal_distance / along);
  return project_to_film(cam, width, height, p_focus, film_pos);
}

float pinhole_importance(const CameraDesc& cam, int width, int height, const Vec3& dir) {
  if (cam.projection != CameraDesc::Projection::Perspective || cam.has_lens()) return 0.0f;
  Vec2 film;
  if (!project_to_film(cam, width, height, cam.location + dir, &film)) return 0.0f;
  FilmPlane plane = film_plane(cam);
  float cos_theta = glm::dot(glm::normalize(dir), plane.n);
  if (!(cos_theta > 0.0f)) return 0.0f;
  float cos2 = cos_theta * cos_theta;
  return plane.distance * plane.distance / (plane.area * cos2 * cos2);
}

float pinhole_pdf_sa(const CameraDesc& cam, int width, int height, const Vec3& dir) {
  float we = pinhole_importance(cam, width, height, dir);
  if (we == 0.0f) return 0.0f;
  return we * glm::dot(glm::normalize(dir), film_plane(cam).n);
}

}  // namespace ris
