#pragma once
#include <vector>

namespace caging {

/// The size of an n-finger squeezing roadmap, known before it is built, so a
/// run that would take hours or exhaust memory can be refused up front.
struct RoadmapSize {
  double configuration_cells = 0.0;  ///< finger tuples of workspace cells, up to symmetry
  double intersections = 0.0;        ///< tuples with one finger on a shared facet, up to symmetry
  double subproblems = 0.0;          ///< convex minimizations: cells + intersections
  double bytes = 0.0;                ///< rough peak memory of the roadmap
};

/// Counts the orbits of the finger tuples under `symmetries` (a permutation
/// group of the fingers; empty = the identity only) by Burnside's lemma.
/// The cell count is exact for the roadmap without constraints (every tuple
/// of non-empty cells is feasible and reached), an upper bound with
/// always-active constraints, which cut off tuples; the subproblem count is
/// an upper bound (intersections containing a cell's minimizer are decided
/// without a solve). `facets` counts the facets shared by two cells; for an
/// overlapping cover, the overlapping pairs.
[[nodiscard]] RoadmapSize estimate_squeeze_roadmap(int cells, int facets, int dimension, int fingers,
                                                   const std::vector<std::vector<int>>& symmetries);

}  // namespace caging
