// bvh: the scene's two trees and their traversal (see bvh.hpp for the overview).
#include "common/bvh/bvh.hpp"

#include "common/bvh/bvh_parallel.hpp"
#include "common/shapes/triangle8.hpp"

#include <bit>

namespace ris {
namespace {

constexpr int kStackSize = 64;  // the build keeps every tree shallower than this

// The traversal loop. At an inner node both children's boxes are tested (the robust slab test of
// common/shapes/bounds.hpp); the nearer one by entry distance is visited first and the other is
// pushed with its entry distance, so that a pushed node is dropped without a second box test once a
// closer hit has been found (the popped entry is compared with the current tmax, which is exactly
// the test slab_test would repeat). leaf(first, count) may shrink tmax, and returns true to stop.
template <typename LeafFn>
void traverse(const std::span<const BvhNode> nodes, const RaySlabs& slabs, const float& tmax, LeafFn&& leaf) {
  struct Entry {
    uint32_t node;
    float t_enter;
  };
  if (nodes.empty()) return;
  // A tree of one leaf (a scene's few shapes): its primitives are tested at once; the root's box
  // test would only repeat what their own tests decide (a conservative box culls no hit).
  if (nodes[0].count != 0) {
    leaf(nodes[0].offset, nodes[0].count);
    return;
  }
  float t_root;
  if (!slab_test(nodes[0].lo, nodes[0].hi, slabs, tmax, t_root)) return;
  Entry stack[kStackSize];
  int sp = 0;
  uint32_t index = 0;
  for (;;) {
    const BvhNode& node = nodes[index];
    if (node.count == 0) {
      uint32_t near = index + 1, far = node.offset;
      const BvhNode &a = nodes[near], &b = nodes[far];
      float ta, tb;
      bool hit_a = slab_test(a.lo, a.hi, slabs, tmax, ta);
      bool hit_b = slab_test(b.lo, b.hi, slabs, tmax, tb);
      if (hit_a && hit_b) {
        if (tb < ta) std::swap(near, far), std::swap(ta, tb);
        stack[sp++] = {far, tb};
        index = near;
        continue;
      }
      if (hit_a || hit_b) {
        index = hit_a ? near : far;
        continue;
      }
    } else if (leaf(node.offset, node.count)) {
      return;
    }
    do {
      if (sp == 0) return;
      --sp;
    } while (stack[sp].t_enter > tmax);
    index = stack[sp].node;
  }
}

// The box test of a wide node, by its width.
inline int slab_test_wide(const Bvh4Node& node, const RaySlabs& slabs, float tmax, float* t) {
  return slab_test4(node, slabs, tmax, t);
}
RIS_TARGET_AVX inline int slab_test_wide(const Bvh8Node& node, const RaySlabs& slabs, float tmax, float* t) {
  return slab_test8(node, slabs, tmax, t);
}

// The same loop over the wide layouts (common/bvh/bvh_wide.hpp). A node's W boxes are tested at
// once. One child hit: it is visited next. More: they are pushed, sorted by entry distance with the
// nearest on top, and the nearest is popped and visited next; each entry keeps its entry distance,
// so that a popped entry farther than the closest hit found so far is dropped unopened. Leaves are
// visited like nodes, as (first, count) entries. (Always inlined into traverse4 and trace_triangles8,
// so that the 8-wide loop is compiled for AVX as a whole, the leaf test included.)
template <typename Node, typename LeafFn>
[[gnu::always_inline]] inline void traverse_wide(const std::span<const Node> nodes, const RaySlabs& slabs,
                                                 const float& tmax, LeafFn&& leaf) {
  constexpr int W = Node::kWidth;
  struct Entry {
    uint32_t index;  // node index, or a leaf's first primitive
    uint32_t count;  // 0 for a node
    float t_enter;
  };
  if (nodes.empty()) return;
  Entry stack[(W - 1) * kStackSize + 1];  // each level leaves at most W - 1 (pushes W, pops one)
  int sp = 0;
  Entry cur{0, 0, 0.0f};
  for (;;) {
    if (cur.count == 0) {
      const Node& node = nodes[cur.index];
      alignas(32) float t[W];
      int mask = slab_test_wide(node, slabs, tmax, t) & (node.inner_mask | node.leaf_mask);
      if (mask != 0) {
        int i = std::countr_zero(static_cast<unsigned>(mask));  // the lowest set bit
        mask &= mask - 1;
        if (mask == 0) {  // the common case deep in the tree: one child
          cur = {node.child[i], node.count[i], t[i]};
          continue;
        }
        // Two or more: pushed and insertion-sorted in place, nearest on top, which is popped.
        const int base = sp;
        stack[sp++] = {node.child[i], node.count[i], t[i]};
        for (; mask != 0; mask &= mask - 1) {
          i = std::countr_zero(static_cast<unsigned>(mask));
          const Entry c{node.child[i], node.count[i], t[i]};
          int j = sp++;
          for (; j > base && stack[j - 1].t_enter < c.t_enter; --j) stack[j] = stack[j - 1];
          stack[j] = c;
        }
        cur = stack[--sp];
        continue;
      }
    } else if (leaf(cur.index, cur.count)) {
      return;
    }
    do {
      if (sp == 0) return;
      cur = stack[--sp];
    } while (cur.t_enter > tmax);
  }
}

template <typename LeafFn>
void traverse4(const std::span<const Bvh4Node> nodes, const RaySlabs& slabs, const float& tmax, LeafFn&& leaf) {
  traverse_wide(nodes, slabs, tmax, leaf);
}

// The Wide8 layout's leaves: their groups two at a time in the eight lanes of AVX
// (common/shapes/triangle8.hpp) and a last odd group in four, the same hits as one group after the
// other (trace_triangles' leaf for the other layouts). A function object, not a lambda: its call
// operator is compiled for AVX, so that the 8-wide test is inlined into it.
template <bool kAnyHit>
struct TriangleLeaf8 {
  const Triangle4* groups;
  const WatertightRay4& wray4;
  const WatertightRay8& wray8;
  float& tmax;
  uint32_t& best;
  TriangleHit& best_hit;
  bool& found;

