// path_throughput: the throughput of a path after one more BSDF sample, chapter 08's exercise
// (Veach 1997, 8.2; the lecture's slides 11-12, the Neumann series walked one bounce at a time).
// Chapters 08-11 and 13's camera subpaths update their throughput with it.
//
// A path x_0 ... x_j carries beta_j = prod_k f(x_k) |cos theta_k| / pdf_sa(x_k); Bsdf::sample's
// weight is the next factor, f |cos| / pdf_sa (or a delta lobe's reflectance over its choice
// probability), so beta_{j+1} = beta_j * weight.
#pragma once

#include "common/bsdf/bsdf.hpp"
#include "common/math.hpp"

namespace ris {

// beta *= the sample's weight; false when the path carries nothing more and its walk ends. A NaN
// weight does not end it: the NaN reaches the film, which counts it.
inline bool update_throughput(const BsdfSample& s, Rgb* beta) {
  // BEGIN EXERCISE ch08/throughput_update
  // Task: multiply the throughput by the sample's weight and return false when it is zero.
  *beta *= s.weight;
  return !(max_component(*beta) <= 0.0f);
  // END EXERCISE
}

}  // namespace ris
