#pragma once
#include "caging/decomposition/decomposition.h"
#include "caging/geometry/normalization.h"
#include "caging/geometry/object.h"
#include "caging/geometry/shape_bounds.h"

namespace caging {

/// An object's free workspace in the normalized frame: the similarity that
/// maps the user's frame there, and the decomposition of box minus object.
template <int D>
struct Workspace {
  Normalization<D> normalization;
  Decomposition<D> decomposition;
};

/// Normalizes the object (D must equal object.dimension) and decomposes its free workspace.
template <int D>
[[nodiscard]] Workspace<D> make_workspace(const Object& object, const DecompositionOptions& options);

/// Shape bounds (D = the bounds' dimension): normalized by the outer bound (so
/// both lie in the unit ball), the inner bound's free space decomposed into
/// cells each inside the outer bound or off its interior
/// (decompose_2d_bounded, decompose_3d_bounded).
template <int D>
[[nodiscard]] Workspace<D> make_workspace(const ShapeBounds& bounds, const DecompositionOptions& options);

}  // namespace caging
