// lights: the scene's lights as one sampleable set for next-event estimation (Veach 1997, 9.1;
// the lecture's slide 26, docs/lecture-map.md; pbrt-v4 ch. 12). A light is chosen by power or
// uniformly (LightSelection), then a point on it by area or by solid angle (LightSamplingMode), and
// the sample's pdf is per steradian at the receiver and includes the selection pmf, so that the
// direct-light estimator is always
//     E(x) ~ L cos(theta_x) / pdf_sa
// for area lights (L = Le) and delta lights alike (L = the irradiance at normal incidence that the
// light delivers at x, pdf_sa = the pmf, delta = true).
//
// Selection: one distribution over the lights (select_) serves sample(), pdf_sa() and
// sample_emission(), so the pmf in a sample's pdf and in the MIS pdf of a BSDF hit is always the
// one the sampler used. By power (the default), a light's share of the samples is its share of the
// scene's power: good where power says how much a light matters to a receiver, poor where it does
// not (Veach's plates: the fill light, Le r^2 = 200 against 1, takes 98 % of the samples, yet the
// plates show the reflections of the four others). Uniform: each of the n lights 1/n.
//
// What becomes a light, and its power (the selection weight is the channel average of the power,
// not the luminance, so that a pure blue light is never starved):
//   ris.inc RectLight  a one-sided parallelogram, Phi = pi Le A;
//   ris.inc SphereLight  Phi = 4 pi^2 r^2 Le (outward; it also emits inwards, seen from inside);
//   ris.inc PointLight  Phi = 4 pi I;
//   emissive shapes (Scene::emitters that are not ris.inc light geometry): triangles, discs,
//     polygons Phi = pi Le A per emitting side (2 pi Le A two-sided); spheres and boxes (closed,
//     convex: seen from outside only their outer side) pi Le A;
//   POV light_source (docs/povray-semantics.md § 1): irradiance at normal incidence pi C fade(d)
//     spot. This is no physical emitter (without fade it does not fall off at all), so its
//     selection "power" is that of the point light that gives the same irradiance at the reference
//     distance d_ref = fade_distance (1 scene unit without fade): 4 pi (pi C d_ref^2); a parallel
//     light counts as pi C over one square unit. An area_light is its n1 x n2 grid of delta
//     lightlets of colour C/(n1 n2), each shaded and shadowed on its own (POV-Ray's
//     area_illumination on, and not POV's product of average visibility and average shading,
//     docs/povray-semantics.md § 3): one sample picks one lightlet uniformly with u and jitters it
//     (when `jitter`) by the remapped u, so the jitter is deterministic in the sampler's numbers.
//     circular squashes the grid into a disc and orient turns the disc towards the lit point, as
//     POV-Ray does (PovLight::lightlet).
// Not lights: infinite emissive planes (no finite power; BSDF rays still see them; counted in
// unsampled_emitters()). Emitters that move, spheres and discs under a non-uniform scale and
// rotated boxes make the constructor throw std::invalid_argument naming the shape.
//
// Solid-angle mode: rectangles by the spherical rectangle (Urena et al. 2013) while its solid angle
// is in SphericalRectangle's precise range, spheres seen from outside by the cone they subtend;
// everything else (non-rectangular parallelograms, triangles, discs, polygons, a point inside a
// sphere, boxes) by area, converted with area_to_solid_angle.
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string_view>
#include <vector>

#include "common/lights/discrete_distribution.hpp"
#include "common/lights/spherical_rectangle.hpp"
#include "common/math.hpp"
#include "common/ray.hpp"
#include "common/scene/scene.hpp"
#include "common/shapes/hit.hpp"

