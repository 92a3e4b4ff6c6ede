#include "common/shapes/primitive.hpp"

#include "common/shapes/offset.hpp"

namespace ris {
namespace {

// The eight corners of a box, transformed.
void transformed_corners(const Aabb& b, const Mat4& m, Vec3 out[8]) {
  for (int i = 0; i < 8; ++i) {
    Vec3 c((i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z);
    out[i] = Vec3(glm::dmat4(m) * glm::dvec4(glm::dvec3(c), 1.0));
  }
}

// Grow a box outward by its own rounding (a few ulps of its coordinates).
Aabb padded(Aabb b, float extra) {
  Vec3 pad = gamma_bound(4) * glm::max(glm::abs(b.lo), glm::abs(b.hi)) + Vec3(extra);
  b.lo -= pad;
  b.hi += pad;
  return b;
}

}  // namespace

Aabb shape_bounds(const Shape& s) {
  return std::visit([](const auto& shape) { return shape.bounds(); }, s);
}

int max_ray_hits(const Shape& s) {
  return std::visit(
      [](const auto& shape) -> int {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, Torus> || std::is_same_v<T, Quartic>)
          return 4;
        else if constexpr (std::is_same_v<T, Prism>)
          return 2 + 3 * int(shape.curve->segments.size());
        else if constexpr (std::is_same_v<T, Lathe>)
          return 6 * int(shape.curve->segments.size());
        else
          return 2;
      },
      s);
}

bool intersect_shape(const Shape& s, const Ray& ray, float tmax, Hit& hit) {
  return std::visit(
      [&](const auto& shape) -> bool {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, Triangle>) {
          TriangleHit th;
          if (!intersect_triangle(WatertightRay(ray), shape, tmax, th)) return false;
          hit.t = th.t;
          hit.p = triangle_point(shape, th, hit.p_error);
          hit.ng = shape.normal();
          hit.uv = Vec2(th.b1, th.b2);
          hit.time = ray.time;
          return true;
        } else {
          return shape.intersect(ray, tmax, hit);
        }
      },
      s);
}

Aabb ShapePrimitive::world_bounds() const {
  Aabb local = shape_bounds(shape);
  if (local.empty()) return local;
  if (clip) {
    // Static (the loader refuses moving CSG): the shape's box cut by the region's.
    const Aabb region = clip->region.bounds();
    if (std::holds_alternative<Plane>(shape) || std::holds_alternative<Quartic>(shape)) return region;
    Vec3 corners[8];
    transformed_corners(local, to_world, corners);
    Aabb out;
    for (const Vec3& c : corners) out.extend(c);
    out = padded(out, 0.0f);
    out.lo = glm::max(out.lo, region.lo);
    out.hi = glm::min(out.hi, region.hi);
    return out;
  }
  Aabb out;
  Vec3 corners[8];
  if (!moves()) {
    transformed_corners(local, to_world, corners);
    for (const Vec3& c : corners) out.extend(c);
    return padded(out, 0.0f);
  }
  Vec3 previous[8];
  float max_step = 0.0f;
  for (int k = 0; k <= kMotionSamples; ++k) {
    transformed_corners(local, motion(float(k) / kMotionSamples), corners);
    for (int i = 0; i < 8; ++i) {
      out.extend(corners[i]);
      if (k > 0) max_step = std::max(max_step, glm::length(corners[i] - previous[i]));
      previous[i] = corners[i];
    }
  }
  return padded(out, max_step);
}

namespace {

// The world point of an object-space hit and its error bound: through |M| (pbrt-v3 eq. 3.14, here
// with the product in double, so only the final rounding and the propagated object-space error
// remain).
Vec3 to_world_point(const glm::dmat4& object_to_world, const Vec3& p, const Vec3& p_error, Vec3& err) {
  glm::dvec3 po(p);
  glm::dvec4 pw = object_to_world * glm::dvec4(po, 1.0);
  for (int i = 0; i < 3; ++i) {
    double e = 0.0, mag = std::abs(object_to_world[3][i]);
    for (int j = 0; j < 3; ++j) {
      e += std::abs(object_to_world[j][i]) * p_error[j];
      mag += std::abs(object_to_world[j][i] * po[j]);
    }
    err[i] = static_cast<float>((1.0 + gamma_bound(3)) * e + gamma_bound(3) * mag);
  }
  return Vec3(pw);
}

// A box's edges, where two faces of a closed surface meet: the object-space hit p (on the face
// normal to `axis`) is moved on the face's two other axes to at least `margin` inside the face,
// where the face is wide enough (the bound grows by the distance moved). Any point within the
// bound represents the exact one; this one keeps the world point, and a ray spawned from it, on
// the inner side of the neighbouring faces, so that a ray leaving near an edge finds the
// neighbour at a small t > 0 instead of starting on (or past) its plane and escaping.
void inset_from_edges(const Box& box, int axis, const Vec3& margin, Vec3& p, Vec3& p_error) {
  for (int i = 0; i < 3; ++i) {
    if (i == axis || !(box.hi[i] - box.lo[i] > 4.0f * margin[i])) continue;
    const float q = std::clamp(p[i], box.lo[i] + margin[i], box.hi[i] - margin[i]);
    p_error[i] = next_float_up(p_error[i] + std::abs(q - p[i]));
    p[i] = q;
  }
}

}  // namespace

bool intersect_transformed(const Shape& s, const glm::dmat4& object_to_world, const glm::dmat4& world_to_object,
                           const Ray& ray, float tmax, Hit& hit) {
  Ray local = ray;
  local.origin = Vec3(world_to_object * glm::dvec4(glm::dvec3(ray.origin), 1.0));
  local.dir = Vec3(world_to_object * glm::dvec4(glm::dvec3(ray.dir), 0.0));
  Hit h;
  if (!intersect_shape(s, local, tmax, h)) return false;

  Vec3 err;
  Vec3 pw = to_world_point(object_to_world, h.p, h.p_error, err);
  if (const Box* box = std::get_if<Box>(&s)) {
    // The margin: the world error and two floats of the world point (the rounding of the spawned
    // origin), twice over, mapped to object space by the rows of |M^-1|.
    const Vec3 a = glm::abs(pw);
    const float m = std::max(a.x, std::max(a.y, a.z));
    const double slack = 2.0 * (std::max(err.x, std::max(err.y, err.z)) + 2.0 * (next_float_up(m) - m));
    Vec3 margin;
    for (int i = 0; i < 3; ++i) {
      double row = 0.0;
      for (int j = 0; j < 3; ++j) row += std::abs(world_to_object[j][i]);
      margin[i] = static_cast<float>(row * slack) + h.p_error[i];
    }
    const int axis = std::abs(h.ng.x) > 0.5f ? 0 : (std::abs(h.ng.y) > 0.5f ? 1 : 2);
    inset_from_edges(*box, axis, margin, h.p, h.p_error);
    pw = to_world_point(object_to_world, h.p, h.p_error, err);
  }
  glm::dmat3 normal_matrix = glm::transpose(glm::dmat3(world_to_object));
  hit = h;
  hit.p = pw;
  hit.p_error = err;
  hit.ng = Vec3(glm::normalize(normal_matrix * glm::dvec3(h.ng)));
  hit.time = ray.time;
  return true;
}

}  // namespace ris
