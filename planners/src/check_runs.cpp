#include "caging/planners/check_runs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "caging/support/cancellation.h"
#include "caging/solvers/dispersion.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/support/error.h"
#include "caging/io/json.h"

namespace caging::planners {
namespace {

Json path_json(const std::vector<Placement>& path) {
  Json out = Json::array();
  for (const auto& x : path) out.push_back(placement_to_json(x));
  return out;
}

}  // namespace

CheckReport run_check(const CheckedSetting& scene, const Placement& placement, double level,
                      const CheckRequest& request, const LineSink& print) {
  const std::string& label = request.label.empty() ? scene.object_path : request.label;
  if (scene.dispersion != "distance")
    throw InputError(label + ": check supports the distance dispersion only, not '" + scene.dispersion + "'");
  if (!(request.box >= 3.0) || request.box > 1e6) throw InputError("--box: must be a number >= 3");
  if (!(request.time > 0.0) || request.time > 1e6) throw InputError("--time: must be a positive number of seconds");
  if (!std::isfinite(level)) throw InputError("--level: must be a finite number");
  if (static_cast<int>(placement.size()) != scene.fingers)
    throw InputError("--placement: " + std::to_string(placement.size()) + " fingers given, expected " +
                     std::to_string(scene.fingers));
  WorkspaceOptions ws;
  ws.box_half_width = request.box;
  const EscapeProblem problem(scene.object, scene.fingers, distance_dispersion(), level_mode_from_string(request.mode),
                              ws);
  EscapeOptions options;
  options.planner = request.planner;
  options.time_limit = request.time;
  options.seed = request.seed;
  options.max_iterations = request.iterations;
  CheckReport report;
  const EscapeResult& r = report.result = find_escape(problem, placement, level, options);
  const char* verdict = r.status == EscapeStatus::kEscaped    ? "escaped"
                        : r.status == EscapeStatus::kNotFound ? "not found"
                                                              : "inconclusive";
  std::string line = printf_line("%s (%s, level %.6g): %s", request.mode.c_str(), label.c_str(), level, verdict);
  say(print, line);
  line = printf_line("planner %s, seed %u, %.3f s", r.planner.c_str(), r.seed, r.seconds);
  if (r.status == EscapeStatus::kEscaped) line += printf_line(", path of %zu placements", r.path.size());
  say(print, line);
  if (!r.detail.empty()) say(print, r.detail);
  Json& j = report.json;
  j["result"] = to_string(r.status);
  j["level"] = level;
  j["mode"] = request.mode;
  j["planner"] = r.planner;
  j["seed"] = r.seed;
  j["seconds"] = r.seconds;
  j["path"] = path_json(r.path);
  j["detail"] = r.detail;
  return report;
}

namespace {

// The checker's view of the scene: the dispersion function and the user's
// exact constraints (a cage holds with all of them on, toggleable ones
// included; a mindist exactly, not by pieces).
struct CheckedScene {
  Dispersion dispersion;
  std::vector<MaxDistance> max_distances;
  std::vector<MinDistance> min_distances;
};

// Combined caging (chapter VII): the library's quadratic dispersion (its
// value only), its least along a segment from three values of the parabola
// (the checker's own), kept in [lower bound, level). A formation-fixing
// dispersion also guides the samplers with its formation.
Dispersion interval_dispersion(const CheckedSetting& scene) {
  const auto q = std::make_shared<const QuadraticDispersion>(
      !scene.fixed_formation.empty()
          ? QuadraticDispersion::formation(scene.fixed_formation, scene.lambda)
          : QuadraticDispersion::pair(*make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params)));
  if (q->fingers() != scene.fingers)
    throw InputError("the dispersion is for " + std::to_string(q->fingers()) + " fingers, the setting " +
                     std::to_string(scene.fingers));
  Dispersion d;
  d.name = q->name();
  auto points = [](const Placement& x) {
    std::vector<Eigen::Vector2d> p;
    for (const auto& v : x) p.emplace_back(v[0], v[1]);
    return p;
  };
  d.value = [q, points](const Placement& x) { return q->value(points(x)); };
  d.segment_min = [q, points](const Placement& a, const Placement& b) {
    Placement mid(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) mid[i] = 0.5 * (a[i] + b[i]);
    const double f0 = q->value(points(a)), f1 = q->value(points(b)), fm = q->value(points(mid));
    // f(s) = f0 + (4 fm - 3 f0 - f1) s + 2 (f0 + f1 - 2 fm) s^2.
    const double curvature = 2.0 * (f0 + f1 - 2.0 * fm), slope = 4.0 * fm - 3.0 * f0 - f1;
    double best = std::min(f0, f1);
    if (curvature > 0.0) {
      const double s = std::clamp(-slope / (2.0 * curvature), 0.0, 1.0);
      best = std::min(best, f0 + slope * s + curvature * s * s);
    }
    return best;
  };
  d.floor = scene.lower_bound;
  for (const auto& p : scene.fixed_formation) d.formation.push_back(Eigen::VectorXd(p));
  return d;
}

CheckedScene checked_scene(const CheckedSetting& scene) {
  CheckedScene out;
  const bool two_finger_distance = scene.fingers == 2 && scene.dispersion == "distance";
  if (!scene.fixed_formation.empty() || std::isfinite(scene.lower_bound)) {
    out.dispersion = interval_dispersion(scene);
  } else if (scene.formation.size() > 0) {
    if (scene.formation.size() != scene.fingers)
      throw InputError("the formation has " + std::to_string(scene.formation.size()) + " fingers, the setting " +
                       std::to_string(scene.fingers));
    out.dispersion = deformation_dispersion(scene.formation, scene.deformation_norm);
  } else if (scene.formation_3d.size() > 0) {
    if (scene.formation_3d.size() != scene.fingers)
      throw InputError("the formation has " + std::to_string(scene.formation_3d.size()) + " fingers, the setting " +
                       std::to_string(scene.fingers));
    out.dispersion = deformation_dispersion(scene.formation_3d, scene.deformation_norm);
  } else if (two_finger_distance) {
    out.dispersion = distance_dispersion();
  } else {
    out.dispersion = library_dispersion(std::shared_ptr<const caging::Dispersion>(
        make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params)));
  }
  for (const FingerConstraint& c : scene.constraints) {
    if (c.kind == FingerConstraint::Kind::kMaxDist) out.max_distances.push_back({c.i, c.j, c.distance});
    if (c.kind == FingerConstraint::Kind::kMinDist) out.min_distances.push_back({c.i, c.j, c.distance});
    if (c.kind == FingerConstraint::Kind::kBetween)
      throw InputError("--constraint " + to_string(c) +
                       ": the escape checker does not support between constraints (its sampler cannot satisfy an "
                       "equality)");
  }
  return out;
}

}  // namespace

