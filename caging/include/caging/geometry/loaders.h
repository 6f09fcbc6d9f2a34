#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "caging/geometry/object.h"

namespace caging {

/// Limits checked before anything is allocated (RELIABILITY.md, "absurd sizes").
inline constexpr std::uintmax_t kMaxInputFileBytes = 256ull << 20;  ///< 256 MiB
inline constexpr std::size_t kMaxInputVertices = 1'000'000;
inline constexpr std::size_t kMaxInputFaces = 1'000'000;           ///< triangles after fan triangulation
inline constexpr double kMaxAbsCoordinate = 1e12;
inline constexpr double kMinBoundingBoxExtent = 1e-9;              ///< bounding-box diagonal
inline constexpr double kMergeRelativeTolerance = 1e-12;          ///< times the bounding-box diagonal

/// Reads a whole input file after checking that it exists, is a regular file
/// (not a directory, FIFO or device), is not empty and is within
/// kMaxInputFileBytes. Throws InputError naming the file and the problem.
[[nodiscard]] std::string read_input_file(const std::string& path);

/// Parses the JSON text of an input file (object, scene). Throws InputError
/// naming the source and the line and column for malformed JSON, a key that
/// appears twice in one object, nesting deeper than 16 levels, more values
/// than an object file can need, and numbers that overflow a double.
[[nodiscard]] nlohmann::json parse_input_json(const std::string& text, const std::string& source);

/// Loads and validates an object file. The format is chosen by extension:
/// .json (2D polygon file of DESIGN.md), .off, .obj, .stl (ASCII or binary).
/// Throws InputError with file, problem and position on any bad input.
[[nodiscard]] Object load_object(const std::string& path);

/// A 3D mesh file read as a triangle soup: the parsers' syntax, index and
/// size checks, but no validate_mesh (self-intersections, holes, non-manifold
/// edges, duplicated or flipped faces are kept as they are, for scan_bounds).
/// Throws InputError for a 2D file and for what the parsers refuse.
[[nodiscard]] Object load_mesh_soup(const std::string& path);

/// Parses and validates 2D polygon JSON text ({"dimension": 2, "polygons": [...]}).
[[nodiscard]] Object parse_polygon_json(const std::string& text, const std::string& source);

/// Parsers for mesh text/bytes; each validates through validate_mesh.
[[nodiscard]] Object parse_off(const std::string& text, const std::string& source);
[[nodiscard]] Object parse_obj(const std::string& text, const std::string& source);
[[nodiscard]] Object parse_stl(const std::string& bytes, const std::string& source);

/// Validates and repairs polygons in place (orientation, repeated vertices);
/// throws InputError on what cannot be repaired. Used by every 2D path.
void validate_polygons(Object& object);

/// Validates and repairs a mesh in place (orientation, duplicate vertices);
/// throws InputError on what cannot be repaired. Used by every 3D path.
void validate_mesh(Object& object);

/// Where the triangles of a parsed mesh came from, so that validate_mesh can
/// name faces and vertices the way the file does. Filled by the mesh parsers;
/// validate_mesh(Object&) uses the defaults (0-based triangle and vertex numbers).
struct MeshSourceInfo {
  std::vector<long long> triangle_face;   ///< file face number of each triangle (empty: identity)
  std::vector<long long> face_position;   ///< per file face: its line or byte offset (may be empty)
  std::string position_word = "line";     ///< "line" or "byte offset"
  std::string face_word = "face";         ///< "face" or "facet"
  int vertex_base = 0;                    ///< 1 for OBJ: vertex numbers as written in the file
  bool vertices_by_position = false;      ///< STL: corners share vertices by equal position, not a repair
};

/// validate_mesh with the parser's provenance (face numbers, lines, offsets).
void validate_mesh(Object& object, const MeshSourceInfo& info);

}  // namespace caging
