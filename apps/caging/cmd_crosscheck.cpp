// `caging crosscheck`: every cage the roadmap reports, tested by the
// independent OMPL checker (consistency below / tightness beyond the critical value).
#include <cstdio>
#include <memory>

#include "caging/planners/check_runs.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_crosscheck_command(CLI::App& root) {
  auto* app = root.add_subcommand("crosscheck", "OMPL consistency / tightness check of every reported cage");
  struct State {
    CageRequest cage;
    planners::CrossCheckRequest request;
    std::string json;
  };
  auto s = std::make_shared<State>();
  auto* r = &s->request;
  add_cage_options(*app, s->cage, /*object_required=*/true);
  app->add_option("--eps", r->eps, "relative margin: consistency at c(1-eps), tightness at c(1+eps) (squeeze)")
      ->capture_default_str();
  app->add_option("--time", r->time, "budget per planner run in seconds")->capture_default_str();
  app->add_option("--iterations", r->iterations,
                  "also stop each planner run after this many iterations (0: time only); with a generous --time, "
                  "verdicts that do not depend on the machine's load")
      ->capture_default_str();
  app->add_option("--seed", r->seed, "random seed")->capture_default_str();
  app->add_option("--perturbed", r->perturbed, "perturbed placements of each set tried besides the representative")
      ->capture_default_str();
  app->add_option("--tightness-runs", r->tightness_runs,
                  "tightness attempts (fresh seeds) before a cage counts as not tight")
      ->capture_default_str();
  app->add_option("--planner", r->planner, "RRTConnect, RRT, RRTstar, BITstar or PRM")->capture_default_str();
  app->add_option("--json", s->json, "write the verdicts JSON here");
  return {app, [s]() {
            planners::validate_request(s->request);
            const Scene scene = load_scene_noting_repairs(s->cage);
            const CagingRun run = run_announced(scene, s->cage);
            s->request.box = s->cage.box;  // the roadmap's box, validated by it
            // The checker gets the scene and the claims, nothing of the roadmap.
            const planners::CrossCheckReport report =
                planners::crosscheck_cages(checked_setting(scene), claims_of(run.result()), s->request,
                                           [](const std::string& line) { std::printf("%s\n", line.c_str()); });
            write_json_if_asked(s->json, report.json);
            // A consistency failure is a bug in the library (an unsafe cage).
            return report.consistency_failures > 0 ? 1 : 0;
          }};
}

}  // namespace caging::cli