void validate_request(const CrossCheckRequest& r) {
  if (!(r.eps > 0.0 && r.eps < 1.0)) throw InputError("--eps: must be in (0, 1)");
  if (!(r.time > 0.0) || r.time > 1e6) throw InputError("--time: must be a positive number of seconds");
  if (r.perturbed < 0 || r.perturbed > 100) throw InputError("--perturbed: must be in [0, 100]");
  if (r.tightness_runs < 1 || r.tightness_runs > 100) throw InputError("--tightness-runs: must be in [1, 100]");
  if (!(r.box >= 3.0) || r.box > 1e6) throw InputError("--box: must be a number >= 3");
}

namespace {

Json check_json(const CageCheck& c) {
  Json j;
  j["id"] = c.id;
  j["mode"] = to_string(c.mode);
  j["critical_value"] = c.critical_value;
  j["consistency"] = to_string(c.consistency);
  j["tightness"] = to_string(c.tightness);
  j["consistency_level"] = c.consistency_level;
  j["tightness_level"] = c.tightness_level;
  j["consistency_runs"] = c.consistency_runs;
  j["tightness_runs"] = c.tightness_runs;
  j["seconds"] = c.seconds;
  // A regression case: an escape below the claimed critical value.
  if (!c.counterexample.empty()) j["counterexample"] = path_json(c.counterexample);
  if (!c.detail.empty()) j["detail"] = c.detail;
  return j;
}

}  // namespace

