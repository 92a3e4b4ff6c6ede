// triangle8: the 4-wide watertight test of triangle4.hpp on two consecutive groups of four at
// once, in the eight lanes of AVX (Embree's Triangle8 idea), for BVH leaves of five to eight
// triangles: one pass of the test instead of two.
//
// The groups stay as they are stored (two Triangle4, 144 bytes each, one after the other): each
// plane of the test is one 16-byte load from each group put side by side, lanes 0-3 the first
// group's, 4-7 the second's. The operations are those of intersect_triangle4, one for one, in
// eight lanes (AVX's packed add, sub, mul and div round each lane as SSE's do; the comparisons
// take the same ordered or unordered predicate as the SSE instruction they replace), and the
// lanes are accepted in order against the best t so far: lanes 0-3 then 4-7 is the first group
// then the second, exactly the two 4-wide tests in a row, which shrink tmax between them. So the
// answer is the same, bit for bit (tested against the scalar test).
//
// AVX is chosen at run time, like the 8-wide nodes (common/bvh/bvh_wide.hpp): call it only when
// cpu_has_avx(); everything here is compiled for AVX alone (a function target attribute).
#pragma once

#include "common/bvh/bvh_wide.hpp"
#include "common/shapes/triangle4.hpp"

namespace ris {

// The reference: intersect_triangle4_scalar on the first group's lanes (bits 0-3 of lanes), then
// on the second's (bits 4-7) against the best t so far. Returns the lane 0-7 of the closest hit
// (ties: the lowest), or -1; with kAnyHit, the first lane that hits.
template <bool kAnyHit>
inline int intersect_triangle8_scalar(const WatertightRay& ray, const Triangle4* g, int lanes, float tmax,
                                      TriangleHit& hit) {
  const int first = intersect_triangle4_scalar<kAnyHit>(ray, g[0], lanes & 0xf, tmax, hit);
  if (first >= 0) {
    if (kAnyHit) return first;
    tmax = hit.t;
  }
  const int second = intersect_triangle4_scalar<kAnyHit>(ray, g[1], (lanes >> 4) & 0xf, tmax, hit);
  return second >= 0 ? 4 + second : first;
}

#if defined(RIS_TRIANGLE4_SSE) && defined(RIS_BVH8_AVX)

// The per-ray part in all eight lanes, made once per ray (as WatertightRay4).
struct WatertightRay8 {
  const WatertightRay& ray;
  __m256 ox, oy, oz;  // the origin's permuted coordinates
  __m256 sx, sy, sz;  // the shear

  RIS_TARGET_AVX explicit WatertightRay8(const WatertightRay& r)
      : ray(r),
        ox(_mm256_set1_ps(r.origin[r.kx])),
        oy(_mm256_set1_ps(r.origin[r.ky])),
        oz(_mm256_set1_ps(r.origin[r.kz])),
        sx(_mm256_set1_ps(r.sx)),
        sy(_mm256_set1_ps(r.sy)),
        sz(_mm256_set1_ps(r.sz)) {}
};

namespace triangle_detail {

// Coordinate (vertex, axis) of the two groups' eight triangles.
RIS_TARGET_AVX inline __m256 load8(const Triangle4* g, int vertex, int axis) {
  return _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_load_ps(g[0].v[vertex][axis])),
                              _mm_load_ps(g[1].v[vertex][axis]), 1);
}
RIS_TARGET_AVX inline __m256 abs8(__m256 x) {
  return _mm256_and_ps(x, _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff)));
}
// max4's order: MAXPS(b, a) is std::max(a, b), NaN and signed zeros included.
RIS_TARGET_AVX inline __m256 max8(__m256 a, __m256 b) { return _mm256_max_ps(b, a); }
RIS_TARGET_AVX inline __m256 max8(__m256 a, __m256 b, __m256 c) { return max8(a, max8(b, c)); }
RIS_TARGET_AVX inline __m256 splat8(float x) { return _mm256_set1_ps(x); }

}  // namespace triangle_detail

