// roulette: when does a random walk stop, and how is the estimate kept unbiased? Chapter 11's
// subject (its path tracer: chapters/11_russian_roulette/path_rr.hpp); the subpaths of
// bidirectional path tracing (ch13) end by it too. A walk reaches a decision point after every
// scattering vertex: the BSDF direction is drawn and the throughput beta updated, and the question
// is whether to trace the ray and go on. The lecture's roulette slide (slide 13,
// docs/lecture-map.md) lists the answers:
//   none        stop at a fixed maximum depth K: biased, by exactly the truncated tail of the
//               Neumann series (the furnace gives Le (1 + r + ... + r^K) instead of Le / (1 - r));
//   constant    go on with probability q = 1 - p (p = --rr-p, the kill probability);
//   albedo      q = the surface's average reflectivity (the channel mean of Bsdf::albedo_hint);
//   albedo-max  q = its largest channel (at most 1), SmallVCM's BSDF::ContinuationProb, chosen
//               there so that a survivor's throughput does not rise (on a Lambertian surface
//               every channel of beta albedo / q is at most beta's);
//   throughput  q = min(1, beta / threshold), the slides' "p = throughput / 0.01": survivors carry
//               the weight beta / q = threshold, so no survivor is ever heavier than the threshold;
//   efficiency  q = min(1, beta / delta) with delta chosen per 8x8-pixel block from a pilot pass so
//               that the efficiency 1 / (variance x cost) is maximal
//               (chapters/11_russian_roulette/efficiency_roulette.hpp).
// Every mode but `none` is unbiased (Veach 1997, 2.7.2; pbrt-v3 13.7): a survivor's throughput is
// divided by q, so the expected continuation is q * (beta / q) * R = beta * R, whatever q is, as
// long as q > 0 wherever the continuation can contribute. This is why every q here is floored at
// kMinSurvival (a zero q would silently drop light) and why q may depend on anything that is known
// before the decision (the path so far, a pilot pass with other random numbers) but never on the
// random number that makes the decision.
//
// Whether q enters MIS (survival_in_mis, SmallVCM's pathtracer.hxx): with roulette the BSDF
// strategy continues a path in direction wi with density q p_bsdf(wi), not p_bsdf(wi). Weighting
// light sampling against q p_bsdf (the light sample and the emission a BSDF ray finds alike) is
// the balance of the two strategies as they are really drawn; weighting against p_bsdf, the
// default, is another partition of unity. Both are unbiased (w_light + w_bsdf = 1 either way), the
// variance differs a little. It needs a q known before the BSDF sample (constant, albedo,
// albedo-max): throughput and efficiency roulette take q from the sampled direction's throughput.
//
// The price is variance: in the furnace with albedo rho and a constant q, a survivor's weight grows
// as (rho / q)^depth and the variance is finite only when q > rho^2 (docs/analytic-oracles.md
// § A.6); tests/test_ch11.cpp measures it. A cap at --max-depth still applies in every mode (a
// safety net against endless mirror chains; its bias is below the throughput left after that many
// bounces).
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <string_view>

#include "common/math.hpp"
#include "common/roulette/roulette_decision.hpp"  // play_roulette: the decision with q

namespace ris {

enum class RouletteMode { None, Constant, Albedo, AlbedoMax, Throughput, Efficiency };

inline std::optional<RouletteMode> parse_roulette_mode(std::string_view name) {
  if (name == "none") return RouletteMode::None;
  if (name == "constant") return RouletteMode::Constant;
  if (name == "albedo") return RouletteMode::Albedo;
  if (name == "albedo-max") return RouletteMode::AlbedoMax;
  if (name == "throughput") return RouletteMode::Throughput;
  if (name == "efficiency") return RouletteMode::Efficiency;
  return std::nullopt;
}

inline const char* roulette_mode_name(RouletteMode m) {
  switch (m) {
    case RouletteMode::None:
      return "none";
    case RouletteMode::Constant:
      return "constant";
    case RouletteMode::Albedo:
      return "albedo";
    case RouletteMode::AlbedoMax:
      return "albedo-max";
    case RouletteMode::Throughput:
      return "throughput";
    case RouletteMode::Efficiency:
      return "efficiency";
  }
  return "?";
}

// No survival probability is smaller: a survivor weighs at most 1 / kMinSurvival times its
// throughput, and no continuation that can contribute is ever dropped for certain. It is a bound,
// not a tuned value: it binds only where a block's pilot saw no continuation contribute (efficiency
// mode, delta = infinity) or where one bounce drops beta below 1/64 of the threshold. Measured on
// ize_corner and cornell_box (64x48, 64 spp, seeds 1-4, throughput and efficiency modes): floors
// of 1/64, 1/256 and 1/4096 give the same noise and ray counts to every printed digit, and 1/16
// moves the efficiency mode's 1 / (noise_mse x rays) by less than its spread (ize_corner 28.4 +-
// 0.7 against 28.3 +- 0.7, x 1e-6).
inline constexpr float kMinSurvival = 1.0f / 64.0f;

struct RouletteParams {
  RouletteMode mode = RouletteMode::Throughput;
  float kill_p = 0.3f;      // constant: the kill probability p (q = 1 - p)
  float threshold = 0.01f;  // throughput: q = min(1, beta / threshold)
  int start_vertex = 1;     // roulette is played at vertices >= this (1 = the camera ray's hit)
  bool survival_in_mis = false;  // the BSDF strategy's MIS pdf is q p_bsdf (see above)
};

// Is q known before the BSDF sample at a vertex (it depends on the vertex and the surface only)?
// Only then can it enter the MIS weight of the light sample taken there.
inline bool survival_known_before_sampling(RouletteMode m) {
  return m == RouletteMode::None || m == RouletteMode::Constant || m == RouletteMode::Albedo ||
         m == RouletteMode::AlbedoMax;
}

// The albedo a decision point carries in the albedo modes, from Bsdf::albedo_hint's channels.
inline float roulette_albedo(RouletteMode m, const Rgb& a) {
  return m == RouletteMode::AlbedoMax ? max_component(a) : (a.r + a.g + a.b) / 3.0f;
}

// What is known at a decision point: the vertex index (1 = first hit), the throughput after the
// BSDF sample (max channel), the surface's reflectivity (roulette_albedo), and the efficiency
// mode's delta of this pixel's block.
struct DecisionPoint {
  int vertex = 1;
  float beta = 1.0f;
  float albedo = 1.0f;
  float delta = 0.0f;
};

// The survival probability q in [kMinSurvival, 1] of the continuation at d (1 = no roulette).
inline float survival_probability(const RouletteParams& rp, const DecisionPoint& d) {
  if (rp.mode == RouletteMode::None || d.vertex < rp.start_vertex) return 1.0f;
  float q = 1.0f;
  switch (rp.mode) {
    case RouletteMode::None:
      break;
    case RouletteMode::Constant:
      q = 1.0f - rp.kill_p;
      break;
    case RouletteMode::Albedo:
    case RouletteMode::AlbedoMax:
      q = d.albedo;
      break;
    case RouletteMode::Throughput:
      q = d.beta / rp.threshold;
      break;
    // delta = 0: the pilot saw no variance to lose, so nothing is killed (q = 1).
    case RouletteMode::Efficiency:
      q = d.delta > 0.0f ? d.beta / d.delta : 1.0f;
      break;
  }
  // A NaN throughput: keep the path, so that the NaN reaches the estimate and is counted there.
  if (std::isnan(q)) return 1.0f;
  return std::clamp(q, kMinSurvival, 1.0f);
}

}  // namespace ris
