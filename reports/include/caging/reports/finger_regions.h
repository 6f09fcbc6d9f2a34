#pragma once
// Where each finger may be in a 2D solution set, as geometry to draw:
// SolutionSet::finger_cells holds coarse cell ids (squeeze) or fine
// decomposition vertex ids (stretch) of the core's workspace decomposition,
// which is rebuilt here with the same options (it is deterministic).
#include <array>
#include <vector>

#include "caging/roadmaps/two_finger.h"
#include "caging/decomposition/decomposition.h"
#include "caging/geometry/object.h"
#include "caging/decomposition/workspace.h"

namespace caging::reports {

/// One finger's region in the user frame: the triangles of the fine
/// decomposition it may occupy (squeeze: every triangle of its coarse cells;
/// stretch: every triangle whose three vertices are all in its vertex set),
/// the boundary edges of their union, and the vertices no such triangle
/// covers (stretch only; drawn as points).
struct FingerRegion {
  std::vector<std::array<Vec2, 3>> triangles;
  std::vector<std::array<Vec2, 2>> outline;
  std::vector<Vec2> points;
};

/// The region of a finger that may be in any of the convex cells `ids` of
/// `cells` (each by its vertices, in any order; the robust and combined
/// roadmaps' workspace cells): their triangles, and the boundary of their
/// union. Edges are split where another chosen cell's vertex lies on them,
/// so neighbours that meet in a T-junction show no seam. Throws
/// std::out_of_range for an id outside `cells`.
[[nodiscard]] FingerRegion region_of_cells(const std::vector<std::vector<Vec2>>& cells, const std::vector<int>& ids);

/// The decomposition of one 2D object, to turn finger_cells into regions.
class RegionMap {
 public:
  /// Throws std::invalid_argument for a 3D object.
  RegionMap(const Object& object, const DecompositionOptions& options);
  /// One region per finger of the set. Throws std::out_of_range when the
  /// set's cell ids do not belong to this decomposition.
  [[nodiscard]] std::vector<FingerRegion> regions(const SolutionSet& set) const;

 private:
  Workspace<2> workspace_;
  std::vector<Vec2> points_;  // user frame
};

}  // namespace caging::reports
