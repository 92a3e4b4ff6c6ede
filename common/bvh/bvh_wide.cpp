// bvh_wide: collapsing the binary tree into W-wide nodes, and the scalar reference of the W-box
// slab test (see bvh_wide.hpp).
#include "common/bvh/bvh_wide.hpp"

#include "common/bvh/bvh.hpp"
#include "common/bvh/bvh_parallel.hpp"

#include <memory>

namespace ris {
namespace {

double half_area(const BvhNode& n) {
  const glm::dvec3 e = glm::dvec3(n.hi) - glm::dvec3(n.lo);
  return e.x * e.y + e.y * e.z + e.z * e.x;
}

// A binary node and the end of its subtree (depth first, a subtree is the index range [node, end)).
struct Kid {
  uint32_t node, end;
};

// The children of the W-wide node made from binary node b: a leaf root is its own single child;
// otherwise open the largest inner child until there are W (opening the largest is the SAH's
// choice: it is the one most rays enter). Returns their number.
template <int W>
int children_of(const std::span<const BvhNode> bin, Kid b, Kid kids[W]) {
  int n = 0;
  if (bin[b.node].count > 0) {
    kids[n++] = b;
  } else {
    kids[n++] = {b.node + 1, bin[b.node].offset};
    kids[n++] = {bin[b.node].offset, b.end};
  }
  while (n < W) {
    int open = -1;
    double best = -1.0;
    for (int i = 0; i < n; ++i) {
      const BvhNode& k = bin[kids[i].node];
      if (k.count == 0 && half_area(k) > best) best = half_area(k), open = i;
    }
    if (open < 0) break;
    const Kid k = kids[open];
    kids[open] = {k.node + 1, bin[k.node].offset};
    kids[n++] = {bin[k.node].offset, k.end};
  }
  return n;
}

// The node over kids: boxes, leaf ranges, masks (inner children's indices are left to the caller).
template <int W>
BvhWideNode<W> make_node(const std::span<const BvhNode> bin, const Kid kids[W], int n) {
  BvhWideNode<W> node{};
  for (int i = 0; i < W; ++i) {
    for (int a = 0; a < 3; ++a) {
      node.bounds[2 * a][i] = i < n ? bin[kids[i].node].lo[a] : kInfinity;  // empty slot: the empty box
      node.bounds[2 * a + 1][i] = i < n ? bin[kids[i].node].hi[a] : -kInfinity;
    }
  }
  for (int i = 0; i < n; ++i) {
    const BvhNode& k = bin[kids[i].node];
    if (k.count > 0) {
      node.child[i] = k.offset;
      node.count[i] = k.count;
      node.leaf_mask |= uint8_t(1u << i);
    } else {
      node.inner_mask |= uint8_t(1u << i);
    }
  }
  return node;
}

// Subtrees of at most this many binary nodes are collapsed as separate tasks (a constant, not a
// function of the thread count, so that the layout is the same for any number of threads).
constexpr uint32_t kTaskNodes = 8192;

template <int W>
struct Task {
  Kid root;
  Slab<BvhWideNode<W>> nodes{nullptr};
  size_t region = 0;  // where its region of the scratch array starts
  uint32_t base = 0;  // where its nodes land in the output
};

// At most one wide node per binary inner node, plus the root.
size_t max_nodes(Kid k) { return (k.end - k.node) / 2 + 1; }
struct Patch {
  uint32_t node, slot, task;  // out[node].child[slot] is the root of that task
};

// Fills node `at` of out from binary subtree b, and the subtrees below it (depth first). With tasks,
// inner children of at most kTaskNodes binary nodes become tasks instead (the top levels).
// Out: a BigVector (the top levels) or a Slab (a task).
template <int W, typename Out>
void collapse(const std::span<const BvhNode> bin, Kid b, uint32_t at, Out& out,
              std::vector<Task<W>>* tasks, std::vector<Patch>* patches) {
  Kid kids[W];
  const int n = children_of<W>(bin, b, kids);
  BvhWideNode<W> node = make_node<W>(bin, kids, n);
  bool below[W] = {};
  for (int i = 0; i < n; ++i) {
    if (!(node.inner_mask & (1u << i))) continue;
    if (tasks && kids[i].end - kids[i].node <= kTaskNodes) {
      patches->push_back({at, uint32_t(i), uint32_t(tasks->size())});
      tasks->push_back(Task<W>{kids[i], {}});
    } else {
      node.child[i] = static_cast<uint32_t>(out.size());
      out.emplace_back();
      below[i] = true;
    }
  }
  out[at] = node;
  for (int i = 0; i < n; ++i)
    if (below[i]) collapse<W>(bin, kids[i], node.child[i], out, tasks, patches);
}

template <int W>
BigVector<BvhWideNode<W>> collapse_tree(const std::span<const BvhNode> binary, int threads) {
  using Node = BvhWideNode<W>;
  BigVector<Node> out;
  if (binary.empty()) return out;
  // The top levels, then the tasks (each into its own region of a scratch array, its root first,
  // indices relative to the region), then the regions appended in task order with their inner
  // children's indices moved by where they land.
  std::vector<Task<W>> tasks;
  std::vector<Patch> patches;
  out.emplace_back();
  collapse<W>(binary, Kid{0, static_cast<uint32_t>(binary.size())}, 0, out, &tasks, &patches);
  size_t bound = 0;
  for (Task<W>& t : tasks) t.region = bound, bound += max_nodes(t.root);
  // In ordinary pages, not BigVector's huge ones: a task fills about a fifth of its region's bound,
  // and huge pages would make each region's filled part resident in steps of 2 MiB (measured on a
  // 1M-triangle mesh: 22 MiB of the World's peak). new Node[] leaves the memory untouched.
  const std::unique_ptr<Node[]> scratch(new Node[bound]);
  parallel_for(tasks.size(), bvh_thread_count(threads), 1, [&](size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      Task<W>& t = tasks[k];
      t.nodes = Slab<Node>{scratch.get() + t.region};
      t.nodes.emplace_back();
      collapse<W>(binary, t.root, 0, t.nodes, nullptr, nullptr);
    }
  });
  size_t total = out.size();
  for (Task<W>& t : tasks) t.base = static_cast<uint32_t>(total), total += t.nodes.size();
  for (const Patch& p : patches) out[p.node].child[p.slot] = tasks[p.task].base;
  out.resize(total);
  parallel_for(tasks.size(), bvh_thread_count(threads), 1, [&](size_t first, size_t last) {
    for (size_t k = first; k < last; ++k) {
      const Task<W>& t = tasks[k];
      for (size_t i = 0; i < t.nodes.size(); ++i) {
        Node node = t.nodes[i];
        for (int c = 0; c < W; ++c)
          if (node.inner_mask & (1u << c)) node.child[c] += t.base;
        out[t.base + i] = node;
      }
    }
  });
  return out;
}

}  // namespace

