// Tests of common/bvh: the BVH returns exactly what testing every primitive returns, on random
// scenes and on the hard ones (degenerate, coplanar, one primitive, empty, huge and tiny extents,
// axis-parallel rays, rays through vertices, moving primitives at random times).
#include <catch2/catch.hpp>

#include "common/bvh/bvh.hpp"
#include "common/rng.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <vector>

using namespace ris;

namespace {

Vec3 random_in(Pcg32& rng, Vec3 lo, Vec3 hi) {
  return lo + Vec3(rng.next_float(), rng.next_float(), rng.next_float()) * (hi - lo);
}
Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = safe_sqrt(1.0f - z * z);
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// The oracle: every primitive, in order, with the same primitive tests the BVH uses.
struct BruteForce {
  const SceneGeometry& g;

  bool intersect(const Ray& ray, Hit& hit) const {
    float tmax = ray.tmax;
    bool found = false;
    WatertightRay wr(ray);
    for (uint32_t i = 0; i < g.triangles.size(); ++i) {
      TriangleHit th;
      if (intersect_triangle(wr, g.triangles[i], tmax, th)) {
        tmax = th.t;
        hit.t = th.t;
        hit.prim = i;
        found = true;
      }
    }
    for (uint32_t i = 0; i < g.shapes.size(); ++i) {
      Hit h;
      if (shape_hit(i, ray, tmax, h)) {
        tmax = h.t;
        hit = h;
        hit.prim = uint32_t(g.triangles.size()) + i;
        found = true;
      }
    }
    for (uint32_t i = 0; i < g.planes.size(); ++i) {
      Hit h;
      if (g.planes[i].intersect(ray, tmax, h)) {
        tmax = h.t;
        hit = h;
        hit.prim = uint32_t(g.triangles.size() + g.shapes.size()) + i;
        found = true;
      }
    }
    return found;
  }
  // The hit of one primitive alone.
  bool hit_only(uint32_t prim, const Ray& ray, Hit& hit) const {
    uint32_t nt = uint32_t(g.triangles.size()), ns = uint32_t(g.shapes.size());
    if (prim < nt) {
      TriangleHit th;
      if (!intersect_triangle(WatertightRay(ray), g.triangles[prim], ray.tmax, th)) return false;
      hit.t = th.t;
      return true;
    }
    if (prim < nt + ns) return shape_hit(prim - nt, ray, ray.tmax, hit);
    return g.planes[prim - nt - ns].intersect(ray, ray.tmax, hit);
  }
  bool shape_hit(uint32_t i, const Ray& ray, float tmax, Hit& h) const {
    const ShapePrimitive& p = g.shapes[i];
    glm::dmat4 m(p.moves() ? p.motion(ray.time) : p.to_world);
    return intersect_transformed(p.shape, m, glm::inverse(m), ray, tmax, h);
  }
};

struct Counts {
  int rays = 0, hits = 0;
};

Counts compare(const SceneGeometry& g, const std::vector<Ray>& rays, BvhLayout layout);

// Every layout of the triangle tree (Wide8 is built as Wide4 on a processor without AVX).
constexpr BvhLayout kLayouts[] = {BvhLayout::Wide8, BvhLayout::Wide4, BvhLayout::Binary};

// Trace rays through both, in every layout of the triangle tree; t must agree exactly, and the
// BVH's primitive must itself be hit at t.
Counts compare(const SceneGeometry& g, const std::vector<Ray>& rays) {
  Counts c;
  for (BvhLayout layout : kLayouts) c = compare(g, rays, layout);
  return c;
}

Counts compare(const SceneGeometry& g, const std::vector<Ray>& rays, BvhLayout layout) {
  Bvh bvh(g, 2, layout);
  BruteForce brute{g};
  Counts c;
  for (const Ray& ray : rays) {
    INFO("layout " << bvh_layout_name(bvh.layout()));
    Hit hb, hv;
    bool fb = brute.intersect(ray, hb);
    bool fv = bvh.intersect(ray, hv);
    INFO("ray o=(" << ray.origin.x << "," << ray.origin.y << "," << ray.origin.z << ") d=(" << ray.dir.x << ","
                   << ray.dir.y << "," << ray.dir.z << ") tmax=" << ray.tmax << " time=" << ray.time);
    REQUIRE(fv == fb);
    REQUIRE(bvh.occluded(ray) == fb);
    ++c.rays;
    if (!fb) continue;
    ++c.hits;
    // Equal t, except where two primitives are hit within a few ulps of each other (a shared vertex
    // or edge): the box test may then cull the one whose rounded t is the smaller.
    INFO("t bvh " << std::hexfloat << hv.t << " brute " << hb.t << std::defaultfloat);
    REQUIRE(std::abs(hv.t - hb.t) <= 4.0f * (next_float_up(hb.t) - hb.t));
    Hit own;
    REQUIRE(brute.hit_only(hv.prim, ray, own));
    REQUIRE(own.t == hv.t);
    REQUIRE(hv.prim < bvh.primitive_count());
    REQUIRE(std::isfinite(hv.p.x));
    REQUIRE(std::abs(glm::length(hv.ng) - 1.0f) < 1e-5f);
  }
  return c;
}

std::vector<Ray> random_rays(Pcg32& rng, int n, Vec3 lo, Vec3 hi) {
  std::vector<Ray> rays;
  for (int i = 0; i < n; ++i) {
    Ray r;
    r.origin = random_in(rng, lo, hi);
    r.dir = random_dir(rng) * (0.5f + rng.next_float());
    r.tmax = (i % 3 == 0) ? rng.next_float() * glm::length(hi - lo) : kInfinity;
    r.time = rng.next_float();
    rays.push_back(r);
  }
  return rays;
}

std::vector<Triangle> random_triangles(Pcg32& rng, int n, Vec3 lo, Vec3 hi, float size) {
  std::vector<Triangle> tris;
  for (int i = 0; i < n; ++i) {
    Vec3 c = random_in(rng, lo, hi);
    float s = size * (0.1f + rng.next_float());
    tris.push_back({c + s * random_dir(rng), c + s * random_dir(rng), c + s * random_dir(rng)});
  }
  return tris;
}

}  // namespace

