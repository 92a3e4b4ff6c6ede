// bvh: the bounding volume hierarchy every chapter traces rays against.
//
// Structure (a student's map):
//  - build (bvh_build.cpp): top-down, binned surface area heuristic (Wald, "On fast Construction of
//    SAH-based Bounding Volume Hierarchies", RT 2007): centroids are binned into 16 bins on each
//    axis, the cheapest of the 3 x 15 planes wins, or a leaf when splitting costs more than
//    intersecting (for triangles, a leaf costs one test per group of four, the SAH of Embree's
//    Triangle4 leaves). The top levels are binned on all threads, the subtrees below are built as
//    parallel tasks; the tree is the same for any thread count. Its big arrays are BigVectors
//    (bvh_memory.hpp: huge pages, no zeroing).
//  - layout: nodes flattened depth first, 32 bytes each (pbrt-v3 LinearBVHNode): the first child
//    follows its parent, the node stores the index of the second; leaves store a range.
//  - traversal (bvh.cpp): a stack; at an inner node both children's boxes are tested (the robust
//    slab test of common/shapes/bounds.hpp, with the precomputed inverse direction), the nearer by
//    entry distance is visited first and the other pushed with its entry distance, so a pushed
//    node is dropped unopened once a closer hit is known. Leaves use the watertight triangle test
//    of common/shapes/triangle.hpp. Closest hit, and any hit for shadow rays. (pbrt-v3's loop,
//    where each node tests its own box and children go by the direction's sign on the split axis,
//    traced the benchmark's Cornell primary rays about 20% slower.)
//
// Motion: moving primitives get bounds over the whole shutter (common/shapes/primitive.hpp says
// exactly what those bounds guarantee) and are intersected at the ray's time.
//
// Layout: the triangle tree is traced either as built (BvhLayout::Binary, the loop above: the
// idea, kept as the readable reference) or collapsed into 4-wide nodes whose four boxes are tested
// in one SSE slab test (BvhLayout::Wide4), or 8-wide ones tested in one AVX slab test
// (BvhLayout::Wide8, the default where the processor has AVX, as Embree's BVH8): the same tree,
// fewer and wider nodes (common/bvh/bvh_wide.hpp). All give identical hits (tested).
//
// The scene's geometry goes into two trees: one over static triangles (the bulk), whose vertices
// are copied in leaf order so a leaf reads consecutive memory, and a small one over analytic and
// moving primitives, intersected through a switch on the shape. Infinite planes are kept outside
// both and tested one by one. A closest-hit query traces the triangles, then the shapes and the
// planes with the distance found so far; the closest triangle's record (its point with the error
// bound, its normal) is built only once it has won, not for one behind a closer shape or plane.
//
// Triangle leaves: the triangles are stored in groups of four (common/shapes/triangle4.hpp, 36
// bytes per lane) and tested four at a time by one SSE watertight test that gives bit-identical
// hits to the scalar one. A leaf's range is in lanes ("slots"): consecutive, placed so that a leaf
// of n triangles spans the fewest groups, ceil(n / 4) (a new group is started only when it would
// span more; the lanes skipped are padding). Small leaves share groups, each testing its own lanes.
// In the Wide8 layout a leaf tests its groups two at a time in the eight lanes of AVX
// (common/shapes/triangle8.hpp), the same hits as one group after the other.
//
// Primitive ids in Hit::prim: triangles [0, T), then shapes [T, T + S), then planes.
#pragma once

#include "common/bvh/bvh_memory.hpp"
#include "common/bvh/bvh_wide.hpp"
#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/plane.hpp"
#include "common/shapes/primitive.hpp"
#include "common/shapes/triangle.hpp"
#include "common/shapes/triangle4.hpp"

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

