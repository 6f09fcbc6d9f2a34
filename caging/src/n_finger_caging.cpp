#include "caging/n_finger_caging.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numeric>
#include <type_traits>

#include "caging/convex_solver.h"
#include "caging/error.h"
#include "caging/polytope_distance.h"
#include "caging/squeeze_roadmap.h"
#include "caging/workspace.h"
#include "solution_order.h"

namespace caging {
namespace {

constexpr double kTolerance = 1e-9;  // normalized units, as in the two-finger roadmaps

template <int D>
HPolytope cell_polytope(const CellComplex<D>& cx, int cell) {
  const auto& c = cx.cells[cell];
  HPolytope p;
  p.A.resize(static_cast<Eigen::Index>(c.normals.size()), D);
  p.b.resize(static_cast<Eigen::Index>(c.normals.size()));
  for (std::size_t k = 0; k < c.normals.size(); ++k) {
    p.A.row(static_cast<Eigen::Index>(k)) = c.normals[k].transpose();
    p.b(static_cast<Eigen::Index>(k)) = c.offsets[k];
  }
  return p;
}

// A shared facet is the intersection of its two cells: both H-representations
// stacked (the solver turns the opposite rows into one equality). An overlap
// of a cover has its own rows (stacking would repeat the box's rows).
template <int D>
HPolytope facet_polytope(const CellComplex<D>& cx, int facet) {
  const auto& f = cx.facets[facet];
  if (!f.normals.empty()) {
    HPolytope p;
    p.A.resize(static_cast<Eigen::Index>(f.normals.size()), D);
    p.b.resize(static_cast<Eigen::Index>(f.normals.size()));
    for (std::size_t k = 0; k < f.normals.size(); ++k) {
      p.A.row(static_cast<Eigen::Index>(k)) = f.normals[k].transpose();
      p.b(static_cast<Eigen::Index>(k)) = f.offsets[k];
    }
    return p;
  }
  const HPolytope a = cell_polytope(cx, f.cells[0]), b = cell_polytope(cx, f.cells[1]);
  HPolytope p;
  p.A.resize(a.A.rows() + b.A.rows(), D);
  p.b.resize(a.b.size() + b.b.size());
  p.A << a.A, b.A;
  p.b << a.b, b.b;
  return p;
}

// Permutations of the dispersion that also map the constraint set onto itself.
std::vector<std::vector<int>> problem_symmetries(const Dispersion& dispersion,
                                                 const std::vector<DistanceConstraint>& constraints) {
  auto normalized = [](std::vector<std::tuple<int, int, double>> v) {
    for (auto& [i, j, d] : v)
      if (i > j) std::swap(i, j);
    std::sort(v.begin(), v.end());
    return v;
  };
  std::vector<std::tuple<int, int, double>> base;
  for (const auto& c : constraints) base.emplace_back(c.i, c.j, c.distance);
  base = normalized(base);
  std::vector<std::vector<int>> out;
  for (const auto& p : dispersion.symmetries()) {
    // Y.col(k) = X.col(p[k]): constraint (a, b) on Y is (p[a], p[b]) on X.
    std::vector<std::tuple<int, int, double>> mapped;
    for (const auto& c : constraints) mapped.emplace_back(p[c.i], p[c.j], c.distance);
    if (normalized(mapped) == base) out.push_back(p);
  }
  return out;
}

}  // namespace

template <int D>
struct NFingerEngine {
  Workspace<D> workspace;
  CellComplex<D> cover;  // the overlapping cover, when it is used
  const CellComplex<D>* cells = nullptr;  // the roadmap's cells: &cover or &workspace.decomposition.coarse
  std::unique_ptr<Dispersion> dispersion;
  std::unique_ptr<ConvexSolver> solver;
  std::vector<MaxDistanceConstraint> max_distances;  // normalized units
  std::vector<HPolytope> cell_polytopes;
  std::vector<HPolytope> facet_polytopes;
  std::unique_ptr<SqueezeRoadmap<D>> roadmap;
  std::vector<int> set_id;  // roadmap set -> SolutionSet::id
  double value_scale = 1.0;  // normalized dispersion -> user units
  CageResult result;

  bool exact_distance = false;  // two fingers, the distance, no constraints: GJK is exact

