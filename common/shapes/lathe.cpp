#include "common/shapes/lathe.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/shapes/boxed_ray.hpp"
#include "common/shapes/offset.hpp"
#include "common/shapes/poly_roots.hpp"

namespace ris {
namespace {

using DVec2 = glm::dvec2;

constexpr double kEps = std::numeric_limits<double>::epsilon();

// Below this |d_y| (of the unit direction) a ray is nearly horizontal: the polynomial in w scales
// its roots' separation by d_y and its values between them by d_y^2, under the coefficients'
// rounding near 1e-16 (a property of double, not of the scene's scale).
constexpr double kNearlyHorizontal = 1e-6;

// out = a * b for cubic (4-coefficient) polynomials, ascending; out has 7 coefficients.
void product(const double a[4], const double b[4], double out[7]) {
  for (int k = 0; k < 7; ++k) out[k] = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) out[i + j] += a[i] * b[j];
}

double cubic_at(const double c[4], double w) { return ((c[3] * w + c[2]) * w + c[1]) * w + c[0]; }
double cubic_slope(const double c[4], double w) { return (3.0 * c[3] * w + 2.0 * c[2]) * w + c[1]; }

}  // namespace

LatheCurve lathe_curve(SplineKind kind, const std::vector<DVec2>& p) {
  const size_t n = p.size();
  size_t count = 0, step = 1;
  switch (kind) {
    case SplineKind::Linear:
      if (n < 2) throw std::invalid_argument("a lathe with linear splines must have at least two points");
      count = n - 1;
      break;
    case SplineKind::Quadratic:
      if (n < 3) throw std::invalid_argument("a lathe with quadratic splines must have at least three points");
      count = n - 2;
      break;
    case SplineKind::Cubic:
      if (n < 4) throw std::invalid_argument("a lathe with cubic splines must have at least four points");
      count = n - 3;
      break;
    case SplineKind::Bezier:
      if (n == 0 || n % 4 != 0)
        throw std::invalid_argument("a lathe with Bezier splines must have four points per segment");
      count = n / 4, step = 4;
      break;
  }
  LatheCurve curve;
  curve.lo = DVec2(std::numeric_limits<double>::infinity());
  curve.hi = -curve.lo;
  for (size_t k = 0; k < count; ++k) {
    CurveSegment s = spline_segment(kind, p, k * step);
    s.set_bounds();
    curve.lo = glm::min(curve.lo, s.lo);
    curve.hi = glm::max(curve.hi, s.hi);
    curve.segments.push_back(s);
  }
  curve.max_radius = std::max(std::abs(curve.lo.x), std::abs(curve.hi.x));
  // Outward: the region the crossing count holds is bounded by the curve, the chords between
  // Bezier segments that do not join, and the lines from the curve's ends toward the axis (closed
  // at x0, left of every point). Counter-clockwise in (radius, height), it lies left of the
  // tangent, so (f'_y, -f'_x) points out.
  const std::vector<CurveSegment>& segs = curve.segments;
  auto chord = [](const DVec2& a, const DVec2& b) { return a.x * b.y - a.y * b.x; };
  double area = twice_area(segs, 0, segs.size());
  for (size_t k = 0; k + 1 < segs.size(); ++k) area += chord(segs[k].end, segs[k + 1].start);
  const double x0 = std::min(0.0, curve.lo.x);
  const DVec2 last = segs.back().end, first = segs.front().start;
  area += chord(last, {x0, last.y}) + chord({x0, last.y}, {x0, first.y}) + chord({x0, first.y}, first);
  for (CurveSegment& s : curve.segments) s.outward = area >= 0.0 ? 1.0 : -1.0;
  return curve;
}

bool LatheCurve::inside(const DVec2& q) const {
  if (!(q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y)) return false;
  return crossings(segments, 0, segments.size(), q) % 2 == 1;
}

Aabb Lathe::bounds() const {
  const double r = curve->max_radius;
  const Vec3 l(DVec3(-r, curve->lo.y, -r)), h(DVec3(r, curve->hi.y, r));
  const Vec3 pad = gamma_bound(4) * glm::max(glm::abs(l), glm::abs(h));
  return {l - pad, h + pad};
}

bool Lathe::inside(const DVec3& p) const { return curve->inside(DVec2(std::sqrt(p.x * p.x + p.z * p.z), p.y)); }

