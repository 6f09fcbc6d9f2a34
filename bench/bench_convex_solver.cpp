// Per-subproblem time of the convex solver: the fast path and Ipopt on the
// same random cells (each finger in a random triangle / tetrahedron).
// Run: build/bin/bench_convex_solver --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <benchmark/benchmark.h>

#include "caging/solvers/convex_solver.h"
#include "caging/solvers/dispersion.h"

namespace {

using caging::ConfigurationCell;
using caging::HPolytope;

HPolytope random_simplex(int w, std::mt19937& rng) {
  std::uniform_real_distribution<double> c(-1.0, 1.0), u(-0.6, 0.6);
  for (;;) {
    Eigen::VectorXd center(w);
    for (int k = 0; k < w; ++k) center(k) = c(rng);
    std::vector<Eigen::VectorXd> v;
    for (int k = 0; k <= w; ++k) {
      Eigen::VectorXd p(w);
      for (int j = 0; j < w; ++j) p(j) = center(j) + u(rng);
      v.push_back(p);
    }
    Eigen::MatrixXd m(w, w);
    for (int k = 0; k < w; ++k) m.col(k) = v[k + 1] - v[0];
    if (std::abs(m.determinant()) < 1e-3) continue;
    HPolytope p;
    p.A.resize(w + 1, w);
    p.b.resize(w + 1);
    for (int f = 0; f <= w; ++f) {
      std::vector<Eigen::VectorXd> q;
      for (int k = 0; k <= w; ++k)
        if (k != f) q.push_back(v[k]);
      Eigen::VectorXd nrm(w);
      if (w == 2) {
        nrm << q[1](1) - q[0](1), q[0](0) - q[1](0);
      } else {
        nrm = Eigen::Vector3d(q[1] - q[0]).cross(Eigen::Vector3d(q[2] - q[0]));
      }
      nrm.normalize();
      double off = nrm.dot(q[0]);
      if (nrm.dot(v[f]) > off) nrm = -nrm, off = -off;
      p.A.row(f) = nrm.transpose();
      p.b(f) = off;
    }
    return p;
  }
}

std::vector<ConfigurationCell> cells(int n, int w, int count) {
  std::mt19937 rng(static_cast<unsigned>(1000 * n + w));
  std::vector<ConfigurationCell> out(count);
  for (auto& c : out)
    for (int i = 0; i < n; ++i) c.fingers.push_back(random_simplex(w, rng));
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
