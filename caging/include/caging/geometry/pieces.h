#pragma once
// A rigid object given as several closed pieces (the overlapping convex hulls
// of a collision model as OBJ 'o' groups, several mesh files, a scene's list
// of pieces) is the union of its pieces. Overlap, contact and nesting between
// pieces are not errors; a defect inside one piece still is.
#include <array>
#include <string>
#include <vector>

#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"

namespace caging {

/// One piece of a mesh file: its triangles (indices into the file's whole
/// vertex array, so messages name vertices as the file does) and their origin.
struct MeshPiece {
  std::string name;                  ///< "'o hull_1' (line 4)", or a file name
  std::vector<std::array<int, 3>> triangles;
  MeshSourceInfo info;               ///< triangle_face per triangle, as in the file
};

/// Validates each piece on its own (a defect inside a piece gets the message
/// it would get as a file of its own) and returns their union: the exact
/// union by corefinement, rounded to doubles and validated again, with a note
/// that says how many pieces were united and what came out. `vertices` are the
/// file's vertices. Throws InputError naming `source` and the piece.
[[nodiscard]] Object unite_mesh_pieces(const std::vector<Vec3>& vertices, const std::vector<MeshPiece>& pieces,
                                       const std::string& source, const std::string& piece_kind);

/// The pieces as one object: side by side when they are disjoint (exactly as
/// one file holding them would load), else their union (unite_mesh_pieces).
[[nodiscard]] Object join_mesh_pieces(const std::vector<Vec3>& vertices, const std::vector<MeshPiece>& pieces,
                                      const std::string& source, const std::string& piece_kind);

/// True when every edge of the triangles is used exactly twice (by index): the
/// triangles can be a closed solid on their own. Groups of a file that are not
/// (material groups of one surface) are not pieces.
[[nodiscard]] bool closed_by_index(const std::vector<std::array<int, 3>>& triangles);

/// Loads several object files of one rigid object and returns their union
/// (3D meshes: exact union; 2D polygon files: their polygons together, which
/// must then be disjoint). One file: load_object. Throws InputError.
[[nodiscard]] Object load_object_pieces(const std::vector<std::string>& paths);

}  // namespace caging
