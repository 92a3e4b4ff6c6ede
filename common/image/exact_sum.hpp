// exact_sum: the exact sum of any number of finite floats, added from any thread in any order, with
// the same result bits every time: a fixed-point accumulator wide enough for every float (a "small
// superaccumulator", R. M. Neal, arXiv:1505.05571, 2015; Collange, Defour, Graillat, Iakymchuk,
// "Numerical reproducibility for the parallel reduction on multi- and many-core architectures",
// Parallel Computing 49, 2015).
//
// A float is m 2^(e - 149) with an integer m < 2^24 and e in [0, 253] (e = 0 for subnormals). The
// accumulator is kWords signed 64-bit words; word j counts units of 2^(48 j - 149), so words 0..5
// hold every bit a float can have and word 6 the carries of up to 2^64 additions of the largest
// float. A float adds its m 2^o (o = e mod 48) to word e / 48 and the next word: below 2^48 and
// 2^24, two atomic integer additions, exact and commutative, so the sum never depends on the order.
// A word that reaches 2^61 passes its multiples of 2^48 on to the next word (one compare-exchange;
// the value is unchanged), so no word overflows however many floats are added; 2^61 leaves room
// for 2^14 additions in flight between crossing it and the carry.
//
// The words of one accumulator lie `stride` apart, so that a film can interleave the words of a
// pixel's three channels (the words a splat touches are then neighbours).
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>

namespace ris::exact_sum {

inline constexpr int kWords = 7;
inline constexpr int kDigitBits = 48;
inline constexpr int kLowestExponent = -149;  // word 0's unit: the smallest subnormal float
inline constexpr int64_t kCarryAt = int64_t{1} << 61;

namespace detail {
// Moves word j's multiples of 2^48 into word j + 1 while |word j| >= kCarryAt, upwards.
inline void carry(std::atomic<int64_t>* words, int stride, int j) {
  for (; j + 1 < kWords; ++j) {
    std::atomic<int64_t>& w = words[j * stride];
    int64_t current = w.load(std::memory_order_relaxed), q = 0;
    while (current >= kCarryAt || current <= -kCarryAt) {
      q = current >> kDigitBits;  // floor: the word keeps current - q 2^48 in [0, 2^48)
      if (w.compare_exchange_weak(current, current - q * (int64_t{1} << kDigitBits), std::memory_order_relaxed))
        break;
      q = 0;  // another thread changed the word: look again
    }
    if (q == 0) return;
    const int64_t next = words[(j + 1) * stride].fetch_add(q, std::memory_order_relaxed) + q;
    if (next < kCarryAt && next > -kCarryAt) return;
  }
}

inline void add_to_word(std::atomic<int64_t>* words, int stride, int j, int64_t v) {
  const int64_t now = words[j * stride].fetch_add(v, std::memory_order_relaxed) + v;
  if (now >= kCarryAt || now <= -kCarryAt) carry(words, stride, j);
}
}  // namespace detail

// Adds the finite float x exactly (x must be finite: the caller counts NaN and Inf).
inline void add(std::atomic<int64_t>* words, int stride, float x) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  const uint32_t biased = (bits >> 23) & 0xffu;
  uint64_t m = bits & 0x7fffffu;
  if (biased != 0) m |= 0x800000u;
  if (m == 0) return;  // +0 or -0
  const int e = biased == 0 ? 0 : static_cast<int>(biased) - 1;
  const int j = e / kDigitBits, o = e % kDigitBits;
  int64_t low = static_cast<int64_t>((m << o) & ((uint64_t{1} << kDigitBits) - 1));
  int64_t high = static_cast<int64_t>(m >> (kDigitBits - o));
  if (bits >> 31) low = -low, high = -high;
  if (low != 0) detail::add_to_word(words, stride, j, low);
  if (high != 0) detail::add_to_word(words, stride, j + 1, high);
}

// The sum, correctly rounded to double (so a sum scaled by a power of two rounds to the same
// bits, scaled). The words are first brought to their one canonical form (words 0..5 in
// [0, 2^48), word 6 the signed rest), so equal sums give equal bits whatever the order of the
// additions and carries; a negative sum is canonicalised negated (all its digits then have its
// sign). The leading two or three digits (at least 81 bits) are rounded once, as a 128-bit
// integer whose last bit also says whether any digit below them is non-zero (a sticky bit).
// Read only when no addition is in flight.
inline double value(const std::atomic<int64_t>* words, int stride) {
  auto canonical = [&](int64_t sign, int64_t digits[kWords]) {
    int64_t carry = 0;
    for (int j = 0; j + 1 < kWords; ++j) {
      const int64_t c = sign * words[j * stride].load(std::memory_order_relaxed) + carry;
      digits[j] = c & ((int64_t{1} << kDigitBits) - 1);
      carry = c >> kDigitBits;  // floor (C++20: arithmetic shift)
    }
    digits[kWords - 1] = sign * words[(kWords - 1) * stride].load(std::memory_order_relaxed) + carry;
  };
  int64_t digits[kWords];
  canonical(1, digits);
  const bool negative = digits[kWords - 1] < 0;
  if (negative) canonical(-1, digits);
  int top = kWords - 1;
  while (top > 0 && digits[top] == 0) --top;
  const int lowest = std::max(0, top - (digits[top] < (int64_t{1} << 32) ? 2 : 1));
  __extension__ using Uint128 = unsigned __int128;
  Uint128 n = 0;
  for (int j = top; j >= lowest; --j) n = (n << kDigitBits) | static_cast<Uint128>(digits[j]);
  for (int j = 0; j < lowest; ++j)
    if (digits[j] != 0) n |= 1;
  const double sum = std::ldexp(static_cast<double>(n), kDigitBits * lowest + kLowestExponent);
  return negative ? -sum : sum;
}

}  // namespace ris::exact_sum
