// Trials per second of the physics validation, per engine, for a 2D cage (the
// C shape's squeezing cage; the maze's set 0, where the compliant fingers
// yield) and a 3D cage (the culled box's first squeezing cage), single thread.
// Each iteration runs one full trial (T = 2 s of simulated time at a 1 ms
// step); the trial number advances each iteration. BM_Default200 times one
// default validation of one cage: 200 trials per engine within tolerance
// (the exceeded control is timed per trial above). The n-finger protocol:
// 3 fingers with adj2 around the convex polygon (2D) and 4 fingers with
// maxpair around the convex polyhedron (3D), the first cage of the
// n-finger roadmap, within tolerance and exceeded (the OMPL escape-path
// search is setup, outside the timed loop). Kept formations: the slot box's
// robust cage (the formation across the cavity, thesis chapter VIII) for
// p = 2 and p = infinity side by side, within tolerance: the monitor's exact
// delta_inf samples rotations, so it is evaluated only when cheap bounds
// (the last step's rotation above, delta_2 / sqrt(n) below) cannot settle
// the check and the record. trials_per_second is per CPU second of this thread.
#include <memory>
#include <string>
#include <utility>

#include <benchmark/benchmark.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/solvers/dispersion.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/geometry/loaders.h"
#include "caging/validation/validation.h"

namespace {

using namespace caging;
using namespace caging::validation;

std::unique_ptr<Validation> make(const Object& o, bool exceed) {
  const TwoFingerCaging caging(o);
  const auto& s = caging.result().solution_sets.front();
  ProtocolOptions opt;
  opt.exceed = exceed;
  return std::make_unique<Validation>(
      o, CageSpec{s.mode == CageMode::kSqueeze ? Mode::kSqueeze : Mode::kStretch, s.critical_value, s.representative},
      opt);
}

const Validation& c_shape(bool exceed) {
  static const Object o = parse_polygon_json(
      R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})", "c_shape");
  static auto within = make(o, false);
  static auto exceeded = make(o, true);
  return exceed ? *exceeded : *within;
}

const Validation& culled(bool exceed) {
  static const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/culled.off");
  static auto within = make(o, false);
  static auto exceeded = make(o, true);
  return exceed ? *exceeded : *within;
}

const Validation& maze0() {
  static const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/maze.json");
  static auto within = make(o, false);
  return *within;
}

std::unique_ptr<Validation> make_n(const Object& o, int fingers, const std::string& dispersion, bool exceed) {
  NFingerOptions n;
  n.fingers = fingers;
  n.dispersion = dispersion;
  const NFingerCaging caging(o, n);
  const auto& s = caging.result().solution_sets.front();
  CageSpec spec;
  spec.critical_value = s.critical_value;
  spec.placement = s.representative;
  spec.dispersion = make_dispersion(dispersion, fingers);
  ProtocolOptions opt;
  opt.exceed = exceed;
  return std::make_unique<Validation>(o, spec, opt);
}

const Validation& polygon3(bool exceed) {
  static const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/convex_polygon.json");
  static auto within = make_n(o, 3, "adj2", false);
  static auto exceeded = make_n(o, 3, "adj2", true);
  return exceed ? *exceeded : *within;
}

const Validation& polyhedron4(bool exceed) {
  static const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/convex_polyhedron.off");
  static auto within = make_n(o, 4, "maxpair", false);
  static auto exceeded = make_n(o, 4, "maxpair", true);
  return exceed ? *exceeded : *within;
}

// The slot box's robust set holding the formation as placed, as a CageSpec.
std::unique_ptr<Validation> make_slot_robust(DeformationNorm norm) {
  static const Object o = parse_polygon_json(
      R"({"dimension": 2, "polygons": [[[-2,-1],[2,-1],[2,1],[0.25,1],[0.25,0.5],[1.5,0.5],[1.5,-0.5],[-1.5,-0.5],)"
      R"([-1.5,0.5],[-0.25,0.5],[-0.25,1],[-2,1]]]})",
      "slot_box");
  RobustOptions options;
  options.formation.points = {Eigen::Vector2d(-1.4, 0.0), Eigen::Vector2d(1.4, 0.0)};
  options.norm = norm;
  const RobustCaging robust(o, options);
  const RobustSolutionSet* best = nullptr;
  for (const auto& s : robust.result().solution_sets)
    if (!best || s.min_deformation < best->min_deformation) best = &s;
  CageSpec spec;
  spec.critical_value = best->tolerance;
  spec.placement = best->representative;
  spec.deformation = DeformationTolerance{options.formation, norm, {}};
  return std::make_unique<Validation>(o, spec, ProtocolOptions{});
}

