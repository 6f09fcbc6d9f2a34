#pragma once
// What `caging simulate` and `caging validate` share: the engines a name
// selects and the protocol options their flags set.
#include <string>
#include <vector>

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

}  // namespace caging::cli
