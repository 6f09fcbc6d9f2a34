// Real objects end to end (issue 16): YCB collision models (V-HACD hulls,
// 4-9 overlapping convex pieces: the exact union, then both two-finger
// modes) and a MuJoCo body of 10 geoms (boxes and curved geoms between
// bounds), and the YCB scans (15,728 triangles, read from ../shared/real/ycb
// next to the source tree; skipped when absent) and one subdivided to
// 100,016 triangles: load as a soup, scan bounds within the default
// --max-cells, both two-finger modes, with the wrapped inner bound (scan/)
// and the voxel one (scan_voxels/). Run: build/bin/bench_real_objects --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <sys/resource.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <benchmark/benchmark.h>

#include "caging/bounds/scan_bounds.h"
#include "caging/geometry/loaders.h"
#include "caging/importers/mjcf_body.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"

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
    caging::Object object;
    try {
      object = caging::load_object(path);
    } catch (const caging::InputError& e) {  // the drill's 9 hulls: their union is not a closed manifold
      state.SkipWithError(e.what());
      return;
    }
    result = caging::TwoFingerCaging(object).result();
    triangles = object.mesh.triangles.size();
    benchmark::DoNotOptimize(result);
  }
  report(state, result, triangles);
}

std::string scan_path(const std::string& name) {
  return std::string(CAGING_SOURCE_DIR) + "/../shared/real/ycb/" + name + "_textured_simple_reoriented.obj";
}

// Every triangle cut in 4 at its edge midpoints, then the first ones in 3 at
// their centroids until `target` triangles: the same surface, denser.
caging::TriangleMesh subdivided(caging::TriangleMesh m, std::size_t target) {
  std::map<std::pair<int, int>, int> midpoint;
  auto mid = [&](int a, int b) {
    auto [it, fresh] = midpoint.emplace(std::minmax(a, b), static_cast<int>(m.vertices.size()));
    if (fresh) m.vertices.push_back(0.5 * (m.vertices[a] + m.vertices[b]));
    return it->second;
  };
  std::vector<std::array<int, 3>> out;
  for (const auto& t : m.triangles) {
    const int ab = mid(t[0], t[1]), bc = mid(t[1], t[2]), ca = mid(t[2], t[0]);
    out.insert(out.end(), {{t[0], ab, ca}, {ab, t[1], bc}, {ca, bc, t[2]}, {ab, bc, ca}});
  }
  std::vector<std::array<int, 3>> result;
  for (std::size_t k = 0; k < out.size(); ++k) {
    const auto& t = out[k];
    if (out.size() + 2 * k >= target) {
      result.push_back(t);
      continue;
    }
    const int c = static_cast<int>(m.vertices.size());
    m.vertices.push_back((m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0);
    result.insert(result.end(), {{t[0], t[1], c}, {t[1], t[2], c}, {t[2], t[0], c}});
  }
  m.triangles = std::move(result);
  return m;
}

void scan(benchmark::State& state, const std::string& name, std::size_t triangles_wanted, caging::ScanInner inner) {
  const std::string path = scan_path(name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("no " + path).c_str());
    return;
  }
  caging::CageResult result;
  std::size_t triangles = 0;
  for (auto _ : state) {
    caging::Object soup = caging::load_mesh_soup(path);
    if (triangles_wanted > soup.mesh.triangles.size()) soup.mesh = subdivided(soup.mesh, triangles_wanted);
    caging::ScanBoundsOptions options;
    options.inner = inner;
    const caging::ScanBounds bounds = caging::scan_bounds(soup.mesh, path, options);
    result = caging::TwoFingerCaging(bounds.bounds).result();
    triangles = soup.mesh.triangles.size();
    state.counters["inner_triangles"] = static_cast<double>(bounds.bounds.inner.mesh.triangles.size());
    state.counters["outer_triangles"] = static_cast<double>(bounds.bounds.outer.mesh.triangles.size());
    // Distances in millimetres (the YCB files are in metres).
    state.counters["inner_mm"] = 1000.0 * bounds.inner_distance;
    state.counters["outer_mm"] = 1000.0 * bounds.outer_distance;
    state.counters["wrapped_inner"] = bounds.inner_construction == "voxels" ? 0.0 : 1.0;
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
    caging::MjcfBody body;
    try {
      body = caging::load_mjcf_body(path, "mug");
    } catch (const caging::InputError& e) {  // refused as self-intersecting by the importer
      state.SkipWithError(e.what());
      return;
    }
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
  // scan/: the inner bound a wrap of the eroded inside (the default);
  // scan_voxels/: the voxel staircase (before it), side by side.
  for (const char* name : {"YcbBanana", "YcbMustardBottle", "YcbPowerDrill"})
    for (const auto& [row, inner] : {std::pair{"scan/", caging::ScanInner::kErodedWrap},
                                     std::pair{"scan_voxels/", caging::ScanInner::kVoxels}})
      benchmark::RegisterBenchmark((std::string(row) + name).c_str(), scan, std::string(name), std::size_t{0}, inner)
          ->Unit(benchmark::kMillisecond)
          ->Iterations(1);
  benchmark::RegisterBenchmark("scan/YcbBanana_subdivided_100k", scan, std::string("YcbBanana"), std::size_t{100016},
                               caging::ScanInner::kErodedWrap)
      ->Unit(benchmark::kMillisecond)
      ->Iterations(1);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
