// subpaths: the two random walks of bidirectional path tracing and the vertices they leave
// (Veach 1997, 10.2; pbrt-v4 BDPTIntegrator's Vertex and RandomWalk).
//
// A camera subpath z_0 z_1 ... starts on the lens (z_0) and samples BSDFs as ch10 does; a light
// subpath y_0 y_1 ... starts on a light (y_0, chosen by power, a point by area, a cosine
// direction: ch12) and samples the adjoint BSDFs with Veach's shading-normal correction. Every
// vertex keeps what a connection through it needs: its throughput beta (the subpath's
// contribution up to and including the vertex, divided by the densities that made it), its BSDF,
// and two densities PER UNIT AREA (Veach 1997, 10.2: the strategies' densities are products of
// these, so they must share one measure):
//   pdf_fwd  the density with which its own walk made it, from the vertex before;
//   pdf_rev  the density with which the OTHER walk would make it, from the vertex after it in
//            its own subpath (known once that one is sampled; the connection fills in the last
//            two of each subpath itself, bidirectional.hpp).
// A density per steradian at x becomes one per unit area at y by |cos theta_y| / |x - y|^2
// (to_area); points (a point light, the camera) take no cosine. A delta lobe (mirror, glass) has
// no density per steradian, a Dirac: every strategy that can make a path through a delta vertex
// x_j samples that Dirac, either the camera walk toward x_{j-1} or the light walk toward x_{j+1},
// so it cancels in their ratios, but its conversions to area, cos/d^2 at x_{j-1} or at x_{j+1},
// do not. So the Dirac is stored as 1 per steradian (kDeltaPdfSa) and converted like any density
// (pbrt-v4 stores 0 and reads it as 1, dropping the conversion; the weights then still sum to 1,
// but give mirror-reflected lamps found by chance (0, t) weight they should not have: fireflies
// on glass.pov's floor).
#pragma once

#include <cmath>
#include <cstdint>

#include "common/bsdf/bsdf.hpp"
#include "common/bsdf/path_throughput.hpp"
#include "common/camera/camera.hpp"
#include "common/lights/emission.hpp"
#include "common/lights/lights.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/math.hpp"
#include "common/roulette/roulette.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/shapes/offset.hpp"
#include "common/world.hpp"

namespace ris::ch13 {

// One vertex of a subpath.
struct Vertex {
  enum class Kind : uint8_t { Camera, Light, Surface };
  Kind kind = Kind::Surface;
  // Surface: the hit. Light: its point (hit.p, hit.p_error), the light's own normal (hit.ng:
  // outward on a closed emitter, whatever side the walk left from; 0 for a point light) and the
  // time. Camera: the lens point, the film normal, the time.
  SurfaceHit sh;
  Vec3 wo{0.0f};  // surface: unit direction toward the vertex before it in its subpath
  Vec3 receiver{
      0.0f};       // surface: the hit moved robustly to wo's side (NEE and Lights' pdfs from here)
  Bsdf bsdf;       // surface: how it scatters (no lobes elsewhere)
  Rgb beta{0.0f};  // the subpath's throughput up to this vertex; light vertex: Le / pdf_fwd
  Rgb le{
      0.0f};  // surface: the emission toward wo (what the camera walk finds, s = 0); light: Le or I
  float pdf_fwd =
      0.0f;  // per unit area: its own walk made it (camera vertex: 1, the lens is the same for all)
  float pdf_rev = 0.0f;  // per unit area: the other walk would make it
  float pdf_nee = 0.0f;  // light subpath's y_1: the density per unit area of y_0 by next-event
                         // estimation from y_1
  int light =
      -1;  // light vertex: its light; surface: the light its shape is (Lights::light_of), or -1
  // Surface: the walk left it through a delta lobe. Light: a delta position (point light).
  // Camera: orthographic (no point can be connected to it).
  bool delta = false;

