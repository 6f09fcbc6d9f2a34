// Robust caging (thesis chapter VIII) in 2D, and in 3D with the rotation
// about a fixed axis (section 8.7): the global roadmap of the lower bound of
// the deformation measure, the single-source bottleneck search from the
// exits, and the second roadmap of the upper bound that groups the robust
// nodes into solution sets (section 8.6, steps 1-5). One engine, templated
// on the dimension D: only the formation type (AxisFormation in 3D), the
// regions (polytopes and planar facets in 3D) and the exits (2 D slabs)
// differ; the rotation stays a unit 2-vector in both.
//
// The roadmap. A configuration cell K is a product of n workspace cells (the
// convex partition of box minus object, plus 2 D exit slabs laid over it).
// Its nodes are (K, j), one per rotation piece R_j: the sublevel set
// S_Kj(l) = {x in K : delta^j(x) <= l} is convex (Proposition 22), empty
// below the node's value min_K delta^j. {x in K : lower(x) <= l} is the union
// of the S_Kj(l), so (the nerve of a union of convex sets) two placements are
// joined at level l exactly when a chain of pairwise meeting sets joins
// them. S_Kj and S_Kk meet from the level of (KP)_{j,k} over K (section 8.4);
// S_Kj and S_K'j of configuration cells differing in one finger's cell meet
// from the minimum of delta^j over K ∩ K' (finger i on the shared facet or
// overlap; a transition part, 8.5). Pairs S_Kj, S_K'k with j != k meet only
// where S_Kj and S_Kk also meet, so they add nothing; several fingers
// changing cell at once is a limit of single changes. The bottleneck
// distance to an exit on this graph is therefore lower*(x) for the nodes,
// and every subproblem's value is a certified lower bound, so the computed
// tolerance is never above the true one.
//
// Exits. The 2 D slabs {x in box : +-x_k >= 1} miss the object (it lies in
// the unit ball): a placement with every finger in one slab translates away
// at constant deformation, and from there (free plane) the formation is
// reached without exceeding it: exit nodes have critical value = value.
// Conversely (section 8.2) while delta <= l a finger reaching the box's
// boundary has every finger within d_f + 2 l of it, hence in one slab when
// l <= cap = (B - 1 - d_f) / 2: escapes below the cap are all seen inside
// the box. Tolerances are reported as min(computed, cap).
//
// Speed: every node is solved up front (on threads); the edges lazily. A
// node's critical value is at least its value and an edge's weight at least
// both ends' values, so an edge waits in the queue at that floor and is
// solved only if its target is still above it when it comes first, and not
// at all when a cheap upper bound at a node's point already reaches it.
#include "caging/roadmaps/robust_caging.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <string>
#include <thread>
#include <tuple>

#include <Eigen/Geometry>

#include "caging/decomposition/convex_cover.h"
#include "caging/decomposition/workspace.h"
#include "caging/geometry/normalization.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/geometry/closest_on_triangle.h"
#include "caging/geometry/half_spaces.h"
#include "caging/solvers/deformation_subproblem.h"
#include "caging/support/cancellation.h"
#include "caging/support/progress.h"
#include "caging/support/disjoint_sets.h"
#include "caging/support/error.h"

namespace caging {
namespace {

using V2 = Eigen::Vector2d;
constexpr double kInf = std::numeric_limits<double>::infinity();
// A node cages when its critical value exceeds its value by more than this
// (normalized units): values equal in exact arithmetic must not make a cage.
constexpr double kMargin = 1e-8;
// An edge whose weight is within this of its floor settles at the floor
// (normalized units). Rounding the weight down is safe (it can only lower a
// critical value) and keeps a node's equal-in-exact-arithmetic edges from
// being solved one after another for 1e-10 differences.
constexpr double kSettle = 1e-9;

}  // namespace

template <int D>
struct RobustEngine {
  using Vec = Eigen::Matrix<double, D, 1>;
  RobustResult result;
  Normalization<D> normalization;
  FormationOf<D> formation;  // centred and normalized
  DeformationNorm norm = DeformationNorm::kTwo;
  Object object;  // the object, or the inner bound P- (fingers may not enter it)
  std::optional<Object> outer;  // shape bounds only: P+ (a finger inside it may be inside the object)
  std::vector<char> excluded;   // per workspace cell: inside P+ (no solution set holds a finger there)
  CellComplex<D> cx;  // the partition with the exit slabs laid over it
  int partition_cells = 0;
  int W = 0, n = 0, m = 0, M = 0;
  double box = 0.0, cap = 0.0;
  std::vector<ConvexRegionOf<D>> cell_regions, facet_regions;
  std::vector<ConvexRegionOf<2>> pieces, samples;
  std::vector<std::vector<std::pair<int, int>>> neighbours;  // per cell: (facet, other cell)
  std::vector<long> power;                                   // W^i
  // The lower roadmap: per node (K m + j).
  std::vector<double> value, critical;
  std::vector<char> known;
  std::vector<Vec> node_points;  // node * n + i
  std::vector<double> node_upper;  // the objective at the node's point (>= its min of delta^j)
  std::vector<V2> node_rotation;   // the rotation there (in R_j)
  // The second roadmap: per kept upper node, its set.
  struct UpperNode {
    long cell = 0;
    int sample = 0;
    double value = 0.0;     // delta-bar^j at its point (a true upper value)
    double tolerance = 0.0; // lower* at its point
    std::vector<Vec> point;
    int set = -1;  // the union-find root, then the reported set's id (-1: none)
  };
  std::vector<UpperNode> upper_nodes;

