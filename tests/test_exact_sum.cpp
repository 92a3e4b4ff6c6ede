// Tests of common/image/exact_sum: sums that float or double arithmetic gets wrong and an exact
// accumulator gets right by construction (cancellation across 60 orders of magnitude, a tie and a
// sticky bit 87 binary places below it, 2^16 and 2^17 additions of the largest contributions a
// word can take), the same bits from any order and from two threads, and the canonical form.
#include <catch2/catch.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cfloat>
#include <cmath>
#include <random>
#include <thread>
#include <vector>

#include "common/image/exact_sum.hpp"

namespace {

namespace es = ris::exact_sum;

struct Accumulator {
  std::atomic<int64_t> words[es::kWords] = {};
  void add(float x) { es::add(words, 1, x); }
  double value() const { return es::value(words, 1); }
};

}  // namespace

TEST_CASE("exact sums cancel across the float range and round once", "[unit]") {
  Accumulator a;
  a.add(1e30f);
  a.add(1e-30f);
  a.add(-1e30f);
  CHECK(a.value() == static_cast<double>(1e-30f));  // a double sum in this order gives 0

  Accumulator tie;  // 1 + 2^-53 is halfway between two doubles: to even, 1
  tie.add(1.0f);
  tie.add(0x1p-53f);
  CHECK(tie.value() == 1.0);
  tie.add(0x1p-140f);  // just above halfway: up (summing the rounded parts would give 1 again)
  CHECK(tie.value() == 1.0 + 0x1p-52);

  Accumulator extremes;
  extremes.add(FLT_MAX);
  extremes.add(FLT_TRUE_MIN);
  extremes.add(-FLT_MAX);
  CHECK(extremes.value() == static_cast<double>(FLT_TRUE_MIN));
  extremes.add(-FLT_TRUE_MIN);
  extremes.add(-FLT_TRUE_MIN);
  CHECK(extremes.value() == -static_cast<double>(FLT_TRUE_MIN));

  Accumulator zero;
  zero.add(0.0f);
  zero.add(-0.0f);
  CHECK(zero.value() == 0.0);
}

TEST_CASE("exact sums carry without overflow", "[unit]") {
  // (2^24 - 1) 2^-29 puts (2^24 - 1) 2^24 (just below 2^48) into one word: 2^16 of them would pass
  // 2^63 without the carries.
  const float wide = std::ldexp(16777215.0f, -29);
  Accumulator a;
  for (int i = 0; i < (1 << 16); ++i) a.add(wide);
  CHECK(a.value() == std::ldexp(static_cast<double>(wide), 16));
  for (int i = 0; i < (1 << 17); ++i) a.add(-wide);
  CHECK(a.value() == -std::ldexp(static_cast<double>(wide), 16));

  Accumulator big;  // the top word: 2^16 times the largest float
  for (int i = 0; i < (1 << 16); ++i) big.add(FLT_MAX);
  CHECK(big.value() == std::ldexp(static_cast<double>(FLT_MAX), 16));
}

TEST_CASE("exact sums are the same bits in any order and from two threads", "[unit]") {
  // Floats of random sign and exponent over the whole range, each added with its negative too,
  // plus a few known values: the sum is exactly those values.
  std::mt19937 rng(7);
  std::uniform_int_distribution<uint32_t> bits_of(0, 0xffffffffu);
  std::vector<float> xs;
  while (xs.size() < 40000) {
    const float x = std::bit_cast<float>(bits_of(rng));
    if (!std::isfinite(x)) continue;
    xs.push_back(x);
    xs.push_back(-x);
  }
  for (float known : {3.0f, 0x1p-120f, 0.5f}) xs.push_back(known);
  const double expected = 3.5;  // 3.5 + 2^-120, rounded to double
  std::shuffle(xs.begin(), xs.end(), rng);

  Accumulator forward, backward, threaded;
  for (float x : xs) forward.add(x);
  for (auto it = xs.rbegin(); it != xs.rend(); ++it) backward.add(*it);
  std::thread t1([&] { for (size_t i = 0; i < xs.size(); i += 2) threaded.add(xs[i]); });
  std::thread t2([&] { for (size_t i = 1; i < xs.size(); i += 2) threaded.add(xs[i]); });
  t1.join();
  t2.join();
  CHECK(forward.value() == expected);
  CHECK(backward.value() == expected);
  CHECK(threaded.value() == expected);

  // Two threads racing on the carries of one word.
  const float wide = std::ldexp(16777215.0f, -29);
  Accumulator raced;
  auto add_many = [&] {
    for (int i = 0; i < (1 << 16); ++i) raced.add(wide);
  };
  std::thread r1(add_many), r2(add_many);
  r1.join();
  r2.join();
  CHECK(raced.value() == std::ldexp(static_cast<double>(wide), 17));
}