template <>
BigVector<Bvh4Node> collapse_to_wide<4>(const std::span<const BvhNode> binary, int threads) {
  return collapse_tree<4>(binary, threads);
}
template <>
BigVector<Bvh8Node> collapse_to_wide<8>(const std::span<const BvhNode> binary, int threads) {
  return collapse_tree<8>(binary, threads);
}

template <int W>
int slab_test_wide_scalar(const BvhWideNode<W>& node, const RaySlabs& ray, float tmax, float t_enter[W]) {
  int mask = 0;
  for (int i = 0; i < W; ++i) {
    const Vec3 lo(node.bounds[0][i], node.bounds[2][i], node.bounds[4][i]);
    const Vec3 hi(node.bounds[1][i], node.bounds[3][i], node.bounds[5][i]);
    if (slab_test(lo, hi, ray, tmax, t_enter[i])) mask |= 1 << i;
  }
  return mask;
}

template int slab_test_wide_scalar<4>(const Bvh4Node&, const RaySlabs&, float, float[4]);
template int slab_test_wide_scalar<8>(const Bvh8Node&, const RaySlabs&, float, float[8]);

bool cpu_has_avx() {
#ifdef RIS_BVH8_AVX
  // (__builtin_cpu_init first: this may run before libgcc's own constructor has, in static
  // initialisation; __builtin_cpu_supports checks the OS's YMM state too.)
  static const bool has = (__builtin_cpu_init(), __builtin_cpu_supports("avx"));
  return has;
#else
  return false;
#endif
}

}  // namespace ris
