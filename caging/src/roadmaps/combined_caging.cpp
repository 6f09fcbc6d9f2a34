// Combined squeezing and stretching caging (thesis chapter VII) in 2D:
// caging by keeping a convex quadratic dispersion delta in [a, b), a given.
//
// Cells (step 1). The workspace's convex partition, every cell cut along the
// lines x = +-1, y = +-1 (the object lies in the unit ball), so each cell is
// inside an exit slab {+-x_k >= 1} or off it. A configuration cell K is a
// product of n cells; its vertices are tuples of cell vertices, its edges one
// finger moving along a cell edge.
//
// Components (step 2). In K, {delta >= a} splits into connected components
// that correspond one to one to the components of K's vertices joined by
// the edges whose minimum stays >= a (section 7.3: points are projected to
// the relative boundary without going below a). A graph node is one such
// component X; its least value is max(a, min_K delta) (if delta < a
// somewhere in K, X reaches the level set a; otherwise X = K).
//
// Transitions (step 3, 5). K and K' that differ in one finger's cell, the
// two cells sharing an edge, share the facet F. Components X of K and X' of
// K' meet exactly when they share a vertex of F (Proposition 19), and then
// min over X n X' is max(a, min_F delta) (Proposition 20: clipped at a, as
// every component of F n {delta >= a} reaches the level a unless F lies
// wholly above it).
//
// Propagation (steps 4, 6, 7) is the bottleneck search of bottleneck_graph.h
// from the exits, with its union-find into solution sets. Exits: nodes of
// configuration cells inside one slab (all fingers in one half-plane that
// misses the object: the formation translates away, the remote placement e of
// section 7.3 is reached at the node's own level); and, when the lower bound
// is vacuous (a <= the collapsed value), the collapsed cells (W, ..., W), so
// that the result is squeezing caging exactly. The stretching graph's
// component E of step 2 is implicit: nodes outside it are never reached
// (their critical value stays +infinity).
//
// Safety. Every QP value is its certified lower bound (value - gap; a failed
// QP keeps the bound a cell or facet is known to satisfy), so a critical value
// is never above the true one. With a lower bound above the collapsed value
// the fingers cannot collapse, and the box matters: critical values are
// capped where a finger reaching the box boundary forces every finger into
// one slab (QuadraticDispersion::diameter_bound), so escapes below the cap
// all end in an exit node.
#include "caging/roadmaps/combined_caging.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <string>
#include <thread>
#include <utility>

#include "caging/decomposition/workspace.h"
#include "caging/roadmaps/bottleneck_graph.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/solvers/convex_solver.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/support/disjoint_sets.h"
#include "caging/support/error.h"
#include "roadmaps/roadmap_tolerance.h"
#include "roadmaps/solution_order.h"

