// `caging robust`: robust caging (thesis chapter VIII) of an object by a
// formation (2D; 3D with the rotation about a fixed axis): every solution
// set, and the tolerance of one grasp.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "caging/io/kept_formation_scene.h"
#include "caging/geometry/loaders.h"
#include "caging/io/placements.h"
#include "caging/io/robust_json.h"
#include "caging/planners/check_runs.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/support/error.h"
#include "cli_common.h"
#include "commands.h"
#ifdef CAGING_HAVE_VALIDATION
#include "physics_cli.h"
#endif

namespace caging::cli {
namespace {

// A scene's coordinate for the option parsers, every digit kept.
std::string robust_exact_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void print_result(const RobustResult& r) {
  std::cout << "robust caging, p = " << to_string(r.norm) << ", m = " << r.m << ", M = " << r.M << ": "
            << r.solution_sets.size() << " solution set(s) (" << r.stats.configuration_cells
            << " configuration cells, " << r.stats.lower_subproblems + r.stats.upper_subproblems << " subproblems)\n";
  for (const auto& s : r.solution_sets) {
    std::cout << "  set " << s.id << ": tolerance " << format_number(s.tolerance) << ", min deformation "
              << format_number(s.min_deformation) << ", quality " << format_number(s.quality) << ", at";
    for (const auto& p : s.representative) {
      std::cout << " (";
      for (int k = 0; k < p.size(); ++k) std::cout << (k > 0 ? ", " : "") << format_number(p(k));
      std::cout << ")";
    }
    std::cout << "\n";
  }
}

// The OMPL checker on the sets (and the rated grasp), told the setting and the claims only.
planners::CrossCheckReport crosscheck_robust(const Object& object, const std::string& name, const RobustResult& r,
                                             const Placement& placement, const RobustAnswer& answer,
                                             const planners::CrossCheckRequest& request) {
  std::cout << "crosscheck (OMPL, the deformation kept below each tolerance):\n";
  return planners::crosscheck_cages(robust_checked_setting(object, name, r), robust_claims(r, placement, answer),
                                    request, [](const std::string& line) { std::cout << line << "\n"; });
}

// Cages as pregrasps: each set's representative, a grasp reached by
// squeezing or stretching, rated as a formation of its own (its robust
// tolerance at itself). Two fingers keeping the deformation below t keep
// their distance within 2t (p = inf) of the grasp's, so a squeezing set's
// grasp at distance d with critical value c has a true tolerance of at least
// (c - d) / 2, a stretching set's (d - c) / 2. With n fingers and a
// dispersion (Figure 8.9: dispersion cages converted into robust ones) every
// pair distance stays within 2t likewise, so the dispersion stays below c.
// Writes "axis" (3D) and "pregrasps" into `j`.
void rate_pregrasps(const std::string& object_path, const std::string& mode, int fingers, const std::string& dispersion,
                    const RobustOptions& base, const std::string& axis_text, Json& j) {
  CageRequest request;
  request.object = object_path;
  request.mode = mode;
  request.fingers = fingers;
  request.dispersion = dispersion;
  request.object_required = true;
  const Scene scene = load_scene_noting_repairs(request);
  if (scene.ghost_fingers > 0 || !scene.constraints.empty() || !scene.max_distances.empty())
    throw InputError("--pregrasps: for an object without ghost fingers or constraints (" + object_path + ")");
  const bool planar = scene.object.dimension == 2;
  if (planar && !axis_text.empty()) throw InputError("--axis: for a 3D object only (" + object_path + " is 2D)");
  // 3D: the grasp turns about the fixed axis (default z), as for --formation.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  if (!planar) {
    AxisFormation probe;  // the axis as the formation keeps it (normalized; a zero axis refused)
    probe.set_axis(parse_axis(axis_text.empty() ? "z" : axis_text));
    axis = probe.axis();
  }
  const CagingRun run = run_announced(scene, request);
  Json out = Json::array();
  std::cout << "pregrasps (each set's representative as the formation), p = " << to_string(base.norm)
            << ", m = " << base.m << ", M = " << base.M;
  if (!planar) std::cout << ", axis " << format_number(axis.x()) << "," << format_number(axis.y()) << ","
                         << format_number(axis.z());
  std::cout << ":\n";
  if (!planar) j["axis"] = Json::array({axis.x(), axis.y(), axis.z()});
  for (const SolutionSet& set : run.result().solution_sets) {
    throw_if_cancelled();
    RobustOptions options = base;
    options.formation.points.clear();
    options.formation_3d.points.clear();
    if (planar) {
      for (const auto& p : set.representative) options.formation.points.emplace_back(p(0), p(1));
    } else {
      for (const auto& p : set.representative) options.formation_3d.points.emplace_back(p(0), p(1), p(2));
      options.formation_3d.set_axis(axis);
    }
    const RobustCaging robust = scene.bounds ? RobustCaging(*scene.bounds, options) : RobustCaging(scene.object, options);
    const RobustAnswer answer = robust.query(set.representative);
    const char* kind = set.mode == CageMode::kSqueeze ? "squeeze" : "stretch";
    const bool distance = run.result().dispersion == "distance";
    std::cout << "  set " << set.id << " (" << kind << ", critical " << format_number(set.critical_value)
              << (distance ? ", distance " : ", dispersion ") << format_number(set.representative_dispersion)
              << "): tolerance "
              << format_number(answer.tolerance) << (answer.caged ? ", caged" : ", not caged") << "\n";
    Json e;
    e["set"] = set.id;
    e["mode"] = kind;
    e["critical_value"] = set.critical_value;
    e[distance ? "distance" : "dispersion"] = set.representative_dispersion;
    e["query"] = robust_answer_to_json(set.representative, answer);
    out.push_back(std::move(e));
  }
  j["pregrasps"] = std::move(out);
}

// The grasp to rate: --placement, or the formation as placed. Before the
// roadmap: a finger inside the object (P-) is bad input.
template <typename Point>
Placement checked_placement(const Object& object, const std::vector<Point>& formation, const std::string& text,
                            const std::string& formation_source) {
  Placement placement;
  if (text.empty())
    for (const auto& p : formation) placement.push_back(Eigen::VectorXd(p));
  else
    placement = parse_placement(text, static_cast<int>(Point::RowsAtCompileTime), static_cast<int>(formation.size()));
  std::vector<Point> points;
  for (const auto& p : placement) points.push_back(p);
  check_fingers_outside(object, points, text.empty() ? formation_source : "--placement");
  return placement;
}

}  // namespace

