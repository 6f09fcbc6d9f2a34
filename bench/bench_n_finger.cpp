// Whole n-finger squeezing computation (object loaded -> solution sets) for the
// issue's cases, each on the overlapping cover (convex objects; polygons by
// their convex pieces), the
// merged partition and the triangulation side by side; the per-subproblem time
// of the fast solver and Ipopt on the same configuration cells; 1 vs 2 threads.
// Run: build/bin/bench_n_finger --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The five-finger polyhedron on the partitions takes minutes per iteration; it
// is registered only with CAGING_BENCH_SLOW=1 in the environment.
#include <sys/resource.h>

#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/decomposition/convex_cover.h"
#include "caging/solvers/convex_solver.h"
#include "caging/geometry/loaders.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/decomposition/workspace.h"

#include "support/test_shapes.h"

namespace {

using caging::NFingerOptions;
using caging::Object;
using caging::SqueezeCells;

Object polygon(std::vector<caging::Vec2> points) { return caging::test::polygon_object({std::move(points)}); }

// 13 vertices: an E (three prongs, two notches) with a bevelled corner.
Object e13() {
  return polygon({{0.5, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 2}, {3, 2}, {3, 3}, {1, 3}, {1, 4}, {4, 4}, {4, 5}, {0, 5},
                  {0, 0.5}});
}
// 8 vertices: the C shape of DESIGN.md (a 4 x 4 square with a 3 x 2 notch).
Object c8() { return polygon({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}); }
Object canonical(const std::string& name) {
  return caging::load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
}

struct Case {
  std::string name;
  Object object;
  NFingerOptions options;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  auto add = [&](std::string name, Object o, int fingers, std::vector<caging::DistanceConstraint> maxdist = {}) {
    NFingerOptions options;
    options.fingers = fingers;
    options.dispersion = "adj2";
    options.max_distances = std::move(maxdist);
    out.push_back({std::move(name), std::move(o), options});
  };
  add("adj2_3f_e13", e13(), 3);
  add("adj2_3f_e13_maxdist", e13(), 3, {{0, 1, 2.5}});
  add("adj2_4f_c8", c8(), 4);
  add("adj2_5f_polyhedron6", canonical("convex_polyhedron.off"), 5);
  add("adj2_3f_convex_polygon", canonical("convex_polygon.json"), 3);
  add("adj2_4f_convex_polygon", canonical("convex_polygon.json"), 4);
  add("adj2_3f_polyhedron6", canonical("convex_polyhedron.off"), 3);
  add("adj2_4f_polyhedron6", canonical("convex_polyhedron.off"), 4);
  return out;
}

// Figure 6.4a: three fingers, adj2, on an 8-vertex polygon (the C shape), with
// minimum distances on the three ring pairs (12 convex pieces each; the
// thesis does not give the distance: 0.5, an eighth of the C's width).
Case figure_6_4a() {
  NFingerOptions options;
  options.fingers = 3;
  options.dispersion = "adj2";
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{2, 0}}) {
    caging::FingerConstraint c;
    c.kind = caging::FingerConstraint::Kind::kMinDist;
    c.i = i, c.j = j, c.distance = 0.5, c.pieces = 12;
    options.constraints.push_back(c);
  }
  return {"adj2_3f_c8_3mindist", c8(), options};
}

// A minimum distance on a non-convex mesh (the partition with the exit slabs
// laid over it) and on a polygon (cover against partitions): two fingers,
// mindist 0.3 in 3D (crate: 6 sets, those of the exact two-finger roadmap),
// 0.3 in 2D (star: 14 sets). Filter with ^mindist/ (fig6_4a's name holds "mindist" too).
Case mindist_case(const std::string& object, double distance) {
  NFingerOptions options;
  options.fingers = 2;
  options.dispersion = "distance";
  caging::FingerConstraint c;
  c.kind = caging::FingerConstraint::Kind::kMinDist;
  c.i = 0, c.j = 1, c.distance = distance, c.pieces = 12;
  options.constraints.push_back(c);
  return {"distance_2f_mindist_" + object, canonical(object), options};
}

