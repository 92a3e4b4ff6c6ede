#include "common/shapes/csg.hpp"

#include <algorithm>
#include <cmath>

namespace ris {
namespace {

Aabb infinite_box() { return {Vec3(-kInfinity), Vec3(kInfinity)}; }
bool is_infinite(const Aabb& b) {
  return std::isinf(b.lo.x) || std::isinf(b.lo.y) || std::isinf(b.lo.z) || std::isinf(b.hi.x) ||
         std::isinf(b.hi.y) || std::isinf(b.hi.z);
}

// The world box of an object-space box under m (its eight corners, in double, rounded outward).
Aabb placed(const Aabb& local, const glm::dmat4& m) {
  DVec3 lo(kInfinity), hi(-kInfinity);
  for (int i = 0; i < 8; ++i) {
    const DVec3 c((i & 1) ? local.hi.x : local.lo.x, (i & 2) ? local.hi.y : local.lo.y,
                  (i & 4) ? local.hi.z : local.lo.z);
    const DVec3 w(m * glm::dvec4(c, 1.0));
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  Aabb out{Vec3(lo), Vec3(hi)};
  const Vec3 pad = gamma_bound(4) * glm::max(glm::abs(out.lo), glm::abs(out.hi));
  return {out.lo - pad, out.hi + pad};
}

}  // namespace

bool Solid::inside(const DVec3& p) const {
  bool in = false;
  switch (kind) {
    case Kind::Sphere: {
      const DVec3 q(world_to_object * glm::dvec4(p, 1.0));
      const DVec3 d = q - DVec3(sphere.center);
      in = glm::dot(d, d) <= double(sphere.radius) * sphere.radius;
      break;
    }
    case Kind::Box: {
      const DVec3 q(world_to_object * glm::dvec4(p, 1.0));
      in = glm::all(glm::greaterThanEqual(q, DVec3(box.lo))) && glm::all(glm::lessThanEqual(q, DVec3(box.hi)));
      break;
    }
    case Kind::Cone: {
      const DVec3 q = DVec3(world_to_object * glm::dvec4(p, 1.0)) - DVec3(cone.base);
      const DVec3 axis = DVec3(cone.cap) - DVec3(cone.base);
      const double len = glm::length(axis);
      const double z = glm::dot(q, axis) / len;
      if (z >= 0.0 && z <= len) {
        const double r = cone.base_radius + (double(cone.cap_radius) - cone.base_radius) * z / len;
        const DVec3 perp = q - (z / len) * axis;
        in = glm::dot(perp, perp) <= r * r;
      }
      break;
    }
    case Kind::Torus:
      in = torus.inside(DVec3(world_to_object * glm::dvec4(p, 1.0)));
      break;
    case Kind::Quartic:
      in = quartic.inside(DVec3(world_to_object * glm::dvec4(p, 1.0)));
      break;
    case Kind::Prism:
      in = prism.inside(DVec3(world_to_object * glm::dvec4(p, 1.0)));
      break;
    case Kind::Lathe:
      in = lathe.inside(DVec3(world_to_object * glm::dvec4(p, 1.0)));
      break;
    case Kind::Plane: {
      const DVec3 q(world_to_object * glm::dvec4(p, 1.0));
      in = glm::dot(q, DVec3(plane.n)) <= double(plane.distance);
      break;
    }
    case Kind::Union:
      for (const Solid& c : children) in = in || c.inside(p);
      break;
    case Kind::Intersection:
      in = true;
      for (const Solid& c : children) in = in && c.inside(p);
      break;
    case Kind::Difference:
      in = !children.empty() && children[0].inside(p);
      for (size_t i = 1; in && i < children.size(); ++i) in = !children[i].inside(p);
      break;
  }
  return in != inverse;
}

Aabb Solid::bounds() const {
  if (inverse) return infinite_box();
  switch (kind) {
    case Kind::Sphere: return placed(sphere.bounds(), object_to_world);
    case Kind::Box: return placed(box.bounds(), object_to_world);
    case Kind::Cone: return placed(cone.bounds(), object_to_world);
    case Kind::Torus: return placed(torus.bounds(), object_to_world);
    case Kind::Prism: return placed(prism.bounds(), object_to_world);
    case Kind::Lathe: return placed(lathe.bounds(), object_to_world);
    case Kind::Plane:
    case Kind::Quartic: return infinite_box();
    case Kind::Union: {
      Aabb b;
      for (const Solid& c : children) {
        const Aabb cb = c.bounds();
        if (is_infinite(cb)) return infinite_box();
        b.extend(cb.lo);
        b.extend(cb.hi);
      }
      return b;
    }
    case Kind::Intersection: {
      Aabb b = infinite_box();
      for (const Solid& c : children) {
        const Aabb cb = c.bounds();
        b.lo = glm::max(b.lo, cb.lo);
        b.hi = glm::min(b.hi, cb.hi);
      }
      return b;
    }
    case Kind::Difference: return children.empty() ? Aabb{} : children[0].bounds();
  }
  return infinite_box();
}

}  // namespace ris