namespace caging {
namespace {

using V2 = Eigen::Vector2d;
constexpr double kCombinedInf = std::numeric_limits<double>::infinity();

// Runs fn(k) for k in [0, count) on `threads` threads; each k writes only its own slot.
template <class Fn>
void combined_parallel_for(long count, int threads, Fn&& fn) {
  if (threads <= 1 || count < 64) {
    for (long k = 0; k < count; ++k) fn(k);
    return;
  }
  std::atomic<long> next{0};
  auto work = [&]() {
    for (long k; (k = next.fetch_add(64)) < count;)
      for (long e = std::min(count, k + 64); k < e; ++k) fn(k);
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
}

// ---- The cut workspace complex -------------------------------------------

struct CombinedCell {
  std::vector<int> vertices;  // counter-clockwise, flat vertices included
  HPolytope rows;             // one row per maximal edge
  unsigned slabs = 0;         // bit s: the cell lies in exit slab s
};

struct CombinedFacet {
  int a = -1, b = -1;  // cells, a < b
  int u = -1, v = -1;  // the shared segment's end points
};

struct CombinedComplex {
  std::vector<V2> points;
  std::vector<CombinedCell> cells;
  std::vector<CombinedFacet> facets;
  std::vector<std::vector<int>> cell_facets;
};

using CombinedPolygon = std::vector<V2>;

double combined_cross(const V2& a, const V2& b) { return a(0) * b(1) - a(1) * b(0); }

CombinedPolygon combined_ccw(CombinedPolygon p) {
  V2 c = V2::Zero();
  for (const V2& q : p) c += q;
  c /= static_cast<double>(p.size());
  std::sort(p.begin(), p.end(), [&](const V2& a, const V2& b) {
    return std::atan2(a(1) - c(1), a(0) - c(0)) < std::atan2(b(1) - c(1), b(0) - c(0));
  });
  return p;
}

// Puts every point of `pts` lying inside an edge of the polygon into it, so
// that neighbouring cells list the same vertices along a shared edge.
CombinedPolygon combined_fill_edges(const CombinedPolygon& poly, const std::vector<V2>& pts) {
  CombinedPolygon out;
  const std::size_t m = poly.size();
  for (std::size_t k = 0; k < m; ++k) {
    const V2& P = poly[k];
    const V2& Q = poly[(k + 1) % m];
    const V2 d = Q - P;
    const double len2 = d.squaredNorm();
    out.push_back(P);
    std::vector<std::pair<double, V2>> on;
    for (const V2& w : pts) {
      const double t = (w - P).dot(d);
      if (t <= 0.0 || t >= len2 || w == P || w == Q) continue;
      if (std::abs(combined_cross(d, w - P)) <= 1e-11 * std::sqrt(len2)) on.push_back({t, w});
    }
    std::sort(on.begin(), on.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [t, w] : on)
      if (out.back() != w) out.push_back(w);
  }
  return out;
}

// The point where segment PQ meets the line x_k = value, the same for PQ and
// QP (so two cells sharing the segment agree to the bit).
V2 combined_line_point(V2 P, V2 Q, int k, double value) {
  if (std::make_pair(Q(0), Q(1)) < std::make_pair(P(0), P(1))) std::swap(P, Q);
  const double t = (value - P(k)) / (Q(k) - P(k));
  V2 r = P + t * (Q - P);
  r(k) = value;
  return r;
}

// Splits a convex polygon along x_k = value into its parts on either side.
std::vector<CombinedPolygon> combined_split(const CombinedPolygon& poly, int k, double value) {
  bool below = false, above = false;
  for (const V2& p : poly) below |= p(k) < value, above |= p(k) > value;
  if (!below || !above) return {poly};
  CombinedPolygon lo, hi;
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const V2& P = poly[i];
    const V2& Q = poly[(i + 1) % m];
    const double sp = P(k) - value, sq = Q(k) - value;
    if (sp <= 0.0) lo.push_back(P);
    if (sp >= 0.0) hi.push_back(P);
    if ((sp < 0.0 && sq > 0.0) || (sp > 0.0 && sq < 0.0)) {
      const V2 r = combined_line_point(P, Q, k, value);
      lo.push_back(r);
      hi.push_back(r);
    }
  }
  return {lo, hi};
}

double combined_area(const CombinedPolygon& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) a += combined_cross(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

// One row per maximal edge: normals from consecutive corners (flat vertices
// skipped, so short pieces of an edge do not tilt its row).
HPolytope combined_rows(const std::vector<V2>& poly) {
  const std::size_t m = poly.size();
  std::vector<V2> corners;
  for (std::size_t i = 0; i < m; ++i) {
    const V2& a = poly[(i + m - 1) % m];
    const V2& b = poly[i];
    const V2& c = poly[(i + 1) % m];
    if (combined_cross(b - a, c - b) > 1e-12 * (b - a).norm() * (c - b).norm()) corners.push_back(b);
  }
  HPolytope h;
  h.A.resize(static_cast<Eigen::Index>(corners.size()), 2);
  h.b.resize(static_cast<Eigen::Index>(corners.size()));
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const V2 d = corners[(i + 1) % corners.size()] - corners[i];
    const V2 nrm = V2(d(1), -d(0)).normalized();
    h.A.row(static_cast<Eigen::Index>(i)) = nrm.transpose();
    h.b(static_cast<Eigen::Index>(i)) = nrm.dot(corners[i]);
  }
  return h;
}

CombinedComplex combined_complex(const CellComplex<2>& coarse) {
  std::vector<CombinedPolygon> polys;
  for (const auto& c : coarse.cells) {
    CombinedPolygon p;
    for (int v : c.vertices) p.push_back(coarse.points[v]);
    polys.push_back(combined_fill_edges(combined_ccw(p), coarse.points));
  }
  for (int k = 0; k < 2; ++k)
    for (double value : {1.0, -1.0}) {
      std::vector<CombinedPolygon> next;
      for (const auto& p : polys)
        for (auto& q : combined_split(p, k, value))
          if (combined_area(q) > 1e-14) next.push_back(std::move(q));
      polys = std::move(next);
    }
  std::vector<V2> all;
  for (const auto& p : polys) all.insert(all.end(), p.begin(), p.end());
  CombinedComplex cx;
  std::map<std::pair<double, double>, int> id_of;
  for (const V2& q : all)
    if (id_of.emplace(std::make_pair(q(0), q(1)), static_cast<int>(cx.points.size())).second) cx.points.push_back(q);
  std::map<std::pair<int, int>, int> edge_owner;
  for (const auto& p0 : polys) {
    const CombinedPolygon p = combined_fill_edges(p0, cx.points);
    CombinedCell cell;
    for (const V2& q : p) {
      const int id = id_of.at({q(0), q(1)});
      if (cell.vertices.empty() || cell.vertices.back() != id) cell.vertices.push_back(id);
    }
    while (cell.vertices.size() > 1 && cell.vertices.front() == cell.vertices.back()) cell.vertices.pop_back();
    cell.rows = combined_rows(p);
    for (int s = 0; s < 4; ++s) {
      const int k = s / 2;
      const double sign = s % 2 == 0 ? 1.0 : -1.0;
      bool in = true;
      for (int v : cell.vertices) in &= sign * cx.points[v](k) >= 1.0 - 1e-12;
      if (in) cell.slabs |= 1u << s;
    }
    const int c = static_cast<int>(cx.cells.size());
    for (std::size_t i = 0; i < cell.vertices.size(); ++i)
      edge_owner[{cell.vertices[i], cell.vertices[(i + 1) % cell.vertices.size()]}] = c;
    cx.cells.push_back(std::move(cell));
  }
  cx.cell_facets.assign(cx.cells.size(), {});
  for (const auto& [uv, c] : edge_owner) {
    const auto it = edge_owner.find({uv.second, uv.first});
    if (it == edge_owner.end() || it->second <= c) continue;
    const int f = static_cast<int>(cx.facets.size());
    cx.facets.push_back({c, it->second, uv.first, uv.second});
    cx.cell_facets[c].push_back(f);
    cx.cell_facets[it->second].push_back(f);
  }
  return cx;
}

// The position of point id v in a cell's vertex list.
int combined_slot(const CombinedCell& cell, int v) {
  const auto it = std::find(cell.vertices.begin(), cell.vertices.end(), v);
  return it == cell.vertices.end() ? -1 : static_cast<int>(it - cell.vertices.begin());
}

}  // namespace

// ---- The roadmap ---------------------------------------------------------

struct CombinedCaging::Impl {
  Object object;
  Normalization<2> normalization;
  int n = 0;
  double lower = 0.0;      // a (user units)
  bool squeezing = false;  // a <= the collapsed value
  double tol = 0.0;        // values closer than this are equal
  std::unique_ptr<QuadraticDispersion> delta;  // in the normalized frame, user-unit values
  std::unique_ptr<ConvexSolver> solver;
  CombinedComplex cx;
  int W = 0;
  std::vector<long> power;

