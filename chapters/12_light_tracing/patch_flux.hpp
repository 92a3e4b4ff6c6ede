// patch_flux: the measuring equation on a sensor patch (the lecture's slide 16: sensors measure
// "flux/power on a surface patch"), estimated by gathering and by shooting (slide 28), the two
// random walks of this chapter side by side on the simplest sensor there is.
//
// A patch P of area A with sensitivity W_e(x, w) = 1 for x on P and w in its front hemisphere
// measures the flux through it,
//     Phi = integral over P and H+ of  W_e L_i(x, w) cos theta dw dA(x)  = integral over P of E(x) dA,
// E the irradiance. The patch is the rectangle that the scene's orthographic camera covers
// (location + [-1/2, 1/2] right + [-1/2, 1/2] up, its front where direction points): a sensor, not a
// surface, so it casts no shadow and reflects nothing. Pixel (i, j) of the image measures the mean
// irradiance over its part of the patch (W_e = 1 / A_pixel there), so Phi = A x the image mean.
// Both estimators measure the flux that arrives straight from the lights (paths without a
// scattering event), for which closed forms exist (docs/analytic-oracles.md § A.4 and § A.10):
//   a Lambertian square of radiance L facing a parallel patch of the same size at distance c:
//       Phi = pi L A F, F of Howell's C-11 (X = Y = 1: F = 0.199825);
//   a point light of intensity I: Phi = integral of I cos theta / d^2 dA = I Omega, Omega the solid
//       angle of the patch seen from the light (a unit square at distance 1/2 on its axis: 2 pi / 3).
//
// Gathering ("start at the measuring device", slide 28): a point x uniform over the pixel's part
// of the patch, a light sample seen from x (Lights::sample: a light by its selection pmf, a point on
// it), one shadow ray:  E(x) ~ L cos theta_x V / pdf_sa. A point light is found this way only.
// Shooting ("start at the lights, choose power per sample ... measure only when photons hit the
// measurement device"): a particle of power beta from the lights (sample_particle, emitted_power);
// if its first segment crosses the patch from the front before it hits anything, it lands there:
// the flux gains beta, the pixel it lands in beta / A_pixel. A particle of a point light lands
// with probability Omega / (4 pi) and carries 4 pi I / (selection pmf).
#pragma once

#include "chapters/12_light_tracing/light_tracing.hpp"
#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/image/filter.hpp"

namespace ris::ch12 {

// The sensor patch of an orthographic camera: its centre, edge vectors, unit front normal, area.
struct SensorPatch {
  Vec3 centre{0.0f}, right{1.0f, 0.0f, 0.0f}, up{0.0f, 1.0f, 0.0f}, n{0.0f, 0.0f, 1.0f};
  float area = 1.0f;
};

inline SensorPatch sensor_patch(const CameraDesc& cam) {
  SensorPatch p;
  p.centre = cam.location;
  p.right = cam.right;
  p.up = cam.up;
  const Vec3 c = glm::cross(cam.right, cam.up);
  p.area = glm::length(c);
  p.n = c / p.area;
  if (glm::dot(p.n, cam.direction) < 0.0f) p.n = -p.n;
  return p;
}

// The film position of a point on the patch's plane, or false outside the patch: the orthographic
// camera's ray that starts there (project_to_film of the point one direction in front of it).
inline bool patch_film_position(const CameraDesc& cam, int width, int height, const Vec3& p, Vec2* film) {
  return project_to_film(cam, width, height, p + cam.direction, film);
}

// Gathering: one pixel sample is one point of the patch and one light sample; it returns the
// irradiance estimate E(x) (the render loop's film averages it per pixel).
struct PatchGather {
  const World& world;
  const Lights& lights;
  CameraRays camera;  // the orthographic camera; a shutter time when something moves

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const Vec2 film = filter_film_position(FilterKind::Box, px, py, s.get_2d(SampleUse::Pixel));
    const CameraSample c = camera.at_shutter_time(s);
    const SensorPatch patch = sensor_patch(c.camera);
    Hit at;  // the point of the patch, as the origin of its shadow ray (exact: no surface there)
    at.p = generate_ray(c.camera, camera.width, camera.height, film, c.lens, c.time).origin;
    at.p_error = Vec3(0.0f);
    at.ng = patch.n;
    at.time = c.time;
    const float u_select = s.get_1d(SampleUse::LightSelect);
    LightSample ls;
    if (!lights.sample(at.p, patch.n, u_select, s.get_2d(SampleUse::Light), &ls)) return Rgb(0.0f);
    ++ctx.rays;
    if (world.occluded(shadow_ray(at, ls))) return Rgb(0.0f);
    return ls.L * (glm::dot(ls.wi, patch.n) / ls.pdf_sa);
  }
};

// Shooting: one pixel sample is one particle from the lights (the pixel it is drawn for does not
// matter); it splats beta / A_pixel where it lands, into `film` (light_tracing_image turns the
// splat sums into irradiance), and returns beta, or 0 when it misses: the film's sample mean is
// then the flux estimate, with its standard error.
class PatchShoot {
 public:
  PatchShoot(const World& world, const Lights& lights, const CameraRays& camera, Film* film)
      : world_(world), lights_(lights), camera_(camera), film_(film) {}

  Rgb operator()(int, int, ThreadContext& ctx) const {
    Sampler& s = ctx.sampler;
    const CameraSample c = camera_.at_shutter_time(s);
    const CameraDesc& cam = c.camera;
    const float time = c.time;
    const SensorPatch patch = sensor_patch(cam);
    EmissionSample e;
    bool closed = false;
    if (!sample_particle(lights_, s, &e, &closed)) return Rgb(0.0f);
    const Rgb beta = emitted_power(e);
    const Ray ray = particle_ray(lights_, e, time);
    ++ctx.rays;
    SurfaceHit h;
    const float t_end = world_.intersect(ray, &h) ? h.hit.t : kInfinity;
    Vec3 p;
    Vec2 film;
    if (!crosses_front(ray, t_end, patch.centre, patch.n, &p) ||
        !patch_film_position(cam, camera_.width, camera_.height, p, &film))
      return Rgb(0.0f);
    if (!is_finite(beta)) return Rgb(std::numeric_limits<float>::quiet_NaN());
    film_->splat(film, beta / patch.area);
    return beta;
  }

 private:
  const World& world_;
  const Lights& lights_;
  CameraRays camera_;
  Film* film_;
};

// The flux through the patch, and its standard error.
struct PatchFlux {
  Rgb flux{0.0f}, std_error{0.0f};
};

// From a rendered film of independent samples: `scale` times the mean over pixels of the pixel
// means, (scale / P) sum_p mean_p, and its standard error (scale / P) sqrt(sum_p var_p / n_p).
// Gathering: scale = A, each pixel's mean estimating the mean irradiance over its part of the
// patch. Shooting: scale = 1, each pixel's samples being particles' flux contributions.
inline PatchFlux patch_flux_of(const Film& film, double scale) {
  DVec3 sum(0.0), var(0.0);
  for (int y = 0; y < film.height(); ++y)
    for (int x = 0; x < film.width(); ++x) {
      sum += film.pixel(x, y).stats.mean;
      var += film.pixel(x, y).stats.variance_of_mean();
    }
  const double pixels = static_cast<double>(film.width()) * film.height();
  PatchFlux f;
  f.flux = Rgb(sum * (scale / pixels));
  f.std_error = Rgb(glm::sqrt(var) * (scale / pixels));
  return f;
}

}  // namespace ris::ch12
