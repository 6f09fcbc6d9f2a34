// Combined squeezing and stretching caging (thesis chapter VII) on the maze
// (scenes/objects/maze.json; target <= 50 ms single thread):
//   Maze_Formation2_Lower0   delta_p^2 of two fingers 3.4 apart (across the
//                            maze's first chamber, as bench_robust), lambda
//                            0.5, lower bound 0: the fingers may neither come
//                            closer than the formation nor spread past b;
//   Maze_Formation2_NoLower  the same without a lower bound (squeezing);
//   Maze_Formation2_Lower0_threads2  what two threads gain;
//   ConvexPolygon_Formation3_Lower0  three fingers (a triangle), lambda 0.5.
// Whole computation, object loaded -> solution sets. Counters: the QPs
// (cells, facets), the facets decided without one, the time per QP and the
// share of the whole run spent in QPs.
// Run: build/bin/bench_combined --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <limits>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/geometry/loaders.h"
#include "caging/roadmaps/combined_caging.h"

namespace {

using V = Eigen::Vector2d;

struct Case {
  std::string name;
  caging::Object object;
  caging::CombinedOptions options;
};

caging::CombinedOptions options_of(std::vector<V> formation, double lambda, double lower, int threads = 1) {
  caging::CombinedOptions o;
  o.formation = std::move(formation);
  o.lambda = lambda;
  o.lower = lower;
  o.threads = threads;
  return o;
}

std::vector<Case> cases() {
  const std::string dir = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/";
  const caging::Object maze = caging::load_object(dir + "maze.json");
  const caging::Object convex = caging::load_object(dir + "convex_polygon.json");
  const std::vector<V> across{V(0.8, 1.8), V(4.2, 1.8)};
  const double none = -std::numeric_limits<double>::infinity();
  return {{"Maze_Formation2_Lower0", maze, options_of(across, 0.5, 0.0)},
          {"Maze_Formation2_NoLower", maze, options_of(across, 0.5, none)},
          {"Maze_Formation2_Lower0_threads2", maze, options_of(across, 0.5, 0.0, 2)},
          {"ConvexPolygon_Formation3_Lower0", convex, options_of({V(-2, 0), V(2, 0.5), V(0, 2.5)}, 0.5, 0.0)}};
}

void run_case(benchmark::State& state, const Case& c) {
  caging::CombinedStats stats;
  std::size_t sets = 0;
  for (auto _ : state) {
    const caging::CombinedCaging combined(c.object, c.options);
    stats = combined.result().stats;
    sets = combined.result().solution_sets.size();
    benchmark::DoNotOptimize(sets);
  }
  const double qps = static_cast<double>(stats.cell_subproblems + stats.facet_subproblems);
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["config_cells"] = static_cast<double>(stats.configuration_cells);
  state.counters["nodes"] = static_cast<double>(stats.nodes);
  state.counters["cell_qps"] = static_cast<double>(stats.cell_subproblems);
  state.counters["facet_qps"] = static_cast<double>(stats.facet_subproblems);
  state.counters["facets_decided"] = static_cast<double>(stats.facets_decided);
  state.counters["us_per_qp"] = qps > 0 ? 1e6 * stats.qp_seconds / qps : 0.0;
  state.counters["qp_share"] = stats.qp_seconds / stats.seconds;
  state.counters["failures"] = static_cast<double>(stats.numerical_failures);
}

const bool registered = [] {
  for (const Case& c : cases())
    benchmark::RegisterBenchmark(c.name.c_str(), [c](benchmark::State& s) { run_case(s, c); })
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime();
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