  SubproblemResult minimize(const std::vector<FingerRegion>& regions, bool /*want_point*/) const {
    if (exact_distance) return polytope_minimum(regions);
    ConfigurationCell cell;
    for (const auto& r : regions) cell.fingers.push_back(r.facet < 0 ? cell_polytopes[r.cell] : facet_polytopes[r.facet]);
    cell.max_distances = max_distances;
    SolveResult s = solver->solve(cell);
    if (s.status != SolveStatus::kOptimal && s.status != SolveStatus::kInfeasible) {
      // The fast path gave up: ask the reference solver before counting a
      // failure. One at a time (Ipopt's linear solver keeps global state).
      static std::mutex ipopt_mutex;
      const std::lock_guard<std::mutex> lock(ipopt_mutex);
      s = solve_with_ipopt(*dispersion, D, cell);
    }
    SubproblemResult out;
    if (s.status == SolveStatus::kInfeasible) {
      out.status = SubproblemResult::Status::kInfeasible;
      return out;
    }
    if (s.status != SolveStatus::kOptimal) {
      out.status = SubproblemResult::Status::kNumericalFailure;
      return out;
    }
    out.value = s.value;
    for (Eigen::Index k = 0; k < s.placement.cols(); ++k) out.minimizer.push_back(s.placement.col(k));
    return out;
  }

  SubproblemResult polytope_minimum(const std::vector<FingerRegion>& regions) const;
};

template <int D>
SubproblemResult polytope_minimum_of(const CellComplex<D>& cx, const std::vector<FingerRegion>& regions);

template <int D>
SubproblemResult NFingerEngine<D>::polytope_minimum(const std::vector<FingerRegion>& regions) const {
  return polytope_minimum_of<D>(*cells, regions);
}

template <int D>
SubproblemResult polytope_minimum_of(const CellComplex<D>& cx, const std::vector<FingerRegion>& regions) {
  std::vector<Eigen::Matrix<double, D, 1>> points[2];
  for (int k = 0; k < 2; ++k) {
    const auto& ids = regions[k].facet < 0 ? cx.cells[regions[k].cell].vertices : cx.facets[regions[k].facet].vertices;
    for (int i : ids) points[k].push_back(cx.points[i]);
  }
  const auto d = polytope_distance<D>(points[0], points[1]);
  SubproblemResult out;
  if (!d.converged) {
    out.status = SubproblemResult::Status::kNumericalFailure;
    return out;
  }
  out.value = d.distance;
  out.minimizer = {d.point_a, d.point_b};
  return out;
}

struct NFingerCaging::Impl {
  std::unique_ptr<NFingerEngine<2>> e2;
  std::unique_ptr<NFingerEngine<3>> e3;
};

namespace {

template <int D, typename Shape>
std::unique_ptr<NFingerEngine<D>> build(const Shape& object, const NFingerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto e = std::make_unique<NFingerEngine<D>>();
  const int n = options.fingers;
  e->dispersion = make_dispersion(options.dispersion, n, options.dispersion_params);
  for (const auto& c : options.max_distances) {
    if (c.i < 0 || c.j < 0 || c.i >= n || c.j >= n || c.i == c.j)
      throw InputError("constraint maxdist " + std::to_string(c.i + 1) + " " + std::to_string(c.j + 1) +
                       ": fingers must be two different numbers from 1 to " + std::to_string(n));
    if (!(c.distance > 0.0) || !std::isfinite(c.distance))
      throw InputError("constraint maxdist " + std::to_string(c.i + 1) + " " + std::to_string(c.j + 1) +
                       ": the distance must be a positive finite number");
  }
  // kAuto: the cover when it has fewer cells than the partition (ties go to
  // the partition, whose cells meet at facets only, so it has fewer
  // intersections). It is tried for one convex component, and for polygons
  // small enough that the piece cover is cheap to build.
  DecompositionOptions decomposition = options.decomposition;
  if (options.cells == SqueezeCells::kMerged) decomposition.merge_cells = true;
  if (options.cells == SqueezeCells::kTriangulation) decomposition.merge_cells = false;
  if (options.cells == SqueezeCells::kCover) decomposition.merge_cells = false;  // only point location is used
  e->workspace = make_workspace<D>(object, decomposition);
  bool use_cover = false;
  if constexpr (std::is_same_v<Shape, ShapeBounds>) {
    // The inside/off-P+ labels are per cell of the partition.
    if (options.cells == SqueezeCells::kCover)
      throw InputError("--decomposition cover: not with shape bounds (use merged or triangulation)");
  } else {
  const bool convex = is_convex_object(object);
  const bool try_cover = options.cells == SqueezeCells::kCover ||
                         (options.cells == SqueezeCells::kAuto && (convex || (D == 2 && object.vertex_count() <= 64)));
  if (try_cover) {
    if (convex) {
      e->cover = convex_object_cover<D>(convex_object_planes<D>(object, e->workspace.normalization),
                                        decomposition.box_half_width);
    } else if (D == 2) {
      e->cover = pieces_cover<D>(e->workspace.decomposition.object_pieces, decomposition.box_half_width);
    } else {
      throw InputError(object.source + ": decomposition cover: for a 3D object only when it is one convex "
                       "component (use --decomposition merged or triangulation)");
    }
    use_cover = options.cells == SqueezeCells::kCover ||
                e->cover.cells.size() < e->workspace.decomposition.coarse.cells.size();
  }
  }
  if (use_cover) {
    e->cells = &e->cover;
  } else {
    e->cover = {};
    e->cells = &e->workspace.decomposition.coarse;
  }
  const double scale = e->workspace.normalization.scale;
  e->value_scale = std::pow(scale, e->dispersion->scaling_degree());
  for (const auto& c : options.max_distances) e->max_distances.push_back({c.i, c.j, c.distance / scale});
  e->solver = std::make_unique<ConvexSolver>(*e->dispersion, D);
  e->exact_distance = e->dispersion->name() == "distance" && options.max_distances.empty();
  const CellComplex<D>& cx = *e->cells;
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) e->cell_polytopes.push_back(cell_polytope(cx, c));
  for (int f = 0; f < static_cast<int>(cx.facets.size()); ++f) e->facet_polytopes.push_back(facet_polytope(cx, f));

