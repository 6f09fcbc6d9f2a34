#pragma once
// Exact mesh operations used by the 3D shape bounds (chapter V): convex hulls
// and unions of closed triangle meshes (CGAL, exact constructions).
#include <vector>

#include "caging/geometry/object.h"

namespace caging::internal {

/// Convex hull of points as a closed outward triangle mesh (exact predicates;
/// the hull's vertices are input points). Throws InputError when the points
/// are coplanar (no volume); `what` names them in the message.
[[nodiscard]] TriangleMesh convex_hull_mesh(const std::vector<Vec3>& points, const std::string& what);

/// Union of closed, outward, non-self-intersecting meshes (exact
/// corefinement, balanced pairwise), rounded to doubles at the end. Throws
/// std::runtime_error when CGAL cannot build a manifold union.
[[nodiscard]] TriangleMesh union_of_meshes(const std::vector<TriangleMesh>& meshes);

}  // namespace caging::internal
