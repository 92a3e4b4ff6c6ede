// Tests of common/shapes: no self-intersection (pbrt-v4's Reintersect tests,
// docs/analytic-oracles.md § D.1), conservative error bounds, the stable sphere quadratic far
// away (§ D.2), the robust slab test (§ D.4), and each shape's sampling: chi-square against the exact
// distribution, pdfs that integrate to 1, and area versus solid-angle estimates of the same
// integral; the tessellation of boxes and convex polygons into triangles (orientation, area, shared
// corners, what is refused).
#include <catch2/catch.hpp>

#include "common/rng.hpp"
#include "common/shapes/box.hpp"
#include "common/shapes/disc.hpp"
#include "common/shapes/plane.hpp"
#include "common/shapes/polygon.hpp"
#include "common/shapes/primitive.hpp"
#include "common/shapes/sphere.hpp"
#include "common/shapes/tessellate.hpp"
#include "common/shapes/triangle.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

using namespace ris;

namespace {

Vec3 random_dir(Pcg32& rng) {
  float z = 1.0f - 2.0f * rng.next_float(), phi = 2.0f * kPi * rng.next_float();
  float s = safe_sqrt(1.0f - z * z);
  return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}
float log_uniform(Pcg32& rng, float lo_exp, float hi_exp) {
  return std::pow(10.0f, lo_exp + (hi_exp - lo_exp) * rng.next_float());
}
Vec2 u2(Pcg32& rng) { return Vec2(rng.next_float(), rng.next_float()); }

// Chi-square p-value by the Wilson-Hilferty cube-root normal approximation (accurate to about
// 1e-3 in p for dof >= 30, which every test here has). Cells with expected < 5 are pooled.
double chi2_p_value(const std::vector<double>& observed, const std::vector<double>& expected, int& dof) {
  std::vector<size_t> idx(expected.size());
  for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return expected[a] < expected[b]; });
  double chi2 = 0.0, pool_o = 0.0, pool_e = 0.0;
  int terms = 0;
  for (size_t i : idx) {
    if (expected[i] == 0.0 && observed[i] > 0.0) return 0.0;
    if (pool_e < 5.0) {
      pool_o += observed[i];
      pool_e += expected[i];
      if (pool_e >= 5.0) chi2 += sqr(pool_o - pool_e) / pool_e, ++terms, pool_o = pool_e = 0.0;
      continue;
    }
    chi2 += sqr(observed[i] - expected[i]) / expected[i];
    ++terms;
  }
  if (pool_e > 0.0) chi2 += sqr(pool_o - pool_e) / pool_e, ++terms;
  dof = terms - 1;
  double k = dof, z = (std::cbrt(chi2 / k) - (1.0 - 2.0 / (9.0 * k))) / std::sqrt(2.0 / (9.0 * k));
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

// Sidak: six chi-square tests in this file at a family-wise level of 0.01.
const double kChi2Level = 1.0 - std::pow(0.99, 1.0 / 6.0);

void require_chi2(const std::vector<double>& observed, const std::vector<double>& expected, const char* what) {
  int dof = 0;
  double p = chi2_p_value(observed, expected, dof);
  INFO(what << ": p = " << p << " with " << dof << " dof");
  if (p < kChi2Level) {
    for (size_t i = 0; i < observed.size(); ++i) UNSCOPED_INFO("cell " << i << ": " << observed[i] << " vs " << expected[i]);
  }
  REQUIRE(dof >= 30);
  CHECK(p >= kChi2Level);
}

// A random shape instance of each kind, at a log-uniform distance from the origin (1e-5 .. 1e5) and
// a log-uniform size from 1e-3 of that distance to 1e3 (smaller would not be representable in float).
Shape random_shape(int kind, Pcg32& rng) {
  float dist = log_uniform(rng, -5.0f, 5.0f);
  float r = dist * log_uniform(rng, -3.0f, 3.0f);
  Vec3 c = dist * random_dir(rng);
  switch (kind) {
    case 0: return Sphere{c, r};
    case 1: return Box{c - r * Vec3(1.0f, 0.3f, 2.0f), c + r * Vec3(0.5f, 1.0f, 0.2f)};
    case 2: return Disc{c, random_dir(rng), r, 0.4f * r};
    case 3: return Triangle{c + r * random_dir(rng), c + r * random_dir(rng), c + r * random_dir(rng)};
    default: {
      Frame f(random_dir(rng));
      auto at = [&](float x, float y) { return c + r * (x * f.s + y * f.t); };
      return Polygon::from_points({at(0, 0), at(2, 0), at(2, 2), at(0, 2), at(0, 0), at(0.5f, 0.5f), at(1.5f, 0.5f),
                                    at(1, 1.5f), at(0.5f, 0.5f)})
          .value();
    }
  }
}

