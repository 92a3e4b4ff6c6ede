// triangle4: the watertight ray/triangle test of triangle.hpp on four triangles at once, for the
// leaves of the BVH (Embree's Triangle4 idea: Wald et al., "Embree: A Kernel Framework for
// Efficient CPU Ray Tracing", SIGGRAPH 2014).
//
// Layout: four triangles "structure of arrays": v[vertex][axis] holds that coordinate of the four
// triangles, so one 16-byte load brings it into the four SSE lanes, one triangle per lane. The
// tests take a mask of the lanes to test (a BVH leaf may own only some lanes of a group); unused
// lanes hold NaN triangles, which never hit in either test (every comparison with NaN is false).
//
// Bit-identical to the scalar test. The steps are those of Woop, Benthin and Wald, "Watertight
// Ray/Triangle Intersection", JCGT 2(1), 2013 (translate, permute, shear, three edge functions, the
// scaled distance), in the same order as triangle_detail::intersect_permuted. Packed SSE add, sub,
// mul and div round each lane exactly as the scalar SSE instructions the compiler emits for the
// scalar test (IEEE 754 round to nearest; the build has no FMA contraction and no fast-math), so
// each lane computes the same floats. Where the scalar test branches (exact zeros of the edge
// functions, redone in double; a t within the error bound delta_t, decided by triangle_t_certain),
// the lane is handed to the scalar test itself: those are rare, and the hit is then the scalar one
// by construction. The lanes are then accepted in order, each only if its t is below the best t so
// far: exactly the scalar loop over the four triangles, which shrinks tmax after each hit.
#pragma once

#include <bit>
#include <limits>
#include <type_traits>

#include "common/shapes/triangle.hpp"

// RIS_NO_SIMD (CMake: -DRIS_SIMD=OFF) leaves the SSE test out: the scalar reference everywhere.
#if !defined(RIS_NO_SIMD) && (defined(__SSE2__) || defined(_M_X64))
#include <emmintrin.h>
#define RIS_TRIANGLE4_SSE 1
#endif

namespace ris {

struct alignas(16) Triangle4 {
  float v[3][3][4];  // v[vertex][axis][lane]

  Triangle get(int lane) const {
    Triangle t;
    for (int a = 0; a < 3; ++a) {
      t.p0[a] = v[0][a][lane];
      t.p1[a] = v[1][a][lane];
      t.p2[a] = v[2][a][lane];
    }
    return t;
  }
  void set(int lane, const Triangle& t) {
    for (int a = 0; a < 3; ++a) {
      v[0][a][lane] = t.p0[a];
      v[1][a][lane] = t.p1[a];
      v[2][a][lane] = t.p2[a];
    }
  }
  // The padding of a group that is not full: a triangle that no ray can hit.
  static Triangle padding() {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    return Triangle{Vec3(nan), Vec3(nan), Vec3(nan)};
  }
};
static_assert(sizeof(Triangle4) == 144, "four triangles, 36 bytes each");
static_assert(std::is_trivially_default_constructible_v<Triangle4>,
              "resized without a pass over its memory");

// The reference: the scalar test on the lanes of mask `lanes` (bit i: lane i) in order, each
// against the best t so far. Returns the lane of the closest hit in (0, tmax) (ties: the lowest
// lane), or -1; with kAnyHit, the first lane that hits.
template <bool kAnyHit>
inline int intersect_triangle4_scalar(const WatertightRay& ray, const Triangle4& g, int lanes,
                                      float tmax, TriangleHit& hit) {
  int best = -1;
  for (int lane = 0; lane < 4; ++lane) {
    if (!(lanes & (1 << lane))) continue;
    TriangleHit h;
    if (!intersect_triangle(ray, g.get(lane), tmax, h)) continue;
    best = lane;
    hit = h;
    if (kAnyHit) break;
    tmax = h.t;
  }
  return best;
}

#ifdef RIS_TRIANGLE4_SSE

// The per-ray part of the test in all four lanes, made once per ray.
struct WatertightRay4 {
  const WatertightRay& ray;
  __m128 ox, oy, oz;  // the origin's permuted coordinates
  __m128 sx, sy, sz;  // the shear

  explicit WatertightRay4(const WatertightRay& r)
      : ray(r),
        ox(_mm_set1_ps(r.origin[r.kx])),
        oy(_mm_set1_ps(r.origin[r.ky])),
        oz(_mm_set1_ps(r.origin[r.kz])),
        sx(_mm_set1_ps(r.sx)),
        sy(_mm_set1_ps(r.sy)),
        sz(_mm_set1_ps(r.sz)) {}
};

namespace triangle_detail {

inline __m128 abs4(__m128 x) { return _mm_and_ps(x, _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff))); }
// std::max(a, b) is (a < b) ? b : a; MAXPS(x, y) is x > y ? x : y, so MAXPS(b, a) is the same,
// NaN and signed zeros included.
inline __m128 max4(__m128 a, __m128 b) { return _mm_max_ps(b, a); }
inline __m128 max4(__m128 a, __m128 b, __m128 c) { return max4(a, max4(b, c)); }
inline __m128 splat(float x) { return _mm_set1_ps(x); }