  SqueezeProblem<D> problem;
  problem.fingers = n;
  problem.symmetries = problem_symmetries(*e->dispersion, options.max_distances);
  if (options.before_roadmap)
    options.before_roadmap(estimate_squeeze_roadmap(static_cast<int>(cx.cells.size()), static_cast<int>(cx.facets.size()),
                                                    D, n, problem.symmetries));
  const NFingerEngine<D>* engine = e.get();
  problem.minimize = [engine](const std::vector<FingerRegion>& r, bool want) { return engine->minimize(r, want); };
  problem.excluded_cells = e->workspace.decomposition.coarse_in_outer;  // shape bounds (else empty)
  e->roadmap = std::make_unique<SqueezeRoadmap<D>>(cx, std::move(problem), kTolerance, options.threads);

  const auto& roadmap = *e->roadmap;
  std::vector<SolutionSet> found;
  std::vector<long> tie;
  for (const auto& s : roadmap.sets()) {
    SolutionSet out;
    out.mode = CageMode::kSqueeze;
    out.critical_value = s.critical * e->value_scale;
    out.representative_dispersion = roadmap.value(s.representative) * e->value_scale;
    out.quality = out.critical_value - out.representative_dispersion;
    for (const auto& x : roadmap.minimizer(s.representative)) {
      Eigen::Matrix<double, D, 1> p;
      for (int k = 0; k < D; ++k) p(k) = x(k);
      out.representative.push_back(e->workspace.normalization.to_user(p));
    }
    out.finger_cells = roadmap.finger_regions(s.representative);
    found.push_back(std::move(out));
    tie.push_back(s.representative);
  }
  e->set_id.assign(found.size(), -1);
  for (int k : internal::report_order(found, tie)) {
    SolutionSet s = found[k];
    s.id = static_cast<int>(e->result.solution_sets.size());
    e->set_id[k] = s.id;
    e->result.solution_sets.push_back(std::move(s));
  }
  e->result.dimension = D;
  e->result.fingers = n;
  e->result.dispersion = e->dispersion->name();
  e->result.stats.workspace_cells = static_cast<int>(cx.cells.size());
  e->result.stats.workspace_cells_fine = static_cast<int>(e->workspace.decomposition.fine.cells.size());
  e->result.stats.configuration_cells = roadmap.stats().configuration_cells;
  e->result.stats.squeeze_cells = use_cover ? SqueezeCells::kCover
                                            : (decomposition.merge_cells ? SqueezeCells::kMerged
                                                                         : SqueezeCells::kTriangulation);
  e->result.stats.subproblems = roadmap.stats().subproblems;
  e->result.stats.numerical_failures = roadmap.stats().numerical_failures;
  e->result.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return e;
}

template <int D>
TwoFingerCaging::ModeAnswer query_engine(const NFingerEngine<D>& e, const Placement& placement) {
  const int n = e.dispersion->fingers();
  if (static_cast<int>(placement.size()) != n)
    throw InputError("placement: " + std::to_string(placement.size()) + " fingers given, expected " +
                     std::to_string(n));
  const auto& norm = e.workspace.normalization;
  const auto& d = e.workspace.decomposition;
  Eigen::MatrixXd x(D, n);
  typename SqueezeRoadmap<D>::Key cells(n);
  bool in_box = true;
  for (int i = 0; i < n; ++i) {
    if (placement[i].size() != D)
      throw InputError("placement: finger " + std::to_string(i + 1) + " has " + std::to_string(placement[i].size()) +
                       " coordinates, expected " + std::to_string(D));
    if (!placement[i].allFinite())
      throw InputError("placement: finger " + std::to_string(i + 1) + " has a coordinate that is not finite");
    Eigen::Matrix<double, D, 1> user;
    for (int k = 0; k < D; ++k) user(k) = placement[i](k);
    const Eigen::Matrix<double, D, 1> p = norm.to_normalized(user);
    for (int k = 0; k < D; ++k) x(k, i) = p(k);
    if (p.cwiseAbs().maxCoeff() > d.box_half_width) {
      in_box = false;
      continue;
    }
    if (d.fine.locate(p, 1e-12) < 0)
      throw InputError("placement: finger " + std::to_string(i + 1) +
                       (d.coarse_in_outer.empty() ? " is inside the object" : " is inside the object's inner bound"));
    cells[i] = e.cells->locate(p, 1e-12);  // in a cover any containing cell gives the same answer
    if (!d.coarse_in_outer.empty()) {
      // Shape bounds: every shape between them needs each finger off the outer
      // bound's interior, in a cell that is (the one such cell containing p).
      cells[i] = -1;
      for (int c = 0; c < static_cast<int>(d.coarse.cells.size()) && cells[i] < 0; ++c) {
        if (d.coarse_in_outer[c]) continue;
        const auto& cell = d.coarse.cells[c];
        bool inside = true;
        for (std::size_t k = 0; k < cell.normals.size() && inside; ++k)
          inside = cell.normals[k].dot(p) - cell.offsets[k] <= 1e-12;
        if (inside) cells[i] = c;
      }
    }
  }
  TwoFingerCaging::ModeAnswer answer;
  const double delta = e.dispersion->value(x);
  answer.dispersion = delta * e.value_scale;
  if (!in_box) return answer;
  for (const auto& c : e.max_distances)
    if ((x.col(c.i) - x.col(c.j)).norm() > c.distance) return answer;  // violates an always-active constraint
  for (int c : cells)
    if (c < 0) return answer;  // a finger inside the outer bound
  const int node = e.roadmap->node_of(cells);
  if (node < 0) return answer;
  const int set = e.roadmap->set_of(node);
  const double critical = e.roadmap->critical(node);
  if (set >= 0 && delta < critical - kTolerance) {
    answer.caged = true;
    answer.critical_value = critical * e.value_scale;
    answer.solution_set = e.set_id[set];
  }
  return answer;
}

}  // namespace

NFingerCaging::NFingerCaging(const Object& object, const NFingerOptions& options) : impl_(std::make_unique<Impl>()) {
  if (object.dimension == 2) impl_->e2 = build<2, Object>(object, options);
  else impl_->e3 = build<3, Object>(object, options);
}
NFingerCaging::NFingerCaging(const ShapeBounds& bounds, const NFingerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate_shape_bounds(bounds);
  if (bounds.outer.dimension == 2) impl_->e2 = build<2, ShapeBounds>(bounds, options);
  else impl_->e3 = build<3, ShapeBounds>(bounds, options);
}
NFingerCaging::~NFingerCaging() = default;
NFingerCaging::NFingerCaging(NFingerCaging&&) noexcept = default;
NFingerCaging& NFingerCaging::operator=(NFingerCaging&&) noexcept = default;

const CageResult& NFingerCaging::result() const { return impl_->e2 ? impl_->e2->result : impl_->e3->result; }

TwoFingerCaging::ModeAnswer NFingerCaging::query(const Placement& placement) const {
  return impl_->e2 ? query_engine(*impl_->e2, placement) : query_engine(*impl_->e3, placement);
}

long NFingerCaging::numerical_failures() const { return result().stats.numerical_failures; }

}  // namespace caging