ShapeSample sample_shape(const Shape& s, Vec2 u) {
  return std::visit(
      [&](const auto& shape) -> ShapeSample {
        using T = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<T, Triangle>)
          return sample_triangle_area(shape, u);
        else if constexpr (std::is_same_v<T, Cone> || std::is_same_v<T, Plane> || std::is_same_v<T, Torus> ||
                           std::is_same_v<T, Quartic> || std::is_same_v<T, Prism> ||
                           std::is_same_v<T, Lathe>)
          throw std::logic_error("cones, tori and planes are not sampled (they never emit)");
        else
          return shape.sample_area(u);
      },
      s);
}

bool closed(const Shape& s) { return std::holds_alternative<Sphere>(s) || std::holds_alternative<Box>(s); }

}  // namespace

TEST_CASE("spawned rays never re-hit the convex shape they leave", "[stability]") {
  Pcg32 rng(31, 1);
  const char* names[5] = {"sphere", "box", "disc", "triangle", "polygon"};
  for (int kind = 0; kind < 5; ++kind) {
    int self_hits = 0, inward_misses = 0, tested = 0;
    for (int inst = 0; inst < 300; ++inst) {
      Shape shape = random_shape(kind, rng);
      if (std::holds_alternative<Triangle>(shape) && !(std::get<Triangle>(shape).area() > 0.0f)) continue;
      // Hit the shape at a sampled point from a random outside point, as a renderer would.
      ShapeSample target = sample_shape(shape, u2(rng));
      float size = glm::length(shape_bounds(shape).extent());
      Vec3 from = target.p + 3.0f * size * random_dir(rng);
      Hit hit;
      if (!intersect_shape(shape, Ray{from, target.p - from}, kInfinity, hit)) continue;
      for (int k = 0; k < 20; ++k) {
        // A direction, or a point toward which a shadow ray goes: which side it leaves to is
        // decided by the rounded target (a target just below the tangent plane is blocked).
        Vec3 w = random_dir(rng);
        Vec3 target_point = hit.p + log_uniform(rng, -3.0f, 5.0f) * size * w;
        Ray out = (k % 2) ? spawn_ray(hit, w) : spawn_ray_to(hit, target_point);
        Vec3 leaving = (k % 2) ? w : target_point - hit.p;
        Hit again;
        bool hits = intersect_shape(shape, out, out.tmax, again);
        ++tested;
        bool outward = !closed(shape) || glm::dot(leaving, hit.ng) > 0.0f;
        if (outward && hits) ++self_hits;
        // Into a closed shape: exactly one more hit, on the far side (transmission).
        if (!outward && (k % 2) == 1) {
          if (!hits) {
            ++inward_misses;
          } else {
            Hit third;
            if (intersect_shape(shape, spawn_ray(again, out.dir), kInfinity, third)) ++self_hits;
          }
        }
      }
    }
    INFO(names[kind] << ": " << tested << " spawned rays");
    CHECK(tested > 1000);
    CHECK(self_hits == 0);
    CHECK(inward_misses == 0);
  }
}

TEST_CASE("spawned rays never re-hit a transformed shape or a plane", "[stability]") {
  Pcg32 rng(33, 2);
  int self_hits = 0, tested = 0;
  for (int inst = 0; inst < 400; ++inst) {
    float s = log_uniform(rng, -3.0f, 3.0f);
    Shape shape = (inst % 2) ? Shape(Box{Vec3(-1), Vec3(1, 0.5f, 2)}) : Shape(Sphere{Vec3(0), 1.0f});
    glm::dmat4 m = glm::translate(glm::dmat4(1.0), glm::dvec3(random_dir(rng)) * double(log_uniform(rng, -3, 4))) *
                   glm::rotate(glm::dmat4(1.0), 6.0 * rng.next_double(), glm::dvec3(random_dir(rng))) *
                   glm::scale(glm::dmat4(1.0), glm::dvec3(s, 0.5 * s, 2.0 * s));
    glm::dmat4 inv = glm::inverse(m);
    Vec3 centre = Vec3(m[3]);
    Vec3 from = centre + 10.0f * s * random_dir(rng);
    Hit hit;
    if (!intersect_transformed(shape, m, inv, Ray{from, centre - from}, kInfinity, hit)) continue;
    for (int k = 0; k < 20; ++k) {
      Vec3 w = random_dir(rng);
      if (glm::dot(w, hit.ng) < 0.0f) w = -w;
      Hit again;
      ++tested;
      if (intersect_transformed(shape, m, inv, spawn_ray(hit, w), kInfinity, again)) ++self_hits;
    }
  }
  for (int inst = 0; inst < 400; ++inst) {
    Plane plane{random_dir(rng), log_uniform(rng, -5.0f, 5.0f) * (rng.next_float() < 0.5f ? -1.0f : 1.0f)};
    Vec3 from = plane.point() + log_uniform(rng, -5.0f, 5.0f) * random_dir(rng);
    Hit hit;
    if (!plane.intersect(Ray{from, random_dir(rng)}, kInfinity, hit)) continue;
    for (int k = 0; k < 20; ++k) {
      Hit again;
      ++tested;
      if (plane.intersect(spawn_ray(hit, random_dir(rng)), kInfinity, again)) ++self_hits;
    }
  }
  CHECK(tested > 8000);
  CHECK(self_hits == 0);
}