  // Per configuration cell K.
  struct CellData {
    std::vector<double> values;  // per local vertex
    std::vector<int> label;      // per local vertex: component, -1 below a
    int components = 0;
    bool above = false;          // every vertex >= a: a QP gives min_K
    double minimum = 0.0;        // max(a, min_K delta) when above, else a
    bool have_point = false;     // QP solved: `point` is the minimizer
    Eigen::VectorXd point;
    int first_node = -1;
  };
  std::vector<CellData> cells;
  std::vector<long> node_cell;  // per node: K
  std::vector<int> node_label;  // per node: component in K
  BottleneckGraph graph;
  BottleneckSolution solution;
  std::vector<int> reported_set;  // per raw set: the reported id, -1 dropped (a symmetric copy)
  CombinedResult result;

  void setup(const Object& obj, const CombinedOptions& options);
  [[nodiscard]] std::vector<int> tuple_of(long K) const {
    std::vector<int> c(n);
    for (int i = 0; i < n; ++i) c[i] = static_cast<int>((K / power[i]) % W);
    return c;
  }
  // Local vertex index -> stacked placement.
  [[nodiscard]] Eigen::VectorXd vertex_point(const std::vector<int>& c, long local) const {
    Eigen::VectorXd z(2 * n);
    for (int i = 0; i < n; ++i) {
      const auto& vs = cx.cells[c[i]].vertices;
      z.segment<2>(2 * i) = cx.points[vs[local % static_cast<long>(vs.size())]];
      local /= static_cast<long>(vs.size());
    }
    return z;
  }
  [[nodiscard]] ConfigurationCell configuration(const std::vector<int>& c) const {
    ConfigurationCell cell;
    for (int i = 0; i < n; ++i) cell.fingers.push_back(cx.cells[c[i]].rows);
    return cell;
  }
  // min over a configuration cell (or facet), certified lower bound; `floor` on failure.
  double solve(const ConfigurationCell& cell, double floor, Eigen::VectorXd* point, long& failures,
               double& seconds) const {
    const auto start = std::chrono::steady_clock::now();
    const SolveResult r = solver->solve(cell);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (r.status != SolveStatus::kOptimal) {
      ++failures;
      return floor;
    }
    if (point != nullptr) *point = Eigen::Map<const Eigen::VectorXd>(r.placement.data(), 2 * n);
    return std::max(floor, r.value + delta->constant() - (std::isfinite(r.gap) ? r.gap : 0.0));
  }
  void components(long K, CellData& d, long& edges, long& removed) const;
  void build_nodes(int threads);
  void build_transitions(int threads);
  void report();
  [[nodiscard]] int node_of(const std::vector<int>& c, const std::vector<int>& vertex_ids) const;
  [[nodiscard]] double box_wanted() const;
};

void CombinedCaging::Impl::setup(const Object& obj, const CombinedOptions& options) {
  if (obj.dimension != 2) throw InputError("combined: combined caging is 2D only");
  if (options.threads < 1) throw InputError("--threads: " + std::to_string(options.threads) + " is below 1");
  if (std::isnan(options.lower) || options.lower == kCombinedInf)
    throw InputError("--lower: " + std::to_string(options.lower) + " is not a number or -inf");
  object = obj;
  QuadraticDispersion user = [&]() {
    if (!options.formation.empty()) {
      if (!options.dispersion.empty()) throw InputError("combined: give a formation or a dispersion, not both");
      return QuadraticDispersion::formation(options.formation, options.lambda);
    }
    if (options.dispersion.empty()) throw InputError("combined: give a formation (--formation) or a dispersion");
    return QuadraticDispersion::pair(*make_dispersion(options.dispersion, options.fingers, options.dispersion_params));
  }();
  n = user.fingers();
  lower = options.lower;
  squeezing = lower <= user.collapsed_value();
  normalization = normalization_2d(obj);
  const double s = normalization.scale;
  QuadraticDispersion normalized = user.in_units_of(s);
  DecompositionOptions decomposition = options.decomposition;
  if (!squeezing) {
    const double reach = normalized.diameter_bound(std::max(lower, 0.0));
    if (!std::isfinite(reach))
      throw InputError("combined: the dispersion " + user.name() +
                       " does not bound the distance between every two fingers, so a lower bound above its "
                       "collapsed value cannot be certified; use --lower -inf");
    decomposition.box_half_width = std::max(decomposition.box_half_width, 2.0 + 2.0 * reach);
  }
  const Workspace<2> ws = make_workspace<2>(obj, decomposition);
  normalization = ws.normalization;
  normalized = user.in_units_of(normalization.scale);
  const double box = ws.decomposition.box_half_width;
  result.stats.box_half_width = box;
  if (!squeezing) {
    // The cap: the largest level whose diameter bound fits in the slab width B - 1.
    double lo = std::max(lower, user.collapsed_value()), hi = std::max(1.0, std::abs(lo)) * 2.0;
    while (normalized.diameter_bound(hi) < box - 1.0 && hi < 1e30) hi *= 2.0;
    if (!(normalized.diameter_bound(lo) < box - 1.0)) lo = hi = lower;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (normalized.diameter_bound(mid) < box - 1.0 ? lo : hi) = mid;
    }
    result.stats.cap = lo;
  }
  tol = internal::kRoadmapTolerance * (user.is_formation() ? 1.0 : normalization.scale * normalization.scale);
  delta = std::make_unique<QuadraticDispersion>(normalized);
  solver = std::make_unique<ConvexSolver>(delta->form(), n, 2);
  cx = combined_complex(ws.decomposition.coarse);
  W = static_cast<int>(cx.cells.size());
  power.assign(n + 1, 1);
  for (int i = 1; i <= n; ++i) {
    if (power[i - 1] > options.max_configuration_cells / std::max(1, W))
      throw InputError("combined: more than " + std::to_string(options.max_configuration_cells) +
                       " configuration cells (" + std::to_string(W) + " cells ^ " + std::to_string(n) +
                       " fingers); use fewer fingers");
    power[i] = power[i - 1] * W;
  }
  result.fingers = n;
  result.dispersion = user.name();
  result.lambda = user.is_formation() ? user.lambda() : 0.0;
  result.formation = options.formation;
  result.lower = lower;
  result.squeezing = squeezing;
  result.stats.workspace_cells = W;
  result.stats.workspace_points = static_cast<int>(cx.points.size());
  for (const auto& cell : cx.cells) {
    auto& out = result.cells.emplace_back();
    for (int v : cell.vertices) out.push_back(normalization.to_user(cx.points[v]));
  }
  result.stats.configuration_cells = power[n];
}

