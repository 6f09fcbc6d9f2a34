#pragma once
// Enclosed voids of a 3D object (Object::voids): free space the object
// encloses. A finger inside a void can never leave it (it would have to cross
// the object), so the object can never get away from that finger: the
// placement is caged at every dispersion, whatever the other fingers do (the
// 3D counterpart of geometry/holes.h). Voids are numbered 0, 1, ... in the
// order of Object::voids.
#include <vector>

#include "caging/geometry/object.h"

namespace caging {

/// True when p lies strictly inside the closed mesh (exact predicates).
[[nodiscard]] bool strictly_inside_mesh(const TriangleMesh& mesh, const Vec3& p);

/// The void whose closed region holds p (inside or on its boundary), or -1. Exact predicates.
[[nodiscard]] int void_containing(const std::vector<TriangleMesh>& voids, const Vec3& p);

/// Distance from p to the boundary of the void `region` (a closed mesh).
[[nodiscard]] double void_clearance(const TriangleMesh& region, const Vec3& p);

/// A solution of its own kind: every placement with one of `fingers` inside
/// the void is caged at every dispersion (the critical value is unbounded).
struct VoidCage {
  int void_index = 0;         ///< void number
  std::vector<int> fingers;   ///< the real fingers (from 1); each one alone in the void cages the object
  Vec3 point = Vec3::Zero();  ///< a representative finger position inside the void (user frame)
  double clearance = 0.0;     ///< its distance to the void's boundary
};

/// A point of void v and its clearance: among the void's volume centroid,
/// its vertices' mean, and the midpoints between the volume centroid and each
/// vertex and face centroid, the one strictly inside (exact predicate)
/// farthest from the boundary. Clearance 0 (and the void's first vertex)
/// when none is strictly inside: no finger fits.
[[nodiscard]] VoidCage void_representative(const std::vector<TriangleMesh>& voids, int v);

}  // namespace caging
