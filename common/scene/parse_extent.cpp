// parse_extent: min_extent(OBJECT) and max_extent(OBJECT), the corners of the bounding box POV-Ray
// 3.7 keeps for a declared object (express.cpp; the boxes of shapes/*.cpp and csg.cpp), as single
// precision numbers as POV-Ray stores them:
// - sphere: centre -+ radius, moved with the sphere while it is translated, rotated or scaled
//   uniformly; from the first other transform on, that box's corners are transformed;
// - box, torus (|x|, |z| <= R + r, |y| <= r), cylinder and cone (the box [-1, 1]^2 x [d, 1] of
//   POV-Ray's canonical cone in its own frame, d = 0 for a cylinder): the corners transformed;
// - triangle: its vertices transformed; mesh: the corners of its vertices' box; plane: POV-Ray's huge box (+-1e10);
// - union and merge: the box around their members; intersection: the common part of the members'
//   boxes, an `inverse` member left out; difference: its first member's box; each transform of the
//   CSG (or of an `object` of it) then transforms that box's corners, one transform at a time;
// - text, which ris leaves out, has the empty box at the origin (with one warning).
// Other objects are refused: their boxes are POV-Ray's own approximations.
#include <algorithm>
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "common/scene/parser_impl.hpp"

namespace ris::sdl {

namespace {
constexpr double kBoundHuge = 2.0e10;  // POV-Ray's BOUND_HUGE

struct Box3 {
  DVec3 lo{kBoundHuge}, hi{-kBoundHuge};  // empty
  void add(const DVec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
};

// POV-Ray's Make_BBox: a corner and the lengths, each held in single precision.
Box3 stored(const DVec3& lo, const DVec3& hi) {
  Box3 b;
  for (int i = 0; i < 3; ++i) {
    const float l = static_cast<float>(lo[i]), len = static_cast<float>(hi[i] - lo[i]);
    b.lo[i] = l, b.hi[i] = static_cast<double>(l + len);
  }
  return b;
}

// The box around the eight corners of [lo, hi] under m (POV-Ray's Recompute_BBox).
Box3 transformed(const Box3& b, const DMat4& m) {
  Box3 r;
  for (int c = 0; c < 8; ++c) {
    const DVec3 p((c & 1) ? b.hi.x : b.lo.x, (c & 2) ? b.hi.y : b.lo.y, (c & 4) ? b.hi.z : b.lo.z);
    r.add(DVec3(m * glm::dvec4(p, 1.0)));
  }
  return stored(r.lo, r.hi);
}

// POV-Ray's Compute_Coordinate_Transform: z to the axis `up` (unit), scaled by (r, r, len), at origin.
DMat4 cone_frame(const DVec3& origin, DVec3 up, double radius, double length) {
  DVec3 axis;
  if (std::abs(up.z) > 1.0 - 1e-10) {
    axis = DVec3(1.0, 0.0, 0.0);
    up.z = up.z < 0.0 ? -1.0 : 1.0;
  } else {
    axis = DVec3(-up.y, up.x, 0.0);
  }
  const DMat4 scale = glm::scale(DMat4(1.0), DVec3(radius, radius, length));
  const DMat4 turn = glm::rotate(DMat4(1.0), std::acos(up.z), glm::normalize(axis));
  return glm::translate(DMat4(1.0), origin) * turn * scale;
}

struct Step {
  DMat4 m;
  bool similarity;  // translate, rotate or a uniform scale: a sphere stays a sphere
};

class Extent {
 public:
  explicit Extent(Parser& p, const SourcePos& at) : p_(p), at_(at) {}

