#pragma once
#include <limits>
#include <vector>

namespace caging {

/// A caging roadmap in "squeeze form": every vertex has the least value of the
/// controlled function over its convex piece, every edge the least value over
/// the intersection of its two pieces (never below either endpoint's value),
/// and exits are pieces containing non-caging placements. Stretching roadmaps
/// use this form with negated values (equation 3.5).
struct BottleneckGraph {
  std::vector<double> value;   ///< per vertex
  std::vector<char> exit;      ///< per vertex
  struct Edge {
    int u = 0;
    int v = 0;
    double weight = 0.0;
  };
  std::vector<Edge> edges;
  /// Optional (empty: none). Per vertex, 1 when the vertex takes part in the
  /// propagation but never in a solution set (shape bounds: a finger there may
  /// be inside the object, chapter V).
  std::vector<char> excluded;
  /// Optional (empty: all may). Per edge, 0 when the edge carries the
  /// propagation but never joins two vertices into one solution set.
  std::vector<char> edge_joins;

  [[nodiscard]] int vertex_count() const { return static_cast<int>(value.size()); }
  int add_vertex(double v, bool is_exit) {
    value.push_back(v);
    exit.push_back(is_exit ? 1 : 0);
    return static_cast<int>(value.size()) - 1;
  }
};

/// Result of the bottleneck propagation with union-find (section 3.7 / 4.6).
struct BottleneckSolution {
  /// The critical value of each vertex: the least, over paths to an exit, of
  /// the greatest value on the path (+infinity when no exit is reachable).
  std::vector<double> critical;
  /// The solution set of each vertex, or -1 when the vertex is not caging
  /// (value >= critical) or is excluded. Sets are numbered 0.. in order of their lowest vertex.
  std::vector<int> set_of_vertex;
  int set_count = 0;
};

/// Bottleneck ("max instead of +") Dijkstra from the exits, then merges
/// adjacent caging vertices joined through the interior of their sublevel set.
/// A vertex is caging when its value is below its critical value by more than
/// `tolerance`, and an edge joins two sets only when its weight is that far
/// below: values equal in exact arithmetic but computed along different
/// routes must not create or merge sets. Deterministic: ties go by index.
[[nodiscard]] BottleneckSolution solve_bottleneck(const BottleneckGraph& graph, double tolerance = 0.0);

/// The cage states of section 2.4 ("vertices belong to the same state if the
/// set of minima reachable by gradient descending from every vertex is
/// equal"), on the vertices of the solution sets. Descending from a vertex
/// follows an edge of its set whose weight is the vertex's own value (the
/// piece's least point lies on the intersection) to a strictly lower vertex;
/// a minimum is a plateau (vertices joined by edges at their common value)
/// that no descent leaves: a grasp the fingers converge to by squeezing
/// (stretching, with negated values). Values within `tolerance` are equal.
struct DescentStates {
  static constexpr int kSeveral = -1;    ///< descents from the vertex reach more than one minimum
  static constexpr int kNotCaging = -2;  ///< the vertex is in no solution set
  /// Per vertex: the only minimum its descents reach, kSeveral or kNotCaging.
  std::vector<int> minimum_of_vertex;
  /// Per minimum (numbered by set, then value, then vertex index): its
  /// lowest vertex and its solution set.
  std::vector<int> minimum_vertex;
  std::vector<int> minimum_set;
};

[[nodiscard]] DescentStates descent_states(const BottleneckGraph& graph, const BottleneckSolution& solution,
                                           double tolerance);

}  // namespace caging
