// Tests for common/mis: the heuristics against their definitions (Veach 1997, ch. 9;
// docs/analytic-oracles.md § A.11) and the edge cases of D.5.
#include <bit>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <limits>
#include <vector>

#include "common/mis/mis.hpp"
#include "common/rng.hpp"

using namespace ris;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
const MisParams kAll[] = {{Heuristic::Balance},
                          {Heuristic::Power, 2.0f},
                          {Heuristic::Power, 3.5f},
                          {Heuristic::Cutoff, 2.0f, 0.1f},
                          {Heuristic::Cutoff, 2.0f, 0.7f},
                          {Heuristic::Cutoff, 2.0f, 1.0f},
                          {Heuristic::Maximum}};

// The definitions in double precision, straight from Veach 1997, 9.2 (finite, non-zero q only).
double reference_weight(const MisParams& p, int i, const std::vector<float>& q) {
  double q_max = 0, sum = 0;
  for (float v : q) q_max = std::max(q_max, double(v));
  switch (p.heuristic) {
    case Heuristic::Balance:
      for (float v : q) sum += v;
      return q[i] / sum;
    case Heuristic::Power:
      for (float v : q) sum += std::pow(double(v), double(p.beta));
      return std::pow(double(q[i]), double(p.beta)) / sum;
    case Heuristic::Cutoff: {
      const double threshold = p.alpha * (1.0 - p.tie) * q_max;  // mis.hpp, "Ties"
      if (q[i] < threshold) return 0;
      for (float v : q)
        if (v >= threshold) sum += v;
      return q[i] / sum;
    }
    case Heuristic::Maximum: {
      const double threshold = (1.0 - p.tie) * q_max;
      if (q[i] < threshold) return 0;
      for (float v : q) sum += v >= threshold ? 1 : 0;
      return 1 / sum;
    }
  }
  return -1;
}

}  // namespace

TEST_CASE("mis edge cases of D.5 for every heuristic", "[unit][stability]") {
  struct Case {
    float f, g, w;
  };
  const Case cases[] = {{0, 0, 0},
                        {kInf, 1, 1},
                        {1, kInf, 0},
                        {1e30f, 1, 1},
                        {1, 1e30f, 0},
                        {1e-30f, 1e-30f, 0.5f},
                        {1e20f, 1e20f, 0.5f},
                        {kInf, kInf, 0.5f},
                        {0, 1, 0},
                        {1, 0, 1},
                        {1e-45f, 1e-45f, 0.5f},
                        {3.4e38f, 3.4e38f, 0.5f}};
  for (const MisParams& p : kAll)
    for (const Case& c : cases) {
      const float w = mis_weight_2(p, c.f, c.g);
      INFO("heuristic " << heuristic_name(p.heuristic) << " f " << c.f << " g " << c.g);
      REQUIRE(std::isfinite(w));
      CHECK(w == Approx(c.w).margin(1e-6));
    }
  CHECK(power_heuristic(1e30f, 1, 2) == 1.0f);
  CHECK(power_heuristic(1e20f, 1e20f, 2) == 0.5f);
  CHECK(balance_heuristic(1e-30f, 1e-30f) == 0.5f);
  CHECK(maximum_heuristic(2, 1) == 1.0f);
  CHECK(cutoff_heuristic(1, 20, 0.1f) == 0.0f);
  // A NaN or negative pdf is a caller bug: it must come out as NaN (to be counted), not be hidden.
  CHECK(std::isnan(balance_heuristic(std::nanf(""), 1)));
  CHECK(std::isnan(power_heuristic(1, -1, 2)));
  CHECK(std::isnan(mis_weight_2({}, 1, std::nanf(""))));
}

TEST_CASE("mis weights sum to one over the strategies that can produce the sample", "[unit]") {
  Pcg32 rng(7, 11);
  for (int trial = 0; trial < 20000; ++trial) {
    const int m = 1 + static_cast<int>(rng.next_bounded(5));
    std::vector<float> q(m);
    int producible = 0;
    for (int k = 0; k < m; ++k) {
      float& v = q[k];
      const uint32_t kind = rng.next_bounded(12);
      if (kind == 0)
        v = 0;  // strategy cannot produce the sample
      else if (kind == 1)
        v = kInf;  // a delta strategy
      else if (kind == 2)
        v = std::ldexp(1.0f, static_cast<int>(rng.next_bounded(250)) - 125);  // extreme
      else if (kind == 3 && k > 0)
        v = q[0];  // an exact tie
      else if (kind == 4 && k > 0)
        v = q[0] * (1 - 1e-4f * rng.next_float());  // a near-tie
      else
        v = rng.next_float() * 10;
      producible += v > 0 ? 1 : 0;
    }
    for (const MisParams& p : kAll) {
      double sum = 0;
      for (int i = 0; i < m; ++i) {
        const float w = mis_weight(p, i, q);
        REQUIRE(std::isfinite(w));
        REQUIRE(w >= 0.0f);
        REQUIRE(w <= 1.0f);
        if (q[i] == 0) REQUIRE(w == 0.0f);
        sum += w;
      }
      INFO("heuristic " << heuristic_name(p.heuristic) << " strategies " << m);
      REQUIRE(sum == Approx(producible > 0 ? 1.0 : 0.0).margin(2e-6));
    }
  }
}

