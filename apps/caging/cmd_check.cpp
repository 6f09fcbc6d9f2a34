// `caging check`: the independent OMPL escape search from one placement below
// (squeeze) or above (stretch) a level.
#include <cstdio>
#include <memory>

#include "caging/geometry/holes.h"
#include "caging/planners/check_runs.h"
#include "caging/support/error.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_check_command(CLI::App& root) {
  auto* app = root.add_subcommand("check", "independent OMPL escape-path search from one placement at a level");
  struct State {
    std::string object;
    std::string placement;
    double level = 0.0;
    planners::CheckRequest request;
    std::string json;
  };
  auto s = std::make_shared<State>();
  auto& r = s->request;
  app->add_option("OBJECT", s->object, "polygon JSON, OFF/OBJ/STL mesh or scene JSON")->required();
  app->add_option("--placement", s->placement, "x1,y1[,z1],x2,y2[,z2]")->required();
  app->add_option("--level", s->level, "squeeze: dispersion stays below D; stretch: above D")->required();
  app->add_option("--mode", r.mode, "squeeze or stretch")
      ->check(CLI::IsMember({"squeeze", "stretch"}))
      ->capture_default_str();
  app->add_option("--planner", r.planner, "RRTConnect, RRT, RRTstar, BITstar or PRM")->capture_default_str();
  app->add_option("--time", r.time, "planning budget in seconds")->capture_default_str();
  app->add_option("--seed", r.seed, "random seed (same seed, same path)")->capture_default_str();
  app->add_option("--iterations", r.iterations,
                  "also stop after this many iterations (0: time only); reproducible budgets")
      ->capture_default_str();
  app->add_option("--box", r.box, "half-width of the workspace box in object radii (>= 3)")->capture_default_str();
  app->add_option("--json", s->json, "write the verdict and the escape path JSON here");
  return {app, [s]() {
            const Scene scene = load_scene(s->object, scene_model_reader());
            const Placement placement = parse_placement(s->placement, scene.object.dimension, scene.fingers);
            // A finger in a hole has no escape to search for (it cannot leave the hole); the checker's
            // object has its holes filled (the free space outside), so it would call the finger inside.
            if (scene.object.dimension == 2)
              for (int f = 0; f < scene.fingers; ++f)
                if (const int h = hole_containing(scene.object.nested, placement[static_cast<std::size_t>(f)]); h >= 0)
                  throw InputError("check: finger " + std::to_string(f + 1) + " is in hole " + std::to_string(h) +
                                   " of the object: caged at every dispersion (a finger cannot leave a hole), so "
                                   "there is no escape to search for");
            s->request.label = s->object;
            const planners::CheckReport report =
                planners::run_check(checked_setting(scene), placement, s->level, s->request,
                                    [](const std::string& line) { std::printf("%s\n", line.c_str()); });
            write_json_if_asked(s->json, report.json);
            return 0;
          }};
}

}  // namespace caging::cli