TEST_CASE("bvh nodes are 32 bytes and triangles cost under 128 bytes", "[unit]") {
  STATIC_REQUIRE(sizeof(BvhNode) == 32);
  STATIC_REQUIRE(sizeof(Bvh4Node) == 128);
  STATIC_REQUIRE(sizeof(Bvh8Node) == 256);
  Pcg32 rng(7, 1);
  SceneGeometry g;
  g.triangles = random_triangles(rng, 20000, Vec3(-1), Vec3(1), 0.02f);
  for (BvhLayout layout : kLayouts) {
    Bvh bvh(g, 1, layout);
    double per_tri = double(bvh.triangle_bytes()) / bvh.triangle_count();
    INFO("layout " << bvh_layout_name(bvh.layout()) << ": bytes per triangle " << per_tri << ", depth " << bvh.depth());
    CHECK(per_tri < 128.0);
    CHECK(bvh.depth() < 64);
  }
}

namespace {

// A random node: boxes anywhere in [-2, 2]^3, some flat or a point, some slots empty.
template <int W>
BvhWideNode<W> random_node(Pcg32& rng) {
  BvhWideNode<W> node{};
  for (int i = 0; i < W; ++i) {
    const bool empty = rng.next_float() < 0.15f;
    Vec3 a = random_in(rng, Vec3(-2), Vec3(2)), b = random_in(rng, Vec3(-2), Vec3(2));
    for (int k = 0; k < 3; ++k)
      if (rng.next_float() < 0.2f) b[k] = a[k];  // flat on this axis
    const Vec3 lo = glm::min(a, b), hi = glm::max(a, b);
    for (int k = 0; k < 3; ++k) {
      node.bounds[2 * k][i] = empty ? kInfinity : lo[k];
      node.bounds[2 * k + 1][i] = empty ? -kInfinity : hi[k];
    }
  }
  return node;
}

}  // namespace

