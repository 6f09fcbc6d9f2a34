#pragma once
// What `caging simulate` and `caging validate` share: the engines a name
// selects and the protocol options their flags set.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "caging/cancellation.h"
#include "caging/dispersion.h"
#include "caging/finger_constraints.h"
#include "caging/result_json.h"
#include "caging/scene.h"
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

/// True when the scene is validated by the two-finger protocol (two fingers,
/// the distance, no constraints: the two-finger roadmaps of TwoFingerCaging).
inline bool two_finger_scene(const Scene& scene) {
  return scene.fingers == 2 && scene.dispersion == "distance" && scene.max_distances.empty() &&
         scene.constraints.empty();
}

/// A CageSpec with the scene's dispersion and constraints (every maxdist,
/// always-active or toggleable, is kept during the trial); empty (the
/// two-finger protocol) for a two-finger scene.
inline validation::CageSpec formation_spec(const Scene& scene) {
  validation::CageSpec spec;
  if (two_finger_scene(scene)) return spec;
  spec.dispersion = make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params);
  for (const auto& m : scene.max_distances) {
    FingerConstraint c;
    c.kind = FingerConstraint::Kind::kMaxDist;
    c.i = m.i;
    c.j = m.j;
    c.distance = m.distance;
    spec.constraints.push_back(c);
  }
  for (const auto& c : scene.constraints) spec.constraints.push_back(c);
  return spec;
}

/// "3 fingers, adj2 dispersion, constraints: maxdist 1 2 3" for the run's header.
inline std::string formation_label(const Scene& scene) {
  std::string s = std::to_string(scene.fingers) + " fingers, " + scene.dispersion + " dispersion";
  const validation::CageSpec spec = formation_spec(scene);
  if (!spec.constraints.empty()) {
    s += ", constraints:";
    for (std::size_t i = 0; i < spec.constraints.size(); ++i) s += (i ? "; " : " ") + to_string(spec.constraints[i]);
  }
  return s;
}

/// n fingers: what the commanded formations reached over the trials, the
/// largest dispersion and per constraint the worst violation (<= 0 within
/// tolerance: kept at every step). Nothing for two fingers.
inline void add_formation_trials_json(Json& j, const validation::EngineResult& r) {
  if (r.per_trial.empty() ||
      (r.per_trial.front().max_dispersion <= 0 && r.per_trial.front().max_constraint_violation.empty()))
    return;
  double dmax = 0.0;
  std::vector<double> worst;
  for (const auto& t : r.per_trial) {
    dmax = std::max(dmax, t.max_dispersion);
    if (worst.empty()) worst = t.max_constraint_violation;
    for (std::size_t i = 0; i < worst.size() && i < t.max_constraint_violation.size(); ++i)
      worst[i] = std::max(worst[i], t.max_constraint_violation[i]);
  }
  j["max_dispersion"] = dmax;
  if (!worst.empty()) j["max_constraint_violation"] = worst;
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
  // The fallback is the two-finger distance protocol's; n-finger validations
  // search their own OMPL paths with their dispersion and constraints.
  if (s.fingers != 2 || s.dispersion != "distance" || !spec.constraints.empty()) return 0;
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
    } catch (const Cancelled&) {
      throw;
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
