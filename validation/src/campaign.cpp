#include "caging/validation/campaign.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

#include "caging/support/cancellation.h"
#include "caging/solvers/dispersion.h"
#include "caging/support/error.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/io/json.h"
#include "caging/planners/escape.h"
#include "caging/validation/hole_cage.h"

namespace caging::validation {
namespace {

std::vector<Engine> engines_for(const std::string& name) {
  if (name == "mujoco") return {Engine::kMuJoCo};
  if (name == "bullet") return {Engine::kBullet};
  if (name == "both") return {Engine::kMuJoCo, Engine::kBullet};
  throw InputError("--engine: expected mujoco, bullet or both, got '" + name + "'");
}

// A robust cage's formation (chapter VIII; 2D, or 3D about an axis): the
// deformation from it is what the fingers keep.
bool keeps_deformation(const CheckedSetting& scene) {
  return scene.formation.size() > 0 || scene.formation_3d.size() > 0;
}

// A robust cage's formation or a combined cage's interval (chapter VII):
// the fingers keep a formation rather than a dispersion.
bool keeps_formation(const CheckedSetting& scene) {
  return keeps_deformation(scene) || !scene.fixed_formation.empty() || std::isfinite(scene.lower_bound);
}

// The two-finger protocol's setting: two fingers, the distance, nothing kept.
bool plain_two_fingers(const CheckedSetting& scene) { return two_finger_distance(scene) && !keeps_formation(scene); }

// The kept formation of a robust or combined setting as the validation's spec.
CageSpec kept_formation_spec(const CheckedSetting& scene) {
  CageSpec spec;
  if (keeps_deformation(scene)) {
    spec.deformation = DeformationTolerance{scene.formation, scene.deformation_norm, scene.formation_3d};
    return spec;
  }
  DispersionInterval interval;
  interval.dispersion = std::make_shared<const QuadraticDispersion>(
      !scene.fixed_formation.empty()
          ? QuadraticDispersion::formation(scene.fixed_formation, scene.lambda)
          : QuadraticDispersion::pair(*make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params)));
  interval.lower = scene.lower_bound;
  interval.formation = scene.fixed_formation;
  spec.interval = std::move(interval);
  return spec;
}

// The setting's dispersion and constraints (every maxdist, always-active or
// toggleable, is kept during the trial), or its kept formation; empty (the
// two-finger protocol) for two fingers with the distance.
CageSpec formation_spec(const CheckedSetting& scene) {
  if (keeps_formation(scene)) return kept_formation_spec(scene);
  CageSpec spec;
  if (two_finger_distance(scene)) return spec;
  spec.dispersion = make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params);
  spec.constraints = scene.constraints;
  return spec;
}

Mode mode_of(const Claim& claim) { return claim.squeeze ? Mode::kSqueeze : Mode::kStretch; }

CageSpec spec_of(const CheckedSetting& scene, const Claim& claim) {
  CageSpec spec = formation_spec(scene);
  spec.mode = mode_of(claim);
  spec.critical_value = claim.critical_value;
  spec.placement = claim.placement;
  return spec;
}

std::string number_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// "2 fingers keep the formation (-1.4, 0) (1.4, 0) within the p = 2
// deformation tolerance" / "... keep the formation dispersion (lambda 0.5)
// in [0, critical)".
std::string kept_formation_label(const CheckedSetting& scene) {
  std::string s = std::to_string(scene.fingers) + " fingers keep ";
  if (scene.formation.size() > 0) {
    s += "the formation";
    for (const auto& p : scene.formation.points) s += " (" + number_text(p.x()) + ", " + number_text(p.y()) + ")";
    return s + " within the p = " + to_string(scene.deformation_norm) + " deformation tolerance";
  }
  if (scene.formation_3d.size() > 0) {
    s += "the formation";
    for (const auto& p : scene.formation_3d.points)
      s += " (" + number_text(p.x()) + ", " + number_text(p.y()) + ", " + number_text(p.z()) + ")";
    const Eigen::Vector3d& a = scene.formation_3d.axis();
    return s + " within the p = " + to_string(scene.deformation_norm) + " deformation tolerance, turning about (" +
           number_text(a.x()) + ", " + number_text(a.y()) + ", " + number_text(a.z()) + ")";
  }
  s += "the " + scene.dispersion + " dispersion";
  if (!scene.fixed_formation.empty()) s += " (lambda " + number_text(scene.lambda) + ")";
  return s + (std::isfinite(scene.lower_bound) ? " in [" + number_text(scene.lower_bound) + ", critical)"
                                               : " below critical (no lower end)");
}

