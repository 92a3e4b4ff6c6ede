// emission: where a light path starts (light tracing, ch12; bidirectional path tracing starts its
// light subpaths the same way, ch13). The emitted ray of Lights::sample_emission (a light by power,
// a point by area, a cosine direction), the side of a closed emitter, the power the path starts
// with, and the densities of its point and direction for any given point and direction
// (bidirectional MIS needs them for paths that another strategy made; Veach 1997, ch. 10).
#pragma once

#include <cmath>
#include <stdexcept>  // the exercise stub throws std::logic_error

#include "common/lights/lights.hpp"
#include "common/math.hpp"
#include "common/sampling.hpp"

namespace ris {

// Closed emitters (spheres, boxes) emit on both sides, as in POV-Ray: a camera inside sees their
// inner side (scenes/furnace.pov). Lights::sample_emission shoots only outwards (and, selecting by
// power, weighs the outer power), so a light path picks the side itself, each with probability 1/2.
inline bool is_closed(const Light& l) {
  return l.kind == Light::Kind::Sphere || l.kind == Light::Kind::Box;
}

// The side of a closed emitter's ray, each with probability 1/2 (it joins pdf_sa_dir): u < 1/2
// turns it inwards, the direction mirrored through the tangent plane keeping its cosine density
// about the flipped normal.
inline void choose_closed_side(float u, EmissionSample* e) {
  if (u < 0.5f) {
    e->dir -= 2.0f * glm::dot(e->dir, e->n) * e->n;
    e->n = -e->n;
  }
  e->pdf_sa_dir *= 0.5f;
}

// The power a light path starts with ("choose power per sample", the lecture's slide 28): the
// emitted radiance times the cosine at the light over the densities of the point (per area, the
// light's selection pmf included) and of the direction (per steradian): Le |cos| / (pdf_area
// pdf_sa). A point light (delta position) has intensity I in Le and no cosine: I / (pmf pdf_sa).
// With the cosine direction of Lights::sample_emission every ray of a light carries the same power,
// Phi / pmf.
inline Rgb emitted_power(const EmissionSample& e) {
  // BEGIN EXERCISE ch12/emitted_power
  const float cos_emit = e.delta_position ? 1.0f : std::abs(glm::dot(e.n, e.dir));
  return e.Le * (cos_emit / (e.pdf_area * e.pdf_sa_dir));
  // END EXERCISE
}

// The density per unit area (selection pmf included) with which a light path starts at a point of
// light `light`: pmf / area (sample_light_area is uniform by area); a point light: the pmf alone
// (a delta position, the same factor for every strategy that starts there).
inline float emission_pdf_area(const Lights& lights, int light) {
  const Light& l = lights.light(light);
  const float pmf = lights.selection_pmf(light);
  return l.is_delta() ? pmf : pmf / l.area;
}

// The density per steradian with which a light path leaves a point of `l` (normal n) in the unit
// direction w: the cosine density about the emitting side, halved where either side may be taken
// (two-sided flat emitters: Lights::sample_emission picks one; closed ones: choose_closed_side);
// a one-sided emitter only in front; a point light uniform over the sphere.
inline float emission_pdf_dir(const Light& l, const Vec3& n, const Vec3& w) {
  if (l.kind == Light::Kind::Point) return pdf_sa_uniform_sphere();
  const float cos_emit = glm::dot(n, w);
  if (l.two_sided || is_closed(l)) return 0.5f * pdf_sa_cosine_hemisphere(std::abs(cos_emit));
  return cos_emit > 0.0f ? pdf_sa_cosine_hemisphere(cos_emit) : 0.0f;
}

}  // namespace ris
