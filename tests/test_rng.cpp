// Tests of common/rng.hpp: PCG32 against its reference output, uniformity, and stream independence.
#include <catch2/catch.hpp>

#include "common/rng.hpp"

#include <cmath>
#include <set>
#include <vector>

using namespace ris;

TEST_CASE("pcg32 matches the reference implementation", "[unit]") {
  // pcg32-demo (pcg-c-basic) seeded with initstate 42, initseq 54 prints these first six outputs.
  Pcg32 rng(54u, 42u);
  const uint32_t expected[6] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (uint32_t e : expected) CHECK(rng.next_u32() == e);
}

TEST_CASE("pcg32 floats are uniform in 0 to 1", "[unit]") {
  // Chi-square over 64 equal bins: with 64 bins the 0.999 quantile of chi2(63) is about 103.4.
  Pcg32 rng(1, 2);
  const int kBins = 64, kN = 640000;
  std::vector<int> count(kBins, 0);
  for (int i = 0; i < kN; ++i) {
    float u = rng.next_float();
    REQUIRE(u >= 0.0f);
    REQUIRE(u < 1.0f);
    ++count[static_cast<int>(u * kBins)];
  }
  double chi2 = 0, expected = double(kN) / kBins;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  CHECK(chi2 < 103.4);
}

TEST_CASE("bounded integers are unbiased", "[unit]") {
  Pcg32 rng(9, 9);
  const uint32_t kBound = 7;
  const int kN = 700000;
  std::vector<int> count(kBound, 0);
  for (int i = 0; i < kN; ++i) ++count[rng.next_bounded(kBound)];
  double chi2 = 0, expected = double(kN) / kBound;
  for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
  CHECK(chi2 < 22.46);  // chi2(6) at 0.999
}

TEST_CASE("pixel sample streams differ and repeat", "[unit]") {
  std::set<uint32_t> firsts;
  for (uint32_t px = 0; px < 16; ++px)
    for (uint32_t py = 0; py < 16; ++py)
      for (uint64_t s = 0; s < 4; ++s) firsts.insert(pixel_sample_rng(px, py, s, 1).next_u32());
  CHECK(firsts.size() == 16u * 16u * 4u);  // no two of 1024 streams start alike (collision odds ~1e-4)
  CHECK(pixel_sample_rng(3, 4, 5, 6).next_u32() == pixel_sample_rng(3, 4, 5, 6).next_u32());
  CHECK(pixel_sample_rng(3, 4, 5, 6).next_u32() != pixel_sample_rng(3, 4, 5, 7).next_u32());
}
