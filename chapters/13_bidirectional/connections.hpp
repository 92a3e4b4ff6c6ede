// connections: the four kinds of strategy (s, t) of bidirectional path tracing (bidirectional.hpp
// says which is which) and the densities each one recomputes for its weight. Strategy (s, t) joins
// the first s vertices of the light subpath y to the first t vertices of the camera subpath z into
// a path of n = s + t vertices, n - 2 scattering events (Veach 1997, 10.2):
//   (0, t)  the camera subpath found an emitter at z_{t-1} by itself (ch08's estimator);
//   (1, t)  next-event estimation at z_{t-1}: a light point sampled from it (ch09, ch10);
//   (s, 1)  the light subpath's y_{s-1} joined to a point on the lens and splatted into the pixel
//           it lands in (light tracing, ch12);
//   (s, t)  y_{s-1} joined to z_{t-1} by a shadow ray, both BSDFs evaluated:
//             beta_y f_y(w_in -> w) |n_g,y . w| |n_s,z . w| / d^2  f_z(w -> wo) beta_z
//           (the light end's cosine against its geometric normal: Veach's adjoint correction, 5.3).
// Each gives its unweighted contribution f / p and the densities of the path it made under both
// walks (PathDensities), which the join completes: the light walk's density of the camera end and
// of the vertex after it, and the camera walk's density of the light end and the vertex before it
// (pbrt-v4's MISWeight updates the same four). The weight itself is bidirectional.hpp's.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "chapters/13_bidirectional/subpaths.hpp"
#include "common/camera/camera.hpp"
#include "common/camera/camera_connection.hpp"
#include "common/lights/emission.hpp"
#include "common/lights/light_sample_estimate.hpp"
#include "common/lights/lights.hpp"
#include "common/sampler.hpp"
#include "common/shapes/hit.hpp"
#include "common/world.hpp"