// The pdfs of one sample x as strategy `self` evaluates them: every q_k moved by its own relative
// rounding error of at most `err` (mis.hpp, "Ties": each strategy computes the same pdfs along its
// own code path).
std::vector<float> evaluated_by(const std::vector<double>& q, float err, Pcg32& rng) {
  std::vector<float> out(q.size());
  for (size_t k = 0; k < q.size(); ++k)
    out[k] = static_cast<float>(q[k] * (1.0 + err * (2.0 * rng.next_float() - 1.0)));
  return out;
}

// sum_i w_i(x) when strategy i evaluates the pdfs of x itself.
double weight_sum_of_separate_evaluations(const MisParams& p, const std::vector<double>& q,
                                          float err, Pcg32& rng) {
  double sum = 0;
  for (size_t i = 0; i < q.size(); ++i)
    sum += mis_weight(p, static_cast<int>(i), evaluated_by(q, err, rng));
  return sum;
}

TEST_CASE(
    "maximum and cutoff weights sum to one at exact ties and near-ties however the pdfs round",
    "[unit]") {
  // Exact ties share the weight, at every magnitude; so do pdfs one ulp or less than tie/2 apart.
  const float kTie = kMisTieTolerance;
  for (float q : {1e-30f, 1e-3f, 1.0f, 0.31830987f, 1e30f, 3.4e38f}) {
    INFO("q " << q);
    CHECK(maximum_heuristic(q, q) == 0.5f);
    CHECK(maximum_heuristic(q, std::nextafter(q, 0.0f)) == 0.5f);
    CHECK(maximum_heuristic(std::nextafter(q, 0.0f), q) == 0.5f);
    CHECK(maximum_heuristic(q, q * (1 - 0.5f * kTie)) == 0.5f);
    CHECK(maximum_heuristic(q * (1 - 0.5f * kTie), q) == 0.5f);
    CHECK(maximum_heuristic(q, q * (1 - 2 * kTie)) == 1.0f);  // outside the band: no tie
    CHECK(maximum_heuristic(q * (1 - 2 * kTie), q) == 0.0f);
    const float three[] = {q, std::nextafter(q, 0.0f), q * (1 - 0.5f * kTie)};
    for (int i = 0; i < 3; ++i)
      CHECK(mis_weight({Heuristic::Maximum}, i, three) == Approx(1.0 / 3));
    // cutoff at alpha = 1 is the maximum heuristic, ties included
    CHECK(cutoff_heuristic(q, std::nextafter(q, 0.0f), 1.0f) == Approx(0.5).epsilon(1e-6));
  }
  // tie = 0 is the textbook rule: one ulp decides.
  const MisParams exact{Heuristic::Maximum, 2.0f, 0.1f, 0.0f};
  CHECK(mis_weight_2(exact, 1.0f, std::nextafter(1.0f, 0.0f)) == 1.0f);
  CHECK(mis_weight_2(exact, 1.0f, 1.0f) == 0.5f);

  // Every strategy evaluates the pdfs of the same x with its own relative error of up to 1e-5
  // (12x the furnace's 99th percentile, mis.hpp): at exact ties and near-ties (true ratios within
  // tie/2 of the largest) and clearly apart (ratios below 1 - 2 tie), the weights of the separate
  // evaluations sum to 1. With tie = 0 they do not: the test can fail.
  Pcg32 rng(17, 3);
  const float err = 1e-5f;
  int exact_rule_wrong = 0, trials = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int m = 2 + static_cast<int>(rng.next_bounded(3));
    const double q_max =
        std::ldexp(0.5 + rng.next_float(), static_cast<int>(rng.next_bounded(200)) - 100);
    std::vector<double> q(m);
    for (double& v : q) {
      const uint32_t kind = rng.next_bounded(3);
      if (kind == 0)
        v = q_max;  // an exact tie
      else if (kind == 1)
        v = q_max * (1 - 0.5 * kTie * rng.next_float());  // a near-tie
      else
        v = q_max * (1 - 2 * kTie) * rng.next_float();  // clearly below
    }
    q[0] = q_max;
    for (const MisParams& p :
         {MisParams{Heuristic::Maximum}, MisParams{Heuristic::Cutoff, 2.0f, 1.0f}}) {
      INFO("heuristic " << heuristic_name(p.heuristic) << " strategies " << m << " q_max "
                        << q_max);
      REQUIRE(weight_sum_of_separate_evaluations(p, q, err, rng) == Approx(1.0).margin(1e-6));
    }
    ++trials;
    exact_rule_wrong += std::abs(weight_sum_of_separate_evaluations(exact, q, err, rng) - 1) > 0.1;
  }
  INFO("the exact rule's weights missed 1 in " << exact_rule_wrong << " of " << trials
                                               << " trials");
  CHECK(exact_rule_wrong > trials / 10);
}

