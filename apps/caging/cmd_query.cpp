#include <cstdio>
#include <iostream>
#include <memory>

#include "caging/error.h"
#include "caging/cancellation.h"
#include "caging/result_json.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {
namespace {

std::string describe(const char* mode, const TwoFingerCaging::ModeAnswer& a) {
  char buf[256];
  if (a.caged && a.solution_set)
    std::snprintf(buf, sizeof buf, "%s: caged, critical value %.6g (solution set %d), dispersion %.6g", mode,
                  *a.critical_value, *a.solution_set, a.dispersion);
  else if (a.caged)
    std::snprintf(buf, sizeof buf, "%s: caged, critical value %.6g (in no reported solution set), dispersion %.6g",
                  mode, *a.critical_value, a.dispersion);
  else
    std::snprintf(buf, sizeof buf, "%s: not caged, dispersion %.6g", mode, a.dispersion);
  return buf;
}

}  // namespace

Command add_query_command(CLI::App& root) {
  auto* app = root.add_subcommand("query", "does a placement cage the object, and with what tolerance");
  struct State {
    CageCommandOptions options;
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
            const Scene scene = load_scene_for(state->options);
            const int dim = scene.object.dimension;
            std::vector<Placement> placements =
                state->placement.empty()
                    ? read_placements(state->placements, dim, scene.fingers + scene.ghost_fingers)
                    : std::vector<Placement>{parse_placement(state->placement, dim, scene.fingers + scene.ghost_fingers)};
            const CagingRun caging(scene, state->options);
            for (const auto& note : caging.notes()) std::cerr << note << "\n";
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
              if (placements.size() == 1) {
                const char* sq = a.inner ? "squeeze (every shape between the bounds)" : "squeeze";
                const char* st = a.inner ? "stretch (every shape between the bounds)" : "stretch";
                std::cout << describe(sq, a.squeeze) << "\n" << describe(st, a.stretch) << "\n";
                if (a.inner) {
                  std::cout << describe("squeeze (inner bound only)", a.inner->squeeze) << "\n"
                            << describe("stretch (inner bound only)", a.inner->stretch) << "\n";
                  for (int f : a.inner->fingers_in_outer)
                    std::cout << "finger " << f << " is inside the outer bound\n";
                }
              }
              answers.push_back(query_to_json(placements[k], a));
            }
            if (placements.size() > 1) {
              int sq = 0, st = 0;
              for (const auto& a : answers) sq += a["squeeze"]["caged"].get<bool>(), st += a["stretch"]["caged"].get<bool>();
              std::cout << placements.size() << " placements: " << sq << " squeeze-caged, " << st
                        << " stretch-caged\n";
            }
            if (!state->json.empty())
              write_file_atomically(state->json, dump_json(state->placement.empty() ? answers : answers[0]));
            return 0;
          }};
}

}  // namespace caging::cli