// Step 2 within one configuration cell: vertex values and the components of
// the vertices joined by edges whose minimum stays >= a.
void CombinedCaging::Impl::components(long K, CellData& d, long& edges, long& removed) const {
  const std::vector<int> c = tuple_of(K);
  std::vector<long> size(n), stride(n);
  long V = 1;
  for (int i = 0; i < n; ++i) size[i] = static_cast<long>(cx.cells[c[i]].vertices.size()), stride[i] = V, V *= size[i];
  d.values.resize(V);
  for (long v = 0; v < V; ++v) d.values[v] = delta->value(vertex_point(c, v));
  const double a = lower - tol;
  DisjointSets uf(static_cast<int>(V));
  for (int i = 0; i < n; ++i)
    for (long v = 0; v < V; ++v) {
      const long li = (v / stride[i]) % size[i];
      const long w = v + (((li + 1) % size[i]) - li) * stride[i];  // the next vertex of finger i's cell
      ++edges;
      if (d.values[v] < a || d.values[w] < a) {
        ++removed;
        continue;
      }
      if (!squeezing) {
        const Eigen::VectorXd z = vertex_point(c, v);
        if (delta->segment_minimum(z, vertex_point(c, w) - z) < a) {
          ++removed;
          continue;
        }
      }
      uf.unite(static_cast<int>(v), static_cast<int>(w));
    }
  d.label.assign(V, -1);
  d.above = true;
  std::vector<int> root_label(V, -1);
  for (long v = 0; v < V; ++v) {
    if (d.values[v] < a) {
      d.above = false;
      continue;
    }
    const int r = uf.find(static_cast<int>(v));
    if (root_label[r] < 0) root_label[r] = d.components++;
    d.label[v] = root_label[r];
  }
}

