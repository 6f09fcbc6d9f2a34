#pragma once
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/decomposition/decomposition.h"
#include "caging/geometry/object.h"
#include "caging/geometry/placement.h"
#include "caging/solvers/dispersion.h"

namespace caging {

/// Combined squeezing and stretching caging (thesis chapter VII), 2D: caging
/// by keeping a dispersion inside an interval [a, b), the lower bound a
/// given, the upper bound b (the critical value) computed per solution set.
struct CombinedOptions {
  /// The formation p (user frame) of the formation-fixing dispersion
  /// delta_p^2 (section 7.2.1); empty: use `dispersion` instead.
  std::vector<Eigen::Vector2d> formation;
  double lambda = 0.5;  ///< delta_p^2's blend, in (0, 1)
  /// Otherwise a quadratic pair dispersion by name (adj2, lattice with p = 2)
  /// for `fingers` fingers (dispersion.h).
  std::string dispersion;
  DispersionParams dispersion_params;
  int fingers = 0;
  /// The lower bound a (the dispersion's units); -infinity or any value at
  /// most the collapsed value (delta_p^2: -lambda; pair dispersions: 0) means
  /// none: the result is squeezing caging.
  double lower = 0.0;
  /// box_half_width is raised so that the tolerance cap (CombinedStats::cap)
  /// is positive, and again (up to 256, three times) while it cuts a critical value.
  DecompositionOptions decomposition;
  /// Refuse (InputError) more configuration cells (workspace cells ^ n).
  long max_configuration_cells = 2'000'000;
  /// Threads for the subproblems; the result does not depend on it.
  int threads = 1;
};

/// One solution set: a connected set of placements that cage the object
/// while the dispersion stays in [lower, critical_value).
struct CombinedSolutionSet {
  int id = 0;
  /// The upper bound b: never above the true one (every subproblem value is
  /// a certified lower bound); with a lower bound above the collapsed value,
  /// at most the cap.
  double critical_value = 0.0;
  bool capped = false;            ///< critical_value is the cap (no escape found below it)
  double min_dispersion = 0.0;    ///< the least dispersion in the set (>= lower)
  double quality = 0.0;           ///< critical_value - min_dispersion (> 0)
  Placement representative;       ///< a placement of least dispersion in the set (user frame)
  /// Per finger, the workspace cells (CombinedStats::workspace_cells ids) it occupies in the set.
  std::vector<std::vector<int>> finger_cells;
};

struct CombinedStats {
  int workspace_cells = 0;         ///< convex partition cells cut along the exit slabs' lines
  int workspace_points = 0;
  long configuration_cells = 0;    ///< (workspace cells)^n
  long configuration_vertices = 0; ///< vertices of the configuration cells, counted per cell
  long stretching_edges = 0;       ///< edges of the configuration cells (section 7.4 step 2), per cell
  long removed_edges = 0;          ///< of those, below the lower bound somewhere
  long nodes = 0;                  ///< graph vertices: components of {delta >= a} in a configuration cell
  long exit_nodes = 0;
  long unreachable_nodes = 0;      ///< not in the exit component E
  long transitions = 0;            ///< graph edges across common facets
  long cell_subproblems = 0;       ///< QPs: min of delta over a configuration cell
  long facet_subproblems = 0;      ///< QPs: min over a common facet
  long facets_decided = 0;         ///< facets whose minimum needed no QP (a vertex below a, or a cell's minimizer on it)
  long numerical_failures = 0;     ///< QPs not solved (kept at the safe value: the lower bound)
  /// Critical values are capped here when the lower bound is above the
  /// collapsed value: below it a finger reaching the box boundary has every
  /// finger in one exit slab, so every escape is seen in the box. +inf: no cap.
  double cap = std::numeric_limits<double>::infinity();
  double box_half_width = 0.0;
  double seconds = 0.0;
  double subproblem_seconds = 0.0;  ///< steps 2-5: vertices, edges, QPs (wall clock)
  double qp_seconds = 0.0;          ///< the QPs alone, summed over threads
};

struct CombinedResult {
  int fingers = 0;
  std::string dispersion;  ///< "formation" or the pair dispersion's name
  double lambda = 0.0;     ///< formation only
  std::vector<Eigen::Vector2d> formation;
  double lower = 0.0;      ///< as given (-inf allowed)
  bool squeezing = false;  ///< the lower bound is vacuous (at most the collapsed value)
  std::vector<CombinedSolutionSet> solution_sets;  ///< by decreasing quality
  /// The vertices of each workspace cell that finger_cells names (convex,
  /// user frame, in no particular order), for drawing.
  std::vector<std::vector<Eigen::Vector2d>> cells;
  CombinedStats stats;
};

/// The answer for one placement (section 7.4's query).
struct CombinedAnswer {
  double dispersion = 0.0;
  bool below_lower = false;     ///< the placement's dispersion is below the lower bound
  /// The placement cannot reach the exits at any upper bound (it is not in
  /// E): a stretching cage of the lower bound alone; critical_value is the cap.
  bool unreachable = false;
  bool caged = false;
  std::optional<double> critical_value;  ///< set when caged
  bool capped = false;
  std::optional<int> solution_set;
};

class CombinedCaging {
 public:
  /// Throws InputError on bad options (2D only, formation, lambda, dispersion, lower bound).
  CombinedCaging(const Object& object, const CombinedOptions& options);
  ~CombinedCaging();
  CombinedCaging(CombinedCaging&&) noexcept;
  CombinedCaging& operator=(CombinedCaging&&) noexcept;

  [[nodiscard]] const CombinedResult& result() const;
  /// Throws InputError for a wrong size, a finger inside the object or outside the box.
  [[nodiscard]] CombinedAnswer query(const Placement& placement) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One snapshot of the lower-bound sweep (section 7.4's last paragraph).
struct CombinedSnapshot {
  double lower = 0.0;
  std::vector<CombinedSolutionSet> solution_sets;
  CombinedStats stats;
};

/// The solution sets at each lower bound of `lowers` (in the order given),
/// the naive approach of section 7.4: one run per value (options.lower is
/// ignored). Throws InputError as CombinedCaging does.
[[nodiscard]] std::vector<CombinedSnapshot> sweep_lower_bound(const Object& object, const CombinedOptions& options,
                                                              const std::vector<double>& lowers);

}  // namespace caging