  [[nodiscard]] int digit(long K, int i) const { return static_cast<int>((K / power[i]) % W); }
  [[nodiscard]] bool is_exit(long K) const {
    const int c = digit(K, 0);
    if (c < partition_cells) return false;
    for (int i = 1; i < n; ++i)
      if (digit(K, i) != c) return false;
    return true;
  }
  [[nodiscard]] std::vector<const ConvexRegionOf<D>*> fingers_of(long K) const {
    std::vector<const ConvexRegionOf<D>*> f(n);
    for (int i = 0; i < n; ++i) f[i] = &cell_regions[digit(K, i)];
    return f;
  }
  DeformationSolutionOf<D> solve(std::vector<const ConvexRegionOf<D>*> fingers,
                                 std::vector<const ConvexRegionOf<2>*> rotations, long& counter) {
    const DeformationSolutionOf<D> s =
        solve_deformation_subproblem(DeformationSubproblemOf<D>{&formation, norm, std::move(fingers), std::move(rotations)});
    ++counter;
    result.stats.newton_steps += s.newton_steps;
    if (!s.converged) ++result.stats.numerical_failures;
    return s;
  }
  [[nodiscard]] double capped_critical(long node) const {
    return known[node] ? std::min(critical[node], cap) : cap;
  }

  void validate(const RobustOptions& options) const;
  void build_cells(const Object* obj, const ShapeBounds* bounds, const RobustOptions& options);
  void run(const RobustOptions& options);
  void ensure_node(long node);
  [[nodiscard]] DeformationSolutionOf<D> node_solution(long node) const;
  void store_node(long node, const DeformationSolutionOf<D>& s);
  void evaluate_nodes(int threads);
  void propagate();
  double kp_weight(double floor, long u, long v);
  double transition_weight(double floor, long u, long v, long f, int i);
  std::vector<long> robust_nodes();
  [[nodiscard]] double lower_star(long K, const std::vector<Vec>& x) const;
  void upper_roadmap(const std::vector<long>& robust);
  void report_sets();
  [[nodiscard]] std::vector<int> locate_fingers(const std::vector<Vec>& x) const;
  [[nodiscard]] RobustAnswer query(const Placement& placement) const;
};

namespace {

// The formation of the options for this dimension.
template <int D>
const FormationOf<D>& given_formation(const RobustOptions& options) {
  if constexpr (D == 2) return options.formation;
  else return options.formation_3d;
}

}  // namespace

template <int D>
void RobustEngine<D>::validate(const RobustOptions& options) const {
  const FormationOf<D>& formation_given = given_formation<D>(options);
  const auto& o = formation_given.points;
  const std::string coordinates = D == 2 ? "x1,y1,x2,y2,..." : "x1,y1,z1,x2,y2,z2,...";
  if (o.size() < 2) throw InputError("--formation: give at least 2 fingers (" + coordinates + "), got " + std::to_string(o.size()));
  for (std::size_t i = 0; i < o.size(); ++i)
    if (!o[i].allFinite())
      throw InputError("--formation: finger " + std::to_string(i + 1) + " has a non-finite coordinate");
  if (formation_given.diameter() <= 0.0) throw InputError("--formation: all fingers are at one point");
  if (options.m < kMinRotationPieces)
    throw InputError("--m: " + std::to_string(options.m) + " is below " + std::to_string(kMinRotationPieces) +
                     " (the pieces covering the circle must keep the origin out)");
  if (options.threads < 1) throw InputError("--threads: " + std::to_string(options.threads) + " is below 1");
  if (options.M < kMinRotationSamples)
    throw InputError("--M: " + std::to_string(options.M) + " is below " + std::to_string(kMinRotationSamples));
}

// Step 1: the workspace's convex partition (box raised so that the cap is at
// least the thesis's epsilon* = max(d_o, d_f) ||(1, ..., 1)||_p), the exit
// slabs, and the regions the subproblems use. With shape bounds (8.6.1) the
// free space is that of P- (the more spacious, for the tolerances), its
// cells cut along P+ so that those inside P+ can be left out of the sets.
template <int D>
void RobustEngine<D>::build_cells(const Object* obj, const ShapeBounds* bounds, const RobustOptions& options) {
  const Object& framed = bounds != nullptr ? bounds->outer : *obj;
  if constexpr (D == 2) normalization = normalization_2d(framed);
  else normalization = normalization_3d(framed);
  const FormationOf<D>& given = given_formation<D>(options);
  n = given.size();
  m = options.m;
  M = options.M;
  norm = options.norm;
  // A similarity with a uniform scale: the axis is the same in both frames.
  if constexpr (D == 3) formation.set_axis(given.axis());
  Vec mean = Vec::Zero();
  for (const auto& p : given.points) mean += p;
  mean /= n;
  for (const auto& p : given.points) formation.points.push_back((p - mean) / normalization.scale);
  const double d_f = formation.diameter();
  const double ones = norm == DeformationNorm::kOne ? n : norm == DeformationNorm::kTwo ? std::sqrt(double(n)) : 1.0;
  DecompositionOptions decomposition = options.decomposition;
  decomposition.box_half_width = std::max(decomposition.box_half_width, 1.0 + d_f + 2.0 * ones * std::max(2.0, d_f));
  box = decomposition.box_half_width;
  const Workspace<D> ws =
      bounds != nullptr ? make_workspace<D>(*bounds, decomposition) : make_workspace<D>(*obj, decomposition);
  if (ws.normalization.scale != normalization.scale || ws.normalization.center != normalization.center) {
    normalization = ws.normalization;  // the workspace's frame rules; the formation follows it
    formation.points.clear();
    for (const auto& p : given.points) formation.points.push_back((p - mean) / normalization.scale);
  }
  cap = (box - 1.0 - formation.diameter()) / 2.0;
  partition_cells = static_cast<int>(ws.decomposition.coarse.cells.size());
  excluded.assign(partition_cells + 2 * D, 0);
  for (int c = 0; c < partition_cells && c < static_cast<int>(ws.decomposition.coarse_in_outer.size()); ++c)
    excluded[c] = ws.decomposition.coarse_in_outer[c];
  std::vector<HalfSpaces<D>> slabs;
  for (int k = 0; k < D; ++k)
    for (double sign : {1.0, -1.0}) {
      HalfSpaces<D> s = box_half_spaces<D>(box);
      Vec u = Vec::Zero();
      u(k) = -sign;
      s.normals.push_back(u);
      s.offsets.push_back(-1.0);
      slabs.push_back(std::move(s));
    }
  cx = with_overlaid_cells<D>(ws.decomposition.coarse, slabs);
  W = static_cast<int>(cx.cells.size());
  // The node guard, before anything of the roadmap's size is allocated (and
  // before W^n can overflow).
  double nodes_wanted = m;
  for (int i = 0; i < n; ++i) nodes_wanted *= W;
  if (nodes_wanted > static_cast<double>(options.max_nodes))
    throw InputError("robust: the roadmap would have " + std::to_string(static_cast<long long>(nodes_wanted)) + " nodes (" +
                     std::to_string(W) + " cells ^ " + std::to_string(n) + " fingers x m = " + std::to_string(m) +
                     "), more than " + std::to_string(options.max_nodes) + "; use fewer fingers or a smaller m");
  auto region_of = [&](const std::vector<int>& ids) {
    std::vector<Vec> pts;
    for (int v : ids) pts.push_back(cx.points[v]);
    return make_convex_region(pts);
  };
  for (const auto& c : cx.cells) {
    cell_regions.push_back(region_of(c.vertices));
    std::vector<Vec> out;
    for (int v : c.vertices) out.push_back(normalization.to_user(cx.points[v]));
    if constexpr (D == 2) result.cells.push_back(std::move(out));
    else result.cells_3d.push_back(std::move(out));
  }
  neighbours.assign(W, {});
  for (std::size_t f = 0; f < cx.facets.size(); ++f) {
    facet_regions.push_back(region_of(cx.facets[f].vertices));
    const auto [a, b] = cx.facets[f].cells;
    neighbours[a].emplace_back(static_cast<int>(f), b);
    neighbours[b].emplace_back(static_cast<int>(f), a);
  }
  for (auto& nb : neighbours) std::sort(nb.begin(), nb.end());
  for (const auto& p : rotation_pieces(m)) pieces.push_back(make_convex_region(p));
  for (const auto& r : rotation_samples(M)) samples.push_back(make_convex_region(std::vector<V2>{r}));
  power.assign(n + 1, 1);
  for (int i = 1; i <= n; ++i) power[i] = power[i - 1] * W;
  const long nodes = power[n] * m;
  value.assign(nodes, 0.0);
  critical.assign(nodes, kInf);
  known.assign(nodes, 0);
  node_points.assign(nodes * n, Vec::Zero());
  node_upper.assign(nodes, 0.0);
  node_rotation.assign(nodes, V2::Zero());
  result.stats.workspace_cells = W;
  result.stats.configuration_cells = power[n];
  result.stats.tolerance_cap = cap * normalization.scale;
}

// One node's subproblem (the minimum of delta^j over its cell). A pure
// function of the node, so evaluate_nodes may run it on any thread.
template <int D>
DeformationSolutionOf<D> RobustEngine<D>::node_solution(long node) const {
  return solve_deformation_subproblem(DeformationSubproblemOf<D>{&formation, norm, fingers_of(node / m), {&pieces[node % m]}});
}

template <int D>
void RobustEngine<D>::store_node(long node, const DeformationSolutionOf<D>& s) {
  value[node] = s.lower;
  node_upper[node] = s.value;
  node_rotation[node] = s.r[0];
  for (int i = 0; i < n; ++i) node_points[node * n + i] = s.x[i];
  known[node] = 1;
  ++result.stats.lower_nodes_evaluated;
  result.stats.newton_steps += s.newton_steps;
  if (!s.converged) ++result.stats.numerical_failures;
}

template <int D>
void RobustEngine<D>::ensure_node(long node) {
  if (!known[node]) store_node(node, node_solution(node));
}

// Every node, up front: the search reaches (nearly) all of them anyway, and
// they are independent, so threads share them (in blocks, each thread its
// own; stored in node order afterwards: nothing depends on the thread count).
template <int D>
void RobustEngine<D>::evaluate_nodes(int threads) {
  const long nodes = static_cast<long>(known.size());
  ProgressStage progress("robust roadmap: " + std::to_string(nodes) + " node subproblems");
  if (threads <= 1) {
    for (long node = 0; node < nodes; ++node) {
      if (node % 1024 == 0) {
        throw_if_cancelled();
        progress.step(node, nodes);
      }
      ensure_node(node);
    }
    return;
  }
  std::vector<DeformationSolutionOf<D>> solutions(nodes);
  std::atomic<long> next{0};
  std::atomic<bool> cancelled{false};
  auto work = [&] {
    constexpr long kBlock = 256;
    for (long start = next.fetch_add(kBlock); start < nodes && !cancelled; start = next.fetch_add(kBlock)) {
      if (cancellation_requested()) cancelled = true;
      progress.step(start, nodes);  // this thread's calls only report
      for (long node = start; node < std::min(nodes, start + kBlock); ++node) solutions[node] = node_solution(node);
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  throw_if_cancelled();
  for (long node = 0; node < nodes; ++node) store_node(node, solutions[node]);
}

// Steps 2-3: the lazy bottleneck Dijkstra from the exit nodes. A popped
// node does not solve its edges: it queues each at its floor max(c, value(v))
// (a lower bound of the candidate), and an edge is solved only when it comes
// first in the queue and v is still above that floor, so most edges into a
// node are dropped once the node is settled. Ties go by the entry's fields,
// so the result depends on nothing but the input.
template <int D>
void RobustEngine<D>::propagate() {
  // (key, u, v, edge): edge -1 for a node entry (u = v), -2 for (KP) within
  // the cell, else i * F + f for finger i crossing facet f.
  using Entry = std::tuple<double, long, long, long>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  const long F = static_cast<long>(cx.facets.size());
  for (int s = partition_cells; s < W; ++s) {
    long K = 0;
    for (int i = 0; i < n; ++i) K += s * power[i];
    for (int j = 0; j < m; ++j) {
      const long node = K * m + j;
      ensure_node(node);
      critical[node] = value[node];
      queue.emplace(value[node], node, node, -1);
    }
  }
  auto offer = [&](double c, long u, long v, long edge) {
    if (critical[v] <= c) return;
    ensure_node(v);
    const double floor = std::max(c, value[v]);
    if (value[v] < cap && floor < critical[v]) queue.emplace(floor, u, v, edge);
  };
  long popped = 0;
  const ProgressStage progress("robust roadmap: the search from the exits");
  while (!queue.empty()) {
    const auto [key, u, v, edge] = queue.top();
    queue.pop();
    if (key >= cap) break;
    if (++popped % 1024 == 0) throw_if_cancelled();
    if (edge == -1) {
      if (key > critical[u]) continue;
      const long K = u / m;
      const int j = static_cast<int>(u % m);
      for (int k = 0; k < m; ++k)
        if (k != j) offer(key, u, K * m + k, -2);
      for (int i = 0; i < n; ++i) {
        const int ci = digit(K, i);
        for (const auto& [f, other] : neighbours[ci])
          offer(key, u, (K + (static_cast<long>(other) - ci) * power[i]) * m + j, i * F + f);
      }
      continue;
    }
    if (critical[v] <= key) continue;  // settled at or below this floor meanwhile
    double candidate = std::max(key, edge == -2 ? kp_weight(key, u, v)
                                                : transition_weight(key, u, v, edge % F, static_cast<int>(edge / F)));
    if (candidate <= key + kSettle) candidate = key;
    if (candidate < critical[v] && candidate < cap) {
      critical[v] = candidate;
      queue.emplace(candidate, v, v, -1);
    }
  }
  result.stats.lower_subproblems = result.stats.lower_nodes_evaluated + result.stats.lower_edges_evaluated;
}

// (KP)_{j,k} over the cell of u = (K, j) and v = (K, k), or `floor` when a
// cheap upper bound shows the weight is at most it: max(delta^j, delta^k)
// at either node's point, each delta at a rotation of its piece.
template <int D>
double RobustEngine<D>::kp_weight(double floor, long u, long v) {
  const long K = u / m;
  const int j = static_cast<int>(u % m), k = static_cast<int>(v % m);
  for (long a : {u, v}) {
    const int other = a == u ? k : j;
    const std::vector<Vec> x(node_points.begin() + a * n, node_points.begin() + (a + 1) * n);
    const double ub = std::max(node_upper[a], deformation_at_rotation(formation, x, pieces[other].closest(node_rotation[a]), norm));
    if (ub <= floor + kSettle) return floor;
  }
  return solve(fingers_of(K), {&pieces[j], &pieces[k]}, result.stats.lower_edges_evaluated).lower;
}

// min of delta^j over the transition part of u = (K, j) and v = (K', j),
// finger i on facet f; or `floor` when either node's point with finger i
// moved onto the facet is at most it.
template <int D>
double RobustEngine<D>::transition_weight(double floor, long u, long v, long f, int i) {
  const int j = static_cast<int>(u % m);
  for (long a : {u, v}) {
    std::vector<Vec> z(node_points.begin() + a * n, node_points.begin() + (a + 1) * n);
    z[i] = facet_regions[f].closest(z[i]);
    if (deformation_at_rotation(formation, z, node_rotation[a], norm) <= floor + kSettle) return floor;
  }
  auto regions = fingers_of(u / m);
  regions[i] = &facet_regions[f];
  return solve(regions, {&pieces[j]}, result.stats.lower_edges_evaluated).lower;
}

// Nodes that cage (value below the tolerance) and, among them, those whose
// upper bound is below it too (the sufficient condition of Proposition 21).
template <int D>
std::vector<long> RobustEngine<D>::robust_nodes() {
  std::vector<long> robust;
  std::vector<Vec> x(n);
  for (long node = 0; node < static_cast<long>(known.size()); ++node) {
    // Reached nodes only: one the search never reached below the cap has
    // tolerance >= the cap, and leaving it out is safe.
    if (!known[node] || critical[node] == kInf) continue;
    const double tol = capped_critical(node);
    if (!(value[node] < tol - kMargin)) continue;
    bool inside_outer = false;
    for (int i = 0; i < n; ++i) inside_outer = inside_outer || excluded[digit(node / m, i)];
    if (inside_outer) continue;  // a finger there may be inside the object
    ++result.stats.caging_nodes;
    for (int i = 0; i < n; ++i) x[i] = node_points[node * n + i];
    if (deformation_upper(formation, x, norm, M) < tol - kMargin) robust.push_back(node);
  }
  result.stats.robust_nodes = static_cast<long>(robust.size());
  return robust;
}

// lower*(x) for x in K: min over j of max(lower^j(x), critical(K, j)), the
// pieces in increasing order of their critical value so that the pointwise
// bounds are solved only while they can lower the answer.
template <int D>
double RobustEngine<D>::lower_star(long K, const std::vector<Vec>& x) const {
  std::vector<std::pair<double, int>> order;
  for (int j = 0; j < m; ++j) order.emplace_back(capped_critical(K * m + j), j);
  std::sort(order.begin(), order.end());
  std::vector<ConvexRegionOf<D>> points;
  for (const auto& p : x) points.push_back(make_convex_region(std::vector<Vec>{p}));
  std::vector<const ConvexRegionOf<D>*> fingers;
  for (const auto& p : points) fingers.push_back(&p);
  double best = cap;
  for (const auto& [crit, j] : order) {
    if (crit >= best) break;
    const double f = solve_deformation_subproblem(DeformationSubproblemOf<D>{&formation, norm, fingers, {&pieces[j]}}).lower;
    best = std::min(best, std::max(f, crit));
  }
  return best;
}

// Steps 4-5: the second roadmap, of the upper bound, on the configuration
// cells that hold a robust node. Its nodes (K, r_s) carry the least
// delta-bar^s over K, measured at the solver's point with a feasible
// translation (so a true upper value); a node is kept when that is below
// lower* at its point. Kept nodes of one cell are joined through (KP) with
// the two fixed rotations, of neighbouring cells through the transition
// part, when the level is below both tolerances (Proposition 21); edges
// whose ends are already joined or whose bound max(values) is too high are
// not solved (the components do not depend on it).
template <int D>
void RobustEngine<D>::upper_roadmap(const std::vector<long>& robust) {
  std::vector<long> cells;
  for (long node : robust) cells.push_back(node / m);
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  result.stats.upper_cells = static_cast<int>(cells.size());
  std::vector<std::vector<int>> kept(cells.size(), std::vector<int>(M, -1));  // per cell, per sample: node id
  long& counter = result.stats.upper_subproblems;
  ProgressStage progress("robust roadmap: upper bounds of " + std::to_string(cells.size()) + " cells");
  for (std::size_t c = 0; c < cells.size(); ++c) {
    throw_if_cancelled();
    progress.step(static_cast<long long>(c), static_cast<long long>(cells.size()));
    const auto fingers = fingers_of(cells[c]);
    for (int s = 0; s < M; ++s) {
      const DeformationSolutionOf<D> sol = solve(fingers, {&samples[s]}, counter);
      if (sol.value >= cap) continue;
      const double tol = lower_star(cells[c], sol.x);
      if (!(sol.value < tol - kMargin)) continue;
      kept[c][s] = static_cast<int>(upper_nodes.size());
      upper_nodes.push_back({cells[c], s, sol.value, tol, sol.x, -1});
    }
  }
  DisjointSets sets(static_cast<int>(upper_nodes.size()));
  auto join = [&](int a, int b, auto&& weight) {
    if (a < 0 || b < 0 || sets.find(a) == sets.find(b)) return;
    const double level = std::min(upper_nodes[a].tolerance, upper_nodes[b].tolerance) - kMargin;
    if (std::max(upper_nodes[a].value, upper_nodes[b].value) >= level) return;
    if (weight() < level) sets.unite(a, b);
  };
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const auto fingers = fingers_of(cells[c]);
    // Nearby rotations first: they join most often, and joined pairs are skipped.
    for (int gap = 1; gap <= M / 2; ++gap)
      for (int s = 0; s < M; ++s) {
        const int t = (s + gap) % M;
        if (gap * 2 == M && t < s) continue;
        join(kept[c][s], kept[c][t], [&] { return solve(fingers, {&samples[s], &samples[t]}, counter).value; });
      }
    for (int i = 0; i < n; ++i) {
      const int ci = digit(cells[c], i);
      for (const auto& [f, other] : neighbours[ci]) {
        const long K2 = cells[c] + (static_cast<long>(other) - ci) * power[i];
        const auto at = std::lower_bound(cells.begin(), cells.end(), K2);
        if (at == cells.end() || *at != K2 || K2 < cells[c]) continue;
        const std::size_t c2 = static_cast<std::size_t>(at - cells.begin());
        auto regions = fingers;
        regions[i] = &facet_regions[f];
        for (int s = 0; s < M; ++s)
          join(kept[c][s], kept[c2][s], [&] { return solve(regions, {&samples[s]}, counter).value; });
      }
    }
  }
  for (std::size_t k = 0; k < upper_nodes.size(); ++k) upper_nodes[k].set = sets.find(static_cast<int>(k));
}

// Groups into solution sets, in the user's frame: tolerance = the least
// tolerance of its nodes, the representative = its node of least
// deformation; ordered by decreasing quality (ties: tolerance, then the
// representative's coordinates), numbered in that order.
template <int D>
void RobustEngine<D>::report_sets() {
  std::vector<int> roots;
  for (const auto& u : upper_nodes) roots.push_back(u.set);
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  const double scale = normalization.scale;
  std::vector<RobustSolutionSet> sets;
  for (int root : roots) {
    RobustSolutionSet set;
    set.tolerance = kInf;
    set.finger_cells.assign(n, {});
    const UpperNode* best = nullptr;
    for (const auto& u : upper_nodes) {
      if (u.set != root) continue;
      set.tolerance = std::min(set.tolerance, u.tolerance);
      if (best == nullptr || u.value < best->value) best = &u;
      for (int i = 0; i < n; ++i) set.finger_cells[i].push_back(digit(u.cell, i));
    }
    for (auto& cells : set.finger_cells) {
      std::sort(cells.begin(), cells.end());
      cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    }
    set.min_deformation = best->value;
    if (!(set.min_deformation < set.tolerance)) continue;  // a node's own tolerance was above the set's least
    set.quality = (set.tolerance - set.min_deformation) * scale;
    set.tolerance *= scale;
    set.min_deformation *= scale;
    for (const auto& p : best->point) set.representative.push_back(normalization.to_user(p));
    set.id = root;
    sets.push_back(std::move(set));
  }
  std::sort(sets.begin(), sets.end(), [](const RobustSolutionSet& a, const RobustSolutionSet& b) {
    if (a.quality != b.quality) return a.quality > b.quality;
    if (a.tolerance != b.tolerance) return a.tolerance > b.tolerance;
    for (std::size_t i = 0; i < a.representative.size(); ++i)
      for (int k = 0; k < a.representative[i].size(); ++k)
        if (a.representative[i](k) != b.representative[i](k)) return a.representative[i](k) < b.representative[i](k);
    return a.id < b.id;
  });
  std::vector<int> id_of_root(upper_nodes.size(), -1);
  for (std::size_t k = 0; k < sets.size(); ++k) {
    id_of_root[sets[k].id] = static_cast<int>(k);
    sets[k].id = static_cast<int>(k);
  }
  for (auto& u : upper_nodes) u.set = id_of_root[u.set];
  result.solution_sets = std::move(sets);
}

namespace {

// Strictly inside a polygon of the object (even-odd: its polygons are
// disjoint and none holds another). A finger on the boundary is outside.
bool inside_object(const Object& object, const V2& p) {
  for (const auto& poly : object.polygons) {
    bool in = false, on_edge = false;
    for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const V2& a = poly[i];
      const V2& b = poly[j];
      // Within rounding of the edge (a representative placed at a vertex lands a few ulps either side).
      const V2 e = b - a;
      const double t = e.squaredNorm() > 0.0 ? std::clamp((p - a).dot(e) / e.squaredNorm(), 0.0, 1.0) : 0.0;
      if ((p - (a + t * e)).norm() <= 1e-12 * (1.0 + p.norm())) on_edge = true;
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
        in = !in;
    }
    if (in && !on_edge) return true;
  }
  return false;
}

// Strictly inside the closed mesh: its winding number at p (the solid
// angles of its triangles, Van Oosterom and Strackee, summed over 4 pi) is
// 1 inside and 0 outside, and p is farther than rounding from every
// triangle (a finger on the boundary is outside).
bool inside_object(const Object& object, const Vec3& p) {
  const TriangleMesh& mesh = object.mesh;
  const double tol = 1e-12 * (1.0 + p.norm());
  double solid_angle = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3& A = mesh.vertices[t[0]];
    const Vec3& B = mesh.vertices[t[1]];
    const Vec3& C = mesh.vertices[t[2]];
    if ((closest_on_triangle(p, A, B, C) - p).norm() <= tol) return false;
    const Vec3 a = A - p, b = B - p, c = C - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    solid_angle += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return solid_angle / (4.0 * std::numbers::pi) > 0.5;
}

template <typename Point>
void check_outside(const Object& object, const std::vector<Point>& points, const std::string& what) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (inside_object(object, points[i]))
      throw InputError(what + ": finger " + std::to_string(i + 1) + " is inside the object");
}

}  // namespace