TEST_CASE("error bounds contain the exact hit point", "[stability]") {
  // The exact hit is computed in long double from the same float inputs.
  Pcg32 rng(35, 4);
  int checked = 0, outside = 0;
  for (int k = 0; k < 20000; ++k) {
    float r = log_uniform(rng, -4.0f, 4.0f);
    Vec3 c = log_uniform(rng, -4.0f, 4.0f) * random_dir(rng);
    Sphere sph{c, r};
    Vec3 from = c + log_uniform(rng, 0.5f, 3.0f) * r * random_dir(rng);
    Vec3 aim = c + 0.9f * r * random_dir(rng);
    Ray ray{from, aim - from};
    Hit hit;
    if (!sph.intersect(ray, kInfinity, hit)) continue;
    using LD = long double;
    LD f[3], d[3], a = 0, b = 0, cc = 0;
    for (int i = 0; i < 3; ++i) {
      f[i] = LD(ray.origin[i]) - LD(c[i]), d[i] = ray.dir[i];
      a += d[i] * d[i], b += f[i] * d[i], cc += f[i] * f[i];
    }
    cc -= LD(r) * LD(r);
    LD t = (-b - std::sqrt(b * b - a * cc)) / a;
    if (t <= 0) t = (-b + std::sqrt(b * b - a * cc)) / a;
    ++checked;
    for (int i = 0; i < 3; ++i)
      if (std::abs(LD(hit.p[i]) - (LD(ray.origin[i]) + t * d[i])) > LD(hit.p_error[i]) + LD(1e-12) * std::abs(LD(c[i]))) ++outside;
  }
  CHECK(checked > 15000);
  CHECK(outside == 0);
}

TEST_CASE("a far sphere is hit with the stable quadratic", "[stability]") {
  // docs/analytic-oracles.md § D.2: the textbook float discriminant is 0 at D = 1e4 and beyond.
  Pcg32 rng(37, 5);
  for (float dist : {1e2f, 1e4f, 1e5f, 1e6f}) {
    for (int k = 0; k < 200; ++k) {
      Vec3 dir = random_dir(rng);
      Sphere s{dist * dir, 1.0f};
      Hit h;
      REQUIRE(s.intersect(Ray{Vec3(0), dir}, kInfinity, h));
      CHECK(std::abs(double(h.t) - (double(glm::length(glm::dvec3(s.center))) - 1.0)) <= 1e-6 * dist);
      CHECK(std::abs(glm::length(glm::dvec3(h.p) - glm::dvec3(s.center)) - 1.0) <= 4.0 * double(glm::length(h.p_error)));
    }
  }
}

TEST_CASE("the slab test never misses a box whose triangle is hit", "[stability]") {
  // D.4 flat boxes: an axis-aligned quad at offset 1e4 has zero-thickness boxes.
  Pcg32 rng(39, 6);
  int accepted = 0, false_misses = 0;
  for (int k = 0; k < 100000; ++k) {
    float z = 1e4f;
    Triangle t{Vec3(1e4f, 1e4f, z), Vec3(1e4f + 1.0f, 1e4f, z), Vec3(1e4f, 1e4f + 1.0f, z)};
    Vec3 target = t.p0 + rng.next_float() * (t.p1 - t.p0) * 0.5f + rng.next_float() * (t.p2 - t.p0) * 0.5f;
    Vec3 origin = target + 10.0f * Vec3(rng.next_float() - 0.5f, rng.next_float() - 0.5f, rng.next_float() + 0.01f);
    Ray ray{origin, target - origin};
    TriangleHit h;
    if (!intersect_triangle(WatertightRay(ray), t, kInfinity, h)) continue;
    ++accepted;
    Aabb b = t.bounds();
    if (!slab_test(b.lo, b.hi, RaySlabs(ray.origin, ray.dir), kInfinity)) ++false_misses;
  }
  CHECK(accepted > 90000);
  CHECK(false_misses == 0);
}

TEST_CASE("the slab test is defined for NaN probes and signed zeros", "[stability]") {
  Aabb b{Vec3(0), Vec3(1)};
  // Origin on the slab plane x = lo.x with d.x = 0: 0 * inf = NaN, which must not poison the
  // interval. Documented answer: inside the slab (hit), for +0 and -0 alike.
  RaySlabs plus(Vec3(0.0f, 0.5f, 0.5f), Vec3(0.0f, 1.0f, 0.0f));
  RaySlabs minus(Vec3(0.0f, 0.5f, 0.5f), Vec3(-0.0f, 1.0f, 0.0f));
  CHECK(slab_test(b.lo, b.hi, plus, kInfinity));
  CHECK(slab_test(b.lo, b.hi, minus, kInfinity));
  // Just outside the slab, parallel: a miss, with either zero.
  RaySlabs out_p(Vec3(-1e-7f, 0.5f, 0.5f), Vec3(0.0f, 1.0f, 0.0f));
  RaySlabs out_m(Vec3(-1e-7f, 0.5f, 0.5f), Vec3(-0.0f, 1.0f, 0.0f));
  CHECK_FALSE(slab_test(b.lo, b.hi, out_p, kInfinity));
  CHECK_FALSE(slab_test(b.lo, b.hi, out_m, kInfinity));
  // And behind the origin: a miss.
  CHECK_FALSE(slab_test(b.lo, b.hi, RaySlabs(Vec3(0.5f, 2.0f, 0.5f), Vec3(0.0f, 1.0f, -0.0f)), kInfinity));
}

