#pragma once
#include <optional>
#include <string>
#include <vector>

#include "caging/geometry/object.h"

namespace caging {

/// An object known only up to bounds (thesis chapter V): the actual shape P
/// satisfies inner ⊆ P ⊆ outer. The inner bound P- is certainly occupied;
/// nothing lies outside the outer bound P+. Both are validated objects of the
/// same dimension; with inner == outer the object is known exactly.
struct ShapeBounds {
  Object inner;
  Object outer;
};

/// Exact test that the closed region of `inner` lies in the closed region of
/// `outer` (2D polygons; CGAL exact constructions). Returns empty when it does,
/// otherwise where it does not: "polygon 0 edge 3 of the inner bound leaves
/// the outer bound at (x, y)" (a point of the inner bound outside the outer).
[[nodiscard]] std::optional<std::string> polygon_containment_problem(const std::vector<std::vector<Vec2>>& inner,
                                                                     const std::vector<std::vector<Vec2>>& outer,
                                                                     const std::string& inner_name = "inner bound",
                                                                     const std::string& outer_name = "outer bound");

/// Exact test that the closed region of the mesh `inner` lies in the closed
/// region of `outer` (validated closed meshes; CGAL exact constructions: the
/// inner surface is split where it meets the outer one and each piece is
/// classified by its centroid). Empty when it does, otherwise "vertex 4
/// (x, y, z) of the inner bound lies outside the outer bound" or "triangle 7
/// of the inner bound leaves the outer bound at (x, y, z)".
[[nodiscard]] std::optional<std::string> mesh_containment_problem(const TriangleMesh& inner,
                                                                  const TriangleMesh& outer,
                                                                  const std::string& inner_name = "inner bound",
                                                                  const std::string& outer_name = "outer bound");

/// Exact test that two nested closed meshes touch only where a tetrahedral
/// mesh of the space between them can follow both: in shared vertices, shared
/// edges and identical triangles (TetGen refuses the rest as self-intersecting
/// input). Empty when they do, otherwise "triangle 3 of the inner bound meets
/// triangle 5 of the outer bound at (x, y, z) (...)".
[[nodiscard]] std::optional<std::string> mesh_contact_problem(const TriangleMesh& inner, const TriangleMesh& outer,
                                                              const std::string& inner_name = "inner bound",
                                                              const std::string& outer_name = "outer bound");

/// Checks a pair of bounds (2D polygons or 3D meshes): inner inside outer,
/// exactly. Throws InputError naming the files and where the inner bound
/// leaves the outer one.
void validate_shape_bounds(const ShapeBounds& bounds);

/// Loads and validates both files (any object format of load_object).
[[nodiscard]] ShapeBounds load_shape_bounds(const std::string& inner_path, const std::string& outer_path);

}  // namespace caging