// "3 fingers, adj2 dispersion, constraints: maxdist 1 2 3" for the run's header.
std::string formation_label(const CheckedSetting& scene) {
  if (keeps_formation(scene)) return kept_formation_label(scene);
  std::string s = std::to_string(scene.fingers) + " fingers, " + scene.dispersion + " dispersion";
  const CageSpec spec = formation_spec(scene);
  if (!spec.constraints.empty()) {
    s += ", constraints:";
    for (std::size_t i = 0; i < spec.constraints.size(); ++i) s += (i ? "; " : " ") + to_string(spec.constraints[i]);
  }
  return s;
}

ProtocolOptions protocol_options(const PhysicsRequest& r, bool exceed) {
  ProtocolOptions o;
  o.trials = r.trials;
  o.seconds = r.seconds;
  o.margin = r.margin;
  o.seed = r.seed;
  o.exceed = exceed;
  o.exceed_factor = r.exceed_factor;
  o.finger_radius = r.finger_radius;
  o.timestep = r.timestep;
  return o;
}

// n fingers: the setup's formation numbers.
void add_formation_json(Json& j, const ProtocolSetup& s) {
  if (s.fingers == 2 && s.dispersion == "distance") return;
  j["fingers"] = s.fingers;
  j["dispersion"] = s.dispersion;
  j["formation_radius"] = s.formation_radius;
  j["control_paths"] = s.control_paths;
  if (s.turning_axis.squaredNorm() > 0)  // 3D robust cages: the object hinged about the formation's axis
    j["turning_axis"] = Json::array({s.turning_axis.x(), s.turning_axis.y(), s.turning_axis.z()});
  if (std::isfinite(s.floor)) j["floor"] = s.floor;
}

// n fingers: what the commanded formations reached over the trials, the
// largest dispersion and per constraint the worst violation (<= 0 within
// tolerance: kept at every step). Nothing for two fingers.
void add_formation_trials_json(Json& j, const EngineResult& r) {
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
  double dmin = std::numeric_limits<double>::infinity();
  for (const auto& t : r.per_trial) dmin = std::min(dmin, t.min_dispersion);
  if (std::isfinite(dmin)) j["min_dispersion"] = dmin;
  if (!worst.empty()) j["max_constraint_violation"] = worst;
}

// Exceeded control: when the validation's own path search finds no escape
// (a pinch that must slide along a long band, round several edges, out of a
// corridor maze), the OMPL checker's escape paths for point fingers
// (RRTConnect, seeds 1-3, a 200000-iteration budget so the result does not
// depend on the machine's load) at a level 2.4 r inside the exceeded
// distance, so that pushing each waypoint out by 1.1 r keeps the distance
// within it. Returns how many paths the validation accepted.
int add_ompl_control_paths(Validation& v, const Object& object, const CageSpec& spec) {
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
}

}  // namespace

void check_physics_scene(const CheckedSetting& scene, const char* command) {
  if (scene.ghost_fingers > 0)
    throw InputError(std::string(command) + ": physics validation does not model ghost fingers (they would collide)");
}

std::string claim_mjcf(const CheckedSetting& scene, const Claim& claim, const PhysicsRequest& request) {
  try {
    return Validation(scene.object, spec_of(scene, claim), protocol_options(request, false)).mjcf();
  } catch (const UntestableCage& e) {
    throw InputError(e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.object_path + ": " + e.what());
  }
}

// ---------------------------------------------------------------- validate

