// ray_casting: chapter 01's idea in one header. One camera ray per pixel sample, its closest hit,
// and what the hit shows (an AOV). No light transport yet: the "shaded" AOV is an eye light.
//
// The measuring equation (the lecture's slide 16): a pixel measures
//     M_j = integral over the pixel area A_j of  W_j(x) L(x <- camera ray through x) dx,
// and with the box filter W_j = 1 / |A_j| the pixel value is the average radiance over its area.
// Its Monte Carlo estimate with film positions x_k uniform in the pixel is (1/N) sum L(x_k); with
// one sample per pixel that is one uniformly placed ray per pixel (an unbiased but aliased image).
// That is what ch01 renders by default (`--pixel area`). `--pixel centre` puts the one ray at the
// pixel centre instead: POV-Ray's image without anti-aliasing (a point sample, not the measuring
// equation), handy for the POV-Ray cross-check and exact per-pixel tests.
//
// Simulated here: nothing of the sampled effects. The camera is the pinhole (or orthographic)
// camera at shutter time 0: no lens sample even when the scene has an aperture (depth of field is
// chapter 05) and no time sample even when something moves (motion blur is chapter 06): the camera
// and every shape as they are at clock = 0. The program says so in a warning
// (common/camera/camera_sample.hpp: CameraEffects::of_chapter(1) draws neither sample).
#pragma once

#include <optional>
#include <string_view>

#include "common/camera/camera.hpp"
#include "common/camera/camera_sample.hpp"
#include "common/lights/surface_radiance.hpp"
#include "common/run/render.hpp"
#include "common/sampler.hpp"
#include "common/world.hpp"

namespace ris::ch01 {

// What a camera ray's hit shows (linear values, 0 where the ray misses).
enum class Aov {
  Shaded,  // eye light: rho |cos theta| + Le (see eye_light)
  Normal,  // the shading normal n mapped to colour as (n + 1) / 2
  Albedo,  // the material's Lambertian albedo rho = pigment x diffuse
  Depth,   // the distance from the ray origin to the hit, in scene units
};
enum class PixelSampling { Area, Centre };

inline std::optional<Aov> parse_aov(std::string_view s) {
  if (s == "shaded") return Aov::Shaded;
  if (s == "normal") return Aov::Normal;
  if (s == "albedo") return Aov::Albedo;
  if (s == "depth") return Aov::Depth;
  return std::nullopt;
}

// The film position of this pixel sample: uniform over the pixel (the box-filtered measuring
// equation) from the sampler's Pixel dimension, or the pixel centre (pixel centres at +0.5).
inline Vec2 pixel_position(int px, int py, PixelSampling mode, Sampler& sampler) {
  if (mode == PixelSampling::Centre) return Vec2(px + 0.5f, py + 0.5f);
  Vec2 u = sampler.get_2d(SampleUse::Pixel);
  return Vec2(px + u.x, py + u.y);
}

// The camera ray through continuous film position film_pos of a width x height image, as POV-Ray
// builds it (docs/povray-semantics.md § 5; common/camera/camera.hpp): the film point is
//     F = (u/W - 1/2) R + (1/2 - v/H) U      (u right, v down, row 0 at the top)
// A pinhole ray leaves `location` in direction D + F; an orthographic ray leaves location + F in
// direction D. The direction is returned normalised, so hit.t is the distance along the ray.
//
// The exercise camera_ray is this ray, in common/camera/camera_ray.cpp because every chapter's
// camera builds its rays with it: part 1, film_offset, computes F; part 2, camera_ray, the ray of
// the camera's projection through it (unit direction, time 0). RayCaster below calls it.

// The eye light: a light at the eye, so every visible point is lit head-on from the viewer's
// direction wo = -d. A Lambertian surface of reflectance rho then shows L = rho |cos theta| with
// theta between the shading normal and wo (|.|: surfaces are two-sided), calibrated so that a white
// surface facing the camera shows 1. Mirrors and glass have no diffuse albedo; they show their
// reflectance (mirror + transmission + phong_ks, per channel at most 1) the same way, so that every
// object is visible. Emitters add their radiance Le where they emit (one-sided ones on the front).
inline Rgb eye_light(const SurfaceHit& h, const Vec3& dir) {
  const Material& m = *h.material;
  const Rgb rho = glm::min(m.albedo + m.mirror + m.transmission + Rgb(m.phong_ks), Rgb(1.0f));
  const float cos_theta = std::abs(glm::dot(h.ns, glm::normalize(dir)));
  return rho * cos_theta + emitted_radiance(h);
}

// What the closest hit shows for one AOV.
inline Rgb shade(const SurfaceHit& h, const Ray& ray, Aov aov) {
  switch (aov) {
    case Aov::Normal:
      return 0.5f * (h.ns + Vec3(1.0f));
    case Aov::Albedo:
      return h.material->albedo;
    case Aov::Depth:
      return Rgb(h.hit.t * glm::length(ray.dir));
    case Aov::Shaded:
      break;
  }
  return eye_light(h, ray.dir);
}

// One pixel sample: the camera ray, its closest hit, the AOV (the render loop of
// common/run/render.hpp calls it for every pixel sample; the film averages the samples: the box
// filter).
struct RayCaster {
  const World& world;
  CameraRays camera;  // a pinhole at time 0: camera_rays(scene, w, h, CameraEffects::of_chapter(1))
  Aov aov = Aov::Shaded;
  PixelSampling pixel = PixelSampling::Area;

  Rgb operator()(int px, int py, ThreadContext& ctx) const {
    const Vec2 film_pos = pixel_position(px, py, pixel, ctx.sampler);
    const Ray ray = camera_ray(camera.camera, camera.width, camera.height, film_pos);
    ++ctx.rays;
    SurfaceHit hit;
    if (!world.intersect(ray, &hit)) return Rgb(0.0f);  // POV-Ray's default background: black
    return shade(hit, ray, aov);
  }
};

}  // namespace ris::ch01