namespace ris::ch13 {

// The densities of one complete path x_0 .. x_{n-1} under both walks, as the connection of the
// strategy being weighted sees them (x_0 on a light, x_{n-1} the camera; bidirectional.hpp).
struct PathDensities {
  int n = 0;                          // vertices (0: not weighted, --strategy)
  const float* pdf_light = nullptr;   // [n] p_L(x_j), per unit area
  const float* pdf_camera = nullptr;  // [n] p_E(x_j), per unit area (x_{n-1}: 1)
  const uint8_t* delta = nullptr;     // [n] x_j cannot be an end of a connection (1)
  bool light_hittable = false;        // strategy 0 can find x_0 (x_0 is a surface)
  bool light_emits = false;           // strategies that start a light walk at x_0 exist
  bool light_samplable = false;       // next-event estimation can pick x_0 (strategy 1, n >= 3)
  float nee_over_emission = 1.0f;     // p_nee(x_0 | x_1) / p_L(x_0)
};

// What one strategy gives for the current pair of subpaths.
struct Contribution {
  Rgb value{0.0f};     // unweighted: the path's contribution over its density (0: nothing)
  PathDensities path;  // the densities its MIS weight is computed from
  Vec2 film{0.0f};     // t = 1: where on the film it lands
};

// The densities of the other walk near a join, for PathDensities (x_s the camera end, x_{s-1} the
// light end).
struct ConnectionPdfs {
  float light_at_camera_end = 0.0f;  // p_L(x_s) (t >= 2; s = 0: the emission density of x_0)
  float light_after = 0.0f;          // p_L(x_{s+1}) (t >= 3)
  float camera_at_light_end = 0.0f;  // p_E(x_{s-1}) (s >= 1)
  float camera_before = 0.0f;        // p_E(x_{s-2}) (s >= 2)
  float nee_over_emission = 1.0f;    // p_nee(x_0 | x_1) / p_L(x_0) (n >= 3)
};

// Black (or negative): nothing to add. A NaN is something: it goes on, to be counted.
inline bool carries_nothing(const Rgb& c) { return c.r <= 0.0f && c.g <= 0.0f && c.b <= 0.0f; }

// Which strategies the light at x_0 allows (PathDensities' light_*).
struct LightEnd {
  bool hittable = false, emits = false, samplable = false;
};
inline LightEnd light_end(const Lights& lights, int light) {
  if (light < 0)
    return {true, false, false};  // an emitter Lights cannot sample: the camera walk alone
  const Light& l = lights.light(light);
  return {!l.is_delta(), l.kind != Light::Kind::Pov, true};
}

// Strategy (0, t): the camera subpath's z_{t-1} = x_0 is on an emitter.
inline ConnectionPdfs emitter_hit_pdfs(const Lights& lights, const Vertex* z, int t) {
  const Vertex& e = z[t - 1];
  ConnectionPdfs c;
  if (e.light < 0) return c;
  c.light_at_camera_end = emission_pdf_area(lights, e.light);
  if (t >= 3) {
    const Vertex& next = z[t - 2];
    const Vec3 w = glm::normalize(next.p() - e.p());
    c.light_after = to_area(emission_pdf_dir(lights.light(e.light), e.ng(), w), e, next);
    c.nee_over_emission =
        nee_density(lights, e.light, e.p(), e.ng(), next.receiver) / c.light_at_camera_end;
  }
  return c;
}

// Strategies with s >= 1: the light end L = x_{s-1} (y[s-1], or the next-event sample for s = 1,
// t >= 2) joined to the camera end C = x_s (z[t-1], or the lens point for t = 1). plane: the
// camera's film (read only when t = 1).
inline ConnectionPdfs connection_pdfs(const Lights& lights, const FilmPlane& plane, const Vertex* y,
                                      int s, const Vertex* z, int t) {
  const Vertex& L = y[s - 1];
  const Vertex& C = z[t - 1];
  const Vec3 w = glm::normalize(C.p() - L.p());  // from the light end toward the camera end
  ConnectionPdfs c;
  if (t >= 2) {
    const float pdf_sa = L.kind == Vertex::Kind::Light
                             ? emission_pdf_dir(lights.light(L.light), L.ng(), w)
                             : L.bsdf.pdf_sa(L.wo, w);
    c.light_at_camera_end = to_area(pdf_sa, L, C);
  }
  if (t >= 3) c.light_after = to_area(C.bsdf.pdf_sa(-w, C.wo), C, z[t - 2]);
  const float pdf_sa_camera =
      C.kind == Vertex::Kind::Camera ? perspective_pdf_sa(plane, -w) : C.bsdf.pdf_sa(C.wo, -w);
  c.camera_at_light_end = to_area(pdf_sa_camera, C, L);
  if (s >= 2) c.camera_before = to_area(L.bsdf.pdf_sa(w, L.wo), L, y[s - 2]);
  if (s + t >= 3) {
    if (s >= 2)
      c.nee_over_emission = y[1].pdf_nee / y[0].pdf_fwd;
    else  // s = 1, t >= 2: L is the next-event sample of C
      c.nee_over_emission = nee_density(lights, L.light, L.p(), L.ng(), C.receiver) / L.pdf_fwd;
  }
  return c;
}

// Per-thread arrays for the weights (one entry per vertex of the longest path).
struct WeightScratch {
  std::vector<float> pdf_light, pdf_camera, q;
  std::vector<uint8_t> delta;
  std::vector<double> ratio;
  explicit WeightScratch(int max_vertices = 0)
      : pdf_light(max_vertices),
        pdf_camera(max_vertices),
        q(max_vertices),
        delta(max_vertices),
        ratio(max_vertices) {}
};

// The densities of strategy (s, t)'s path: the subpaths' stored ones (y[0..s-1], z[0..t-1]) with
// the join's recomputed ones in their places, the connection's two ends marked connectable.
inline PathDensities path_densities(const Vertex* y, int s, const Vertex* z, int t,
                                    const ConnectionPdfs& c, LightEnd end, WeightScratch& w) {
  const int n = s + t;
  float* pl = w.pdf_light.data();
  float* pc = w.pdf_camera.data();
  uint8_t* delta = w.delta.data();
  for (int j = 0; j < s; ++j) {
    pl[j] = y[j].pdf_fwd;
    pc[j] = y[j].pdf_rev;
    delta[j] = y[j].kind == Vertex::Kind::Surface && y[j].delta;
  }
  for (int j = s; j < n; ++j) {
    const Vertex& v = z[n - 1 - j];
    pc[j] = v.pdf_fwd;
    pl[j] = v.pdf_rev;
    delta[j] = v.delta;
  }
  if (t >= 2) {
    pl[s] = c.light_at_camera_end;
    delta[s] = 0;
  }
  if (t >= 3) pl[s + 1] = c.light_after;
  if (s >= 1) {
    pc[s - 1] = c.camera_at_light_end;
    delta[s - 1] = 0;
  }
  if (s >= 2) pc[s - 2] = c.camera_before;
  PathDensities path;
  path.n = n;
  path.pdf_light = pl;
  path.pdf_camera = pc;
  path.delta = delta;
  path.light_hittable = end.hittable;
  path.light_emits = end.emits;
  path.light_samplable = end.samplable;
  path.nee_over_emission = c.nee_over_emission;
  return path;
}

// The next-event sample as the light end of strategy (1, t).
inline Vertex nee_vertex(const Lights& lights, const LightSample& ls) {
  Vertex v;
  v.kind = Vertex::Kind::Light;
  v.sh.hit.p = ls.p;
  v.sh.hit.ng = ls.n;
  v.light = ls.light;
  v.delta = ls.delta;
  v.pdf_fwd = emission_pdf_area(lights, ls.light);
  return v;
}

// The contributions of the four kinds of strategy. `weighted` false: no densities (a single
// strategy rendered alone, --strategy, has weight 1).
struct Connections {
  const World& world;
  const Lights& lights;
  int width = 0, height = 0;
  bool weighted = true;

  PathDensities densities(const Vertex* y, int s, const Vertex* z, int t, const ConnectionPdfs& c,
                          int light, WeightScratch& w) const {
    return weighted ? path_densities(y, s, z, t, c, light_end(lights, light), w) : PathDensities{};
  }