  RIS_TARGET_AVX bool operator()(uint32_t first_slot, uint32_t count) const {
    const uint32_t end = first_slot + count;
    for (uint32_t g = first_slot / 4; 4 * g < end;) {
      // The leaf's lanes of this group, or of this group and the next, from lo.
      const uint32_t base = 4 * g;
      const uint32_t lo = std::max(first_slot, base) - base;
      TriangleHit h;
      int lane;
      if (base + 4 < end) {
        const uint32_t hi = std::min(end, base + 8) - base;
        lane = intersect_triangle8<kAnyHit>(wray8, groups + g, (0xff >> (8 - hi)) & (0xff << lo), tmax, h);
        g += 2;
      } else {
        const uint32_t hi = end - base;
        lane = intersect_triangle4<kAnyHit>(wray4, groups[g], (0xf >> (4 - hi)) & (0xf << lo), tmax, h);
        g += 1;
      }
      if (lane < 0) continue;
      found = true;
      if (kAnyHit) return true;
      tmax = h.t;
      best = base + uint32_t(lane);
      best_hit = h;
    }
    return false;
  }
};

// The Wide8 layout's loop. Called only when cpu_has_avx().
template <bool kAnyHit>
RIS_TARGET_AVX bool trace_triangles8(const std::span<const Bvh8Node> nodes, const Triangle4* groups,
                                     const WatertightRay& wray, const RaySlabs& slabs, float& tmax, uint32_t& best,
                                     TriangleHit& best_hit) {
  const WatertightRay4 wray4(wray);
  const WatertightRay8 wray8(wray);
  bool found = false;
  traverse_wide(nodes, slabs, tmax, TriangleLeaf8<kAnyHit>{groups, wray4, wray8, tmax, best, best_hit, found});
  return found;
}

}  // namespace

Bvh::Bvh(const SceneGeometry& geometry, int threads, BvhLayout layout) : layout_(layout) {
  build(geometry, nullptr, threads);
}

Bvh::Bvh(SceneGeometry&& geometry, int threads, BvhLayout layout) : layout_(layout) {
  build(geometry, &geometry.triangles, threads);
}

void Bvh::build(const SceneGeometry& geometry, std::vector<Triangle>* release, int threads) {
  num_triangles_ = static_cast<uint32_t>(geometry.triangles.size());
  num_shapes_ = static_cast<uint32_t>(geometry.shapes.size());

  // Triangles: tree, then vertices copied in leaf order into groups of four (both on all threads).
  threads = bvh_thread_count(threads);
  BvhTree tree = build_bvh_tree(geometry.triangles, threads, 4);
  tri_count_ = static_cast<uint32_t>(tree.order.size());
  fill_triangle_groups(geometry.triangles, tree, threads);
  tree.order = BigVector<uint32_t>();  // the leaves' ids are in tri_ids_ now
  if (release) *release = std::vector<Triangle>();
  if (layout_ == BvhLayout::Wide8 && !cpu_has_avx()) layout_ = BvhLayout::Wide4;
  if (layout_ == BvhLayout::Wide8)
    tri_nodes8_ = collapse_to_wide<8>(tree.nodes, threads);
  else if (layout_ == BvhLayout::Wide4)
    tri_nodes4_ = collapse_to_wide<4>(tree.nodes, threads);
  else
    tri_nodes_ = std::move(tree.nodes);
  tri_depth_ = tree.depth;

  // Shapes: their world bounds over the shutter.
  shapes_ = geometry.shapes;
  std::vector<Aabb> boxes(shapes_.size());
  to_world_.resize(shapes_.size());
  to_object_.resize(shapes_.size());
  in_world_space_.resize(shapes_.size());
  for (size_t i = 0; i < shapes_.size(); ++i) {
    boxes[i] = shapes_[i].world_bounds();
    to_world_[i] = glm::dmat4(shapes_[i].to_world);
    to_object_[i] = glm::inverse(to_world_[i]);
    // A static shape without a transform (a sphere, a disc) is intersected as it is: mapping the
    // ray through identity matrices in double cost 5 % of a path on a scene with one sphere. Not
    // a box: its hits near the edges are moved inside the faces on the transformed path only.
    in_world_space_[i] = !shapes_[i].moves() && to_world_[i] == glm::dmat4(1.0) &&
                         !std::holds_alternative<Box>(shapes_[i].shape);
  }
  tree = build_bvh_tree(boxes, threads);
  shape_nodes_ = std::move(tree.nodes);
  shape_order_ = std::move(tree.order);
  shape_depth_ = tree.depth;
  planes_ = geometry.planes;
}

void Bvh::fill_triangle_groups(const std::vector<Triangle>& triangles, BvhTree& tree, int threads) {
  // The leaves in node order; a leaf's offset becomes its first lane. A leaf of n triangles that
  // would span more than ceil(n / 4) groups from the next free lane starts a new group instead.
  struct Leaf {
    uint32_t first, slot, count;  // first in tree.order, first lane, triangles
  };
  std::vector<Leaf> leaves;
  auto groups = [](uint32_t lanes) { return (lanes + 3) / 4; };
  uint32_t slots = 0;
  for (BvhNode& node : tree.nodes) {
    if (node.count == 0) continue;
    if (groups(slots % 4 + node.count) > groups(node.count)) slots = 4 * groups(slots);
    leaves.push_back({node.offset, slots, node.count});
    node.offset = slots;
    slots += node.count;
  }
  // Every lane padding first, then the leaves' lanes (leaves that share a group write other lanes).
  tri4_.resize(groups(slots));
  tri_ids_.resize(4 * tri4_.size());
  parallel_for(tri4_.size(), threads, 4096, [&](size_t first, size_t last) {
    for (size_t g = first; g < last; ++g)
      for (int lane = 0; lane < 4; ++lane) {
        tri4_[g].set(lane, Triangle4::padding());
        tri_ids_[4 * g + lane] = ~0u;
      }
  });
  parallel_for(leaves.size(), threads, 1024, [&](size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      const Leaf& leaf = leaves[k];
      for (uint32_t j = 0; j < leaf.count; ++j) {
        const uint32_t slot = leaf.slot + j, id = tree.order[leaf.first + j];
        tri_ids_[slot] = id;
        tri4_[slot / 4].set(slot % 4, triangles[id]);
      }
    }
  });
}