TEST_CASE("area sampling matches the uniform distribution on each shape", "[unit]") {
  Pcg32 rng(41, 7);
  const int kN = 400000;
  {  // Triangle: midpoint subdivision into 4^3 congruent triangles of equal area.
    Triangle t{Vec3(0.2f, 0.1f, 0.3f), Vec3(2.0f, 0.4f, -0.5f), Vec3(0.7f, 1.9f, 0.6f)};
    const int K = 8;
    // The K^2 congruent small triangles of the subdivided triangle: lower halves of lattice squares
    // with x + y <= K - 1, upper halves with x + y <= K - 2; each holds 1 / K^2 of the area.
    std::vector<double> obs(2 * K * K, 0.0), exp(2 * K * K, 0.0);
    for (int x = 0; x < K; ++x)
      for (int y = 0; y < K; ++y) {
        if (x + y <= K - 1) exp[(x * K + y) * 2] = double(kN) / (K * K);
        if (x + y <= K - 2) exp[(x * K + y) * 2 + 1] = double(kN) / (K * K);
      }
    // Barycentrics of a sample from the triangle's own affine frame (solved in double).
    glm::dvec3 e1 = glm::dvec3(t.p1 - t.p0), e2 = glm::dvec3(t.p2 - t.p0);
    double a11 = glm::dot(e1, e1), a12 = glm::dot(e1, e2), a22 = glm::dot(e2, e2), det = a11 * a22 - a12 * a12;
    for (int i = 0; i < kN; ++i) {
      ShapeSample s = sample_triangle_area(t, u2(rng));
      REQUIRE(s.pdf == Approx(1.0 / t.area()).epsilon(1e-6));
      glm::dvec3 q = glm::dvec3(s.p - t.p0);
      double r1 = glm::dot(q, e1), r2 = glm::dot(q, e2);
      double b1 = (a22 * r1 - a12 * r2) / det, b2 = (a11 * r2 - a12 * r1) / det;
      // Lattice square (x, y) of the scaled barycentrics, lower or upper half of it.
      double fx = b1 * K, fy = b2 * K;
      int x = std::clamp(int(fx), 0, K - 1), y = std::clamp(int(fy), 0, K - 1);
      int upper = (fx - x) + (fy - y) > 1.0 ? 1 : 0;
      obs[(x * K + y) * 2 + upper] += 1.0;
    }
    require_chi2(obs, exp, "triangle");
  }
  {  // Disc with a hole: equal-probability cells in (r^2, phi).
    Disc d{Vec3(1, 2, 3), glm::normalize(Vec3(1, 1, 0)), 2.0f, 0.5f};
    const int R = 10, P = 16;
    std::vector<double> obs(R * P, 0.0), exp(R * P, double(kN) / (R * P));
    Frame f(d.n);
    for (int i = 0; i < kN; ++i) {
      ShapeSample s = d.sample_area(u2(rng));
      Vec3 v = s.p - d.center;
      double r2 = glm::dot(glm::dvec3(v), glm::dvec3(v));
      double x = (r2 - sqr(double(d.hole))) / (sqr(double(d.radius)) - sqr(double(d.hole)));
      double phi = std::atan2(glm::dot(v, f.t), glm::dot(v, f.s)) + kPiD;
      obs[std::clamp(int(x * R), 0, R - 1) * P + std::clamp(int(phi / (2 * kPiD) * P), 0, P - 1)] += 1.0;
    }
    require_chi2(obs, exp, "disc");
  }
  {  // Sphere: equal-area cells in (z, phi) (Archimedes).
    Sphere s{Vec3(-1, 0, 2), 0.7f};
    const int Z = 12, P = 12;
    std::vector<double> obs(Z * P, 0.0), exp(Z * P, double(kN) / (Z * P));
    for (int i = 0; i < kN; ++i) {
      ShapeSample q = s.sample_area(u2(rng));
      glm::dvec3 v = (glm::dvec3(q.p) - glm::dvec3(s.center)) / double(s.radius);
      double phi = std::atan2(v.y, v.x) + kPiD;
      obs[std::clamp(int((v.z + 1) / 2 * Z), 0, Z - 1) * P + std::clamp(int(phi / (2 * kPiD) * P), 0, P - 1)] += 1.0;
    }
    require_chi2(obs, exp, "sphere");
  }
  {  // Box: per face a 4 x 4 grid; expected by cell area.
    Box b{Vec3(0), Vec3(1.0f, 2.0f, 0.5f)};
    const int G = 4;
    std::vector<double> obs(6 * G * G, 0.0), exp(6 * G * G, 0.0);
    Vec3 e = b.hi - b.lo;
    for (int face = 0; face < 6; ++face) {
      int axis = face / 2, i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
      for (int c = 0; c < G * G; ++c) exp[face * G * G + c] = kN * (e[i1] * e[i2] / (G * G)) / b.area();
    }
    for (int i = 0; i < kN; ++i) {
      ShapeSample q = b.sample_area(u2(rng));
      int axis = q.n.x != 0.0f ? 0 : q.n.y != 0.0f ? 1 : 2;
      int face = 2 * axis + (q.n[axis] > 0.0f ? 1 : 0), i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
      REQUIRE(q.p[axis] == (q.n[axis] > 0.0f ? b.hi[axis] : b.lo[axis]));
      int x = std::clamp(int(q.p[i1] / e[i1] * G), 0, G - 1), y = std::clamp(int(q.p[i2] / e[i2] * G), 0, G - 1);
      obs[face * G * G + x * G + y] += 1.0;
    }
    require_chi2(obs, exp, "box");
  }
  {  // Polygon with a square hole, in z = 0, aligned with an 8 x 8 grid: cells are full or empty.
    auto poly = Polygon::from_points({Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 4, 0), Vec3(0, 4, 0), Vec3(0, 0, 0),
                                      Vec3(1, 1, 0), Vec3(1, 3, 0), Vec3(2, 3, 0), Vec3(2, 1, 0), Vec3(1, 1, 0)});
    REQUIRE(poly);
    CHECK(poly->area() == Approx(14.0f));
    const int G = 8;
    std::vector<double> obs(G * G, 0.0), exp(G * G, 0.0);
    for (int x = 0; x < G; ++x)
      for (int y = 0; y < G; ++y) {
        float cx = (x + 0.5f) * 0.5f, cy = (y + 0.5f) * 0.5f;
        bool hole = cx > 1 && cx < 2 && cy > 1 && cy < 3;
        exp[x * G + y] = hole ? 0.0 : kN * 0.25 / 14.0;
      }
    for (int i = 0; i < kN; ++i) {
      ShapeSample q = poly->sample_area(u2(rng));
      REQUIRE(q.pdf > 0.0f);
      obs[std::clamp(int(q.p.x * 2), 0, G - 1) * G + std::clamp(int(q.p.y * 2), 0, G - 1)] += 1.0;
    }
    require_chi2(obs, exp, "polygon");
  }
}

