#include "common/shapes/spline_curve.hpp"

#include <algorithm>
#include <cmath>

#include "common/shapes/poly_roots.hpp"

namespace ris {
namespace {

using DVec2 = glm::dvec2;

// The polynomial of one coordinate (0: the first, 1: the second) of a segment, ascending.
void coordinate(const CurveSegment& s, int axis, double out[4]) {
  for (int k = 0; k < 4; ++k) out[k] = s.c[k][axis];
}

}  // namespace

void CurveSegment::set_bounds() {
  const CurveSegment& s = *this;
  lo = glm::min(s.start, s.end);
  hi = glm::max(s.start, s.end);
  for (int axis = 0; axis < 2; ++axis) {
    const double d[3] = {s.c[1][axis], 2.0 * s.c[2][axis], 3.0 * s.c[3][axis]};
    double w[kMaxPolyDegree];
    const int n = poly_roots(d, 2, 0.0, 1.0, w);
    for (int i = 0; i < n; ++i) {
      const double v = s.at(w[i])[axis];
      lo[axis] = std::min(lo[axis], v);
      hi[axis] = std::max(hi[axis], v);
    }
  }
}

int crossings(const std::vector<CurveSegment>& segs, size_t begin, size_t end, const DVec2& q) {
  int count = 0;
  for (size_t k = begin; k < end; ++k) {
    const CurveSegment& s = segs[k];
    if (q.y < s.lo.y || q.y > s.hi.y || q.x > s.hi.x) continue;  // q's ray misses its rectangle
    double cz[4];
    coordinate(s, 1, cz);
    const double dz[3] = {cz[1], 2.0 * cz[2], 3.0 * cz[3]};
    double ends[kMaxPolyDegree + 2], crit[kMaxPolyDegree];
    const int n_crit = poly_roots(dz, 2, 0.0, 1.0, crit);
    int n = 0;
    ends[n++] = 0.0;
    for (int i = 0; i < n_crit; ++i)
      if (crit[i] > ends[n - 1] && crit[i] < 1.0) ends[n++] = crit[i];
    ends[n++] = 1.0;
    auto z_at = [&](int i) { return i == 0 ? s.start.y : i == n - 1 ? s.end.y : s.at(ends[i]).y; };
    for (int i = 0; i + 1 < n; ++i) {
      if ((z_at(i) < q.y) == (z_at(i + 1) < q.y)) continue;
      double shifted[4] = {cz[0] - q.y, cz[1], cz[2], cz[3]};
      double w[kMaxPolyDegree];
      const int r = poly_roots(shifted, 3, ends[i], ends[i + 1], w);
      const double wc = r > 0 ? w[0] : (std::abs(z_at(i) - q.y) < std::abs(z_at(i + 1) - q.y) ? ends[i]
                                                                                             : ends[i + 1]);
      const double x = wc == 0.0 ? s.start.x : wc == 1.0 ? s.end.x : s.at(wc).x;
      if (x >= q.x) ++count;
    }
  }
  return count;
}

double twice_area(const std::vector<CurveSegment>& segs, size_t begin, size_t end) {
  const double g = std::sqrt(0.6);
  const double nodes[3] = {0.5 - 0.5 * g, 0.5, 0.5 + 0.5 * g}, weights[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  double a = 0.0;
  for (size_t k = begin; k < end; ++k)
    for (int i = 0; i < 3; ++i) {
      const DVec2 f = segs[k].at(nodes[i]), t = segs[k].tangent(nodes[i]);
      a += weights[i] * (f.x * t.y - f.y * t.x);
    }
  return a;
}

CurveSegment spline_segment(SplineKind kind, const std::vector<DVec2>& p, size_t i) {
  CurveSegment s;
  switch (kind) {
    case SplineKind::Linear:
      s.c[0] = p[i], s.c[1] = p[i + 1] - p[i], s.c[2] = s.c[3] = DVec2(0.0);
      s.start = p[i], s.end = p[i + 1];
      break;
    case SplineKind::Quadratic:
      s.c[0] = p[i + 1], s.c[1] = -0.5 * p[i] + 0.5 * p[i + 2];
      s.c[2] = 0.5 * p[i] - p[i + 1] + 0.5 * p[i + 2], s.c[3] = DVec2(0.0);
      s.start = p[i + 1], s.end = p[i + 2];
      break;
    case SplineKind::Cubic:  // Catmull-Rom through p[i+1], p[i+2]
      s.c[0] = p[i + 1], s.c[1] = -0.5 * p[i] + 0.5 * p[i + 2];
      s.c[2] = p[i] - 2.5 * p[i + 1] + 2.0 * p[i + 2] - 0.5 * p[i + 3];
      s.c[3] = -0.5 * p[i] + 1.5 * p[i + 1] - 1.5 * p[i + 2] + 0.5 * p[i + 3];
      s.start = p[i + 1], s.end = p[i + 2];
      break;
    case SplineKind::Bezier:  // Bernstein
      s.c[0] = p[i], s.c[1] = 3.0 * (p[i + 1] - p[i]);
      s.c[2] = 3.0 * p[i + 2] - 6.0 * p[i + 1] + 3.0 * p[i];
      s.c[3] = p[i + 3] - 3.0 * p[i + 2] + 3.0 * p[i + 1] - p[i];
      s.start = p[i], s.end = p[i + 3];
      break;
  }
  return s;
}

}  // namespace ris