size_t Bvh::triangle_bytes() const {
  return tri_nodes_.size() * sizeof(BvhNode) + tri_nodes4_.size() * sizeof(Bvh4Node) +
         tri_nodes8_.size() * sizeof(Bvh8Node) +
         tri4_.size() * sizeof(Triangle4) + tri_ids_.size() * sizeof(uint32_t);
}

size_t Bvh::node_count() const {
  return tri_nodes_.size() + tri_nodes4_.size() + tri_nodes8_.size() + shape_nodes_.size();
}

const char* bvh_layout_name(BvhLayout layout) {
  return layout == BvhLayout::Wide8 ? "wide8" : layout == BvhLayout::Wide4 ? "wide4" : "binary";
}

BvhLayout fastest_bvh_layout() { return cpu_has_avx() ? BvhLayout::Wide8 : BvhLayout::Wide4; }

template <bool kAnyHit>
bool Bvh::trace_triangles(const Ray& ray, const RaySlabs& slabs, float& tmax, uint32_t& best,
                          TriangleHit& best_hit) const {
  if (tri4_.empty()) return false;
  const WatertightRay wray(ray);
  if (layout_ == BvhLayout::Wide8)
    return trace_triangles8<kAnyHit>(tri_nodes8_, tri4_.data(), wray, slabs, tmax, best, best_hit);
  const WatertightRay4 wray4(wray);
  bool found = false;
  // A leaf's groups in order; within a group the lanes in order (the closest hit of the group,
  // ties to the lowest lane): the same hits as the scalar test on each triangle in leaf order.
  auto leaf = [&](uint32_t first_slot, uint32_t count) __attribute__((always_inline)) {
    const uint32_t end = first_slot + count;
    for (uint32_t g = first_slot / 4; 4 * g < end; ++g) {
      // The leaf's lanes of this group, [lo, hi).
      const uint32_t base = 4 * g;
      const uint32_t lo = std::max(first_slot, base) - base, hi = std::min(end, base + 4) - base;
      const int lanes = (0xf >> (4 - hi)) & (0xf << lo);
      TriangleHit h;
      const int lane = intersect_triangle4<kAnyHit>(wray4, tri4_[g], lanes, tmax, h);
      if (lane < 0) continue;
      found = true;
      if (kAnyHit) return true;
      tmax = h.t;
      best = 4 * g + uint32_t(lane);
      best_hit = h;
    }
    return false;
  };
  if (layout_ == BvhLayout::Wide4)
    traverse4(tri_nodes4_, slabs, tmax, leaf);
  else
    traverse(tri_nodes_, slabs, tmax, leaf);
  return found;
}