CrossCheckReport crosscheck_cages(const CheckedSetting& scene, const std::vector<Claim>& claims,
                                  const CrossCheckRequest& request, const LineSink& print) {
  validate_request(request);
  const CheckedScene checked = checked_scene(scene);
  WorkspaceOptions ws;
  ws.box_half_width = request.box;
  // A kept formation: the box holds it at any rotation around the object, as the robust roadmap's does (section 8.2).
  const double kept_diameter = std::max(scene.formation.diameter(), scene.formation_3d.diameter());
  if (kept_diameter > 0.0)
    ws.box_half_width =
        std::max(ws.box_half_width, 2.0 + 2.0 * kept_diameter / ObjectGeometry(scene.object).circumradius());
  // Ghost fingers (after the real ones) skip collisions and the escape test.
  const int all = scene.fingers + scene.ghost_fingers;
  const EscapeProblem squeeze(scene.object, all, checked.dispersion, LevelMode::kSqueeze, ws, checked.max_distances,
                              checked.min_distances, scene.ghost_fingers);
  const EscapeProblem stretch(scene.object, all, checked.dispersion, LevelMode::kStretch, ws, checked.max_distances,
                              checked.min_distances, scene.ghost_fingers);
  CrossCheckOptions options;
  options.escape.planner = request.planner;
  options.escape.time_limit = request.time;
  options.escape.seed = request.seed;
  options.escape.max_iterations = request.iterations;
  options.eps = request.eps;
  options.perturbed = request.perturbed;
  options.tightness_runs = request.tightness_runs;

  say(print,
      printf_line("%-5s %-8s %14s %13s %13s %9s", "cage", "mode", "critical", "consistency", "tightness", "seconds"));
  CrossCheckReport report;
  Json cages = Json::array();
  for (const Claim& set : claims) {
    throw_if_cancelled();
    if (!std::isfinite(set.critical_value)) {
      say(print,
          printf_line("%-5d %-8s %14s %13s %13s %9s", set.id, "squeeze", "unbounded", "skipped", "skipped", "-"));
      continue;  // no level to check: no escape at any dispersion is claimed
    }
    CageClaim claim;
    claim.id = set.id;
    claim.mode = set.squeeze ? LevelMode::kSqueeze : LevelMode::kStretch;
    claim.critical_value = set.critical_value;
    claim.representative = set.placement;
    CageCheck c = crosscheck_cage(claim.mode == LevelMode::kSqueeze ? squeeze : stretch, claim, options);
    say(print, printf_line("%-5d %-8s %14.6g %13s %13s %9.2f", c.id, to_string(c.mode), c.critical_value,
                           to_string(c.consistency), to_string(c.tightness), c.seconds));
    report.consistency_failures += c.consistency == Verdict::kFail;
    report.tight += c.tightness == Verdict::kPass;
    cages.push_back(check_json(c));
    report.checks.push_back(std::move(c));
  }
  const std::size_t n = claims.size();
  say(print,
      printf_line("%zu cages: %d consistency failures, %d of %zu tight at eps %.3g (planner %s, seed %u)", n,
                  report.consistency_failures, report.tight, n, request.eps, request.planner.c_str(), request.seed));
  Json& j = report.json;
  j["object"] = scene.object_path;
  j["eps"] = request.eps;
  j["planner"] = request.planner;
  j["fingers"] = scene.fingers;
  const bool own_measure = scene.formation.size() > 0 || scene.formation_3d.size() > 0 || !scene.fixed_formation.empty();
  j["dispersion"] = own_measure ? checked.dispersion.name : scene.dispersion;
  if (std::isfinite(scene.lower_bound)) j["lower_bound"] = scene.lower_bound;
  j["seed"] = request.seed;
  j["time_per_run"] = request.time;
  if (request.iterations > 0) j["iterations_per_run"] = request.iterations;
  j["cages"] = cages;
  return report;
}

}  // namespace caging::planners
