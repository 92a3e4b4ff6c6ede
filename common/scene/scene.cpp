// scene: light helpers with POV-Ray's formulas, and the effect analysis of DESIGN.md.
#include "common/scene/scene.hpp"

#include <algorithm>
#include <cmath>

namespace ris {

// docs/povray-semantics.md § 1.1 (point.cpp Attenuate_Light): 2 / (1 + (d/FD)^P).
float PovLight::fade(float distance) const {
  if (!(fade_power > 0.0f && fade_distance > 0.0f)) return 1.0f;
  return 2.0f / (1.0f + std::pow(distance / fade_distance, fade_power));
}

// Attenuate_Light: cos^tightness inside the cone, times a cubic spline from falloff to radius.
float PovLight::spot(const Vec3& dir_from_light) const {
  if (kind != Kind::Spot) return 1.0f;
  Vec3 axis = glm::normalize(point_at - position);
  float c = glm::dot(dir_from_light, axis);
  if (c <= 0.0f) return 0.0f;
  float a = tightness > 0.0f ? std::pow(c, tightness) : 1.0f;
  float cos_radius = std::cos(radius_deg * kPi / 180.0f);
  float cos_falloff = std::cos(falloff_deg * kPi / 180.0f);
  if (c < cos_radius) {
    if (c <= cos_falloff || cos_radius <= cos_falloff) return 0.0f;
    float t = (c - cos_falloff) / (cos_radius - cos_falloff);
    a *= t * t * (3.0f - 2.0f * t);
  }
  return a;
}

// docs/povray-semantics.md § 3 "Sample positions": for n > 1 lightlet u sits at axis (u/(n-1) -
// 0.5), grid coordinates g in [-1/2, 1/2] (jitter moves them by up to half a cell).
// circular (POV-Ray 3.7 trace.cpp, "circular area lights [ENB 9/97]"): each point g of the square
// moves radially onto the disc of radius 1/2, scaled by max(|g1|, |g2|) / |g|, so the square's
// concentric shells become circles. POV-Ray adds 0.001 to both coordinates to dodge 0/0 at the
// centre (a shift of a thousandth of an axis); here the centre simply stays the centre.
// orient: the axes are replaced by two perpendicular to the direction d from the receiver to the
// light, both as long as axis1 (a1 = cross(d, h) normalised, h = z unless d is within 0.01 of
// +-z, then y; a2 = cross(d, a1)), so the disc always faces the lit point: a spherical light.
Vec3 PovLight::lightlet(int i, int j, float jitter_i, float jitter_j, const Vec3& receiver) const {
  if (!area) return position;
  auto grid = [&](int k, float jit, int n) {
    return n > 1 ? (static_cast<float>(k) + (jitter ? jit : 0.0f)) / static_cast<float>(n - 1) - 0.5f : 0.0f;
  };
  float g1 = grid(i, jitter_i, size1), g2 = grid(j, jitter_j, size2);
  Vec3 a1 = axis1, a2 = axis2;
  if (circular) {
    const float r = std::sqrt(g1 * g1 + g2 * g2);
    if (r > 0.0f) {
      const float shell = std::max(std::abs(g1), std::abs(g2)) / r;
      g1 *= shell;
      g2 *= shell;
    }
  }
  const Vec3 to_light = position - receiver;
  const float dist = glm::length(to_light);
  if (orient && dist > 0.0f) {
    const Vec3 d = to_light / dist;
    const Vec3 h = std::abs(std::abs(d.z) - 1.0f) < 0.01f ? Vec3(0.0f, 1.0f, 0.0f) : Vec3(0.0f, 0.0f, 1.0f);
    const float length = glm::length(axis1);
    const Vec3 u1 = glm::normalize(glm::cross(d, h));
    a1 = u1 * length;
    a2 = glm::normalize(glm::cross(d, u1)) * length;
  }
  return position + a1 * g1 + a2 * g2;
}

std::vector<std::string> Effects::names() const {
  std::vector<std::string> out;
  if (depth_of_field) out.push_back("depth_of_field");
  if (motion_blur) out.push_back("motion_blur");
  if (area_lights) out.push_back("area_lights");
  if (point_lights) out.push_back("point_lights");
  if (emissive_surfaces) out.push_back("emissive_surfaces");
  if (glossy) out.push_back("glossy");
  if (specular) out.push_back("specular");
  if (textures) out.push_back("textures");
  if (environment) out.push_back("environment");
  return out;
}

namespace {
template <class Shapes>
void scan_emissive(const Scene& s, const Shapes& shapes, bool& emissive) {
  for (const auto& shape : shapes)
    if (shape.light < 0 && s.materials.at(shape.material).is_emitter()) emissive = true;
}

template <class Shapes>
void scan_materials(const Scene& s, const Shapes& shapes, Effects& e) {
  for (const auto& shape : shapes) {
    const Material& m = s.materials.at(shape.material);
    e.glossy = e.glossy || m.is_glossy();
    e.specular = e.specular || m.is_specular();
    e.textures = e.textures || m.texture >= 0;
  }
}
}  // namespace

Effects analyse_effects(const Scene& s) {
  Effects e;
  e.depth_of_field = s.camera.has_lens();
  e.motion_blur = static_cast<bool>(s.camera_at);
  auto any_motion = [&](const auto& shapes) {
    for (const auto& shape : shapes)
      if (shape.motion >= 0) e.motion_blur = true;
  };
  any_motion(s.spheres);
  any_motion(s.triangles);
  any_motion(s.boxes);
  any_motion(s.discs);
  any_motion(s.cones);
  any_motion(s.tori);
  any_motion(s.quartics);
  any_motion(s.prisms);
  any_motion(s.lathes);
  any_motion(s.polygons);
  any_motion(s.planes);
  e.environment = max_component(s.environment) > 0.0f;
  e.area_lights = !s.area_lights.empty();
  e.point_lights = !s.point_lights.empty();
  for (const auto& l : s.pov_lights) (l.area && l.size1 * l.size2 > 1 ? e.area_lights : e.point_lights) = true;
  scan_emissive(s, s.spheres, e.emissive_surfaces);
  scan_emissive(s, s.triangles, e.emissive_surfaces);
  scan_emissive(s, s.boxes, e.emissive_surfaces);
  scan_emissive(s, s.discs, e.emissive_surfaces);
  scan_emissive(s, s.polygons, e.emissive_surfaces);
  scan_emissive(s, s.planes, e.emissive_surfaces);
  // Only materials some shape uses count: an unused #declare'd texture adds no effect.
  scan_materials(s, s.spheres, e);
  scan_materials(s, s.triangles, e);
  scan_materials(s, s.boxes, e);
  scan_materials(s, s.discs, e);
  scan_materials(s, s.cones, e);
  scan_materials(s, s.tori, e);
  scan_materials(s, s.quartics, e);
  scan_materials(s, s.prisms, e);
  scan_materials(s, s.lathes, e);
  scan_materials(s, s.polygons, e);
  scan_materials(s, s.planes, e);
  return e;
}

Rgb Scene::environment_radiance(const Vec3& direction) const {
  return environment_texture < 0 ? environment : albedo_at(textures, environment_texture, direction);
}

}  // namespace ris
