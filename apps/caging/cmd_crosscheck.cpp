#include <cmath>
// `caging crosscheck`: every cage the roadmap reports, tested by the
// independent OMPL checker (consistency below / tightness beyond the critical value).
#include <cstdio>
#include <iostream>
#include <memory>

#include "caging/cages.h"
#include "caging/cancellation.h"
#include "caging/dispersion.h"
#include "caging/error.h"
#include "caging/planners/escape.h"
#include "caging/result_json.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_crosscheck_command(CLI::App& root) {
  auto* app = root.add_subcommand("crosscheck", "OMPL consistency / tightness check of every reported cage");
  struct State {
    CageCommandOptions cage;
    double eps = 0.02;
    double time = 0.5;  // measured: 96% of the canonical cages tight, the whole set in 5 min
    std::uint32_t seed = 1;
    int perturbed = 2;
    int tightness_runs = 3;
    std::string planner = "RRTConnect";
    std::string json;
  };
  auto s = std::make_shared<State>();
  add_cage_options(*app, s->cage, /*object_required=*/true);
  app->add_option("--eps", s->eps, "relative margin: consistency at c(1-eps), tightness at c(1+eps) (squeeze)")
      ->capture_default_str();
  app->add_option("--time", s->time, "budget per planner run in seconds")->capture_default_str();
  app->add_option("--seed", s->seed, "random seed")->capture_default_str();
  app->add_option("--perturbed", s->perturbed, "perturbed placements of each set tried besides the representative")
      ->capture_default_str();
  app->add_option("--tightness-runs", s->tightness_runs, "tightness attempts (fresh seeds) before a cage counts as not tight")
      ->capture_default_str();
  app->add_option("--planner", s->planner, "RRTConnect, RRT, RRTstar, BITstar or PRM")->capture_default_str();
  app->add_option("--json", s->json, "write the verdicts JSON here");
  return {app, [s]() {
            if (!(s->eps > 0.0 && s->eps < 1.0)) throw InputError("--eps: must be in (0, 1)");
            if (!(s->time > 0.0) || s->time > 1e6) throw InputError("--time: must be a positive number of seconds");
            if (s->perturbed < 0 || s->perturbed > 100) throw InputError("--perturbed: must be in [0, 100]");
            if (s->tightness_runs < 1 || s->tightness_runs > 100)
              throw InputError("--tightness-runs: must be in [1, 100]");
            const Scene scene = load_scene_for(s->cage);
            const CagingRun run(scene, s->cage);
            for (const auto& line : run.notes()) std::fprintf(stderr, "%s\n", line.c_str());
            const CageResult& result = run.result();

            // The checker gets the object, the dispersion function and the
            // constraints; nothing of the roadmap but the claims it checks.
            planners::WorkspaceOptions ws;
            ws.box_half_width = s->cage.box;
            const bool two_finger_distance = scene.fingers == 2 && scene.dispersion == "distance";
            const planners::Dispersion dispersion =
                two_finger_distance ? planners::distance_dispersion()
                                    : planners::library_dispersion(std::shared_ptr<const Dispersion>(
                                          make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params)));
            std::vector<planners::MaxDistance> constraints;
            for (const DistanceConstraint& c : scene.max_distances) constraints.push_back({c.i, c.j, c.distance});
            // The user's exact constraints (a cage holds with all of them on,
            // toggleable ones included); mindist exactly, not by pieces.
            std::vector<planners::MinDistance> min_distances;
            for (const FingerConstraint& c : scene.constraints) {
              if (c.kind == FingerConstraint::Kind::kMaxDist) constraints.push_back({c.i, c.j, c.distance});
              if (c.kind == FingerConstraint::Kind::kMinDist) min_distances.push_back({c.i, c.j, c.distance});
              if (c.kind == FingerConstraint::Kind::kBetween)
                throw InputError("--constraint " + to_string(c) +
                                 ": the escape checker does not support between constraints (its sampler cannot "
                                 "satisfy an equality)");
            }
            // Ghost fingers (after the real ones) skip collisions and the escape test.
            const int all = scene.fingers + scene.ghost_fingers;
            const planners::EscapeProblem squeeze(scene.object, all, dispersion, planners::LevelMode::kSqueeze, ws,
                                                  constraints, min_distances, scene.ghost_fingers);
            const planners::EscapeProblem stretch(scene.object, all, dispersion, planners::LevelMode::kStretch, ws,
                                                  constraints, min_distances, scene.ghost_fingers);
            planners::CrossCheckOptions options;
            options.escape.planner = s->planner;
            options.escape.time_limit = s->time;
            options.escape.seed = s->seed;
            options.eps = s->eps;
            options.perturbed = s->perturbed;
            options.tightness_runs = s->tightness_runs;

            std::printf("%-5s %-8s %14s %13s %13s %9s\n", "cage", "mode", "critical", "consistency", "tightness",
                        "seconds");
            Json cages = Json::array();
            int fails = 0, tight = 0;
            for (const SolutionSet& set : result.solution_sets) {
              throw_if_cancelled();
              if (!std::isfinite(set.critical_value)) {
                std::printf("%-5d %-8s %14s %13s %13s %9s\n", set.id, "squeeze", "unbounded", "skipped", "skipped", "-");
                continue;  // no level to check: no escape at any dispersion is claimed
              }
              planners::CageClaim claim;
              claim.id = set.id;
              claim.mode = set.mode == CageMode::kSqueeze ? planners::LevelMode::kSqueeze : planners::LevelMode::kStretch;
              claim.critical_value = set.critical_value;
              claim.representative = set.representative;
              const planners::CageCheck c =
                  planners::crosscheck_cage(claim.mode == planners::LevelMode::kSqueeze ? squeeze : stretch, claim, options);
              std::printf("%-5d %-8s %14.6g %13s %13s %9.2f\n", c.id, planners::to_string(c.mode), c.critical_value,
                          planners::to_string(c.consistency), planners::to_string(c.tightness), c.seconds);
              fails += c.consistency == planners::Verdict::kFail;
              tight += c.tightness == planners::Verdict::kPass;
              Json j;
              j["id"] = c.id;
              j["mode"] = planners::to_string(c.mode);
              j["critical_value"] = c.critical_value;
              j["consistency"] = planners::to_string(c.consistency);
              j["tightness"] = planners::to_string(c.tightness);
              j["consistency_level"] = c.consistency_level;
              j["tightness_level"] = c.tightness_level;
              j["consistency_runs"] = c.consistency_runs;
              j["tightness_runs"] = c.tightness_runs;
              j["seconds"] = c.seconds;
              if (!c.counterexample.empty()) {
                Json path = Json::array();
                for (const auto& x : c.counterexample) path.push_back(placement_to_json(x));
                j["counterexample"] = path;  // a regression case: an escape below the claimed critical value
              }
              if (!c.detail.empty()) j["detail"] = c.detail;
              cages.push_back(j);
            }
            const std::size_t n = result.solution_sets.size();
            std::printf("%zu cages: %d consistency failures, %d of %zu tight at eps %.3g (planner %s, seed %u)\n", n,
                        fails, tight, n, s->eps, s->planner.c_str(), s->seed);
            if (!s->json.empty()) {
              Json j;
              j["object"] = scene.object_path;
              j["eps"] = s->eps;
              j["planner"] = s->planner;
              j["fingers"] = scene.fingers;
              j["dispersion"] = scene.dispersion;
              j["seed"] = s->seed;
              j["time_per_run"] = s->time;
              j["cages"] = cages;
              write_file_atomically(s->json, dump_json(j));
            }
            // A consistency failure is a bug in the library (an unsafe cage).
            return fails > 0 ? 1 : 0;
          }};
}

}  // namespace caging::cli
