#include <cstdio>
#include <iostream>
#include <memory>

#include "caging/support/error.h"
#include "caging/support/cancellation.h"
#include "caging/io/result_json.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_query_command(CLI::App& root) {
  auto* app = root.add_subcommand("query", "does a placement cage the object, and with what tolerance");
  struct State {
    CageRequest options;
    std::string placement;
    std::string placements;
    std::string json;
  };
  auto state = std::make_shared<State>();
  add_cage_options(*app, state->options, /*object_required=*/true);
  auto* one = app->add_option("--placement", state->placement, "x1,y1[,z1],x2,y2[,z2]");
  auto* many = app->add_option("--placements", state->placements, "JSON array of placements");
  one->excludes(many);
  app->add_option("--json", state->json, "write the answer(s) JSON here");
  return {app, [state]() {
            if (state->placement.empty() && state->placements.empty())
              throw InputError("query: give --placement or --placements");
            const Scene scene = load_scene_noting_repairs(state->options);
            const int dim = scene.object.dimension;
            std::vector<Placement> placements =
                state->placement.empty()
                    ? read_placements(state->placements, dim, scene.fingers + scene.ghost_fingers)
                    : std::vector<Placement>{parse_placement(state->placement, dim, scene.fingers + scene.ghost_fingers)};
            const CagingRun caging = run_announced(scene, state->options);
            Json answers = Json::array();
            for (std::size_t k = 0; k < placements.size(); ++k) {
              throw_if_cancelled();
              TwoFingerCaging::QueryAnswer a;
              try {
                a = caging.query(placements[k]);
              } catch (const InputError& e) {
                const std::string where = state->placement.empty() ? state->placements + ": placement " +
                                                                         std::to_string(k) + ": "
                                                                   : std::string();
                throw InputError(where + e.what());
              }
              if (placements.size() == 1) std::cout << format_query_answer(a);
              answers.push_back(query_to_json(placements[k], a));
            }
            if (placements.size() > 1) {
              int sq = 0, st = 0;
              for (const auto& a : answers) sq += a["squeeze"]["caged"].get<bool>(), st += a["stretch"]["caged"].get<bool>();
              std::cout << placements.size() << " placements: " << sq << " squeeze-caged, " << st
                        << " stretch-caged\n";
            }
            write_json_if_asked(state->json, state->placement.empty() ? answers : answers[0]);
            return 0;
          }};
}

}  // namespace caging::cli
