// Two-finger squeezing (section 3.4) and stretching (section 3.5) caging with
// the separation distance, and the queries of section 3.7.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include <Eigen/Dense>

#include "caging/roadmaps/bottleneck_graph.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/support/cancellation.h"
#include "caging/support/progress.h"
#include "caging/solvers/convex_polygon_distance.h"
#include "caging/support/disjoint_sets.h"
#include "caging/support/error.h"
#include "caging/geometry/normalization.h"
#include "caging/solvers/polytope_distance.h"
#include "caging/decomposition/workspace.h"
#include "roadmaps/engine_by_dimension.h"
#include "roadmaps/roadmap_tolerance.h"
#include "roadmaps/solution_order.h"

namespace caging {

const char* to_string(CageMode mode) { return mode == CageMode::kSqueeze ? "squeeze" : "stretch"; }

namespace {

using internal::kRoadmapTolerance;

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// Index of the unordered pair {a, b} (a <= b) among n items.
inline long pair_index(long a, long b, long n) {
  if (a > b) std::swap(a, b);
  return a * n - a * (a - 1) / 2 + (b - a);
}

template <int D>
std::vector<Vec<D>> gather(const std::vector<Vec<D>>& points, const std::vector<int>& ids) {
  std::vector<Vec<D>> out;
  out.reserve(ids.size());
  for (int i : ids) out.push_back(points[i]);
  return out;
}

// cells_at_point[p] = cells having p as a vertex, sorted.
template <int D>
std::vector<std::vector<int>> cells_at_points(const CellComplex<D>& complex) {
  std::vector<std::vector<int>> at(complex.points.size());
  for (int c = 0; c < static_cast<int>(complex.cells.size()); ++c)
    for (int p : complex.cells[c].vertices) at[p].push_back(c);
  return at;
}

template <int D>
struct SqueezeGraph {
  int cells = 0;
  BottleneckGraph graph;
  BottleneckSolution solution;
  DescentStates states;
  std::vector<int> grasp_of_minimum;  // index in its set's SolutionSet::grasps
};

template <int D>
struct StretchGraph {
  int points = 0;
  BottleneckGraph graph;  // values negated (equation 3.5)
  BottleneckSolution solution;
  DescentStates states;
  std::vector<int> grasp_of_minimum;
};

}  // namespace

template <int D>
struct Engine {
  Normalization<D> normalization;
  Decomposition<D> decomposition;
  std::vector<std::vector<int>> cell_touch;  // coarse: cells sharing a vertex with each cell (sorted)
  SqueezeGraph<D> squeeze;
  StretchGraph<D> stretch;
  bool has_squeeze = false;
  bool has_stretch = false;
  std::vector<int> squeeze_set_id;  // bottleneck set -> SolutionSet::id
  std::vector<int> stretch_set_id;
  CageResult result;
  // Shape bounds (chapter V): set when the decomposition carries the outer
  // bound's labels. point_in_outer: a fine point in the interior of P+ (every
  // free triangle around it is inside P+); edge_in_outer likewise per fine edge.
  bool bounded = false;
  std::vector<char> point_in_outer;
  std::vector<char> edge_in_outer;

  void label_outer();

