#pragma once
#include "caging/object.h"
#include "caging/shape_bounds.h"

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
[[nodiscard]] ShapeBounds grow_by_disc(const ShapeBounds& bounds, double radius, const OffsetOptions& options = {});

/// The same for an exactly known object (inner = outer = object before growing).
[[nodiscard]] ShapeBounds grow_by_disc(const Object& object, double radius, const OffsetOptions& options = {});

}  // namespace caging