  Box3 of(const Node& n, const std::vector<Step>& outer) {
    if (uses_clock(n.transforms) || (n.center && n.center->uses_clock) || (n.radius && n.radius->uses_clock))
      p_.fail(at_, "min_extent and max_extent of an object that moves with clock are outside the ris subset");
    std::vector<Step> steps;
    for (const TransformOp& op : n.transforms) {
      const DMat4 m = transform_matrix(op, 0.0);
      bool similar = op.kind == TransformOp::Kind::Translate || op.kind == TransformOp::Kind::Rotate;
      if (op.kind == TransformOp::Kind::Scale) similar = m[0][0] == m[1][1] && m[1][1] == m[2][2];
      steps.push_back({m, similar});
    }
    steps.insert(steps.end(), outer.begin(), outer.end());
    DMat4 all(1.0);
    for (const Step& s : steps) all = s.m * all;
    switch (n.kind) {
      case Node::Kind::Sphere: {
        const Value cv = evaluate(*n.center, 0.0).promoted(3);
        DVec3 c(cv[0], cv[1], cv[2]);
        double r = evaluate(*n.radius, 0.0)[0];
        size_t i = 0;
        for (; i < steps.size() && steps[i].similarity; ++i) {
          c = DVec3(steps[i].m * glm::dvec4(c, 1.0));
          r *= std::cbrt(std::abs(glm::determinant(glm::dmat3(steps[i].m))));
        }
        const Box3 b = stored(c - DVec3(r), c + DVec3(r));
        if (i == steps.size()) return b;
        DMat4 rest(1.0);
        for (; i < steps.size(); ++i) rest = steps[i].m * rest;
        return transformed(b, rest);
      }
      case Node::Kind::Box: return transformed(stored(glm::min(n.points[0], n.points[1]), glm::max(n.points[0], n.points[1])), all);
      case Node::Kind::Torus: {
        const double R = n.a + n.b;
        return transformed(stored(DVec3(-R, -n.b, -R), DVec3(R, n.b, R)), all);
      }
      case Node::Kind::Cone: return cone(n, all);
      case Node::Kind::Plane: return stored(DVec3(-kBoundHuge / 2), DVec3(kBoundHuge / 2));
      case Node::Kind::Triangle:
      case Node::Kind::SmoothTriangle:
      case Node::Kind::Mesh: {
        if (n.kind == Node::Kind::Mesh && n.keyword != "mesh" && n.keyword != "mesh2") refuse(n);
        Box3 b;
        const bool mesh = n.kind == Node::Kind::Mesh;  // a mesh transforms its box, a triangle its vertices
        for (const DVec3& v : n.points) b.add(mesh ? v : DVec3(all * glm::dvec4(v, 1.0)));
        return mesh ? transformed(stored(b.lo, b.hi), all) : stored(b.lo, b.hi);
      }
      case Node::Kind::Reference: return of(*n.children.at(0), steps);
      case Node::Kind::Union:
      case Node::Kind::Merge:
      case Node::Kind::Intersection:
      case Node::Kind::Difference: {
        if (n.keyword == "text") {
          p_.warn_once("text extent", at_, "min_extent and max_extent of a text object (left out): <0, 0, 0>");
          return stored(DVec3(0.0), DVec3(0.0));
        }
        // The members' boxes as they were made; a transform of the CSG then moves that box alone.
        const bool common = n.kind == Node::Kind::Intersection || n.kind == Node::Kind::Difference;
        Box3 b = common ? Box3{DVec3(-kBoundHuge / 2), DVec3(kBoundHuge / 2)} : Box3{};
        for (size_t i = 0; i < n.children.size(); ++i) {
          if (common && (n.children[i]->inverse || (n.kind == Node::Kind::Difference && i > 0))) continue;
          const Box3 e = of(*n.children[i], {});
          b.lo = common ? glm::max(b.lo, e.lo) : glm::min(b.lo, e.lo);
          b.hi = common ? glm::min(b.hi, e.hi) : glm::max(b.hi, e.hi);
        }
        for (const Step& s : steps) b = transformed(b, s.m);
        return b;
      }
      default: refuse(n);
    }
  }

 private:
  [[noreturn]] void refuse(const Node& n) const {
    p_.fail(at_, "min_extent and max_extent of a " + n.keyword + " are outside the ris subset "
                 "(sphere, box, cylinder, cone, torus, plane, triangles, meshes and CSG of them)");
  }

  // POV-Ray's Compute_Cone_Data and Compute_Cylinder_Data: the canonical cone's frame, then its box.
  Box3 cone(const Node& n, const DMat4& all) const {
    // POV-Ray's cylinder reads its cap point as the cone's base and its base point as the apex.
    const bool cylinder_keyword = n.keyword == "cylinder";
    DVec3 base = n.points[cylinder_keyword ? 1 : 0], apex = n.points[cylinder_keyword ? 0 : 1];
    double base_r = n.a, apex_r = n.b;
    const double len = glm::length(apex - base);
    DVec3 axis = (apex - base) / len;
    auto cylinder = [&] { return transformed(stored(DVec3(-1, -1, 0), DVec3(1, 1, 1)), all * cone_frame(base, axis, apex_r, len)); };
    if (std::abs(apex_r - base_r) < 1e-10) return cylinder();
    if (apex_r < base_r) std::swap(base, apex), std::swap(base_r, apex_r), axis = -axis;
    const double t = base_r * len / (apex_r - base_r);
    const DVec3 origin = base - axis * t;
    const double tlen = t + len;
    if ((apex_r - base_r) * len / tlen < 1e-10) return cylinder();
    return transformed(stored(DVec3(-1, -1, t / tlen), DVec3(1, 1, 1)), all * cone_frame(origin, axis, apex_r, tlen));
  }

  Parser& p_;
  SourcePos at_;
};
}  // namespace

ExprPtr Parser::parse_extent(const Token& tok) {
  expect_punct("(", ("after " + tok.text).c_str());
  const Symbol* s = take_symbol_of(Symbol::Kind::Object);
  if (!s) fail_here(tok.text + " needs a declared object, found " + describe(peek()));
  expect_punct(")", ("to close " + tok.text + "(").c_str());
  if (!s->node->unsupported.empty()) fail(tok.pos, "min_extent and max_extent: " + s->node->unsupported);
  const Box3 b = Extent(*this, tok.pos).of(*s->node, {});
  const DVec3 v = tok.text == "min_extent" ? b.lo : b.hi;
  return make_constant(Value{3, {v.x, v.y, v.z, 0.0, 0.0}}, tok.pos);
}

}  // namespace ris::sdl
