#pragma once
#include "caging/geometry/object.h"
#include "caging/geometry/shape_bounds.h"

namespace caging {

struct OffsetOptions {
  /// Sides of the regular polygons that stand for the finger's disc: the
  /// inscribed one (inside the disc) grows the inner bound, the circumscribed
  /// one (containing the disc) grows the outer bound. More sides: tighter
  /// bounds, more vertices (up to sides x object vertices). At least 3.
  int arc_segments = 16;
  /// Relative safety margin on the radius (inner polygon shrunk, outer grown
  /// by this fraction) so that rounding the exact sums to doubles keeps the
  /// containments strict.
  double margin = 1e-9;
};

/// Disc fingers of radius `radius` (thesis sections 3.6 and 5.3): the object
/// grown by the disc (Minkowski sum), which point fingers then cage. The
/// grown boundary has circular arcs, so the result is a pair of polygonal
/// bounds: inner = bounds.inner ⊕ (inscribed polygon) ⊆ bounds.inner ⊕ disc,
/// outer = bounds.outer ⊕ (circumscribed polygon) ⊇ bounds.outer ⊕ disc. Caging
/// between them is conservative for the disc fingers (Proposition 15). The
/// sums are exact (CGAL Epeck), components that grow together are joined,
/// and the rounded result is validated (nesting checked exactly). 2D only.
/// Throws InputError for a negative or non-finite radius, 3D objects, and a
/// grown object with a hole (a cavity the disc closes; not supported).
/// radius == 0 returns the bounds unchanged.
///
/// Why no arc-distance correction (section 3.6): the thesis defines one for
/// squeezing only (3.6.1: with the object simplified to P' ⊆ P, a set whose
/// minimizer lies between the chords and the arcs may be invalid for P, and
/// the least arc-to-arc distance decides whether to drop it). Here every
/// solution set lies off the outer bound's interior, and the outer bound
/// contains the grown object, so no reported placement can be inside it and
/// there is nothing to drop; the critical values are the inner bound's, a
/// lower bound (squeezing) or an upper bound (stretching, 3.6.2) of the
/// grown object's. For stretching the thesis needs no correction either
/// (3.6.2: the inner bound's new vertices lie on the arcs). What a
/// correction would add is tightness, not safety: placements between the
/// arcs and the circumscribed polygon are valid but excluded, so a bounded
/// set's closest squeezing grasp and farthest stretching placement sit up to
/// r (1 / cos(pi / arc_segments) - 1) farther out than the disc's
/// (test DiscFingers.StretchingCriticalValueIsTheInscribedChordsAndBoundsTheArc).
[[nodiscard]] ShapeBounds grow_by_disc(const ShapeBounds& bounds, double radius, const OffsetOptions& options = {});

/// The same for an exactly known object (inner = outer = object before growing).
[[nodiscard]] ShapeBounds grow_by_disc(const Object& object, double radius, const OffsetOptions& options = {});

struct SphereOptions {
  /// The polyhedra standing for the finger's ball are an icosahedron
  /// subdivided this many times (12, 42, 162, 642 vertices for 0..3), its
  /// vertices on the sphere: scaled to the radius it lies inside the ball
  /// (grows the inner bound); scaled by 1 / its inradius it contains the ball
  /// (grows the outer bound). 0 to 3. Inradius 0.795 at 0 (the outer bound
  /// grows by 1.26 R), 0.934 at 1 (1.07 R) but about ten times the cells.
  int subdivisions = 0;
  /// Relative safety margin on the radius, as OffsetOptions::margin.
  double margin = 1e-9;
};

/// Sphere fingers of radius `radius` on a 3D mesh (section 3.6): the object
/// grown by the ball, represented by polyhedral bounds. The mesh is split
/// into convex pieces C_i (convex_pieces_3d; one piece when it is convex);
/// with Q- inside the ball and Q+ containing it (SphereOptions),
///   inner = union of conv(C_i + Q-) = union of C_i + Q-  (inside object + ball),
///   outer = union of conv(C_i + Q+)                     (contains object + ball),
/// because object + ball = union of C_i + ball and the Minkowski sum of convex
/// sets is the hull of the vertex sums. The unions are exact (CGAL
/// corefinement), rounded and validated, and the nesting is checked exactly.
/// For bounds, inner grows bounds.inner and outer grows bounds.outer.
/// Throws InputError for a negative or non-finite radius, 2D objects, and a
/// radius at which a grown bound encloses a cavity (not supported). A passage
/// the radius closes in the outer bound but not in the inner one stays in
/// the free space of the inner bound, inside the outer bound: fingers may
/// pass through it in escape paths but no cage is reported there.
/// radius == 0 returns the bounds unchanged.
[[nodiscard]] ShapeBounds grow_by_sphere(const ShapeBounds& bounds, double radius, const SphereOptions& options = {});

/// The same for an exactly known object.
[[nodiscard]] ShapeBounds grow_by_sphere(const Object& object, double radius, const SphereOptions& options = {});

}  // namespace caging
