#include "common/scene/precision.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace ris {

double DBox::reach() const {
  return empty() ? 0.0 : std::max({std::abs(lo.x), std::abs(lo.y), std::abs(lo.z), hi.x, hi.y, hi.z});
}

namespace {

DBox placed(const Aabb& object, const glm::dmat4& m) {
  DBox b;
  for (int k = 0; k < 8; ++k) {
    const DVec3 corner(k & 1 ? object.hi.x : object.lo.x, k & 2 ? object.hi.y : object.lo.y,
                       k & 4 ? object.hi.z : object.lo.z);
    b.extend(DVec3(m * glm::dvec4(corner, 1.0)));
  }
  return b;
}

// The world box of a shape: static in world space, under its xform, or moving (at t = 0 and 1).
DBox world_box(const Scene& s, const ShapeBase& base, const Aabb& object) {
  if (base.motion >= 0) {
    const Motion& motion = s.motions.at(static_cast<size_t>(base.motion));
    DBox b = placed(object, glm::dmat4(motion(0.0f)));
    b.extend(placed(object, glm::dmat4(motion(1.0f))));
    return b;
  }
  return placed(object, base.has_xform ? glm::dmat4(base.placement().to_world) : glm::dmat4(1.0));
}

// Calls f(box, is_light) for every finite shape of the scene (not the infinite planes).
void for_each_shape(const Scene& s, const std::function<void(const DBox&, bool)>& f) {
  auto visit = [&](const auto& shapes) {
    for (const auto& shape : shapes) {
      const bool light = shape.light >= 0 || s.materials.at(static_cast<size_t>(shape.material)).is_emitter();
      f(world_box(s, shape, shape.geom.bounds()), light);
    }
  };
  visit(s.spheres);
  visit(s.triangles);
  visit(s.boxes);
  visit(s.discs);
  visit(s.cones);
  visit(s.tori);
  visit(s.quartics);
  visit(s.prisms);
  visit(s.lathes);
  visit(s.polygons);
}

// The shapes and the lights' positions (the extent of precision_warnings' "scene spans").
DBox content_box(const Scene& s) {
  DBox all;
  for_each_shape(s, [&](const DBox& b, bool) { all.extend(b); });
  for (const PovLight& l : s.pov_lights) all.extend(DVec3(l.position));
  for (const ScenePointLight& l : s.point_lights) all.extend(DVec3(l.position));
  return all;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2g", x);
  return text;
}

}  // namespace

DVec3 rebase_origin(const DBox& box) {
  // Empty (no finite shape: only a camera, lights or planes) or of size 0: nothing whose
  // precision to keep, and no size to measure the distance by.
  if (box.empty() || !(box.size() > 0.0)) return DVec3(0.0);
  const double step = std::exp2(std::ceil(std::log2(64.0 * box.size())));
  const DVec3 centre = 0.5 * box.lo + 0.5 * box.hi;
  return glm::round(centre / step) * step;
}

std::vector<std::string> precision_warnings(const Scene& s, const std::string& file) {
  std::vector<std::string> warnings;
  auto warn = [&](const std::string& m) { warnings.push_back(file + ": warning: " + m); };
  // The spacing of the coordinates of a shape: float's at its place in the model, plus double's at
  // its place in the SDL (before the rebase).
  struct Worst {
    double ratio = 0, reach = 0, spacing = 0, size = 0;
  } worst;
  double smallest_light = std::numeric_limits<double>::infinity(), largest_light = 0;
  double smallest_shape = std::numeric_limits<double>::infinity(), largest_shape = 0;
  for_each_shape(s, [&](const DBox& b, bool light) {
    const double size = b.size(), reach = b.reach();
    const DVec3 sdl_lo = b.lo + s.origin, sdl_hi = b.hi + s.origin;
    const double sdl_reach = std::max({std::abs(sdl_lo.x), std::abs(sdl_lo.y), std::abs(sdl_lo.z),
                                       std::abs(sdl_hi.x), std::abs(sdl_hi.y), std::abs(sdl_hi.z)});
    const double spacing = reach * 0x1p-23 + sdl_reach * 0x1p-52;
    if (size > 0.0 && spacing / size > worst.ratio) worst = {spacing / size, sdl_reach, spacing, size};
    if (size > 0.0) {
      smallest_shape = std::min(smallest_shape, size);
      largest_shape = std::max(largest_shape, size);
      if (light) smallest_light = std::min(smallest_light, size), largest_light = std::max(largest_light, size);
    }
  });
  if (worst.ratio > kPrecisionWarning)
    warn("float precision: shapes lie up to " + number(worst.reach) + " units from the origin, where their "
         "coordinates are resolved to " + number(worst.spacing) + " units, " + number(100.0 * worst.ratio) +
         " % of the size of the smallest there (" + number(worst.size) + " units): shading, shadows and contacts "
         "may be off by about as much (move the scene nearer the origin)");
  const double size = content_box(s).size();
  if (largest_light > 0x1p31 || smallest_light < 0x1p-31)
    warn("a light is " + number(largest_light > 0x1p31 ? largest_light : smallest_light) +
         " units across, outside [2^-31, 2^31] = [4.7e-10, 2.1e9]: the square of its area overflows float "
         "(3.4e38 to 1.2e-38) and the light may be lost (scale the scene nearer to unit size)");
  if (size > 0x1p60 || largest_shape > 0x1p60 || smallest_shape < 0x1p-60)
    warn("the scene spans " + number(size) + " units and its shapes " + number(smallest_shape) + " to " +
         number(largest_shape) + ", outside [2^-60, 2^60] = [8.7e-19, 1.2e18]: squared lengths overflow float "
         "(3.4e38 to 1.2e-38) and shapes may be lost (scale the scene nearer to unit size)");
  return warnings;
}

}  // namespace ris
