// light_emission: emitted rays for light tracing (ch12; Veach 1997, 10.2; pbrt-v4 Light::SampleLe).
// The origin is uniform by area on a light chosen by the selection pmf, the direction cosine-weighted
// about the emitting side's normal (Le cos / pdf = pi Le per unit area: every ray of a light carries
// the same power; by power selection, every ray of every light). Flat two-sided emitters pick their side with the first direction number.
#include "common/lights/lights.hpp"
#include "common/sampling.hpp"

namespace ris {

bool Lights::sample_emission(float u_select, Vec2 u_pos, Vec2 u_dir, EmissionSample* e) const {
  float pmf = 0.0f;
  int i = select_.sample(u_select, &pmf);
  if (i < 0) return false;
  const Light& l = lights_[static_cast<size_t>(i)];
  e->light = i;
  e->Le = l.le;
  e->delta_position = false;
  if (l.kind == Light::Kind::Pov) return false;
  if (l.kind == Light::Kind::Point) {
    e->p = l.position;
    e->n = Vec3(0.0f);
    e->dir = sample_uniform_sphere(u_dir);
    e->pdf_sa_dir = pdf_sa_uniform_sphere();
    e->pdf_area = pmf;
    e->delta_position = true;
    return true;
  }
  ShapeSample ss = sample_light_area(l, u_pos);
  // Closed lights emit outwards only (their inside is enclosed); flat two-sided ones on both sides.
  bool closed = l.kind == Light::Kind::Sphere || l.kind == Light::Kind::Box;
  Vec3 n = ss.n;
  float side_pmf = 1.0f;
  if (l.two_sided && !closed) {
    side_pmf = 0.5f;
    if (u_dir.x < 0.5f) {
      u_dir.x = std::min(2.0f * u_dir.x, kOneMinusEpsilon);
    } else {
      u_dir.x = std::min(2.0f * u_dir.x - 1.0f, kOneMinusEpsilon);
      n = -n;
    }
  }
  Vec3 local = sample_cosine_hemisphere(u_dir);
  e->pdf_sa_dir = side_pmf * pdf_sa_cosine_hemisphere(local.z);
  if (!(e->pdf_sa_dir > 0.0f)) return false;
  e->p = ss.p;
  e->n = n;
  e->dir = Frame(n).to_world(local);
  e->pdf_area = pmf * ss.pdf;
  return true;
}

}  // namespace ris
