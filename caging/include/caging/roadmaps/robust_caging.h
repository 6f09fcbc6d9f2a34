#pragma once
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "caging/decomposition/decomposition.h"
#include "caging/geometry/object.h"
#include "caging/geometry/placement.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/solvers/deformation.h"

namespace caging {

/// Robust caging (thesis chapter VIII): caging by attempting to keep a
/// formation, with the deformation measure delta_p as the error. 2D, and 3D
/// with the formation and the object turning about a fixed axis only (the
/// thesis's section 8.7: the algorithm fed with 3D convex cells).
struct RobustOptions {
  /// The formation to keep (user frame and units; its position does not
  /// matter, only its shape and size). At least 2 fingers. 2D objects.
  Formation formation;
  /// 3D objects: the formation and its axis (the rotations allowed are about
  /// it; any translation). `formation` is then not used.
  AxisFormation formation_3d;
  DeformationNorm norm = DeformationNorm::kTwo;
  int m = 16;  ///< convex pieces covering the unit circle (lower bound), >= 3
  int M = 64;  ///< unit vectors of the upper bound, >= 3
  /// box_half_width is raised as section 8.2 requires (see RobustStats::tolerance_cap).
  DecompositionOptions decomposition;
  /// Refuse (InputError) a roadmap of more nodes (configuration cells x m),
  /// before allocating it.
  long max_nodes = 4'000'000;
  /// Threads for the node subproblems (the search itself is sequential); the
  /// result does not depend on it.
  int threads = 1;
};

/// One solution set (section 8.6, steps 4-5): a connected set of placements
/// that cage the object while the deformation stays below `tolerance`.
struct RobustSolutionSet {
  int id = 0;
  /// The approximate error tolerance lower*_p (user units): never above the
  /// true one (Proposition 21, with certified lower bounds).
  double tolerance = 0.0;
  /// The least upper-bound deformation (delta-bar_p) over the set's nodes.
  double min_deformation = 0.0;
  double quality = 0.0;  ///< tolerance - min_deformation (> 0)
  Placement representative;  ///< the node of least deformation (user frame)
  /// Per finger, the workspace cells (decomposition cells; ids >= the
  /// partition's cell count are the exit slabs, 4 in 2D, 6 in 3D) it
  /// occupies in the set.
  std::vector<std::vector<int>> finger_cells;
};

struct RobustStats {
  int workspace_cells = 0;            ///< the partition's cells plus the 2 D exit slabs
  long configuration_cells = 0;       ///< (workspace cells)^n
  long lower_nodes_evaluated = 0;     ///< node subproblems (min of delta^j over a cell)
  long lower_edges_evaluated = 0;     ///< (KP) and transition subproblems actually solved
  long lower_subproblems = 0;         ///< all subproblems of the lower roadmap
  long caging_nodes = 0;              ///< nodes with lower(n) < lower*(n)
  long robust_nodes = 0;              ///< of those, with upper(n) < lower*(n)
  int upper_cells = 0;                ///< configuration cells of the second roadmap (b)
  long upper_subproblems = 0;
  long numerical_failures = 0;        ///< subproblems not converged (kept at the safe bound 0)
  long newton_steps = 0;
  /// Tolerances are capped here (user units): in the box, an escape at a
  /// level below it reaches a half-plane exit (section 8.2's epsilon*).
  double tolerance_cap = 0.0;
  double lower_seconds = 0.0;  ///< steps 1-3 (subproblems and propagation, interleaved)
  double upper_seconds = 0.0;  ///< steps 4-5
  double seconds = 0.0;
};

struct RobustResult {
  int dimension = 2;
  int fingers = 0;
  DeformationNorm norm = DeformationNorm::kTwo;
  int m = 0;
  int M = 0;
  Formation formation;                        ///< as given (2D)
  AxisFormation formation_3d;                 ///< as given, with its axis (3D)
  std::vector<RobustSolutionSet> solution_sets;  ///< by decreasing quality
  /// The vertices of each workspace cell that finger_cells names (convex,
  /// user frame, in no particular order; the exit slabs last), for drawing.
  std::vector<std::vector<Eigen::Vector2d>> cells;     ///< 2D
  std::vector<std::vector<Eigen::Vector3d>> cells_3d;  ///< 3D
  RobustStats stats;
};

/// The tolerance of one grasp: how far the fingers may deviate (in the
/// p-norm of their displacements from the formation) before the object can
/// escape, lower*_p(x).
struct RobustAnswer {
  double tolerance = 0.0;    ///< lower*_p(x), user units, never above the truth
  double deformation = 0.0;  ///< delta_p(x) of the placement itself
  bool caged = false;        ///< deformation < tolerance
  bool capped = false;       ///< the tolerance is the cap (no escape found below it)
  /// Shape bounds: a finger lies inside P+ (it may be inside the actual
  /// object), so the grasp is not claimed caged; the tolerance stays valid.
  bool fingers_in_outer = false;
  std::optional<int> solution_set;  ///< the set whose nodes the placement reaches, if any
};

/// Throws InputError("WHAT: finger k is inside the object") when a point
/// lies strictly inside one of the object's polygons (the boundary is free).
void check_fingers_outside(const Object& object, const std::vector<Eigen::Vector2d>& points, const std::string& what);
/// 3D: strictly inside the object's closed mesh (winding number 1, farther
/// than rounding from every triangle).
void check_fingers_outside(const Object& object, const std::vector<Eigen::Vector3d>& points, const std::string& what);

/// Robust caging of one object by one formation (section 8.6 steps 1-5 and
/// the query). Immutable after construction; deterministic.
class RobustCaging {
 public:
  /// The object's dimension picks the formation (formation or formation_3d).
  /// Throws InputError on bad options (formation size, m, M, non-finite
  /// numbers, too many nodes).
  RobustCaging(const Object& object, const RobustOptions& options);
  /// Shape bounds (section 8.6.1): tolerances from the free space of P- (the
  /// more spacious, so they hold for every shape between the bounds), solution
  /// sets only where no finger is inside P+. Validates the bounds.
  RobustCaging(const ShapeBounds& bounds, const RobustOptions& options);
  ~RobustCaging();
  RobustCaging(RobustCaging&&) noexcept;
  RobustCaging& operator=(RobustCaging&&) noexcept;

  [[nodiscard]] const RobustResult& result() const;
  /// Throws InputError for a wrong size or a finger inside the object.
  [[nodiscard]] RobustAnswer query(const Placement& placement) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caging