TEST_CASE("each heuristic matches its definition", "[unit]") {
  Pcg32 rng(3, 5);
  for (int trial = 0; trial < 20000; ++trial) {
    const int m = 1 + static_cast<int>(rng.next_bounded(4));
    std::vector<float> q(m);
    for (float& v : q)
      v = std::ldexp(0.5f + rng.next_float(), static_cast<int>(rng.next_bounded(20)) - 10);
    for (const MisParams& p : kAll)
      for (int i = 0; i < m; ++i) {
        INFO("heuristic " << heuristic_name(p.heuristic) << " i " << i << " of " << m);
        REQUIRE(mis_weight(p, i, q) ==
                Approx(reference_weight(p, i, q)).epsilon(1e-5).margin(1e-7));
      }
  }
  // Power with beta = 1 is the balance heuristic; cutoff with alpha = 0 too; cutoff at alpha = 1
  // is the maximum heuristic (Veach 1997, 9.2.3).
  const std::vector<float> q = {0.3f, 2.0f, 0.9f};
  for (int i = 0; i < 3; ++i) {
    const float balance = mis_weight({Heuristic::Balance}, i, q);
    CHECK(mis_weight({Heuristic::Power, 1.0f}, i, q) == Approx(balance));
    CHECK(mis_weight({Heuristic::Cutoff, 2.0f, 0.0f}, i, q) == Approx(balance));
    CHECK(mis_weight({Heuristic::Cutoff, 2.0f, 1.0f}, i, q) ==
          mis_weight({Heuristic::Maximum}, i, q));
  }
  CHECK(mis_weight_2({Heuristic::Power, 2.0f}, 1.0f, 2.0f) == Approx(0.2f));
  CHECK(mis_weight_2({Heuristic::Balance}, 1.0f, 3.0f) == Approx(0.25f));
  CHECK(std::isnan(mis_weight({}, 3, q)));  // strategy index out of range
}

// mis_weight_2's shortcut for two finite pdfs (the path tracers' case) must be the general
// mis_weight bit for bit: the images do not change when it applies.
TEST_CASE("mis_weight_2 gives mis_weight's bits for two strategies", "[unit]") {
  Pcg32 rng(11, 2);
  int compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const float q[2] = {std::ldexp(0.5f + rng.next_float(), static_cast<int>(rng.next_bounded(80)) - 40),
                        trial % 7 == 0 ? 0.0f
                                       : std::ldexp(0.5f + rng.next_float(),
                                                    static_cast<int>(rng.next_bounded(80)) - 40)};
    for (const MisParams& p : kAll) {
      INFO("heuristic " << heuristic_name(p.heuristic) << " q " << q[0] << " " << q[1]);
      REQUIRE(std::bit_cast<uint32_t>(mis_weight_2(p, q[0], q[1])) ==
              std::bit_cast<uint32_t>(mis_weight(p, 0, q)));
      ++compared;
    }
  }
  CHECK(compared == 20000 * static_cast<int>(std::size(kAll)));
}

TEST_CASE("invalid heuristic parameters are reported", "[unit]") {
  CHECK(mis_params_valid({}));
  CHECK(mis_params_valid({Heuristic::Cutoff, 2.0f, 1.0f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Power, 0.0f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Power, -1.0f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Power, std::nanf("")}));
  CHECK_FALSE(mis_params_valid({Heuristic::Cutoff, 2.0f, 1.5f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Cutoff, 2.0f, -0.1f}));
  CHECK(mis_params_valid({Heuristic::Maximum, 2.0f, 0.1f, 0.0f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Maximum, 2.0f, 0.1f, -1e-3f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Maximum, 2.0f, 0.1f, 0.6f}));
  CHECK_FALSE(mis_params_valid({Heuristic::Maximum, 2.0f, 0.1f, std::nanf("")}));
  CHECK(std::isnan(mis_weight_2({Heuristic::Power, 0.0f}, 1, 2)));
}

TEST_CASE("heuristic names round trip", "[unit]") {
  for (Heuristic h : {Heuristic::Balance, Heuristic::Power, Heuristic::Cutoff, Heuristic::Maximum})
    CHECK(parse_heuristic(heuristic_name(h)) == h);
  CHECK_FALSE(parse_heuristic("Power").has_value());
  CHECK_FALSE(parse_heuristic("").has_value());
}
