// Per-subproblem time of the convex solver: the fast path and Ipopt on the
// same random cells (each finger in a random triangle / tetrahedron).
// Run: build/bin/bench_convex_solver --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/solvers/convex_solver.h"
#include "caging/solvers/dispersion.h"
#include "support/random_cells.h"

namespace {

using caging::ConfigurationCell;

// The test suites' random cells (tests/support/random_cells.h), so the timed cells are those whose answers are
// checked against Ipopt there.
std::vector<ConfigurationCell> cells(int n, int w, int count) {
  std::mt19937 rng(static_cast<unsigned>(1000 * n + w));
  std::vector<ConfigurationCell> out;
  for (int k = 0; k < count; ++k) out.push_back(caging::testing::random_cell(n, w, rng));
  return out;
}

void fast(benchmark::State& state, const std::string& name, int n, int w) {
  const auto d = caging::make_dispersion(name, n);
  const caging::ConvexSolver solver(*d, w);
  const auto cs = cells(n, w, 1000);
  std::size_t k = 0, failures = 0;
  for (auto _ : state) {
    const caging::SolveResult r = solver.solve(cs[k++ % cs.size()]);
    failures += r.status != caging::SolveStatus::kOptimal;
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["per_solve_us"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-6, benchmark::Counter::kIsRate |
                                                                                benchmark::Counter::kInvert);
}

void ipopt(benchmark::State& state, const std::string& name, int n, int w) {
  const auto d = caging::make_dispersion(name, n);
  const auto cs = cells(n, w, 1000);
  std::size_t k = 0, failures = 0;
  for (auto _ : state) {
    const caging::SolveResult r = caging::solve_with_ipopt(*d, w, cs[k++ % cs.size()]);
    failures += r.status != caging::SolveStatus::kOptimal;
    benchmark::DoNotOptimize(r.value);
  }
  state.counters["failures"] = static_cast<double>(failures);
}

#define CAGING_BENCH(name, n, w)                                                                     \
  BENCHMARK_CAPTURE(fast, name##_##n##f_##w##d, #name, n, w)->Unit(benchmark::kMicrosecond);         \
  BENCHMARK_CAPTURE(ipopt, name##_##n##f_##w##d, #name, n, w)->Unit(benchmark::kMillisecond)->Iterations(200);

CAGING_BENCH(adj2, 2, 2)
CAGING_BENCH(adj2, 3, 2)
CAGING_BENCH(adj2, 4, 2)
CAGING_BENCH(adj2, 2, 3)
CAGING_BENCH(adj2, 5, 3)
CAGING_BENCH(maxpair, 3, 2)

}  // namespace

BENCHMARK_MAIN();
