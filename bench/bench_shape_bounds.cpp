// Shape bounds (chapter V): conservative simplification of a dense polygon and
// caging between the simplified bounds, against caging a polygon with as many
// vertices as each bound has (the target: at most 10x).
#include <cmath>
#include <numbers>
#include <random>

#include <benchmark/benchmark.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/bounds/offset.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/bounds/simplify.h"
#include "support/shapes_3d.h"
#include "support/test_shapes.h"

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

// A noisy 4,000-point contour (the star's radius 1 +- 0.3, noise +-0.01) at a
// stated tolerance, end to end: the bounds within it, then both two-finger
// roadmaps between them. state.range(0): the tolerance in thousandths.
void BM_NoisyContour4000AtTolerance(benchmark::State& state) {
  const Object dense = dense_star(4000, 3);
  const double tolerance = static_cast<double>(state.range(0)) / 1000.0;
  std::size_t sets = 0;
  for (auto _ : state) {
    const caging::ShapeBounds b = caging::simplify_within(dense, tolerance);
    caging::TwoFingerCaging c(b);
    sets = c.result().solution_sets.size();
    state.counters["inner_vertices"] = b.inner.vertex_count();
    state.counters["outer_vertices"] = b.outer.vertex_count();
  }
  state.counters["sets"] = static_cast<double>(sets);
}
BENCHMARK(BM_NoisyContour4000AtTolerance)->Arg(20)->Arg(50)->Unit(benchmark::kMillisecond);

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

// 3D: the cup of test_shape_bounds_3d ([-2,2]^2 x [0,2], blind hole [-1,1]^2
// down to 0.5) between itself and a 0.05 thicker cup, against the cup alone;
// and a spiky ball on 42 rays with a 2-8% larger outer bound (no cages, more
// cells).
caging::ShapeBounds cup_bounds() {
  return {caging::test::cup(2, 1, 0, 0.5, 2, "inner"), caging::test::cup(2.05, 0.95, -0.05, 0.55, 2.05, "outer")};
}

caging::ShapeBounds spiky_bounds() {
  const auto g = caging::test::geodesic(1);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> grow(0.02, 0.08);
  std::vector<double> lower, upper;
  for (std::size_t k = 0; k < g.directions.size(); ++k) {
    lower.push_back(k < 12 ? 1.0 : 0.7);
    upper.push_back(lower.back() * (1.0 + grow(rng)));
  }
  return {caging::test::star_polyhedron(g, lower, "lower"), caging::test::star_polyhedron(g, upper, "upper")};
}

caging::ShapeBounds bounds_3d(int which) { return which == 0 ? cup_bounds() : spiky_bounds(); }

// The two-finger roadmap of a shape (the bounds or an exact object); range(1): 0 squeeze only, 1 both modes.
template <class Shape>
void cage_3d(benchmark::State& state, const Shape& shape) {
  caging::CageOptions o;
  o.stretch = state.range(1) != 0;
  for (auto _ : state) {
    caging::TwoFingerCaging c(shape, o);
    state.counters["cells"] = c.result().stats.workspace_cells;
    state.counters["sets"] = static_cast<double>(c.result().solution_sets.size());
  }
}

// range(0): 0 cup, 1 spiky ball.
void BM_Cage3DBetweenBounds(benchmark::State& state) { cage_3d(state, bounds_3d(static_cast<int>(state.range(0)))); }
BENCHMARK(BM_Cage3DBetweenBounds)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

void BM_Cage3DExact(benchmark::State& state) { cage_3d(state, bounds_3d(static_cast<int>(state.range(0))).inner); }
BENCHMARK(BM_Cage3DExact)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

void BM_Nesting3D(benchmark::State& state) {
  const caging::ShapeBounds b = bounds_3d(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(caging::mesh_containment_problem(b.inner.mesh, b.outer.mesh));
}
BENCHMARK(BM_Nesting3D)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Sphere fingers on the cube (one convex piece) and on the cup (non-convex:
// convex pieces, hulls, exact unions), growing only.
void BM_GrowBySphere(benchmark::State& state) {
  const Object o = state.range(0) == 0 ? caging::test::box({-1, -1, -1}, {1, 1, 1})
                                       : caging::test::cup(2, 1, 0, 0.5, 2);
  for (auto _ : state) {
    const caging::ShapeBounds b = caging::grow_by_sphere(o, 0.1);
    state.counters["inner_vertices"] = b.inner.vertex_count();
    state.counters["outer_vertices"] = b.outer.vertex_count();
  }
}
BENCHMARK(BM_GrowBySphere)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Squeezing with sphere fingers of radius 0.1 (subdivisions 0): range(0) 0 the cube, 1 the cup.
void BM_SqueezeSphereFingers(benchmark::State& state) {
  const Object object = state.range(0) == 0 ? caging::test::box({-1, -1, -1}, {1, 1, 1})
                                            : caging::test::cup(2, 1, 0, 0.5, 2);
  const caging::ShapeBounds b = caging::grow_by_sphere(object, 0.1);
  caging::CageOptions o;
  o.stretch = false;
  for (auto _ : state) {
    caging::TwoFingerCaging c(b, o);
    state.counters["cells"] = c.result().stats.workspace_cells;
    state.counters["sets"] = static_cast<double>(c.result().solution_sets.size());
  }
}
BENCHMARK(BM_SqueezeSphereFingers)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_EnclosingMesh642(benchmark::State& state) {
  const auto g = caging::test::geodesic(3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> jitter(0.9, 1.0);
  std::vector<double> radii;
  for (std::size_t k = 0; k < g.directions.size(); ++k) radii.push_back(jitter(rng));
  const Object dense = caging::test::star_polyhedron(g, radii, "dense");
  for (auto _ : state) benchmark::DoNotOptimize(caging::enclosing_mesh(dense, 40));
}
BENCHMARK(BM_EnclosingMesh642)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