  void build_squeeze();
  void build_stretch();
  void report(CageMode mode);
  /// The answer "not caged", with the placement's dispersion.
  [[nodiscard]] TwoFingerCaging::ModeAnswer uncaged(const Vec<D>& x1, const Vec<D>& x2) const;
  // all_shapes: locate the fingers in cells off the outer bound's interior and
  // answer for every shape between the bounds; otherwise answer for the
  // object (with bounds: the inner bound alone).
  [[nodiscard]] TwoFingerCaging::ModeAnswer query_squeeze(const Vec<D>& x1, const Vec<D>& x2, bool all_shapes) const;
  [[nodiscard]] TwoFingerCaging::ModeAnswer query_stretch(const Vec<D>& x1, const Vec<D>& x2, bool all_shapes) const;
};

// Shape bounds, why the solution sets are conservative (Propositions 14, 15).
// The decomposition covers the free space F- of the inner bound P-, each cell
// either inside the outer bound P+ or off its interior. The roadmaps are built
// and propagated over all of F- exactly as for the object P-: every escape
// path for a shape P between the bounds is a path in P's free space, which is
// contained in F-, so it is an escape path for P- too; hence the computed
// critical value (P-'s maximal distance for squeezing, minimal distance for
// stretching) is a lower (resp. upper) bound of P's for every placement valid
// for P. A roadmap vertex with a finger in a cell inside P+ (stretching: a
// finger at a point of P+'s interior) may be invalid for some P, so it is
// excluded from solution sets, and edges through such places never join two
// vertices: a reported set consists of placements valid for P+, hence for
// every P, connected by motions that stay valid for P+ and keep the
// dispersion strictly inside the critical level, so every placement of a set
// cages every P whenever the constraint is kept (Proposition 15). Sets of P-
// that are caging only through P+'s interior are dropped or split, never
// merged across it.
template <int D>
void Engine<D>::label_outer() {
  const CellComplex<D>& fx = decomposition.fine;
  bounded = !decomposition.fine_in_outer.empty();
  if (!bounded) return;
  point_in_outer.assign(fx.points.size(), 1);
  std::vector<char> used(fx.points.size(), 0);
  std::map<std::pair<int, int>, char> edge_inside;  // 1 while every incident free cell is inside P+
  for (std::size_t c = 0; c < fx.cells.size(); ++c) {
    const auto& v = fx.cells[c].vertices;
    const char inside = decomposition.fine_in_outer[c];
    for (int p : v) {
      used[p] = 1;
      if (!inside) point_in_outer[p] = 0;
    }
    for (std::size_t a = 0; a < v.size(); ++a)
      for (std::size_t b = a + 1; b < v.size(); ++b) {
        const auto key = std::minmax(v[a], v[b]);
        auto [it, fresh] = edge_inside.try_emplace({key.first, key.second}, inside);
        if (!fresh && !inside) it->second = 0;
      }
  }
  for (std::size_t p = 0; p < used.size(); ++p)
    if (!used[p]) point_in_outer[p] = 1;  // not in the free space at all
  edge_in_outer.assign(decomposition.fine_edges.size(), 0);
  for (std::size_t k = 0; k < decomposition.fine_edges.size(); ++k) {
    const auto& e = decomposition.fine_edges[k];
    edge_in_outer[k] = edge_inside.at({e[0], e[1]});
  }
}

template <int D>
void Engine<D>::build_squeeze() {
  const CellComplex<D>& cx = decomposition.coarse;
  const int n = static_cast<int>(cx.cells.size());
  squeeze.cells = n;
  const auto at = cells_at_points(cx);
  // touch[a * n + b]: cells a and b share a vertex, so the fingers can meet.
  std::vector<char> touch(static_cast<std::size_t>(n) * n, 0);
  for (const auto& list : at)
    for (int a : list)
      for (int b : list) touch[static_cast<std::size_t>(a) * n + b] = 1;

  BottleneckGraph& g = squeeze.graph;
  const long pairs = static_cast<long>(n) * (n + 1) / 2;
  g.value.resize(pairs);
  g.exit.resize(pairs);
  // Shape bounds: the thin ring between the bounds cuts F- into many small
  // cells inside P+ (a convex cell cannot pass a reflex vertex of the ring),
  // which only carry the propagation. Their distances, to cells sharing no
  // vertex (hence disjoint), come from the cheaper vertex-edge routine; the
  // cells off P+ keep GJK, so that P- = P+ reproduces the exact result bit for bit.
  const std::vector<char>& in_outer = decomposition.coarse_in_outer;
  std::vector<ConvexRing2> ring;
  if constexpr (D == 2) {
    if (bounded)
      for (const auto& cell : cx.cells) ring.push_back(convex_ring(cx.points, cell.vertices));
  }
  auto ring_cell = [&](int c) { return !ring.empty() && in_outer[c]; };
  ProgressStage progress("squeezing roadmap");
  // Pairs, then one row of pairs per facet: the work in pair distances.
  const long long work = static_cast<long long>(pairs) + static_cast<long long>(cx.facets.size()) * n;
  long long done = 0;
  for (int a = 0; a < n; ++a) {
    throw_if_cancelled();  // once per row of pairs: well under a millisecond
    progress.step(done += n - a, work);
    for (int b = a; b < n; ++b) {
      const long id = pair_index(a, b, n);
      double d = 0.0;
      if (!touch[static_cast<std::size_t>(a) * n + b])
        d = ring_cell(a) || ring_cell(b)
                ? disjoint_convex_distance(ring[a], ring[b])
                : polytope_distance_indexed<D>(cx.points, cx.cells[a].vertices, cx.cells[b].vertices);
      g.value[id] = d;
      g.exit[id] = d == 0.0;
    }
  }
  if (bounded) {
    g.excluded.assign(pairs, 0);
    for (int a = 0; a < n; ++a)
      for (int b = a; b < n; ++b)
        g.excluded[pair_index(a, b, n)] = decomposition.coarse_in_outer[a] || decomposition.coarse_in_outer[b];
  }
  long subproblems = pairs;
  g.edges.reserve(cx.facets.size() * static_cast<std::size_t>(n));
  std::vector<char> facet_touch(n);
  for (const auto& facet : cx.facets) {
    throw_if_cancelled();
    progress.step(done += n, work);
    std::fill(facet_touch.begin(), facet_touch.end(), 0);
    for (int p : facet.vertices)
      for (int c : at[p]) facet_touch[c] = 1;
    const int c0 = facet.cells[0], c1 = facet.cells[1];
    ConvexRing2 facet_ring;
    if constexpr (D == 2) {
      if (!ring.empty()) facet_ring = convex_ring(cx.points, facet.vertices);
    }
    for (int b = 0; b < n; ++b) {
      double w = 0.0;
      if (!facet_touch[b])
        w = ring_cell(c0) || ring_cell(c1) || ring_cell(b)
                ? disjoint_convex_distance(facet_ring, ring[b])
                : polytope_distance_indexed<D>(cx.points, facet.vertices, cx.cells[b].vertices);
      g.edges.push_back({static_cast<int>(pair_index(c0, b, n)), static_cast<int>(pair_index(c1, b, n)), w});
      ++subproblems;
    }
  }
  squeeze.solution = solve_bottleneck(g, kRoadmapTolerance);
  result.stats.workspace_cells += n;
  result.stats.configuration_cells += pairs;
  result.stats.subproblems += subproblems;
  has_squeeze = true;
}

template <int D>
void Engine<D>::build_stretch() {
  const CellComplex<D>& fx = decomposition.fine;
  const int n = static_cast<int>(fx.points.size());
  stretch.points = n;
  BottleneckGraph& g = stretch.graph;
  const long pairs = static_cast<long>(n) * (n + 1) / 2;
  g.value.resize(pairs);
  g.exit.resize(pairs);
  ProgressStage progress("stretching roadmap");
  const long long work = static_cast<long long>(pairs) + static_cast<long long>(decomposition.fine_edges.size()) * n;
  long long done = 0;
  for (int p = 0; p < n; ++p) {
    throw_if_cancelled();
    progress.step(done += n - p, work);
    for (int q = p; q < n; ++q) {
      const long id = pair_index(p, q, n);
      g.value[id] = -(fx.points[p] - fx.points[q]).norm();
      // A finger on the box boundary is outside B_3: non-caging (Proposition 5).
      g.exit[id] = decomposition.on_box_boundary[p] || decomposition.on_box_boundary[q];
    }
  }
  if (bounded) {
    g.excluded.assign(pairs, 0);
    for (int p = 0; p < n; ++p)
      for (int q = p; q < n; ++q) g.excluded[pair_index(p, q, n)] = point_in_outer[p] || point_in_outer[q];
  }
  long subproblems = pairs;
  g.edges.reserve(decomposition.fine_edges.size() * static_cast<std::size_t>(n));
  if (bounded) g.edge_joins.reserve(g.edges.capacity());
  for (std::size_t k = 0; k < decomposition.fine_edges.size(); ++k) {
    throw_if_cancelled();
    progress.step(done += n, work);
    const auto [p1, p2] = decomposition.fine_edges[k];
    for (int q = 0; q < n; ++q) {
      const double m = point_segment_distance<D>(fx.points[q], fx.points[p1], fx.points[p2]);
      g.edges.push_back({static_cast<int>(pair_index(p1, q, n)), static_cast<int>(pair_index(p2, q, n)), -m});
      if (bounded) g.edge_joins.push_back(edge_in_outer[k] ? 0 : 1);
      ++subproblems;
    }
  }
  stretch.solution = solve_bottleneck(g, kRoadmapTolerance);
  result.stats.workspace_cells_fine = static_cast<int>(fx.cells.size());
  result.stats.roadmap_vertices += pairs;
  result.stats.subproblems += subproblems;
  has_stretch = true;
}

template <int D>
void Engine<D>::report(CageMode mode) {
  const bool sq = mode == CageMode::kSqueeze;
  const BottleneckGraph& g = sq ? squeeze.graph : stretch.graph;
  const BottleneckSolution& s = sq ? squeeze.solution : stretch.solution;
  const int n = sq ? squeeze.cells : stretch.points;
  const double scale = normalization.scale;

  // Representative: least value in the set (greatest distance for stretch), lowest index on ties.
  std::vector<long> rep(s.set_count, -1);
  for (long v = 0; v < g.vertex_count(); ++v) {
    const int k = s.set_of_vertex[v];
    if (k < 0) continue;
    if (rep[k] < 0 || g.value[v] < g.value[rep[k]]) rep[k] = v;
  }
  // Decode pair ids.
  std::vector<std::pair<int, int>> decode(g.vertex_count());
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) decode[pair_index(a, b, n)] = {a, b};