  const Vec3& p() const { return sh.hit.p; }
  const Vec3& ng() const { return sh.hit.ng; }
  // A density per unit area here carries the cosine (a point light and the camera have none).
  bool on_surface() const { return kind == Kind::Surface || (kind == Kind::Light && !delta); }
};

// A density per steradian at `from` of the direction toward `to`, as a density per unit area at
// `to`: times |cos theta_to| / distance^2 (Veach 1997, 8.2.2; pbrt-v4 Vertex::ConvertDensity).
inline float to_area(float pdf_sa, const Vertex& from, const Vertex& to) {
  const Vec3 d = to.p() - from.p();
  const float dist2 = glm::dot(d, d);
  if (!(dist2 > 0.0f)) return 0.0f;
  const float pdf = pdf_sa / dist2;
  return to.on_surface() ? pdf * std::abs(glm::dot(to.ng(), d)) / std::sqrt(dist2) : pdf;
}

// What a delta lobe's Dirac is stored as, per steradian (see above): the same for both walks.
inline constexpr float kDeltaPdfSa = 1.0f;

// The density per steradian with which the walk leaves v in the unit direction w: the camera by
// perspective_pdf_sa (an orthographic one: none, stored as 0), a light by its emission, a surface
// by its BSDF (through a delta lobe: kDeltaPdfSa).
inline float leave_pdf_sa(const Vertex& v, const Vec3& w, const Lights& lights,
                          const FilmPlane& plane) {
  switch (v.kind) {
    case Vertex::Kind::Camera:
      return v.delta ? 0.0f : perspective_pdf_sa(plane, w);
    case Vertex::Kind::Light:
      return emission_pdf_dir(lights.light(v.light), v.ng(), w);
    case Vertex::Kind::Surface:
      break;
  }
  return v.delta ? kDeltaPdfSa : v.bsdf.pdf_sa(v.wo, w);
}

// The surface vertex of hit h, the next after `prev` in its subpath.
inline Vertex surface_vertex(const SurfaceHit& h, const Vertex& prev, const Rgb& beta,
                             const Lights& lights) {
  Vertex v;
  v.kind = Vertex::Kind::Surface;
  v.sh = h;
  v.wo = glm::normalize(prev.p() - h.hit.p);
  v.receiver = spawn_origin(h.hit, v.wo);
  v.bsdf = Bsdf(*h.material, h.ns, h.hit.ng);
  v.beta = beta;
  v.le = emitted_radiance(h);
  v.light = lights.light_of(h.shape);
  return v;
}

// The densities of the step prev -> v of a walk (before: the vertex before prev, or null): v's
// pdf_fwd, and before's pdf_rev (the other walk, coming from v, leaves prev toward before). Both
// are functions of the vertices' positions alone, directions from one to the next, never of the
// directions the walk drew: so every strategy that evaluates them for the same path, here or in
// its join (connections.hpp), gets the same numbers, and the weights sum to 1 to rounding.
inline void link(Vertex* before, const Vertex& prev, Vertex& v, const Lights& lights,
                 const FilmPlane& plane) {
  const Vec3 w = glm::normalize(v.p() - prev.p());
  v.pdf_fwd = to_area(leave_pdf_sa(prev, w, lights, plane), prev, v);
  if (before && prev.kind == Vertex::Kind::Surface)
    before->pdf_rev =
        to_area(prev.delta ? kDeltaPdfSa : prev.bsdf.pdf_sa(w, prev.wo), prev, *before);
}

// The camera vertex z_0 at the origin of `ray` (the pinhole, a lens point, a point of an
// orthographic film).
inline Vertex camera_vertex(const CameraDesc& cam, const FilmPlane& plane, const Vec3& p,
                            float time) {
  Vertex z;
  z.kind = Vertex::Kind::Camera;
  z.sh.hit.p = p;
  z.sh.hit.ng = plane.n;
  z.sh.hit.time = time;
  z.beta = Rgb(1.0f);
  z.pdf_fwd = 1.0f;
  z.delta = cam.projection != CameraDesc::Projection::Perspective;
  return z;
}

// The light vertex y_0 of emission sample e: n_light is the light's own normal there (before a
// closed emitter's side was chosen: Lights' pdfs expect the outward one).
inline Vertex light_vertex(const Lights& lights, const EmissionSample& e, const Vec3& n_light,
                           float time) {
  Vertex y;
  y.kind = Vertex::Kind::Light;
  y.sh.hit.p = e.p;
  y.sh.hit.ng = n_light;
  y.sh.hit.p_error = e.delta_position ? Vec3(0.0f) : light_point_error(lights.light(e.light), e.p);
  y.sh.hit.time = time;
  y.light = e.light;
  y.le = e.Le;
  y.delta = e.delta_position;
  y.pdf_fwd = e.pdf_area;
  y.beta = e.Le / e.pdf_area;
  return y;
}

// The density per unit area with which next-event estimation from the receiver x (a hit point
// moved to the side it sees from) picks the point p (normal n) of light `light` (selection pmf
// included); a delta light: its pmf, as for the emission (the same delta position).
inline float nee_density(const Lights& lights, int light, const Vec3& p, const Vec3& n,
                         const Vec3& x) {
  if (lights.light(light).is_delta()) return lights.selection_pmf(light);
  const Vec3 d = p - x;
  const float dist2 = glm::dot(d, d);
  if (!(dist2 > 0.0f)) return 0.0f;
  const float dist = std::sqrt(dist2);
  return lights.pdf_sa(light, x, p, n, d / dist) * std::abs(glm::dot(n, d)) / (dist2 * dist);
}

// The two walks. Each returns how many vertices it left in its array (at most max_vertices).
struct Walks {
  const World& world;
  const Lights& lights;
  // After each BSDF sample (common/roulette/roulette.hpp; none: --max-depth alone).
  RouletteParams roulette;

