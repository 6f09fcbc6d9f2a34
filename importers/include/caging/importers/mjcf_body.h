#pragma once
// A body of a MuJoCo model as the object to cage: the model is loaded by
// MuJoCo itself (so every MJCF feature MuJoCo accepts is accepted: includes,
// defaults, mesh files, frames), and the body's collision geoms, in the
// body's frame, are united into one rigid object.
#include <string>
#include <vector>

#include "caging/geometry/object.h"
#include "caging/geometry/shape_bounds.h"

namespace caging {

struct MjcfBodyOptions {
  /// Sides of the polygons and subdivisions of the polyhedra that stand for
  /// curved geoms (spheres, capsules, cylinders, ellipsoids).
  int sides = 16;
  int sphere_subdivisions = 1;
};

/// The object of one MJCF body. Boxes and meshes are exact; a curved geom
/// becomes an inscribed polytope (in the inner bound P-, surely occupied) and
/// a circumscribed one (in the outer bound P+, containing it), so cages
/// computed between the bounds hold for the real geoms.
struct MjcfBody {
  std::string name;
  int geoms = 0;                ///< collision geoms used
  bool exact = true;            ///< no curved geom: bounds.inner == bounds.outer
  ShapeBounds bounds;           ///< the object (exact) or its inner and outer bounds
  std::vector<std::string> notes;
};

/// Loads `path` with MuJoCo and returns body `body`. Throws InputError (one
/// line: the file, MuJoCo's own message or what is missing) when the model
/// does not load, has no such body, or the body has no collision geom, or a
/// geom cannot be an object (plane, height field).
[[nodiscard]] MjcfBody load_mjcf_body(const std::string& path, const std::string& body,
                                      const MjcfBodyOptions& options = {});

/// True for a file name MuJoCo's loader is meant for (.xml, .mjcf).
[[nodiscard]] bool is_mjcf_file(const std::string& path);

}  // namespace caging
