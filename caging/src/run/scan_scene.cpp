// Scans in a run: the soup path of --repair and automatic repair, and the
// cell budget of dense clean meshes (scan_bounds does the geometry).
#include "run/scan_scene.h"

#include <algorithm>
#include <cctype>
#include <cstdio>

#include "caging/bounds/scan_bounds.h"
#include "caging/geometry/loaders.h"
#include "caging/support/error.h"

namespace caging::internal {
namespace {

std::string scan_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", v);
  return text;
}

ScanBoundsOptions scan_options(const CageRequest& o) {
  if (o.max_cells <= 0) throw InputError("--max-cells: must be a whole number > 0, got " + std::to_string(o.max_cells));
  ScanBoundsOptions options;
  options.max_cells = o.max_cells;
  options.tolerance = o.tolerance;
  options.box_half_width = o.box;
  return options;
}

// "note: FILE: REASON: caged between conservative bounds: ..."
std::string scan_note(const std::string& path, const std::string& reason, const ScanBounds& b, int max_cells) {
  std::string note = "note: " + path + ": " + reason + ": caged between conservative bounds: outer P+ = alpha wrap (" +
                     std::to_string(b.bounds.outer.mesh.triangles.size()) + " triangles, alpha " +
                     scan_number(b.alpha) + ", offset " + scan_number(b.offset) + ", within " +
                     scan_number(b.outer_distance) + " of the input), inner P- = " + b.inner_construction + " (" +
                     std::to_string(b.bounds.inner.mesh.triangles.size()) + " triangles, voxel " +
                     scan_number(b.voxel) +
                     (b.clearance > 0.0 ? ", clearance " + scan_number(b.clearance) : std::string()) + ", every input vertex within " + scan_number(b.inner_distance) +
                     " of it), " + std::to_string(b.cells) + " cells (--max-cells " + std::to_string(max_cells) + ")";
  if (!b.repairs.empty()) {
    note += "; repairs:";
    for (std::size_t k = 0; k < b.repairs.size(); ++k) note += (k ? ", " : " ") + b.repairs[k];
  }
  return note;
}

}  // namespace

bool mesh_file(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return false;
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".off" || ext == ".obj" || ext == ".stl";
}

Scene repaired_mesh_scene(const CageRequest& o, const std::string& refusal) {
  const ScanBoundsOptions options = scan_options(o);
  const Object soup = load_mesh_soup(o.object);
  const ScanBounds b = scan_bounds(soup.mesh, o.object, options);
  Scene scene;
  scene.object_path = o.object;
  scene.bounds = b.bounds;
  scene.object = b.bounds.inner;
  std::string why = refusal;
  if (why.rfind(o.object + ": ", 0) == 0) why = why.substr(o.object.size() + 2);
  std::string reason = refusal.empty() ? "--repair" : "refused as it is (" + why + "), so repaired";
  if (o.tolerance > 0.0) reason += ", --tolerance " + scan_number(o.tolerance);
  scene.simplification = scan_note(o.object, reason, b, o.max_cells);
  return scene;
}

bool bound_dense_mesh(Scene& scene, const CageRequest& o) {
  if (scene.object.dimension != 3 || scene.bounds) return false;
  const ScanBoundsOptions options = scan_options(o);
  const auto triangles = scene.object.mesh.triangles.size();
  const bool dense = triangles > static_cast<std::size_t>(o.max_cells);
  if (!(o.tolerance > 0.0) && !dense) return false;
  const ScanBounds b = scan_bounds(scene.object.mesh, scene.object_path, options);
  const std::string reason = o.tolerance > 0.0 ? "--tolerance " + scan_number(o.tolerance)
                                               : std::to_string(triangles) + " triangles (at least about as many cells), "
                                                 "more than --max-cells " + std::to_string(o.max_cells);
  scene.simplification = scan_note(scene.object_path, reason, b, o.max_cells);
  scene.bounds = b.bounds;
  scene.object = b.bounds.inner;
  return true;
}

}  // namespace caging::internal
