// bvh_binning: the data the binned SAH build (bvh_build.cpp) works on, and the vector operations
// of its inner loop. A primitive reference is 32 bytes: its box with the primitive's index in the
// fourth float of the lower corner (the layout of Embree's PrimRef), so one 16-byte load brings a
// corner into an SSE register, and binning a reference is two vector min/max per axis into the
// box of its bin. Without SSE, F4 is a plain loop over four floats with the same results.
#pragma once

#include "common/bvh/bvh_wide.hpp"  // RIS_BVH4_SSE
#include "common/math.hpp"
#include "common/shapes/bounds.hpp"

#include <cmath>
#include <cstdint>

namespace ris::bvh_binning {

constexpr int kBins = 16;  // bins per axis (Wald 2007 finds 16 enough)

// Four floats with the operations binning needs: one SSE register, or a plain loop without SSE.
#ifdef RIS_BVH4_SSE
struct F4 {
  __m128 v;
  static F4 load(const float* p) { return {_mm_load_ps(p)}; }  // p 16-byte aligned
  // x, y, z from p, and 0 in the fourth lane (where a PrimRef keeps its index: as a float those
  // bits are a denormal number, and arithmetic on denormals is many times slower).
  static F4 load3(const float* p) {
    return {_mm_and_ps(_mm_load_ps(p), _mm_castsi128_ps(_mm_setr_epi32(-1, -1, -1, 0)))};
  }
  static F4 splat(float x) { return {_mm_set1_ps(x)}; }
  static F4 set(float x, float y, float z) { return {_mm_setr_ps(x, y, z, 0.0f)}; }
  float operator[](int i) const {
    alignas(16) float f[4];
    _mm_store_ps(f, v);
    return f[i];
  }
};
inline F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
inline F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
inline F4 min4(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
inline F4 max4(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
// Truncation toward zero of each lane, as static_cast<int> does.
inline void truncate4(F4 a, int out[4]) { _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_cvttps_epi32(a.v)); }
#else
struct F4 {
  float v[4];
  static F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
  static F4 load3(const float* p) { return {{p[0], p[1], p[2], 0.0f}}; }
  static F4 splat(float x) { return {{x, x, x, x}}; }
  static F4 set(float x, float y, float z) { return {{x, y, z, 0.0f}}; }
  float operator[](int i) const { return v[i]; }
};
template <typename Op>
inline F4 lanes(F4 a, F4 b, Op op) {
  return {{op(a.v[0], b.v[0]), op(a.v[1], b.v[1]), op(a.v[2], b.v[2]), op(a.v[3], b.v[3])}};
}
inline F4 operator+(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x + y; }); }
inline F4 operator-(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x - y; }); }
inline F4 operator*(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x * y; }); }
inline F4 min4(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x < y ? x : y; }); }
inline F4 max4(F4 a, F4 b) { return lanes(a, b, [](float x, float y) { return x > y ? x : y; }); }
inline void truncate4(F4 a, int out[4]) {
  for (int i = 0; i < 4; ++i) out[i] = static_cast<int>(a.v[i]);
}
#endif

// A primitive's box and index, moved around by the partitions (sequential memory at every level).
struct alignas(16) PrimRef {
  Vec3 lo;
  uint32_t id;  // the fourth float of the lower corner; lo4() reads it as 0
  Vec3 hi;
  float pad;
  F4 lo4() const { return F4::load3(&lo.x); }
  F4 hi4() const { return F4::load(&hi.x); }
  // Exactly Aabb::centroid: 0.5 lo + 0.5 hi (no overflow for huge boxes).
  F4 centroid4() const { return lo4() * F4::splat(0.5f) + hi4() * F4::splat(0.5f); }
  float centroid(int axis) const { return 0.5f * lo[axis] + 0.5f * hi[axis]; }
};
static_assert(sizeof(PrimRef) == 32, "a primitive reference is two 16-byte corners");

// A box as two F4 corners; empty() is the box no extend has touched.
struct Box4 {
  F4 lo, hi;
  static Box4 empty() { return {F4::splat(kInfinity), F4::splat(-kInfinity)}; }
  void extend(F4 l, F4 h) { lo = min4(lo, l), hi = max4(hi, h); }
  void extend(F4 p) { extend(p, p); }
  void extend(const Box4& b) { extend(b.lo, b.hi); }
  Aabb aabb() const { return {Vec3(lo[0], lo[1], lo[2]), Vec3(hi[0], hi[1], hi[2])}; }
};

// Centroid to bin, on all three axes at once: (c - lo) * nb / extent, truncated and clamped to
// [0, nb - 1]. An axis without extent maps everything to bin 0 (it is never split).
struct BinMapping {
  int nb;
  F4 lo, scale, last;
  BinMapping(const Aabb& cbox, int bins) : nb(bins) {
    float s[3];
    for (int a = 0; a < 3; ++a) {
      const float e = cbox.hi[a] - cbox.lo[a];
      s[a] = (e > 0.0f && std::isfinite(e)) ? nb / e : 0.0f;
    }
    lo = F4::set(cbox.lo.x, cbox.lo.y, cbox.lo.z);
    scale = F4::set(s[0], s[1], s[2]);
    last = F4::splat(float(nb - 1));
  }
  bool splits(int axis) const { return scale[axis] != 0.0f; }
  // Clamping before the truncation gives the same bins as clamping the integers after it.
  void bins_of(F4 c, int out[4]) const { truncate4(min4(max4((c - lo) * scale, F4::splat(0.0f)), last), out); }
};

// The bins of one node. Deliberately without initialisers: clear() touches only the nb it uses.
struct Bins {
  Box4 box[3][kBins];
  uint32_t count[3][kBins];
  void clear(int nb) {
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < nb; ++k) box[a][k] = Box4::empty(), count[a][k] = 0;
  }
  void merge(const Bins& o, int nb) {
    for (int a = 0; a < 3; ++a)
      for (int k = 0; k < nb; ++k) box[a][k].extend(o.box[a][k]), count[a][k] += o.count[a][k];
  }
};

}  // namespace ris::bvh_binning