bool Bvh::intersect_primitive(uint32_t s, const Ray& ray, float tmax, Hit& hit) const {
  const ShapePrimitive& prim = shapes_[s];
  if (!prim.clip) return intersect_placed(s, ray, tmax, hit);
  // A CSG operand's surface (common/shapes/csg.hpp): a hit outside its region is passed, and the
  // ray goes on from just beyond it (offset robustly, in the ray's direction) to the next hit, as
  // many times as the leaf can meet a ray (max_ray_hits: two for a convex leaf, a plane included).
  Ray r = ray;
  const double dd = glm::dot(DVec3(ray.dir), DVec3(ray.dir));
  const int hits = max_ray_hits(prim.shape) + 1;
  for (int k = 0; k < hits; ++k) {
    const float t0 = static_cast<float>(glm::dot(DVec3(r.origin) - DVec3(ray.origin), DVec3(ray.dir)) / dd);
    Hit h;
    if (!intersect_placed(s, r, tmax - t0, h)) return false;
    if (prim.clip->region.inside(DVec3(h.p))) {
      hit = h;
      hit.t = t0 + h.t;
      if (prim.clip->flip) hit.ng = -hit.ng;
      return hit.t < tmax;
    }
    r.origin = offset_ray_origin(h.p, h.p_error, h.ng, ray.dir);
  }
  return false;
}

