// mis: multiple importance sampling weights (Veach 1997, ch. 9; Veach and Guibas 1995).
//
// Every function takes the n_k * p_k of the strategies at one sample x, all in the SAME measure
// (solid angle, or area: convert with area_to_solid_angle first), and returns the weight of the
// strategy that produced x. The weights of all strategies that can produce x sum to 1
// (Veach 1997, 9.2.1: the multi-sample estimator is unbiased iff sum_i w_i(x) = 1 where f != 0 and
// w_i(x) = 0 where p_i(x) = 0).
//
// Edge cases (references/analytic-oracles.md D.5), for every heuristic:
//   n_pdf_this == 0                  -> 0   (this strategy cannot produce x; also for (0, 0))
//   n_pdf_this == inf (a delta)      -> 1 / (number of infinite entries)
//   another entry inf, this finite   -> 0
//   huge or tiny but equal pdfs      -> computed on ratios to the largest entry, so squaring
//                                       never overflows or underflows: (1e20, 1e20) -> 0.5,
//                                       (1e-30, 1e-30) -> 0.5, (1e30, 1) -> 1.
//   a NaN or negative entry, i out of range, invalid MisParams
//                                    -> NaN: a caller bug that the renderer must count, not hide.
// Never put a Dirac "pdf" in by hand: mark delta samples and give them weight 1 (pbrt IsDeltaLight).
#pragma once

#include <optional>
#include <span>
#include <string_view>

namespace ris {

enum class Heuristic {
  Balance,  // w_i = q_i / sum_k q_k                                   (Veach 1997, eq. 9.4)
  Power,    // w_i = q_i^beta / sum_k q_k^beta                          (Veach 1997, 9.2.4)
  Cutoff,   // w_i = 0 if q_i < alpha q_max, else q_i / sum_{q_k >= alpha q_max} q_k
  Maximum,  // w_i = 1 if q_i = q_max else 0 (ties share the weight equally)
};

struct MisParams {
  Heuristic heuristic = Heuristic::Power;
  float beta = 2.0f;   // power heuristic exponent, > 0 (beta = 1 is the balance heuristic)
  float alpha = 0.1f;  // cutoff threshold in [0, 1] (alpha = 0: balance, alpha = 1: maximum)
};

// beta > 0 and finite, alpha in [0, 1]: check command-line values with this and report an error;
// mis_weight returns NaN for invalid parameters.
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