void CombinedCaging::Impl::build_nodes(int threads) {
  const long KC = power[n];
  cells.assign(KC, {});
  std::vector<long> edges(KC, 0), removed(KC, 0), failures(KC, 0), qps(KC, 0);
  std::vector<double> seconds(KC, 0.0);
  const double floor = std::max(lower, delta->collapsed_value());
  combined_parallel_for(KC, threads, [&](long K) {
    CellData& d = cells[K];
    components(K, d, edges[K], removed[K]);
    d.minimum = floor;
    if (d.components > 0 && d.above) {
      qps[K] = 1;
      d.minimum = solve(configuration(tuple_of(K)), floor, &d.point, failures[K], seconds[K]);
      d.have_point = failures[K] == 0;
    }
  });
  CombinedStats& st = result.stats;
  for (long K = 0; K < KC; ++K) {
    CellData& d = cells[K];
    st.configuration_vertices += static_cast<long>(d.values.size());
    st.stretching_edges += edges[K];
    st.removed_edges += removed[K];
    st.numerical_failures += failures[K];
    st.cell_subproblems += qps[K];
    st.qp_seconds += seconds[K];
    if (d.components == 0) continue;
    d.first_node = graph.vertex_count();
    const std::vector<int> c = tuple_of(K);
    unsigned slabs = ~0u;
    bool collapsed = true;
    for (int i = 0; i < n; ++i) slabs &= cx.cells[c[i]].slabs, collapsed &= c[i] == c[0];
    const bool exit = slabs != 0 || (squeezing && collapsed);
    for (int k = 0; k < d.components; ++k) {
      graph.add_vertex(d.minimum, exit);
      node_cell.push_back(K);
      node_label.push_back(k);
      st.exit_nodes += exit ? 1 : 0;
    }
  }
  st.nodes = graph.vertex_count();
}

