#pragma once
#include "caging/object.h"
#include "caging/shape_bounds.h"

namespace caging {

/// Conservative simplification of a dense polygon object (thesis section 5.3):
/// an inner bound inside the object and an outer bound containing it, each
/// with at most max_vertices vertices in total, to cage between instead of the
/// dense object (Proposition 15: every cage reported for the pair cages the
/// object). Greedy: the cheapest (least area) of two kinds of move, each of
/// which only adds to one side - removing a vertex (the triangle it spans
/// changes side) or replacing an edge by the apex of its two neighbouring
/// edges' lines - and only when the result stays simple and no other vertex
/// is swept (exact predicates). Both containments are verified exactly at the
/// end. 2D only. Throws InputError when the object is 3D, max_vertices is
/// below 3 per polygon, or the target cannot be reached.
[[nodiscard]] ShapeBounds simplify_conservative(const Object& object, int max_vertices);

}  // namespace caging