bool Bvh::intersect_placed(uint32_t s, const Ray& ray, float tmax, Hit& hit) const {
  const ShapePrimitive& prim = shapes_[s];
  if (in_world_space_[s]) {
    if (!intersect_shape(prim.shape, ray, tmax, hit)) return false;
    hit.time = ray.time;
    return true;
  }
  if (prim.moves()) {
    glm::dmat4 m(prim.motion(ray.time));
    return intersect_transformed(prim.shape, m, glm::inverse(m), ray, tmax, hit);
  }
  return intersect_transformed(prim.shape, to_world_[s], to_object_[s], ray, tmax, hit);
}

template <bool kAnyHit>
bool Bvh::trace_shapes(const Ray& ray, const RaySlabs& slabs, float& tmax, Hit& hit) const {
  bool found = false;
  traverse(shape_nodes_, slabs, tmax, [&](uint32_t first, uint32_t count) {
    for (uint32_t i = first; i < first + count; ++i) {
      Hit h;
      uint32_t s = shape_order_[i];
      if (intersect_primitive(s, ray, tmax, h)) {
        found = true;
        if (kAnyHit) return true;
        tmax = h.t;
        hit = h;
        hit.prim = num_triangles_ + s;
      }
    }
    return false;
  });
  return found;
}

bool Bvh::intersect(const Ray& ray, Hit& hit) const {
  float tmax = ray.tmax;
  uint32_t best = 0;
  TriangleHit th{};
  const RaySlabs slabs(ray.origin, ray.dir);  // for both trees
  // The closest triangle is only a candidate until the shapes and planes are traced: its record
  // (point, error bound, normal) is built once it has won, not for a triangle behind the sphere.
  bool triangle_won = trace_triangles<false>(ray, slabs, tmax, best, th);
  bool found = triangle_won;
  if (trace_shapes<false>(ray, slabs, tmax, hit)) found = true, triangle_won = false;
  for (uint32_t j = 0; j < planes_.size(); ++j) {
    Hit h;
    if (planes_[j].intersect(ray, tmax, h)) {
      found = true, triangle_won = false;
      tmax = h.t;
      hit = h;
      hit.prim = num_triangles_ + num_shapes_ + j;
    }
  }
  if (triangle_won) {
    const Triangle tri = tri4_[best / 4].get(best % 4);
    hit.t = th.t;
    hit.p = triangle_point(tri, th, hit.p_error);
    hit.ng = tri.normal();
    hit.uv = Vec2(th.b1, th.b2);
    hit.prim = tri_ids_[best];
    hit.time = ray.time;
  }
  return found;
}

bool Bvh::occluded(const Ray& ray) const {
  float tmax = ray.tmax;
  uint32_t best = 0;
  TriangleHit th{};
  const RaySlabs slabs(ray.origin, ray.dir);
  if (trace_triangles<true>(ray, slabs, tmax, best, th)) return true;
  Hit h;
  if (trace_shapes<true>(ray, slabs, tmax, h)) return true;
  for (const Plane& plane : planes_)
    if (plane.intersect(ray, tmax, h)) return true;
  return false;
}

}  // namespace ris
