#pragma once
// Holes of a 2D object (odd-level nested rings, object.h). A finger inside a
// hole can never leave it (it would have to cross the object), so the object
// can never get away from that finger: the placement is caged at every
// dispersion, whatever the other fingers do. Holes are numbered 0, 1, ... in
// the order of Object::nested.
#include <array>
#include <vector>

#include "caging/geometry/object.h"

namespace caging {

/// Indices into `nested` of the holes (odd levels), in hole order.
[[nodiscard]] std::vector<int> hole_rings(const std::vector<NestedRing>& nested);

/// The hole whose closed free region holds p (inside or on its ring, not in
/// the interior of one of its islands), or -1. Exact predicates.
[[nodiscard]] int hole_containing(const std::vector<NestedRing>& nested, const Vec2& p);

/// True when p lies strictly inside the simple ring (exact predicate).
[[nodiscard]] bool strictly_inside_ring(const std::vector<Vec2>& ring, const Vec2& p);

/// Distance from p to the boundary of hole h's free region (its ring and its islands).
[[nodiscard]] double hole_clearance(const std::vector<NestedRing>& nested, int hole, const Vec2& p);

/// A solution of its own kind: every placement with one of `fingers` inside
/// the hole is caged at every dispersion (the critical value is unbounded).
struct HoleCage {
  int hole = 0;               ///< hole number
  int file_polygon = -1;      ///< the hole's polygon number in the file (-1: made by a union of pieces)
  std::vector<int> fingers;   ///< the real fingers (from 1); each one alone in the hole cages the object
  Vec2 point = Vec2::Zero();  ///< a representative finger position inside the hole (user frame)
  double clearance = 0.0;     ///< its distance to the hole's boundary
};

/// A point of hole h's free region and its clearance: among the centroids of
/// a constrained triangulation of the region (the hole minus its islands),
/// the one farthest from the boundary (of the largest triangles), checked to
/// lie strictly inside with exact predicates. Clearance 0 (and the hole's
/// first vertex) when no candidate is strictly inside: no finger fits.
[[nodiscard]] HoleCage hole_representative(const std::vector<NestedRing>& nested, int hole);

/// A triangulation of the object's solid: its outlines minus their holes,
/// plus the islands in the holes, and so on by level (the physics needs convex
/// pieces of an object with holes). Triangles counter-clockwise, indexing
/// `vertices`; a constrained Delaunay triangulation of every ring (exact
/// predicates), faces kept by the parity of the rings around them.
struct SolidTriangulation {
  std::vector<Vec2> vertices;
  std::vector<std::array<int, 3>> triangles;
};
[[nodiscard]] SolidTriangulation solid_triangulation(const Object& object);

}  // namespace caging
