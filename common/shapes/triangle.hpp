// triangle: the watertight ray/triangle test of Woop, Benthin and Wald, "Watertight Ray/Triangle
// Intersection", JCGT 2(1), 2013, in the form of pbrt-v4 (shapes.cpp IntersectTriangle): translate
// to the ray origin, permute so the ray's largest axis is z, shear the ray onto +z, and evaluate the
// three 2-D edge functions. Edges shared by two triangles give bit-identical edge functions, so a
// ray can never slip between them. Exact zeros are re-evaluated in double.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/sample.hpp"

namespace ris {

struct Triangle {
  Vec3 p0, p1, p2;

  Aabb bounds() const {
    Aabb b;
    b.extend(p0);
    b.extend(p1);
    b.extend(p2);
    return b;
  }
  float area() const { return 0.5f * glm::length(glm::cross(p1 - p0, p2 - p0)); }
  // Unit normal by the winding (p0, p1, p2) counter-clockwise; (0, 0, 0) for a degenerate triangle.
  // (The cross product is scaled before its length is taken, which would overflow for large ones.)
  Vec3 normal() const {
    Vec3 c = glm::cross(p1 - p0, p2 - p0);
    float m = std::max(std::abs(c.x), std::max(std::abs(c.y), std::abs(c.z)));
    return m > 0.0f && std::isfinite(m) ? glm::normalize(c / m) : Vec3(0.0f);
  }
};

// The per-ray part of the test, computed once per ray: the permutation (kx, ky, kz) and the shear.
struct WatertightRay {
  Vec3 origin;
  int kx, ky, kz;
  float sx, sy, sz;

  explicit WatertightRay(const Ray& r);
};

// Barycentrics (b0, b1, b2) of the hit on p0, p1, p2 and its parameter t.
struct TriangleHit {
  float t, b0, b1, b2;
};

// Hit within (0, tmax)? The t > 0 test uses pbrt-v4's conservative bound on the error of t, so a ray
// spawned from an offset origin never finds its own triangle again.
bool intersect_triangle(const WatertightRay& ray, const Triangle& tri, float tmax, TriangleHit& hit);

// The point, its error bound (pbrt-v3 eq. 3.11: gamma(7) sum |b_i p_i|) and the unit normal.
Vec3 triangle_point(const Triangle& tri, const TriangleHit& h, Vec3& p_error);

// Uniform by area: pdf_area = 1 / area. The square-root map b0 = 1 - sqrt(u0), b1 = u1 sqrt(u0)
// (Turk 1990; Shirley and Chiu 1997).
ShapeSample sample_triangle_area(const Triangle& tri, Vec2 u);

}  // namespace ris
