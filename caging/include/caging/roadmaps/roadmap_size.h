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

/// The size of the two-finger roadmaps of one decomposition (chapter III):
/// squeezing on pairs of the `cells` coarse cells with an edge per shared
/// facet and cell, stretching on pairs of the `points` fine vertices with an
/// edge per fine edge and vertex. Exact vertex and edge counts; bytes
/// estimated from the containers each entry lives in.
[[nodiscard]] RoadmapSize estimate_two_finger_roadmaps(long cells, long facets, long points, long edges, bool squeeze,
                                                       bool stretch);

}  // namespace caging
