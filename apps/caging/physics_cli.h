#pragma once
// What `caging simulate` and `caging validate` share: the engines a name
// selects and the protocol options their flags set.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caging/validation/validation.h"
#ifdef CAGING_HAVE_PLANNERS
#include "caging/planners/escape.h"
#endif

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

/// Exceeded control: when the validation's own path search finds no escape
/// (a pinch that must slide along a long band, round several edges, out of a
/// corridor maze), the OMPL checker's escape paths for point fingers
/// (RRTConnect, seeds 1-3, a 200000-iteration budget so the result does not
/// depend on the machine's load) at a level 2.4 r inside the exceeded
/// distance, so that pushing each waypoint out by 1.1 r keeps the distance
/// within it. Returns how many paths the validation accepted (0 without planners).
inline int add_ompl_control_paths(validation::Validation& v, const Object& object, const validation::CageSpec& spec) {
#ifdef CAGING_HAVE_PLANNERS
  if (!v.options().exceed || !v.options().control_search || v.control_path_found()) return 0;
  const auto& s = v.setup();
  const bool squeeze = s.far_distance > s.start_distance;
  const double level = squeeze ? s.far_distance - 2.4 * s.finger_radius : s.far_distance + 2.4 * s.finger_radius;
  const planners::EscapeProblem problem(object, 2, planners::distance_dispersion(),
                                        squeeze ? planners::LevelMode::kSqueeze : planners::LevelMode::kStretch);
  std::vector<std::vector<std::vector<Eigen::VectorXd>>> paths;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    planners::EscapeOptions o;
    o.time_limit = 600.0;
    o.max_iterations = 200000;
    o.seed = seed;
    try {
      const planners::EscapeResult r = planners::find_escape(problem, spec.placement, level, o);
      if (r.status == planners::EscapeStatus::kEscaped) paths.push_back(r.path);
    } catch (const std::exception&) {
      return 0;  // the placement does not start inside the level (the control then shakes at random)
    }
  }
  return v.add_control_paths(paths);
#else
  (void)v, (void)object, (void)spec;
  return 0;
#endif
}

}  // namespace caging::cli
