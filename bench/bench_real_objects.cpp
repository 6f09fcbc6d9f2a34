// Real objects end to end (issue 16): YCB collision models (V-HACD hulls,
// 4-9 overlapping convex pieces: the exact union, then both two-finger
// modes) and a MuJoCo body of 10 geoms (boxes and curved geoms between
// bounds). Run: build/bin/bench_real_objects --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <sys/resource.h>

#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

#include "caging/geometry/loaders.h"
#include "caging/importers/mjcf_body.h"
#include "caging/roadmaps/two_finger.h"

namespace {

void report(benchmark::State& state, const caging::CageResult& result, std::size_t triangles) {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["cells"] = result.stats.workspace_cells;
  state.counters["config_cells"] = static_cast<double>(result.stats.configuration_cells);
  state.counters["sets"] = static_cast<double>(result.solution_sets.size());
  state.counters["peak_rss_MB"] = usage.ru_maxrss / 1024.0;
}

void collision_hulls(benchmark::State& state, const std::string& name) {
  const std::string path = std::string(CAGING_SOURCE_DIR) + "/tests/data/real/" + name;
  caging::CageResult result;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const caging::Object object = caging::load_object(path);
    result = caging::TwoFingerCaging(object).result();
    triangles = object.mesh.triangles.size();
    benchmark::DoNotOptimize(result);
  }
  report(state, result, triangles);
}

// A mug-like body of 10 geoms: a base, 6 wall boxes, a handle of 2 capsules and a sphere knob.
std::string ten_geom_model() {
  return R"(<mujoco><worldbody><body name="mug">
  <geom type="cylinder" size="0.5 0.05" pos="0 0 0.05"/>
  <geom type="box" size="0.05 0.5 0.4" pos="0.5 0 0.45"/>
  <geom type="box" size="0.05 0.5 0.4" pos="-0.5 0 0.45"/>
  <geom type="box" size="0.5 0.05 0.4" pos="0 0.5 0.45"/>
  <geom type="box" size="0.5 0.05 0.4" pos="0 -0.5 0.45"/>
  <geom type="box" size="0.3 0.3 0.02" pos="0 0 0.88" euler="0 0 0.785"/>
  <geom type="box" size="0.05 0.05 0.3" pos="0.8 0 0.45"/>
  <geom type="capsule" size="0.04 0.15" pos="0.65 0 0.75" euler="0 1.5708 0"/>
  <geom type="capsule" size="0.04 0.15" pos="0.65 0 0.15" euler="0 1.5708 0"/>
  <geom type="sphere" size="0.08" pos="0 0 0.95"/>
</body></worldbody></mujoco>)";
}

void mjcf_body(benchmark::State& state) {
  const std::string path = "/tmp/caging_bench_mug.xml";
  std::ofstream(path) << ten_geom_model();
  caging::CageResult result;
  std::size_t triangles = 0;
  for (auto _ : state) {
    const caging::MjcfBody body = caging::load_mjcf_body(path, "mug");
    result = caging::TwoFingerCaging(body.bounds).result();
    triangles = body.bounds.outer.mesh.triangles.size();
    benchmark::DoNotOptimize(result);
  }
  report(state, result, triangles);
}

const bool registered = [] {
  for (const char* name : {"YcbBanana_collision_vhacd.obj", "YcbMustardBottle_collision_vhacd.obj",
                           "YcbPowerDrill_collision_vhacd.obj"})
    benchmark::RegisterBenchmark((std::string("hulls/") + name).c_str(), collision_hulls, std::string(name))
        ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("mjcf/mug_10_geoms", mjcf_body)->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
