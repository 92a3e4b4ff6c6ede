#include "common/scene/patterns/noise.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace ris::patterns {

namespace {
// POV-Ray's table of 267 random coefficients; entry 2i + 1 is half of entry 2i.
constexpr double kRandomCoefficients[267] = {
    -1, 0.604974, -0.937102, 0.414115, 0.576226, -0.0161593, 0.432334, 0.103685,
    0.590539, 0.0286412, 0.46981, -0.84622, -0.0734112, -0.304097, -0.40206, -0.210132,
    -0.919127, 0.652033, -0.83151, -0.183948, -0.671107, 0.852476, 0.043595, -0.404532,
    0.75494, -0.335653, 0.618433, 0.605707, 0.708583, -0.477195, 0.899474, 0.490623,
    0.221729, -0.400381, -0.853727, -0.932586, 0.659113, 0.961303, 0.325948, -0.750851,
    0.842466, 0.734401, -0.649866, 0.394491, -0.466056, -0.434073, 0.109026, 0.0847028,
    -0.738857, 0.241505, 0.16228, -0.71426, -0.883665, -0.150408, -0.90396, -0.686549,
    -0.785214, 0.488548, 0.0246433, 0.142473, -0.602136, 0.375845, -0.00779736, 0.498955,
    -0.268147, 0.856382, -0.386007, -0.596094, -0.867735, -0.570977, -0.914366, 0.28896,
    0.672206, -0.233783, 0.94815, 0.895262, 0.343252, -0.173388, -0.767971, -0.314748,
    0.824308, -0.342092, 0.721431, -0.24004, -0.63653, 0.553277, 0.376272, 0.158984,
    -0.452659, 0.396323, -0.420676, -0.454154, 0.122179, 0.295857, 0.0664225, -0.202075,
    -0.724788, 0.453513, 0.224567, -0.908812, 0.176349, -0.320516, -0.697139, 0.742702,
    -0.900786, 0.471489, -0.133532, 0.119127, -0.889769, -0.23183, -0.669673, -0.046891,
    -0.803433, -0.966735, 0.475578, -0.652644, 0.0112459, -0.730007, 0.128283, 0.145647,
    -0.619318, 0.272023, 0.392966, 0.646418, -0.0207675, -0.315908, 0.480797, 0.535668,
    -0.250172, -0.83093, -0.653773, -0.443809, 0.119982, -0.897642, 0.89453, 0.165789,
    0.633875, -0.886839, 0.930877, -0.537194, 0.587732, 0.722011, -0.209461, -0.0424659,
    -0.814267, -0.919432, 0.280262, -0.66302, -0.558099, -0.537469, -0.598779, 0.929656,
    -0.170794, -0.537163, 0.312581, 0.959442, 0.722652, 0.499931, 0.175616, -0.534874,
    -0.685115, 0.444999, 0.17171, 0.108202, -0.768704, -0.463828, 0.254231, 0.546014,
    0.869474, 0.875212, -0.944427, 0.130724, -0.110185, 0.312184, -0.33138, -0.629206,
    0.0606546, 0.722866, -0.0979477, 0.821561, 0.0931258, -0.972808, 0.0318151, -0.867033,
    -0.387228, 0.280995, -0.218189, -0.539178, -0.427359, -0.602075, 0.311971, 0.277974,
    0.773159, 0.592493, -0.0331884, -0.630854, -0.269947, 0.339132, 0.581079, 0.209461,
    -0.317433, -0.284993, 0.181323, 0.341634, 0.804959, -0.229572, -0.758907, -0.336721,
    0.605463, -0.991272, -0.0188754, -0.300191, 0.368307, -0.176135, -0.3832, -0.749569,
    0.62356, -0.573938, 0.278309, -0.971313, 0.839994, -0.830686, 0.439078, 0.66128,
    0.694514, 0.0565042, 0.54342, -0.438804, -0.0228428, -0.687068, 0.857267, 0.301991,
    -0.494255, -0.941039, 0.775509, 0.410575, -0.362081, -0.671534, -0.348379, 0.932433,
    0.886442, 0.868681, -0.225666, -0.062211, -0.0976425, -0.641444, -0.848112, 0.724697,
    0.473503, 0.998749, 0.174701, 0.559625, -0.029099, -0.337392, -0.958129, -0.659785,
    0.236042, -0.246937, 0.659449, -0.027512, 0.821897, -0.226215, 0.0181735, 0.500481,
    -0.420127, -0.427878, 0.566186,
};

// POV-Ray's linear congruential generator (next = next * 1812433253 + 12345 in 32 bits), 15 bits out.
struct PovRand {
  uint32_t state;
  int next() {
    state = state * 1812433253u + 12345u;
    return static_cast<int>((state >> 16) & 0x7FFF);
  }
};

struct Tables {
  std::array<double, 267 * 2> r{};
  std::array<uint16_t, 8192> hash{};
  std::array<int, 2 * (2048 + 1)> perm{};
  std::array<DVec3, 2 * (2048 + 1)> grad{};
  Tables() {
    for (int i = 0; i < 267; ++i) r[2 * i] = kRandomCoefficients[i], r[2 * i + 1] = kRandomCoefficients[i] * 0.5;
    // The hash: a permutation of 0..4095 by a Fisher-Yates shuffle from seed 0, repeated twice.
    for (int i = 0; i < 4096; ++i) hash[i] = static_cast<uint16_t>(i);
    PovRand rnd{0};
    for (int i = 4095; i >= 0; --i) std::swap(hash[i], hash[rnd.next() % 4096]);
    for (int i = 0; i < 4096; ++i) hash[4096 + i] = hash[i];
    // Perlin's generator: 2048 unit gradients (rejection in the unit ball) and a permutation, seed 1.
    constexpr int n = 2048;
    PovRand g{1};
    for (int i = 0; i < n; ++i) {
      DVec3 v;
      double s;
      do {
        for (int j = 0; j < 3; ++j) v[j] = static_cast<double>(g.next() % (n << 1) - n) / n;
        s = glm::dot(v, v);
      } while (s > 1.0 || s < 1.0e-5);
      grad[i] = v / std::sqrt(s);
    }
    for (int i = 0; i < n; ++i) perm[i] = i;
    for (int i = n; i > 0; i -= 2) std::swap(perm[i], perm[g.next() % n]);
    for (int i = 0; i < n + 2; ++i) perm[n + i] = perm[i], grad[n + i] = grad[i];
  }
  int hash2(int a, int b) const { return hash[hash[a] ^ b]; }
  const double* coefficients(int h, int z) const { return &r[(hash[h ^ z] & 0xFF) * 2]; }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

double scurve(double t) { return t * t * (3.0 - 2.0 * t); }

// The lattice cell of x: POV-Ray's floor (for x < 0 it subtracts 1 - 1e-10 before truncating) and
// the cell index offset by 10000, modulo 4096.
struct Cell {
  int index;
  double t;  // x minus the cell's corner
};
Cell cell(double x) {
  const int tmp = x >= 0 ? static_cast<int>(x) : static_cast<int>(x - (1 - 1.0e-10));
  return {(tmp + 10000) & 0xFFF, x - tmp};
}

// The sum over the eight corners of weight x (a + b dx + c dy + d dz), with `stride` = 0 for the
// scalar noise; 0, 8, 16 for the three components of dnoise (POV-Ray reads them 8 entries apart).
double lattice_sum(const DVec3& p, int stride) {
  const Tables& tb = tables();
  const Cell cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
  const double sx = scurve(cx.t), sy = scurve(cy.t), sz = scurve(cz.t);
  const double wx[2] = {1 - sx, sx}, wy[2] = {1 - sy, sy}, wz[2] = {1 - sz, sz};
  double sum = 0.0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        const double* m = tb.coefficients(tb.hash2(cx.index + i, cy.index + j), cz.index + k) + stride;
        sum += wx[i] * wy[j] * wz[k] * (m[1] + m[2] * (cx.t - i) + m[4] * (cy.t - j) + m[6] * (cz.t - k));
      }
  return sum;
}

// Perlin's gradient noise (POV-Ray's SolidNoise), in about [-0.63, 0.63].
double solid_noise(const DVec3& p) {
  const Tables& tb = tables();
  constexpr double kRollover = 10000000.023157213;
  int b0[3], b1[3];
  double r0[3];
  for (int a = 0; a < 3; ++a) {
    const double t = p[a] + kRollover;
    const int it = static_cast<int>(std::floor(t));
    b0[a] = it & 2047, b1[a] = (b0[a] + 1) & 2047, r0[a] = t - it;
  }
  const int i = tb.perm[b0[0]], j = tb.perm[b1[0]];
  const int b[2][2] = {{tb.perm[i + b0[1]], tb.perm[i + b1[1]]}, {tb.perm[j + b0[1]], tb.perm[j + b1[1]]}};
  const double s[3] = {scurve(r0[0]), scurve(r0[1]), scurve(r0[2])};
  auto corner = [&](int x, int y, int z) {
    const DVec3& g = tb.grad[b[x][y] + (z ? b1[2] : b0[2])];
    return g.x * (r0[0] - x) + g.y * (r0[1] - y) + g.z * (r0[2] - z);
  };
  auto lerp = [](double t, double a, double c) { return a + t * (c - a); };
  double face[2];
  for (int z = 0; z < 2; ++z)
    face[z] = lerp(s[1], lerp(s[0], corner(0, 0, z), corner(1, 0, z)), lerp(s[0], corner(0, 1, z), corner(1, 1, z)));
  return lerp(s[2], face[0], face[1]);
}

// An octave's contribution to the scalar turbulence (POV-Ray's 2n - 0.5 for generators 2 and 3).
double octave(const DVec3& p, NoiseGenerator g) {
  return g == NoiseGenerator::Original ? noise(p, g) : 2.0 * noise(p, g) - 0.5;
}
}  // namespace

