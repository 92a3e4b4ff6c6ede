// roulette_decision: the Russian roulette decision (Arvo and Kirk 1990; Veach 1997, 2.7.2; the
// lecture's slide 13, Russian roulette), chapter 11's exercise. Chapter 11's path tracer,
// chapter 12's light tracer and chapter 13's subpaths end with it; how q is chosen:
// common/roulette/roulette.hpp (constant, albedo, throughput, efficiency-optimised; chapter 12 keeps its own
// throughput rule).
#pragma once

#include "common/math.hpp"

namespace ris {

// The roulette decision with survival probability q (0 < q <= 1) and a uniform u in [0, 1):
// false when the path is killed; a survivor's throughput is divided by q, which keeps the
// expected continuation, q * (beta / q) = beta, unchanged (unbiased).
inline bool play_roulette(float q, float u, Rgb* beta) {
  // BEGIN EXERCISE ch11/roulette_decision
  // Task: kill the path with probability 1 - q (return false); otherwise reweight the survivor's
  // throughput so that the estimate stays unbiased and return true.
  if (q >= 1.0f) return true;
  if (u >= q) return false;
  *beta /= q;
  return true;
  // END EXERCISE
}

}  // namespace ris
