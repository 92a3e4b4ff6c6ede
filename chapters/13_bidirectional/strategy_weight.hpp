// strategy_weight: the multiple importance sampling weight of one connection strategy (Veach 1997,
// ch. 10; Veach and Guibas 1995; pbrt-v4 BDPTIntegrator's MISWeight for the ratio form).
//
// A path x_0 x_1 ... x_{n-1} (x_0 on a light, x_{n-1} the camera) of n vertices can be made by n
// strategies: strategy i takes x_0 .. x_{i-1} from a light subpath and x_i .. x_{n-1} from a
// camera subpath and joins x_{i-1} to x_i (i = 0: the camera subpath found the light by itself;
// i = n - 1: the light subpath's last vertex was joined to the camera, t = 1; i = n, t = 0, would
// need a light path to hit the lens, which never happens). Its density is, per unit area at every
// vertex,
//     p_i = p_L(x_0) ... p_L(x_{i-1})  p_E(x_i) ... p_E(x_{n-1}),
// with p_L(x_j) the density of x_j when the light walk makes it (from x_{j-1}, x_{j-2}) and
// p_E(x_j) the density when the camera walk makes it (from x_{j+1}, x_{j+2}); p_E(x_{n-1}) = 1 (the
// lens point is the same factor in every strategy). The weight of strategy s is a heuristic of all
// n_i p_i with n_i = 1 (one sample of every strategy per pixel sample: the t = 1 strategy's light
// paths, W H per pass, cover the film as the camera paths do):
//     w_s = h(p_s; p_0, ..., p_{n-1})      (common/mis/mis.hpp: balance, power, cutoff, maximum).
// h depends only on the ratios p_i / p_s, and those follow from the path one vertex at a time,
// without ever forming a product (which over- or underflows for long paths):
//     p_{i+1} / p_i = p_L(x_i) / p_E(x_i)                              (Veach 1997, ch. 10)
// (strategy i + 1 takes x_i from the light walk instead of the camera walk).
//
// Exceptions, where a strategy cannot make the path (p_i = 0; Veach 1997, ch. 10, on specular
// vertices and short subpaths; pbrt-v4 does the same):
//   - a delta vertex (left through a mirror or glass lobe, or an orthographic camera) cannot be
//     an end of a connection: strategies i with x_{i-1} or x_i delta are impossible. Its own
//     densities are Dirac factors shared by every strategy that remains; they are stored as 0 and
//     read as 1 (pbrt-v4's remap0), so they cancel in the ratios;
//   - strategy 0 needs x_0 on a surface (a point light is never hit);
//   - strategies that start a light walk at x_0 need a light that emits rays (not POV-Ray's
//     light_source: Lights::sample_emission has none; not an infinite emissive plane, which is
//     no light at all: only strategy 0 sees it);
//   - strategy 1 on paths of n >= 3 vertices is next-event estimation (the camera subpath's vertex
//     x_1 samples a point of a light, as ch10 does), not a light walk of one vertex: its x_0 has
//     the density p_nee(x_0 | x_1) instead of p_L(x_0), so its p_1 is scaled by
//     nee_over_emission = p_nee / p_L. (pbrt-v4 keeps p_L there for all strategies; with the true
//     density strategies 0 and 1 weigh each other exactly as ch10's BSDF hit and light sample do.)
// Any weights that sum to 1 over the strategies that can make a path keep the estimate unbiased
// (Veach 1997, 9.2.1): every strategy evaluates the SAME densities of the same path (its own walk's
// stored ones, and the other walk's recomputed at its connection), so they do, up to rounding.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>  // the exercise stub throws std::logic_error

#include "common/mis/mis.hpp"

namespace ris::ch13 {

// The densities of one complete path x_0 .. x_{n-1} under both walks, as the connection of the
// strategy being weighted sees them.
struct PathDensities {
  int n = 0;                          // vertices
  const float* pdf_light = nullptr;   // [n] p_L(x_j), per unit area (0: a delta, read as 1)
  const float* pdf_camera = nullptr;  // [n] p_E(x_j), per unit area (x_{n-1}: 1)
  const uint8_t* delta = nullptr;     // [n] x_j cannot be an end of a connection (1)
  bool light_hittable = false;        // strategy 0 can find x_0 (x_0 is a surface)
  bool light_emits = false;           // strategies that start a light walk at x_0 exist
  bool light_samplable = false;       // next-event estimation can pick x_0 (strategy 1, n >= 3)
  float nee_over_emission = 1.0f;     // p_nee(x_0 | x_1) / p_L(x_0)
};

// Can strategy i (0 <= i < n) make the path at all?
inline bool strategy_possible(const PathDensities& path, int i) {
  if (i == 0) return path.light_hittable;
  if (path.delta[i - 1] || path.delta[i]) return false;
  if (i == 1 && path.n >= 3) return path.light_samplable;
  return path.light_emits;
}

// The MIS weight of strategy s (0 <= s < path.n) with the heuristic `mis`. ratio (double) and
// q (float) are scratch arrays of at least path.n entries.
inline float strategy_weight(const MisParams& mis, const PathDensities& path, int s, double* ratio,
                             float* q) {
  const int n = path.n;
  // BEGIN EXERCISE mis_weight
  // Task: fill ratio[i] = p_i / p_s for every strategy i < n, one vertex at a time from ratio[s] =
  // 1 (p_{i+1} / p_i = p_L(x_i) / p_E(x_i), a density of 0 read as 1), scale ratio[1] by
  // nee_over_emission when n >= 3, put q[i] = ratio[i] where strategy_possible and 0 elsewhere,
  // and return the heuristic's weight of s over the n values.
  auto density = [](float pdf) { return pdf > 0.0f ? static_cast<double>(pdf) : 1.0; };
  ratio[s] = 1.0;
  for (int i = s + 1; i < n; ++i)
    ratio[i] = ratio[i - 1] * density(path.pdf_light[i - 1]) / density(path.pdf_camera[i - 1]);
  for (int i = s - 1; i >= 0; --i)
    ratio[i] = ratio[i + 1] * density(path.pdf_camera[i]) / density(path.pdf_light[i]);
  if (n >= 3) ratio[1] *= path.nee_over_emission;
  for (int i = 0; i < n; ++i)
    q[i] = strategy_possible(path, i) ? static_cast<float>(ratio[i]) : 0.0f;
  return mis_weight(mis, s, std::span<const float>(q, static_cast<size_t>(n)));
  // END EXERCISE
}

}  // namespace ris::ch13