double noise(const DVec3& p, NoiseGenerator g) {
  double sum;
  if (g == NoiseGenerator::Perlin) sum = 0.5 * (1.59 * solid_noise(p) + 0.985);
  else if (g == NoiseGenerator::RangeCorrected) sum = (lattice_sum(p, 0) + 1.05242) * 0.48985582;
  else sum = lattice_sum(p, 0) + 0.5;
  return std::clamp(sum, 0.0, 1.0);
}

DVec3 dnoise(const DVec3& p) { return DVec3(lattice_sum(p, 0), lattice_sum(p, 8), lattice_sum(p, 16)); }

double turbulence(const DVec3& p, const TurbulenceParams& t, NoiseGenerator g) {
  double value = std::clamp(octave(p, g), 0.0, 1.0);
  const double lambda = t.lambda, omega = t.omega;
  double l = lambda, o = omega;
  for (int i = 2; i <= t.octaves; ++i) {
    value += o * octave(p * l, g);
    l *= lambda, o *= omega;
  }
  return value;
}

DVec3 dturbulence(const DVec3& p, const TurbulenceParams& t) {
  DVec3 value = dnoise(p);
  const double lambda = t.lambda, omega = t.omega;
  double l = lambda, o = omega;
  for (int i = 2; i <= t.octaves; ++i) {
    value += o * dnoise(p * l);
    l *= lambda, o *= omega;
  }
  return value;
}

const std::vector<WaveSource>& wave_sources() {
  static const std::vector<WaveSource> k = [] {
    std::vector<WaveSource> w;
    PovRand rnd{static_cast<uint32_t>(-560851967)};
    for (int i = 0; i < 10; ++i) {
      const DVec3 d = dnoise(DVec3(i, 0.0, 0.0));
      w.push_back({d / glm::length(d), rnd.next() * 0.000030518509476 + 0.01});
    }
    return w;
  }();
  return k;
}

int lattice_hash3(int a, int b, int c) {
  const auto& h = tables().hash;
  return h[h[h[a & 0xFFF] ^ (b & 0xFFF)] ^ (c & 0xFFF)];
}

}  // namespace ris::patterns
