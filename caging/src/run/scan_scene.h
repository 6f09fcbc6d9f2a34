#pragma once
// Scans in a run (issue 16): defective or dense 3D meshes caged between the
// conservative bounds of scan_bounds, with the note that says so.
#include <string>

#include "caging/io/scene.h"
#include "caging/run/caging_run.h"

namespace caging::internal {

/// Whether the path names a 3D mesh file (.off, .obj, .stl).
[[nodiscard]] bool mesh_file(const std::string& path);

/// The mesh file read as a soup and caged between its scan bounds (budget
/// and tolerance from the request); `refusal` (may be empty: --repair) is
/// why it was not caged as it is. scene.simplification says what was done.
[[nodiscard]] Scene repaired_mesh_scene(const CageRequest& o, const std::string& refusal);

/// A clean 3D mesh at --tolerance, or with more triangles than --max-cells
/// (each triangle makes at least about one cell): its scan bounds instead.
/// Returns false (nothing done) otherwise.
bool bound_dense_mesh(Scene& scene, const CageRequest& o);

}  // namespace caging::internal