// Steps 3 and 5: the edges across common facets, weight max(a, min_F delta).
void CombinedCaging::Impl::build_transitions(int threads) {
  struct Candidate {
    long K = 0, K2 = 0;
    int finger = 0, facet = 0;
    std::vector<std::pair<int, int>> pairs;  // node pairs sharing a vertex of F
    bool decided = false;
    double weight = 0.0;
  };
  std::vector<Candidate> found;
  const double a = lower - tol;
  for (long K = 0; K < power[n]; ++K) {
    if (cells[K].components == 0) continue;
    const std::vector<int> c = tuple_of(K);
    for (int j = 0; j < n; ++j)
      for (int f : cx.cell_facets[c[j]]) {
        const CombinedFacet& fc = cx.facets[f];
        if (fc.a != c[j]) continue;  // each pair of cells once, from its first
        const long K2 = K + (fc.b - fc.a) * power[j];
        const CellData& d2 = cells[K2];
        if (d2.components == 0) continue;
        std::vector<int> c2 = c;
        c2[j] = fc.b;
        Candidate cand{K, K2, j, f, {}, false, 0.0};
        bool below = false;
        // The vertices of F: finger j at u or v, the others at their cells' vertices.
        long others = 1;
        for (int i = 0; i < n; ++i)
          if (i != j) others *= static_cast<long>(cx.cells[c[i]].vertices.size());
        for (int end : {fc.u, fc.v})
          for (long o = 0; o < others; ++o) {
            long rest = o, l1 = 0, l2 = 0, s1 = 1, s2 = 1;
            for (int i = 0; i < n; ++i) {
              const long sz = static_cast<long>(cx.cells[c[i]].vertices.size());
              long li, li2;
              if (i == j) {
                li = combined_slot(cx.cells[c[i]], end);
                li2 = combined_slot(cx.cells[c2[i]], end);
              } else {
                li = li2 = rest % sz;
                rest /= sz;
              }
              l1 += li * s1;
              l2 += li2 * s2;
              s1 *= sz;
              s2 *= static_cast<long>(cx.cells[c2[i]].vertices.size());
            }
            if (cells[K].values[l1] < a) {
              below = true;
              continue;
            }
            const int x = cells[K].first_node + cells[K].label[l1];
            const int y = d2.first_node + d2.label[l2];
            if (std::find(cand.pairs.begin(), cand.pairs.end(), std::make_pair(x, y)) == cand.pairs.end())
              cand.pairs.push_back({x, y});
          }
        if (cand.pairs.empty()) continue;
        const double floor = std::max(cells[K].minimum, d2.minimum);
        if (below) {
          cand.decided = true, cand.weight = floor;  // F dips below a: X n X' reaches the level a
        } else {
          // A cell's minimizer on F is F's minimizer too.
          for (const CellData* d : {static_cast<const CellData*>(&cells[K]), &d2})
            if (!cand.decided && d->have_point) {
              const V2 p = d->point.segment<2>(2 * j), U = cx.points[fc.u], Vv = cx.points[fc.v];
              const V2 e = Vv - U;
              const double t = (p - U).dot(e) / e.squaredNorm();
              if (t >= 0.0 && t <= 1.0 && std::abs(combined_cross(e, p - U)) <= 1e-12 * e.norm())
                cand.decided = true, cand.weight = d->minimum;
            }
        }
        found.push_back(std::move(cand));
      }
  }
  std::vector<long> failures(found.size(), 0);
  std::vector<double> seconds(found.size(), 0.0);
  combined_parallel_for(static_cast<long>(found.size()), threads, [&](long k) {
    Candidate& cand = found[k];
    if (cand.decided) return;
    const std::vector<int> c = tuple_of(cand.K);
    ConfigurationCell cell = configuration(c);
    const HPolytope& other = cx.cells[cx.facets[cand.facet].b].rows;
    HPolytope& fj = cell.fingers[cand.finger];
    const Eigen::Index r0 = fj.A.rows();
    fj.A.conservativeResize(r0 + other.A.rows(), 2);
    fj.b.conservativeResize(r0 + other.A.rows());
    fj.A.bottomRows(other.A.rows()) = other.A;
    fj.b.tail(other.A.rows()) = other.b;
    cand.weight =
        solve(cell, std::max(cells[cand.K].minimum, cells[cand.K2].minimum), nullptr, failures[k], seconds[k]);
  });
  CombinedStats& st = result.stats;
  for (std::size_t k = 0; k < found.size(); ++k) {
    const Candidate& cand = found[k];
    st.numerical_failures += failures[k];
    st.qp_seconds += seconds[k];
    (cand.decided ? st.facets_decided : st.facet_subproblems) += 1;
    for (const auto& [x, y] : cand.pairs) graph.edges.push_back({x, y, cand.weight});
  }
  st.transitions = static_cast<long>(graph.edges.size());
}

}  // namespace caging

