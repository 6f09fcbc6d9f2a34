// Robust caging (thesis chapter VIII) on the cases of Table 8.1, recreated
// from the text (the thesis gives neither its objects nor its formations):
//   Fig8_5c  p = 2,   m = 32, M = 64: the maze (scenes/objects/maze.json), two
//            fingers stretched across its first chamber (an immobilizing
//            stretching grasp, as the text says of Figure 8.5's formation);
//   Fig8_7   p = inf, m = 16, M = 64: the same;
//   Letter_X p = inf, m = 16, M = 64: block letters I J R O C A G E (O with an
//            accessible slit: no closed hole), three fingers at a grasp of
//            each (Figure 8.8: cages from grasps): two pinching a bar and one
//            beyond the letter (I, J, R, C, G, E), inside the O's bowl, or
//            stretched in the A's notch with one above (that grasp escapes by
//            tilting: its tolerance is 0).
// And 3D with the rotation about a fixed axis (section 8.7), next to its 2D
// counterpart in the same run:
//   Slot2d       p = inf, m = 16, M = 64: the slot box of the robust tests,
//                two fingers across its cavity;
//   Slot3d_closed  the same section extruded along z and closed at both ends
//                (tests/support/robust_3d_shapes.h), formation and axis z:
//                the same tolerance, from a 3D roadmap;
//   Slot3d_open  open at both ends: no cage (tolerance 0);
//   FrameBox3d   tests/data/good/frame_box.off (a 4 x 4 x 1 frame round a
//                square hole along z), one finger in the hole and one
//                outside, about z: they slide out along z (tolerance 0).
//   YcbMustard3d p = inf, m = 8, M = 16: the YCB mustard bottle's collision
//                hulls (tests/data/real), two fingers either side of it,
//                about z (its long axis): it slides out (tolerance 0); the
//                largest 3D roadmap here (228 cells).
// Whole computation, object loaded -> solution sets and the query of the
// formation as placed. Counters: subproblems of both roadmaps, the time per
// subproblem (total time / subproblems), solution sets, configuration cells.
// Run: build/bin/bench_robust --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "caging/geometry/loaders.h"
#include "caging/roadmaps/robust_caging.h"

#include "support/robust_3d_shapes.h"
#include "support/test_shapes.h"