// The lanes of hit_mask and scalar_mask in order, each against the best t so far (the scalar
// loop's order): a lane of hit_mask takes the packed test's t and barycentrics, one of scalar_mask
// is decided by the scalar test. Lane l is lane l % 4 of groups[l / 4]. Returns the lane accepted
// last (the closest), or -1.
template <bool kAnyHit>
[[gnu::always_inline]] inline int accept_lanes(const WatertightRay& ray, const Triangle4* groups, int hit_mask,
                                               int scalar_mask, const float* ts, const float* b0, const float* b1,
                                               const float* b2, float tmax, TriangleHit& hit) {
  int best = -1;
  for (unsigned m = static_cast<unsigned>(hit_mask | scalar_mask); m != 0; m &= m - 1) {
    const int lane = std::countr_zero(m);
    if (hit_mask & (1 << lane)) {
      if (!(ts[lane] < tmax)) continue;
      hit = {ts[lane], b0[lane], b1[lane], b2[lane]};
    } else if (!intersect_triangle(ray, groups[lane / 4].get(lane % 4), tmax, hit)) {
      continue;
    }
    best = lane;
    if (kAnyHit) break;
    tmax = hit.t;
  }
  return best;
}

}  // namespace triangle_detail

// The SSE test: the same answer as intersect_triangle4_scalar, bit for bit (tested). With kAnyHit
// it returns some lane that hits (not always the first), and hit may be left unset.
template <bool kAnyHit>
[[gnu::always_inline]] inline int intersect_triangle4(const WatertightRay4& r, const Triangle4& g, int lanes, float tmax,
                               TriangleHit& hit) {
  using namespace triangle_detail;
  const int kx = r.ray.kx, ky = r.ray.ky, kz = r.ray.kz;
  const __m128 zero = _mm_setzero_ps();

  // Vertices relative to the origin, permuted and sheared (Woop et al. 2013, section 3).
  __m128 az = _mm_sub_ps(_mm_load_ps(g.v[0][kz]), r.oz);
  __m128 bz = _mm_sub_ps(_mm_load_ps(g.v[1][kz]), r.oz);
  __m128 cz = _mm_sub_ps(_mm_load_ps(g.v[2][kz]), r.oz);
  const __m128 ax = _mm_add_ps(_mm_sub_ps(_mm_load_ps(g.v[0][kx]), r.ox), _mm_mul_ps(r.sx, az));
  const __m128 ay = _mm_add_ps(_mm_sub_ps(_mm_load_ps(g.v[0][ky]), r.oy), _mm_mul_ps(r.sy, az));
  const __m128 bx = _mm_add_ps(_mm_sub_ps(_mm_load_ps(g.v[1][kx]), r.ox), _mm_mul_ps(r.sx, bz));
  const __m128 by = _mm_add_ps(_mm_sub_ps(_mm_load_ps(g.v[1][ky]), r.oy), _mm_mul_ps(r.sy, bz));
  const __m128 cx = _mm_add_ps(_mm_sub_ps(_mm_load_ps(g.v[2][kx]), r.ox), _mm_mul_ps(r.sx, cz));
  const __m128 cy = _mm_add_ps(_mm_sub_ps(_mm_load_ps(g.v[2][ky]), r.oy), _mm_mul_ps(r.sy, cz));

  // The edge functions, the same plain products as the scalar test.
  const __m128 e0 = _mm_sub_ps(_mm_mul_ps(bx, cy), _mm_mul_ps(by, cx));
  const __m128 e1 = _mm_sub_ps(_mm_mul_ps(cx, ay), _mm_mul_ps(cy, ax));
  const __m128 e2 = _mm_sub_ps(_mm_mul_ps(ax, by), _mm_mul_ps(ay, bx));
  const __m128 neg0 = _mm_cmplt_ps(e0, zero), pos0 = _mm_cmpgt_ps(e0, zero);
  const __m128 neg1 = _mm_cmplt_ps(e1, zero), pos1 = _mm_cmpgt_ps(e1, zero);
  const __m128 neg2 = _mm_cmplt_ps(e2, zero), pos2 = _mm_cmpgt_ps(e2, zero);
  // The scalar test's early exit (e0 and e1 of opposite signs) comes before its exact-zero branch,
  // so a lane leaves for the scalar test only when it has a zero and no early exit.
  const __m128 early_out = _mm_or_ps(_mm_and_ps(neg0, pos1), _mm_and_ps(pos0, neg1));
  const __m128 has_zero =
      _mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(e0, zero), _mm_cmpeq_ps(e1, zero)), _mm_cmpeq_ps(e2, zero));
  const __m128 to_scalar_zero = _mm_andnot_ps(early_out, has_zero);
  // Without zeros: inside when the three signs agree (the early exit is contained in this).
  const __m128 mixed =
      _mm_and_ps(_mm_or_ps(_mm_or_ps(neg0, neg1), neg2), _mm_or_ps(_mm_or_ps(pos0, pos1), pos2));
  __m128 miss = _mm_or_ps(has_zero, mixed);
  // Most groups a ray reaches miss in all four lanes here: stop before the distance.
  if (((_mm_movemask_ps(_mm_andnot_ps(to_scalar_zero, miss)) | ~lanes) & 0xf) == 0xf) return -1;
  const __m128 det = _mm_add_ps(_mm_add_ps(e0, e1), e2);
  miss = _mm_or_ps(miss, _mm_cmpeq_ps(det, zero));

  // The scaled distance; its sign must agree with det's (det < 0 ? t_scaled >= 0 : t_scaled <= 0
  // is a miss, with NaN going the way of the scalar conditional), then t itself below tmax.
  az = _mm_mul_ps(az, r.sz);
  bz = _mm_mul_ps(bz, r.sz);
  cz = _mm_mul_ps(cz, r.sz);
  const __m128 t_scaled =
      _mm_add_ps(_mm_add_ps(_mm_mul_ps(e0, az), _mm_mul_ps(e1, bz)), _mm_mul_ps(e2, cz));
  const __m128 det_neg = _mm_cmplt_ps(det, zero);
  miss = _mm_or_ps(miss, _mm_or_ps(_mm_and_ps(det_neg, _mm_cmpge_ps(t_scaled, zero)),
                                   _mm_andnot_ps(det_neg, _mm_cmple_ps(t_scaled, zero))));
  const __m128 inv_det = _mm_div_ps(splat(1.0f), det);  // DIVPS: correctly rounded, as 1.0f / det
  const __m128 t = _mm_mul_ps(t_scaled, inv_det);
  miss = _mm_or_ps(miss, _mm_cmpnlt_ps(t, splat(tmax)));  // !(t < tmax)

  // pbrt-v3 section 3.9.6, the bound delta_t on the error of t, term by term as in the scalar test.
  const __m128 max_z = max4(abs4(az), abs4(bz), abs4(cz));
  const __m128 max_x = max4(abs4(ax), abs4(bx), abs4(cx));
  const __m128 max_y = max4(abs4(ay), abs4(by), abs4(cy));
  const __m128 delta_z = _mm_mul_ps(splat(gamma_bound(3)), max_z);
  const __m128 delta_x = _mm_mul_ps(splat(gamma_bound(5)), _mm_add_ps(max_x, max_z));
  const __m128 delta_y = _mm_mul_ps(splat(gamma_bound(5)), _mm_add_ps(max_y, max_z));
  const __m128 delta_e =
      _mm_mul_ps(splat(2.0f),
                 _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_mul_ps(splat(gamma_bound(2)), max_x), max_y),
                                       _mm_mul_ps(delta_y, max_x)),
                            _mm_mul_ps(delta_x, max_y)));
  const __m128 max_e = max4(abs4(e0), abs4(e1), abs4(e2));
  const __m128 delta_t = _mm_mul_ps(
      _mm_mul_ps(splat(3.0f),
                 _mm_add_ps(_mm_add_ps(_mm_mul_ps(_mm_mul_ps(splat(gamma_bound(3)), max_e), max_z),
                                       _mm_mul_ps(delta_e, max_z)),
                            _mm_mul_ps(delta_z, max_e))),
      abs4(inv_det));
  // A hit with t <= delta_t is decided by the scalar test (triangle_t_certain, in double).
  const __m128 uncertain = _mm_andnot_ps(miss, _mm_cmple_ps(t, delta_t));
  const int hit_mask = ~_mm_movemask_ps(_mm_or_ps(miss, uncertain)) & lanes;
  const int scalar_mask = _mm_movemask_ps(_mm_or_ps(to_scalar_zero, uncertain)) & lanes;
  if (kAnyHit && hit_mask != 0)
    return std::countr_zero(static_cast<unsigned>(hit_mask));  // hit unset
  if ((hit_mask | scalar_mask) == 0) return -1;

  // The lanes in order, each against the best t so far (the scalar loop's order).
  alignas(16) float ts[4], b0[4], b1[4], b2[4];
  _mm_store_ps(ts, t);
  _mm_store_ps(b0, _mm_mul_ps(e0, inv_det));
  _mm_store_ps(b1, _mm_mul_ps(e1, inv_det));
  _mm_store_ps(b2, _mm_mul_ps(e2, inv_det));
  return triangle_detail::accept_lanes<kAnyHit>(r.ray, &g, hit_mask, scalar_mask, ts, b0, b1, b2, tmax, hit);
}

#else

struct WatertightRay4 {
  const WatertightRay& ray;
  explicit WatertightRay4(const WatertightRay& r) : ray(r) {}
};

template <bool kAnyHit>
inline int intersect_triangle4(const WatertightRay4& r, const Triangle4& g, int lanes, float tmax,
                               TriangleHit& hit) {
  return intersect_triangle4_scalar<kAnyHit>(r.ray, g, lanes, tmax, hit);
}

#endif

}  // namespace ris
