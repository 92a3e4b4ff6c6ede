// sampler: the sample values a chapter's integrator draws for one pixel sample.
//
// A chapter asks for dimensions by what they are for (SampleUse). Each request is identified by
// (use, how many times this pixel sample already drew for that use), never by a global counter, so
// a scene without an effect consumes no dimension for it and changes no other value: a lens sample
// that is not drawn (aperture 0) leaves the pixel, light and BSDF samples bit-identical.
// Every value is a pure function of (kind, spp, seed, pixel, sample index, use, count): the image
// does not depend on the thread count or on the tile order.
//
// Kinds:
//  - Random: a PCG32 stream per (pixel sample, use) (rng.hpp pixel_sample_rng).
//  - Stratified: pbrt-style padded jittered strata. Per dimension, the sample index is permuted by
//    a hash of (pixel, use, count, seed, block); 1D strata are 1/spp wide, 2D strata a x b with
//    a * b = spp as square as possible. sample_index >= spp starts a new block of spp samples
//    with a fresh permutation (progressive rendering).
//  - Sobol: the first two Sobol dimensions form a (0,2)-sequence; Owen-scrambled by hashing
//    (Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4)), padded: each request gets
//    its own scramble seed and an Owen-shuffled sample index per pixel. For spp = 2^k every aligned
//    block of 2^k sample indices is a (0,k,2)-net in every 2D dimension.
// The Sampler allocates nothing; keep one per thread and restart it per pixel sample.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "common/math.hpp"
#include "common/rng.hpp"

namespace ris {

enum class SampleUse : uint8_t { Pixel, Lens, Time, LightSelect, Light, Bsdf, Roulette, Other, kCount };
enum class SamplerKind { Random, Stratified, Sobol };

class Sampler {
 public:
  // spp: the stratification block size (> 0; 0 is treated as 1).
  Sampler(SamplerKind kind, uint32_t spp, uint64_t seed);

  // Starts pixel sample `sample_index` of pixel (px, py) and resets the dimension counters.
  void start_pixel_sample(uint32_t px, uint32_t py, uint32_t sample_index);

  // Values in [0, 1), never 1.
  // The Random kind is inline (it is what the path tracers use, several times per vertex).
  float get_1d(SampleUse use) {
    if (kind_ != SamplerKind::Random) return get_1d_pattern(use);
    ++count_[index(use)];
    return random_stream(use).next_float();
  }
  Vec2 get_2d(SampleUse use) {
    if (kind_ != SamplerKind::Random) return get_2d_pattern(use);
    ++count_[index(use)];
    Pcg32& rng = random_stream(use);
    const float u0 = rng.next_float();
    return Vec2(u0, rng.next_float());
  }

  // How many requests (1D or 2D) this pixel sample made for `use`.
  uint32_t dimensions_used(SampleUse use) const { return count_[index(use)]; }
  // How many requests this pixel sample made in total.
  uint32_t dimensions_used_total() const;

  SamplerKind kind() const { return kind_; }
  uint32_t spp() const { return spp_; }
  uint64_t seed() const { return seed_; }
  // The 2D strata grid of the stratified sampler: strata_x() * strata_y() == spp().
  uint32_t strata_x() const { return strata_x_; }
  uint32_t strata_y() const { return strata_y_; }

 private:
  static constexpr int kUses = static_cast<int>(SampleUse::kCount);
  static int index(SampleUse use) { return static_cast<int>(use); }
  // A 64-bit key of the current request (pixel, use, count, seed); advances the count of `use`.
  uint64_t next_request(SampleUse use);
  // The Random stream of `use`: every use's stream is seeded in start_pixel_sample, all eight at
  // once (24 mix_bits per pixel sample), which costs less than asking on every draw whether this
  // one is seeded yet (5 % of a path tracer's time).
  Pcg32& random_stream(SampleUse use) { return streams_[index(use)]; }
  void seed_stream(SampleUse use);
  float get_1d_pattern(SampleUse use);  // Stratified and Sobol
  Vec2 get_2d_pattern(SampleUse use);

  SamplerKind kind_;
  uint32_t spp_;
  uint64_t seed_;
  uint32_t strata_x_ = 1, strata_y_ = 1;
  uint32_t px_ = 0, py_ = 0, sample_index_ = 0;
  uint64_t pixel_key_ = 0;  // hash of (pixel, seed), the root of every request's key
  bool pixel_key_valid_ = false;  // pixel_key_ and the pixel's hashes belong to (px_, py_)
  uint32_t count_[kUses] = {};
  // The Random streams are pixel_sample_rng(px, py, sample index, use seed), use seed =
  // hash_u64(seed, use). That hash of four integers is a tree of mix_bits (rng.hpp hash_u64); its
  // parts that depend on the use alone, on the pixel alone or on the sample index alone are kept,
  // so a stream costs 3 mix_bits instead of about 10 (the same values: test_sampler checks them).
  uint64_t use_py_salt_[kUses] = {};      // hash_u64(use seed) * K, joined with hash_u64(py)
  uint64_t use_index_salt_[kUses] = {};   // hash_u64(use seed, 0x5a17) * K, with hash_u64(index)
  uint64_t px_hash_ = 0, py_hash_ = 0;    // hash_u64(px), hash_u64(py)
  uint64_t index_hash_ = 0;               // hash_u64(sample index)
  Pcg32 streams_[kUses];
};

// "random" | "stratified" | "sobol" (the ch02 --sampler names); nullopt otherwise.
std::optional<SamplerKind> parse_sampler_kind(std::string_view name);
const char* sampler_kind_name(SamplerKind kind);

// Building blocks, exposed for tests and for chapter 00's experiments.
// A pseudo-random permutation of [0, n) selected by `seed`: returns the image of i (i < n).
uint32_t permutation_element(uint32_t i, uint32_t n, uint64_t seed);
// Sobol dimensions 0 (van der Corput, bit reversal) and 1, as 32-bit fixed-point fractions.
uint32_t sobol_dim0(uint32_t index);
uint32_t sobol_dim1(uint32_t index);
// Nested uniform (Owen) scrambling of a 32-bit fraction by hashing (Burley 2020, sec. 3).
uint32_t owen_scramble(uint32_t x, uint32_t seed);
// A 32-bit fraction to a float in [0, 1): the top 24 bits, so never 1.
inline float fraction_to_float(uint32_t x) { return static_cast<float>(x >> 8) * 0x1p-24f; }

}  // namespace ris