namespace caging {

int CombinedCaging::Impl::node_of(const std::vector<int>& c, const std::vector<int>& vertex_ids) const {
  long K = 0, local = 0, stride = 1;
  for (int i = 0; i < n; ++i) {
    K += c[i] * power[i];
    const int slot = combined_slot(cx.cells[c[i]], vertex_ids[i]);
    if (slot < 0) return -1;
    local += slot * stride;
    stride *= static_cast<long>(cx.cells[c[i]].vertices.size());
  }
  const CellData& d = cells[K];
  if (d.components == 0 || d.label[local] < 0) return -1;
  return d.first_node + d.label[local];
}

// Solution sets: one per orbit of the dispersion's symmetries (relabelled
// copies of a cage are one cage), each with its least-dispersion placement.
void CombinedCaging::Impl::report() {
  const int S = solution.set_count;
  std::vector<std::vector<int>> members(S);
  for (int v = 0; v < graph.vertex_count(); ++v)
    if (solution.set_of_vertex[v] >= 0) members[solution.set_of_vertex[v]].push_back(v);
  // A node's first vertex (point ids per finger) and cell tuple.
  auto vertex_ids = [&](int node, std::vector<int>& c) {
    c = tuple_of(node_cell[node]);
    const CellData& d = cells[node_cell[node]];
    long local = std::find(d.label.begin(), d.label.end(), node_label[node]) - d.label.begin();
    std::vector<int> ids(n);
    for (int i = 0; i < n; ++i) {
      const auto& vs = cx.cells[c[i]].vertices;
      ids[i] = vs[local % static_cast<long>(vs.size())];
      local /= static_cast<long>(vs.size());
    }
    return ids;
  };
  DisjointSets orbits(std::max(S, 1));
  for (const auto& p : delta->symmetries()) {
    for (int s = 0; s < S; ++s) {
      std::vector<int> c;
      const std::vector<int> ids = vertex_ids(members[s].front(), c);
      std::vector<int> pc(n), pids(n);
      for (int k = 0; k < n; ++k) pc[k] = c[p[k]], pids[k] = ids[p[k]];
      const int image = node_of(pc, pids);
      if (image >= 0 && solution.set_of_vertex[image] >= 0) orbits.unite(s, solution.set_of_vertex[image]);
    }
  }
  const double cap = result.stats.cap;
  std::vector<CombinedSolutionSet> sets;
  std::vector<int> raw_of;  // per kept set: its raw id
  for (int s = 0; s < S; ++s) {
    if (orbits.find(s) != s) continue;
    int best = members[s].front();
    for (int v : members[s])
      if (graph.value[v] < graph.value[best]) best = v;
    CombinedSolutionSet set;
    const double crit = solution.critical[best];
    set.critical_value = squeezing ? crit : std::min(crit, cap);
    set.capped = !squeezing && crit >= cap;
    set.min_dispersion = graph.value[best];
    set.quality = set.critical_value - set.min_dispersion;
    if (!(set.quality > tol)) continue;
    // The representative: the cell's minimizer when it lies in the component,
    // else where the segment from the component's lowest vertex to a point
    // below the lower bound first reaches it.
    const CellData& d = cells[node_cell[best]];
    const std::vector<int> c = tuple_of(node_cell[best]);
    Eigen::VectorXd z;
    if (d.have_point && d.minimum > lower + tol) {
      z = d.point;
    } else {
      long top = -1, low = -1;
      for (long v = 0; v < static_cast<long>(d.values.size()); ++v) {
        if (d.label[v] == node_label[best] && (top < 0 || d.values[v] < d.values[top])) top = v;
        if (d.label[v] < 0 && (low < 0 || d.values[v] < d.values[low])) low = v;
      }
      z = vertex_point(c, top);
      const Eigen::VectorXd o = d.have_point ? d.point : low >= 0 ? vertex_point(c, low) : z;
      z += delta->first_crossing(z, o - z, lower) * (o - z);
    }
    for (int i = 0; i < n; ++i) set.representative.push_back(Eigen::VectorXd(normalization.to_user(z.segment<2>(2 * i))));
    set.finger_cells.assign(n, {});
    for (int v : members[s]) {
      const std::vector<int> cv = tuple_of(node_cell[v]);
      for (int i = 0; i < n; ++i) set.finger_cells[i].push_back(cv[i]);
    }
    for (auto& fc : set.finger_cells) {
      std::sort(fc.begin(), fc.end());
      fc.erase(std::unique(fc.begin(), fc.end()), fc.end());
    }
    sets.push_back(std::move(set));
    raw_of.push_back(s);
  }
  const std::vector<int> order = internal::report_order(sets, std::vector<long>(raw_of.begin(), raw_of.end()));
  reported_set.assign(S, -1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    CombinedSolutionSet set = std::move(sets[order[k]]);
    set.id = static_cast<int>(k);
    reported_set[raw_of[order[k]]] = set.id;
    result.solution_sets.push_back(std::move(set));
  }
  for (int s = 0; s < S; ++s) reported_set[s] = reported_set[orbits.find(s)];
  for (int v = 0; v < graph.vertex_count(); ++v)
    if (solution.critical[v] == kCombinedInf) ++result.stats.unreachable_nodes;
}

// The box that would lift the cap above every critical value it cut (0: none cut).
double CombinedCaging::Impl::box_wanted() const {
  double want = 0.0;
  for (int v = 0; v < graph.vertex_count(); ++v) {
    const double c = solution.critical[v];
    if (solution.set_of_vertex[v] >= 0 && c >= result.stats.cap && std::isfinite(c))
      want = std::max(want, 2.0 + 1.25 * delta->diameter_bound(c));
  }
  return want;
}

// A critical value at the cap may be an artefact of the box: the box is
// grown (the cells stay the same, only larger) until the cap clears every
// critical value, at most three times and up to a half-width of 256.
CombinedCaging::CombinedCaging(const Object& object, const CombinedOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CombinedOptions o = options;
  for (int round = 0;; ++round) {
    impl_ = std::make_unique<Impl>();
    Impl& m = *impl_;
    m.setup(object, o);
    const auto sub_start = std::chrono::steady_clock::now();
    m.build_nodes(o.threads);
    m.build_transitions(o.threads);
    m.result.stats.subproblem_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sub_start).count();
    m.solution = solve_bottleneck(m.graph, m.tol);
    const double want = std::min(256.0, m.box_wanted());
    if (round == 3 || !(want > 1.01 * m.result.stats.box_half_width)) break;
    o.decomposition.box_half_width = want;
  }
  impl_->report();
  impl_->result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

CombinedCaging::~CombinedCaging() = default;
CombinedCaging::CombinedCaging(CombinedCaging&&) noexcept = default;
CombinedCaging& CombinedCaging::operator=(CombinedCaging&&) noexcept = default;

const CombinedResult& CombinedCaging::result() const { return impl_->result; }

CombinedAnswer CombinedCaging::query(const Placement& placement) const {
  const Impl& m = *impl_;
  if (static_cast<int>(placement.size()) != m.n)
    throw InputError("--placement: " + std::to_string(placement.size()) + " finger(s) given, the dispersion has " +
                     std::to_string(m.n));
  std::vector<V2> user;
  for (std::size_t i = 0; i < placement.size(); ++i) {
    if (placement[i].size() != 2 || !placement[i].allFinite())
      throw InputError("--placement: finger " + std::to_string(i + 1) + " is not a finite 2D point");
    user.emplace_back(placement[i](0), placement[i](1));
  }
  check_fingers_outside(m.object, user, "--placement");
  Eigen::VectorXd z(2 * m.n);
  std::vector<int> c(m.n, -1);
  for (int i = 0; i < m.n; ++i) {
    const V2 x = m.normalization.to_normalized(user[i]);
    z.segment<2>(2 * i) = x;
    for (double eps : {1e-9, 1e-7}) {
      for (int k = 0; k < m.W && c[i] < 0; ++k)
        if (((m.cx.cells[k].rows.A * x - m.cx.cells[k].rows.b).array() <= eps).all()) c[i] = k;
      if (c[i] >= 0) break;
    }
    if (c[i] < 0) throw InputError("--placement: finger " + std::to_string(i + 1) + " is outside the workspace box");
  }
  CombinedAnswer a;
  a.dispersion = m.delta->value(z);
  if (a.dispersion < m.lower - m.tol) {
    a.below_lower = true;
    return a;
  }
  long K = 0;
  for (int i = 0; i < m.n; ++i) K += c[i] * m.power[i];
  const Impl::CellData& d = m.cells[K];
  // The component of the placement: a vertex the straight segment reaches
  // without going below a (one exists: a line separating the placement from
  // the convex set {delta < a} leaves a vertex of K on the placement's side).
  int label = -1;
  double nearest = kCombinedInf;
  for (long v = 0; v < static_cast<long>(d.values.size()) && label < 0; ++v) {
    if (d.label[v] < 0) continue;
    const Eigen::VectorXd w = m.vertex_point(c, v);
    if (m.delta->segment_minimum(z, w - z) >= m.lower - m.tol) label = d.label[v];
    nearest = std::min(nearest, (w - z).norm());
  }
  if (label < 0) {  // rounding at the level set: the nearest vertex above a
    for (long v = 0; v < static_cast<long>(d.values.size()); ++v)
      if (d.label[v] >= 0 && (m.vertex_point(c, v) - z).norm() <= nearest) label = d.label[v];
  }
  if (label < 0) return a;
  const int node = d.first_node + label;
  const double crit = m.solution.critical[node];
  const double cap = m.result.stats.cap;
  if (crit == kCombinedInf) {
    a.unreachable = true;
    a.caged = true;
    a.critical_value = cap;
    a.capped = true;
    return a;
  }
  const double t = m.squeezing ? crit : std::min(crit, cap);
  a.caged = a.dispersion < t - m.tol;
  if (a.caged) {
    a.critical_value = t;
    a.capped = !m.squeezing && crit >= cap;
    const int raw = m.solution.set_of_vertex[node];
    if (raw >= 0 && m.reported_set[raw] >= 0) a.solution_set = m.reported_set[raw];
  }
  return a;
}

std::vector<CombinedSnapshot> sweep_lower_bound(const Object& object, const CombinedOptions& options,
                                                const std::vector<double>& lowers) {
  std::vector<CombinedSnapshot> out;
  for (double a : lowers) {
    CombinedOptions o = options;
    o.lower = a;
    const CombinedCaging run(object, o);
    out.push_back({a, run.result().solution_sets, run.result().stats});
  }
  return out;
}

}  // namespace caging