void check_fingers_outside(const Object& object, const std::vector<V2>& points, const std::string& what) {
  check_outside(object, points, what);
}

void check_fingers_outside(const Object& object, const std::vector<Vec3>& points, const std::string& what) {
  check_outside(object, points, what);
}
// The workspace cell of each finger (normalized), -1 outside the box.
template <int D>
std::vector<int> RobustEngine<D>::locate_fingers(const std::vector<Vec>& x) const {
  std::vector<int> c(n);
  for (int i = 0; i < n; ++i) {
    c[i] = cx.locate(x[i], 1e-9);
    if (c[i] < 0 && x[i].cwiseAbs().maxCoeff() <= box) c[i] = cx.locate(x[i], 1e-7);  // on the object's boundary
  }
  return c;
}

template <int D>
void RobustEngine<D>::run(const RobustOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  evaluate_nodes(options.threads);
  propagate();
  const auto lower_done = std::chrono::steady_clock::now();
  upper_roadmap(robust_nodes());
  report_sets();
  const auto end = std::chrono::steady_clock::now();
  RobustResult& r = result;
  r.fingers = n;
  r.norm = options.norm;
  r.m = options.m;
  r.M = options.M;
  r.dimension = D;
  if constexpr (D == 2) r.formation = options.formation;
  else r.formation_3d = options.formation_3d;
  r.stats.lower_seconds += std::chrono::duration<double>(lower_done - start).count();
  r.stats.upper_seconds = std::chrono::duration<double>(end - lower_done).count();
  r.stats.seconds = r.stats.lower_seconds + r.stats.upper_seconds;
}

