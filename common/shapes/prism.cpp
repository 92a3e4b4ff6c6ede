#include "common/shapes/prism.hpp"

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

// POV-Ray's EPSILON: two points this close in both coordinates are the same point when the
// parser decides where a loop closes (docs/povray-shapes.md § 1).
constexpr double kSamePoint = 1e-10;

bool same_point(const DVec2& a, const DVec2& b) {
  return std::abs(a.x - b.x) < kSamePoint && std::abs(a.y - b.y) < kSamePoint;
}

// Whether POV-Ray's parser finds the points closed (Parse_Prism): for linear, quadratic and
// cubic splines the scan for each loop's first point again ends on a closing point; for Bezier
// every run of segments joined end to start ends where it began. `first` is the open loop's
// first point (a linear prism is closed with it).
bool parser_closed(SplineKind kind, const std::vector<DVec2>& p, DVec2& first) {
  const size_t n = p.size();
  if (kind == SplineKind::Bezier) {
    size_t loop_start = 0;
    for (size_t i = 4; i < n; i += 4)
      if (!same_point(p[i], p[i - 1])) {
        if (!same_point(p[i - 1], p[loop_start])) return false;
        loop_start = i;
      }
    return same_point(p[n - 1], p[loop_start]);
  }
  const size_t skip = kind == SplineKind::Linear ? 1 : kind == SplineKind::Quadratic ? 2 : 3;
  size_t i = kind == SplineKind::Linear ? 1 : 2;
  first = p[kind == SplineKind::Linear ? 0 : 1];
  bool closed = false;
  for (; i < n; ++i) {
    closed = false;
    if (same_point(first, p[i])) {
      i += skip;
      if (i < n) first = p[i];
      closed = true;
    }
  }
  return closed;
}

}  // namespace

PrismCurve prism_curve(SplineKind kind, const std::vector<DVec2>& points) {
  std::vector<DVec2> p = points;
  const size_t minimum = kind == SplineKind::Linear ? 3 : kind == SplineKind::Quadratic ? 5 : 6;
  if (kind == SplineKind::Bezier) {
    if (p.empty() || p.size() % 4 != 0)
      throw std::invalid_argument("a prism with Bezier splines must have four points per segment");
  } else if (p.size() < minimum) {
    throw std::invalid_argument(std::string("a prism with ") +
                                (kind == SplineKind::Linear      ? "linear splines must have at least three"
                                 : kind == SplineKind::Quadratic ? "quadratic splines must have at least five"
                                                                 : "cubic splines must have at least six") +
                                " points");
  }
  PrismCurve curve;
  DVec2 first(0.0);
  if (!parser_closed(kind, p, first)) {
    if (kind != SplineKind::Linear)
      throw std::invalid_argument(
          "the prism's points do not close (POV-Ray ignores such a prism, with a warning)");
    p.push_back(first);  // POV-Ray: "Linear prism not closed. Closing it."
    curve.closing_point_added = true;
  }
  // Compute_Prism: one segment per step, a new loop where the last one closed.
  const size_t n = p.size();
  const size_t needs = kind == SplineKind::Linear ? 1 : kind == SplineKind::Quadratic ? 2 : 3;
  std::vector<size_t> loop_begin{0};
  first = kind == SplineKind::Linear ? p[0] : p[1];
  for (size_t i = 0; i + 1 < n; ++i) {
    if (i + needs >= n)
      throw std::invalid_argument("too few points in the prism: a loop is not closed or control points are missing");
    curve.segments.push_back(spline_segment(kind, p, i));
    bool closes = false;
    switch (kind) {
      case SplineKind::Linear:
        if ((closes = same_point(p[i + 1], first))) {
          ++i;
          if (i + 1 < n) first = p[i + 1];
        }
        break;
      case SplineKind::Quadratic:
      case SplineKind::Cubic:
        if ((closes = same_point(p[i + 2], first))) {
          i += kind == SplineKind::Quadratic ? 2 : 3;
          if (i + 2 < n) first = p[i + 2];
        }
        break;
      case SplineKind::Bezier:
        closes = i + 4 >= n || !same_point(p[i + 4], p[i + 3]);
        i += 3;
        break;
    }
    if (closes) loop_begin.push_back(curve.segments.size());
  }
  if (loop_begin.back() != curve.segments.size()) loop_begin.push_back(curve.segments.size());
  // Each loop closes where it began (to POV-Ray's EPSILON): its joints are made exact, so the
  // crossing count sees one point where two segments meet.
  std::vector<CurveSegment>& segs = curve.segments;
  for (size_t l = 0; l + 1 < loop_begin.size(); ++l) {
    const size_t b = loop_begin[l], e = loop_begin[l + 1];
    for (size_t k = b; k + 1 < e; ++k)
      if (same_point(segs[k].end, segs[k + 1].start)) segs[k + 1].start = segs[k].end;
    if (!same_point(segs[e - 1].end, segs[b].start))
      throw std::invalid_argument("the prism's points do not close (POV-Ray ignores such a prism, with a warning)");
    segs[e - 1].end = segs[b].start;
  }
  curve.lo = DVec2(std::numeric_limits<double>::infinity());
  curve.hi = -curve.lo;
  for (CurveSegment& s : segs) {
    s.set_bounds();
    curve.lo = glm::min(curve.lo, s.lo);
    curve.hi = glm::max(curve.hi, s.hi);
  }
  // Outward: a counter-clockwise loop (in x, z) has its inside on the left of the tangent, so
  // (f'_z, -f'_x) points out; a loop held by an odd number of others bounds a hole.
  for (size_t l = 0; l + 1 < loop_begin.size(); ++l) {
    const size_t b = loop_begin[l], e = loop_begin[l + 1];
    const DVec2 q = segs[b].at(0.5);
    const int held = crossings(segs, 0, b, q) + crossings(segs, e, segs.size(), q);
    const double sign = (twice_area(segs, b, e) >= 0.0 ? 1.0 : -1.0) * (held % 2 ? -1.0 : 1.0);
    for (size_t k = b; k < e; ++k) segs[k].outward = sign;
  }
  return curve;
}

