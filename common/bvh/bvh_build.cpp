// bvh_build: the binned SAH build (see bvh.hpp for the overview).
//
// Per node (Wald, "On fast Construction of SAH-based Bounding Volume Hierarchies", RT 2007):
//  1. bin: each primitive's centroid falls into one of kBins bins per axis; a bin keeps the box of
//     its primitives and their number;
//  2. sweep: the cost of the kBins - 1 planes between bins on each axis follows from two sweeps
//     over the bins (surface area heuristic, MacDonald and Booth 1990); the cheapest wins, unless a
//     leaf is cheaper;
//  3. partition the primitive references in place (two pointers that meet, Hoare's scheme), and
//     gather each side's centroid bounds on the way, which the children's binning needs.
// The primitive references (32 bytes, Embree's PrimRef layout), bins and the SSE operations of
// binning are in bvh_binning.hpp.
//
// Two threads (Wald 2007, section 4, "horizontal" then "vertical" parallelism): near the root, where
// there are few nodes but many primitives, each node's primitives are binned in fixed chunks on all
// threads, and the chunks' bins merged; below, the subtrees of at most `task_size` primitives are
// independent tasks handed out largest first, each built into its own region of one scratch array,
// and the regions are stitched into one depth-first layout. Bins merge by min, max and integer
// sums, in chunk order, and the chunks do not depend on the thread count: the tree is the same for
// any number of threads.
#include "common/bvh/bvh.hpp"
#include "common/bvh/bvh_binning.hpp"
#include "common/bvh/bvh_parallel.hpp"

#include <algorithm>
#include <numeric>

