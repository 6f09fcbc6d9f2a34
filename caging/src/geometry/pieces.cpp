#include "caging/geometry/pieces.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <Eigen/Geometry>

#include "caging/support/error.h"
#include "caging/support/progress.h"
#include "support/text.h"
#include "caging/geometry/mesh_booleans.h"

namespace caging {
namespace {

// The piece as a mesh of its own, with only the vertices it uses.
TriangleMesh compact_mesh(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles) {
  TriangleMesh mesh;
  std::vector<int> index(vertices.size(), -1);
  for (const auto& t : triangles) {
    std::array<int, 3> out{};
    for (int k = 0; k < 3; ++k) {
      int& i = index[static_cast<std::size_t>(t[k])];
      if (i < 0) {
        i = static_cast<int>(mesh.vertices.size());
        mesh.vertices.push_back(vertices[static_cast<std::size_t>(t[k])]);
      }
      out[k] = i;
    }
    mesh.triangles.push_back(out);
  }
  return mesh;
}

// Repairs made on a piece are said with its name; every piece keeps the
// whole file's vertex array, so "unreferenced vertices" says nothing of it.
void keep_piece_notes(const Object& piece, const std::string& name, std::vector<std::string>& notes) {
  for (const auto& note : piece.notes)
    if (note.rfind("ignored ", 0) != 0) notes.push_back(name + ": " + note);
}

// Vertices closer than the loaders' merge tolerance are one, as the validator
// would merge them, but here the surface is kept closed while they merge.
TriangleMesh close_rounded(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  try {
    return internal::close_rounded_mesh(mesh, kMergeRelativeTolerance * box.diagonal().norm());
  } catch (const std::runtime_error&) {
    return mesh;  // the validator then says what is wrong
  }
}

}  // namespace

bool closed_by_index(const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::pair<int, int>> edges;
  edges.reserve(triangles.size() * 3);
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) return false;
    i = j;
  }
  return !edges.empty();
}

Object unite_mesh_pieces(const std::vector<Vec3>& vertices, const std::vector<MeshPiece>& pieces,
                         const std::string& source, const std::string& piece_kind) {
  const ProgressStage progress("uniting " + std::to_string(pieces.size()) + " mesh pieces");
  std::vector<TriangleMesh> valid;
  std::vector<std::string> notes;
  valid.reserve(pieces.size());
  for (const auto& piece : pieces) {
    Object object;
    object.dimension = 3;
    object.source = source;
    object.mesh.vertices = vertices;
    object.mesh.triangles = piece.triangles;
    try {
      validate_mesh(object, piece.info);
    } catch (const InputError& e) {
      // The message names the file; say which piece of it.
      std::string what = e.what();
      const std::string prefix = source + ": ";
      if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
      throw InputError(input_message(source, piece_kind + " " + piece.name + ": " + what), e.kind());
    }
    keep_piece_notes(object, piece_kind + " " + piece.name, notes);
    valid.push_back(compact_mesh(object.mesh.vertices, object.mesh.triangles));
  }
  std::size_t input_triangles = 0;
  for (const auto& m : valid) input_triangles += m.triangles.size();
  Object united;
  united.dimension = 3;
  united.source = source;
  try {
    united.mesh = internal::union_of_meshes(valid);
  } catch (const std::runtime_error&) {
    throw_mesh_defect(source, "the union of the " + plural(pieces.size(), piece_kind, piece_kind + "s") +
                                  " is not a closed manifold surface (pieces that touch only along an edge or in a "
                                  "point?); give it as one mesh");
  }
  try {
    Object checked = united;
    validate_mesh(checked);
    united = std::move(checked);
  } catch (const InputError&) {
    // Rounding the exact union made slivers (a sphere's polytope crossing a
    // box): merge and collapse them as one repair, then judge again.
    united.mesh = close_rounded(united.mesh);
    validate_mesh(united);
  }
  notes.push_back("the " + plural(pieces.size(), piece_kind, piece_kind + "s") + " (" +
                  plural(input_triangles, "triangle", "triangles") +
                  ") overlap or touch: the object is their exact union (" +
                  plural(united.mesh.vertices.size(), "vertex", "vertices") + ", " +
                  plural(united.mesh.triangles.size(), "triangle", "triangles") + ")");
  for (auto& n : united.notes) notes.push_back(std::move(n));
  united.notes = std::move(notes);
  return united;
}

Object load_object_pieces(const std::vector<std::string>& paths) {
  if (paths.empty()) throw InputError("no object file given");
  if (paths.size() == 1) return load_object(paths.front());
  std::vector<Object> objects;
  objects.reserve(paths.size());
  for (const auto& p : paths) objects.push_back(load_object(p));
  const std::string source = paths.front() + " (+" + plural(paths.size() - 1, "more file", "more files") + ")";
  for (std::size_t i = 1; i < objects.size(); ++i)
    if (objects[i].dimension != objects[0].dimension)
      throw_input_error(paths[i], "is " + std::to_string(objects[i].dimension) + "D, but " + paths[0] + " is " +
                                      std::to_string(objects[0].dimension) + "D: the pieces of an object share one "
                                      "dimension");
  Object together;
  together.dimension = objects[0].dimension;
  together.source = source;
  for (const auto& o : objects)
    for (const auto& n : o.notes) together.notes.push_back(o.source + ": " + n);
  if (together.dimension == 2) {
    for (const auto& o : objects) {  // every ring, holes and islands too: the nesting is judged again
      together.polygons.insert(together.polygons.end(), o.polygons.begin(), o.polygons.end());
      for (const auto& ring : o.nested) together.polygons.push_back(ring.points);
    }
    validate_polygons(together);
    return together;
  }
  std::vector<Vec3> vertices;
  std::vector<MeshPiece> pieces;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    MeshPiece piece;
    piece.name = paths[i];
    const int base = static_cast<int>(vertices.size());
    vertices.insert(vertices.end(), objects[i].mesh.vertices.begin(), objects[i].mesh.vertices.end());
    for (auto t : objects[i].mesh.triangles) piece.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    pieces.push_back(std::move(piece));
  }
  Object joined = join_mesh_pieces(vertices, pieces, source, "file");
  together.notes.insert(together.notes.end(), joined.notes.begin(), joined.notes.end());
  joined.notes = std::move(together.notes);
  return joined;
}

Object join_mesh_pieces(const std::vector<Vec3>& vertices, const std::vector<MeshPiece>& pieces,
                        const std::string& source, const std::string& piece_kind) {
  // Disjoint pieces: the meshes side by side, exactly as one file would give them.
  Object side_by_side;
  side_by_side.dimension = 3;
  side_by_side.source = source;
  side_by_side.mesh.vertices = vertices;
  for (const auto& piece : pieces)
    side_by_side.mesh.triangles.insert(side_by_side.mesh.triangles.end(), piece.triangles.begin(),
                                       piece.triangles.end());
  try {
    validate_mesh(side_by_side);
    return side_by_side;
  } catch (const InputError&) {
  }
  return unite_mesh_pieces(vertices, pieces, source, piece_kind);
}

}  // namespace caging