Command add_robust_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "robust", "robust caging (2D; 3D about a fixed axis): every cage of a formation, and a grasp's tolerance");
  struct State {
    std::string object;
    std::string inner, outer;
    std::string formation;
    std::string axis;
    std::string p = "2";
    int m = 16;
    int M = 64;
    int threads = 1;
    std::string placement;
    std::string json;
    bool crosscheck = false;
    planners::CrossCheckRequest check;
#ifdef CAGING_HAVE_VALIDATION
    KeptFormationValidation physics;
#endif
    std::string pregrasps;
    int fingers = 0;
    std::string dispersion;
  };
  auto state = std::make_shared<State>();
  // The tolerances are lower bounds, a few percent below the truth at m = 16
  // (the rotation pieces' chords): tightness is looked for 10% above them.
  state->check.eps = 0.1;
  auto* object = app->add_option("OBJECT", state->object,
                                 "the object: a 2D polygon file, a 3D mesh (.off, .obj, .stl) or a scene (its "
                                 "\"formation\" and \"robust\" keys are the defaults of --formation, --p, --m, "
                                 "--M, --axis)");
  auto* inner = app->add_option("--inner", state->inner, "shape bounds (section 8.6.1): the inner bound P- (with --outer)");
  auto* outer = app->add_option("--outer", state->outer, "shape bounds: the outer bound P+ (with --inner)");
  inner->needs(outer);
  outer->needs(inner);
  inner->excludes(object);
  outer->excludes(object);
  auto* formation =
      app->add_option("--formation", state->formation,
                      "the formation to keep: x1,y1,x2,y2,... (object frame); x1,y1,z1,... for a 3D object");
  auto* axis = app->add_option("--axis", state->axis,
                               "3D objects: the fixed axis the formation and the object may turn about: x, y, z or "
                               "ax,ay,az (default: the scene's, else z)");
  auto* pregrasps = app->add_option("--pregrasps", state->pregrasps,
                                    "instead of --formation: rate every cage of the object (squeeze, stretch or "
                                    "both; n fingers: squeeze) as a pregrasp, its representative as the formation (3D: about --axis)");
  pregrasps->check(CLI::IsMember({"squeeze", "stretch", "both"}));
  app->add_option("--fingers", state->fingers, "--pregrasps: the cages of this many fingers (default 2)")
      ->needs(pregrasps);
  app->add_option("--dispersion", state->dispersion, "--pregrasps: their dispersion (default: distance, or adj2)")
      ->needs(pregrasps);
  pregrasps->excludes(formation);
  pregrasps->excludes(inner);
  auto* p = app->add_option("--p", state->p, "the norm of the fingers' displacements: 1, 2 or inf")->capture_default_str();
  auto* m = app->add_option("--m", state->m, "convex pieces covering the unit circle (lower bound), >= 3")
                ->capture_default_str();
  auto* M = app->add_option("--M", state->M, "rotations of the upper bound, >= 3")->capture_default_str();
  app->add_option("--threads", state->threads, "threads for the node subproblems (same result)")->capture_default_str();
  app->add_option("--placement", state->placement,
                  "the grasp to rate: x1,y1,x2,y2,... (x1,y1,z1,... in 3D; default: the formation as placed)");
  app->add_option("--json", state->json, "write the result JSON here");
  app->add_flag("--crosscheck", state->crosscheck,
                "test every set with the independent OMPL checker: no escape while the deformation stays below "
                "tolerance (1 - eps), an escape found below tolerance (1 + eps); exit 1 on an escape below");
  app->add_option("--eps", state->check.eps, "--crosscheck: the relative margin")->capture_default_str();
  app->add_option("--time", state->check.time, "--crosscheck: budget per planner run in seconds")->capture_default_str();
  app->add_option("--seed", state->check.seed, "--crosscheck: random seed; --validate: the physics base seed")
      ->capture_default_str();
