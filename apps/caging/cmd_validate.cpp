// `caging validate`: the physics protocol (MuJoCo and Bullet) on every cage
// `caging cages` reports: per cage and engine, the trials within tolerance,
// the exceeded control, invalid trials and the deepest penetration. The cages
// come from the roadmap here in the CLI; the validation library sees only the
// object, the placement, the mode and the critical value.
#include <memory>

#include "cli_common.h"
#include "commands.h"
#include "physics_cli.h"

namespace caging::cli {

Command add_validate_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "validate",
      "physics validation (MuJoCo and Bullet) of every cage `caging cages` reports: shaking within the tolerance "
      "must never free the object, the exceeded control should");
  struct State {
    CageRequest options;
    int cage = -1;
    validation::ValidateRequest request;
    bool no_control = false;
    std::string json;
  };
  auto st = std::make_shared<State>();
  add_cage_options(*app, st->options, /*object_required=*/true, /*disc_fingers=*/false);
  app->add_option("--cage", st->cage, "validate only this solution set id");
  add_physics_options(*app, st->request.physics, "trials per cage, per engine and per experiment",
                      "tolerance margin m: squeeze below c(1-m), stretch above c(1+m) (thin cages: quality / 2c)");
  app->add_flag("--no-control", st->no_control, "skip the exceeded control");
  app->add_option("--json", st->json, "write the result JSON here");
  return {app, [st]() {
            const auto [scene, setting] = load_physics_scene(st->options, "validate");
            // The run's notes are printed with the table, after the formation.
            const CagingRun run = run_announced(scene, st->options, /*with_notes=*/false);
            auto& r = st->request;
            r.control = !st->no_control;
            r.sets = run.result().solution_sets.size();
            r.notes = run.notes();
            if (st->cage < 0) r.hole_cages = run.result().hole_cages;  // --cage ID: that solution set only
            const auto report = validation::validate_claims(setting, claims_of(run.result(), st->cage), r, print_line);
            write_json_if_asked(st->json, report.json);
            return 0;
          }};
}

}  // namespace caging::cli