TEST_CASE("cone sampling of a sphere is uniform in solid angle with the exact pdf", "[unit]") {
  Pcg32 rng(43, 8);
  for (double ratio : {0.5, 0.02}) {  // 0.02: below sin^2(1.5 deg), the Taylor branch
    Vec3 ref(0.3f, -0.2f, 0.1f);
    Vec3 axis = glm::normalize(Vec3(1, 2, -1));
    Sphere s{ref + 10.0f * axis, float(10.0 * ratio)};
    glm::dvec3 to_c = glm::dvec3(s.center) - glm::dvec3(ref);
    double sin2 = sqr(double(s.radius)) / glm::dot(to_c, to_c);
    double one_minus_cos = sin2 / (1.0 + std::sqrt(1.0 - sin2));
    glm::dvec3 a = glm::normalize(to_c);
    Frame f{Vec3(a)};
    const int C = 10, P = 16, kN = 320000;
    std::vector<double> obs(C * P, 0.0), exp(C * P, double(kN) / (C * P));
    for (int i = 0; i < kN; ++i) {
      ShapeSample q = s.sample_solid_angle(ref, u2(rng));
      REQUIRE(double(q.pdf) == Approx(1.0 / (2.0 * kPiD * one_minus_cos)).epsilon(1e-4));
      glm::dvec3 w = glm::normalize(glm::dvec3(q.p) - glm::dvec3(ref));
      double v = glm::dot(w - a, w - a) / 2.0 / one_minus_cos;  // (1 - cos theta) / (1 - cos theta_max)
      double phi = std::atan2(glm::dot(w, glm::dvec3(f.t)), glm::dot(w, glm::dvec3(f.s))) + kPiD;
      obs[std::clamp(int(v * C), 0, C - 1) * P + std::clamp(int(phi / (2 * kPiD) * P), 0, P - 1)] += 1.0;
    }
    require_chi2(obs, exp, ratio > 0.1 ? "cone r/d = 0.5" : "cone r/d = 0.02");
  }
  // D.8: tiny spheres keep an exact, finite pdf.
  for (double ratio : {1e-2, 1e-3, 1e-4, 1e-5}) {
    Sphere s{Vec3(0, 0, 1), float(ratio)};
    double sin2 = sqr(double(s.radius));
    double exact = 1.0 / (2.0 * kPiD * (sin2 / (1.0 + std::sqrt(1.0 - sin2))));
    ShapeSample q = s.sample_solid_angle(Vec3(0), Vec2(0.3f, 0.6f));
    CHECK(std::isfinite(q.pdf));
    CHECK(double(q.pdf) == Approx(exact).epsilon(1e-4));
    CHECK(double(s.pdf_sa(Vec3(0), Vec3(0, 0, 1))) == Approx(exact).epsilon(1e-4));
  }
}

