// Tests of common/shapes/superellipsoid: the tessellation's vertices lie on POV-Ray's implicit
// surface, its triangles face outward, its shading normals are the implicit function's gradient
// direction, and its triangles stay within the stated distance of the surface (0.5 % of the
// half-size at the triangles' centroids, measured along the ray from the centre, for exponents
// from 0.1 to 3).
#include <catch2/catch.hpp>
#include <cmath>

#include "common/shapes/superellipsoid.hpp"

using namespace ris;

namespace {

// The surface is star-shaped about the origin: bisect the scale that puts c on it.
double radial_distance(double e, double n, const DVec3& c) {
  double lo = 0.0, hi = 4.0;
  for (int k = 0; k < 100; ++k) {
    const double m = 0.5 * (lo + hi);
    (superellipsoid_value(e, n, m * c) < 0.0 ? lo : hi) = m;
  }
  return glm::length(c) * std::abs(1.0 - 0.5 * (lo + hi));
}

// The implicit function's gradient direction by central differences (independent of Barr's form).
DVec3 numeric_normal(double e, double n, const DVec3& p) {
  const double h = 1e-6;
  DVec3 g;
  for (int i = 0; i < 3; ++i) {
    DVec3 a = p, b = p;
    a[i] += h;
    b[i] -= h;
    g[i] = superellipsoid_value(e, n, a) - superellipsoid_value(e, n, b);
  }
  return glm::normalize(g);
}

}  // namespace

TEST_CASE("a superellipsoid's mesh lies on its surface and faces outward", "[unit]") {
  for (double e : {0.1, 0.5, 1.0, 2.5}) {
    for (double n : {0.1, 0.5, 1.0, 2.5}) {
      INFO("e " << e << ", n " << n);
      const SuperellipsoidMesh m = tessellate_superellipsoid(e, n);
      double worst_vertex = 0.0, worst_face = 0.0;
      int inward = 0;
      for (const DVec3& p : m.points)
        worst_vertex = std::max(worst_vertex, std::abs(superellipsoid_value(e, n, p)));
      for (const auto& f : m.faces) {
        const DVec3 a = m.points[f[0]], b = m.points[f[1]], c = m.points[f[2]];
        const DVec3 centroid = (a + b + c) / 3.0;
        worst_face = std::max(worst_face, radial_distance(e, n, centroid));
        if (glm::dot(glm::cross(b - a, c - a), centroid) < 0.0) ++inward;
      }
      CHECK(worst_vertex < 1e-12);
      CHECK(worst_face < 5e-3);
      CHECK(inward == 0);
    }
  }
}

TEST_CASE("a superellipsoid's shading normals are its gradient direction", "[unit]") {
  for (double e : {0.5, 1.0, 1.5}) {
    for (double n : {0.5, 1.0, 1.5}) {
      INFO("e " << e << ", n " << n);
      const SuperellipsoidMesh m = tessellate_superellipsoid(e, n);
      int checked = 0;
      for (size_t i = 0; i < m.points.size(); i += 7) {
        const DVec3& p = m.points[i];
        // Away from the coordinate planes, where the gradient is smooth.
        if (std::abs(p.x) < 0.05 || std::abs(p.y) < 0.05 || std::abs(p.z) < 0.05) continue;
        CHECK(glm::dot(m.normals[i], numeric_normal(e, n, p)) == Approx(1.0).margin(1e-6));
        ++checked;
      }
      CHECK(checked > 50);
    }
  }
  // A sphere (e = n = 1): the points are unit and the normals are the points.
  const SuperellipsoidMesh s = tessellate_superellipsoid(1.0, 1.0);
  for (size_t i = 0; i < s.points.size(); ++i) {
    CHECK(glm::length(s.points[i]) == Approx(1.0).epsilon(1e-12));
    CHECK(glm::length(s.normals[i] - s.points[i]) < 1e-12);
  }
}