// The maze's first robust set of the formation across its first chamber
// (0.8,1.8 and 4.2,1.8; p = infinity, m = 16, M = 64): its trials, exceeded.
const Validation& maze_robust_exceeded() {
  static const auto v = [] {
    const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/maze.json");
    RobustOptions options;
    options.formation.points = {Eigen::Vector2d(0.8, 1.8), Eigen::Vector2d(4.2, 1.8)};
    options.norm = DeformationNorm::kInf;
    const RobustCaging robust(o, options);
    const auto& s = robust.result().solution_sets.front();
    CageSpec spec;
    spec.critical_value = s.tolerance;
    spec.placement = s.representative;
    spec.deformation = DeformationTolerance{options.formation, options.norm, {}};
    ProtocolOptions opt;
    opt.exceed = true;
    return std::make_unique<Validation>(o, spec, opt);
  }();
  return *v;
}

const Validation& slot_robust(DeformationNorm norm) {
  static auto p2 = make_slot_robust(DeformationNorm::kTwo);
  static auto pinf = make_slot_robust(DeformationNorm::kInf);
  return norm == DeformationNorm::kTwo ? *p2 : *pinf;
}

void run(benchmark::State& state, const Validation& v, Engine e) {
  int trial = 0, escapes = 0, invalid = 0;
  for (auto _ : state) {
    const TrialResult r = v.run_trial(e, trial++);
    escapes += r.escaped;
    invalid += r.invalid;
    benchmark::DoNotOptimize(r.steps);
  }
  state.counters["trials_per_second"] = benchmark::Counter(static_cast<double>(trial), benchmark::Counter::kIsRate);
  state.counters["escapes"] = escapes;
  state.counters["invalid"] = invalid;
}

// One default validation of the C shape's cage: 200 trials on each engine.
void BM_Default200(benchmark::State& state) {
  static const Object o = parse_polygon_json(
      R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})", "c_shape");
  int escapes = 0, invalid = 0;
  for (auto _ : state) {
    const auto v = make(o, false);
    for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
      const EngineResult r = v->run(e);
      escapes += r.escapes;
      invalid += r.invalid;
    }
  }
  state.counters["escapes"] = escapes;
  state.counters["invalid"] = invalid;
}

}  // namespace

// BM_<case>_MuJoCo and BM_<case>_Bullet for each validation, one trial an iteration.
const bool kTrialBenchmarks = [] {
  using Case = std::pair<const char*, const Validation& (*)()>;
  const Case cases[] = {
      {"CShape", []() -> const Validation& { return c_shape(false); }},
      {"CShapeExceeded", []() -> const Validation& { return c_shape(true); }},
      {"Culled", []() -> const Validation& { return culled(false); }},
      {"CulledExceeded", []() -> const Validation& { return culled(true); }},
      {"Maze0", []() -> const Validation& { return maze0(); }},
      {"Polygon3Adj2", []() -> const Validation& { return polygon3(false); }},
      {"Polygon3Adj2Exceeded", []() -> const Validation& { return polygon3(true); }},
      {"Polyhedron4Maxpair", []() -> const Validation& { return polyhedron4(false); }},
      {"Polyhedron4MaxpairExceeded", []() -> const Validation& { return polyhedron4(true); }},
      {"SlotRobustP2", []() -> const Validation& { return slot_robust(DeformationNorm::kTwo); }},
      {"SlotRobustPinf", []() -> const Validation& { return slot_robust(DeformationNorm::kInf); }},
      {"MazeRobustPinfExceeded", []() -> const Validation& { return maze_robust_exceeded(); }},
  };
  const std::pair<Engine, const char*> engines[] = {{Engine::kMuJoCo, "MuJoCo"}, {Engine::kBullet, "Bullet"}};
  for (const Case& c : cases)
    for (const auto& e : engines) {
      const auto validation = c.second;
      const Engine engine = e.first;
      benchmark::RegisterBenchmark((std::string("BM_") + c.first + "_" + e.second).c_str(),
                                   [validation, engine](benchmark::State& s) { run(s, validation(), engine); })
          ->Unit(benchmark::kMillisecond)
          ->MinTime(2.0);
    }
  return true;
}();
BENCHMARK(BM_Default200)->Unit(benchmark::kSecond)->Iterations(1);

BENCHMARK_MAIN();