// SIMD against scalar: the SSE (W = 4) and AVX (W = 8) slab tests must give the scalar one's
// answers bit for bit, on rays with axis-parallel directions (+0 and -0), origins exactly on slab
// planes (0 * inf = NaN) and inside, on and off flat boxes, with finite and infinite tmax.
template <int W, typename SlabTest>
void check_wide_slab_test(SlabTest&& slab_test_simd) {
  Pcg32 rng(23, 5);
  int hits = 0, nan_rays = 0;
  for (int k = 0; k < 20000; ++k) {
    const BvhWideNode<W> node = random_node<W>(rng);
    Vec3 o = random_in(rng, Vec3(-3), Vec3(3)), d = random_dir(rng);
    for (int a = 0; a < 3; ++a) {
      const float u = rng.next_float();
      if (u < 0.15f) d[a] = 0.0f;
      else if (u < 0.3f) d[a] = -0.0f;
      if (rng.next_float() < 0.2f) o[a] = node.bounds[2 * a + (rng.next_float() < 0.5f)][rng.next_bounded(W)];
    }
    if (!std::isfinite(o.x + o.y + o.z) || d == Vec3(0.0f)) continue;
    const RaySlabs slabs(o, d);
    const float tmax = k % 2 ? kInfinity : 4.0f * rng.next_float();
    alignas(32) float ts[W], tv[W];
    const int ms = slab_test_wide_scalar<W>(node, slabs, tmax, ts), mv = slab_test_simd(node, slabs, tmax, tv);
    INFO("ray " << k);
    REQUIRE(mv == ms);
    for (int i = 0; i < W; ++i) REQUIRE(std::bit_cast<uint32_t>(tv[i]) == std::bit_cast<uint32_t>(ts[i]));
    hits += std::popcount(static_cast<unsigned>(ms));
    for (int a = 0; a < 3; ++a) nan_rays += std::isinf(slabs.inv_dir[a]);
  }
  INFO(hits << " box hits, " << nan_rays << " axis-parallel components");
  CHECK(hits > 250 * W);
  CHECK(nan_rays > 5000);
  // Empty slots are never entered, from anywhere.
  BvhWideNode<W> empty = random_node<W>(rng);
  for (auto& plane : empty.bounds) plane[2] = 0.0f;
  for (int a = 0; a < 3; ++a) empty.bounds[2 * a][2] = kInfinity, empty.bounds[2 * a + 1][2] = -kInfinity;
  alignas(32) float t[W];
  for (Vec3 d : {Vec3(1, 0, 0), Vec3(-0.0f, 1, 0), Vec3(0.3f, -0.4f, 0.5f)})
    CHECK((slab_test_simd(empty, RaySlabs(Vec3(0.5f), d), kInfinity, t) & 4) == 0);
}

TEST_CASE("the 4-wide slab test equals the scalar one bit for bit", "[unit]") {
  check_wide_slab_test<4>(slab_test4);
}

TEST_CASE("the 8-wide slab test equals the scalar one bit for bit", "[unit]") {
  if (!cpu_has_avx()) {
    WARN("this processor has no AVX: the 8-wide test is never used here, so it is not tested");
    return;
  }
  check_wide_slab_test<8>(slab_test8);
}