TEST_CASE("cone sampling of tiny to huge spheres gives exact points and irradiance", "[unit][stability]") {
  // Seen from ref with the receiver normal towards the centre, uniform cone samples estimate
  // E = pi sin^2 theta_max (docs/analytic-oracles.md § A.2, L = 1), their mean 1 - cos about the
  // axis is (1 - cos theta_max)/2 (cos uniform on [cos theta_max, 1]), and every point is on the
  // near cap. The closed forms are in double from the float inputs: 1 - sin^2 = (d - r)(d + r) /
  // d^2.
  struct Case {
    Vec3 ref, center;
    float radius;
  };
  Vec3 axis = glm::normalize(Vec3(1, 2, -1));
  const Case cases[] = {
      {Vec3(0), Vec3(0, 0, 1), 1e-5f},                                         // r/d = 1e-5
      {Vec3(0.3f, -0.2f, 0.1f), Vec3(0.3f, -0.2f, 0.1f) + 1e3f * axis, 1e-2f},  // r/d = 1e-5, off axis
      {Vec3(0.3f, -0.2f, 0.1f), Vec3(0.3f, -0.2f, 0.1f) + 2.5f * axis, 1.0f},   // r/d = 0.4
      {Vec3(0), Vec3(0, 0, 1e4f + 1.0f), 1e4f},                                // 1 above a huge sphere
      {Vec3(0), Vec3(0, 0, 1e4f + 1e-2f), 1e4f},                               // 1e-2 above it
      {Vec3(1, 2, 3), Vec3(1, 2, 3) + (1e4f + 1.0f) * axis, 1e4f},             // the same, off axis
  };
  Pcg32 rng(49, 11);
  const int kN = 100000;
  for (const Case& k : cases) {
    Sphere s{k.center, k.radius};
    DVec3 ref(k.ref), c(s.center), to_c = c - ref;
    double r = s.radius, dc = glm::length(to_c);
    double sin2 = sqr(r / dc), cos_max = std::sqrt((dc - r) * (dc + r)) / dc;
    double one_minus_cos_max = sin2 / (1.0 + cos_max);
    DVec3 a = to_c / dc;
    double e = 0, e2 = 0, m = 0, m2 = 0;
    int off_sphere = 0, hidden = 0;
    for (int i = 0; i < kN; ++i) {
      ShapeSample q = s.sample_solid_angle(k.ref, u2(rng));
      REQUIRE(q.pdf > 0.0f);
      DVec3 p(q.p);
      // p is the float rounding of an exact point: |p - exact| <= 2^-24 |p| (plus double rounding).
      double err = 0x1p-24 * glm::length(p) + 1e-13 * (dc + r);
      if (!(std::abs(glm::length(p - c) - r) <= err)) ++off_sphere;
      // On the near cap (p - c).(ref - p) >= 0; moving p by err changes that by err (|ref - p| + r).
      if (!(glm::dot(p - c, ref - p) >= -err * (glm::length(ref - p) + r))) ++hidden;
      DVec3 w = glm::normalize(p - ref);
      double omc = glm::dot(w - a, w - a) / 2.0;  // 1 - cos, without cancellation
      double v = (1.0 - omc) / double(q.pdf);
      e += v, e2 += v * v, m += omc, m2 += omc * omc;
    }
    double me = e / kN, se_e = std::sqrt(std::max(0.0, e2 / kN - me * me) / (kN - 1));
    double mm = m / kN, se_m = std::sqrt(std::max(0.0, m2 / kN - mm * mm) / (kN - 1));
    double exact_e = kPiD * sin2, exact_m = one_minus_cos_max / 2.0;
    // For tiny cones cos / pdf is nearly constant (se ~ 1e-13 relative), and the float pdf's own
    // rounding (about 15 float operations from center and radius) dominates: a floor of 16 ulps.
    double floor_e = 16.0 * 0x1p-24 * exact_e;
    INFO("r = " << r << ", d = " << dc << ": E " << me << " +- " << se_e << " vs " << exact_e << ", 1 - cos " << mm
                << " +- " << se_m << " vs " << exact_m);
    CHECK(off_sphere == 0);
    CHECK(hidden == 0);
    CHECK(std::abs(me - exact_e) <= 5.0 * se_e + floor_e);
    CHECK(std::abs(mm - exact_m) <= 5.0 * se_m);
  }
}

