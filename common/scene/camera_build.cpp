#include "common/scene/camera_build.hpp"

#include <cmath>

#include "common/scene/narrow.hpp"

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

Vec3 to_float(const DVec3& v, const char* what) { return narrow3(v.x, v.y, v.z, what); }

CameraDesc build(const CameraSpec& spec, double t, std::vector<std::string>* warnings, const DVec3& origin) {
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
    else if (k == "blur_samples") {
      const double n = number(item, t);
      if (!(n >= 0.0 && n <= 1e6)) throw SceneError(item.pos, "camera blur_samples must be in [0, 1e6]");
      blur_samples = static_cast<int>(n);
    }
  }
  if (glm::length(direction) == 0.0) throw SceneError(spec.pos, "camera direction is a zero vector");
  if (angle) {
    if (spec.orthographic && !look_at)
      throw SceneError(angle_item->pos, "`angle` with an orthographic camera needs look_at in ris (or give right and up)");
    if (!(*angle > 0.0 && *angle < 180.0)) throw SceneError(angle_item->pos, "camera angle must be in (0, 180) degrees");
    if (!spec.orthographic)
      direction = glm::normalize(direction) * (glm::length(right) / (2.0 * std::tan(*angle * 3.14159265358979323846 / 360.0)));
  }
  if (look_at) {
    double handedness = glm::dot(glm::cross(up, direction), right);
    double dl = glm::length(direction), ul = glm::length(up), rl = glm::length(right);
    DVec3 d = *look_at - location;
    if (glm::length(d) == 0.0) throw SceneError(look_at_item->pos, "look_at is the camera location");
    d = glm::normalize(d);
    DVec3 r = glm::cross(sky, d);
    // POV-Ray 3.7 (Parse_Camera) keeps the given or default right when the view direction is
    // parallel to sky, with a warning, and builds up from it: up = direction x right.
    if (!(glm::length(r) > 1e-10 * glm::length(sky))) {
      if (!(rl > 0.0))
        throw SceneError(look_at_item->pos, "the view direction is parallel to sky and right is a zero vector");
      if (warnings)
        warnings->push_back("the view direction is parallel to sky: the given (or default) right vector is kept, "
                            "as in POV-Ray");
      r = right;
    }
    r = glm::normalize(r);
    DVec3 u = glm::cross(d, r);
    direction = d * dl;
    right = r * (handedness > 0.0 ? rl : -rl);
    if (handedness == 0.0 && warnings)
      warnings->push_back("up is parallel to direction (or a zero vector), so the handedness "
                          "sign(dot(cross(up, direction), right)) is 0 and right is flipped, as in POV-Ray: "
                          "the image is mirrored (give an up that is not parallel to direction)");
    up = u * ul;
  }
  if (angle && spec.orthographic) {
    // POV-Ray 3.7 (measured): the orthographic image is as wide as the perspective view of that
    // angle at the look_at point, 2 |look_at - location| tan(angle / 2); up keeps its ratio to right.
    const double width = 2.0 * glm::length(*look_at - location) * std::tan(*angle * 3.14159265358979323846 / 360.0);
    const double k = width / glm::length(right);
    right *= k;
    up *= k;
  }
  double focal = focal_point ? glm::length(*focal_point - location) : glm::length(direction);
  DMat4 m = compose(spec.transforms, t);
  location = DVec3(m * glm::dvec4(location, 1.0)) - origin;
  direction = DVec3(m * glm::dvec4(direction, 0.0));
  right = DVec3(m * glm::dvec4(right, 0.0));
  up = DVec3(m * glm::dvec4(up, 0.0));

  CameraDesc c;
  c.projection = spec.orthographic ? CameraDesc::Projection::Orthographic : CameraDesc::Projection::Perspective;
  c.location = to_float(location, "the camera location");
  c.direction = to_float(direction, "the camera direction");
  c.right = to_float(right, "the camera right vector");
  c.up = to_float(up, "the camera up vector");
  c.aperture = narrow(aperture, "the camera aperture");
  c.focal_distance = narrow(focal, "the camera focal distance");
  c.blur_samples = blur_samples;
  if (aperture < 0.0) throw SceneError(spec.pos, "camera aperture must not be negative");
  // D, R, U must span space: a ray's direction D + fu R + fv U (perspective) or its origin
  // (orthographic) would otherwise depend on one film coordinate only, and no point projects back
  // onto the film (light tracing). Dependent as far as float can tell: the volume |D . (R x U)|
  // below float's epsilon times |D| |R| |U| (dimensionless: any scene scale).
  const DVec3 d(c.direction), r(c.right), u(c.up);
  const double volume = std::abs(glm::dot(d, glm::cross(r, u)));
  if (!(volume > 0x1p-23 * glm::length(d) * glm::length(r) * glm::length(u)))
    throw SceneError(spec.pos, "the camera's direction, right and up vectors are linearly dependent (up or right "
                               "parallel to direction, or a zero vector): they span no image plane. POV-Ray "
                               "renders such a camera with a warning; ris refuses it (give look_at, or up and "
                               "right perpendicular to direction)");
  return c;
}
}  // namespace

CameraDesc build_camera(const CameraSpec& spec, double t, std::vector<std::string>* warnings, const DVec3& origin) {
  CameraDesc c;
  try {
    c = build(spec, t, warnings, origin);
  } catch (const FloatOverflow& o) {
    throw float_overflow_error(spec.pos, o);
  }
  // POV-Ray warns when the vectors are not perpendicular (dot products above 1e-10); ris compares
  // cosines with 1e-6, the same at any scene scale.
  const DVec3 d(c.direction), r(c.right), u(c.up);
  auto cosine = [](const DVec3& a, const DVec3& b) {
    return std::abs(glm::dot(a, b)) / (glm::length(a) * glm::length(b));
  };
  if (warnings && (cosine(r, u) > 1e-6 || cosine(r, d) > 1e-6 || cosine(u, d) > 1e-6))
    warnings->push_back("camera vectors are not perpendicular (as POV-Ray warns): the image is sheared; making "
                        "look_at the last item may help");
  return c;
}

}  // namespace ris::sdl