namespace ris {
namespace {

using namespace bvh_binning;

constexpr int kMaxLeaf = 8;             // leaves hold at most this many primitives...
constexpr int kMaxDegenerateLeaf = 16;  // ...unless their centroids coincide and splitting cannot help
constexpr double kTraversalCost = 1.0;  // relative to one primitive test (SAH, MacDonald and Booth 1990)
constexpr int kMaxSahDepth = 32;        // deeper, split at the object median: depth stays below 64
constexpr uint32_t kChunk = 16384;      // nodes this large are binned in chunks of this size
constexpr uint32_t kMinTask = 4096;     // subtree tasks are not made smaller than this

double half_area(const Aabb& b) {
  if (b.empty()) return 0.0;
  glm::dvec3 e = glm::dvec3(b.hi) - glm::dvec3(b.lo);
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

// A node to be built: its primitives [begin, end), their box and their centroids' box.
struct Range {
  uint32_t begin, end;
  Aabb box, cbox;
  uint32_t size() const { return end - begin; }
};

class Builder {
 public:
  // group: primitives tested at once in a leaf (the SAH counts a leaf's tests as ceil(n / group)).
  Builder(BigVector<PrimRef>& refs, int threads, uint32_t group)
      : refs_(refs), threads_(threads), group_(group) {}

  // The whole tree: the top levels here (with binning on all threads), the subtrees below as tasks.
  // built() runs between the parallel build and the stitch, when the references are in leaf order
  // and no longer needed (build_from takes the order and releases them there: the arrays alive at
  // once stay fewer).
  template <typename Built>
  int build_tree(const Range& root, BigVector<BvhNode>& nodes, Built&& built) {
    // A few tasks per thread, so that the largest-first order can even out their sizes.
    task_size_ = threads_ == 1 ? root.size() : std::max(kMinTask, root.size() / (4 * uint32_t(threads_)));
    const int top_root = build_top(root, 0);
    std::vector<size_t> by_size(tasks_.size());
    std::iota(by_size.begin(), by_size.end(), size_t(0));
    std::stable_sort(by_size.begin(), by_size.end(),
                     [&](size_t a, size_t b) { return tasks_[a].range.size() > tasks_[b].range.size(); });
    // A binary tree of n leaves has 2n - 1 nodes: the task over primitives [begin, end) fills
    // the region [2 begin, 2 end) of one scratch array (the tasks' ranges are disjoint).
    BigVector<BvhNode> scratch(2 * size_t(root.size()));
    parallel_for(tasks_.size(), threads_, 1, [&](size_t first, size_t last) {
      for (size_t k = first; k < last; ++k) {
        Task& t = tasks_[by_size[k]];
        t.nodes = Slab<BvhNode>{scratch.data() + 2 * size_t(t.range.begin)};
        t.depth = build(t.range, t.level, t.nodes);
      }
    });
    built();
    // Stitch: the top nodes depth first, each task's array where its subtree goes.
    size_t total = top_.size();
    for (const Task& t : tasks_) total += t.nodes.size() - 1;  // a task replaces its top node
    nodes.resize(total);
    place(top_root, 0, nodes);
    parallel_for(tasks_.size(), threads_, 1, [&](size_t first, size_t last) {
      for (size_t k = first; k < last; ++k) {
        const Task& t = tasks_[k];
        for (size_t i = 0; i < t.nodes.size(); ++i) {
          BvhNode node = t.nodes[i];
          if (node.count == 0) node.offset += t.base;  // built as if it started at index 0
          nodes[t.base + i] = node;
        }
      }
    });
    return depth_of(top_root);
  }

 private:
  struct Task {
    Range range;
    int level;  // depth of its root in the whole tree
    Slab<BvhNode> nodes{nullptr};
    int depth = 0;
    uint32_t base = 0;
  };
  struct TopNode {
    BvhNode node;
    int child[2] = {-1, -1};
    int task = -1;  // >= 0: the subtree is that task
  };

  int build_top(const Range& r, int depth) {
    const int self = static_cast<int>(top_.size());
    top_.push_back(TopNode{leaf(r), {-1, -1}, -1});
    if (r.size() <= task_size_) {
      top_[self].task = static_cast<int>(tasks_.size());
      tasks_.push_back(Task{r, depth, {}});
      return self;
    }
    Range a, b;
    uint8_t axis;
    if (!split(r, depth, threads_, a, b, axis)) return self;
    top_[self].node.count = 0;
    top_[self].node.axis = axis;
    const int left = build_top(a, depth + 1);
    const int right = build_top(b, depth + 1);
    top_[self].child[0] = left, top_[self].child[1] = right;
    return self;
  }

  // Writes the top node i and what lies below it from index `at`; returns the index after them.
  uint32_t place(int i, uint32_t at, BigVector<BvhNode>& nodes) {
    const TopNode& t = top_[i];
    if (t.task >= 0) {
      tasks_[t.task].base = at;
      return at + static_cast<uint32_t>(tasks_[t.task].nodes.size());
    }
    nodes[at] = t.node;
    if (t.node.count > 0) return at + 1;
    const uint32_t second = place(t.child[0], at + 1, nodes);
    nodes[at].offset = second;
    return place(t.child[1], second, nodes);
  }

  int depth_of(int i) const {
    const TopNode& t = top_[i];
    if (t.task >= 0) return tasks_[t.task].depth;
    if (t.node.count > 0) return 1;
    return 1 + std::max(depth_of(t.child[0]), depth_of(t.child[1]));
  }

  static BvhNode leaf(const Range& r) {
    return BvhNode{r.box.lo, r.begin, r.box.hi, static_cast<uint16_t>(r.size()), 0, 0};
  }

  // Appends the subtree of r to out in depth-first order (one thread); returns its depth.
  int build(const Range& r, int depth, Slab<BvhNode>& out) {
    const uint32_t self = static_cast<uint32_t>(out.size());
    out.push_back(leaf(r));
    Range a, b;
    uint8_t axis;
    if (!split(r, depth, 1, a, b, axis)) return 1;
    out[self].count = 0;
    out[self].axis = axis;
    const int dl = build(a, depth + 1, out);
    out[self].offset = static_cast<uint32_t>(out.size());
    const int dr = build(b, depth + 1, out);
    return 1 + std::max(dl, dr);
  }

  // Divides r into a and b (false: r stays a leaf).
  bool split(const Range& r, int depth, int threads, Range& a, Range& b, uint8_t& split_axis) {
    const uint32_t n = r.size();
    if (n <= 1) return false;
    const Vec3 ext = r.cbox.extent();
    int axis = ext.x > ext.y ? (ext.x > ext.z ? 0 : 2) : (ext.y > ext.z ? 1 : 2);
    uint32_t mid = r.begin;
    bool done = false;
    if (depth < kMaxSahDepth) {
      done = sah_split(r, threads, mid, axis, a, b);
      if (!done && n <= kMaxDegenerateLeaf) return false;  // a leaf is cheaper, or no plane divides
    } else if (n <= kMaxLeaf) {
      return false;
    }
    if (!done) {
      // Object median: always divides, and keeps degenerate inputs logarithmic in depth.
      mid = r.begin + n / 2;
      std::nth_element(refs_.begin() + r.begin, refs_.begin() + mid, refs_.begin() + r.end,
                       [&](const PrimRef& p, const PrimRef& q) { return p.centroid(axis) < q.centroid(axis); });
      a = bounds_of(r.begin, mid);
      b = bounds_of(mid, r.end);
    }
    split_axis = static_cast<uint8_t>(axis);
    return true;
  }

  Range bounds_of(uint32_t begin, uint32_t end) const {
    Box4 box = Box4::empty(), cbox = Box4::empty();
    for (uint32_t i = begin; i < end; ++i) {
      box.extend(refs_[i].lo4(), refs_[i].hi4());
      cbox.extend(refs_[i].centroid4());
    }
    return Range{begin, end, box.aabb(), cbox.aabb()};
  }

  // The best of the 3 x (nb - 1) bin planes by the SAH. On success partitions the range and
  // returns the children; fails when no plane beats a leaf (for small n) or none divides.
  bool sah_split(const Range& r, int threads, uint32_t& mid, int& axis, Range& a, Range& b) {
    const uint32_t n = r.size();
    // Small nodes use fewer bins: clearing and sweeping 3 x 16 bins would cost more than the node.
    const BinMapping map(r.cbox, static_cast<int>(std::clamp<uint32_t>(n, 4, kBins)));
    const int nb = map.nb;
    Bins bins;
    bin(r, map, threads, bins);

    double best_cost = kInfinity;
    int best_axis = -1, best_plane = -1;
    const double inv_area = 1.0 / half_area(r.box);
    for (int ax = 0; ax < 3; ++ax) {
      if (!map.splits(ax)) continue;
      // Sweep from the right, then from the left: cost of each plane between bins k-1 and k.
      double right_cost[kBins];
      Box4 acc = Box4::empty();
      uint32_t cnt = 0;
      for (int k = nb - 1; k > 0; --k) {
        acc.extend(bins.box[ax][k]);
        cnt += bins.count[ax][k];
        right_cost[k] = tests(cnt) * half_area(acc.aabb());
      }
      acc = Box4::empty();
      cnt = 0;
      for (int k = 1; k < nb; ++k) {
        acc.extend(bins.box[ax][k - 1]);
        cnt += bins.count[ax][k - 1];
        if (cnt == 0 || cnt == n) continue;
        const double cost =
            kTraversalCost + (tests(cnt) * half_area(acc.aabb()) + right_cost[k]) * inv_area;
        if (cost < best_cost) best_cost = cost, best_axis = ax, best_plane = k;
      }
    }
    if (best_axis < 0) return false;
    if (n <= kMaxLeaf && best_cost >= tests(n)) return false;

    axis = best_axis;
    mid = partition(r, map, axis, best_plane, a.cbox, b.cbox);
    Box4 lbox = Box4::empty(), rbox = Box4::empty();
    for (int k = 0; k < nb; ++k) (k < best_plane ? lbox : rbox).extend(bins.box[axis][k]);
    a.begin = r.begin, a.end = mid, a.box = lbox.aabb();
    b.begin = mid, b.end = r.end, b.box = rbox.aabb();
    return mid != r.begin && mid != r.end;
  }

  // Every primitive of r into its bin on each axis. Large nodes go in chunks of kChunk, each into
  // its own bins (on `threads` threads), merged in chunk order: the same bins for any thread count.
  void bin(const Range& r, const BinMapping& map, int threads, Bins& out) const {
    out.clear(map.nb);
    if (r.size() < 2 * kChunk) {
      bin_range(r.begin, r.end, map, out);
      return;
    }
    const size_t chunks = (r.size() + kChunk - 1) / kChunk;
    std::vector<Bins> part(chunks);
    parallel_for(chunks, threads, 1, [&](size_t first, size_t last) {
      for (size_t c = first; c < last; ++c) {
        part[c].clear(map.nb);
        const uint32_t begin = r.begin + static_cast<uint32_t>(c) * kChunk;
        bin_range(begin, std::min(r.end, begin + kChunk), map, part[c]);
      }
    });
    for (const Bins& p : part) out.merge(p, map.nb);
  }

  void bin_range(uint32_t begin, uint32_t end, const BinMapping& map, Bins& bins) const {
    for (uint32_t i = begin; i < end; ++i) {
      const PrimRef& p = refs_[i];
      const F4 lo = p.lo4(), hi = p.hi4();
      int k[4];
      map.bins_of(lo * F4::splat(0.5f) + hi * F4::splat(0.5f), k);
      for (int a = 0; a < 3; ++a) {
        bins.box[a][k[a]].extend(lo, hi);
        ++bins.count[a][k[a]];
      }
    }
  }

  // Hoare's partition: from the left, skip what belongs left; from the right, skip what belongs
  // right; swap the two that stopped. Returns the first index of the right side.
  uint32_t partition(const Range& r, const BinMapping& map, int axis, int plane, Aabb& lcbox, Aabb& rcbox) {
    Box4 lc = Box4::empty(), rc = Box4::empty();
    uint32_t i = r.begin, j = r.end;
    F4 c;
    auto goes_left = [&](const PrimRef& p) {
      int k[4];
      c = p.centroid4();
      map.bins_of(c, k);
      return k[axis] < plane;
    };
    for (;;) {
      while (i < j && goes_left(refs_[i])) lc.extend(c), ++i;
      while (i < j && !goes_left(refs_[j - 1])) rc.extend(c), --j;
      if (i == j) break;
      std::swap(refs_[i], refs_[j - 1]);  // both are tested again, now on their own side
    }
    lcbox = lc.aabb();
    rcbox = rc.aabb();
    return i;
  }

  // The SAH's cost of testing n primitives of a leaf: the number of tests, of group_ at a time.
  double tests(uint32_t n) const { return double((n + group_ - 1) / group_); }

  BigVector<PrimRef>& refs_;
  int threads_;
  uint32_t group_;
  uint32_t task_size_ = 0;
  std::vector<TopNode> top_;
  std::vector<Task> tasks_;
};

bool finite_box(const Aabb& b) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(b.lo[i]) || !std::isfinite(b.hi[i])) return false;
  return !b.empty();
}

// The references of the boxes that are finite and not empty, and the root's Range: in chunks on
// all threads (the boxes are counted first, so each chunk knows where its references go).
template <typename BoxOf>
BvhTree build_from(size_t count, BoxOf box_of, int threads, int leaf_group) {
  const uint32_t group = static_cast<uint32_t>(std::max(1, leaf_group));
  threads = bvh_thread_count(threads);
  BvhTree tree;
  const size_t chunks = (count + kChunk - 1) / kChunk;
  std::vector<uint32_t> first(chunks + 1, 0);
  parallel_for(chunks, threads, 1, [&](size_t c0, size_t c1) {
    for (size_t c = c0; c < c1; ++c)
      for (size_t i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) first[c + 1] += finite_box(box_of(i));
  });
  std::partial_sum(first.begin(), first.end(), first.begin());
  if (first[chunks] == 0) return tree;
  BigVector<PrimRef> refs(first[chunks]);
  std::vector<Box4> box(chunks, Box4::empty()), cbox(chunks, Box4::empty());
  parallel_for(chunks, threads, 1, [&](size_t c0, size_t c1) {
    for (size_t c = c0; c < c1; ++c) {
      uint32_t at = first[c];
      for (size_t i = c * kChunk; i < std::min(count, (c + 1) * kChunk); ++i) {
        const Aabb b = box_of(i);
        if (!finite_box(b)) continue;
        PrimRef& p = refs[at++];
        p = PrimRef{b.lo, static_cast<uint32_t>(i), b.hi, 0.0f};
        box[c].extend(p.lo4(), p.hi4());
        cbox[c].extend(p.centroid4());
      }
    }
  });
  Box4 root_box = Box4::empty(), root_cbox = Box4::empty();
  for (size_t c = 0; c < chunks; ++c) root_box.extend(box[c]), root_cbox.extend(cbox[c]);

  Builder builder(refs, threads, group);
  // The leaf order, then the references released before the nodes are stitched into one array (on
  // a 1M-triangle mesh the World's peak was there: bench_load, 7 bytes per triangle lower).
  auto take_order = [&] {
    tree.order.resize(refs.size());
    parallel_for(refs.size(), threads, kChunk, [&](size_t i0, size_t i1) {
      for (size_t i = i0; i < i1; ++i) tree.order[i] = refs[i].id;
    });
    refs = BigVector<PrimRef>();
  };
  tree.depth = builder.build_tree(Range{0, first[chunks], root_box.aabb(), root_cbox.aabb()},
                                  tree.nodes, take_order);
  return tree;
}

}  // namespace

double bvh_sah_cost(std::span<const BvhNode> nodes, int leaf_group) {
  const uint32_t group = static_cast<uint32_t>(std::max(1, leaf_group));
  if (nodes.empty()) return 0.0;
  const double root = half_area(Aabb{nodes[0].lo, nodes[0].hi});
  if (!(root > 0.0)) return 0.0;
  double cost = 0.0;
  for (const BvhNode& n : nodes) {
    const double p = half_area(Aabb{n.lo, n.hi}) / root;
    cost += n.count == 0 ? kTraversalCost * p : double((n.count + group - 1) / group) * p;
  }
  return cost;
}

BvhTree build_bvh_tree(const std::vector<Aabb>& boxes, int threads, int leaf_group) {
  return build_from(
      boxes.size(), [&](size_t i) { return boxes[i]; }, threads, leaf_group);
}

BvhTree build_bvh_tree(const std::vector<Triangle>& triangles, int threads, int leaf_group) {
  return build_from(
      triangles.size(), [&](size_t i) { return triangles[i].bounds(); }, threads, leaf_group);
}

}  // namespace ris