  // Finger regions: solution sets on ordered pairs (the graph above identifies
  // (a, b) with (b, a)); the region of the representative's ordered set.
  DisjointSets ordered(n * n);
  for (std::size_t k = 0; k < g.edges.size(); ++k) {
    const auto& e = g.edges[k];
    if (!g.excluded.empty() && (g.excluded[e.u] || g.excluded[e.v])) continue;
    if (!g.edge_joins.empty() && !g.edge_joins[k]) continue;
    const double c = s.critical[e.u];
    if (!(e.weight < c - kRoadmapTolerance && e.weight < s.critical[e.v] - kRoadmapTolerance)) continue;
    const auto [a0, b0] = decode[e.u];
    const auto [a1, b1] = decode[e.v];
    // The edge moves one finger; find which pairing of the endpoints is the move.
    auto link = [&](int x0, int y0, int x1, int y1) {
      ordered.unite(x0 * n + y0, x1 * n + y1);
      ordered.unite(y0 * n + x0, y1 * n + x1);
    };
    if (a0 == a1 || b0 == b1) link(a0, b0, a1, b1);
    else if (a0 == b1) link(b0, a0, a1, b1);
    else link(a0, b0, b1, a1);  // b0 == a1
  }

  // A vertex's least placement (squeeze: the closest points of its two
  // cells; stretch: its two fine points), user frame.
  auto placement_of = [&](long v) -> Placement {
    const auto [a, b] = decode[v];
    if (!sq) return {normalization.to_user(decomposition.fine.points[a]), normalization.to_user(decomposition.fine.points[b])};
    const CellComplex<D>& cx = decomposition.coarse;
    const auto pd =
        polytope_distance<D>(gather<D>(cx.points, cx.cells[a].vertices), gather<D>(cx.points, cx.cells[b].vertices));
    return {normalization.to_user(pd.point_a), normalization.to_user(pd.point_b)};
  };
  const double sign = sq ? 1.0 : -1.0;  // stretch values are negated distances