#ifdef CAGING_HAVE_VALIDATION
  add_kept_formation_validation(*app, state->physics, "the deformation below each tolerance");
#endif
  return {app, [state, p, m, M, axis]() {
            if (state->crosscheck) planners::validate_request(state->check);
            // OBJECT may be a scene: its object (shape bounds and MuJoCo bodies included) and
            // its formation settings, which the options override.
            std::optional<Scene> scene;
            if (state->inner.empty() && !state->object.empty() && state->pregrasps.empty()) {
              scene = load_kept_formation_scene(state->object, "robust");
              if (scene->finger_radius > 0.0)
                throw InputError(state->object + ": robust caging takes no finger radius (the scene has one)");
            }
            const SceneFormation from_scene = scene && scene->formation ? *scene->formation : SceneFormation{};
            const RobustSceneSettings scene_settings = robust_scene_settings(from_scene, state->object);
            RobustOptions options;
            options.norm = p->count() == 0 && scene_settings.norm ? *scene_settings.norm : parse_deformation_norm(state->p);
            options.m = m->count() == 0 && scene_settings.m ? *scene_settings.m : state->m;
            options.M = M->count() == 0 && scene_settings.M ? *scene_settings.M : state->M;
            options.threads = state->threads;
            if (!state->pregrasps.empty()) {
              if (state->crosscheck || !state->placement.empty())
                throw InputError("--pregrasps: not with --crosscheck or --placement");
#ifdef CAGING_HAVE_VALIDATION
              if (state->physics.validate) throw InputError("--pregrasps: not with --validate");
#endif
              if (state->object.empty()) throw InputError("--pregrasps: give OBJECT");
              Json j;
              j["object"] = state->object;
              j["p"] = to_string(options.norm);
              j["m"] = options.m;
              j["M"] = options.M;
              const std::string axis_text = axis->count() == 0 && from_scene.axis ? *from_scene.axis : state->axis;
              rate_pregrasps(state->object, state->pregrasps, state->fingers, state->dispersion, options, axis_text, j);
              write_json_if_asked(state->json, j);
              return 0;
            }
            if (state->formation.empty() && from_scene.points.empty())
              throw InputError("robust: give --formation (or --pregrasps, or a scene with a \"formation\")");
            if (state->object.empty() && state->inner.empty()) throw InputError("robust: give OBJECT or --inner and --outer");
            std::optional<ShapeBounds> bounds;
            Object object;
            if (scene) {
              bounds = scene->bounds;
              object = scene->object;
            } else {
              bounds = load_shape_bounds(state->inner, state->outer);
              object = bounds->inner;
            }
            // The formation's text for the parsers: the option's, or the scene's points.
            std::string formation_text = state->formation, formation_source = "--formation";
            if (formation_text.empty()) {
              for (const auto& point : from_scene.points)
                for (double c : point) {
                  if (!formation_text.empty()) formation_text += ',';  // piece by piece: GCC 12 -Wrestrict
                  formation_text += robust_exact_text(c);
                }
              formation_source = state->object + ": key 'formation'";
            }
            const std::string axis_text = axis->count() == 0 && from_scene.axis ? *from_scene.axis : state->axis;
            const std::string name = state->inner.empty() ? state->object : state->inner;
            const int dimension = object.dimension;
            Placement placement;
            if (dimension == 2) {
              if (!axis_text.empty()) throw InputError("--axis: for a 3D object only (" + name + " is 2D)");
              options.formation.points = parse_formation_points(formation_text, formation_source);
              placement = checked_placement(object, options.formation.points, state->placement, formation_source);
            } else {
              options.formation_3d.points = parse_formation_points_3d(formation_text, formation_source);
              options.formation_3d.set_axis(parse_axis(axis_text.empty() ? "z" : axis_text));
              placement = checked_placement(object, options.formation_3d.points, state->placement, formation_source);
            }
            const RobustCaging robust = bounds ? RobustCaging(*bounds, options) : RobustCaging(object, options);
            const RobustAnswer answer = robust.query(placement);
            print_result(robust.result());
            std::cout << "placement: deformation " << format_number(answer.deformation) << ", tolerance "
                      << format_number(answer.tolerance) << (answer.capped ? " (the cap: no escape below it)" : "")
                      << (answer.caged ? ", caged" : ", not caged");
            if (answer.solution_set) std::cout << " (set " << *answer.solution_set << ")";
            std::cout << "\n";
            if (answer.fingers_in_outer) std::cout << "  (a finger is inside the outer bound: not claimed caged)\n";
            Json j = robust_to_json(robust.result(), state->inner.empty() ? state->object : state->inner + " / " + state->outer,
                                    /*with_timing=*/false);
            j["query"] = robust_answer_to_json(placement, answer);
            int status = 0;
            if (state->crosscheck) {
              const planners::CrossCheckReport report =
                  crosscheck_robust(object, name, robust.result(), placement, answer, state->check);
              j["crosscheck"] = report.json;
              if (report.consistency_failures > 0) status = 1;  // an escape below a tolerance: an unsafe claim
            }
#ifdef CAGING_HAVE_VALIDATION
            if (state->physics.validate) {
              // The validation is told the setting and the claims, nothing of the roadmap; as
              // `caging validate`, the exit code does not depend on its verdicts (the table and
              // the JSON's summary carry them).
              j["validation"] = validate_kept_formation(robust_checked_setting(object, name, robust.result()), robust_claims(robust.result(), placement, answer),
                                                        state->physics, state->check.seed, "robust")
                                    .json;
            }
#endif
            write_json_if_asked(state->json, j);
            return status;
          }};
}

}  // namespace caging::cli