// The collapse keeps the tree: every primitive is in exactly one leaf, every child's box holds the
// boxes of all that lies below it, and the W-wide tree has at most half the binary one's nodes
// (W = 4; for W = 8, at most a third of them).
template <int W>
void check_collapse() {
  Pcg32 rng(29, 3);
  for (int n : {1, 2, 3, 5, 1000, 20000}) {
    std::vector<Aabb> boxes;
    for (const Triangle& t : random_triangles(rng, n, Vec3(-1), Vec3(1), 0.05f)) boxes.push_back(t.bounds());
    const BvhTree tree = build_bvh_tree(boxes, 1);
    const BigVector<BvhWideNode<W>> wide = collapse_to_wide<W>(tree.nodes);
    INFO(n << " primitives: " << tree.nodes.size() << " binary nodes, " << wide.size() << " " << W << "-wide");
    REQUIRE(!wide.empty());
    CHECK(wide.size() <= tree.nodes.size() / (W == 4 ? 2 : 3) + 1);
    std::vector<int> seen(n, 0);
    int bad_boxes = 0;
    // (node, the box it must lie in)
    std::vector<std::pair<uint32_t, Aabb>> todo{{0, Aabb{Vec3(-kInfinity), Vec3(kInfinity)}}};
    while (!todo.empty()) {
      auto [index, outer] = todo.back();
      todo.pop_back();
      const BvhWideNode<W>& node = wide[index];
      for (int i = 0; i < W; ++i) {
        const Aabb box{Vec3(node.bounds[0][i], node.bounds[2][i], node.bounds[4][i]),
                       Vec3(node.bounds[1][i], node.bounds[3][i], node.bounds[5][i])};
        if (node.inner_mask & (1 << i)) {
          REQUIRE(node.child[i] < wide.size());
          bad_boxes += !(outer.contains(box.lo) && outer.contains(box.hi));
          todo.push_back({node.child[i], box});
        } else if (node.leaf_mask & (1 << i)) {
          bad_boxes += !(outer.contains(box.lo) && outer.contains(box.hi));
          for (uint32_t k = node.child[i]; k < node.child[i] + node.count[i]; ++k) {
            REQUIRE(k < tree.order.size());
            ++seen[tree.order[k]];
            const Aabb& b = boxes[tree.order[k]];
            bad_boxes += !(box.contains(b.lo) && box.contains(b.hi));
          }
        } else {
          CHECK(box.empty());
        }
      }
    }
    CHECK(bad_boxes == 0);
    CHECK(std::count(seen.begin(), seen.end(), 1) == n);
  }
}

TEST_CASE("collapsing to 4-wide nodes keeps every primitive once and every box", "[unit]") {
  check_collapse<4>();
}

TEST_CASE("collapsing to 8-wide nodes keeps every primitive once and every box", "[unit]") {
  check_collapse<8>();
}

TEST_CASE("bvh equals brute force on random triangle scenes", "[unit]") {
  Pcg32 rng(1, 2);
  for (int scene = 0; scene < 4; ++scene) {
    SceneGeometry g;
    g.triangles = random_triangles(rng, 300 + 700 * scene, Vec3(-2), Vec3(2), 0.2f + 0.3f * scene);
    Counts c = compare(g, random_rays(rng, 3000, Vec3(-3), Vec3(3)));
    INFO("scene " << scene << ": " << c.hits << " hits");
    CHECK(c.hits > 50);
  }
}

TEST_CASE("a bvh built from a consumed geometry gives the same hits and releases its triangles",
          "[unit]") {
  Pcg32 rng(11, 12);
  SceneGeometry g;
  g.triangles = random_triangles(rng, 2000, Vec3(-2), Vec3(2), 0.3f);
  g.shapes.push_back(ShapePrimitive{});
  g.shapes.back().shape = Sphere{Vec3(0.5f), 0.7f};
  const std::vector<Ray> rays = random_rays(rng, 3000, Vec3(-3), Vec3(3));
  for (BvhLayout layout : {BvhLayout::Binary, BvhLayout::Wide4, BvhLayout::Wide8}) {
    const Bvh kept(g, 2, layout);
    SceneGeometry consumed = g;
    const Bvh built(std::move(consumed), 2, layout);
    CHECK(consumed.triangles.empty());
    CHECK(consumed.triangles.capacity() == 0);
    CHECK(built.triangle_count() == kept.triangle_count());
    int hits = 0, differ = 0;
    for (const Ray& r : rays) {
      Hit a, b;
      const bool ha = kept.intersect(r, a), hb = built.intersect(r, b);
      hits += ha;
      differ += ha != hb || (ha && (a.t != b.t || a.prim != b.prim || a.p != b.p)) ||
                kept.occluded(r) != built.occluded(r);
    }
    INFO(bvh_layout_name(layout) << ": " << hits << " hits");
    CHECK(hits > 300);
    CHECK(differ == 0);
  }
}

