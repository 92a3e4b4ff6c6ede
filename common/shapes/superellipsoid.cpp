#include "common/shapes/superellipsoid.hpp"

#include <cmath>

namespace ris {
namespace {

double signed_pow(double a, double p) { return std::copysign(std::pow(std::abs(a), p), a); }

}  // namespace

double superellipsoid_value(double e, double n, const DVec3& p) {
  const double xy = std::pow(std::abs(p.x), 2.0 / e) + std::pow(std::abs(p.y), 2.0 / e);
  return std::pow(xy, e / n) + std::pow(std::abs(p.z), 2.0 / n) - 1.0;
}

SuperellipsoidMesh tessellate_superellipsoid(double e, double n, int segments) {
  SuperellipsoidMesh m;
  const int rings = segments / 2;  // latitude steps from the south pole (v = -pi/2) to the north
  auto vertex = [&](double u, double v) {
    const double cu = std::cos(u), su = std::sin(u), cv = std::cos(v), sv = std::sin(v);
    m.points.emplace_back(signed_pow(cv, n) * signed_pow(cu, e),
                          signed_pow(cv, n) * signed_pow(su, e), signed_pow(sv, n));
    const DVec3 g(signed_pow(cv, 2.0 - n) * signed_pow(cu, 2.0 - e),
                  signed_pow(cv, 2.0 - n) * signed_pow(su, 2.0 - e), signed_pow(sv, 2.0 - n));
    const double gl = glm::length(g);
    m.normals.push_back(std::isfinite(gl) && gl > 0.0 ? g / gl : DVec3(0.0));
  };
  // The poles once each, the rings between them with `segments` points each.
  vertex(0.0, -0.5 * kPiD);
  for (int j = 1; j < rings; ++j)
    for (int i = 0; i < segments; ++i)
      vertex(2.0 * kPiD * i / segments, kPiD * (double(j) / rings - 0.5));
  vertex(0.0, 0.5 * kPiD);
  const int south = 0, north = 1 + (rings - 1) * segments;
  auto ring = [&](int j, int i) { return 1 + (j - 1) * segments + (i % segments); };
  for (int i = 0; i < segments; ++i) {
    m.faces.push_back({south, ring(1, i + 1), ring(1, i)});
    for (int j = 1; j + 1 < rings; ++j) {
      m.faces.push_back({ring(j, i), ring(j, i + 1), ring(j + 1, i + 1)});
      m.faces.push_back({ring(j, i), ring(j + 1, i + 1), ring(j + 1, i)});
    }
    m.faces.push_back({north, ring(rings - 1, i), ring(rings - 1, i + 1)});
  }
  return m;
}

}  // namespace ris
