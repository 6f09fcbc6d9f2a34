// Shape bounds (chapter V): conservative simplification of a dense polygon and
// caging between the simplified bounds, against caging a polygon with as many
// vertices as each bound has (the target: at most 10x).
#include <cmath>
#include <numbers>
#include <random>

#include <benchmark/benchmark.h>

#include "caging/cages.h"
#include "caging/offset.h"
#include "caging/simplify.h"
#include "test_shapes.h"

namespace {

using caging::Object;
using caging::Vec2;

using caging::test::dense_star;

void BM_Simplify2000To40(benchmark::State& state) {
  const Object dense = dense_star(2000, 3);
  for (auto _ : state) benchmark::DoNotOptimize(caging::simplify_conservative(dense, 40));
}
BENCHMARK(BM_Simplify2000To40)->Unit(benchmark::kMillisecond);

// state.range(0): vertices of each bound (40: the K; 20: the two
// bounds together have as many vertices as the 40-vertex polygon).
void BM_CageBetweenBounds2000(benchmark::State& state) {
  const caging::ShapeBounds b = caging::simplify_conservative(dense_star(2000, 3), static_cast<int>(state.range(0)));
  state.counters["inner_vertices"] = b.inner.vertex_count();
  state.counters["outer_vertices"] = b.outer.vertex_count();
  for (auto _ : state) {
    caging::TwoFingerCaging c(b);
    benchmark::DoNotOptimize(c.result().solution_sets.size());
  }
}
BENCHMARK(BM_CageBetweenBounds2000)->Arg(40)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_SqueezeBetweenBounds2000(benchmark::State& state) {
  const caging::ShapeBounds b = caging::simplify_conservative(dense_star(2000, 3), static_cast<int>(state.range(0)));
  caging::CageOptions o;
  o.stretch = false;
  for (auto _ : state) {
    caging::TwoFingerCaging c(b, o);
    benchmark::DoNotOptimize(c.result().solution_sets.size());
  }
}
BENCHMARK(BM_SqueezeBetweenBounds2000)->Arg(40)->Unit(benchmark::kMillisecond);

void BM_SqueezePolygon40(benchmark::State& state) {
  const Object p = dense_star(40, 3);
  caging::CageOptions o;
  o.stretch = false;
  for (auto _ : state) {
    caging::TwoFingerCaging c(p, o);
    benchmark::DoNotOptimize(c.result().solution_sets.size());
  }
}
BENCHMARK(BM_SqueezePolygon40)->Unit(benchmark::kMillisecond);

void BM_CagePolygon40(benchmark::State& state) {
  const Object o = dense_star(40, 3);
  for (auto _ : state) {
    caging::TwoFingerCaging c(o);
    benchmark::DoNotOptimize(c.result().solution_sets.size());
  }
}
BENCHMARK(BM_CagePolygon40)->Unit(benchmark::kMillisecond);

void BM_CageDiscFingersCShape(benchmark::State& state) {
  Object c = dense_star(3, 0);  // for its source and dimension; the C shape's polygon below
  c.polygons = {{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}};
  for (auto _ : state) {
    caging::TwoFingerCaging e(caging::grow_by_disc(c, 0.05));
    benchmark::DoNotOptimize(e.result().solution_sets.size());
  }
}
BENCHMARK(BM_CageDiscFingersCShape)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
