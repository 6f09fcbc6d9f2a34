#pragma once
// What `caging simulate` and `caging validate` share: the physics flags,
// filling the validation library's PhysicsRequest, the scene checked for
// physics, and printing its lines.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caging/validation/campaign.h"
#include "cli_common.h"

namespace caging::cli {

/// The physics flags both commands take with the same meaning (--engine,
/// --seconds, --seed, --exceed-factor, --finger-radius, --timestep, --trials,
/// --margin); trials_help and margin_help word the last two per command.
/// Without `with_seed` the command's own --seed is the base seed (robust and
/// combined: the crosscheck's).
inline void add_physics_options(CLI::App& app, validation::PhysicsRequest& r, const std::string& trials_help,
                                const std::string& margin_help, bool with_seed = true) {
  app.add_option("--engine", r.engine, "mujoco, bullet or both")
      ->check(CLI::IsMember({"mujoco", "bullet", "both"}))
      ->capture_default_str();
  add_ranged_option(app, "--seconds", r.seconds, "simulated seconds per trial", 0.01, 600.0);
  if (with_seed)
    app.add_option("--seed", r.seed, "base seed; trial i uses a seed derived from it and i")->capture_default_str();
  add_ranged_option(app, "--exceed-factor", r.exceed_factor,
                    "control: squeeze opens to critical x F, stretch closes to critical / F", 1.01, 100.0);
  app.add_option("--finger-radius", r.finger_radius, "sphere finger radius (default: automatic, reported)")
      ->check(CLI::Range(0.0, 1e12));
  add_ranged_option(app, "--timestep", r.timestep, "physics timestep in seconds", 1e-5, 0.01);
  add_ranged_option(app, "--trials", r.trials, trials_help, 1, 1000000);
  add_ranged_option(app, "--margin", r.margin, margin_help, 0.0, 0.9);
}

/// The scene of a physics command and what the validation library is given of it.
struct PhysicsScene {
  Scene scene;
  CheckedSetting setting;
};

/// The scene loaded (repairs noted) and checked for the physics (no ghost fingers).
inline PhysicsScene load_physics_scene(const CageRequest& options, const char* command) {
  PhysicsScene s{load_scene_noting_repairs(options), {}};
  s.setting = checked_setting(s.scene);
  validation::check_physics_scene(s.setting, command);
  return s;
}

/// Each line on stdout as it comes (a campaign runs for minutes).
inline void print_line(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

/// `caging robust --validate` and `caging combined --validate`: the physics
/// protocol on every solution set of the kept formation, within tolerance and
/// exceeded (validation/README.md, "Kept formations").
struct KeptFormationValidation {
  bool validate = false;
  validation::ValidateRequest request;
};

/// --validate and the physics flags (few trials by default: the roadmap ran first).
inline void add_kept_formation_validation(CLI::App& app, KeptFormationValidation& v, const std::string& what) {
  v.request.physics.trials = 5;
  app.add_flag("--validate", v.validate,
               "physics (MuJoCo and Bullet) on every set: shaking with the fingers keeping " + what +
                   " must never free the object, the exceeded control should");
  add_physics_options(app, v.request.physics, "--validate: trials per set, per engine and per experiment",
                      "--validate: tolerance margin m (a share of the claim's interval)", /*with_seed=*/false);
}

/// Runs the protocol on the sets' claims with base seed `seed`; the table
/// goes to stdout, the report is returned (JSON `validation`).
inline validation::ValidateReport validate_kept_formation(const CheckedSetting& setting, const std::vector<Claim>& claims,
                                                          KeptFormationValidation& v, std::uint64_t seed,
                                                          const char* command) {
  validation::check_physics_scene(setting, command);
  v.request.physics.seed = seed;
  std::printf("physics validation:\n");
  return validation::validate_solution_sets(setting, claims, v.request, print_line);
}

}  // namespace caging::cli