  // Section 2.4: the grasps each set's fingers converge to, and how many
  // configuration cells lead to one alone.
  DescentStates& states = sq ? squeeze.states : stretch.states;
  std::vector<int>& grasp_of_minimum = sq ? squeeze.grasp_of_minimum : stretch.grasp_of_minimum;
  states = descent_states(g, s, kRoadmapTolerance);
  std::vector<std::vector<SolutionSet::Grasp>> grasps(s.set_count);
  std::vector<long> ambiguous(s.set_count, 0);
  std::vector<long> first_grasp_vertex(s.set_count, -1);  // the lowest grasp: the representative, computed once
  for (std::size_t i = 0; i < states.minimum_vertex.size(); ++i) {
    const int v = states.minimum_vertex[i];
    auto& list = grasps[states.minimum_set[i]];
    if (list.empty()) first_grasp_vertex[states.minimum_set[i]] = v;
    grasp_of_minimum.push_back(static_cast<int>(list.size()));
    list.push_back({placement_of(v), sign * g.value[v] * scale, 0});
  }
  for (long v = 0; v < g.vertex_count(); ++v) {
    const int m = states.minimum_of_vertex[v];
    if (m >= 0) ++grasps[states.minimum_set[m]][grasp_of_minimum[m]].unique_cells;
    else if (m == DescentStates::kSeveral) ++ambiguous[s.set_of_vertex[v]];
  }

