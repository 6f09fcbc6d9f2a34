// Sampling-based escape analysis next to the exact method, side by side: the
// time to bracket one squeezing maximal distance to within 2% by bisection
// with the OMPL checker, and the time the exact roadmap takes for all cages
// of the same object. Run: build/bin/bench_escape --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/geometry/loaders.h"
#include "caging/planners/escape.h"

namespace {

const std::vector<std::string> kObjects{"star.json", "phone.json", "hexagon.off"};

caging::Object load(const std::string& name) {
  return caging::load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
}

void exact_roadmap(benchmark::State& state, const std::string& name) {
  const caging::Object object = load(name);
  caging::CageOptions options;
  options.stretch = false;
  std::size_t sets = 0;
  for (auto _ : state) {
    caging::TwoFingerCaging caging(object, options);
    sets = caging.result().solution_sets.size();
    benchmark::DoNotOptimize(sets);
  }
  state.counters["sets"] = static_cast<double>(sets);
}

// Bisection from the representative of the best squeezing cage; the exact
// critical value is reported next to the bracket.
void bisection(benchmark::State& state, const std::string& name) {
  const caging::Object object = load(name);
  caging::CageOptions options;
  options.stretch = false;
  const caging::TwoFingerCaging caging(object, options);
  const auto& sets = caging.result().solution_sets;
  if (sets.empty()) {
    state.SkipWithError("no squeezing cage");
    return;
  }
  const caging::SolutionSet& best = sets.front();
  const caging::planners::EscapeProblem problem(object, 2, caging::planners::distance_dispersion(),
                                                caging::planners::LevelMode::kSqueeze);
  caging::planners::BracketOptions bracket;
  bracket.escape.time_limit = 0.5;
  bracket.relative_tolerance = 0.02;
  caging::planners::Bracket b;
  for (auto _ : state) {
    b = caging::planners::bracket_critical_value(problem, best.representative, bracket);
    benchmark::DoNotOptimize(b.steps);
  }
  state.counters["exact_critical"] = best.critical_value;
  state.counters["escape_level"] = b.escape_level.value_or(-1.0);
  state.counters["no_escape_level"] = b.no_escape_level;
  state.counters["planner_runs"] = b.steps;
}

[[maybe_unused]] const bool registered = [] {
  for (const auto& name : kObjects) {
    benchmark::RegisterBenchmark(("exact_all_cages/" + name).c_str(), exact_roadmap, name)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark(("bisection_one_cage/" + name).c_str(), bisection, name)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1);
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