namespace {

// The placement's fingers in the user's frame: D finite coordinates each.
template <int D>
std::vector<Eigen::Matrix<double, D, 1>> placement_points(const Placement& placement, int fingers) {
  if (static_cast<int>(placement.size()) != fingers)
    throw InputError("--placement: " + std::to_string(placement.size()) + " fingers for a formation of " +
                     std::to_string(fingers));
  std::vector<Eigen::Matrix<double, D, 1>> user(fingers);
  for (int i = 0; i < fingers; ++i) {
    if (placement[i].size() != D)
      throw InputError(D == 2 ? "--placement: robust caging is 2D (x,y per finger)"
                              : "--placement: the object is 3D (x,y,z per finger)");
    user[i] = placement[i];
    if (!user[i].allFinite()) throw InputError("--placement: finger " + std::to_string(i + 1) + " is not finite");
  }
  return user;
}

}  // namespace

template <int D>
RobustAnswer RobustEngine<D>::query(const Placement& placement) const {
  const std::vector<Vec> user = placement_points<D>(placement, n);
  std::vector<Vec> x(n);
  for (int i = 0; i < n; ++i) x[i] = normalization.to_normalized(user[i]);
  check_fingers_outside(object, user, "--placement");
  const double scale = normalization.scale;
  RobustAnswer a;
  const double delta = deformation_exact(formation, x, norm);
  a.deformation = delta * scale;
  const std::vector<int> cells = locate_fingers(x);
  double tol = 0.0;
  if (std::find(cells.begin(), cells.end(), -1) == cells.end()) {
    long K = 0;
    for (int i = 0; i < n; ++i) K += cells[i] * power[i];
    tol = lower_star(K, x);
    a.capped = tol >= cap;
    // The set: a kept upper node of K whose fixed rotation keeps x below
    // the tolerances (the segment to the node stays below them: convexity).
    for (const auto& u : upper_nodes) {
      if (u.cell != K || u.set < 0 || a.solution_set) continue;
      if (deformation_at_rotation(formation, x, samples[u.sample].origin, norm) < std::min(tol, u.tolerance) - kMargin)
        a.solution_set = u.set;
    }
  } else {
    tol = deformation_lower(formation, x, norm, m);  // outside the box: it escapes at its own level
  }
  a.tolerance = tol * scale;
  a.caged = delta < tol - kMargin;
  // Shape bounds: a finger inside P+ may be inside the actual object.
  if (outer)
    for (const auto& p : user)
      if (inside_object(*outer, p)) a.caged = false, a.solution_set.reset(), a.fingers_in_outer = true;
  return a;
}

