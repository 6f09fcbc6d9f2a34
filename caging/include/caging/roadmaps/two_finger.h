#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/decomposition/convex_cover.h"
#include "caging/decomposition/decomposition.h"
#include "caging/roadmaps/roadmap_size.h"
#include "caging/geometry/holes.h"
#include "caging/geometry/voids.h"
#include "caging/geometry/object.h"
#include "caging/geometry/placement.h"
#include "caging/geometry/shape_bounds.h"

namespace caging {

enum class CageMode { kSqueeze, kStretch };

[[nodiscard]] const char* to_string(CageMode mode);

/// One solution set (a maximal connected set of caging placements).
struct SolutionSet {
  int id = 0;
  CageMode mode = CageMode::kSqueeze;
  /// Squeeze: the maximal dispersion (the cage holds while the dispersion stays
  /// below it). Stretch: the minimal dispersion (holds while it stays above).
  double critical_value = 0.0;
  /// Squeeze: the placement of least dispersion in the set (a grasp for two
  /// fingers); stretch: of greatest dispersion.
  Placement representative;
  double representative_dispersion = 0.0;
  /// |critical_value - representative_dispersion| (> 0).
  double quality = 0.0;
  /// For each finger, where it may be in the set: for squeeze, ids of the
  /// squeezing cells (stats.squeeze_cells: partition cells, also where exit
  /// slabs are laid over the partition, which count as the partition cells
  /// they overlap; or for the cover its cells); for stretch, fine
  /// decomposition vertex ids.
  std::vector<std::vector<int>> finger_cells;
  /// Two fingers: the cage states of section 2.4. A grasp is a least
  /// placement of the roadmap that squeezing (stretching) converges to
  /// inside the set; the representative is the lowest (highest) one.
  struct Grasp {
    Placement placement;
    double dispersion = 0.0;
    /// Configuration cells of the set whose descents reach this grasp alone:
    /// fingers there squeeze (stretch) into it, whichever way they go.
    long unique_cells = 0;
  };
  std::vector<Grasp> grasps;  ///< squeeze: by increasing dispersion; stretch: decreasing
  long ambiguous_cells = 0;   ///< configuration cells of the set whose descents reach several grasps
};

struct CageStats {
  /// Convex cells of the squeezing roadmap: the coarse decomposition, or the
  /// n-finger cover, plus the exit slabs laid over it with a mindist.
  int workspace_cells = 0;
  int workspace_cells_fine = 0;  ///< simplices of the fine decomposition (stretching)
  long configuration_cells = 0;  ///< squeezing configuration cells, up to swapping the fingers
  long roadmap_vertices = 0;     ///< stretching roadmap vertices (vertex pairs), up to swapping
  long subproblems = 0;          ///< minimizations solved (cells, facet intersections, edges)
  long numerical_failures = 0;   ///< subproblems the solver could not decide (kept on the safe side: as exits / edges at their lower bound; reported)
  /// n-finger squeezing: which convex cells the roadmap used (workspace_cells counts them).
  SqueezeCells squeeze_cells = SqueezeCells::kMerged;
  /// n-finger squeezing: cells thinner than 1e-6 (normalized; slivers of nearly
  /// coplanar faces) that the solvers saw as a well-conditioned superset.
  int thin_cells = 0;
  double seconds = 0.0;          ///< wall time from the loaded object to the solution sets
};

struct CageOptions {
  bool squeeze = true;
  bool stretch = true;
  DecompositionOptions decomposition;
  /// Called with the roadmaps' size once the free space is decomposed,
  /// before they are allocated; it may throw to refuse the run.
  std::function<void(const RoadmapSize&)> before_roadmap;
};

struct CageResult {
  int dimension = 2;
  int fingers = 2;
  /// n-finger squeezing with ghost fingers: representatives then hold
  /// fingers + ghost_fingers points (the ghosts last); finger_cells only the real ones.
  int ghost_fingers = 0;
  std::string dispersion = "distance";
  std::vector<SolutionSet> solution_sets;  ///< squeeze sets first, then stretch; each by decreasing quality
  CageStats stats;
  /// Sets of quality below a threshold left out of solution_sets (--min-quality):
  /// facets of a dense tessellation rather than cages anyone can use. The kept
  /// sets keep their ids.
  struct QualityFilter {
    double min_quality = 0.0;  ///< in the user's units
    std::string given;         ///< as the user wrote it ("0.01", "1%")
    long dropped = 0;
  };
  std::optional<QualityFilter> quality_filter;
  /// 2D objects with holes: a finger in a hole cages the object at every
  /// dispersion (geometry/holes.h). Not solution sets of the roadmaps (these
  /// are all placements with every finger outside); added by the run facade.
  std::vector<HoleCage> hole_cages;
  /// 3D objects with enclosed voids: the same for a finger in a void (geometry/voids.h).
  std::vector<VoidCage> void_cages;
};

/// Pre-built caging roadmaps of one object for two point fingers, with the
/// separation distance as dispersion. Immutable after construction; queries
/// are const and thread-safe.
class TwoFingerCaging {
 public:
  /// Decomposes the free space and builds the requested roadmaps.
  TwoFingerCaging(const Object& object, const CageOptions& options = {});
  /// Shape bounds (chapter V, 2D or 3D): solution sets that cage every shape between
  /// bounds.inner and bounds.outer (Proposition 15). Validates the bounds
  /// (InputError when the inner bound is not inside the outer one).
  TwoFingerCaging(const ShapeBounds& bounds, const CageOptions& options = {});
  ~TwoFingerCaging();
  TwoFingerCaging(TwoFingerCaging&&) noexcept;
  TwoFingerCaging& operator=(TwoFingerCaging&&) noexcept;

  /// All solution sets, numbers in the user's units.
  [[nodiscard]] const CageResult& result() const;

  struct ModeAnswer {
    bool caged = false;
    std::optional<double> critical_value;  ///< set when caged
    double dispersion = 0.0;               ///< the placement's separation distance
    std::optional<int> solution_set;       ///< SolutionSet::id when caged
    /// Index into the set's grasps when the placement's configuration cell
    /// leads to that grasp alone (section 2.4); empty otherwise.
    std::optional<int> grasp;
  };
  /// Shape bounds only: the second question of section 5.2, the fundamental
  /// query with the inner bound as the object (a reactive planner whose
  /// fingers entered the outer bound still learns whether P- is caged).
  struct InnerAnswer {
    ModeAnswer squeeze;               ///< solution_set: the bounded set, when the placement is in one
    ModeAnswer stretch;
    std::vector<int> fingers_in_outer;  ///< fingers (from 1) inside the outer bound's interior
  };
  /// A finger of the placement inside a hole of the object.
  struct InHole {
    int finger = 0;         ///< from 1
    int hole = 0;
    int file_polygon = -1;  ///< the hole's polygon number in the file
    bool in_void = false;   ///< 3D: `hole` is the number of an enclosed void (Object::voids)
  };
  struct QueryAnswer {
    ModeAnswer squeeze;  ///< with shape bounds: caged for every shape between them
    ModeAnswer stretch;
    std::optional<InnerAnswer> inner;  ///< set with shape bounds
    /// Fingers in holes (set by the run facade): then both modes are caged,
    /// unbounded (critical values +inf for squeeze, -inf for stretch).
    std::vector<InHole> in_holes;
  };
  /// Answers for one placement (user frame). Throws InputError when the
  /// placement has the wrong size or a finger lies inside the object (with
  /// shape bounds: inside the inner bound).
  [[nodiscard]] QueryAnswer query(const Placement& placement) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caging
