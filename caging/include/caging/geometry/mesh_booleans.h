#pragma once
// Exact Boolean operations: convex hulls and unions of closed triangle meshes,
// unions of polygons (CGAL, exact constructions), for the shape bounds, the
// pieces of an object and the importers (MuJoCo geoms).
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

/// A rounded union made valid again: vertices within `tolerance` merged (the
/// triangles of the edges that collapse dropped) and flattened triangles
/// collapsed (CGAL's remove_degenerate_faces), so the surface stays closed.
/// Throws std::runtime_error when it does not.
[[nodiscard]] TriangleMesh close_rounded_mesh(const TriangleMesh& mesh, double tolerance);

/// The union of simple polygons that may overlap (exact, CGAL's Boolean set
/// operations), rounded to doubles: its outlines (counter-clockwise, disjoint)
/// and the holes it encloses.
struct PolygonUnion {
  std::vector<std::vector<Vec2>> outlines;
  std::vector<std::vector<Vec2>> holes;
};
[[nodiscard]] PolygonUnion union_of_polygons(const std::vector<std::vector<Vec2>>& polygons);

}  // namespace caging::internal
