// `caging combined`: combined squeezing and stretching caging (thesis
// chapter VII) of a 2D object: every cage held by keeping a dispersion in
// [lower, critical), and the answer for one placement.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "caging/io/kept_formation_scene.h"
#include "caging/io/combined_json.h"
#include "caging/io/scene.h"
#include "caging/io/placements.h"
#include "caging/planners/check_runs.h"
#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/support/error.h"
#include "cli_common.h"
#include "commands.h"
#ifdef CAGING_HAVE_VALIDATION
#include "physics_cli.h"
#endif

namespace caging::cli {
namespace {

std::string combined_format(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void print_combined(const CombinedResult& r) {
  const CombinedStats& st = r.stats;
  std::cout << "combined caging, dispersion " << r.dispersion;
  if (r.dispersion == "formation") std::cout << " (lambda " << combined_format(r.lambda) << ")";
  std::cout << ", lower bound " << combined_format(r.lower) << (r.squeezing ? " (none: squeezing)" : "") << ": "
            << r.solution_sets.size() << " solution set(s) (" << st.configuration_cells << " configuration cells, "
            << st.cell_subproblems + st.facet_subproblems << " subproblems";
  if (std::isfinite(st.cap)) std::cout << ", cap " << combined_format(st.cap);
  std::cout << ")\n";
  for (const auto& s : r.solution_sets) {
    std::cout << "  set " << s.id << ": critical " << combined_format(s.critical_value) << (s.capped ? " (cap)" : "")
              << ", min dispersion " << combined_format(s.min_dispersion) << ", quality " << combined_format(s.quality)
              << ", at";
    for (const auto& p : s.representative) std::cout << " (" << combined_format(p(0)) << ", " << combined_format(p(1)) << ")";
    std::cout << "\n";
  }
}

}  // namespace

Command add_combined_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "combined", "combined squeezing-stretching caging (2D): cages held by keeping a dispersion in [lower, critical)");
  struct State {
    std::string object;
    std::string formation;
    double lambda = 0.5;
    std::string dispersion;
    int fingers = 0;
    std::string lower = "0";
    int threads = 1;
    std::string placement;
    std::string json;
    std::string sweep;
    bool timing = false;
    bool crosscheck = false;
    planners::CrossCheckRequest check;
#ifdef CAGING_HAVE_VALIDATION
    KeptFormationValidation physics;
#endif
  };
  auto state = std::make_shared<State>();
  app->add_option("OBJECT", state->object,
                  "the object: a 2D polygon file, or a scene (its \"formation\" and \"combined\" keys are the "
                  "defaults of --formation, --lambda and --lower)")
      ->required();
  auto* formation = app->add_option("--formation", state->formation,
                                    "the formation p of the formation-fixing dispersion: x1,y1,x2,y2,... (object frame)");
  auto* lambda =
      app->add_option("--lambda", state->lambda, "the formation dispersion's blend, in (0, 1)")->capture_default_str();
  auto* dispersion = app->add_option("--dispersion", state->dispersion,
                                     "instead of --formation: a quadratic pair dispersion (adj2) with --fingers");
  auto* fingers = app->add_option("--fingers", state->fingers, "fingers of --dispersion");
  dispersion->excludes(formation);
  dispersion->needs(fingers);
  auto* lower = app->add_option("--lower", state->lower, "the lower bound of the dispersion (a number or -inf: squeezing)")
                    ->capture_default_str();
  app->add_option("--threads", state->threads, "threads for the subproblems (same result)")->capture_default_str();
  app->add_option("--placement", state->placement,
                  "a placement to query: x1,y1,x2,y2,... (default: the formation as placed)");
  app->add_option("--json", state->json, "write the result JSON here");
  app->add_option("--sweep", state->sweep,
                  "also the sets at each of these lower bounds: A1,A2,... (snapshots of section 7.4's sweep)");
  app->add_flag("--timing", state->timing, "include wall-clock seconds in the JSON");
  app->add_flag("--crosscheck", state->crosscheck,
                "test every set with the independent OMPL checker, the dispersion kept in [lower, c (1 - eps)): no "
                "escape may exist (exit 1 if one does); an escape is looked for at c (1 + eps)");
  app->add_option("--eps", state->check.eps, "--crosscheck: the relative margin")->capture_default_str();
  app->add_option("--time", state->check.time, "--crosscheck: budget per planner run in seconds")->capture_default_str();
  app->add_option("--seed", state->check.seed, "--crosscheck: random seed; --validate: the physics base seed")
      ->capture_default_str();
#ifdef CAGING_HAVE_VALIDATION
  add_kept_formation_validation(*app, state->physics, "the dispersion inside each interval");
#endif
  return {app, [state, lambda, lower]() {
            if (state->crosscheck) planners::validate_request(state->check);
            const Scene scene = load_kept_formation_scene(state->object, "combined");
            if (scene.bounds || scene.finger_radius > 0.0)
              throw InputError(state->object + ": combined caging takes an exact object (this one has shape bounds " +
                               "or a finger radius)");
            const Object& object = scene.object;
            if (object.dimension != 2) throw InputError(state->object + ": combined caging is 2D only");
            const SceneFormation from_scene = scene.formation.value_or(SceneFormation{});
            CombinedOptions options;
            // Where the formation comes from, for messages: the option or the scene's key.
            std::string formation_source = "--formation";
            if (!state->formation.empty()) {
              options.formation = parse_formation_points(state->formation, "--formation");
            } else if (state->dispersion.empty() && !from_scene.points.empty()) {
              for (const auto& p : from_scene.points) options.formation.emplace_back(p[0], p[1]);
              formation_source = state->object + ": key 'formation'";
            } else if (state->dispersion.empty()) {
              throw InputError("combined: give --formation or --dispersion");
            }
            const CombinedSceneSettings scene_settings = combined_scene_settings(from_scene, state->object);
            options.lambda = lambda->count() == 0 && scene_settings.lambda ? *scene_settings.lambda : state->lambda;
            options.dispersion = state->dispersion;
            options.fingers = state->fingers;
            const bool lower_from_scene = lower->count() == 0 && from_scene.lower;
            options.lower = parse_dispersion_floor(lower_from_scene ? *from_scene.lower : state->lower,
                                                   lower_from_scene ? "key 'combined.lower'" : "--lower");
            options.threads = state->threads;
            // The dispersion's own checks (lambda, a degenerate formation) come first.
            if (!options.formation.empty()) {
              try {
                (void)QuadraticDispersion::formation(options.formation, options.lambda);
              } catch (const InputError& e) {
                const std::string why = e.what();
                if (formation_source == "--formation" || why.rfind("--formation: ", 0) != 0) throw;
                throw InputError(formation_source + ": " + why.substr(std::string("--formation: ").size()));
              }
            }
            Placement placement;
            std::string what = "--placement";
            if (!state->placement.empty()) {
              placement = parse_placement(state->placement, 2, options.formation.empty() ? state->fingers
                                                                                        : static_cast<int>(options.formation.size()));
            } else if (!options.formation.empty()) {
              for (const auto& p : options.formation) placement.push_back(Eigen::VectorXd(p));
              what = formation_source;
            }
            // Before the roadmap: a placement with a finger inside the object is bad input.
            std::vector<Eigen::Vector2d> points;
            for (const auto& p : placement) points.emplace_back(p(0), p(1));
            check_fingers_outside(object, points, what);
            const CombinedCaging combined(object, options);
            print_combined(combined.result());
            Json j = combined_to_json(combined.result(), state->object, state->timing);
            if (!placement.empty()) {
              const CombinedAnswer a = combined.query(placement);
              std::cout << "placement: dispersion " << combined_format(a.dispersion);
              if (a.below_lower) std::cout << ", below the lower bound: not caged";
              else if (a.unreachable) std::cout << ", cannot reach the exits above the lower bound: caged up to the cap";
              else if (a.caged) std::cout << ", caged below " << combined_format(*a.critical_value) << (a.capped ? " (cap)" : "");
              else std::cout << ", not caged";
              if (a.solution_set) std::cout << " (set " << *a.solution_set << ")";
              std::cout << "\n";
              j["query"] = combined_answer_to_json(placement, a);
            }
            if (!state->sweep.empty()) {
              std::vector<double> lowers;
              std::stringstream ss(state->sweep);
              for (std::string item; std::getline(ss, item, ',');) lowers.push_back(parse_dispersion_floor(item, "--lower"));
              const auto snapshots = sweep_lower_bound(object, options, lowers);
              for (const auto& s : snapshots) {
                std::cout << "lower bound " << combined_format(s.lower) << ": " << s.solution_sets.size() << " set(s)";
                for (const auto& set : s.solution_sets) std::cout << " " << combined_format(set.critical_value);
                std::cout << "\n";
              }
              j["snapshots"] = combined_snapshots_to_json(snapshots);
            }
            int status = 0;
            if (state->crosscheck) {
              // The checker is told the setting and the claims, nothing of the roadmap.
              std::cout << "crosscheck (OMPL, the dispersion kept in [lower, each critical value)):\n";
              const planners::CrossCheckReport report = planners::crosscheck_cages(
                  combined_checked_setting(object, state->object, combined.result()),
                  combined_claims(combined.result()), state->check,
                  [](const std::string& line) { std::cout << line << "\n"; });
              j["crosscheck"] = report.json;
              if (report.consistency_failures > 0) status = 1;  // an escape below a critical value: unsafe
            }
#ifdef CAGING_HAVE_VALIDATION
            if (state->physics.validate) {
              // The validation is told the setting and the claims, nothing of the roadmap; as
              // `caging validate`, the exit code does not depend on its verdicts (the table and
              // the JSON's summary carry them).
              j["validation"] = validate_kept_formation(combined_checked_setting(object, state->object, combined.result()), combined_claims(combined.result()),
                                                        state->physics, state->check.seed, "combined")
                                    .json;
            }
#endif
            write_json_if_asked(state->json, j);
            return status;
          }};
}

}  // namespace caging::cli
