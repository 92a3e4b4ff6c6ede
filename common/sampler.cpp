// sampler: random, stratified (padded jitter) and Owen-scrambled Sobol sample values.
// pbrt-v4 (Pharr, Jakob, Humphreys 2023), ch. 8.5 (stratified) and 8.7 (Sobol, padded);
// Burley 2020, "Practical Hash-based Owen Scrambling", JCGT 9(4); Laine and Karras 2011.
#include "common/sampler.hpp"

#include <algorithm>
#include <bit>

namespace ris {

namespace {

// Odd constants that separate the hashes of one request (strata permutation, jitter).
constexpr uint64_t kBlockSalt = 0xbf58476d1ce4e5b9ull;
constexpr uint64_t kJitterSalt = 0x94d049bb133111ebull;
// rng.hpp's constants: hash_u64's multiplier of its tail, pixel_sample_rng's stream salt.
constexpr uint64_t kHashSalt = 0xbf58476d1ce4e5b9ull;
constexpr uint64_t kStreamSalt = 0x5a17ull;

// The lower 32 bits of a 64-bit hash.
uint32_t low32(uint64_t v) { return static_cast<uint32_t>(v); }

// 24 random bits of a hash as a float in [0, 1).
float bits_to_float(uint64_t v) { return static_cast<float>(v & 0xffffffu) * 0x1p-24f; }

// The Laine-Karras style permutation with Burley's constants: every operation (adding, and
// x ^= x * even) only lets a bit influence MORE significant bits, so on bit-reversed input each
// output digit depends only on the digits before it: a nested uniform (Owen) scramble.
uint32_t laine_karras_permutation(uint32_t x, uint32_t seed) {
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return x;
}

uint32_t reverse_bits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// The largest divisor of n not above sqrt(n): the 2D strata a x b are as square as possible.
uint32_t squarest_divisor(uint32_t n) {
  uint32_t a = 1;
  for (uint32_t d = 1; static_cast<uint64_t>(d) * d <= n; ++d)
    if (n % d == 0) a = d;
  return a;
}

}  // namespace

namespace {

// The stratum of sample `index` in the request `key`: sample index % spp permuted by a hash of the
// request and of the block index / spp, so every block of spp samples visits every stratum once.
uint32_t stratum_of(uint64_t key, uint32_t index, uint32_t spp) {
  return permutation_element(index % spp, spp, mix_bits(key ^ (static_cast<uint64_t>(index / spp) * kBlockSalt)));
}

// 64 random bits for the jitter inside the stratum.
uint64_t jitter_bits(uint64_t key, uint32_t index) { return mix_bits(key + (index + 1ull) * kJitterSalt); }

}  // namespace

uint32_t permutation_element(uint32_t i, uint32_t n, uint64_t seed) {
  if (n <= 1) return 0;
  // A bijection of [0, 2^k) built from invertible steps (xor with a constant, multiplication by an
  // odd number and addition modulo 2^k, xor-shift right), then cycle walking until the image is
  // below n (Kensler 2013, "Correlated Multi-Jittered Sampling", sec. 3, uses the same idea).
  const int bits = std::bit_width(n - 1);
  const uint32_t mask = bits >= 32 ? 0xffffffffu : (1u << bits) - 1u;
  const int shift = std::max(1, bits / 2);
  const uint32_t s0 = low32(seed), s1 = low32(seed >> 32);
  const uint32_t m0 = low32(mix_bits(seed)) | 1u;
  do {
    i ^= s0;
    i &= mask;
    i = (i * m0) & mask;
    i ^= i >> shift;
    i = (i + s1) & mask;
    i = (i * 0x2c1b3c6du) & mask;
    i ^= i >> shift;
    i = (i * 0x297a2d39u) & mask;
    i ^= (i >> shift) ^ (s1 >> 7 & mask);
  } while (i >= n);
  return i;
}

uint32_t sobol_dim0(uint32_t index) { return reverse_bits(index); }

namespace {

// Column j of the generator matrix of the second Sobol dimension: the upper-triangular Pascal
// matrix mod 2, v_0 = 2^31 and v_j = v_{j-1} ^ (v_{j-1} >> 1).
constexpr uint32_t sobol_dim1_column(int j) {
  uint32_t v = 1u << 31;
  for (int k = 0; k < j; ++k) v ^= v >> 1;
  return v;
}

// The matrix-vector product one byte of the index at a time: table[b][x] = XOR of the columns
// 8b + i over the set bits i of x.
struct SobolDim1Tables {
  uint32_t table[4][256] = {};
  constexpr SobolDim1Tables() {
    for (int b = 0; b < 4; ++b)
      for (int x = 0; x < 256; ++x)
        for (int i = 0; i < 8; ++i)
          if (x & (1 << i)) table[b][x] ^= sobol_dim1_column(8 * b + i);
  }
};
constexpr SobolDim1Tables kSobolDim1;

}  // namespace

uint32_t sobol_dim1(uint32_t index) {
  return kSobolDim1.table[0][index & 0xffu] ^ kSobolDim1.table[1][(index >> 8) & 0xffu] ^
         kSobolDim1.table[2][(index >> 16) & 0xffu] ^ kSobolDim1.table[3][index >> 24];
}

uint32_t owen_scramble(uint32_t x, uint32_t seed) {
  return reverse_bits(laine_karras_permutation(reverse_bits(x), seed));
}

Sampler::Sampler(SamplerKind kind, uint32_t spp, uint64_t seed)
    : kind_(kind), spp_(std::max(spp, 1u)), seed_(seed) {
  strata_x_ = squarest_divisor(spp_);
  strata_y_ = spp_ / strata_x_;
  for (int u = 0; u < kUses; ++u) {
    const uint64_t use_seed = hash_u64(seed_, static_cast<uint64_t>(u));
    use_py_salt_[u] = hash_u64(use_seed) * kHashSalt;
    use_index_salt_[u] = hash_u64(use_seed, kStreamSalt) * kHashSalt;
  }
}

void Sampler::start_pixel_sample(uint32_t px, uint32_t py, uint32_t sample_index) {
  if (!pixel_key_valid_ || px != px_ || py != py_) {  // a pixel's samples share its key
    pixel_key_ = hash_u64(px, py, seed_);
    px_hash_ = hash_u64(px);
    py_hash_ = hash_u64(py);
    pixel_key_valid_ = true;
  }
  index_hash_ = hash_u64(sample_index);
  px_ = px;
  py_ = py;
  sample_index_ = sample_index;
  std::fill(std::begin(count_), std::end(count_), 0u);
  if (kind_ == SamplerKind::Random)
    for (int u = 0; u < kUses; ++u) seed_stream(static_cast<SampleUse>(u));
}

uint32_t Sampler::dimensions_used_total() const {
  uint32_t total = 0;
  for (uint32_t c : count_) total += c;
  return total;
}

uint64_t Sampler::next_request(SampleUse use) {
  const uint64_t count = count_[index(use)]++;
  return mix_bits(pixel_key_ ^ mix_bits(((static_cast<uint64_t>(use) << 32) | count) + 0x9e3779b97f4a7c15ull));
}

// pixel_sample_rng(px, py, index, s) = Pcg32(hash_u64(px, py, s), hash_u64(index, s, 0x5a17)),
// where hash_u64(a, b, c) = mix(hash_u64(a) ^ mix(hash_u64(b) ^ hash_u64(c) K) K) and
// hash_u64(index, s, 0x5a17) = mix(hash_u64(index) ^ hash_u64(s, 0x5a17) K): the kept parts
// joined by the last mixes only.
void Sampler::seed_stream(SampleUse use) {
  const int u = index(use);
  const uint64_t py_part = mix_bits(py_hash_ ^ use_py_salt_[u]);
  const uint64_t pixel_part = mix_bits(px_hash_ ^ (py_part * kHashSalt));
  streams_[u] = Pcg32(pixel_part, mix_bits(index_hash_ ^ use_index_salt_[u]));
}

float Sampler::get_1d_pattern(SampleUse use) {
  switch (kind_) {
    case SamplerKind::Random: break;  // inline in the header
    case SamplerKind::Stratified: {
      const uint64_t key = next_request(use);
      const uint32_t stratum = stratum_of(key, sample_index_, spp_);
      const float jitter = bits_to_float(jitter_bits(key, sample_index_));
      return std::min((static_cast<float>(stratum) + jitter) / static_cast<float>(spp_), kOneMinusEpsilon);
    }
    case SamplerKind::Sobol: {
      const uint64_t key = next_request(use);
      const uint32_t shuffled = owen_scramble(sample_index_, low32(key));
      return fraction_to_float(owen_scramble(sobol_dim0(shuffled), low32(key >> 32)));
    }
  }
  return 0.0f;
}

Vec2 Sampler::get_2d_pattern(SampleUse use) {
  switch (kind_) {
    case SamplerKind::Random: break;  // inline in the header
    case SamplerKind::Stratified: {
      const uint64_t key = next_request(use);
      const uint32_t stratum = stratum_of(key, sample_index_, spp_);
      const uint64_t jitter = jitter_bits(key, sample_index_);
      const float sx = static_cast<float>(stratum % strata_x_), sy = static_cast<float>(stratum / strata_x_);
      return Vec2(std::min((sx + bits_to_float(jitter)) / static_cast<float>(strata_x_), kOneMinusEpsilon),
                  std::min((sy + bits_to_float(jitter >> 32)) / static_cast<float>(strata_y_), kOneMinusEpsilon));
    }
    case SamplerKind::Sobol: {
      const uint64_t key = next_request(use);
      const uint32_t shuffled = owen_scramble(sample_index_, low32(key));
      const uint64_t seeds = mix_bits(key);
      return Vec2(fraction_to_float(owen_scramble(sobol_dim0(shuffled), low32(key >> 32))),
                  fraction_to_float(owen_scramble(sobol_dim1(shuffled), low32(seeds))));
    }
  }
  return Vec2(0.0f);
}

std::optional<SamplerKind> parse_sampler_kind(std::string_view name) {
  if (name == "random") return SamplerKind::Random;
  if (name == "stratified") return SamplerKind::Stratified;
  if (name == "sobol") return SamplerKind::Sobol;
  return std::nullopt;
}

const char* sampler_kind_name(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::Random: return "random";
    case SamplerKind::Stratified: return "stratified";
    case SamplerKind::Sobol: return "sobol";
  }
  return "unknown";
}

}  // namespace ris
