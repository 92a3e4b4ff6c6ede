// bvh_wide: the fast layouts of the triangle tree, four or eight children per node, whose boxes
// are tested all at once.
//
// The idea stays the binary tree of bvh.hpp (build it, then trace it near child first); this is
// the same tree stored differently. Collapsing (Wald, Benthin and Boulos, "Getting Rid of Packets",
// RT 2008; Dammertz, Hanika and Keller, "Shallow Bounding Volume Hierarchies", HPG 2008): a node
// takes its binary node's two children, then repeatedly replaces the child of largest surface
// area that is an inner node by that node's two children, until it has W or only leaves left.
// For W = 4 the tree has about a third of the nodes and half the depth of the binary one, and one
// node's four boxes are tested by one SSE slab test (four lanes, one child each), which is where
// the speed comes from: a ray pays one node fetch and a handful of vector instructions for four
// boxes. W = 8 does the same with the eight lanes of AVX (Embree's BVH8 on AVX machines): a third
// fewer node visits again, so fewer of the memory stalls that dominate traversal.
//
// Layout: the boxes are stored "structure of arrays" (all W children's lo.x, then all hi.x, ...),
// so that one 16-byte (W = 4) or 32-byte (W = 8) load brings one plane of all the boxes into the
// lanes. An empty slot has the empty box (lo = +inf, hi = -inf), which no ray can enter.
//
// AVX is chosen at run time (cpu_has_avx), never at compile time: the 8-wide test is compiled for
// AVX alone (a function target attribute), so the program runs on any x86-64 and uses AVX where
// the processor has it. Every layout gives the same hits (tested), so images do not depend on it.
#pragma once

#include "common/bvh/bvh_memory.hpp"
#include "common/shapes/bounds.hpp"

#include <cstdint>
#include <span>
#include <type_traits>