  // (0, t): the emission the camera subpath found at z_{t-1}.
  Contribution emitter_hit(const Vertex* z, int t, WeightScratch& w) const {
    const Vertex& e = z[t - 1];
    Contribution c;
    if (carries_nothing(e.le)) return c;
    c.value = e.beta * e.le;
    c.path = densities(nullptr, 0, z, t, emitter_hit_pdfs(lights, z, t), e.light, w);
    return c;
  }

  // (1, t >= 2): next-event estimation at z_{t-1}, one light sample and its shadow ray (ch10).
  Contribution light_sample(const Vertex* z, int t, Sampler& s, uint64_t* rays,
                            WeightScratch& w) const {
    const Vertex& v = z[t - 1];
    Contribution c;
    if (!v.bsdf.has_non_delta() || lights.empty()) return c;
    const float u_select = s.get_1d(SampleUse::LightSelect);
    const Vec2 u = s.get_2d(SampleUse::Light);
    // ch03's light sample (common/lights/light_sample_estimate.hpp).
    const LightSampleEstimate e =
        estimate_light_sample(world, lights, v.sh.hit, v.receiver, v.bsdf, v.wo, u_select, u);
    *rays += e.shadow_ray;
    if (!e.visible) return c;
    c.value = v.beta * e.value;
    const LightSample& ls = e.light;
    const Vertex light = nee_vertex(lights, ls);
    c.path = densities(&light, 1, z, t, connection_pdfs(lights, FilmPlane{}, &light, 1, z, t),
                       ls.light, w);
    return c;
  }

  // (s, 1): y_{s-1} joined to a point of the lens (ch12's connection, the camera's importance).
  Contribution camera_hit(const Vertex* y, int s, const CameraDesc& cam, Sampler& sampler,
                          uint64_t* rays, WeightScratch& w) const {
    const Vertex& v = y[s - 1];
    Contribution c;
    if (s == 1 ? v.delta : !v.bsdf.has_non_delta()) return c;  // a point light is never seen
    CameraConnection cc;
    const Vec2 lens_u = cam.has_lens() ? sampler.get_2d(SampleUse::Lens) : Vec2(0.5f);
    if (!connect_to_camera(cam, width, height, v.p(), lens_u, &cc)) return c;
    const float cos_x = std::abs(glm::dot(v.ng(), cc.wi));
    Ray shadow;
    if (s == 1) {  // the emitter seen directly (ch12's depth 0)
      const Light& l = lights.light(v.light);
      const Rgb le = is_closed(l) ? l.le : lights.le(v.light, v.ng(), cc.wi);
      c.value = le * (cos_x * cc.weight / v.pdf_fwd);
      // From the lens to the light point moved off the emitter toward the lens (ch12).
      shadow = segment_ray(cc.p_lens,
                           offset_ray_origin(v.p(), v.sh.hit.p_error, v.ng(), cc.p_lens - v.p()),
                           v.sh.hit.time);
    } else {
      c.value = v.beta * v.bsdf.eval(cc.wi, v.wo) * (cos_x * cc.weight);
      shadow = spawn_ray_to(v.sh.hit, cc.p_lens);
    }
    if (carries_nothing(c.value)) return Contribution{};
    ++*rays;
    if (world.occluded(shadow)) return Contribution{};
    c.film = cc.film;
    const FilmPlane plane = film_plane(cam);
    const Vertex lens = camera_vertex(cam, plane, cc.p_lens, v.sh.hit.time);
    c.path =
        densities(y, s, &lens, 1, connection_pdfs(lights, plane, y, s, &lens, 1), y[0].light, w);
    return c;
  }

  // (s >= 2, t >= 2): y_{s-1} and z_{t-1} joined by a shadow ray.
  Contribution join(const Vertex* y, int s, const Vertex* z, int t, uint64_t* rays,
                    WeightScratch& w) const {
    const Vertex& a = y[s - 1];
    const Vertex& b = z[t - 1];
    Contribution c;
    if (!a.bsdf.has_non_delta() || !b.bsdf.has_non_delta()) return c;
    const Vec3 d = b.p() - a.p();
    const float dist2 = glm::dot(d, d);
    if (!(dist2 > 0.0f)) return c;
    const Vec3 wab = d / std::sqrt(dist2);  // from the light end toward the camera end
    const float g = std::abs(glm::dot(a.ng(), wab)) * b.bsdf.abs_cos(wab) / dist2;
    c.value = a.beta * a.bsdf.eval(wab, a.wo) * (g * b.bsdf.eval(b.wo, -wab)) * b.beta;
    if (carries_nothing(c.value)) return Contribution{};
    ++*rays;
    if (world.occluded(spawn_ray_to(a.sh.hit, b.sh.hit))) return Contribution{};
    c.path = densities(y, s, z, t, connection_pdfs(lights, FilmPlane{}, y, s, z, t), y[0].light, w);
    return c;
  }
};

}  // namespace ris::ch13
