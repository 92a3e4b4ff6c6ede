// rng: the PCG32 generator and the hashes that give every (pixel, sample, seed) its own stream.
// Because a sample's random numbers depend only on where it is and which it is, an image does not
// depend on the thread count or on the order in which tiles finish.
#pragma once

#include <cstdint>

namespace ris {

// A 64-bit finaliser with good avalanche (Stafford's mix13, as in splitmix64).
inline uint64_t mix_bits(uint64_t v) {
  v ^= v >> 31;
  v *= 0x7fb5d329728ea185ull;
  v ^= v >> 27;
  v *= 0x81dadef4bc2dd44dull;
  v ^= v >> 33;
  return v;
}

// Hash any number of integers into 64 bits.
inline uint64_t hash_u64(uint64_t a) { return mix_bits(a + 0x9e3779b97f4a7c15ull); }
template <typename... Rest>
inline uint64_t hash_u64(uint64_t a, Rest... rest) {
  return mix_bits(hash_u64(a) ^ (hash_u64(static_cast<uint64_t>(rest)...) * 0xbf58476d1ce4e5b9ull));
}

// PCG32 (O'Neill 2014, pcg-random.org): 64-bit state, 32-bit output (XSH RR), selectable stream.
class Pcg32 {
 public:
  Pcg32() { seed(0x853c49e6748fea9bull, 0xda3e39cb94b95bdbull); }
  Pcg32(uint64_t seq_index, uint64_t offset) { seed(seq_index, offset); }

  void seed(uint64_t seq_index, uint64_t offset) {
    state_ = 0u;
    inc_ = (seq_index << 1u) | 1u;
    next_u32();
    state_ += offset;
    next_u32();
  }

  uint32_t next_u32() {
    uint64_t old = state_;
    state_ = old * 0x5851f42d4c957f2dull + inc_;
    uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
  }

  // Uniform in [0, 1): 24 random mantissa bits, so the result is never 1.
  float next_float() { return static_cast<float>(next_u32() >> 8) * 0x1p-24f; }
  // Uniform in [0, 1) with 53 random bits.
  double next_double() {
    uint64_t hi = next_u32(), lo = next_u32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1p-53;
  }
  // Uniform integer in [0, bound), unbiased (Lemire's method with rejection).
  uint32_t next_bounded(uint32_t bound) {
    uint64_t m = static_cast<uint64_t>(next_u32()) * bound;
    uint32_t low = static_cast<uint32_t>(m);
    if (low < bound) {
      uint32_t threshold = (~bound + 1u) % bound;
      while (low < threshold) {
        m = static_cast<uint64_t>(next_u32()) * bound;
        low = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }

 private:
  uint64_t state_ = 0, inc_ = 1;
};

// The stream of one pixel sample: a pure function of (pixel, sample index, seed).
inline Pcg32 pixel_sample_rng(uint32_t px, uint32_t py, uint64_t sample_index, uint64_t seed) {
  return Pcg32(hash_u64(px, py, seed), hash_u64(sample_index, seed, 0x5a17ull));
}

}  // namespace ris