  std::vector<SolutionSet> found;
  std::vector<long> tie;
  for (int k = 0; k < s.set_count; ++k) {
    const long v = rep[k];
    const auto [a, b] = decode[v];
    SolutionSet out;
    out.mode = mode;
    out.critical_value = sign * s.critical[v] * scale;
    out.representative_dispersion = sign * g.value[v] * scale;
    out.quality = std::abs(out.critical_value - out.representative_dispersion);
    out.representative = first_grasp_vertex[k] == v ? grasps[k].front().placement : placement_of(v);
    out.grasps = std::move(grasps[k]);
    out.ambiguous_cells = ambiguous[k];
    out.finger_cells.resize(2);
    const int root = ordered.find(a * n + b);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        if (ordered.find(i * n + j) == root) {
          out.finger_cells[0].push_back(i);
          out.finger_cells[1].push_back(j);
        }
    for (auto& cells : out.finger_cells) {
      std::sort(cells.begin(), cells.end());
      cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    }
    found.push_back(std::move(out));
    tie.push_back(v);
  }
  std::vector<int>& ids = sq ? squeeze_set_id : stretch_set_id;
  ids.assign(s.set_count, -1);
  for (int k : internal::report_order(found, tie)) {
    SolutionSet out = found[k];
    out.id = static_cast<int>(result.solution_sets.size());
    ids[k] = out.id;
    result.solution_sets.push_back(std::move(out));
  }
}

namespace {

// CellComplex::locate among the cells whose label is 0 (labels empty: all cells).
template <int D>
int locate_off_outer(const CellComplex<D>& cx, const std::vector<char>& in_outer, const Vec<D>& p,
                     double tol = 1e-12) {
  if (in_outer.empty()) return cx.locate(p, tol);
  int best = -1;
  double best_violation = std::numeric_limits<double>::infinity();
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) {
    if (in_outer[c]) continue;
    const auto& cell = cx.cells[c];
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < cell.normals.size() && worst <= tol; ++k)
      worst = std::max(worst, cell.normals[k].dot(p) - cell.offsets[k]);
    if (worst > tol) continue;
    if (worst < 0.0) return c;
    if (worst < best_violation) best_violation = worst, best = c;
  }
  return best;
}

// The cells holding the two fingers (-1: outside the box), among the cells
// off the outer bound (labels in_outer) when all_shapes.
template <int D>
std::array<int, 2> locate_fingers(const CellComplex<D>& cx, const std::vector<char>& in_outer, bool all_shapes,
                                  const Vec<D>& x1, const Vec<D>& x2) {
  static const std::vector<char> none;
  const auto& skip = all_shapes ? in_outer : none;
  return {locate_off_outer<D>(cx, skip, x1), locate_off_outer<D>(cx, skip, x2)};
}

}  // namespace

template <int D>
TwoFingerCaging::ModeAnswer Engine<D>::uncaged(const Vec<D>& x1, const Vec<D>& x2) const {
  TwoFingerCaging::ModeAnswer answer;
  answer.dispersion = (x1 - x2).norm() * normalization.scale;
  return answer;
}

