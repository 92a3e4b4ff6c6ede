// Watertightness of the triangle test (Woop, Benthin, Wald 2013; docs/analytic-oracles.md § D.3):
// rays from inside a closed tessellated sphere, aimed exactly at its shared edges and vertices,
// never pass through. Moeller-Trumbore, which computes each triangle's barycentrics with its own
// rounding, is run on the same rays as a control and its leaks are reported.
#include <catch2/catch.hpp>

#include "common/bvh/bvh.hpp"
#include "common/rng.hpp"

#include <vector>

using namespace ris;

namespace {

// A closed UV sphere with perturbed vertices (so no symmetry hides rounding), and its edges.
struct Mesh {
  std::vector<Vec3> v;
  std::vector<glm::uvec3> f;
};

Mesh perturbed_sphere(int seg, int rings, Vec3 c, float r, Pcg32& rng) {
  Mesh m;
  m.v.push_back(c + Vec3(0, r, 0));
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < seg; ++i) {
      float th = kPi * (j + 0.3f * (rng.next_float() - 0.5f)) / rings;
      float ph = 2.0f * kPi * (i + 0.3f * (rng.next_float() - 0.5f)) / seg;
      float rr = r * (1.0f + 0.05f * (rng.next_float() - 0.5f));
      m.v.push_back(c + rr * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  m.v.push_back(c + Vec3(0, -r, 0));
  uint32_t south = uint32_t(m.v.size() - 1);
  auto ring = [&](int j, int i) { return uint32_t(1 + (j - 1) * seg + (i % seg)); };
  for (int i = 0; i < seg; ++i) {
    m.f.push_back({0u, ring(1, i + 1), ring(1, i)});
    m.f.push_back({south, ring(rings - 1, i), ring(rings - 1, i + 1)});
  }
  for (int j = 1; j < rings - 1; ++j)
    for (int i = 0; i < seg; ++i) {
      m.f.push_back({ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)});
      m.f.push_back({ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)});
    }
  return m;
}

bool moller_trumbore(const Ray& r, const Triangle& t) {
  Vec3 e1 = t.p1 - t.p0, e2 = t.p2 - t.p0, p = glm::cross(r.dir, e2);
  float det = glm::dot(e1, p);
  if (det == 0.0f) return false;
  float inv = 1.0f / det;
  Vec3 s = r.origin - t.p0;
  float u = glm::dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return false;
  Vec3 q = glm::cross(s, e1);
  float v = glm::dot(r.dir, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return false;
  return glm::dot(e2, q) * inv > 0.0f;
}

}  // namespace

TEST_CASE("rays at shared edges and vertices of a closed sphere never pass through", "[stability]") {
  Pcg32 rng(21, 3);
  int leaks = 0, mt_leaks = 0, rays = 0;
  for (int trial = 0; trial < 4; ++trial) {
    float scale = std::pow(10.0f, float(trial) - 1.0f);  // 0.1 ... 100, centred off the origin
    Vec3 centre = scale * Vec3(3.0f, -1.0f, 2.0f);
    Mesh m = perturbed_sphere(48, 24, centre, scale, rng);
    SceneGeometry g;
    for (auto f : m.f) g.triangles.push_back({m.v[f.x], m.v[f.y], m.v[f.z]});
    Bvh bvh(g, 1);
    for (int k = 0; k < 20000; ++k) {
      // Targets: a vertex, or a float-rounded point of a shared edge (between two vertices).
      const auto& f = m.f[rng.next_bounded(uint32_t(m.f.size()))];
      Vec3 a = m.v[f[rng.next_bounded(3)]], b = m.v[f[(rng.next_bounded(2) + 1) % 3]];
      float s = rng.next_float();
      Vec3 target = (k % 4 == 0) ? a : a + s * (b - a);
      Vec3 origin = centre + 0.3f * scale * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f);
      Ray ray{origin, target - origin};
      ++rays;
      Hit h;
      if (!bvh.intersect(ray, h)) ++leaks;
      bool mt = false;
      for (const Triangle& t : g.triangles) mt = mt || moller_trumbore(ray, t);
      if (!mt) ++mt_leaks;
    }
  }
  INFO(rays << " rays: watertight leaks " << leaks << ", Moeller-Trumbore leaks " << mt_leaks);
  WARN("Moeller-Trumbore on the same rays leaked " << mt_leaks << " of " << rays);
  CHECK(leaks == 0);
}

TEST_CASE("a ray on the shared edge of two coplanar triangles hits at least one", "[stability]") {
  // docs/analytic-oracles.md § D.3: shared non-silhouette edges between random triangle pairs, rays
  // aimed at float-rounded points on the edge from random origins on the front side.
  Pcg32 rng(23, 9);
  int misses = 0, n = 0;
  for (int k = 0; k < 40000; ++k) {
    float scale = std::pow(10.0f, -1.0f + 4.0f * rng.next_float());
    Vec3 a = scale * Vec3(rng.next_float(), rng.next_float(), rng.next_float());
    Vec3 b = scale * Vec3(rng.next_float(), rng.next_float(), rng.next_float());
    Vec3 n1 = glm::normalize(Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() - 0.5f));
    Vec3 side = glm::normalize(glm::cross(b - a, n1));
    Vec3 c = 0.5f * (a + b) + scale * side, d = 0.5f * (a + b) - scale * side;  // a flat pair
    Triangle t1{a, b, c}, t2{b, a, d};
    Vec3 target = a + rng.next_float() * (b - a);
    Vec3 origin = target + scale * (n1 + 0.5f * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, 0.0f));
    Ray ray{origin, target - origin};
    WatertightRay wr(ray);
    TriangleHit h;
    ++n;
    if (!intersect_triangle(wr, t1, kInfinity, h) && !intersect_triangle(wr, t2, kInfinity, h)) ++misses;
  }
  INFO(n << " rays");
  CHECK(misses == 0);
}
