// Whole two-finger computation, from the loaded object to the solution sets,
// for every canonical object; merged convex cells and the plain triangulation
// side by side. Run: build/bin/bench_two_finger --benchmark_repetitions=9
//   --benchmark_report_aggregates_only=true
#include <sys/resource.h>

#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/cages.h"
#include "caging/loaders.h"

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

const bool registered = [] {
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