template <int D>
TwoFingerCaging::ModeAnswer Engine<D>::query_squeeze(const Vec<D>& x1, const Vec<D>& x2, bool all_shapes) const {
  TwoFingerCaging::ModeAnswer answer = uncaged(x1, x2);
  const double delta = (x1 - x2).norm();
  const auto [a, b] = locate_fingers<D>(decomposition.coarse, decomposition.coarse_in_outer, all_shapes, x1, x2);
  if (a < 0 || b < 0) return answer;  // outside the box (or inside P+): non-caging
  const long v = pair_index(a, b, squeeze.cells);
  const double critical = squeeze.solution.critical[v];
  const int set = squeeze.solution.set_of_vertex[v];
  // Equation (3.2): the placement reaches the cell's vertex below delta. For
  // P- alone every vertex counts (its critical value is P-'s maximal distance).
  const bool vertex_ok = all_shapes ? set >= 0 : std::isfinite(critical);
  if (vertex_ok && delta < critical - kRoadmapTolerance) {
    answer.caged = true;
    answer.critical_value = critical * normalization.scale;
    if (set >= 0) answer.solution_set = squeeze_set_id[set];
    if (const int m = squeeze.states.minimum_of_vertex[v]; m >= 0) answer.grasp = squeeze.grasp_of_minimum[m];
  }
  return answer;
}

namespace {

// Barycentric coordinates of x in the simplex with the given vertices.
template <int D>
std::vector<double> barycentric(const std::vector<Vec<D>>& simplex, const Vec<D>& x) {
  Eigen::Matrix<double, D, D> m;
  for (int i = 0; i < D; ++i) m.col(i) = simplex[i + 1] - simplex[0];
  const Vec<D> mu = m.partialPivLu().solve(x - simplex[0]);
  std::vector<double> out(D + 1);
  double sum = 0.0;
  for (int i = 0; i < D; ++i) out[i + 1] = std::max(0.0, mu(i)), sum += out[i + 1];
  out[0] = std::max(0.0, 1.0 - sum);
  const double total = std::accumulate(out.begin(), out.end(), 0.0);
  for (double& w : out) w /= total;
  return out;
}

}  // namespace