bool PrismCurve::inside(const DVec2& q) const {
  if (!(q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y)) return false;
  return crossings(segments, 0, segments.size(), q) % 2 == 1;
}

Aabb Prism::bounds() const {
  DVec3 lo(curve->lo.x, height1, curve->lo.y), hi(curve->hi.x, height2, curve->hi.y);
  if (conic) {  // x = y u over y in [height1, height2]: the extremes are at the ends
    const double xs[4] = {curve->lo.x * height1, curve->lo.x * height2, curve->hi.x * height1, curve->hi.x * height2};
    const double zs[4] = {curve->lo.y * height1, curve->lo.y * height2, curve->hi.y * height1, curve->hi.y * height2};
    lo.x = *std::min_element(xs, xs + 4), hi.x = *std::max_element(xs, xs + 4);
    lo.z = *std::min_element(zs, zs + 4), hi.z = *std::max_element(zs, zs + 4);
  }
  const Vec3 l(lo), h(hi);
  const Vec3 pad = gamma_bound(4) * glm::max(glm::abs(l), glm::abs(h));
  return {l - pad, h + pad};
}

bool Prism::inside(const DVec3& p) const {
  if (!(p.y >= height1 && p.y <= height2)) return false;
  if (!conic) return curve->inside(DVec2(p.x, p.z));
  if (p.y == 0.0) return false;
  return curve->inside(DVec2(p.x / p.y, p.z / p.y));
}

