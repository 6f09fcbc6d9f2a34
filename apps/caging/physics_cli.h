#pragma once
// What `caging simulate` and `caging validate` share: the engines a name
// selects and the protocol options their flags set.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caging/validation/validation.h"

namespace caging::cli {

inline std::vector<validation::Engine> engines_for(const std::string& name) {
  if (name == "mujoco") return {validation::Engine::kMuJoCo};
  if (name == "bullet") return {validation::Engine::kBullet};
  return {validation::Engine::kMuJoCo, validation::Engine::kBullet};
}

/// The protocol options of a command's state (any struct with the physics
/// flags' fields: trials, seconds, margin, seed, exceed_factor, finger_radius, timestep).
template <class State>
validation::ProtocolOptions protocol_options(const State& st, bool exceed) {
  validation::ProtocolOptions o;
  o.trials = st.trials;
  o.seconds = st.seconds;
  o.margin = st.margin;
  o.seed = st.seed;
  o.exceed = exceed;
  o.exceed_factor = st.exceed_factor;
  o.finger_radius = st.finger_radius;
  o.timestep = st.timestep;
  return o;
}

/// The physics flags both commands take with the same meaning (--engine,
/// --seconds, --seed, --exceed-factor, --finger-radius, --timestep); --trials
/// and --margin are worded per command.
template <class State>
void add_shared_physics_options(CLI::App& app, State& st) {
  app.add_option("--engine", st.engine, "mujoco, bullet or both")
      ->check(CLI::IsMember({"mujoco", "bullet", "both"}))
      ->capture_default_str();
  app.add_option("--seconds", st.seconds, "simulated seconds per trial")->check(CLI::Range(0.01, 600.0))->capture_default_str();
  app.add_option("--seed", st.seed, "base seed; trial i uses a seed derived from it and i")->capture_default_str();
  app.add_option("--exceed-factor", st.exceed_factor, "control: squeeze opens to critical x F, stretch closes to critical / F")
      ->check(CLI::Range(1.01, 100.0))
      ->capture_default_str();
  app.add_option("--finger-radius", st.finger_radius, "sphere finger radius (default: automatic, reported)")
      ->check(CLI::Range(0.0, 1e12));
  app.add_option("--timestep", st.timestep, "physics timestep in seconds")->check(CLI::Range(1e-5, 0.01))->capture_default_str();
}

}  // namespace caging::cli