namespace {

Json validate_engine_json(const EngineResult& r) {
  Json j{{"trials", r.trials},
         {"escapes", r.escapes},
         {"invalid", r.invalid},
         {"max_penetration", r.max_penetration},
         {"engine_max_depth", r.engine_max_depth},
         {"contact_fraction", r.contact_fraction},
         {"yield_fraction", r.yield_fraction},
         {"trials_per_second", r.trials_per_second}};
  Json escaped = Json::array(), invalid = Json::array();
  int paths = 0;
  for (const auto& t : r.per_trial) {
    paths += t.control_path;
    if (t.invalid)
      invalid.push_back(Json{{"trial", t.trial}, {"failure", t.failure}});
    else if (t.escaped)
      escaped.push_back(t.trial);
  }
  j["escaped_trials"] = escaped;
  if (!invalid.empty()) j["invalid_trials"] = invalid;
  j["control_paths_followed"] = paths;
  add_formation_trials_json(j, r);
  return j;
}

// Trials whose verdict (escaped / held / invalid) differs between two engines.
int verdict_differences(const EngineResult& a, const EngineResult& b) {
  int n = 0;
  const std::size_t k = std::min(a.per_trial.size(), b.per_trial.size());
  for (std::size_t i = 0; i < k; ++i) {
    const auto& x = a.per_trial[i];
    const auto& y = b.per_trial[i];
    n += (x.invalid != y.invalid) || (!x.invalid && x.escaped != y.escaped);
  }
  return n;
}

struct ModeRun {
  std::vector<EngineResult> engines;
  ProtocolSetup setup;
  int differ = 0;
  int ompl_paths = 0;  ///< control paths from the OMPL checker (the own search found none)
};

ModeRun run_mode(const Object& object, const CageSpec& spec, const PhysicsRequest& request, bool exceed) {
  Validation v(object, spec, protocol_options(request, exceed));
  ModeRun out;
  out.ompl_paths = exceed ? add_ompl_control_paths(v, object, spec) : 0;
  out.setup = v.setup();
  for (Engine e : engines_for(request.engine)) out.engines.push_back(v.run(e));
  if (out.engines.size() == 2) out.differ = verdict_differences(out.engines[0], out.engines[1]);
  return out;
}

Json mode_json(const ModeRun& m) {
  Json engines = Json::object();
  for (const auto& r : m.engines) engines[to_string(r.engine)] = validate_engine_json(r);
  const auto& s = m.setup;
  Json j{{"engines", engines},
         {"setup", Json{{"finger_radius", s.finger_radius},
                        {"margin", s.margin},
                        {"margin_reduced", s.margin_reduced},
                        {"start_distance", s.start_distance},
                        {"bound", s.bound},
                        {"far_distance", s.far_distance},
                        {"escape_radius", s.escape_radius},
                        {"timestep", s.timestep},
                        {"pieces", s.pieces}}}};
  add_formation_json(j["setup"], s);
  if (m.engines.size() == 2) j["verdicts_differ"] = m.differ;
  if (m.ompl_paths > 0) j["ompl_control_paths"] = m.ompl_paths;
  return j;
}

// The table rows of one validated cage, a row per engine; the summary's counts.
void tally_cage(const std::string& id, const char* mode, double critical_value, const ModeRun& within,
                const ModeRun* exceeded, ValidateSummary& sum, const LineSink& print) {
  sum.verdicts_differ_within += within.differ;
  sum.verdicts_differ_exceeded += exceeded ? exceeded->differ : 0;
  bool any_control_escape = false;
  for (std::size_t k = 0; k < within.engines.size(); ++k) {
    const auto& w = within.engines[k];
    const EngineResult* x = exceeded ? &exceeded->engines[k] : nullptr;
    sum.escapes_within_tolerance += w.escapes;
    sum.invalid_trials += w.invalid + (x ? x->invalid : 0);
    if (x && x->escapes > 0) any_control_escape = true;
    const std::string invalid = printf_line("%d+%d", w.invalid, x ? x->invalid : 0);
    const std::string escapes = x ? std::to_string(x->escapes) : std::string("-");
    const double penetration = std::max(w.max_penetration / within.setup.finger_radius,
                                        x ? x->max_penetration / exceeded->setup.finger_radius : 0.0);
    const std::string differ = within.engines.size() == 2 ? std::to_string(within.differ) + "+" +
                                                                std::to_string(exceeded ? exceeded->differ : 0)
                                                          : std::string("-");
    say(print, printf_line("%-5s %-7s %10.6g %-7s %6d %7d %8s %7s %10.2f %9.3g %7.3g %6s", id.c_str(), mode,
                           critical_value, to_string(w.engine), w.trials, w.escapes, escapes.c_str(), invalid.c_str(),
                           penetration, within.setup.finger_radius, within.setup.margin, differ.c_str()));
  }
  if (exceeded) {
    ++sum.control_cages;
    sum.control_cages_escaping += any_control_escape;
  }
}

// The hole-cage protocol on one hole cage (hole_cage.h), both experiments' shape as run_mode's.
ModeRun run_hole_mode(const Object& object, const HoleCage& cage, const PhysicsRequest& request, bool exceed) {
  const HoleValidation v(object, cage, protocol_options(request, exceed));
  ModeRun out;
  out.setup = v.setup();
  for (Engine e : engines_for(request.engine)) out.engines.push_back(v.run(e));
  if (out.engines.size() == 2) out.differ = verdict_differences(out.engines[0], out.engines[1]);
  return out;
}

// mode_json with each engine's largest distance of the finger outside the hole (<= 0: inside at every step).
Json hole_mode_json(const ModeRun& m) {
  Json j = mode_json(m);
  for (const auto& r : m.engines) {
    double worst = -std::numeric_limits<double>::infinity();
    for (const auto& t : r.per_trial)
      if (!t.invalid) worst = std::max(worst, t.max_hole_exit);
    j["engines"][to_string(r.engine)]["max_hole_exit"] = std::isfinite(worst) ? Json(worst) : Json(nullptr);
  }
  return j;
}

// Every hole cage of the run: table rows, JSON entries, the summary's counts.
Json validate_hole_cages(const CheckedSetting& scene, const ValidateRequest& request, ValidateSummary& sum,
                         const LineSink& print) {
  Json out = Json::array();
  for (const HoleCage& cage : request.hole_cages) {
    throw_if_cancelled();
    const std::string id = std::string("h").append(std::to_string(cage.hole));  // (GCC 12 -Wrestrict misfires on "h" + ...)
    Json entry{{"hole", cage.hole},
               {"polygon", cage.file_polygon >= 0 ? Json(cage.file_polygon) : Json(nullptr)},
               {"point", Json::array({cage.point.x(), cage.point.y()})},
               {"clearance", cage.clearance}};
    try {
      const ModeRun within = run_hole_mode(scene.object, cage, request.physics, false);
      ModeRun exceeded;
      if (request.control) exceeded = run_hole_mode(scene.object, cage, request.physics, true);
      ++sum.cages_run;
      entry["within"] = hole_mode_json(within);
      if (request.control) entry["exceeded"] = hole_mode_json(exceeded);
      tally_cage(id, "hole", std::numeric_limits<double>::infinity(), within, request.control ? &exceeded : nullptr,
                 sum, print);
    } catch (const UntestableCage& e) {
      ++sum.untestable;
      entry["untestable"] = e.what();
      say(print, printf_line("%-5s %-7s %10s untestable: %s", id.c_str(), "hole", "inf", e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(scene.object_path + ": hole cage " + std::to_string(cage.hole) + ": " + e.what());
    }
    out.push_back(entry);
  }
  return out;
}

}  // namespace

ValidateReport validate_claims(const CheckedSetting& scene, const std::vector<Claim>& targets,
                               const ValidateRequest& request, const LineSink& print) {
  check_physics_scene(scene, "validate");
  const PhysicsRequest& physics = request.physics;
  (void)engines_for(physics.engine);
  const bool two = plain_two_fingers(scene);
  const std::string hole_count =
      request.hole_cages.empty() ? std::string()
                                 : printf_line(" and %zu hole cage%s", request.hole_cages.size(),
                                               request.hole_cages.size() == 1 ? "" : "s");
  say(print,
      printf_line("%s: %zu cages%s; seed %llu, %d trials of %g s per cage, engine and experiment, margin %g",
                  scene.object_path.c_str(), request.sets > 0 ? request.sets : targets.size(), hole_count.c_str(),
                  static_cast<unsigned long long>(physics.seed), physics.trials, physics.seconds, physics.margin));
  if (!two) {
    say(print, formation_label(scene));
    for (const auto& note : request.notes) say(print, note);
  }
  say(print, printf_line("%-5s %-7s %10s %-7s %6s %7s %8s %7s %10s %9s %7s %6s", "cage", "mode", "critical", "engine",
                         "trials", "esc_tol", "esc_exc", "invalid", "pen/r", "radius", "margin", "differ"));
  ValidateReport report;
  ValidateSummary& sum = report.summary;
  Json cages = Json::array();
  for (const Claim& t : targets) {
    throw_if_cancelled();
    const CageSpec spec = spec_of(scene, t);
    Json entry{
        {"id", t.id}, {"mode", to_string(mode_of(t))}, {"critical_value", t.critical_value}, {"quality", t.quality}};
    try {
      const ModeRun within = run_mode(scene.object, spec, physics, false);
      ModeRun exceeded;
      if (request.control) exceeded = run_mode(scene.object, spec, physics, true);
      ++sum.cages_run;
      entry["within"] = mode_json(within);
      if (request.control) entry["exceeded"] = mode_json(exceeded);
      tally_cage(std::to_string(t.id), to_string(mode_of(t)), t.critical_value, within,
                 request.control ? &exceeded : nullptr, sum, print);
    } catch (const UntestableCage& e) {
      ++sum.untestable;
      entry["untestable"] = e.what();
      say(print,
          printf_line("%-5d %-7s %10.6g untestable: %s", t.id, to_string(mode_of(t)), t.critical_value, e.what()));
    } catch (const std::invalid_argument& e) {
      throw InputError(scene.object_path + ": cage " + std::to_string(t.id) + ": " + e.what());
    }
    cages.push_back(entry);
  }
  const Json hole_cages = validate_hole_cages(scene, request, sum, print);
  say(print,
      printf_line("summary: %d cages run, %d untestable; escapes within tolerance: %d; exceeded control escaped in "
                  "%d of %d cages; invalid trials: %d; trials whose verdict differs between engines: %d within, %d "
                  "exceeded",
                  sum.cages_run, sum.untestable, sum.escapes_within_tolerance, sum.control_cages_escaping,
                  sum.control_cages, sum.invalid_trials, sum.verdicts_differ_within, sum.verdicts_differ_exceeded));
  Json out{{"object", scene.object_path},
           {"seed", physics.seed},
           {"trials", physics.trials},
           {"seconds", physics.seconds},
           {"margin", physics.margin},
           {"timestep", physics.timestep},
           {"cages", cages},
           {"summary", Json{{"cages_run", sum.cages_run},
                            {"untestable", sum.untestable},
                            {"escapes_within_tolerance", sum.escapes_within_tolerance},
                            {"control_cages", sum.control_cages},
                            {"control_cages_escaping", sum.control_cages_escaping},
                            {"invalid_trials", sum.invalid_trials},
                            {"verdicts_differ_within", sum.verdicts_differ_within},
                            {"verdicts_differ_exceeded", sum.verdicts_differ_exceeded}}}};
  if (!two) {
    out["fingers"] = scene.fingers;
    out["dispersion"] = keeps_deformation(scene)
                            ? std::string("deformation p=") + to_string(scene.deformation_norm)
                            : scene.dispersion;
    if (keeps_formation(scene)) out["kept_formation"] = kept_formation_label(scene);
    if (std::isfinite(scene.lower_bound)) out["lower_bound"] = scene.lower_bound;
    Json constraints = Json::array();
    for (const auto& c : scene.constraints) constraints.push_back(to_string(c));
    out["constraints"] = constraints;
  }
  if (!hole_cages.empty()) out["hole_cages"] = hole_cages;
  report.json = std::move(out);
  return report;
}

ValidateReport validate_solution_sets(const CheckedSetting& setting, std::vector<Claim> claims, ValidateRequest request,
                                      const LineSink& print) {
  std::erase_if(claims, [](const Claim& c) { return c.id < 0; });
  request.control = true;
  request.sets = claims.size();
  return validate_claims(setting, claims, request, print);
}

// ---------------------------------------------------------------- simulate

namespace {

Json setup_json(const ProtocolSetup& s, const ProtocolOptions& o) {
  return Json{{"finger_radius", s.finger_radius},
              {"clearance", s.clearance},
              {"start_distance", s.start_distance},
              {"bound", s.bound},
              {"far_distance", s.far_distance},
              {"escape_radius", s.escape_radius},
              {"circumradius", s.circumradius},
              {"gravity", s.gravity},
              {"pieces", s.pieces},
              {"bullet_margin", s.bullet_margin},
              {"seconds", o.seconds},
              {"timestep", s.timestep},
              {"margin", s.margin},
              {"margin_reduced", s.margin_reduced}};
}

Json simulate_engine_json(const EngineResult& r, const ProtocolOptions& o) {
  Json j{{"engine", to_string(r.engine)},
         {"trials", r.trials},
         {"escapes", r.escapes},
         {"invalid", r.invalid},
         {"exceed", o.exceed},
         {"seed", o.seed},
         {"max_penetration", r.max_penetration},
         {"engine_max_depth", r.engine_max_depth},
         {"contacts_per_step", r.contacts_per_step},
         {"contact_fraction", r.contact_fraction},
         {"yield_fraction", r.yield_fraction},
         {"trials_per_second", r.trials_per_second}};
  int paths = 0;
  for (const auto& t : r.per_trial) paths += t.control_path;
  if (o.exceed) j["control_paths_found"] = paths;
  Json failures = Json::array();
  for (const auto& t : r.per_trial)
    if (t.invalid) failures.push_back(Json{{"trial", t.trial}, {"seed", t.seed}, {"failure", t.failure}});
  if (!failures.empty()) j["invalid_trials"] = failures;
  Json escaped = Json::array();
  for (const auto& t : r.per_trial)
    if (t.escaped && !t.invalid) escaped.push_back(Json{{"trial", t.trial}, {"seed", t.seed}, {"time", t.escape_time}});
  j["escaped_trials"] = escaped;
  add_formation_trials_json(j, r);
  return j;
}

std::string mjcf_path(const std::string& path, int id, bool per_cage) {
  if (!per_cage) return path;
  const auto dot = path.rfind('.');
  const std::string suffix = "_cage" + std::to_string(id);
  return dot == std::string::npos ? path + suffix : path.substr(0, dot) + suffix + path.substr(dot);
}

// One protocol run (within tolerance or exceeded) of one target on the engines.
Json run_protocol(const CheckedSetting& scene, const Claim& target, const SimulateRequest& request, bool exceed,
                  std::vector<std::string>& table, const std::string& label) {
  const ProtocolOptions o = protocol_options(request.physics, exceed);
  const CageSpec spec = spec_of(scene, target);
  std::unique_ptr<Validation> v;
  try {
    v = std::make_unique<Validation>(scene.object, spec, o);
  } catch (const UntestableCage&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InputError(scene.object.source + ": " + label + ": " + e.what());
  }
  const int ompl_paths = exceed ? add_ompl_control_paths(*v, scene.object, spec) : 0;
  if (!request.save_mjcf.empty() && !exceed)
    write_file_atomically(mjcf_path(request.save_mjcf, target.id, target.id >= 0 && !request.single), v->mjcf());
  Json engines = Json::object();
  for (Engine e : engines_for(request.physics.engine)) {
    const EngineResult r = v->run(e);
    engines[to_string(e)] = simulate_engine_json(r, o);
    table.push_back(printf_line("%-8s %-8s %-8s %10.6g %-9s %7d %8d %8d %12.3g %10.3g %9.1f", label.c_str(),
                                to_string(mode_of(target)), to_string(e), target.critical_value,
                                exceed ? "exceeded" : "within", r.trials, r.escapes, r.invalid, r.max_penetration,
                                v->setup().finger_radius, r.trials_per_second));
  }
  Json out = engines.size() == 1 ? Json(engines.begin().value()) : Json{{"engines", engines}};
  out["setup"] = setup_json(v->setup(), o);
  if (ompl_paths > 0) out["ompl_control_paths"] = ompl_paths;
  add_formation_json(out["setup"], v->setup());
  return out;
}

}  // namespace

SimulateReport simulate_claims(const CheckedSetting& scene, const std::vector<Claim>& targets,
                               const SimulateRequest& request, const LineSink& print) {
  check_physics_scene(scene, "simulate");
  const PhysicsRequest& physics = request.physics;
  (void)engines_for(physics.engine);
  if (!plain_two_fingers(scene)) say(print, formation_label(scene));
  if (targets.empty()) say(print, "no cages to validate");
  say(print,
      printf_line("seed %llu, %d trials of %g s per engine, margin %g", static_cast<unsigned long long>(physics.seed),
                  physics.trials, physics.seconds, physics.margin));
  const bool single = request.single && targets.size() == 1;
  std::vector<std::string> table;
  Json cages = Json::array();
  for (const auto& t : targets) {
    throw_if_cancelled();
    const std::string label = t.id >= 0 ? "cage " + std::to_string(t.id) : "placed";
    Json entry{{"id", t.id >= 0 ? Json(t.id) : Json(nullptr)},
               {"mode", to_string(mode_of(t))},
               {"critical_value", t.critical_value},
               {"placement", placement_to_json(t.placement)}};
    try {
      if (request.within) entry["within"] = run_protocol(scene, t, request, false, table, label);
      if (request.exceeded) entry["exceeded"] = run_protocol(scene, t, request, true, table, label);
    } catch (const UntestableCage& e) {
      // No real finger fits the cage's quality band: say so, never a silent skip.
      if (single) throw InputError(e.what());
      entry["untestable"] = e.what();
      table.push_back(printf_line("%-8s %-8s %-8s %10.6g untestable: %s", label.c_str(), to_string(mode_of(t)), "-",
                                  t.critical_value, e.what()));
    } catch (const InputError& e) {
      // A single placement or cage that cannot be validated is bad input; in
      // the all-cages run the cage is skipped and reported (e.g. a quality
      // below the margin: c (1 - m) under the grasp).
      if (single) throw;
      entry["skipped"] = e.what();
      table.push_back(printf_line("%-8s %-8s %-8s %10.6g skipped: %s", label.c_str(), to_string(mode_of(t)), "-",
                                  t.critical_value, e.what()));
    }
    cages.push_back(entry);
  }
  say(print, printf_line("%-8s %-8s %-8s %10s %-9s %7s %8s %8s %12s %10s %9s", "cage", "mode", "engine", "critical",
                         "tolerance", "trials", "escapes", "invalid", "max_pen", "radius", "trials/s"));
  for (const auto& line : table) say(print, line);
  SimulateReport report;
  if (single && request.one_run_json) {
    // DESIGN.md's shape for one run: {"engine": ...} or {"engines": {...}}, plus the cage.
    Json out = cages[0][request.exceeded ? "exceeded" : "within"];
    out["mode"] = cages[0]["mode"];
    out["critical_value"] = cages[0]["critical_value"];
    out["placement"] = cages[0]["placement"];
    if (targets[0].id >= 0) out["cage"] = targets[0].id;
    report.json = std::move(out);
  } else {
    report.json = Json{{"object", scene.object_path}, {"seed", physics.seed}, {"cages", cages}};
  }
  return report;
}

}  // namespace caging::validation