bool Prism::intersect(const Ray& ray, float tmax, Hit& hit) const {
  // The bounding box first: the origin moves to where the ray enters it, so a far origin does not
  // cost the polynomials' digits.
  BoxedRay boxed;
  if (!enter_box(ray, tmax, bounds(), boxed)) return false;
  const DVec3 o = boxed.o, d = boxed.d;
  const double len = boxed.len, shift = boxed.shift, s_max = boxed.s_max;

  NearestHit best;
  auto consider = [&](double s, const DVec3& p, const DVec3& n, const DVec3& err) {
    const float tf = static_cast<float>((shift + s) / len);
    if (!(tf > 0.0f) || !(tf < tmax) || !(s < best.s)) return;
    best = NearestHit{s, p, n, err};
  };
  constexpr double eps = std::numeric_limits<double>::epsilon();

  // The caps: the planes y = height, the cross-section's inside test.
  if (!open && d.y != 0.0) {
    for (const double h : {height1, height2}) {
      if (conic && h == 0.0) continue;
      const double s = (h - o.y) / d.y;
      const DVec3 p(o.x + s * d.x, h, o.z + s * d.z);
      const DVec2 q = conic ? DVec2(p.x / h, p.z / h) : DVec2(p.x, p.z);
      if (!curve->inside(q)) continue;
      const DVec3 err = 4.0 * eps * (glm::abs(o) + std::abs(s) * glm::abs(d));
      consider(s, p, DVec3(0.0, h == height2 ? 1.0 : -1.0, 0.0), DVec3(err.x, 0.0, err.z));
    }
  }

  // The sides: per segment, the polynomial in w whose roots are where the ray meets it.
  const double k1 = o.z * d.y - o.y * d.z, k2 = o.y * d.x - o.x * d.y, k3 = o.x * d.z - o.z * d.x;
  const double e1 = std::abs(o.z * d.y) + std::abs(o.y * d.z), e2 = std::abs(o.y * d.x) + std::abs(o.x * d.y),
               e3 = std::abs(o.x * d.z) + std::abs(o.z * d.x);
  const double dxz2 = d.x * d.x + d.z * d.z;
  if (conic || dxz2 > 0.0) {
    for (const CurveSegment& seg : curve->segments) {
      double c[4], c_error[4];
      for (int k = 0; k < 4; ++k) {
        const DVec2& a = seg.c[k];
        if (!conic) {  // d_z (f_x - o_x) - d_x (f_z - o_z)
          c[k] = d.z * a.x - d.x * a.y;
          c_error[k] = std::abs(d.z * a.x) + std::abs(d.x * a.y);
        } else {  // f_x k1 + f_z k2 + k3
          c[k] = a.x * k1 + a.y * k2;
          c_error[k] = std::abs(a.x) * e1 + std::abs(a.y) * e2 + std::abs(a.x * k1) + std::abs(a.y * k2);
        }
      }
      if (!conic) {
        c[0] -= d.z * o.x - d.x * o.z;
        c_error[0] += std::abs(d.z * o.x) + std::abs(d.x * o.z);
      } else {
        c[0] += k3;
        c_error[0] += e3 + std::abs(k3);
      }
      for (double& e : c_error) e *= 8.0 * eps;
      double w[kMaxPolyDegree];
      const int n = poly_roots(c, 3, 0.0, 1.0, w, c_error);
      // The coefficients' magnitudes bound the rounding of f's evaluation at any w in [0, 1]
      // (Horner over the coefficients).
      DVec2 fe(0.0);
      for (int k = 0; k < 4; ++k) fe += glm::abs(seg.c[k]);
      fe *= 8.0 * eps;
      for (int r = 0; r < n; ++r) {
        const DVec2 f = seg.at(w[r]), t = seg.tangent(w[r]);
        DVec2 side(t.y, -t.x);
        if (!(glm::dot(side, side) > 0.0)) side = DVec2(seg.end.y - seg.start.y, seg.start.x - seg.end.x);
        side *= seg.outward;
        if (!conic) {
          const double s = ((f.x - o.x) * d.x + (f.y - o.z) * d.z) / dxz2;
          const double y = o.y + s * d.y;
          if (!(y >= height1 && y <= height2) || !(s <= s_max)) continue;
          consider(s, DVec3(f.x, y, f.y), DVec3(side.x, 0.0, side.y),
                   DVec3(fe.x, 4.0 * eps * (std::abs(o.y) + std::abs(s * d.y)), fe.y));
        } else {
          // o + s d = y (f_x, 1, f_z): s from the better conditioned of the x and z equations.
          const double hx = d.x - f.x * d.y, hz = d.z - f.y * d.y;
          const double s = std::abs(hx) >= std::abs(hz) ? (f.x * o.y - o.x) / hx : (f.y * o.y - o.z) / hz;
          if (!std::isfinite(s)) continue;
          const double y = o.y + s * d.y;
          if (!(y >= height1 && y <= height2) || !(s <= s_max) || y == 0.0) continue;
          const DVec3 p(y * f.x, y, y * f.y);
          // The surface's normal: (f'_z, f'_x f_z - f_x f'_z, -f'_x), outward as the section's.
          const DVec3 nrm = (y > 0.0 ? 1.0 : -1.0) * seg.outward * DVec3(t.y, t.x * f.y - f.x * t.y, -t.x);
          const DVec3 err = 4.0 * eps * glm::abs(p) + std::abs(y) * DVec3(fe.x, 0.0, fe.y);
          consider(s, p, glm::dot(nrm, nrm) > 0.0 ? nrm : DVec3(side.x, 0.0, side.y), err);
        }
      }
    }
  }
  if (!best.found()) return false;
  best.write(boxed, ray, hit);
  return true;
}

}  // namespace ris