TEST_CASE("bvh equals brute force with shapes and planes mixed in", "[unit]") {
  Pcg32 rng(3, 4);
  SceneGeometry g;
  g.triangles = random_triangles(rng, 500, Vec3(-2), Vec3(2), 0.2f);
  for (int i = 0; i < 40; ++i) {
    ShapePrimitive p;
    Vec3 c = random_in(rng, Vec3(-2), Vec3(2));
    float r = 0.05f + 0.2f * rng.next_float();
    switch (i % 4) {
      case 0: p.shape = Sphere{c, r}; break;
      case 1: p.shape = Box{c - r, c + Vec3(r, 2 * r, 0.5f * r)}; break;
      case 2: p.shape = Disc{c, random_dir(rng), r, 0.3f * r}; break;
      default: {
        auto poly = Polygon::from_points({c, c + Vec3(r, 0, 0), c + Vec3(r, r, 0), c + Vec3(0, r, 0), c});
        REQUIRE(poly);
        p.shape = *poly;
      }
    }
    if (i % 5 == 0)  // some placed by a transform: rotated and non-uniformly scaled
      p.to_world = glm::rotate(Mat4(1.0f), 0.7f, glm::normalize(Vec3(1, 2, 3))) * glm::scale(Mat4(1.0f), Vec3(1, 0.5f, 2));
    g.shapes.push_back(p);
  }
  g.planes.push_back(Plane{Vec3(0, 1, 0), -2.5f});
  Counts c = compare(g, random_rays(rng, 6000, Vec3(-3), Vec3(3)));
  CHECK(c.hits > 1000);
}

TEST_CASE("bvh equals brute force on degenerate and coplanar triangles", "[stability]") {
  Pcg32 rng(5, 6);
  SceneGeometry g;
  // Zero-area triangles: repeated vertices and collinear ones, among ordinary ones.
  for (int i = 0; i < 300; ++i) {
    Vec3 a = random_in(rng, Vec3(-1), Vec3(1)), b = random_in(rng, Vec3(-1), Vec3(1));
    if (i % 3 == 0) g.triangles.push_back({a, a, a});
    if (i % 3 == 1) g.triangles.push_back({a, b, 0.5f * (a + b)});
    if (i % 3 == 2) g.triangles.push_back({a, b, b + 0.1f * random_dir(rng)});
  }
  compare(g, random_rays(rng, 3000, Vec3(-1.5f), Vec3(1.5f)));

  // All coplanar in z = 0 (every box is flat), hit from random directions and along the plane.
  SceneGeometry flat;
  for (int i = 0; i < 500; ++i) {
    Vec3 c = random_in(rng, Vec3(-1, -1, 0), Vec3(1, 1, 0));
    flat.triangles.push_back({c, c + Vec3(0.1f, 0, 0), c + Vec3(0, 0.1f, 0)});
  }
  std::vector<Ray> rays = random_rays(rng, 3000, Vec3(-1.5f), Vec3(1.5f));
  for (int i = 0; i < 500; ++i) rays.push_back(Ray{random_in(rng, Vec3(-1, -1, 0), Vec3(1, 1, 0)), Vec3(1, 0.3f, 0.0f)});
  compare(flat, rays);

  // Many copies of one triangle: every centroid coincides, no plane can split them.
  SceneGeometry same;
  for (int i = 0; i < 200; ++i) same.triangles.push_back({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)});
  Counts c = compare(same, random_rays(rng, 2000, Vec3(-1), Vec3(1)));
  CHECK(c.hits > 20);
}

TEST_CASE("bvh handles one primitive and an empty scene", "[unit]") {
  Pcg32 rng(9, 1);
  SceneGeometry empty;
  Bvh none(empty);
  Hit h;
  CHECK_FALSE(none.intersect(Ray{Vec3(0), Vec3(0, 0, 1)}, h));
  CHECK_FALSE(none.occluded(Ray{Vec3(0), Vec3(0, 0, 1)}));
  SceneGeometry one;
  one.triangles.push_back({Vec3(-1, -1, 1), Vec3(1, -1, 1), Vec3(0, 1, 1)});
  Counts c = compare(one, random_rays(rng, 2000, Vec3(-0.5f), Vec3(0.5f)));
  CHECK(c.hits > 50);
  SceneGeometry sphere;
  ShapePrimitive ball;
  ball.shape = Sphere{Vec3(0), 1.0f};
  sphere.shapes.push_back(ball);
  compare(sphere, random_rays(rng, 1000, Vec3(-2), Vec3(2)));
}

