// `caging simulate`: physics perturbation trials (MuJoCo and/or Bullet) of a
// placement, or of the cages `caging cages` reports. The cages come from the
// roadmap here in the CLI; the validation library sees only the object, the
// placement, the mode and the critical value.
#include <memory>
#include <optional>

#include "cli_common.h"
#include "commands.h"
#include "physics_cli.h"

namespace caging::cli {

Command add_simulate_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "simulate",
      "physics perturbation trials (MuJoCo, Bullet) of a placement (--placement) or of one cage (--cage); "
      "`caging validate` runs every cage");
  struct State {
    CageRequest options;
    std::string placement;
    int cage = -1;
    validation::SimulateRequest request;
    bool exceed = false;
    bool control = false;
    std::string json;
  };
  auto st = std::make_shared<State>();
  add_cage_options(*app, st->options, /*object_required=*/true, /*disc_fingers=*/false);
  auto* placement =
      app->add_option("--placement", st->placement, "x1,y1[,z1],x2,y2[,z2]; without it, the cages of `caging cages`");
  auto* cage = app->add_option("--cage", st->cage, "validate only this solution set id of `caging cages`");
  placement->excludes(cage);
  add_physics_options(*app, st->request.physics, "trials per engine (and per cage)",
                      "tolerance margin m: squeeze below c(1-m), stretch above c(1+m)");
  app->add_flag("--exceed", st->exceed, "run only the control: the tolerance exceeded (must show escapes)");
  app->add_flag("--control", st->control, "run both: within tolerance and the exceeded control");
  app->add_option("--json", st->json, "write the result JSON here");
  app->add_option("--save-mjcf", st->request.save_mjcf,
                  "write the MuJoCo scene (MJCF) here (per cage: FILE_cageID.xml)");
  return {app, [st]() {
            const auto [scene, setting] = load_physics_scene(st->options, "simulate");
            // The placement is read before the roadmap is built, so its mistakes are said at once.
            const std::optional<Placement> p =
                st->placement.empty()
                    ? std::nullopt
                    : std::optional(parse_placement(st->placement, scene.object.dimension, scene.fingers));
            const CagingRun run = run_announced(scene, st->options, /*with_notes=*/false);
            std::vector<Claim> claims;
            if (p) {
              const CageOptions modes = cage_options_for(st->options, scene);
              // query throws InputError for a finger inside the object.
              claims = claims_of(*p, run.query(*p), modes.squeeze, modes.stretch);
            } else {
              claims = claims_of(run.result(), st->cage);
            }
            auto& r = st->request;
            r.within = !st->exceed;
            r.exceeded = st->exceed || st->control;
            r.single = st->cage >= 0 || !st->placement.empty();
            r.one_run_json = r.single && !st->control;
            const auto report = validation::simulate_claims(setting, claims, r, print_line);
            write_json_if_asked(st->json, report.json);
            return 0;
          }};
}

}  // namespace caging::cli
