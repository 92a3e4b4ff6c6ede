// crackle: POV-Ray 3.7's cellular pattern (docs/povray-patterns.md § 10). Each unit cell of the
// integer lattice holds one point, placed by POV-Ray's lattice hash and its table of 32768 random
// numbers; the value combines the distances to the three nearest points (`form`), measured in the
// Minkowski `metric`, or is the noise at the nearest point (`solid`). POV-Ray caches the 81 points
// around a cell for speed; they are recomputed here, which gives the same values.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "common/scene/patterns/families.hpp"

namespace ris::patterns {

namespace {
// POV-Ray's PatternRands: 32768 doubles in [0, 1) drawn from the Mersenne twister mt19937 at its
// default seed (5489) through boost's uniform_real, which divides the 32-bit output by 2^32.
const std::vector<double>& pattern_rands() {
  static const std::vector<double> k = [] {
    std::mt19937 mt;  // default seed 5489, as boost's
    std::vector<double> v(32768);
    for (double& x : v) x = static_cast<double>(mt()) / 4294967296.0;
    return v;
  }();
  return k;
}

// The offsets of the cells searched around p's cell: every cell of the 5x5x5 block with at most one
// coordinate at distance 2, 81 in all, in POV-Ray's order (x outermost).
const std::vector<std::array<int, 3>>& neighbour_cells() {
  static const std::vector<std::array<int, 3>> k = [] {
    std::vector<std::array<int, 3>> v;
    for (int x = -2; x <= 2; ++x)
      for (int y = -2; y <= 2; ++y)
        for (int z = -2; z <= 2; ++z)
          if ((std::abs(x) == 2) + (std::abs(y) == 2) + (std::abs(z) == 2) <= 1) v.push_back({x, y, z});
    return v;
  }();
  return k;
}

// The point of cell (x, y, z): the cell's corner plus three random numbers from the cell's hash on.
DVec3 cell_point(int x, int y, int z) {
  const std::vector<double>& r = pattern_rands();
  const size_t seed = static_cast<size_t>(lattice_hash3(x, y, z));
  return DVec3(x + r[seed], y + r[seed + 1], z + r[seed + 2]);
}
}  // namespace

double crackle_value(const ScalarPattern& s, const DVec3& p) {
  // floor (not POV-Ray's FLOOR) of p - 1e-10: a point on a cell face belongs to the lower cell.
  // Beyond 1e9 (no cell resolves there) the index is held at 1e9, where an int can hold it.
  auto cell = [](double v) { return static_cast<int>(std::clamp(std::floor(v - 1e-10), -1e9, 1e9)); };
  const int cx = cell(p.x), cy = cell(p.y), cz = cell(p.z);
  const double m = s.crackle_metric;
  // The metric's sum |d_x|^m + |d_y|^m + |d_z|^m (the m-th power of the distance).
  auto metric_sum = [m](const DVec3& d) {
    if (m == 2.0) return glm::dot(d, d);
    if (m == 1.0) return std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
    return std::pow(std::abs(d.x), m) + std::pow(std::abs(d.y), m) + std::pow(std::abs(d.z), m);
  };
  // The three smallest sums d1 <= d2 <= d3 and the nearest point, as POV-Ray's loop keeps them
  // (the first three sorted, then each further point shifted in).
  const auto& cells = neighbour_cells();
  std::array<DVec3, 81> pts;
  for (size_t i = 0; i < cells.size(); ++i) pts[i] = cell_point(cx + cells[i][0], cy + cells[i][1], cz + cells[i][2]);
  double d1 = metric_sum(pts[0] - p), d2 = metric_sum(pts[1] - p), d3 = metric_sum(pts[2] - p);
  size_t nearest = 0;
  if (d2 < d1) std::swap(d1, d2), nearest = 1;
  if (d3 < d1) std::swap(d1, d3), nearest = 2;
  if (d3 < d2) std::swap(d2, d3);
  for (size_t i = 3; i < cells.size(); ++i) {
    const double d = metric_sum(pts[i] - p);
    if (d < d1) d3 = d2, d2 = d1, d1 = d, nearest = i;
    else if (d < d2) d3 = d2, d2 = d;
    else if (d < d3) d3 = d;
  }
  if (s.crackle_offset != 0.0) {
    const double o = m == 2.0 ? s.crackle_offset * s.crackle_offset
                     : m == 1.0 ? s.crackle_offset : std::pow(s.crackle_offset, m);
    d1 += o, d2 += o, d3 += o;
  }
  double v;
  if (s.crackle_solid) {
    v = noise(pts[nearest], s.generator);
  } else {
    auto root = [m](double d) { return m == 2.0 ? std::sqrt(d) : m == 1.0 ? d : std::pow(d, 1.0 / m); };
    const DVec3& f = s.crackle_form;
    v = f.x * root(d1) + f.y * root(d2) + f.z * root(d3);
  }
  return std::clamp(v, 0.0, 1.0);
}

}  // namespace ris::patterns