TEST_CASE("bvh equals brute force on huge and tiny extents", "[stability]") {
  Pcg32 rng(11, 3);
  SceneGeometry g;
  // Tiny triangles far from the origin, a few enormous ones, and everything in between.
  g.triangles = random_triangles(rng, 300, Vec3(1e5f), Vec3(1e5f + 1e-1f), 1e-5f);
  auto huge = random_triangles(rng, 20, Vec3(-1e10f), Vec3(1e10f), 1e11f);
  g.triangles.insert(g.triangles.end(), huge.begin(), huge.end());
  for (int i = 0; i < 200; ++i) {
    float scale = std::pow(10.0f, -6.0f + 12.0f * rng.next_float());
    Vec3 c = random_in(rng, Vec3(-1), Vec3(1)) * scale;
    g.triangles.push_back({c, c + scale * random_dir(rng), c + scale * random_dir(rng)});
  }
  std::vector<Ray> rays = random_rays(rng, 1500, Vec3(1e5f), Vec3(1e5f + 1e-1f));
  auto more = random_rays(rng, 1500, Vec3(-1e3f), Vec3(1e3f));
  rays.insert(rays.end(), more.begin(), more.end());
  for (int i = 0; i < 1500; ++i) {  // aimed at the tiny ones
    const Triangle& t = g.triangles[rng.next_bounded(300)];
    Vec3 o = t.p0 + Vec3(0.3f, -0.2f, 0.5f);
    rays.push_back(Ray{o, (t.p0 + t.p1 + t.p2) / 3.0f - o});
  }
  compare(g, rays);
}

TEST_CASE("bvh equals brute force for axis-parallel rays and rays through vertices", "[stability]") {
  Pcg32 rng(13, 5);
  SceneGeometry g;
  // A grid of axis-aligned squares: boxes are flat and rays run along their faces.
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) {
      Vec3 a(float(i), float(j), 0.0f);
      g.triangles.push_back({a, a + Vec3(1, 0, 0), a + Vec3(1, 1, 0)});
      g.triangles.push_back({a, a + Vec3(1, 1, 0), a + Vec3(0, 1, 0)});
      g.triangles.push_back({a + Vec3(0, 0, 1), a + Vec3(0, 1, 1), a + Vec3(0, 1, 2)});
    }
  std::vector<Ray> rays;
  const float zeros[2] = {0.0f, -0.0f};
  for (int i = 0; i < 2000; ++i) {
    Ray r;
    // Integer and half-integer origins: exactly on slab planes and on edges.
    r.origin = Vec3(float(rng.next_bounded(22)) * 0.5f - 0.5f, float(rng.next_bounded(22)) * 0.5f - 0.5f,
                    float(rng.next_bounded(6)) * 0.5f - 0.5f);
    int axis = int(rng.next_bounded(3));
    r.dir = Vec3(zeros[rng.next_bounded(2)], zeros[rng.next_bounded(2)], zeros[rng.next_bounded(2)]);
    r.dir[axis] = rng.next_bounded(2) ? 1.0f : -1.0f;
    rays.push_back(r);
  }
  for (int i = 0; i < 2000; ++i) {  // from random points exactly through vertices
    const Triangle& t = g.triangles[rng.next_bounded(uint32_t(g.triangles.size()))];
    Vec3 v = (i % 3 == 0) ? t.p0 : (i % 3 == 1) ? t.p1 : t.p2;
    Vec3 o = random_in(rng, Vec3(-2), Vec3(12));
    rays.push_back(Ray{o, v - o});
  }
  Counts c = compare(g, rays);
  CHECK(c.hits > 1000);
}

