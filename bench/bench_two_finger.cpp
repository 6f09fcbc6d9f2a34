// Whole two-finger computation, from the loaded object to the solution sets,
// for every canonical object; merged convex cells and the plain triangulation
// side by side. Run: build/bin/bench_two_finger --benchmark_repetitions=9
//   --benchmark_report_aggregates_only=true
#include <sys/resource.h>

#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/geometry/loaders.h"

namespace {

const std::vector<std::string> kObjects{"star.json",  "phone.json", "jigsaw.json",  "snake.json",
                                        "gun.json",   "maze.json",  "hexagon.off",  "culled.off",
                                        "crate.off",  "saw_k4.json", "convex_polygon.json", "convex_polyhedron.off"};

void two_finger(benchmark::State& state, const std::string& name, bool merge) {
  const caging::Object object = caging::load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
  caging::CageOptions options;
  options.decomposition.merge_cells = merge;
  caging::CageStats stats;
  std::size_t sets = 0;
  for (auto _ : state) {
    caging::TwoFingerCaging caging(object, options);
    stats = caging.result().stats;
    sets = caging.result().solution_sets.size();
    benchmark::DoNotOptimize(sets);
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["vertices"] = object.vertex_count();
  state.counters["cells"] = stats.workspace_cells;
  state.counters["simplices"] = stats.workspace_cells_fine;
  state.counters["config_cells"] = static_cast<double>(stats.configuration_cells);
  state.counters["subproblems"] = static_cast<double>(stats.subproblems);
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["us_per_subproblem"] = benchmark::Counter(
      static_cast<double>(stats.subproblems) * state.iterations() * 1e-6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["peak_rss_MB"] = usage.ru_maxrss / 1024.0;
}

// Queries after the roadmaps are built: random placements with both fingers
// in the free space near the object (both modes answered per query).
void query(benchmark::State& state, const std::string& name) {
  const caging::Object object = caging::load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
  const caging::TwoFingerCaging caging(object);
  const int dim = object.dimension;
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(dim, 1e300), hi = -lo;
  auto extend = [&](const Eigen::VectorXd& p) { lo = lo.cwiseMin(p), hi = hi.cwiseMax(p); };
  for (const auto& poly : object.polygons)
    for (const auto& p : poly) extend(p);
  for (const auto& p : object.mesh.vertices) extend(p);
  std::mt19937 rng(5);
  std::vector<caging::Placement> placements;
  while (placements.size() < 1000) {
    caging::Placement p(2, Eigen::VectorXd(dim));
    for (auto& x : p)
      for (int i = 0; i < dim; ++i) x(i) = std::uniform_real_distribution<double>(lo(i), hi(i))(rng);
    try {
      (void)caging.query(p);
      placements.push_back(p);
    } catch (const caging::InputError&) {
    }
  }
  std::size_t k = 0, caged = 0;
  for (auto _ : state) {
    const auto a = caging.query(placements[k++ % placements.size()]);
    caged += a.squeeze.caged + a.stretch.caged;
    benchmark::DoNotOptimize(caged);
  }
  state.counters["caged_fraction"] = static_cast<double>(caged) / static_cast<double>(state.iterations());
}

const bool registered = [] {
  for (const char* name : {"maze.json", "crate.off"})
    benchmark::RegisterBenchmark((std::string("query/") + name).c_str(), query, std::string(name))
        ->Unit(benchmark::kMicrosecond);
  for (const auto& name : kObjects) {
    benchmark::RegisterBenchmark(("two_finger/merged/" + name).c_str(), two_finger, name, true)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("two_finger/triangulation/" + name).c_str(), two_finger, name, false)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
