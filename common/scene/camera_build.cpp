#include "common/scene/camera_build.hpp"

#include <cmath>

namespace ris::sdl {

namespace {
DVec3 vec3(const CameraItem& item, double t) {
  Value v = evaluate(*item.value, t);
  if (v.size > 3) throw SceneError(item.pos, "camera " + item.keyword + " needs a 3-vector");
  v = v.promoted(3);
  return {v[0], v[1], v[2]};
}

double number(const CameraItem& item, double t) {
  Value v = evaluate(*item.value, t);
  if (!v.is_float()) throw SceneError(item.pos, "camera " + item.keyword + " needs a float");
  return v[0];
}

Vec3 to_float(const DVec3& v) { return Vec3(static_cast<float>(v.x), static_cast<float>(v.y), static_cast<float>(v.z)); }
}  // namespace

CameraDesc build_camera(const CameraSpec& spec, double t) {
  DVec3 location(0.0), direction(0, 0, 1), up(0, 1, 0), right(1.33, 0, 0), sky(0, 1, 0);
  std::optional<DVec3> look_at, focal_point;
  const CameraItem* look_at_item = nullptr;
  std::optional<double> angle;
  const CameraItem* angle_item = nullptr;
  double aperture = 0.0;
  int blur_samples = 0;
  for (const auto& item : spec.items) {
    const std::string& k = item.keyword;
    if (k == "location") location = vec3(item, t);
    else if (k == "direction") direction = vec3(item, t);
    else if (k == "up") up = vec3(item, t);
    else if (k == "right") right = vec3(item, t);
    else if (k == "sky") sky = vec3(item, t);
    else if (k == "look_at") look_at = vec3(item, t), look_at_item = &item;
    else if (k == "focal_point") focal_point = vec3(item, t);
    else if (k == "angle") angle = number(item, t), angle_item = &item;
    else if (k == "aperture") aperture = number(item, t);
    else if (k == "blur_samples") blur_samples = static_cast<int>(number(item, t));
  }
  if (glm::length(direction) == 0.0) throw SceneError(spec.pos, "camera direction is a zero vector");
  if (angle) {
    if (spec.orthographic)
      throw SceneError(angle_item->pos, "`angle` with an orthographic camera is not supported (give right and up)");
    if (!(*angle > 0.0 && *angle < 180.0)) throw SceneError(angle_item->pos, "camera angle must be in (0, 180) degrees");
    direction = glm::normalize(direction) * (glm::length(right) / (2.0 * std::tan(*angle * 3.14159265358979323846 / 360.0)));
  }
  if (look_at) {
    double handedness = glm::dot(glm::cross(up, direction), right);
    double dl = glm::length(direction), ul = glm::length(up), rl = glm::length(right);
    DVec3 d = *look_at - location;
    if (glm::length(d) == 0.0) throw SceneError(look_at_item->pos, "look_at is the camera location");
    d = glm::normalize(d);
    DVec3 r = glm::cross(sky, d);
    if (glm::length(r) == 0.0) throw SceneError(look_at_item->pos, "the view direction is parallel to sky");
    r = glm::normalize(r);
    DVec3 u = glm::cross(d, r);
    direction = d * dl;
    right = r * (handedness > 0.0 ? rl : -rl);
    up = u * ul;
  }
  double focal = focal_point ? glm::length(*focal_point - location) : glm::length(direction);
  DMat4 m = compose(spec.transforms, t);
  location = DVec3(m * glm::dvec4(location, 1.0));
  direction = DVec3(m * glm::dvec4(direction, 0.0));
  right = DVec3(m * glm::dvec4(right, 0.0));
  up = DVec3(m * glm::dvec4(up, 0.0));

  CameraDesc c;
  c.projection = spec.orthographic ? CameraDesc::Projection::Orthographic : CameraDesc::Projection::Perspective;
  c.location = to_float(location);
  c.direction = to_float(direction);
  c.right = to_float(right);
  c.up = to_float(up);
  c.aperture = static_cast<float>(aperture);
  c.focal_distance = static_cast<float>(focal);
  c.blur_samples = blur_samples;
  if (aperture < 0.0) throw SceneError(spec.pos, "camera aperture must not be negative");
  return c;
}

}  // namespace ris::sdl
