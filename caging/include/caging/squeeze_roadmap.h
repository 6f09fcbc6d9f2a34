#pragma once
#include <functional>
#include <unordered_map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "caging/bottleneck_graph.h"
#include "caging/cell_complex.h"

namespace caging {

/// Where one finger is confined in a subproblem: a whole workspace cell, or
/// the facet two cells share (then the region is their intersection).
struct FingerRegion {
  int cell = -1;   ///< cell id; for a facet, its first cell
  int facet = -1;  ///< facet id, or -1 for the whole cell
};

/// Outcome of one convex subproblem (minimize the dispersion over a product
/// of finger regions subject to the always-active constraints).
struct SubproblemResult {
  enum class Status { kOptimal, kInfeasible, kNumericalFailure };
  Status status = Status::kOptimal;
  double value = 0.0;
  std::vector<Eigen::VectorXd> minimizer;  ///< filled when asked for
};

/// What the n-finger squeezing roadmap needs to know about the problem.
template <int D>
struct SqueezeProblem {
  int fingers = 2;
  /// Finger permutations that leave the dispersion (and constraints)
  /// unchanged, including the identity; placements related by one are the
  /// same cage and are computed and reported once.
  std::vector<std::vector<int>> symmetries;
  /// Solves a subproblem; `want_point` asks for the minimizer. Must be
  /// thread-safe (it is called concurrently).
  std::function<SubproblemResult(const std::vector<FingerRegion>& regions, bool want_point)> minimize;
  /// Optional (empty: none), per complex cell: 1 when no solution set may
  /// have a finger there (shape bounds: the cell is inside the outer bound).
  /// Such cells still carry the propagation (chapter V).
  std::vector<char> excluded_cells;
};

/// Counters of one roadmap construction.
struct SqueezeRoadmapStats {
  long configuration_cells = 0;  ///< feasible cells enumerated (up to symmetry)
  long infeasible_cells = 0;
  long intersections = 0;
  /// Intersections not solved: a cell's minimizer lies in them, so their minimum is that cell's.
  long intersections_at_cell_minimizer = 0;
  long subproblems = 0;
  long numerical_failures = 0;   ///< subproblems whose solver failed (their cells/edges are dropped)
};

/// The squeezing roadmap of section 4.6 over a convex cell complex: cells
/// enumerated breadth first from the collapsed cells (W x ... x W),
/// intersections between cells that differ in one finger's cell (through a
/// shared facet of a partition, or a full-dimensional overlap of a cover),
/// bottleneck propagation and union-find. Exits are the cells where the
/// fingers can collapse to one point. Built once; queries are const.
template <int D>
class SqueezeRoadmap {
 public:
  /// Values within `tolerance` of each other are treated as equal.
  SqueezeRoadmap(const CellComplex<D>& complex, SqueezeProblem<D> problem, double tolerance, int threads = 1);

  using Key = std::vector<int>;  ///< a finger tuple of cell ids (facets encoded as cells + facet)

  struct Set {
    double critical = 0.0;
    int representative = -1;  ///< node with the least value
  };
  [[nodiscard]] const std::vector<Set>& sets() const { return sets_; }
  [[nodiscard]] const SqueezeRoadmapStats& stats() const { return stats_; }
  [[nodiscard]] double value(int node) const { return graph_.value[node]; }
  [[nodiscard]] double critical(int node) const { return solution_.critical[node]; }
  [[nodiscard]] int set_of(int node) const { return solution_.set_of_vertex[node]; }
  [[nodiscard]] const Key& cells_of(int node) const { return keys_[node]; }

  /// The node of a tuple of cells (any labelling), or -1 if it was not
  /// enumerated (infeasible, or not reachable under the constraints).
  [[nodiscard]] int node_of(const Key& cells) const;

  /// For each finger, the cells it may occupy in the set of the node's
  /// labelling (sorted): a breadth-first walk over the labelled tuples.
  [[nodiscard]] std::vector<std::vector<int>> finger_regions(int node) const;

  /// The minimizer of the dispersion over a node's cell.
  [[nodiscard]] std::vector<Eigen::VectorXd> minimizer(int node) const;

 private:
  /// The least relabelling of key under the symmetries; `used` (optional)
  /// receives the permutation p that gives it (result[i] = key[p[i]]).
  [[nodiscard]] Key canonical(const Key& key, const std::vector<int>** used = nullptr) const;

  const CellComplex<D>* complex_;
  SqueezeProblem<D> problem_;
  double tolerance_;
  std::vector<Key> keys_;
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept;
  };
  std::unordered_map<Key, int, KeyHash> index_;
  std::unordered_map<Key, double, KeyHash> intersection_weight_;
  BottleneckGraph graph_;
  BottleneckSolution solution_;
  std::vector<Set> sets_;
  SqueezeRoadmapStats stats_;
};

}  // namespace caging
