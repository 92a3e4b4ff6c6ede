#include "common/shapes/box.hpp"

#include "common/shapes/offset.hpp"

namespace ris {

Vec3 Box::normal(const Vec3& p) const {
  int axis = 0;
  float best = kInfinity, sign = 1.0f;
  for (int i = 0; i < 3; ++i) {
    float dl = std::abs(p[i] - lo[i]), dh = std::abs(p[i] - hi[i]);
    if (dl < best) best = dl, axis = i, sign = -1.0f;
    if (dh < best) best = dh, axis = i, sign = 1.0f;
  }
  Vec3 n(0.0f);
  n[axis] = sign;
  return n;
}

bool Box::intersect(const Ray& ray, float tmax, Hit& hit) const {
  // Entry and exit over the three slabs, remembering which face bounds each.
  float t0 = -kInfinity, t1 = kInfinity;
  int axis0 = -1, axis1 = -1;
  for (int a = 0; a < 3; ++a) {
    float inv = 1.0f / ray.dir[a];
    float tn = (lo[a] - ray.origin[a]) * inv, tf = (hi[a] - ray.origin[a]) * inv;
    if (tn > tf) std::swap(tn, tf);
    if (ray.dir[a] == 0.0f) {  // parallel: inside the slab or a miss (no 0 * inf)
      if (ray.origin[a] < lo[a] || ray.origin[a] > hi[a]) return false;
      continue;
    }
    if (tn > t0) t0 = tn, axis0 = a;
    if (tf < t1) t1 = tf, axis1 = a;
  }
  if (t0 > t1) return false;
  float t;
  int axis;
  bool entry = t0 > 0.0f && axis0 >= 0;
  if (entry) {
    t = t0, axis = axis0;
  } else if (t1 > 0.0f && axis1 >= 0) {
    t = t1, axis = axis1;
  } else {
    return false;
  }
  if (!(t < tmax)) return false;

  // The hit lies on the face exactly: its coordinate on the face axis is the face's own. Entering,
  // the face is the low one when the ray runs toward +axis; leaving, the high one.
  bool high = entry ? ray.dir[axis] < 0.0f : ray.dir[axis] > 0.0f;
  Vec3 p = ray.at(t);
  for (int i = 0; i < 3; ++i) p[i] = std::clamp(p[i], lo[i], hi[i]);
  p[axis] = high ? hi[axis] : lo[axis];
  hit.t = t;
  hit.p = p;
  hit.p_error = gamma_bound(3) * (glm::abs(ray.origin) + glm::abs(p));
  hit.p_error[axis] = 0.0f;
  hit.ng = Vec3(0.0f);
  hit.ng[axis] = high ? 1.0f : -1.0f;
  int i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
  Vec3 e = hi - lo;
  hit.uv = Vec2(e[i1] > 0.0f ? (p[i1] - lo[i1]) / e[i1] : 0.0f, e[i2] > 0.0f ? (p[i2] - lo[i2]) / e[i2] : 0.0f);
  hit.time = ray.time;
  return true;
}

ShapeSample Box::sample_area(Vec2 u) const {
  Vec3 e = hi - lo;
  float face_area[3] = {e.y * e.z, e.z * e.x, e.x * e.y};  // faces normal to x, y, z (two each)
  float total = face_area[0] + face_area[1] + face_area[2];
  ShapeSample s;
  if (!(total > 0.0f)) return s;
  // Reuse u.x: pick one of six faces by area, then rescale the remainder to [0, 1).
  float x = u.x * total * 2.0f;
  int face = 0;
  while (face < 5 && x >= face_area[face / 2]) x -= face_area[face / 2], ++face;
  int axis = face / 2;
  float v = std::clamp(x / face_area[axis], 0.0f, kOneMinusEpsilon);
  int i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
  s.p[axis] = (face % 2) ? hi[axis] : lo[axis];
  s.p[i1] = lo[i1] + v * e[i1];
  s.p[i2] = lo[i2] + u.y * e[i2];
  s.n = Vec3(0.0f);
  s.n[axis] = (face % 2) ? 1.0f : -1.0f;
  s.pdf = 1.0f / area();
  return s;
}

}  // namespace ris
