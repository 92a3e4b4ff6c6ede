// lights: building the sampleable set from the scene model, powers and the selection pmf.
#include "common/lights/lights.hpp"

#include <string>

namespace ris {
namespace {

float channel_average(const Rgb& c) { return (c.r + c.g + c.b) / 3.0f; }

const char* kind_name(ShapeRef::Kind k) {
  switch (k) {
    case ShapeRef::Kind::Sphere: return "sphere";
    case ShapeRef::Kind::Triangle: return "triangle";
    case ShapeRef::Kind::Box: return "box";
    case ShapeRef::Kind::Disc: return "disc";
    case ShapeRef::Kind::Polygon: return "polygon";
    case ShapeRef::Kind::Cone: return "cone";
    case ShapeRef::Kind::Plane: return "plane";
    case ShapeRef::Kind::Torus: return "torus";
    case ShapeRef::Kind::Quartic: return "quartic";
    case ShapeRef::Kind::Prism: return "prism";
    case ShapeRef::Kind::Lathe: return "lathe";
  }
  return "shape";
}

[[noreturn]] void unsupported(const ShapeRef& ref, const char* why) {
  throw std::invalid_argument(std::string("emissive ") + kind_name(ref.kind) + " " + std::to_string(ref.index) +
                              ": " + why + " (not supported by light sampling)");
}

const ShapeBase& base_of(const Scene& scene, const ShapeRef& ref) {
  size_t i = static_cast<size_t>(ref.index);
  switch (ref.kind) {
    case ShapeRef::Kind::Sphere: return scene.spheres.at(i);
    case ShapeRef::Kind::Triangle: return scene.triangles.at(i);
    case ShapeRef::Kind::Box: return scene.boxes.at(i);
    case ShapeRef::Kind::Disc: return scene.discs.at(i);
    case ShapeRef::Kind::Polygon: return scene.polygons.at(i);
    case ShapeRef::Kind::Cone: return scene.cones.at(i);
    case ShapeRef::Kind::Plane: return scene.planes.at(i);
    case ShapeRef::Kind::Torus: return scene.tori.at(i);
    case ShapeRef::Kind::Quartic: return scene.quartics.at(i);
    case ShapeRef::Kind::Prism: return scene.prisms.at(i);
    case ShapeRef::Kind::Lathe: return scene.lathes.at(i);
  }
  throw std::invalid_argument("unknown emitter kind");
}

}  // namespace

LightSamplingMode parse_light_sampling_mode(std::string_view name) {
  if (name == "area") return LightSamplingMode::Area;
  if (name == "solid-angle") return LightSamplingMode::SolidAngle;
  throw std::invalid_argument("--light-sampling: expected area or solid-angle, got '" + std::string(name) + "'");
}

LightSelection parse_light_selection(std::string_view name) {
  if (name == "power") return LightSelection::Power;
  if (name == "uniform") return LightSelection::Uniform;
  throw std::invalid_argument("--light-selection: expected power or uniform, got '" + std::string(name) + "'");
}

const char* light_selection_name(LightSelection selection) {
  return selection == LightSelection::Power ? "power" : "uniform";
}

double light_power(const Light& l) {
  double le = channel_average(l.le);
  double sides = l.two_sided ? 2.0 : 1.0;
  switch (l.kind) {
    case Light::Kind::Parallelogram:
    case Light::Kind::Triangle:
    case Light::Kind::Disc:
    case Light::Kind::Polygon: return sides * kPiD * le * l.area;
    case Light::Kind::Sphere:
    case Light::Kind::Box: return kPiD * le * l.area;  // closed: the outer side
    case Light::Kind::Point: return 4.0 * kPiD * le;
    case Light::Kind::Pov: {
      if (l.pov.kind == PovLight::Kind::Parallel) return kPiD * le;
      bool fades = l.pov.fade_power > 0.0f && l.pov.fade_distance > 0.0f;
      double d_ref = fades ? l.pov.fade_distance : 1.0;
      return 4.0 * kPiD * (kPiD * le * d_ref * d_ref);
    }
  }
  return 0.0;
}

void Lights::add(Light l) {
  l.power = light_power(l);
  if (!(l.power > 0.0) || !std::isfinite(l.power)) return;  // black lights are never chosen
  if (l.rectangle) l.rect = rectangle_frame(l.corner, l.e1, l.e2);
  l.extent = light_extent(l);
  lights_.push_back(l);
}

Lights::Lights(const Scene& scene, LightSamplingMode mode, LightSelection selection)
    : mode_(mode), selection_(selection) {
  auto remember = [&](ShapeRef ref) {
    if (lights_.empty() || ref.index < 0) return;
    std::vector<int>& of_kind = by_shape_[static_cast<size_t>(ref.kind)];
    const size_t i = static_cast<size_t>(ref.index);
    if (of_kind.size() <= i) of_kind.resize(i + 1, -1);
    of_kind[i] = static_cast<int>(lights_.size()) - 1;
  };
  // ris.inc lights: a RectLight is a parallelogram (its two triangles map to it), a SphereLight a sphere.
  for (size_t i = 0; i < scene.area_lights.size(); ++i) {
    const SceneAreaLight& a = scene.area_lights[i];
    Light l;
    l.le = a.le;
    l.area_light = static_cast<int>(i);
    size_t before = lights_.size();
    if (a.kind == SceneAreaLight::Kind::Rect) {
      l.kind = Light::Kind::Parallelogram;
      l.corner = a.center - 0.5f * a.edge1 - 0.5f * a.edge2;
      l.e1 = a.edge1;
      l.e2 = a.edge2;
      Vec3 c = glm::cross(a.edge1, a.edge2);
      l.area = glm::length(c);
      if (!(l.area > 0.0f)) continue;
      l.n = c / l.area;
      float l1 = glm::length(a.edge1), l2 = glm::length(a.edge2);
      // Perpendicular to float precision of the edges' product: the spherical rectangle is exact.
      l.rectangle = std::abs(glm::dot(a.edge1, a.edge2)) <= 1e-6f * l1 * l2;
      l.source = {ShapeRef::Kind::Triangle, a.first};
      add(l);
      if (lights_.size() > before && a.first >= 0) {
        remember({ShapeRef::Kind::Triangle, a.first});
        remember({ShapeRef::Kind::Triangle, a.first + 1});
      }
    } else {
      l.kind = Light::Kind::Sphere;
      l.two_sided = true;
      l.sphere = a.first >= 0 ? scene.spheres.at(static_cast<size_t>(a.first)).geom : Sphere{a.center, a.radius};
      l.area = l.sphere.area();
      l.source = {ShapeRef::Kind::Sphere, a.first};
      add(l);
      if (lights_.size() > before && a.first >= 0) remember({ShapeRef::Kind::Sphere, a.first});
    }
  }
  for (const ScenePointLight& p : scene.point_lights) {
    Light l;
    l.kind = Light::Kind::Point;
    l.position = p.position;
    l.le = p.intensity;
    add(l);
  }
  for (const PovLight& p : scene.pov_lights) {
    Light l;
    l.kind = Light::Kind::Pov;
    l.pov = p;
    l.position = p.position;
    l.le = p.color;
    add(l);
  }
  // Emissive shapes that are not ris.inc light geometry.
  for (const ShapeRef& ref : scene.emitters) {
    const ShapeBase& b = base_of(scene, ref);
    if (b.light >= 0) continue;
    const Material& m = scene.materials.at(static_cast<size_t>(b.material));
    if (ref.kind == ShapeRef::Kind::Plane) {
      ++unsampled_;
      continue;
    }
    if (b.motion >= 0) unsupported(ref, "it moves");
    if (b.has_xform) unsupported(ref, "it is under a non-uniform scale or a rotation");
    Light l;
    l.le = m.emission;
    l.two_sided = !m.one_sided;
    l.source = ref;
    size_t i = static_cast<size_t>(ref.index);
    switch (ref.kind) {
      case ShapeRef::Kind::Sphere:
        l.kind = Light::Kind::Sphere;
        l.sphere = scene.spheres[i].geom;
        l.area = l.sphere.area();
        break;
      case ShapeRef::Kind::Triangle:
        l.kind = Light::Kind::Triangle;
        l.triangle = scene.triangles[i].geom;
        l.n = l.triangle.normal();
        l.area = l.triangle.area();
        break;
      case ShapeRef::Kind::Box:
        l.kind = Light::Kind::Box;
        l.box = scene.boxes[i].geom;
        l.area = l.box.area();
        break;
      case ShapeRef::Kind::Disc:
        l.kind = Light::Kind::Disc;
        l.disc = scene.discs[i].geom;
        l.n = l.disc.n;
        l.area = l.disc.area();
        break;
      case ShapeRef::Kind::Polygon:
        l.kind = Light::Kind::Polygon;
        l.polygon = scene.polygons[i].geom;
        l.n = l.polygon.normal();
        l.area = l.polygon.area();
        break;
      case ShapeRef::Kind::Cone: unsupported(ref, "a cone or cylinder does not emit");
      case ShapeRef::Kind::Torus: unsupported(ref, "a torus does not emit");
      case ShapeRef::Kind::Quartic: unsupported(ref, "a quartic does not emit");
      case ShapeRef::Kind::Prism: unsupported(ref, "a prism does not emit");
      case ShapeRef::Kind::Lathe: unsupported(ref, "a lathe does not emit");
      case ShapeRef::Kind::Plane: break;
    }
    size_t before = lights_.size();
    add(l);
    if (lights_.size() > before) remember(ref);
  }
  // Every light kept by add() has a positive power, so uniform selection gives each of them 1/n.
  std::vector<float> weights;
  weights.reserve(lights_.size());
  for (const Light& l : lights_) {
    weights.push_back(selection_ == LightSelection::Power ? static_cast<float>(l.power) : 1.0f);
    total_power_ += l.power;
  }
  select_ = DiscreteDistribution(weights);
}

int Lights::light_of(ShapeRef ref) const {
  const size_t kind = static_cast<size_t>(ref.kind);
  if (kind >= kShapeKinds || ref.index < 0) return -1;
  const std::vector<int>& of_kind = by_shape_[kind];
  const size_t i = static_cast<size_t>(ref.index);
  return i < of_kind.size() ? of_kind[i] : -1;
}

Rgb Lights::le(int light, const Vec3& n_light, const Vec3& w_out) const {
  if (light < 0 || static_cast<size_t>(light) >= lights_.size()) return Rgb(0.0f);
  const Light& l = lights_[static_cast<size_t>(light)];
  if (l.is_delta()) return Rgb(0.0f);
  if (!l.two_sided && glm::dot(n_light, w_out) <= 0.0f) return Rgb(0.0f);
  return l.le;
}

}  // namespace ris