// Successive projection (Corollary 8, section 3.7): push the placement to a
// vertex of its configuration cell without the distance dropping below its value.
template <int D>
TwoFingerCaging::ModeAnswer Engine<D>::query_stretch(const Vec<D>& x1, const Vec<D>& x2, bool all_shapes) const {
  TwoFingerCaging::ModeAnswer answer = uncaged(x1, x2);
  const double delta = (x1 - x2).norm();
  const CellComplex<D>& fx = decomposition.fine;
  const auto [c1, c2] = locate_fingers<D>(fx, decomposition.fine_in_outer, all_shapes, x1, x2);
  if (c1 < 0 || c2 < 0) return answer;
  std::vector<int> f1 = fx.cells[c1].vertices, f2 = fx.cells[c2].vertices;
  std::vector<double> l1 = barycentric<D>(gather<D>(fx.points, f1), x1);
  std::vector<double> l2 = barycentric<D>(gather<D>(fx.points, f2), x2);
  auto drop_zeros = [](std::vector<int>& ids, std::vector<double>& w) {
    std::vector<int> keep_ids;
    std::vector<double> keep_w;
    for (std::size_t i = 0; i < ids.size(); ++i)
      if (w[i] > 1e-15) keep_ids.push_back(ids[i]), keep_w.push_back(w[i]);
    if (keep_ids.empty()) {  // cannot happen for weights summing to one; keep the largest
      const auto k = std::max_element(w.begin(), w.end()) - w.begin();
      keep_ids = {ids[k]};
      keep_w = {1.0};
    }
    ids = std::move(keep_ids);
    w = std::move(keep_w);
  };
  drop_zeros(f1, l1);
  drop_zeros(f2, l2);
  while (f1.size() > 1 || f2.size() > 1) {
    const auto pd = polytope_distance<D>(gather<D>(fx.points, f1), gather<D>(fx.points, f2));
    // Current point in the face: y = x (weights l1, l2); source s = the minimizer.
    Vec<D> y1 = Vec<D>::Zero(), y2 = Vec<D>::Zero();
    for (std::size_t i = 0; i < f1.size(); ++i) y1 += l1[i] * fx.points[f1[i]];
    for (std::size_t i = 0; i < f2.size(); ++i) y2 += l2[i] * fx.points[f2[i]];
    const double dy = (y1 - y2).norm();
    if (dy - pd.distance <= kRoadmapTolerance) {
      // y minimizes the distance on this face: the whole face is above dy; go to a vertex.
      f1 = {f1[std::max_element(l1.begin(), l1.end()) - l1.begin()]};
      f2 = {f2[std::max_element(l2.begin(), l2.end()) - l2.begin()]};
      l1 = {1.0};
      l2 = {1.0};
      break;
    }
    // Ray from s through y to the face boundary: beyond y the distance only grows (convexity).
    double t = std::numeric_limits<double>::infinity();
    auto limit = [&t](const std::vector<double>& ly, const std::vector<double>& ls) {
      for (std::size_t i = 0; i < ly.size(); ++i) {
        const double dir = ly[i] - ls[i];
        if (dir < 0.0) t = std::min(t, ls[i] / (ls[i] - ly[i]));
      }
    };
    limit(l1, pd.weights_a);
    limit(l2, pd.weights_b);
    if (!std::isfinite(t)) break;
    for (std::size_t i = 0; i < l1.size(); ++i) l1[i] = std::max(0.0, pd.weights_a[i] + t * (l1[i] - pd.weights_a[i]));
    for (std::size_t i = 0; i < l2.size(); ++i) l2[i] = std::max(0.0, pd.weights_b[i] + t * (l2[i] - pd.weights_b[i]));
    // Snap the coordinate that hit zero exactly.
    auto snap = [](std::vector<double>& w) {
      const double sum = std::accumulate(w.begin(), w.end(), 0.0);
      for (double& x : w) x = x / sum < 1e-12 ? 0.0 : x / sum;
    };
    snap(l1);
    snap(l2);
    const std::size_t before = f1.size() + f2.size();
    drop_zeros(f1, l1);
    drop_zeros(f2, l2);
    if (f1.size() + f2.size() == before) {
      // No coordinate vanished (numerical corner case): drop the smallest weight.
      auto& w = (f1.size() > 1) ? l1 : l2;
      auto& ids = (f1.size() > 1) ? f1 : f2;
      const auto k = std::min_element(w.begin(), w.end()) - w.begin();
      w.erase(w.begin() + k);
      ids.erase(ids.begin() + k);
      snap(w);
    }
  }
  const long v = pair_index(f1[0], f2[0], stretch.points);
  const double minimal = -stretch.solution.critical[v];
  const int set = stretch.solution.set_of_vertex[v];
  const bool vertex_ok = all_shapes ? set >= 0 : std::isfinite(minimal);
  if (vertex_ok && delta > minimal + kRoadmapTolerance) {
    answer.caged = true;
    answer.critical_value = minimal * normalization.scale;
    if (set >= 0) answer.solution_set = stretch_set_id[set];
    if (const int m = stretch.states.minimum_of_vertex[v]; m >= 0) answer.grasp = stretch.grasp_of_minimum[m];
  }
  return answer;
}

struct TwoFingerCaging::Impl : internal::EngineByDimension<Engine> {
  const Object* object = nullptr;
  std::string source;
};