TEST_CASE("bvh equals brute force on moving primitives at random times", "[unit]") {
  Pcg32 rng(17, 7);
  SceneGeometry g;
  for (int i = 0; i < 60; ++i) {
    ShapePrimitive p;
    Vec3 c = random_in(rng, Vec3(-2), Vec3(2)), v = random_dir(rng) * rng.next_float();
    float r = 0.1f + 0.2f * rng.next_float(), spin = 4.0f * rng.next_float();
    if (i % 3 == 0) p.shape = Sphere{Vec3(0), r};
    if (i % 3 == 1) p.shape = Box{Vec3(-r), Vec3(r, 0.5f * r, 2 * r)};
    if (i % 3 == 2) p.shape = Triangle{Vec3(-r, 0, 0), Vec3(r, 0, 0), Vec3(0, r, 0.3f)};
    p.motion = [c, v, spin](float t) {
      return glm::translate(Mat4(1.0f), c + t * v) * glm::rotate(Mat4(1.0f), spin * t, Vec3(0, 0, 1));
    };
    g.shapes.push_back(p);
  }
  g.triangles = random_triangles(rng, 200, Vec3(-2), Vec3(2), 0.1f);
  Counts c = compare(g, random_rays(rng, 6000, Vec3(-3), Vec3(3)));
  CHECK(c.hits > 500);
  // Bounds over the shutter contain the shape at every time.
  Bvh bvh(g);
  for (const ShapePrimitive& p : g.shapes) {
    Aabb b = p.world_bounds();
    for (int k = 0; k < 200; ++k) {
      Aabb local = shape_bounds(p.shape);
      Mat4 m = p.motion(rng.next_float());
      for (int corner = 0; corner < 8; ++corner) {
        Vec3 q((corner & 1) ? local.hi.x : local.lo.x, (corner & 2) ? local.hi.y : local.lo.y,
               (corner & 4) ? local.hi.z : local.lo.z);
        REQUIRE(b.contains(Vec3(m * Vec4(q, 1.0f))));
      }
    }
  }
}

// 150k triangles: the top levels are binned in chunks on all threads, the subtrees below are tasks
// (of a size that depends on the thread count), and the 4- and 8-wide collapses run their subtrees as tasks
// too; the trees must be the same, node for node and byte for byte, for 1, 2 and 4 threads.
TEST_CASE("bvh build does not depend on the thread count", "[unit]") {
  Pcg32 rng(19, 1);
  SceneGeometry g;
  g.triangles = random_triangles(rng, 150000, Vec3(-1), Vec3(1), 0.01f);
  std::vector<Aabb> boxes;
  for (const Triangle& t : g.triangles) boxes.push_back(t.bounds());
  const BvhTree t1 = build_bvh_tree(boxes, 1, 4);  // leaves counted in groups of 4, as Bvh does
  REQUIRE(t1.nodes.size() > 30000);
  const BigVector<Bvh4Node> w1 = collapse_to_wide<4>(t1.nodes, 1);
  const BigVector<Bvh8Node> e1 = collapse_to_wide<8>(t1.nodes, 1);
  for (int threads : {2, 4}) {
    INFO(threads << " threads");
    // (2 threads: from the triangles directly, the path Bvh takes)
    const BvhTree t =
        threads == 2 ? build_bvh_tree(g.triangles, 2, 4) : build_bvh_tree(boxes, threads, 4);
    REQUIRE(t1.nodes.size() == t.nodes.size());
    REQUIRE(std::memcmp(t1.nodes.data(), t.nodes.data(), t1.nodes.size() * sizeof(BvhNode)) == 0);
    REQUIRE(t1.order == t.order);
    REQUIRE(t1.depth == t.depth);
    const BigVector<Bvh4Node> w = collapse_to_wide<4>(t.nodes, threads);
    REQUIRE(w1.size() == w.size());
    REQUIRE(std::memcmp(w1.data(), w.data(), w1.size() * sizeof(Bvh4Node)) == 0);
    const BigVector<Bvh8Node> e = collapse_to_wide<8>(t.nodes, threads);
    REQUIRE(e1.size() == e.size());
    REQUIRE(std::memcmp(e1.data(), e.data(), e1.size() * sizeof(Bvh8Node)) == 0);
  }
  Bvh one(g, 1), two(g, 2);
  REQUIRE(one.node_count() == two.node_count());
  for (const Ray& r : random_rays(rng, 2000, Vec3(-1), Vec3(1))) {
    Hit a, b;
    REQUIRE(one.intersect(r, a) == two.intersect(r, b));
    if (a.valid()) {
      REQUIRE(a.t == b.t);
      REQUIRE(a.prim == b.prim);
    }
  }
}
