// csg: POV-Ray's intersection, difference and merge, by clipping each operand's surface (POV-Ray
// 3.7's own method, csg.cpp): a surface point of one operand belongs to the result when it lies
// inside (or outside) the other operands, by their inside tests. So
//   intersection { A B }  keeps A's surface inside B and B's inside A;
//   difference { A B }    keeps A's surface outside B and B's inside A, B's normal reversed;
//   merge { A B }         keeps A's surface outside B and B's outside A (a union without the
//                         surfaces inside it).
// Every leaf surface stays a primitive of its own (its material, its bounds cut by the region it
// must lie in), and a hit the clip rejects continues along the ray to the leaf's next hit. Only
// solids have an inside: sphere, box, cone/cylinder, torus, quartic, prism, lathe, plane (the half-space behind its normal) and
// CSG of them, each possibly `inverse`; a mesh, triangle, disc or polygon cannot be an operand
// whose inside is asked (the loader refuses it, FILE:LINE:COL).
#pragma once

#include <memory>
#include <vector>

#include "common/math.hpp"
#include "common/shapes/bounds.hpp"
#include "common/shapes/box.hpp"
#include "common/shapes/cone.hpp"
#include "common/shapes/lathe.hpp"
#include "common/shapes/plane.hpp"
#include "common/shapes/sphere.hpp"
#include "common/shapes/prism.hpp"
#include "common/shapes/quartic.hpp"
#include "common/shapes/torus.hpp"

namespace ris {

// A region of space for inside tests: a leaf solid in its own space (world_to_object maps a world
// point there), or the union, intersection or difference (first minus the rest) of children.
struct Solid {
  enum class Kind { Sphere, Box, Cone, Plane, Torus, Quartic, Prism, Lathe, Union, Intersection, Difference };
  Kind kind = Kind::Intersection;
  bool inverse = false;  // the complement
  glm::dmat4 world_to_object{1.0};
  glm::dmat4 object_to_world{1.0};
  Sphere sphere;
  Box box;
  Cone cone;
  Plane plane;
  Torus torus;
  Quartic quartic;
  Prism prism;
  Lathe lathe;
  std::vector<Solid> children;

  // Whether the world point p is inside (the boundary counts as inside, as in POV-Ray).
  bool inside(const DVec3& p) const;
  // A world box that holds every point inside, or an infinite box when unbounded (a plane, an
  // inverse, a union with an unbounded child).
  Aabb bounds() const;
};

// What one leaf surface of a CSG keeps: its points inside `region`; `flip` reverses its normal
// (a subtracted operand, or an inverse leaf, faces the other way).
struct Clip {
  Solid region;
  bool flip = false;
};

}  // namespace ris
