// sphere: ray/sphere with the numerically stable quadratic of Haines, Guenther and Akenine-Moeller,
// "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems (2019) ch. 7, evaluated in
// double, then re-projected onto the sphere (pbrt-v3 section 3.9.4); sampling by area and by the
// cone of directions it subtends (pbrt-v4 Sphere::Sample, on the warps of common/sampling.hpp),
// the cone's point by the near root in double, exact from r/d = 1e-5 to huge spheres close by.
#pragma once

#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/sample.hpp"

namespace ris {

struct Sphere {
  Vec3 center{0.0f};
  float radius = 1.0f;

  Aabb bounds() const { return {center - Vec3(radius), center + Vec3(radius)}; }
  float area() const { return 4.0f * kPi * radius * radius; }
  Vec3 normal(const Vec3& p) const { return glm::normalize(p - center); }

  // The nearest hit in (0, tmax): fills t, p, p_error, ng (outward), uv = (phi / 2 pi, theta / pi).
  bool intersect(const Ray& ray, float tmax, Hit& hit) const;

  // Uniform on the surface: pdf_area = 1 / (4 pi r^2).
  ShapeSample sample_area(Vec2 u) const;
  // Uniform in the cone of directions the sphere subtends from ref; the pdf is pdf_sa. From inside
  // the sphere it falls back to area sampling, converted to solid angle.
  ShapeSample sample_solid_angle(const Vec3& ref, Vec2 u) const;
  // The cone sample itself, for ref outside the sphere: the point (pdf = pdf_sa), the sampled unit
  // direction wi from ref and the distance along it. False when ref is inside or the sample fails.
  struct ConeSample {
    ShapeSample point;
    Vec3 wi{0.0f, 0.0f, 1.0f};
    float dist = 0.0f;
  };
  bool sample_cone(const Vec3& ref, Vec2 u, ConeSample& out) const;
  // The pdf_sa of sample_solid_angle for a direction wi (unit) from ref that hits the sphere.
  float pdf_sa(const Vec3& ref, const Vec3& wi) const;
};

}  // namespace ris
