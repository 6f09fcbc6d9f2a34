#pragma once
#include "caging/geometry/object.h"
#include "caging/geometry/shape_bounds.h"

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
/// end. 2D only. Objects with holes: every ring (outlines, holes, islands in
/// holes) is simplified together with the others, so none crosses another and
/// each keeps its nesting; the inner bound's holes are larger than the
/// object's and its islands smaller, the outer bound's the other way round
/// (a hole is never dropped: at least 3 vertices per ring). Throws InputError
/// when the object is 3D, max_vertices is below 3 per ring, or the target
/// cannot be reached.
[[nodiscard]] ShapeBounds simplify_conservative(const Object& object, int max_vertices);

/// The same conservative simplification at a stated scale of noise: the
/// moves of simplify_conservative, cheapest first, each taken only while every
/// vertex of the input stays within `tolerance` of the bound's boundary and
/// every new vertex lies within `tolerance` of the input's boundary, for as
/// long as any move is left (at least 3 vertices per polygon). Pockets and
/// spikes narrower than the tolerance disappear from the outer and the inner
/// bound respectively, so the cages they held are not reported. Holes as in
/// simplify_conservative. Throws InputError for a 3D object or a tolerance
/// that is not a finite number > 0.
[[nodiscard]] ShapeBounds simplify_within(const Object& object, double tolerance);

/// The outer side of a conservative simplification of a dense 3D mesh
/// (section 5.3; the inner bound comes from the user): a convex polyhedron
/// containing the mesh with at most max_vertices vertices. The mesh's convex
/// hull moved out by 1e-6 of its size when it has few enough vertices, else
/// the largest of the discrete-orientation polytopes (supporting planes of
/// the mesh in 162, 42, 12 or 3 x 2 fixed directions, moved out by 1e-7 of
/// its size) that has few enough. The closed mesh is validated, and that it
/// contains the object is checked exactly. Throws InputError for a 2D object
/// or max_vertices below 4, or when no candidate is small enough.
[[nodiscard]] Object enclosing_mesh(const Object& object, int max_vertices);

}  // namespace caging
