// mis: multiple importance sampling weights (Veach 1997, ch. 9; Veach and Guibas 1995).
//
// Every function takes the n_k * p_k of the strategies at one sample x, all in the SAME measure
// (solid angle, or area: convert with area_to_solid_angle first), and returns the weight of the
// strategy that produced x. The weights of all strategies that can produce x sum to 1
// (Veach 1997, 9.2.1: the multi-sample estimator is unbiased iff sum_i w_i(x) = 1 where f != 0 and
// w_i(x) = 0 where p_i(x) = 0).
//
// Edge cases (docs/analytic-oracles.md § D.5), for every heuristic:
//   n_pdf_this == 0                  -> 0   (this strategy cannot produce x; also for (0, 0))
//   n_pdf_this == inf (a delta)      -> 1 / (number of infinite entries)
//   another entry inf, this finite   -> 0
//   huge or tiny but equal pdfs      -> computed on ratios to the largest entry, so squaring
//                                       never overflows or underflows: (1e20, 1e20) -> 0.5,
//                                       (1e-30, 1e-30) -> 0.5, (1e30, 1) -> 1.
//   a NaN or negative entry, i out of range, invalid MisParams
//                                    -> NaN: a caller bug that the renderer must count, not hide.
// Never put a Dirac "pdf" in by hand: mark delta samples and give them weight 1 (pbrt
// IsDeltaLight).
//
// Ties (the maximum and cutoff heuristics). Their weights jump where one q_k overtakes another,
// and each strategy evaluates the SAME pdfs of the same x along its own code path: the light
// sample's pdf from the sampled point, the BSDF hit's from the point the ray found (and the
// receiver moved off its surface). The two evaluations differ by rounding and by that offset, so
// "q_i == q_max" can come out true for both strategies or for neither, and sum_i w_i(x) = 1 fails.
// Generic scenes meet such a jump on a set of measure zero; the furnace (scenes/furnace.pov: inside
// a sphere, area sampling's pdf_sa is exactly cos/pi) meets it at EVERY sample: measured there,
// |p_light / p_bsdf - 1| is 4.3e-7 at the median, 7.6e-7 at the 99th and 8.4e-6 at the 99.99th
// percentile (5e-3 at grazing chords), with the two strategies ranking the pdfs differently for
// 0.5 % of the samples. So the jump is moved away from the tie: with ratios r_k = q_k / q_max,
//     q_k ties with q_max   iff   r_k >= 1 - tie            (tie = kMisTieTolerance, relative),
// and the tied strategies share the weight equally. Both evaluations then agree whenever they
// differ by less than the distance of r to 1 - tie: always at exact ties (r = 1) and near-ties
// (r within tie/2 of 1, with errors below tie/2), and away from the band edge as before. What is
// left is the set where the true r lies within the evaluation error of 1 - tie (measure of the
// order of that error, as at cutoff's alpha) and pdfs that differ by more than `tie` for the same
// x (in the furnace: chords with cos < ~5e-4, a cosine-weighted fraction ~1e-7). Any split of a
// tie keeps the estimator unbiased; pdfs within 0.1 % of each other are equally good choices.
// tie = 0 is the textbook rule (exact equality), kept for tests that show its bias.
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace ris {

enum class Heuristic {
  Balance,  // w_i = q_i / sum_k q_k                                   (Veach 1997, eq. 9.4)
  Power,    // w_i = q_i^beta / sum_k q_k^beta                          (Veach 1997, 9.2.4)
  Cutoff,   // w_i = 0 if q_i < alpha q_max, else q_i / sum_{q_k >= alpha q_max} q_k (threshold
            // alpha (1 - tie) q_max, so that alpha = 1 is the maximum heuristic's tie rule)
  Maximum,  // w_i = 1 if q_i = q_max else 0 (ties, r_i >= 1 - tie, share the weight equally)
};

// The relative tolerance of a tie (see above): about 8000 float ulps (2^-23 each), over 100x the
// 99.99th percentile of the evaluation differences measured in the furnace.
inline constexpr float kMisTieTolerance = 1e-3f;

struct MisParams {
  Heuristic heuristic = Heuristic::Power;
  float beta = 2.0f;   // power heuristic exponent, > 0 (beta = 1 is the balance heuristic)
  float alpha = 0.1f;  // cutoff threshold in [0, 1] (alpha = 0: balance, alpha = 1: maximum)
  float tie = kMisTieTolerance;  // maximum: q_k ties with q_max iff q_k >= (1 - tie) q_max;
                                 // cutoff keeps q_k >= alpha (1 - tie) q_max. In [0, 0.5].
};

// beta > 0 and finite, alpha in [0, 1], tie in [0, 0.5]: check command-line values with this and
// report an error; mis_weight returns NaN for invalid parameters.
bool mis_params_valid(const MisParams& p);

// Weight of strategy i; n_pdf[k] = n_k * pdf_k(x) for every strategy k (including i).
float mis_weight(const MisParams& p, int i, std::span<const float> n_pdf);
// Two strategies: the weight of the one with n_pdf_this, the other has n_pdf_other.
float mis_weight_2(const MisParams& p, float n_pdf_this, float n_pdf_other);

// The classic two-strategy forms (f = n_f p_f of the sampling strategy, g = n_g p_g of the other).
float balance_heuristic(float f, float g);
float power_heuristic(float f, float g, float beta);
float cutoff_heuristic(float f, float g, float alpha);
float maximum_heuristic(float f, float g);

// "balance" | "power" | "cutoff" | "maximum" (the ch07 --heuristic names); nullopt otherwise.
std::optional<Heuristic> parse_heuristic(std::string_view name);
const char* heuristic_name(Heuristic h);

}  // namespace ris