bool Lathe::intersect(const Ray& ray, float tmax, Hit& hit) const {
  BoxedRay boxed;
  if (!enter_box(ray, tmax, bounds(), boxed)) return false;
  const DVec3 o = boxed.o, d = boxed.d;
  const double len = boxed.len, shift = boxed.shift, s_max = boxed.s_max;

  NearestHit best;
  // The ray's terms: r = d_x^2 + d_z^2, m = d_x o_x + d_z o_z, rho2 = o_x^2 + o_z^2 (and bounds on
  // their magnitudes for the coefficients' error).
  const double r = d.x * d.x + d.z * d.z, m = d.x * o.x + d.z * o.z, rho2 = o.x * o.x + o.z * o.z;
  const double m_abs = std::abs(d.x * o.x) + std::abs(d.z * o.z);
  const bool horizontal = std::abs(d.y) <= kNearlyHorizontal;

  for (const CurveSegment& seg : curve->segments) {
    if (seg.hi.y < std::min(o.y, o.y + s_max * d.y) || seg.lo.y > std::max(o.y, o.y + s_max * d.y)) continue;
    double g[4], h[4], g_abs[4], h_abs[4];  // g = f_y - o_y, h = f_x
    for (int k = 0; k < 4; ++k) g[k] = seg.c[k].y, h[k] = seg.c[k].x;
    g[0] -= o.y;
    for (int k = 0; k < 4; ++k) g_abs[k] = std::abs(seg.c[k].y), h_abs[k] = std::abs(h[k]);
    g_abs[0] += std::abs(o.y);
    // (w, s) pairs where the ray meets the segment.
    double ws[2 * kMaxPolyDegree], ss[2 * kMaxPolyDegree];
    int found = 0;
    if (!horizontal) {
      double gg[7], hh[7], gg_abs[7], hh_abs[7], c[7], c_error[7];
      product(g, g, gg), product(h, h, hh), product(g_abs, g_abs, gg_abs), product(h_abs, h_abs, hh_abs);
      for (int k = 0; k < 7; ++k) {
        const double gk = k < 4 ? g[k] : 0.0, gk_abs = k < 4 ? g_abs[k] : 0.0;
        c[k] = r * gg[k] + 2.0 * d.y * m * gk - d.y * d.y * hh[k];
        c_error[k] = 8.0 * kEps * (r * gg_abs[k] + 2.0 * std::abs(d.y) * m_abs * gk_abs + d.y * d.y * hh_abs[k]);
      }
      c[0] += d.y * d.y * rho2;
      c_error[0] += 8.0 * kEps * d.y * d.y * rho2;
      double w[kMaxPolyDegree];
      const int n = poly_roots(c, 6, 0.0, 1.0, w, c_error);
      for (int i = 0; i < n; ++i) ws[found] = w[i], ss[found++] = cubic_at(g, w[i]) / d.y;
    } else if (r > 0.0) {
      // Where f_y(w) = o_y, the ray's distances from the axis f_x(w) by its quadratic in s; then
      // Newton's method on f_y(w) - o_y - d_y s = 0 and r s^2 + 2 m s + rho2 - f_x(w)^2 = 0.
      double w0[kMaxPolyDegree];
      const int n = poly_roots(g, 3, 0.0, 1.0, w0);
      for (int i = 0; i < n; ++i) {
        const double fx = cubic_at(h, w0[i]);
        const double disc = m * m - r * (rho2 - fx * fx);
        if (!(disc >= 0.0)) continue;
        const double q = -(m + std::copysign(std::sqrt(disc), m));
        for (double s : {q / r, q != 0.0 ? (rho2 - fx * fx) / q : q / r}) {
          double w = w0[i];
          for (int iter = 0; iter < 4; ++iter) {
            const double f1 = cubic_at(g, w) - d.y * s, fxw = cubic_at(h, w);
            const double f2 = (r * s + 2.0 * m) * s + rho2 - fxw * fxw;
            const double a = cubic_slope(g, w), b = -d.y, c = -2.0 * fxw * cubic_slope(h, w), e = 2.0 * (r * s + m);
            const double det = a * e - b * c;
            if (!(std::abs(det) > 0.0)) break;
            w -= (f1 * e - b * f2) / det;
            s -= (a * f2 - c * f1) / det;
          }
          if (w >= 0.0 && w <= 1.0 && found < 2 * kMaxPolyDegree) ws[found] = w, ss[found++] = s;
        }
      }
    }
    // The coefficients' magnitudes bound the rounding of f's evaluation at any w in [0, 1].
    DVec2 fe(0.0);
    for (int k = 0; k < 4; ++k) fe += glm::abs(seg.c[k]);
    fe *= 8.0 * kEps;
    for (int i = 0; i < found; ++i) {
      const double w = ws[i], s = ss[i];
      const float tf = static_cast<float>((shift + s) / len);
      if (!std::isfinite(s) || !(s <= s_max) || !(tf > 0.0f) || !(tf < tmax) || !(s < best.s)) continue;
      const DVec2 f = seg.at(w), t = seg.tangent(w);
      // On the surface: the ray's point at s moved to the radius |f_x(w)| and the height f_y(w).
      const DVec2 q(o.x + s * d.x, o.z + s * d.z);
      const double rho = glm::length(q);
      const DVec2 u = rho > 0.0 ? q / rho : DVec2(1.0, 0.0);
      const double radius = std::abs(f.x), side = f.x < 0.0 ? -1.0 : 1.0;  // x < 0: radius |x|, mirrored
      // (f'_y, -f'_x) in the plane of (side u, y), outward.
      DVec2 n2(t.y, -t.x);
      if (!(glm::dot(n2, n2) > 0.0)) n2 = DVec2(seg.end.y - seg.start.y, seg.start.x - seg.end.x);
      n2 *= seg.outward;
      const double e_xz = fe.x + 8.0 * kEps * (std::abs(o.x) + std::abs(o.z) + std::abs(s) * (std::abs(d.x) + std::abs(d.z)));
      best = NearestHit{s, DVec3(radius * u.x, f.y, radius * u.y), DVec3(side * n2.x * u.x, n2.y, side * n2.x * u.y),
                        DVec3(e_xz, fe.y, e_xz)};
    }
  }
  if (!best.found() || !(glm::dot(best.n, best.n) > 0.0)) return false;
  best.write(boxed, ray, hit);
  return true;
}

}  // namespace ris