  // The roulette decision after vertex k's BSDF sample: false when the walk ends. rel_beta: the
  // throughput's largest channel relative to the walk's start.
  bool survive(int k, float rel_beta, const Vertex& v, Sampler& s, Rgb* beta) const {
    if (roulette.mode == RouletteMode::None) return true;
    DecisionPoint d;
    d.vertex = k;
    d.beta = rel_beta;
    if (roulette.mode == RouletteMode::Albedo) {
      const Rgb a = v.bsdf.albedo_hint(v.wo);
      d.albedo = (a.r + a.g + a.b) / 3.0f;
    }
    const float q = survival_probability(roulette, d);
    return q >= 1.0f || play_roulette(q, s.get_1d(SampleUse::Roulette), beta);
  }

  // z_0 at the ray's origin, then the hits of BSDF-sampled rays (Transport::Radiance, as ch10).
  int camera_walk(const CameraDesc& cam, const Ray& camera_ray, int max_vertices, Vertex* z,
                  Sampler& s, uint64_t* rays) const {
    // Perspective: the film position is uniform over the pixel, so over the whole film the ray
    // has density perspective_pdf_sa (pbrt-v4's PDF_We: the t = 1 strategy splats over the film).
    const FilmPlane plane = film_plane(cam);
    z[0] = camera_vertex(cam, plane, camera_ray.origin, camera_ray.time);
    Rgb beta(1.0f);
    Ray ray = camera_ray;
    int count = 1;
    while (count < max_vertices) {
      ++*rays;
      SurfaceHit h;
      if (!world.intersect(ray, &h)) break;  // POV-Ray's default background: black
      Vertex& v = z[count];
      v = surface_vertex(h, z[count - 1], beta, lights);
      link(count >= 2 ? &z[count - 2] : nullptr, z[count - 1], v, lights, plane);
      if (++count == max_vertices) break;
      BsdfSample bs;
      const Vec2 u = s.get_2d(SampleUse::Bsdf);
      if (!v.bsdf.sample(v.wo, u, s.get_1d(SampleUse::Bsdf), Transport::Radiance, &bs)) break;
      v.delta = bs.delta;
      if (!update_throughput(bs, &beta)) break;
      // A non-finite throughput goes on, to be counted where it contributes.
      if (is_finite(beta) && !survive(count - 1, max_component(beta), v, s, &beta)) break;
      ray = extend_ray(h.hit, v.receiver, v.wo, bs.wi);
    }
    return count;
  }