// The AVX test on the groups g[0] and g[1]: the same answer as intersect_triangle8_scalar, bit for
// bit. With kAnyHit it returns some lane that hits (not always the first), and hit may be left
// unset. Step by step as intersect_triangle4 (see there for each step's reason).
template <bool kAnyHit>
[[gnu::always_inline]] RIS_TARGET_AVX inline int intersect_triangle8(const WatertightRay8& r, const Triangle4* g, int lanes, float tmax,
                                              TriangleHit& hit) {
  using namespace triangle_detail;
  const int kx = r.ray.kx, ky = r.ray.ky, kz = r.ray.kz;
  const __m256 zero = _mm256_setzero_ps();

  __m256 az = _mm256_sub_ps(load8(g, 0, kz), r.oz);
  __m256 bz = _mm256_sub_ps(load8(g, 1, kz), r.oz);
  __m256 cz = _mm256_sub_ps(load8(g, 2, kz), r.oz);
  const __m256 ax = _mm256_add_ps(_mm256_sub_ps(load8(g, 0, kx), r.ox), _mm256_mul_ps(r.sx, az));
  const __m256 ay = _mm256_add_ps(_mm256_sub_ps(load8(g, 0, ky), r.oy), _mm256_mul_ps(r.sy, az));
  const __m256 bx = _mm256_add_ps(_mm256_sub_ps(load8(g, 1, kx), r.ox), _mm256_mul_ps(r.sx, bz));
  const __m256 by = _mm256_add_ps(_mm256_sub_ps(load8(g, 1, ky), r.oy), _mm256_mul_ps(r.sy, bz));
  const __m256 cx = _mm256_add_ps(_mm256_sub_ps(load8(g, 2, kx), r.ox), _mm256_mul_ps(r.sx, cz));
  const __m256 cy = _mm256_add_ps(_mm256_sub_ps(load8(g, 2, ky), r.oy), _mm256_mul_ps(r.sy, cz));

  const __m256 e0 = _mm256_sub_ps(_mm256_mul_ps(bx, cy), _mm256_mul_ps(by, cx));
  const __m256 e1 = _mm256_sub_ps(_mm256_mul_ps(cx, ay), _mm256_mul_ps(cy, ax));
  const __m256 e2 = _mm256_sub_ps(_mm256_mul_ps(ax, by), _mm256_mul_ps(ay, bx));
  // CMPLTPS, CMPGTPS, CMPEQPS: ordered (false for NaN).
  const __m256 neg0 = _mm256_cmp_ps(e0, zero, _CMP_LT_OS), pos0 = _mm256_cmp_ps(e0, zero, _CMP_GT_OS);
  const __m256 neg1 = _mm256_cmp_ps(e1, zero, _CMP_LT_OS), pos1 = _mm256_cmp_ps(e1, zero, _CMP_GT_OS);
  const __m256 neg2 = _mm256_cmp_ps(e2, zero, _CMP_LT_OS), pos2 = _mm256_cmp_ps(e2, zero, _CMP_GT_OS);
  const __m256 early_out = _mm256_or_ps(_mm256_and_ps(neg0, pos1), _mm256_and_ps(pos0, neg1));
  const __m256 has_zero = _mm256_or_ps(
      _mm256_or_ps(_mm256_cmp_ps(e0, zero, _CMP_EQ_OQ), _mm256_cmp_ps(e1, zero, _CMP_EQ_OQ)),
      _mm256_cmp_ps(e2, zero, _CMP_EQ_OQ));
  const __m256 to_scalar_zero = _mm256_andnot_ps(early_out, has_zero);
  const __m256 mixed = _mm256_and_ps(_mm256_or_ps(_mm256_or_ps(neg0, neg1), neg2),
                                     _mm256_or_ps(_mm256_or_ps(pos0, pos1), pos2));
  __m256 miss = _mm256_or_ps(has_zero, mixed);
  if (((_mm256_movemask_ps(_mm256_andnot_ps(to_scalar_zero, miss)) | ~lanes) & 0xff) == 0xff) return -1;
  const __m256 det = _mm256_add_ps(_mm256_add_ps(e0, e1), e2);
  miss = _mm256_or_ps(miss, _mm256_cmp_ps(det, zero, _CMP_EQ_OQ));

  az = _mm256_mul_ps(az, r.sz);
  bz = _mm256_mul_ps(bz, r.sz);
  cz = _mm256_mul_ps(cz, r.sz);
  const __m256 t_scaled =
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(e0, az), _mm256_mul_ps(e1, bz)), _mm256_mul_ps(e2, cz));
  const __m256 det_neg = _mm256_cmp_ps(det, zero, _CMP_LT_OS);
  // CMPGEPS, CMPLEPS: ordered.
  miss = _mm256_or_ps(miss, _mm256_or_ps(_mm256_and_ps(det_neg, _mm256_cmp_ps(t_scaled, zero, _CMP_GE_OS)),
                                         _mm256_andnot_ps(det_neg, _mm256_cmp_ps(t_scaled, zero, _CMP_LE_OS))));
  const __m256 inv_det = _mm256_div_ps(splat8(1.0f), det);
  const __m256 t = _mm256_mul_ps(t_scaled, inv_det);
  miss = _mm256_or_ps(miss, _mm256_cmp_ps(t, splat8(tmax), _CMP_NLT_US));  // CMPNLTPS: true for NaN

  const __m256 max_z = max8(abs8(az), abs8(bz), abs8(cz));
  const __m256 max_x = max8(abs8(ax), abs8(bx), abs8(cx));
  const __m256 max_y = max8(abs8(ay), abs8(by), abs8(cy));
  const __m256 delta_z = _mm256_mul_ps(splat8(gamma_bound(3)), max_z);
  const __m256 delta_x = _mm256_mul_ps(splat8(gamma_bound(5)), _mm256_add_ps(max_x, max_z));
  const __m256 delta_y = _mm256_mul_ps(splat8(gamma_bound(5)), _mm256_add_ps(max_y, max_z));
  const __m256 delta_e = _mm256_mul_ps(
      splat8(2.0f),
      _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(splat8(gamma_bound(2)), max_x), max_y),
                                  _mm256_mul_ps(delta_y, max_x)),
                    _mm256_mul_ps(delta_x, max_y)));
  const __m256 max_e = max8(abs8(e0), abs8(e1), abs8(e2));
  const __m256 delta_t = _mm256_mul_ps(
      _mm256_mul_ps(splat8(3.0f),
                    _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(_mm256_mul_ps(splat8(gamma_bound(3)), max_e), max_z),
                                                _mm256_mul_ps(delta_e, max_z)),
                                  _mm256_mul_ps(delta_z, max_e))),
      abs8(inv_det));
  const __m256 uncertain = _mm256_andnot_ps(miss, _mm256_cmp_ps(t, delta_t, _CMP_LE_OS));
  const int hit_mask = ~_mm256_movemask_ps(_mm256_or_ps(miss, uncertain)) & lanes;
  const int scalar_mask = _mm256_movemask_ps(_mm256_or_ps(to_scalar_zero, uncertain)) & lanes;
  if (kAnyHit && hit_mask != 0) return std::countr_zero(static_cast<unsigned>(hit_mask));  // hit unset
  if ((hit_mask | scalar_mask) == 0) return -1;

  alignas(32) float ts[8], b0[8], b1[8], b2[8];
  _mm256_store_ps(ts, t);
  _mm256_store_ps(b0, _mm256_mul_ps(e0, inv_det));
  _mm256_store_ps(b1, _mm256_mul_ps(e1, inv_det));
  _mm256_store_ps(b2, _mm256_mul_ps(e2, inv_det));
  return accept_lanes<kAnyHit>(r.ray, g, hit_mask, scalar_mask, ts, b0, b1, b2, tmax, hit);
}

#else

struct WatertightRay8 {
  const WatertightRay& ray;
  explicit WatertightRay8(const WatertightRay& r) : ray(r) {}
};

template <bool kAnyHit>
inline int intersect_triangle8(const WatertightRay8& r, const Triangle4* g, int lanes, float tmax,
                               TriangleHit& hit) {
  return intersect_triangle8_scalar<kAnyHit>(r.ray, g, lanes, tmax, hit);
}

#endif

}  // namespace ris