// RIS_NO_SIMD (CMake: -DRIS_SIMD=OFF) leaves both out: the scalar code paths, which give the same
// trees and hits bit for bit (./ris test-scalar renders with both builds and compares the images).
#if !defined(RIS_NO_SIMD) && (defined(__SSE2__) || defined(_M_X64))
#include <emmintrin.h>
#define RIS_BVH4_SSE 1
#endif
#if !defined(RIS_NO_SIMD) && (defined(__GNUC__) || defined(__clang__)) && \
    (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define RIS_BVH8_AVX 1
#define RIS_TARGET_AVX __attribute__((target("avx")))
#else
#define RIS_TARGET_AVX
#endif

namespace ris {

struct BvhNode;  // common/bvh/bvh.hpp

template <int W>
struct alignas(64) BvhWideNode {
  static constexpr int kWidth = W;
  // bounds[2 * axis + 0] = lo of the W children on that axis, bounds[2 * axis + 1] = hi.
  float bounds[6][W];
  uint32_t child[W];  // inner child: its node index; leaf child: its first triangle
  uint16_t count[W];  // leaf child: its triangle count; 0 for an inner child or an empty slot
  uint8_t inner_mask;  // bit i set: child i is an inner node
  uint8_t leaf_mask;   // bit i set: child i is a leaf (neither bit: an empty slot)
  uint8_t pad[(64 - (30 * W + 2) % 64) % 64];  // written 0, so equal trees are equal bytes
};
using Bvh4Node = BvhWideNode<4>;
using Bvh8Node = BvhWideNode<8>;
static_assert(sizeof(Bvh4Node) == 128, "4-wide nodes are two cache lines");
static_assert(sizeof(Bvh8Node) == 256, "8-wide nodes are four cache lines");
static_assert(std::is_trivially_default_constructible_v<Bvh4Node> &&
                  std::is_trivially_default_constructible_v<Bvh8Node>,
              "resized without a pass over their memory");

// The W-wide tree of a binary one (nodes as build_bvh_tree returns them); the leaves keep their
// ranges into the binary tree's primitive order. Empty in, empty out. The subtrees below the top
// levels are collapsed on `threads` threads (0: all); the result does not depend on it.
template <int W>
BigVector<BvhWideNode<W>> collapse_to_wide(std::span<const BvhNode> binary, int threads = 1);
template <>
BigVector<Bvh4Node> collapse_to_wide<4>(std::span<const BvhNode> binary, int threads);
template <>
BigVector<Bvh8Node> collapse_to_wide<8>(std::span<const BvhNode> binary, int threads);

// Does this processor (and its operating system) run AVX instructions? Asked once.
bool cpu_has_avx();

// The slab test of common/shapes/bounds.hpp on the W boxes of a node: bit i of the result is set
// when the segment (0, tmax) meets child i's box, and t_enter[i] is then its entry distance.
// slab_test_wide_scalar is the reference, one box after the other; slab_test4 (SSE) and
// slab_test8 (AVX: call it only when cpu_has_avx()) give bit-identical answers (tested).
template <int W>
int slab_test_wide_scalar(const BvhWideNode<W>& node, const RaySlabs& ray, float tmax, float t_enter[W]);

inline int slab_test4(const Bvh4Node& node, const RaySlabs& ray, float tmax, float t_enter[4]) {
#ifdef RIS_BVH4_SSE
  // Per axis, the near plane of all four boxes is lo when the ray runs toward +axis, else hi: the
  // ray picks the array once (ray.neg), and one load brings that plane of four boxes into the four
  // lanes. _mm_set1_ps copies the ray's scalar into all four lanes.
  __m128 t0 = _mm_setzero_ps(), t1 = _mm_set1_ps(tmax);
  for (int a = 0; a < 3; ++a) {
    const __m128 o = _mm_set1_ps(ray.origin[a]), inv = _mm_set1_ps(ray.inv_dir[a]);
    const __m128 near_plane = _mm_load_ps(node.bounds[2 * a + ray.neg[a]]);
    const __m128 far_plane = _mm_load_ps(node.bounds[2 * a + 1 - ray.neg[a]]);
    const __m128 tn = _mm_mul_ps(_mm_sub_ps(near_plane, o), inv);
    const __m128 tf =
        _mm_mul_ps(_mm_mul_ps(_mm_sub_ps(far_plane, o), inv), _mm_set1_ps(kSlabFarScale));
    // The operand order matters for NaN (0 * inf, an origin on the slab plane of a parallel
    // ray): MAXPS and MINPS return their second operand when either is NaN, so the NaN never
    // replaces the running bound, exactly as the scalar "tn > t0 ? tn : t0" does.
    t0 = _mm_max_ps(tn, t0);
    t1 = _mm_min_ps(tf, t1);
  }
  _mm_storeu_ps(t_enter, t0);
  return _mm_movemask_ps(_mm_cmple_ps(t0, t1));  // the sign bits of the four lanes' "t0 <= t1"
#else
  return slab_test_wide_scalar<4>(node, ray, tmax, t_enter);
#endif
}

// The same in the eight lanes of AVX, operation for operation (VMAXPS and VMINPS treat NaN as
// MAXPS and MINPS do; _CMP_LE_OQ is CMPLEPS's "ordered, less or equal").
#ifdef RIS_BVH8_AVX
RIS_TARGET_AVX inline int slab_test8(const Bvh8Node& node, const RaySlabs& ray, float tmax,
                                     float t_enter[8]) {
  __m256 t0 = _mm256_setzero_ps(), t1 = _mm256_set1_ps(tmax);
  for (int a = 0; a < 3; ++a) {
    const __m256 o = _mm256_set1_ps(ray.origin[a]), inv = _mm256_set1_ps(ray.inv_dir[a]);
    const __m256 near_plane = _mm256_load_ps(node.bounds[2 * a + ray.neg[a]]);
    const __m256 far_plane = _mm256_load_ps(node.bounds[2 * a + 1 - ray.neg[a]]);
    const __m256 tn = _mm256_mul_ps(_mm256_sub_ps(near_plane, o), inv);
    const __m256 tf = _mm256_mul_ps(_mm256_mul_ps(_mm256_sub_ps(far_plane, o), inv),
                                    _mm256_set1_ps(kSlabFarScale));
    t0 = _mm256_max_ps(tn, t0);
    t1 = _mm256_min_ps(tf, t1);
  }
  _mm256_storeu_ps(t_enter, t0);
  return _mm256_movemask_ps(_mm256_cmp_ps(t0, t1, _CMP_LE_OQ));
}
#else
inline int slab_test8(const Bvh8Node& node, const RaySlabs& ray, float tmax, float t_enter[8]) {
  return slab_test_wide_scalar<8>(node, ray, tmax, t_enter);
}
#endif

}  // namespace ris