// One engine per dimension; the object's (or the bounds') dimension picks it.
struct RobustCaging::Impl {
  std::unique_ptr<RobustEngine<2>> planar;
  std::unique_ptr<RobustEngine<3>> spatial;
};

namespace {

template <int D>
std::unique_ptr<RobustEngine<D>> make_engine(const Object& object, const ShapeBounds* bounds,
                                             const RobustOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto e = std::make_unique<RobustEngine<D>>();
  e->validate(options);
  if (bounds != nullptr) validate_shape_bounds(*bounds);
  e->object = object;
  if (bounds != nullptr) e->outer = bounds->outer;
  e->build_cells(bounds != nullptr ? nullptr : &object, bounds, options);
  e->result.stats.lower_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  e->run(options);
  return e;
}

}  // namespace

RobustCaging::RobustCaging(const Object& object, const RobustOptions& options) : impl_(std::make_unique<Impl>()) {
  if (object.dimension == 3) impl_->spatial = make_engine<3>(object, nullptr, options);
  else impl_->planar = make_engine<2>(object, nullptr, options);
}

RobustCaging::RobustCaging(const ShapeBounds& bounds, const RobustOptions& options) : impl_(std::make_unique<Impl>()) {
  if (bounds.inner.dimension == 3) impl_->spatial = make_engine<3>(bounds.inner, &bounds, options);
  else impl_->planar = make_engine<2>(bounds.inner, &bounds, options);
}

RobustCaging::~RobustCaging() = default;
RobustCaging::RobustCaging(RobustCaging&&) noexcept = default;
RobustCaging& RobustCaging::operator=(RobustCaging&&) noexcept = default;

const RobustResult& RobustCaging::result() const {
  return impl_->planar ? impl_->planar->result : impl_->spatial->result;
}

RobustAnswer RobustCaging::query(const Placement& placement) const {
  return impl_->planar ? impl_->planar->query(placement) : impl_->spatial->query(placement);
}

}  // namespace caging