namespace ris {

enum class LightSamplingMode { Area, SolidAngle };
// "area" or "solid-angle" (the --light-sampling option); throws std::invalid_argument otherwise.
LightSamplingMode parse_light_sampling_mode(std::string_view name);

// How a light is chosen: pmf proportional to its power, or 1/n for each of the n lights.
enum class LightSelection { Power, Uniform };
// "power" or "uniform" (the --light-selection option); throws std::invalid_argument otherwise.
LightSelection parse_light_selection(std::string_view name);
const char* light_selection_name(LightSelection selection);

struct Light {
  enum class Kind { Parallelogram, Sphere, Triangle, Disc, Polygon, Box, Point, Pov };
  Kind kind = Kind::Point;
  Rgb le{0.0f};            // radiance Le (area kinds), intensity I (Point), colour C (Pov)
  bool two_sided = false;  // area kinds: emits on both sides of n
  // Parallelogram: corner + s e1 + t e2 for s, t in [0, 1], unit normal n = cross(e1, e2) normalised.
  Vec3 corner{0.0f}, e1{0.0f}, e2{0.0f}, n{0.0f, 0.0f, 1.0f};
  bool rectangle = false;  // e1 and e2 perpendicular: spherical-rectangle sampling applies
  RectangleFrame rect;     // rectangle: its frame for SphericalRectangle, computed once
  Sphere sphere;
  Triangle triangle{};
  Disc disc;
  Polygon polygon;
  Box box;
  Vec3 position{0.0f};     // Point
  PovLight pov;            // Pov
  float area = 0.0f;
  double power = 0.0;      // W, channel average (see above)
  ShapeRef source{};       // the shape it came from (area kinds)
  int area_light = -1;     // index into Scene::area_lights, or -1
  Vec3 extent{0.0f};       // area kinds: max(|lo|, |hi|) of the bounds, for light_point_error

  bool is_delta() const { return kind == Kind::Point || kind == Kind::Pov; }
};

// One light sample seen from the receiver x.
struct LightSample {
  Vec3 p{0.0f};        // the point on the light (a delta light: its position)
  Vec3 n{0.0f};        // unit normal at p (0 for delta lights)
  Rgb L{0.0f};         // Le arriving along -wi; for a delta light the irradiance at normal incidence
  Vec3 wi{0.0f};       // unit direction from x to p
  float dist = 0.0f;   // |p - x|: the shadow ray's length (parallel lights: to the light's plane)
  float pdf_sa = 0.0f; // per steradian at x, selection pmf included (a delta light: the pmf alone)
  bool delta = false;
  int light = -1;
  Vec3 p_error{0.0f};  // bound on |p - exact point| per axis (light_point_error; 0 for delta lights)
};

// An emitted ray for light tracing (ch12): the origin by area (pdf_area, pmf included), the
// direction cosine-weighted about the emitting side (pdf_sa_dir). Delta positions (point lights)
// have pdf_area = the pmf and delta_position = true; Le is then the intensity I.
struct EmissionSample {
  Vec3 p{0.0f}, n{0.0f}, dir{0.0f};
  Rgb Le{0.0f};
  float pdf_area = 0.0f;
  float pdf_sa_dir = 0.0f;
  bool delta_position = false;
  int light = -1;
};

// A conservative bound on the rounding error of a point p sampled on the area light l, per axis: a
// sample is computed from the light's defining points (corner and edges, vertices, centre and
// radius), all inside its bounds, with a handful of roundings, so a few ulps of the larger of |p|
// and the bounds' magnitude bound it (pbrt-v4 3.9's error bounds, taken coarsely). Light tracing
// offsets its emitted rays by it, and shadow_ray the far end of a shadow ray.
Vec3 light_point_error(const Light& l, const Vec3& p);
// max(|lo|, |hi|) per axis of an area light's bounds (0 for delta lights): the part of the bound
// above that does not depend on p, which Lights keeps in Light::extent.
Vec3 light_extent(const Light& l);

// The shadow ray from the receiver's hit to a light sample, both ends moved robustly off their
// surfaces (spawn_ray_to(Hit, Hit)): far from the origin a light point's rounding exceeds any fixed
// fraction of the ray's length, and a shadow ray ending on the light's own surface would be
// blocked by the light itself (the furnace moved to 3e4: ch09 read 1.6 instead of 2). Delta
// lights are points (or, parallel, a plane at the light): the ray ends there as spawn_ray_to does.
Ray shadow_ray(const Hit& from, const LightSample& ls);
// The same ray when the receiver x = offset_ray_origin(from.p, from.p_error, from.ng, w_side) is
// at hand (the next-event estimators): x is the origin when the light lies on w_side's side of
// the surface (same_offset_side), so one offset of the two is saved, and the ray is the same bits.
Ray shadow_ray(const Hit& from, const Vec3& x, const Vec3& w_side, const LightSample& ls);

class Lights {
 public:
  Lights() = default;
  Lights(const Scene& scene, LightSamplingMode mode, LightSelection selection = LightSelection::Power);

