// light_sampling: a point on a light seen from a receiver, by area or by solid angle, and the pdf
// per steradian of having drawn a given direction (for MIS). Area samples become solid-angle ones
// through area_to_solid_angle (pbrt-v4 eq. 4.9; docs/analytic-oracles.md § A.0).
#include <stdexcept>  // the student copy replaces the exercise by a throw

#include "common/lights/lights.hpp"
#include "common/lights/spherical_rectangle.hpp"
#include "common/sampling.hpp"
#include "common/shapes/triangle.hpp"

namespace ris {
namespace {

// A point drawn per unit area (ss.pdf = pdf_area) on a light, as a direction from x: fills p, n,
// wi, dist and the pdf per steradian at x. False when p = x or the light is grazing.
bool area_sample_to_solid_angle(const ShapeSample& ss, const Vec3& x, LightSample* s) {
  // BEGIN EXERCISE ch03/light_pdf_sa
  // Convert the area density to a density over directions at x: dA = dist^2 / |cos theta_light| dw.
  Vec3 d = ss.p - x;
  float dist2 = glm::dot(d, d);
  if (!(dist2 > 0.0f)) return false;
  s->dist = std::sqrt(dist2);
  s->wi = d / s->dist;
  s->p = ss.p;
  s->n = ss.n;
  s->pdf_sa = area_to_solid_angle(ss.pdf, dist2, std::abs(glm::dot(ss.n, s->wi)));
  return s->pdf_sa > 0.0f && std::isfinite(s->pdf_sa);
  // END EXERCISE
}

// A light point drawn per steradian at x (pdf_sa): the direction, distance and pdf.
bool point_seen_from(const Vec3& x, const Vec3& p, const Vec3& n, float pdf_sa, LightSample* s) {
  Vec3 d = p - x;
  s->dist = glm::length(d);
  if (!(s->dist > 0.0f) || !(pdf_sa > 0.0f) || !std::isfinite(pdf_sa)) return false;
  s->p = p;
  s->n = n;
  s->wi = d / s->dist;
  s->pdf_sa = pdf_sa;
  return true;
}

bool inside_sphere(const Sphere& sp, const Vec3& x) {
  Vec3 d = x - sp.center;
  return glm::dot(d, d) <= sp.radius * sp.radius;
}

// Cone sampling needs x clearly outside: a receiver on the sphere itself (a furnace wall that is
// the light) sits within float rounding of the surface, where the cone degenerates to a half space
// and its near root to x itself, and which side x is on is decided by rounding (measured: +0.3 %
// of direct light in the furnace). Points within a relative 5e-6 of the radius (|x - c|^2 <=
// r^2 (1 + 1e-5), tens of float ulps) are sampled by area, which is always valid. Dimensionless.
bool cone_applies(const Sphere& sp, const Vec3& x) {
  Vec3 d = x - sp.center;
  return glm::dot(d, d) > sp.radius * sp.radius * (1.0f + 1e-5f);
}

// 1 - cos theta_max of the cone a sphere subtends from x outside it (no cancellation for tiny cones).
float cone_one_minus_cos(const Sphere& sp, const Vec3& x) {
  Vec3 to_c = sp.center - x;
  return one_minus_cos_from_sin2(sp.radius * sp.radius / glm::dot(to_c, to_c));
}

bool inside_box(const Box& b, const Vec3& x) {
  return x.x >= b.lo.x && x.x <= b.hi.x && x.y >= b.lo.y && x.y <= b.hi.y && x.z >= b.lo.z && x.z <= b.hi.z;
}

// Which side of a light point faces x, and does it emit there? Closed convex lights (spheres, boxes)
// seen from outside hide their far side; from inside every point is seen from its inner side.
bool emits_towards(const Light& l, const Vec3& x, const Vec3& n, const Vec3& wi) {
  float cos_l = -glm::dot(n, wi);
  switch (l.kind) {
    case Light::Kind::Sphere:
      return inside_sphere(l.sphere, x) ? l.two_sided : cos_l > 0.0f;
    case Light::Kind::Box:
      return inside_box(l.box, x) ? l.two_sided : cos_l > 0.0f;
    default:
      return cos_l > 0.0f || (l.two_sided && cos_l < 0.0f);
  }
}

// Solid-angle mode applies the spherical rectangle to rectangular lights (in its precise range).
bool spherical_rectangle_applies(const Light& l, LightSamplingMode mode) {
  return mode == LightSamplingMode::SolidAngle && l.rectangle;
}

// POV-Ray light_source (docs/povray-semantics.md § 1, § 3): one lightlet of the grid, chosen
// uniformly by u, jittered by the remapped u; L = pi C fade(d) spot, the n1 n2 lightlets' share
// C/(n1 n2) cancelling against the 1/(n1 n2) probability of the choice.
bool sample_pov(const PovLight& pov, const Vec3& x, Vec2 u, LightSample* s) {
  int i = 0, j = 0;
  float ji = 0.0f, jj = 0.0f;
  if (pov.area) {
    float fi = u.x * static_cast<float>(pov.size1), fj = u.y * static_cast<float>(pov.size2);
    i = std::min(static_cast<int>(fi), pov.size1 - 1);
    j = std::min(static_cast<int>(fj), pov.size2 - 1);
    ji = std::clamp(fi - static_cast<float>(i), 0.0f, kOneMinusEpsilon) - 0.5f;
    jj = std::clamp(fj - static_cast<float>(j), 0.0f, kOneMinusEpsilon) - 0.5f;
  }
  Vec3 p = pov.lightlet(i, j, ji, jj, x);
  Vec3 d = p - x;
  float dist = glm::length(d);
  if (!(dist > 0.0f)) return false;
  if (pov.kind == PovLight::Kind::Parallel) {
    // A directional light: its direction everywhere; the shadow ray ends at the light's plane.
    Vec3 axis = pov.position - pov.point_at;
    float len = glm::length(axis);
    if (!(len > 0.0f)) return false;
    s->wi = axis / len;
    s->dist = std::max(0.0f, glm::dot(d, s->wi));
    s->p = x + s->dist * s->wi;
  } else {
    s->wi = d / dist;
    s->dist = dist;
    s->p = p;
  }
  s->L = kPi * pov.color * pov.fade(dist) * pov.spot(-s->wi);
  s->n = Vec3(0.0f);
  s->pdf_sa = 1.0f;
  s->delta = true;
  return max_component(s->L) > 0.0f;
}

}  // namespace

ShapeSample sample_light_area(const Light& l, Vec2 u) {
  ShapeSample ss;
  switch (l.kind) {
    case Light::Kind::Parallelogram: ss = {l.corner + u.x * l.e1 + u.y * l.e2, l.n, 1.0f / l.area}; break;
    case Light::Kind::Sphere: ss = l.sphere.sample_area(u); break;
    case Light::Kind::Triangle:
      ss = sample_triangle_area(l.triangle, u);
      ss.n = l.n;
      break;
    case Light::Kind::Disc: ss = l.disc.sample_area(u); break;
    case Light::Kind::Polygon: ss = l.polygon.sample_area(u); break;
    case Light::Kind::Box: ss = l.box.sample_area(u); break;
    case Light::Kind::Point:
    case Light::Kind::Pov: ss.pdf = 0.0f; break;
  }
  return ss;
}

bool Lights::sample_light(const Light& l, const Vec3& x, Vec2 u, LightSample* s) const {
  s->delta = false;
  s->L = l.le;
  ShapeSample ss;
  switch (l.kind) {
    case Light::Kind::Point: {
      Vec3 d = l.position - x;
      float dist2 = glm::dot(d, d);
      if (!(dist2 > 0.0f)) return false;
      s->dist = std::sqrt(dist2);
      s->wi = d / s->dist;
      s->p = l.position;
      s->n = Vec3(0.0f);
      s->L = l.le / dist2;  // I / d^2: irradiance at normal incidence
      s->pdf_sa = 1.0f;
      s->delta = true;
      return std::isfinite(max_component(s->L));
    }
    case Light::Kind::Pov: return sample_pov(l.pov, x, u, s);
    case Light::Kind::Parallelogram: {
      bool front = glm::dot(x - l.corner, l.n) > 0.0f;
      if (!front && !l.two_sided) return false;
      if (spherical_rectangle_applies(l, mode_)) {
        // Urena et al. 2013: uniform over the rectangle's solid angle.
        const SphericalRectangle sr(x, l.rect);
        if (sr.usable()) return point_seen_from(x, sr.sample(u), l.n, static_cast<float>(1.0 / sr.solid_angle()), s);
      }
      break;
    }
    case Light::Kind::Sphere:
      if (mode_ == LightSamplingMode::SolidAngle && cone_applies(l.sphere, x)) {
        // Sphere::sample_cone: every sample is a visible point, by the near root in double.
        Sphere::ConeSample c;
        if (!l.sphere.sample_cone(x, u, c)) return false;
        s->p = c.point.p;
        s->n = c.point.n;
        s->wi = c.wi;
        s->dist = c.dist;
        s->pdf_sa = c.point.pdf;
        return true;
      }
      break;
    default: break;
  }
  ss = sample_light_area(l, u);
  if (!area_sample_to_solid_angle(ss, x, s)) return false;
  return emits_towards(l, x, s->n, s->wi);
}

Vec3 light_extent(const Light& l) {
  Aabb b;
  switch (l.kind) {
    case Light::Kind::Parallelogram:
      b.extend(l.corner);
      b.extend(l.corner + l.e1);
      b.extend(l.corner + l.e2);
      b.extend(l.corner + l.e1 + l.e2);
      break;
    case Light::Kind::Sphere: b = l.sphere.bounds(); break;
    case Light::Kind::Triangle: b = l.triangle.bounds(); break;
    case Light::Kind::Disc: b = l.disc.bounds(); break;
    case Light::Kind::Polygon: b = l.polygon.bounds(); break;
    case Light::Kind::Box: b = l.box.bounds(); break;
    case Light::Kind::Point:
    case Light::Kind::Pov: return Vec3(0.0f);
  }
  return glm::max(glm::abs(b.lo), glm::abs(b.hi));
}

Vec3 light_point_error(const Light& l, const Vec3& p) {
  if (l.is_delta()) return Vec3(0.0f);
  return gamma_bound(8) * glm::max(glm::abs(p), light_extent(l));
}

namespace {

// The shadow ray from the origin po (the receiver's offset hit point) to the light sample: as
// spawn_ray_to(Hit, Hit) does, the light's end is offset off the light's surface towards po; a
// delta light's point is the end itself (spawn_ray_to(Hit, point)).
Ray shadow_ray_from(const Vec3& po, float time, const LightSample& ls) {
  const bool point = ls.delta || ls.n == Vec3(0.0f);
  const Vec3 end = point ? ls.p : offset_ray_origin(ls.p, ls.p_error, ls.n, po - ls.p);
  return segment_ray(po, end, time);
}

}  // namespace

Ray shadow_ray(const Hit& from, const LightSample& ls) {
  return shadow_ray_from(spawn_origin(from, ls.p - from.p), from.time, ls);
}

Ray shadow_ray(const Hit& from, const Vec3& x, const Vec3& w_side, const LightSample& ls) {
  const Vec3 to_light = ls.p - from.p;
  const bool reuse = same_offset_side(from.ng, to_light, w_side);
  const Vec3 po = reuse ? x : spawn_origin(from, to_light);
  return shadow_ray_from(po, from.time, ls);
}

bool Lights::sample(const Vec3& x, const Vec3& n_x, float u_select, Vec2 u, LightSample* s) const {
  float pmf = 0.0f;
  int i = select_.sample(u_select, &pmf);
  if (i < 0) return false;
  if (!sample_light(lights_[static_cast<size_t>(i)], x, u, s)) return false;
  // light_point_error with the light's extent kept by the constructor.
  s->p_error = s->delta ? Vec3(0.0f) : gamma_bound(8) * glm::max(glm::abs(s->p), lights_[static_cast<size_t>(i)].extent);
  s->light = i;
  s->pdf_sa *= pmf;
  bool below = n_x != Vec3(0.0f) && glm::dot(s->wi, n_x) <= 0.0f;
  return !below && s->pdf_sa > 0.0f && std::isfinite(s->pdf_sa);
}

float Lights::pdf_sa_light(const Light& l, const Vec3& x, const Vec3& p, const Vec3& n_light,
                           const Vec3& wi) const {
  if (l.is_delta()) return 0.0f;
  if (!emits_towards(l, x, n_light, wi)) return 0.0f;
  if (l.kind == Light::Kind::Parallelogram) {
    if (spherical_rectangle_applies(l, mode_)) {
      // The solid angle alone (no sampling setup): pdf_sa = 1 / S wherever the light is seen.
      const double omega = rectangle_solid_angle(x, l.rect);
      if (SphericalRectangle::usable(omega)) return static_cast<float>(1.0 / omega);
    }
  }
  if (l.kind == Light::Kind::Sphere && mode_ == LightSamplingMode::SolidAngle && cone_applies(l.sphere, x))
    return pdf_sa_uniform_cone(cone_one_minus_cos(l.sphere, x));
  Vec3 d = p - x;
  return area_to_solid_angle(1.0f / l.area, glm::dot(d, d), std::abs(glm::dot(n_light, wi)));
}

float Lights::pdf_sa(int light, const Vec3& x, const Vec3& p, const Vec3& n_light, const Vec3& wi) const {
  if (light < 0 || static_cast<size_t>(light) >= lights_.size()) return 0.0f;
  return select_.pmf(light) * pdf_sa_light(lights_[static_cast<size_t>(light)], x, p, n_light, wi);
}

}  // namespace ris
