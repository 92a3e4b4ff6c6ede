// phong: the modified Phong lobe of Lafortune and Willems 1994 (see phong.hpp).
#include "common/bsdf/phong.hpp"

#include <stdexcept>  // the student copy replaces the exercise by a throw

#include "common/bsdf/fresnel.hpp"
#include "common/sampling.hpp"

namespace ris {

float phong_f(const Vec3& wo, const Vec3& wi, float n) {
  return phong_f_from_cos_n(phong_cos_n(wo, wi, n), n);
}

float phong_pdf_sa(const Vec3& wo, const Vec3& wi, float n) {
  return phong_pdf_sa_from_cos_n(phong_cos_n(wo, wi, n), n);
}

bool sample_phong(const Vec3& wo, float n, Vec2 u, PhongSample* s) {
  // BEGIN EXERCISE ch04/phong_sample
  // Sample cos^n about the mirror direction r (Lafortune and Willems 1994, sec. 4), rotate the lobe
  // frame onto r, and discard what falls below the horizon (the lobe is not clipped to the surface).
  // f cos / pdf = (n + 2)/(n + 1) cos(theta_i): the cos^n of f and of the pdf cancel exactly.
  const Vec3 lobe = sample_phong_lobe(u, n);
  const Vec3 wi = Frame(reflect_local(wo)).to_world(lobe);
  if (!(wi.z > 0)) return false;
  s->wi = wi;
  s->pdf_sa = pdf_sa_phong_lobe_from_one_minus_cos(one_minus_cos_theta(lobe), n);
  s->weight = (n + 2) / (n + 1) * wi.z;
  return s->pdf_sa > 0;
  // END EXERCISE
}

}  // namespace ris
