#pragma once
#include <functional>
#include <unordered_map>
#include <unordered_set>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "caging/roadmaps/bottleneck_graph.h"
#include "caging/decomposition/cell_complex.h"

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

/// Where the placement is confined for one approximated non-convex constraint
/// (chapter VI): one convex piece, or the intersection of two adjacent pieces.
struct PieceRegion {
  int piece = -1;
  int other = -1;  ///< -1: the whole piece; else the second piece of an intersection
};

/// A non-convex constraint as a union of convex pieces: node keys get one
/// slot holding the piece (configuration cells become workspace cells x a
/// choice of a piece per constraint, the * operator of section 6.2).
struct PieceSlot {
  int pieces = 0;
  /// Pairs of pieces joined by intersection subproblems (first < second).
  std::vector<std::pair<int, int>> adjacent;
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

  // --- Approximated non-convex constraints (chapter VI); all optional. ---
  std::vector<PieceSlot> slots;
  /// With slots, used instead of `minimize`. Thread-safe.
  std::function<SubproblemResult(const std::vector<FingerRegion>& regions, const std::vector<PieceRegion>& pieces,
                                 bool want_point)>
      minimize_pieces;
  /// With slots: per symmetry (parallel to `symmetries`), per slot c of the
  /// relabelled key: the slot it comes from and the map of its pieces (the
  /// relabelled constraint may be the source with i and j swapped: -Delta).
  struct SlotMap {
    int source = 0;
    std::vector<int> piece_map;
  };
  std::vector<std::vector<SlotMap>> slot_symmetries;
  /// Non-empty: the exits are the nodes (c, ..., c) with halfspace_exit_cells[c]
  /// set, cells inside a half-space that misses the object: every formation
  /// there translates away without changing any translation-invariant
  /// constraint or the dispersion (Proposition 16). Needed when the fingers
  /// cannot collapse to a point (minimum distances). Empty: collapse exits.
  std::vector<char> halfspace_exit_cells;
  /// Optional exact quick rejection (section 6.7): true only when the
  /// subproblem is certainly infeasible (then it is not solved).
  std::function<bool(const std::vector<FingerRegion>& regions, const std::vector<PieceRegion>& pieces)> infeasible_quick;
  /// Optional: whether a placement (a node's minimizer) lies in a piece of a
  /// slot; lets an intersection of two pieces be decided without a solve.
  std::function<bool(int slot, int piece, const std::vector<Eigen::VectorXd>& placement)> piece_contains;
  /// Extra breadth-first seeds (full keys: cells, then slots), e.g. the cells
  /// accessible in the first pass of the toggleable algorithm (section 4.6).
  std::vector<std::vector<int>> seeds;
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
  long quick_rejections = 0;     ///< subproblems found infeasible by the quick test, not solved
};

/// The squeezing roadmap of section 4.6 over a convex cell complex: cells
/// enumerated breadth first from the collapsed cells (W x ... x W),
/// intersections between cells that differ in one finger's cell (through a
/// shared facet of a partition, or a full-dimensional overlap of a cover),
/// bottleneck propagation and union-find. Exits are the cells where the
/// fingers can collapse to one point, or with halfspace_exit_cells the
/// cells (H, ..., H) of those half-spaces (Proposition 16). Built once;
/// queries are const.
template <int D>
class SqueezeRoadmap {
 public:
  /// Values within `tolerance` of each other are treated as equal.
  SqueezeRoadmap(const CellComplex<D>& complex, SqueezeProblem<D> problem, double tolerance, int threads = 1);

  /// A finger tuple of cell ids (facets encoded as cells + facet), then one
  /// value per piece slot (a piece, or pieces + index of an adjacent pair).
  using Key = std::vector<int>;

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

  [[nodiscard]] int node_count() const { return static_cast<int>(keys_.size()); }

  /// The nodes from which no exit is reachable, grouped by the edges among
  /// them (component ids 0.. in order of their lowest node); -1 for the
  /// others. Toggleable constraints make these cages at every dispersion.
  [[nodiscard]] std::vector<int> unreachable_components() const;

 private:
  /// The least relabelling of key under the symmetries; `used` (optional)
  /// receives the permutation p that gives it (result[i] = key[p[i]]).
  [[nodiscard]] Key canonical(const Key& key, const std::vector<int>** used = nullptr) const;
  [[nodiscard]] SubproblemResult solve(const Key& key, bool want_point) const;
  [[nodiscard]] bool quick_infeasible(const Key& key) const;
  void decode(const Key& key, std::vector<FingerRegion>& regions, std::vector<PieceRegion>& pieces) const;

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
  /// Per symmetry, per slot: the map of slot values (pieces and adjacent pairs).
  std::vector<std::vector<std::vector<int>>> slot_value_maps_;

  // The constructor's stages (squeeze_roadmap.cpp).
  struct Intersection;
  void order_symmetries();
  [[nodiscard]] std::vector<std::vector<int>> slot_value_map(
      const std::vector<typename SqueezeProblem<D>::SlotMap>& maps) const;
  [[nodiscard]] std::vector<Key> seeds(std::unordered_set<Key, KeyHash>& seen) const;
  void enumerate_cells(int threads, std::vector<Intersection>& intersections,
                       std::vector<std::vector<Eigen::VectorXd>>& cell_minimizer);
  [[nodiscard]] std::vector<SubproblemResult> solve_level(const std::vector<Key>& level, int threads);
  [[nodiscard]] std::vector<std::size_t> decide_at_minimizers(
      std::vector<Intersection>& intersections, const std::vector<std::vector<Eigen::VectorXd>>& cell_minimizer);
  void solve_intersections(std::vector<Intersection>& intersections, const std::vector<std::size_t>& to_solve,
                           int threads);
  void add_edges(const std::vector<Intersection>& intersections);
  void find_sets();
  /// visit(intersection key, position, value) for each neighbour of t (the
  /// key uncanonical): the neighbour is t with t[position] = value, a finger
  /// (position < fingers) changing cell through a facet or a change of piece
  /// in slot position - fingers.
  template <class Visit>
  void for_each_neighbour(const Key& t, Visit&& visit) const;
};

}  // namespace caging
