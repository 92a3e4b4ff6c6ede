// tessellate: static boxes and convex polygons as world-space triangles, so that they take the
// BVH's fast triangle path (common/bvh/bvh.hpp) instead of a per-ray object-space transform.
//
// The triangles describe the same surface as the analytic shape to float rounding: box corners
// are transformed once each, in double, and rounded once, so the faces that meet at an edge share
// its two vertices bit for bit and the watertight test (common/shapes/triangle.hpp) lets no ray
// slip between them; a polygon is fanned only when its outline is one simple, strictly convex,
// planar loop (checked in double with bounds on its own rounding), else it stays analytic.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "common/math.hpp"
#include "common/shapes/box.hpp"
#include "common/shapes/triangle.hpp"

namespace ris {

// The twelve triangles of a box placed by to_world (an affine map, identity for a world-space
// box), two per face in the order -x, +x, -y, +y, -z, +z (triangle k lies on the face normal to
// axis k / 4), each wound so that its normal points out of the box under any affine map, mirrors
// included. Both triangles of a face share the face's diagonal.
std::array<Triangle, 12> box_triangles(const Box& box, const glm::dmat4& to_world);

// The fan (p0, p_i, p_i+1) of one outline (without its repeated closing point) when the outline is
// a simple, strictly convex, planar loop whose winding gives `normal` (pointing to the same side);
// nullopt otherwise: fewer than 3 points, a repeated or collinear vertex, a reflex vertex, a loop
// that winds more than once (a star), points off the plane beyond the rounding of their
// coordinates, or a fan triangle whose float winding normal is degenerate or turned away.
std::optional<std::vector<Triangle>> convex_fan(const std::vector<Vec3>& outline,
                                                const Vec3& normal);

}  // namespace ris
