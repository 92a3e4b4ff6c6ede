// efficiency_roulette: the survival threshold delta of `--rr efficiency`, chosen from a pilot pass
// so that the render's efficiency 1 / (variance x cost) is as large as the model below allows.
//
// Sources (README.md, "Sources, and what they say"). Veach's thesis (1997), section 10.4.1
// "Efficiency-optimized Russian roulette", plays roulette on the visibility tests of
// bidirectional path tracing with an adaptively chosen threshold (so pbrt-v4's exercises describe
// it; the thesis text was not at hand, and Veach's own rule for the threshold is unread). The
// lecture's slides 13-14 apply the idea to path continuation ("threshold based on avg. variance &
// avg. ray count over neighboring pixels"), as does Ize's homework (docs/analytic-oracles.md
// § C.3), and so does this file. The formula for delta below is our first-order derivation, and it
// is the efficiency-optimal roulette factor of Rath et al. 2022 ("EARS"; checked against the
// authors' implementation, which computes q = sqrt(beta^2 M2 / cost) sqrt(C / V)). EARS pools M2
// and cost per octree cell (and direction bin) of the vertex and V and C over the image; this file
// pools all four per 8x8 pixel block.
//
// The model. A pixel sample is F = A + beta R: A what the path has collected when it reaches a
// decision point with throughput beta (after the BSDF sample), R the continuation per unit
// throughput, with second moment s = E[R^2] and cost c (rays). Playing roulette with survival q
// keeps the mean and adds variance and saves cost:
//     Var(F_q) = Var(F) + beta^2 s (1/q - 1),     Cost(F_q) = Cost(F) - (1 - q) c.
// For the image estimator of per-sample variance V and cost C, one more decision changes the
// product V C by C dVar + V dCost; setting its derivative in q to zero,
//     -C beta^2 s / q^2 + V c = 0   =>   q* = beta sqrt(s C / (c V)) = beta / delta,
//     delta = sqrt( (V / C) (c / s) ),
// clamped to [kMinSurvival, 1] (common/roulette/roulette.hpp). The continuation is worth keeping when its
// second moment per ray (s / c) is large against the pixel's variance per ray (V / C): a noisy
// pixel can afford to kill more, a smooth one cannot.
//
// The pilot pass. Before the image, pilot_spp samples per pixel are taken with throughput roulette
// (threshold 0.01, the slides' rule) and other random numbers (seed hashed), and per 8x8-pixel
// block "of neighbouring pixels" the pilot measures: V as the pooled within-pixel variance of the
// pixel samples (channel mean), C the rays per pixel sample, and at every decision point a survivor
// passed X = (F - A) / beta' (beta' the throughput after the roulette weight, so X is a sample of
// R) and the rays traced after it: s = mean X^2, c = mean rays. Each pixel's sums are written by
// the one thread that renders the pixel during a pass, in sample order, and the blocks are reduced
// in a fixed order afterwards: delta is the same for any thread count, so the image is too. Because
// the pilot's random numbers are independent of the image's, q is fixed before any decision of the
// image is made, and the estimate stays unbiased. Degenerate blocks: s = 0 (no continuation ever
// contributed: kill as far as allowed, q = kMinSurvival), V = 0 (no variance to trade: q = 1).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "common/math.hpp"

namespace ris::ch11 {

// Pixels on a side of a block of neighbours: 8 x 8 pools 256 pilot samples at the default 4 pilot
// spp. Measured, efficiency 1 / (noise_mse x rays, pilot included) relative to 8, on ize_corner /
// cornell_box at 128x96, 32 spp, seeds 1-3: block 2 0.74 (spread +-0.23: noisy deltas) / 1.02,
// block 4 1.03 / 1.03, block 16 0.98 / 0.96. The optimum is flat between 4 and 8.
inline constexpr int kPilotBlock = 8;
// Decision points recorded per pilot path (12 bytes each, on the stack); a longer path's later
// decisions go unrecorded. Measured with the pilot of every scene at 128x96 (49152 pilot paths
// each): none has more than 64 but ize_corner (2 paths) and smallpt (15, 3e-4 of them).
inline constexpr int kMaxPilotDecisions = 64;
inline constexpr float kPilotThreshold = 0.01f;

// The decision points of one pilot path: what had been collected (channel mean of L), the
// throughput after the roulette weight (max channel) and the rays traced so far.
struct PilotPath {
  int n = 0;
  float collected[kMaxPilotDecisions] = {};
  float beta[kMaxPilotDecisions] = {};
  uint32_t rays[kMaxPilotDecisions] = {};
  void record(const Rgb& L, const Rgb& beta_after, uint32_t rays_so_far) {
    if (n >= kMaxPilotDecisions) return;
    collected[n] = (L.r + L.g + L.b) / 3.0f;
    beta[n] = max_component(beta_after);
    rays[n] = rays_so_far;
    ++n;
  }
};

// Per pixel sums of the pilot.
struct PilotPixel {
  uint64_t samples = 0;
  double sum_f = 0, sum_f2 = 0, sum_rays = 0;
  uint64_t decisions = 0;
  double sum_x2 = 0, sum_rest_rays = 0;

