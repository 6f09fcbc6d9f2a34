// `caging check`: the independent OMPL escape search from one placement below
// (squeeze) or above (stretch) a level.
#include <cstdio>
#include <iostream>
#include <memory>

#include "caging/error.h"
#include "caging/planners/escape.h"
#include "caging/result_json.h"
#include "caging/scene.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_check_command(CLI::App& root) {
  auto* app = root.add_subcommand("check", "independent OMPL escape-path search from one placement at a level");
  struct State {
    std::string object;
    std::string placement;
    double level = 0.0;
    std::string mode = "squeeze";
    std::string planner = "RRTConnect";
    double time = 5.0;
    std::uint32_t seed = 1;
    std::uint64_t iterations = 0;
    double box = 4.0;
    std::string json;
  };
  auto s = std::make_shared<State>();
  app->add_option("OBJECT", s->object, "polygon JSON, OFF/OBJ/STL mesh or scene JSON")->required();
  app->add_option("--placement", s->placement, "x1,y1[,z1],x2,y2[,z2]")->required();
  app->add_option("--level", s->level, "squeeze: dispersion stays below D; stretch: above D")->required();
  app->add_option("--mode", s->mode, "squeeze or stretch")->check(CLI::IsMember({"squeeze", "stretch"}))->capture_default_str();
  app->add_option("--planner", s->planner, "RRTConnect, RRT, RRTstar, BITstar or PRM")->capture_default_str();
  app->add_option("--time", s->time, "planning budget in seconds")->capture_default_str();
  app->add_option("--seed", s->seed, "random seed (same seed, same path)")->capture_default_str();
  app->add_option("--iterations", s->iterations, "also stop after this many iterations (0: time only); reproducible budgets")
      ->capture_default_str();
  app->add_option("--box", s->box, "half-width of the workspace box in object radii (>= 3)")->capture_default_str();
  app->add_option("--json", s->json, "write the verdict and the escape path JSON here");
  return {app, [s]() {
            const Scene scene = load_scene(s->object);
            if (scene.dispersion != "distance")
              throw InputError(s->object + ": check supports the distance dispersion only, not '" + scene.dispersion + "'");
            const Placement placement = parse_placement(s->placement, scene.object.dimension, scene.fingers);
            planners::WorkspaceOptions ws;
            if (!(s->box >= 3.0) || s->box > 1e6) throw InputError("--box: must be a number >= 3");
            ws.box_half_width = s->box;
            const planners::EscapeProblem problem(scene.object, scene.fingers, planners::distance_dispersion(),
                                                  planners::level_mode_from_string(s->mode), ws);
            planners::EscapeOptions options;
            options.planner = s->planner;
            options.time_limit = s->time;
            options.seed = s->seed;
            options.max_iterations = s->iterations;
            if (!(s->time > 0.0) || s->time > 1e6) throw InputError("--time: must be a positive number of seconds");
            const planners::EscapeResult r = planners::find_escape(problem, placement, s->level, options);
            const char* verdict = r.status == planners::EscapeStatus::kEscaped    ? "escaped"
                                  : r.status == planners::EscapeStatus::kNotFound ? "not found"
                                                                                  : "inconclusive";
            std::printf("%s (%s, level %.6g): %s\nplanner %s, seed %u, %.3f s", s->mode.c_str(),
                        s->object.c_str(), s->level, verdict, r.planner.c_str(), r.seed, r.seconds);
            if (r.status == planners::EscapeStatus::kEscaped) std::printf(", path of %zu placements", r.path.size());
            std::printf("\n");
            if (!r.detail.empty()) std::printf("%s\n", r.detail.c_str());
            if (!s->json.empty()) {
              Json j;
              j["result"] = planners::to_string(r.status);
              j["level"] = s->level;
              j["mode"] = s->mode;
              j["planner"] = r.planner;
              j["seed"] = r.seed;
              j["seconds"] = r.seconds;
              Json path = Json::array();
              for (const auto& x : r.path) path.push_back(placement_to_json(x));
              j["path"] = path;
              j["detail"] = r.detail;
              write_file_atomically(s->json, dump_json(j));
            }
            return 0;
          }};
}

}  // namespace caging::cli