TEST_CASE("sampling pdfs integrate to 1", "[unit]") {
  Pcg32 rng(45, 9);
  const int kN = 200000;
  // The cone pdf over all directions from a point outside (uniform directions, 4 pi / N weights).
  Sphere s{Vec3(0, 0, 3), 1.0f};
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    Vec3 w = random_dir(rng);
    Hit h;
    double v = s.intersect(Ray{Vec3(0), w}, kInfinity, h) ? 4.0 * kPiD * s.pdf_sa(Vec3(0), w) : 0.0;
    sum += v, sum2 += v * v;
  }
  double mean = sum / kN, se = std::sqrt((sum2 / kN - mean * mean) / (kN - 1));
  INFO("cone: " << mean << " +- " << se);
  CHECK(std::abs(mean - 1.0) < 4.5 * se);
  // The polygon's even-odd area (its pdf is 1 / area) against the fraction of a box it covers,
  // for an outline with a hole and an island in it.
  auto poly = Polygon::from_points({Vec3(0, 0, 0), Vec3(6, 0, 0), Vec3(6, 6, 0), Vec3(0, 6, 0), Vec3(0, 0, 0),
                                    Vec3(1, 1, 0), Vec3(5, 1, 0), Vec3(3, 5, 0), Vec3(1, 1, 0), Vec3(2, 2, 0),
                                    Vec3(3, 2, 0), Vec3(3, 3, 0), Vec3(2, 2, 0)});
  REQUIRE(poly);
  sum = sum2 = 0.0;
  for (int i = 0; i < kN; ++i) {
    Hit h;
    Vec3 o(6.0f * rng.next_float(), 6.0f * rng.next_float(), 1.0f);
    double v = poly->intersect(Ray{o, Vec3(0, 0, -1)}, kInfinity, h) ? 36.0 / poly->area() : 0.0;
    sum += v, sum2 += v * v;
  }
  mean = sum / kN, se = std::sqrt((sum2 / kN - mean * mean) / (kN - 1));
  INFO("polygon: " << mean << " +- " << se << ", area " << poly->area());
  CHECK(std::abs(mean - 1.0) < 4.5 * se);
  CHECK(poly->area() == Approx(36.0 - 8.0 + 0.5));
}

TEST_CASE("area and solid-angle sampling estimate the same irradiance", "[analytic]") {
  // E = integral of cos theta over the sphere's cone = pi sin^2 theta_max (docs/analytic-oracles.md
  // § A.2, with L = 1), seen from a point whose normal points at the centre.
  Pcg32 rng(47, 10);
  Vec3 ref(0), n(0, 0, 1);
  Sphere s{Vec3(0, 0, 2.5f), 1.0f};
  double exact = kPiD * (1.0 / 6.25);
  const int kN = 200000;
  double sa = 0, sa2 = 0, ar = 0, ar2 = 0;
  for (int i = 0; i < kN; ++i) {
    ShapeSample q = s.sample_solid_angle(ref, u2(rng));
    Vec3 w = glm::normalize(q.p - ref);
    double v = glm::dot(w, n) / q.pdf;
    sa += v, sa2 += v * v;
    ShapeSample p = s.sample_area(u2(rng));
    Vec3 d = p.p - ref;
    float dist2 = glm::dot(d, d);
    Vec3 wd = d / std::sqrt(dist2);
    float cos_l = -glm::dot(p.n, wd);
    double va = cos_l > 0.0f ? double(glm::dot(wd, n)) * cos_l / dist2 / p.pdf : 0.0;  // the visible cap
    ar += va, ar2 += va * va;
  }
  double m1 = sa / kN, m2 = ar / kN;
  double se1 = std::sqrt((sa2 / kN - m1 * m1) / (kN - 1)), se2 = std::sqrt((ar2 / kN - m2 * m2) / (kN - 1));
  INFO("solid angle " << m1 << " +- " << se1 << ", area " << m2 << " +- " << se2 << ", exact " << exact);
  CHECK(std::abs(m1 - exact) < 4.5 * se1);
  CHECK(std::abs(m2 - exact) < 4.5 * se2);
  CHECK(std::abs(m1 - m2) < 4.5 * std::sqrt(se1 * se1 + se2 * se2));
  CHECK(se1 < se2);  // the reason to sample the cone
}