namespace {

template <int D, typename Shape>
std::unique_ptr<Engine<D>> build_engine(const Shape& shape, const CageOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto e = std::make_unique<Engine<D>>();
  e->result.dimension = D;
  e->result.fingers = 2;
  Workspace<D> workspace = make_workspace<D>(shape, options.decomposition);
  e->normalization = workspace.normalization;
  e->decomposition = std::move(workspace.decomposition);
  e->label_outer();
  if (options.before_roadmap) {
    const auto& d = e->decomposition;
    options.before_roadmap(estimate_two_finger_roadmaps(
        static_cast<long>(d.coarse.cells.size()), static_cast<long>(d.coarse.facets.size()),
        static_cast<long>(d.fine.points.size()), static_cast<long>(d.fine_edges.size()), options.squeeze,
        options.stretch));
  }
  if (options.squeeze) e->build_squeeze();
  if (options.stretch) e->build_stretch();
  if (options.squeeze) e->report(CageMode::kSqueeze);
  if (options.stretch) e->report(CageMode::kStretch);
  e->result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

template <int D>
Vec<D> finger_point(const Eigen::VectorXd& x, int finger) {
  if (x.size() != D)
    throw InputError("placement: finger " + std::to_string(finger + 1) + " has " + std::to_string(x.size()) +
                     " coordinates, expected " + std::to_string(D));
  for (int i = 0; i < D; ++i)
    if (!std::isfinite(x(i)))
      throw InputError("placement: finger " + std::to_string(finger + 1) + " coordinate " + std::to_string(i + 1) +
                       " is not finite");
  return x;
}

template <int D>
TwoFingerCaging::QueryAnswer query_engine(const Engine<D>& e, const Placement& placement) {
  if (placement.size() != 2)
    throw InputError("placement: " + std::to_string(placement.size()) + " fingers given, expected 2");
  Vec<D> x[2];
  for (int i = 0; i < 2; ++i) {
    x[i] = e.normalization.to_normalized(finger_point<D>(placement[i], i));
    const double h = e.decomposition.box_half_width;
    const bool in_box = x[i].cwiseAbs().maxCoeff() <= h;
    if (in_box && e.decomposition.fine.locate(x[i], 1e-12) < 0)
      throw InputError("placement: finger " + std::to_string(i + 1) +
                       (e.bounded ? " is inside the object's inner bound" : " is inside the object"));
  }
  TwoFingerCaging::QueryAnswer answer;
  answer.squeeze.dispersion = answer.stretch.dispersion = (x[0] - x[1]).norm() * e.normalization.scale;
  if (!e.bounded) {
    if (e.has_squeeze) answer.squeeze = e.query_squeeze(x[0], x[1], false);
    if (e.has_stretch) answer.stretch = e.query_stretch(x[0], x[1], false);
    return answer;
  }
  // Section 5.2: every shape between the bounds needs every finger off the
  // outer bound's interior; P- alone is the fundamental query.
  TwoFingerCaging::InnerAnswer inner;
  inner.squeeze = answer.squeeze;
  inner.stretch = answer.stretch;
  for (int i = 0; i < 2; ++i) {
    const bool in_box = x[i].cwiseAbs().maxCoeff() <= e.decomposition.box_half_width;
    if (in_box && locate_off_outer<D>(e.decomposition.fine, e.decomposition.fine_in_outer, x[i]) < 0)
      inner.fingers_in_outer.push_back(i + 1);
  }
  if (e.has_squeeze) inner.squeeze = e.query_squeeze(x[0], x[1], false);
  if (e.has_stretch) inner.stretch = e.query_stretch(x[0], x[1], false);
  if (inner.fingers_in_outer.empty()) {
    if (e.has_squeeze) answer.squeeze = e.query_squeeze(x[0], x[1], true);
    if (e.has_stretch) answer.stretch = e.query_stretch(x[0], x[1], true);
  }
  answer.inner = std::move(inner);
  return answer;
}

}  // namespace

TwoFingerCaging::TwoFingerCaging(const Object& object, const CageOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->make(object.dimension, [&](auto d) { return build_engine<decltype(d)::value, Object>(object, options); });
}
TwoFingerCaging::TwoFingerCaging(const ShapeBounds& bounds, const CageOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate_shape_bounds(bounds);
  impl_->make(bounds.outer.dimension,
              [&](auto d) { return build_engine<decltype(d)::value, ShapeBounds>(bounds, options); });
}
TwoFingerCaging::~TwoFingerCaging() = default;
TwoFingerCaging::TwoFingerCaging(TwoFingerCaging&&) noexcept = default;
TwoFingerCaging& TwoFingerCaging::operator=(TwoFingerCaging&&) noexcept = default;

const CageResult& TwoFingerCaging::result() const {
  return impl_->visit([](const auto& e) -> const CageResult& { return e.result; });
}

TwoFingerCaging::QueryAnswer TwoFingerCaging::query(const Placement& placement) const {
  return impl_->visit([&](const auto& e) { return query_engine(e, placement); });
}

}  // namespace caging
