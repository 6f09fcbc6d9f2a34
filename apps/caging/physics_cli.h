#pragma once
// What `caging simulate` and `caging validate` share: the physics flags,
// filling the validation library's PhysicsRequest, and printing its lines.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "caging/validation/campaign.h"

namespace caging::cli {

/// The physics flags both commands take with the same meaning (--engine,
/// --seconds, --seed, --exceed-factor, --finger-radius, --timestep, --trials,
/// --margin); trials_help and margin_help word the last two per command.
inline void add_physics_options(CLI::App& app, validation::PhysicsRequest& r, const std::string& trials_help,
                                const std::string& margin_help) {
  app.add_option("--engine", r.engine, "mujoco, bullet or both")
      ->check(CLI::IsMember({"mujoco", "bullet", "both"}))
      ->capture_default_str();
  app.add_option("--seconds", r.seconds, "simulated seconds per trial")->check(CLI::Range(0.01, 600.0))->capture_default_str();
  app.add_option("--seed", r.seed, "base seed; trial i uses a seed derived from it and i")->capture_default_str();
  app.add_option("--exceed-factor", r.exceed_factor, "control: squeeze opens to critical x F, stretch closes to critical / F")
      ->check(CLI::Range(1.01, 100.0))
      ->capture_default_str();
  app.add_option("--finger-radius", r.finger_radius, "sphere finger radius (default: automatic, reported)")
      ->check(CLI::Range(0.0, 1e12));
  app.add_option("--timestep", r.timestep, "physics timestep in seconds")->check(CLI::Range(1e-5, 0.01))->capture_default_str();
  app.add_option("--trials", r.trials, trials_help)->check(CLI::Range(1, 1000000))->capture_default_str();
  app.add_option("--margin", r.margin, margin_help)->check(CLI::Range(0.0, 0.9))->capture_default_str();
}

/// Each line on stdout as it comes (a campaign runs for minutes).
inline void print_line(const std::string& line) {
  std::printf("%s\n", line.c_str());
  std::fflush(stdout);
}

}  // namespace caging::cli