namespace {

using caging::DeformationNorm;
using caging::Object;
using caging::RobustOptions;
using V = Eigen::Vector2d;

Object polygon(std::vector<caging::Vec2> points) { return caging::test::polygon_object({std::move(points)}); }

struct Case {
  std::string name;
  Object object;
  RobustOptions options;
};

RobustOptions options_of(std::vector<V> formation, DeformationNorm norm, int m, int M) {
  RobustOptions o;
  o.formation.points = std::move(formation);
  o.norm = norm;
  o.m = m;
  o.M = M;
  return o;
}

std::vector<Case> cases() {
  const Object maze = caging::load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/maze.json");
  const std::vector<V> across{V(0.8, 1.8), V(4.2, 1.8)};
  std::vector<Case> out{{"Fig8_5c", maze, options_of(across, DeformationNorm::kTwo, 32, 64)},
                        {"Fig8_7", maze, options_of(across, DeformationNorm::kInf, 16, 64)}};
  struct Letter {
    const char* name;
    std::vector<caging::Vec2> outline;
    std::vector<V> grasp;
  };
  const std::vector<Letter> letters{
      {"I", {{0, 0}, {3, 0}, {3, 1}, {2, 1}, {2, 4}, {3, 4}, {3, 5}, {0, 5}, {0, 4}, {1, 4}, {1, 1}, {0, 1}},
       {V(1, 2.5), V(2, 2.5), V(1.5, 5)}},
      {"J", {{0, 0}, {3, 0}, {3, 5}, {2, 5}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, {V(2, 3), V(3, 3), V(1.5, -0.3)}},
      {"R", {{0, 0}, {1, 0}, {1, 2}, {2, 2}, {3, 0}, {4, 0}, {3, 2.3}, {4, 3}, {4, 5}, {0, 5}},
       {V(0, 1), V(1, 1), V(2, 5.3)}},
      {"O", {{0, 0}, {1.8, 0}, {1.8, 1}, {1, 1}, {1, 4}, {3, 4}, {3, 1}, {2.2, 1}, {2.2, 0}, {4, 0}, {4, 5}, {0, 5}},
       {V(1, 2.5), V(3, 2.5), V(2, 4)}},
      {"C", {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 4}, {4, 4}, {4, 5}, {0, 5}}, {V(2.5, 0), V(2.5, 1), V(-0.3, 2.5)}},
      {"A", {{0, 0}, {1, 0}, {1.4, 1.5}, {2.6, 1.5}, {3, 0}, {4, 0}, {2.5, 5}, {1.5, 5}},
       {V(1.14, 0.5), V(2.86, 0.5), V(2, 5.3)}},
      {"G", {{0, 0}, {4, 0}, {4, 2.5}, {2, 2.5}, {2, 1.5}, {3, 1.5}, {3, 1}, {1, 1}, {1, 4}, {4, 4}, {4, 5}, {0, 5}},
       {V(2.5, 4), V(2.5, 5), V(-0.3, 2.5)}},
      {"E", {{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 2}, {3, 2}, {3, 3}, {1, 3}, {1, 4}, {4, 4}, {4, 5}, {0, 5}},
       {V(2, 2), V(2, 3), V(0, 2.5)}},
  };
  for (const auto& l : letters)
    out.push_back({std::string("Letter_") + l.name, polygon(l.outline), options_of(l.grasp, DeformationNorm::kInf, 16, 64)});
  const std::vector<caging::Vec2> slot{{-2, -1},   {2, -1},     {2, 1},     {0.25, 1},  {0.25, 0.5}, {1.5, 0.5},
                                       {1.5, -0.5}, {-1.5, -0.5}, {-1.5, 0.5}, {-0.25, 0.5}, {-0.25, 1}, {-2, 1}};
  out.push_back({"Slot2d", polygon(slot), options_of({V(-1.4, 0.0), V(1.4, 0.0)}, DeformationNorm::kInf, 16, 64)});
  for (const bool closed : {true, false}) {
    RobustOptions o = caging::test::prism_options(DeformationNorm::kInf, 16);
    o.M = 64;
    out.push_back({closed ? "Slot3d_closed" : "Slot3d_open", caging::test::slot_prism(closed), o});
  }
  RobustOptions frame = caging::test::prism_options(DeformationNorm::kInf, 16);
  frame.formation_3d.points = {Eigen::Vector3d(2.0, 2.0, 0.5), Eigen::Vector3d(4.5, 2.0, 0.5)};
  frame.M = 64;
  out.push_back({"FrameBox3d", caging::load_object(std::string(CAGING_SOURCE_DIR) + "/tests/data/good/frame_box.off"), frame});
  RobustOptions bottle = caging::test::prism_options(DeformationNorm::kInf, 8);
  bottle.formation_3d.points = {Eigen::Vector3d(-0.06, -0.008, 0.0), Eigen::Vector3d(0.07, -0.008, 0.0)};
  out.push_back({"YcbMustard3d",
                 caging::load_object(std::string(CAGING_SOURCE_DIR) + "/tests/data/real/YcbMustardBottle_collision_vhacd.obj"),
                 bottle});
  return out;
}

void run_case(benchmark::State& state, const Case& c) {
  caging::RobustStats stats;
  std::size_t sets = 0;
  double tolerance = 0.0;
  for (auto _ : state) {
    const caging::RobustCaging robust(c.object, c.options);
    caging::Placement grasp;
    for (const auto& p : c.options.formation.points) grasp.push_back(Eigen::VectorXd(p));
    for (const auto& p : c.options.formation_3d.points) grasp.push_back(Eigen::VectorXd(p));
    tolerance = robust.query(grasp).tolerance;
    stats = robust.result().stats;
    sets = robust.result().solution_sets.size();
    benchmark::DoNotOptimize(tolerance);
  }
  const double subproblems = static_cast<double>(stats.lower_subproblems + stats.upper_subproblems);
  state.counters["workspace_cells"] = stats.workspace_cells;
  state.counters["config_cells"] = static_cast<double>(stats.configuration_cells);
  state.counters["lower_subproblems"] = static_cast<double>(stats.lower_subproblems);
  state.counters["lower_nodes"] = static_cast<double>(stats.lower_nodes_evaluated);
  state.counters["upper_subproblems"] = static_cast<double>(stats.upper_subproblems);
  state.counters["upper_cells"] = stats.upper_cells;
  state.counters["lower_s"] = stats.lower_seconds;
  state.counters["upper_s"] = stats.upper_seconds;
  state.counters["us_per_subproblem"] = 1e6 * stats.seconds / subproblems;
  state.counters["newton_per_subproblem"] = static_cast<double>(stats.newton_steps) / subproblems;
  state.counters["sets"] = static_cast<double>(sets);
  state.counters["grasp_tolerance"] = tolerance;
  state.counters["failures"] = static_cast<double>(stats.numerical_failures);
}

const bool registered = [] {
  for (const Case& c : cases()) {
    benchmark::RegisterBenchmark(c.name.c_str(), [c](benchmark::State& s) { run_case(s, c); })
        ->Unit(benchmark::kSecond)
        ->MeasureProcessCPUTime()
        ->UseRealTime()
        ->Iterations(1);
    if (c.name == "Fig8_5c" || c.name == "Letter_G") {  // what two threads gain (the node subproblems)
      Case two = c;
      two.name += "_threads2";
      two.options.threads = 2;
      benchmark::RegisterBenchmark(two.name.c_str(), [two](benchmark::State& s) { run_case(s, two); })
          ->Unit(benchmark::kSecond)
          ->MeasureProcessCPUTime()
          ->UseRealTime()
          ->Iterations(1);
    }
  }
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