namespace ris {

struct BvhNode {
  Vec3 lo;          // box
  uint32_t offset;  // leaf: first primitive in the tree's order; inner: index of the second child
  Vec3 hi;
  uint16_t count;   // primitives in a leaf; 0 for an inner node
  uint8_t axis;     // inner: the split axis, for the near-child-first order
  uint8_t pad;      // always written 0 (no initialiser: an array of nodes can be allocated untouched)
};
static_assert(sizeof(BvhNode) == 32, "BVH nodes are 32 bytes");
static_assert(std::is_trivially_default_constructible_v<BvhNode>,
              "a BigVector of nodes is resized without a pass over its memory");

// A tree over boxes: nodes, and the primitive indices in leaf order.
struct BvhTree {
  BigVector<BvhNode> nodes;
  BigVector<uint32_t> order;
  int depth = 0;
};

// Builds the tree. Boxes that are empty or not finite are left out (they could never be hit
// meaningfully). threads = 0 means all hardware threads; the tree does not depend on it.
// leaf_group: primitives a leaf tests at once (4 for the triangle groups, Bvh's choice): the SAH
// then counts a leaf of n as ceil(n / leaf_group) tests, as Embree does for its Triangle4 leaves,
// so leaves fill their groups.
BvhTree build_bvh_tree(const std::vector<Aabb>& boxes, int threads = 0, int leaf_group = 1);
// The same over the triangles' boxes (without an array of boxes in between).
BvhTree build_bvh_tree(const std::vector<Triangle>& triangles, int threads = 0, int leaf_group = 1);

// The tree's SAH cost (MacDonald and Booth 1990) with the build's constants: the expected number of
// node visits (cost 1 each) plus primitive tests of a ray that meets the root box, by the ratio of
// surface areas. Lower is better; it measures the build's quality independently of any ray set.
// A leaf of n costs ceil(n / leaf_group) tests, as in build_bvh_tree.
double bvh_sah_cost(std::span<const BvhNode> nodes, int leaf_group = 1);

// Everything a scene gives the BVH. Triangles are static and in world space.
struct SceneGeometry {
  std::vector<Triangle> triangles;
  std::vector<ShapePrimitive> shapes;
  std::vector<Plane> planes;
};

enum class BvhLayout { Binary, Wide4, Wide8 };
// "binary", "wide4", "wide8": how tests and benchmarks name them.
const char* bvh_layout_name(BvhLayout layout);
// Wide8 where the processor has AVX, else Wide4 (the hits are the same in every layout).
BvhLayout fastest_bvh_layout();

class Bvh {
 public:
  Bvh() = default;
  // Wide8 without AVX falls back to Wide4 (layout() says which was built).
  explicit Bvh(const SceneGeometry& geometry, int threads = 0, BvhLayout layout = fastest_bvh_layout());
  // The same from a geometry the Bvh may consume: its triangles (and the leaf order) are released
  // once they are copied into the leaves, before the wide nodes are built, which is when a large
  // mesh's build peaks in memory (bench_load, 1M triangles: the World's peak 36 bytes per
  // triangle lower).
  explicit Bvh(SceneGeometry&& geometry, int threads = 0, BvhLayout layout = fastest_bvh_layout());

  // The closest hit in (0, ray.tmax) at ray.time; fills every field of hit.
  bool intersect(const Ray& ray, Hit& hit) const;
  // Is anything hit in (0, ray.tmax)? (shadow rays; stops at the first hit found)
  bool occluded(const Ray& ray) const;

  // Triangles in the tree (those with a finite, non-empty box).
  uint32_t triangle_count() const { return tri_count_; }
  // Lanes of the triangle groups: triangle_count() plus the padding of each leaf's last group.
  size_t triangle_slots() const { return 4 * tri4_.size(); }
  uint32_t primitive_count() const { return num_triangles_ + num_shapes_ + static_cast<uint32_t>(planes_.size()); }
  // Nodes of both trees (in the triangle tree's layout).
  size_t node_count() const;
  BvhLayout layout() const { return layout_; }
  int depth() const { return std::max(tri_depth_, shape_depth_); }
  // Memory of the triangle part: nodes, vertex groups in leaf order, and the original id of every
  // lane (padding included).
  size_t triangle_bytes() const;

 private:
  // Moves the leaves of the triangle tree to groups of four: fills tri4_ and tri_ids_ and makes
  // each leaf's offset its first lane.
  // Both constructors; release: the caller's triangles, emptied as soon as the leaves hold them.
  void build(const SceneGeometry& geometry, std::vector<Triangle>* release, int threads);
  void fill_triangle_groups(const std::vector<Triangle>& triangles, BvhTree& tree, int threads);
  template <bool kAnyHit>
  bool trace_triangles(const Ray& ray, const RaySlabs& slabs, float& tmax, uint32_t& best,
                       TriangleHit& best_hit) const;
  template <bool kAnyHit>
  bool trace_shapes(const Ray& ray, const RaySlabs& slabs, float& tmax, Hit& hit) const;
  bool intersect_primitive(uint32_t shape, const Ray& ray, float tmax, Hit& hit) const;
  bool intersect_placed(uint32_t shape, const Ray& ray, float tmax, Hit& hit) const;  // without the clip

  BvhLayout layout_ = BvhLayout::Wide4;  // the constructor sets it
  BigVector<BvhNode> tri_nodes_;    // Binary layout only
  BigVector<Bvh4Node> tri_nodes4_;  // Wide4 layout only
  BigVector<Bvh8Node> tri_nodes8_;  // Wide8 layout only
  BigVector<Triangle4> tri4_;       // in leaf order, each leaf a whole number of groups
  BigVector<uint32_t> tri_ids_;     // original index of each lane (padding: ~0u)
  BigVector<BvhNode> shape_nodes_;
  BigVector<uint32_t> shape_order_;
  std::vector<ShapePrimitive> shapes_;
  std::vector<glm::dmat4> to_world_, to_object_;  // of static shapes
  std::vector<uint8_t> in_world_space_;            // static and untransformed: no matrices
  std::vector<Plane> planes_;
  uint32_t num_triangles_ = 0, num_shapes_ = 0, tri_count_ = 0;
  int tri_depth_ = 0, shape_depth_ = 0;
};

}  // namespace ris