TEST_CASE("shapes report their areas", "[unit]") {
  CHECK(Sphere{Vec3(1), 2.0f}.area() == Approx(16.0 * kPiD));
  CHECK(Box{Vec3(0), Vec3(1, 2, 3)}.area() == Approx(22.0));
  CHECK(Disc{Vec3(0), Vec3(0, 1, 0), 2.0f, 1.0f}.area() == Approx(3.0 * kPiD));
  CHECK(Triangle{Vec3(0), Vec3(2, 0, 0), Vec3(0, 3, 0)}.area() == Approx(3.0));
  std::string err;
  CHECK_FALSE(Polygon::from_points({Vec3(0), Vec3(1, 0, 0)}, &err));
  CHECK(!err.empty());
  CHECK_FALSE(Polygon::from_points({Vec3(0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(0)}, &err));
  CHECK_FALSE(Polygon::from_points({Vec3(0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 1)}, &err));
}

TEST_CASE("a box tessellates into 12 outward triangles with shared corners", "[unit]") {
  const Box box{Vec3(-0.3f, 0.0f, -0.2f), Vec3(0.5f, 1.2f, 0.4f)};
  const glm::dmat4 placements[] = {
      glm::dmat4(1.0),
      glm::translate(glm::dmat4(1.0), glm::dvec3(-0.35, 0.0, 0.35)) *
          glm::rotate(glm::dmat4(1.0), glm::radians(20.0), glm::dvec3(0, 1, 0)),
      glm::scale(glm::dmat4(1.0), glm::dvec3(2.0, 0.5, 1.0)) *
          glm::rotate(glm::dmat4(1.0), 0.7, glm::normalize(glm::dvec3(1, 2, 3))),
      glm::scale(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 1.0)),  // a mirror
  };
  for (const glm::dmat4& m : placements) {
    const std::array<Triangle, 12> tris = box_triangles(box, m);
    const DVec3 centre(m * glm::dvec4(DVec3(0.5f * (box.lo + box.hi)), 1.0));
    std::vector<Vec3> vertices;
    double area = 0.0;
    for (int k = 0; k < 12; ++k) {
      const Triangle& t = tris[k];
      const DVec3 centroid = (DVec3(t.p0) + DVec3(t.p1) + DVec3(t.p2)) / 3.0;
      CHECK(glm::dot(DVec3(t.normal()), centroid - centre) > 0.0);  // outward
      // Triangle k lies on the face normal to axis k / 4: the transformed object normal.
      DVec3 n_obj(0.0);
      n_obj[k / 4] = (k / 2) % 2 ? 1.0 : -1.0;
      const DVec3 n = glm::normalize(glm::transpose(glm::inverse(glm::dmat3(m))) * n_obj);
      CHECK(glm::dot(DVec3(t.normal()), n) > 1.0 - 1e-6);
      area += t.area();
      for (const Vec3& v : {t.p0, t.p1, t.p2})
        if (std::find(vertices.begin(), vertices.end(), v) == vertices.end()) vertices.push_back(v);
    }
    CHECK(vertices.size() == 8);  // every corner computed once: bit-identical where faces meet
    if (m == glm::dmat4(1.0)) CHECK(area == Approx(box.area()).epsilon(1e-6));
  }
}

TEST_CASE("convex fans are made of simple convex planar outlines only", "[unit]") {
  const Vec3 up(0, 1, 0);
  // A square in y = 0, wound counter-clockwise seen from +y: two triangles facing +y.
  const std::vector<Vec3> square{Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, -1), Vec3(-1, 0, -1)};
  auto fan = convex_fan(square, up);
  REQUIRE(fan);
  CHECK(fan->size() == 2);
  float area = 0.0f;
  for (const Triangle& t : *fan) {
    CHECK(glm::dot(t.normal(), up) > 0.999999f);
    area += t.area();
  }
  CHECK(area == Approx(4.0f));
  CHECK_FALSE(convex_fan(square, -up));  // the winding gives the other side
  // A regular pentagon is fanned into 3; the pentagram through the same points (it turns the
  // same way at every vertex but winds twice) is refused.
  std::vector<Vec3> pentagon, star;
  for (int i = 0; i < 5; ++i) {
    const double a = 2.0 * kPi * i / 5.0;
    pentagon.push_back(Vec3(float(std::cos(a)), 0.0f, float(-std::sin(a))));
  }
  for (int i = 0; i < 5; ++i) star.push_back(pentagon[(2 * i) % 5]);
  REQUIRE(convex_fan(pentagon, up));
  CHECK(convex_fan(pentagon, up)->size() == 3);
  CHECK_FALSE(convex_fan(star, up));
  // A dart (one reflex vertex), a collinear vertex, a repeated vertex, points off the plane.
  const std::vector<Vec3> dart{Vec3(-1, 0, 1), Vec3(0, 0, 0.2f), Vec3(1, 0, 1), Vec3(0, 0, -1)};
  CHECK_FALSE(convex_fan(dart, up));
  CHECK_FALSE(convex_fan({Vec3(-1, 0, 1), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 0, -1)}, up));
  CHECK_FALSE(convex_fan({Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, 1), Vec3(0, 0, -1)}, up));
  CHECK_FALSE(convex_fan({Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(1, 1e-3f, -1), Vec3(-1, 0, -1)}, up));
  CHECK_FALSE(convex_fan({Vec3(-1, 0, 1), Vec3(1, 0, 1)}, up));
  // Off the plane by one float of the coordinates only: still planar to rounding.
  CHECK(convex_fan({Vec3(-1, 0, 1), Vec3(1, 0, 1), Vec3(1, 0x1p-24f, -1), Vec3(-1, 0, -1)}, up));
}
