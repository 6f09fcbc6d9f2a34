#pragma once
// The silhouette of a 3D object lying on a table: its exact projection onto
// the plane orthogonal to an axis, a 2D object with holes (object.h).
#include "caging/geometry/object.h"

namespace caging {

/// The projection of a closed mesh along `axis` ('x', 'y' or 'z') onto the
/// plane of the other two coordinates (x: (y, z); y: (z, x); z: (x, y), so
/// the plane is seen from the axis's positive side): the exact union of its
/// projected triangles (CGAL Boolean set operations; triangles seen edge-on,
/// of zero projected area, contribute nothing), rounded to doubles and
/// validated as a polygon file would be (outlines, holes, islands by nesting
/// level). A note says how many triangles were projected and what came out.
/// Throws InputError for a 2D object or an axis other than x, y, z.
[[nodiscard]] Object silhouette(const Object& mesh, char axis);

}  // namespace caging