  // y_0 on a light (Lights::sample_emission, a closed emitter's side by choose_closed_side), then
  // the hits of adjoint-BSDF-sampled rays (Transport::Importance) with Veach's shading-normal
  // correction |n_s . w_in| |n_g . w_out| / (|n_g . w_in| |n_s . w_out|) (1997, 5.3), as ch12.
  int light_walk(float time, int max_vertices, Vertex* y, Sampler& s, uint64_t* rays) const {
    if (max_vertices < 1) return 0;
    const float u_select = s.get_1d(SampleUse::LightSelect);
    const Vec2 u_pos = s.get_2d(SampleUse::Light), u_dir = s.get_2d(SampleUse::Light);
    EmissionSample e;
    if (!lights.sample_emission(u_select, u_pos, u_dir, &e))
      return 0;  // none, or POV light_sources
    const Vec3 n_light = e.n;
    if (is_closed(lights.light(e.light))) choose_closed_side(s.get_1d(SampleUse::Other), &e);
    y[0] = light_vertex(lights, e, n_light, time);
    const Rgb beta0 = emitted_power(e);
    Rgb beta = beta0;
    Ray ray;
    ray.origin = e.delta_position ? e.p : offset_ray_origin(e.p, y[0].sh.hit.p_error, e.n, e.dir);
    ray.dir = e.dir;
    ray.tmax = kInfinity;
    ray.time = time;
    int count = 1;
    while (count < max_vertices) {
      ++*rays;
      SurfaceHit h;
      if (!world.intersect(ray, &h)) break;
      Vertex& v = y[count];
      v = surface_vertex(h, y[count - 1], beta, lights);  // v.wo: toward the light side
      const float cos_ng_in = std::abs(glm::dot(h.hit.ng, v.wo));
      if (!(cos_ng_in > 0.0f)) break;
      v.beta *= std::abs(glm::dot(h.ns, v.wo)) / cos_ng_in;
      beta = v.beta;
      link(count >= 2 ? &y[count - 2] : nullptr, y[count - 1], v, lights, FilmPlane{});
      if (count == 1) v.pdf_nee = nee_density(lights, e.light, e.p, n_light, v.receiver);
      if (++count == max_vertices) break;
      BsdfSample bs;
      const Vec2 u = s.get_2d(SampleUse::Bsdf);
      if (!v.bsdf.sample(v.wo, u, s.get_1d(SampleUse::Bsdf), Transport::Importance, &bs)) break;
      const float cos_ns_out = std::abs(glm::dot(h.ns, bs.wi));
      if (!(cos_ns_out > 0.0f)) break;
      v.delta = bs.delta;
      beta *= bs.weight * (std::abs(glm::dot(h.hit.ng, bs.wi)) / cos_ns_out);
      if (max_component(beta) <= 0.0f) break;
      float rel = 0.0f;  // the throughput relative to the emitted power (ch12's roulette measure)
      for (int k = 0; k < 3; ++k)
        if (beta0[k] > 0.0f) rel = std::max(rel, beta[k] / beta0[k]);
      if (is_finite(beta) && !survive(count - 1, rel, v, s, &beta)) break;
      ray = extend_ray(h.hit, v.receiver, v.wo, bs.wi);
    }
    return count;
  }
};

}  // namespace ris::ch13
