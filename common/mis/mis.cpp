// mis: the heuristics of Veach 1997, ch. 9, evaluated on ratios q_k / q_max so that they are safe
// for pdfs of any magnitude (docs/analytic-oracles.md § D.5; pbrt-v4 carries ratios for the same
// reason).
#include "common/mis/mis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ris {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// q^beta for a ratio q in [0, 1]: no overflow is possible, underflow to 0 only for negligible
// terms.
float ratio_power(float q, float beta) {
  if (beta == 2.0f) return q * q;
  if (beta == 1.0f) return q;
  return std::pow(q, beta);
}

}  // namespace

bool mis_params_valid(const MisParams& p) {
  return p.beta > 0 && std::isfinite(p.beta) && p.alpha >= 0 && p.alpha <= 1 && p.tie >= 0 &&
         p.tie <= 0.5f;
}

float mis_weight(const MisParams& p, int i, std::span<const float> n_pdf) {
  if (i < 0 || static_cast<size_t>(i) >= n_pdf.size() || !mis_params_valid(p)) return kNaN;
  // Pass 1: validity, the largest entry, and how many strategies are deltas (infinite).
  float q_max = 0.0f;
  int infinite = 0;
  for (float q : n_pdf) {
    if (!(q >= 0.0f)) return kNaN;  // NaN or negative: a caller bug, made visible
    if (std::isinf(q)) ++infinite;
    q_max = std::max(q_max, q);
  }
  const float q_i = n_pdf[i];
  if (q_i == 0.0f) return 0.0f;  // this strategy cannot produce the sample; covers (0, 0)
  if (infinite > 0) return std::isinf(q_i) ? 1.0f / static_cast<float>(infinite) : 0.0f;

  // Pass 2: sum the heuristic's terms on ratios r_k = q_k / q_max in [0, 1]; r_max = 1.
  const float r_i = q_i / q_max;
  switch (p.heuristic) {
    case Heuristic::Balance: {
      float sum = 0.0f;
      for (float q : n_pdf) sum += q / q_max;
      return r_i / sum;
    }
    case Heuristic::Power: {
      float sum = 0.0f;
      for (float q : n_pdf) sum += ratio_power(q / q_max, p.beta);
      return ratio_power(r_i, p.beta) / sum;
    }
    case Heuristic::Cutoff: {
      // The decision is taken on the ratios (r_max = 1 exactly), like the maximum's tie rule.
      const float threshold = p.alpha * (1.0f - p.tie);
      if (r_i < threshold) return 0.0f;
      float sum = 0.0f;
      for (float q : n_pdf)
        if (q / q_max >= threshold) sum += q / q_max;
      return r_i / sum;
    }
    case Heuristic::Maximum: {
      // mis.hpp, "Ties": q_k ties with q_max iff r_k >= 1 - tie; tie = 0 is exact equality.
      const float threshold = 1.0f - p.tie;
      if (r_i < threshold) return 0.0f;
      int ties = 0;
      for (float q : n_pdf) ties += (q / q_max >= threshold) ? 1 : 0;
      return 1.0f / static_cast<float>(ties);
    }
  }
  return kNaN;
}

float mis_weight_2(const MisParams& p, float n_pdf_this, float n_pdf_other) {
  // The path tracers' case at every vertex: the power heuristic of exponent 2, or the balance
  // heuristic, on two finite pdfs, this one positive. The operations of mis_weight above in the
  // same order, without its loops (q_max = max(0, this, other) = max(this, other); sum = 0 +
  // r_this^2 + r_other^2, or 0 + r_this + r_other), so the same bits.
  const bool power_2 = p.heuristic == Heuristic::Power && p.beta == 2.0f;
  if ((power_2 || p.heuristic == Heuristic::Balance) && n_pdf_this > 0.0f && n_pdf_other >= 0.0f &&
      !std::isinf(n_pdf_this) && !std::isinf(n_pdf_other) && mis_params_valid(p)) {
    const float q_max = std::max(n_pdf_this, n_pdf_other);
    const float r_this = n_pdf_this / q_max, r_other = n_pdf_other / q_max;
    if (!power_2) return r_this / (r_this + r_other);
    return r_this * r_this / (r_this * r_this + r_other * r_other);
  }
  const float q[2] = {n_pdf_this, n_pdf_other};
  return mis_weight(p, 0, q);
}

float balance_heuristic(float f, float g) { return mis_weight_2({Heuristic::Balance}, f, g); }
float power_heuristic(float f, float g, float beta) {
  return mis_weight_2({Heuristic::Power, beta}, f, g);
}
float cutoff_heuristic(float f, float g, float alpha) {
  return mis_weight_2({Heuristic::Cutoff, 2.0f, alpha}, f, g);
}
float maximum_heuristic(float f, float g) { return mis_weight_2({Heuristic::Maximum}, f, g); }

std::optional<Heuristic> parse_heuristic(std::string_view name) {
  if (name == "balance") return Heuristic::Balance;
  if (name == "power") return Heuristic::Power;
  if (name == "cutoff") return Heuristic::Cutoff;
  if (name == "maximum") return Heuristic::Maximum;
  return std::nullopt;
}

const char* heuristic_name(Heuristic h) {
  switch (h) {
    case Heuristic::Balance:
      return "balance";
    case Heuristic::Power:
      return "power";
    case Heuristic::Cutoff:
      return "cutoff";
    case Heuristic::Maximum:
      return "maximum";
  }
  return "unknown";
}

}  // namespace ris