void n_finger(benchmark::State& state, const Case& c, SqueezeCells cells, int threads) {
  NFingerOptions options = c.options;
  options.cells = cells;
  options.threads = threads;
  caging::CageStats stats;
  std::size_t sets = 0;
  for (auto _ : state) {
    const caging::NFingerCaging caging(c.object, options);
    stats = caging.result().stats;
    sets = caging.result().solution_sets.size();
    benchmark::DoNotOptimize(sets);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["cells"] = stats.workspace_cells;
  state.counters["config_cells"] = static_cast<double>(stats.configuration_cells);
  state.counters["subproblems"] = static_cast<double>(stats.subproblems);
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["failures"] = static_cast<double>(stats.numerical_failures);
  state.counters["peak_rss_MB"] = usage.ru_maxrss / 1024.0;
}

// Configuration cells of a real roadmap: every finger in a random cell of the
// cover or of the merged partition of the convex polyhedron (5 fingers).
std::vector<caging::ConfigurationCell> real_cells(SqueezeCells cells, int fingers, int count) {
  const Object o = canonical("convex_polyhedron.off");
  caging::DecompositionOptions d;
  const auto w = caging::make_workspace<3>(o, d);
  caging::CellComplex<3> cx = w.decomposition.coarse;
  if (cells == SqueezeCells::kCover)
    cx = caging::convex_object_cover<3>(caging::convex_object_planes<3>(o, w.normalization), d.box_half_width);
  std::vector<caging::HPolytope> polytopes;
  for (const auto& c : cx.cells) {
    caging::HPolytope p;
    p.A.resize(static_cast<Eigen::Index>(c.normals.size()), 3);
    p.b.resize(static_cast<Eigen::Index>(c.normals.size()));
    for (std::size_t k = 0; k < c.normals.size(); ++k) {
      p.A.row(static_cast<Eigen::Index>(k)) = c.normals[k].transpose();
      p.b(static_cast<Eigen::Index>(k)) = c.offsets[k];
    }
    polytopes.push_back(p);
  }
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> pick(0, polytopes.size() - 1);
  std::vector<caging::ConfigurationCell> out(count);
  for (auto& c : out)
    for (int i = 0; i < fingers; ++i) c.fingers.push_back(polytopes[pick(rng)]);
  return out;
}

void subproblem(benchmark::State& state, SqueezeCells cells, bool ipopt) {
  const auto d = caging::make_dispersion("adj2", 5);
  const caging::ConvexSolver solver(*d, 3);
  const auto cs = real_cells(cells, 5, 500);
  std::size_t k = 0, failures = 0;
  for (auto _ : state) {
    const auto& c = cs[k++ % cs.size()];
    const caging::SolveResult r = ipopt ? caging::solve_with_ipopt(*d, 3, c) : solver.solve(c);
    failures += r.status == caging::SolveStatus::kNumericalFailure;
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["failures"] = static_cast<double>(failures);
}

const bool registered = [] {
  static const std::vector<Case> all = cases();
  const bool slow = std::getenv("CAGING_BENCH_SLOW") != nullptr;
  for (const auto& c : all) {
    const bool convex = caging::is_convex_object(c.object);
    const bool huge = c.name == "adj2_5f_polyhedron6";
    for (SqueezeCells cells : {SqueezeCells::kCover, SqueezeCells::kMerged, SqueezeCells::kTriangulation}) {
      if (cells == SqueezeCells::kCover && !convex && c.object.dimension == 3) continue;
      if (cells != SqueezeCells::kCover && huge && !slow) continue;
      if (cells == SqueezeCells::kTriangulation && c.object.dimension == 3 && c.options.fingers >= 4 && !slow) continue;
      auto* b = benchmark::RegisterBenchmark(
          ("n_finger/" + std::string(caging::to_string(cells)) + "/" + c.name).c_str(), n_finger, c, cells, 1);
      b->Unit(benchmark::kMillisecond);
      if (huge || (c.object.dimension == 3 && c.options.fingers >= 4 && cells != SqueezeCells::kCover))
        b->Iterations(1);
    }
  }
  // Figure 6.4a (thesis: 9078 s), one iteration per repetition, 1 and 2 threads.
  static const Case fig = figure_6_4a();
  for (int threads : {1, 2})
    benchmark::RegisterBenchmark(("fig6_4a/cover/adj2_3f_c8_3mindist/threads:" + std::to_string(threads)).c_str(),
                                 n_finger, fig, SqueezeCells::kCover, threads)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
  // The same on the merged partition with the exit slabs laid over it (5 + 4
  // cells against the cover's 7 + 4; what --decomposition auto now picks).
  benchmark::RegisterBenchmark("fig6_4a/merged/adj2_3f_c8_3mindist/threads:1", n_finger, fig, SqueezeCells::kMerged, 1)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1)
      ->UseRealTime();
  static const Case crate = mindist_case("crate.off", 0.3), star = mindist_case("star.json", 0.3);
  // The crate on the triangulation (142 cells, 103k configuration cells)
  // takes about 150 s: registered with CAGING_BENCH_SLOW=1 only.
  for (SqueezeCells cells : {SqueezeCells::kMerged, SqueezeCells::kTriangulation}) {
    if (cells == SqueezeCells::kTriangulation && !slow) continue;
    benchmark::RegisterBenchmark(("mindist/" + std::string(caging::to_string(cells)) + "/" + crate.name).c_str(),
                                 n_finger, crate, cells, 1)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  for (SqueezeCells cells : {SqueezeCells::kCover, SqueezeCells::kMerged, SqueezeCells::kTriangulation})
    benchmark::RegisterBenchmark(("mindist/" + std::string(caging::to_string(cells)) + "/" + star.name).c_str(),
                                 n_finger, star, cells, 1)
        ->Unit(benchmark::kMillisecond);
  // 1 vs 2 threads on the largest cover case.
  for (int threads : {1, 2})
    benchmark::RegisterBenchmark(("threads/cover/adj2_5f_polyhedron6/" + std::to_string(threads)).c_str(), n_finger,
                                 all[3], SqueezeCells::kCover, threads)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  for (SqueezeCells cells : {SqueezeCells::kCover, SqueezeCells::kMerged}) {
    const std::string name = caging::to_string(cells);
    benchmark::RegisterBenchmark(("subproblem/fast/" + name + "/adj2_5f_3d").c_str(), subproblem, cells, false)
        ->Unit(benchmark::kMicrosecond);
    benchmark::RegisterBenchmark(("subproblem/ipopt/" + name + "/adj2_5f_3d").c_str(), subproblem, cells, true)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(200);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