  void add(const Rgb& L, uint32_t rays, const PilotPath& path) {
    const double f = (L.r + L.g + L.b) / 3.0;
    if (!std::isfinite(f)) return;  // counted by the pilot film; a nonfinite sample says nothing
    ++samples;
    sum_f += f;
    sum_f2 += f * f;
    sum_rays += rays;
    for (int k = 0; k < path.n; ++k) {
      if (!(path.beta[k] > 0.0f)) continue;
      const double x = (f - path.collected[k]) / path.beta[k];
      ++decisions;
      sum_x2 += x * x;
      sum_rest_rays += rays - path.rays[k];
    }
  }
};

// The pilot's per-pixel sums for a width x height image.
struct PilotStats {
  int width = 0, height = 0;
  std::vector<PilotPixel> pixels;
  PilotStats(int w, int h) : width(w), height(h), pixels(static_cast<size_t>(w) * h) {}
  PilotPixel& at(int px, int py) { return pixels[static_cast<size_t>(py) * width + px]; }
};

// The block sums reduced to delta = sqrt((V / C) (c / s)) (see the header comment).
struct BlockEstimate {
  double variance = 0, rays_per_sample = 0, second_moment_rest = 0, rays_rest = 0;
  float delta = 0;
};

inline BlockEstimate block_estimate(const PilotStats& st, int bx, int by) {
  double ss = 0, dof = 0, n = 0, rays = 0, decisions = 0, x2 = 0, rest_rays = 0;
  for (int py = by * kPilotBlock; py < std::min(st.height, (by + 1) * kPilotBlock); ++py)
    for (int px = bx * kPilotBlock; px < std::min(st.width, (bx + 1) * kPilotBlock); ++px) {
      const PilotPixel& p = st.pixels[static_cast<size_t>(py) * st.width + px];
      if (p.samples > 1) {
        ss += std::max(0.0, p.sum_f2 - p.sum_f * p.sum_f / static_cast<double>(p.samples));
        dof += static_cast<double>(p.samples - 1);
      }
      n += static_cast<double>(p.samples);
      rays += p.sum_rays;
      decisions += static_cast<double>(p.decisions);
      x2 += p.sum_x2;
      rest_rays += p.sum_rest_rays;
    }
  BlockEstimate e;
  e.variance = dof > 0 ? ss / dof : 0.0;
  e.rays_per_sample = n > 0 ? rays / n : 0.0;
  e.second_moment_rest = decisions > 0 ? x2 / decisions : 0.0;
  e.rays_rest = decisions > 0 ? rest_rays / decisions : 0.0;
  // BEGIN EXERCISE efficiency_threshold
  // Task: set e.delta = sqrt((V / C) (c / s)) from the four measured means above; infinity when the
  // continuation never contributed (s = 0), 0 when there is no variance or no cost measured.
  if (!(e.second_moment_rest > 0.0))
    e.delta = std::numeric_limits<float>::infinity();  // nothing to lose: q = kMinSurvival
  else if (!(e.variance > 0.0) || !(e.rays_per_sample > 0.0))
    e.delta = 0.0f;  // nothing to gain: q = 1
  else
    e.delta = static_cast<float>(
        std::sqrt(e.variance / e.rays_per_sample * e.rays_rest / e.second_moment_rest));
  // END EXERCISE
  return e;
}

// delta per block, for the image pass.
class EfficiencyMap {
 public:
  EfficiencyMap() = default;
  explicit EfficiencyMap(const PilotStats& st)
      : blocks_x_((st.width + kPilotBlock - 1) / kPilotBlock),
        blocks_y_((st.height + kPilotBlock - 1) / kPilotBlock) {
    for (int by = 0; by < blocks_y_; ++by)
      for (int bx = 0; bx < blocks_x_; ++bx) blocks_.push_back(block_estimate(st, bx, by));
  }
  // The same delta in every block (tests: roulette that certainly kills, without a pilot).
  static EfficiencyMap uniform(int width, int height, float delta) {
    EfficiencyMap m;
    m.blocks_x_ = (width + kPilotBlock - 1) / kPilotBlock;
    m.blocks_y_ = (height + kPilotBlock - 1) / kPilotBlock;
    BlockEstimate b;
    b.delta = delta;
    m.blocks_.assign(static_cast<size_t>(m.blocks_x_) * m.blocks_y_, b);
    return m;
  }
  float delta(int px, int py) const {
    return blocks_[static_cast<size_t>(py / kPilotBlock) * blocks_x_ + px / kPilotBlock].delta;
  }
  const std::vector<BlockEstimate>& blocks() const { return blocks_; }

 private:
  int blocks_x_ = 0, blocks_y_ = 0;
  std::vector<BlockEstimate> blocks_;
};

}  // namespace ris::ch11