  // Choose a light with u_select (by the selection pmf) and a point on it with u. False when the sample carries
  // nothing: no lights, the point faces away (one-sided, or the far side of a sphere), wi is below
  // the receiver's horizon (n_x != 0: pass n_x = 0 for receivers that also transmit), or the light
  // is grazing (pdf_sa infinite). x is the shadow ray's origin, offset_ray_origin(p, p_error, ng,
  // wo), not the hit point itself: for a receiver on a sphere light (the furnace) rounding decides
  // whether the hit point is inside or outside the sphere, and the wrong side loses samples. Pass
  // the same x to pdf_sa() for MIS weights.
  bool sample(const Vec3& x, const Vec3& n_x, float u_select, Vec2 u, LightSample* s) const;
  // The pdf_sa (pmf included) with which sample() generates the direction wi from x to the point p
  // (normal n_light) of light `light`: for MIS when a BSDF ray hits an emitter. 0 for delta lights.
  float pdf_sa(int light, const Vec3& x, const Vec3& p, const Vec3& n_light, const Vec3& wi) const;
  // The radiance light `light` emits from a point of normal n_light in the unit direction w_out.
  Rgb le(int light, const Vec3& n_light, const Vec3& w_out) const;
  // Light tracing: an emitted ray from a light chosen by the selection pmf; false when there is none, or for
  // POV light_sources, whose irradiance law is not an emitter's (ch12 rejects such scenes).
  bool sample_emission(float u_select, Vec2 u_pos, Vec2 u_dir, EmissionSample* e) const;

  // The light whose geometry is this shape (an emitter or ris.inc light geometry), or -1.
  int light_of(ShapeRef ref) const;
  float selection_pmf(int light) const { return select_.pmf(light); }
  double total_power() const { return total_power_; }
  size_t size() const { return lights_.size(); }
  bool empty() const { return lights_.empty(); }
  const Light& light(int i) const { return lights_.at(static_cast<size_t>(i)); }
  LightSamplingMode mode() const { return mode_; }
  LightSelection selection() const { return selection_; }
  int unsampled_emitters() const { return unsampled_; }

 private:
  bool sample_light(const Light& l, const Vec3& x, Vec2 u, LightSample* s) const;
  float pdf_sa_light(const Light& l, const Vec3& x, const Vec3& p, const Vec3& n_light, const Vec3& wi) const;
  void add(Light l);

  std::vector<Light> lights_;
  DiscreteDistribution select_;  // the selection pmf: by power or uniform (selection_)
  // Per shape kind, by shape index: its light or -1 (a flat table: ch09 asks at every vertex).
  static constexpr size_t kShapeKinds = static_cast<size_t>(ShapeRef::Kind::Plane) + 1;
  std::array<std::vector<int>, kShapeKinds> by_shape_;
  LightSamplingMode mode_ = LightSamplingMode::Area;
  LightSelection selection_ = LightSelection::Power;
  double total_power_ = 0.0;
  int unsampled_ = 0;
};

// A point uniform by area on an area light (pdf = pdf_area = 1/area); delta lights give pdf 0.
ShapeSample sample_light_area(const Light& l, Vec2 u);

// The selection power of a light (see the header comment), channel average, in W.
double light_power(const Light& l);

}  // namespace ris
