// `caging simulate`: physics perturbation trials (MuJoCo and/or Bullet) of a
// placement, or of the cages `caging cages` reports. The cages come from the
// roadmap here in the CLI; the validation library sees only the object, the
// placement, the mode and the critical value.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "caging/error.h"
#include "caging/result_json.h"
#include "caging/validation/validation.h"
#include "cli_common.h"
#include "commands.h"
#include "physics_cli.h"

namespace caging::cli {
namespace {

namespace val = caging::validation;

struct SimulateState {
  CageCommandOptions options;
  std::string placement;
  int cage = -1;
  std::string engine = "both";
  int trials = 200;
  double seconds = 2.0;
  double margin = 0.05;
  std::uint64_t seed = 1;
  bool exceed = false;
  bool control = false;
  double exceed_factor = 1.75;
  double finger_radius = 0.0;
  double timestep = 0.001;
  std::string json;
  std::string save_mjcf;
};

struct Target {
  int id = -1;  // solution set id, -1 for a --placement
  val::CageSpec spec;
};

Json setup_json(const val::ProtocolSetup& s, const val::ProtocolOptions& o) {
  return Json{{"finger_radius", s.finger_radius},   {"clearance", s.clearance},
              {"start_distance", s.start_distance}, {"bound", s.bound},
              {"far_distance", s.far_distance},     {"escape_radius", s.escape_radius},
              {"circumradius", s.circumradius},     {"gravity", s.gravity},
              {"pieces", s.pieces},                 {"bullet_margin", s.bullet_margin},
              {"seconds", o.seconds},               {"timestep", s.timestep},
              {"margin", s.margin},                 {"margin_reduced", s.margin_reduced}};
}

// n fingers: the setup's formation numbers and what the commanded formations reached.
void add_formation_json(Json& j, const val::ProtocolSetup& s) {
  if (s.fingers == 2 && s.dispersion == "distance") return;
  j["fingers"] = s.fingers;
  j["dispersion"] = s.dispersion;
  j["formation_radius"] = s.formation_radius;
  j["control_paths"] = s.control_paths;
}

Json engine_json(const val::EngineResult& r, const val::ProtocolOptions& o) {
  Json j{{"engine", val::to_string(r.engine)},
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

Json placement_json(const std::vector<Eigen::VectorXd>& p) {
  Json a = Json::array();
  for (const auto& f : p) {
    Json q = Json::array();
    for (Eigen::Index k = 0; k < f.size(); ++k) q.push_back(f[k]);
    a.push_back(q);
  }
  return a;
}

// One protocol run (within tolerance or exceeded) of one target on the engines.
Json run_protocol(const Object& object, const Target& target, const SimulateState& st, bool exceed,
                  std::vector<std::string>& table, const std::string& label) {
  const val::ProtocolOptions o = protocol_options(st, exceed);
  std::unique_ptr<val::Validation> v;
  try {
    v = std::make_unique<val::Validation>(object, target.spec, o);
  } catch (const val::UntestableCage&) {
    throw;
  } catch (const std::invalid_argument& e) {
    throw InputError(object.source + ": " + label + ": " + e.what());
  }
  const int ompl_paths = exceed ? add_ompl_control_paths(*v, object, target.spec) : 0;
  if (!st.save_mjcf.empty() && !exceed) {
    std::string path = st.save_mjcf;
    if (target.id >= 0 && st.cage < 0) {
      const auto dot = path.rfind('.');
      const std::string suffix = "_cage" + std::to_string(target.id);
      path = dot == std::string::npos ? path + suffix : path.substr(0, dot) + suffix + path.substr(dot);
    }
    write_file_atomically(path, v->mjcf());
  }
  Json engines = Json::object();
  for (val::Engine e : engines_for(st.engine)) {
    const val::EngineResult r = v->run(e);
    engines[val::to_string(e)] = engine_json(r, o);
    char line[512];
    std::snprintf(line, sizeof line, "%-8s %-8s %-8s %10.6g %-9s %7d %8d %8d %12.3g %10.3g %9.1f", label.c_str(),
                  val::to_string(target.spec.mode), val::to_string(e), target.spec.critical_value,
                  exceed ? "exceeded" : "within", r.trials, r.escapes, r.invalid, r.max_penetration,
                  v->setup().finger_radius, r.trials_per_second);
    table.push_back(line);
  }
  Json out = engines.size() == 1 ? Json(engines.begin().value()) : Json{{"engines", engines}};
  out["setup"] = setup_json(v->setup(), o);
  if (ompl_paths > 0) out["ompl_control_paths"] = ompl_paths;
  add_formation_json(out["setup"], v->setup());
  return out;
}

}  // namespace

Command add_simulate_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "simulate", "physics perturbation trials (MuJoCo, Bullet) of a placement (--placement) or of one cage (--cage); "
      "`caging validate` runs every cage");
  auto st = std::make_shared<SimulateState>();
  add_cage_options(*app, st->options, /*object_required=*/true, /*disc_fingers=*/false);
  auto* placement = app->add_option("--placement", st->placement,
                                    "x1,y1[,z1],x2,y2[,z2]; without it, the cages of `caging cages`");
  auto* cage = app->add_option("--cage", st->cage, "validate only this solution set id of `caging cages`");
  placement->excludes(cage);
  add_shared_physics_options(*app, *st);
  app->add_option("--trials", st->trials, "trials per engine (and per cage)")->check(CLI::Range(1, 1000000))->capture_default_str();
  app->add_option("--margin", st->margin, "tolerance margin m: squeeze below c(1-m), stretch above c(1+m)")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  app->add_flag("--exceed", st->exceed, "run only the control: the tolerance exceeded (must show escapes)");
  app->add_flag("--control", st->control, "run both: within tolerance and the exceeded control");
  app->add_option("--json", st->json, "write the result JSON here");
  app->add_option("--save-mjcf", st->save_mjcf, "write the MuJoCo scene (MJCF) here (per cage: FILE_cageID.xml)");
  return {app, [st]() {
            const Scene scene = load_scene_for(st->options);
            if (scene.ghost_fingers > 0)
              throw InputError("simulate: physics validation does not model ghost fingers (they would collide)");
            const int dim = scene.object.dimension;
            // Two fingers with the distance: the two-finger roadmaps and
            // protocol; otherwise the n-finger roadmap (squeezing) and the
            // n-finger protocol on the scene's dispersion and constraints.
            const bool two = two_finger_scene(scene);
            std::unique_ptr<TwoFingerCaging> two_caging;
            std::unique_ptr<CagingRun> many_caging;
            if (two) two_caging = std::make_unique<TwoFingerCaging>(scene.object, cage_options_for(st->options, scene));
            else many_caging = std::make_unique<CagingRun>(scene, st->options);
            const CageResult& result = two ? two_caging->result() : many_caging->result();
            const val::CageSpec formation = formation_spec(scene);
            auto spec_of = [&](val::Mode mode, double critical, const Placement& p) {
              val::CageSpec spec = formation;
              spec.mode = mode;
              spec.critical_value = critical;
              spec.placement = p;
              return spec;
            };
            if (!two) std::printf("%s\n", formation_label(scene).c_str());
            std::vector<Target> targets;
            if (!st->placement.empty()) {
              const Placement p = parse_placement(st->placement, dim, scene.fingers);
              // Throws InputError for a finger inside the object.
              const auto a = two ? two_caging->query(p) : many_caging->query(p);
              const auto& opts = cage_options_for(st->options, scene);
              if (a.squeeze.caged && opts.squeeze)
                targets.push_back({-1, spec_of(val::Mode::kSqueeze, *a.squeeze.critical_value, p)});
              if (a.stretch.caged && opts.stretch)
                targets.push_back({-1, spec_of(val::Mode::kStretch, *a.stretch.critical_value, p)});
              if (targets.empty()) throw InputError("simulate: the placement is not caged (in the requested mode)");
            } else {
              for (const auto& s : result.solution_sets) {
                if (st->cage >= 0 && s.id != st->cage) continue;
                targets.push_back({s.id, spec_of(s.mode == CageMode::kSqueeze ? val::Mode::kSqueeze : val::Mode::kStretch,
                                                 s.critical_value, s.representative)});
              }
              if (st->cage >= 0 && targets.empty())
                throw InputError("--cage: no solution set " + std::to_string(st->cage) + " (" +
                                 std::to_string(result.solution_sets.size()) + " sets)");
              if (targets.empty()) std::cout << "no cages to validate\n";
            }
            std::vector<std::string> table;
            std::printf("seed %llu, %d trials of %g s per engine, margin %g\n",
                        static_cast<unsigned long long>(st->seed), st->trials, st->seconds, st->margin);
            Json cages = Json::array();
            for (const auto& t : targets) {
              const std::string label = t.id >= 0 ? "cage " + std::to_string(t.id) : "placed";
              Json entry{{"id", t.id >= 0 ? Json(t.id) : Json(nullptr)},
                         {"mode", val::to_string(t.spec.mode)},
                         {"critical_value", t.spec.critical_value},
                         {"placement", placement_json(t.spec.placement)}};
              try {
                if (!st->exceed) entry["within"] = run_protocol(scene.object, t, *st, false, table, label);
                if (st->exceed || st->control)
                  entry["exceeded"] = run_protocol(scene.object, t, *st, true, table, label);
              } catch (const val::UntestableCage& e) {
                // No real finger fits the cage's quality band: say so, never a silent skip.
                if (targets.size() == 1 && (st->cage >= 0 || !st->placement.empty())) throw InputError(e.what());
                entry["untestable"] = e.what();
                char line[640];
                std::snprintf(line, sizeof line, "%-8s %-8s %-8s %10.6g untestable: %s", label.c_str(),
                              val::to_string(t.spec.mode), "-", t.spec.critical_value, e.what());
                table.push_back(line);
              } catch (const InputError& e) {
                // A single placement or --cage that cannot be validated is bad
                // input; in the all-cages run the cage is skipped and reported
                // (e.g. a quality below the margin: c (1 - m) under the grasp).
                if (targets.size() == 1 && (st->cage >= 0 || !st->placement.empty())) throw;
                entry["skipped"] = e.what();
                char line[512];
                std::snprintf(line, sizeof line, "%-8s %-8s %-8s %10.6g skipped: %s", label.c_str(),
                              val::to_string(t.spec.mode), "-", t.spec.critical_value,
                              e.what());
                table.push_back(line);
              }
              cages.push_back(entry);
            }
            std::printf("%-8s %-8s %-8s %10s %-9s %7s %8s %8s %12s %10s %9s\n", "cage", "mode", "engine", "critical",
                        "tolerance", "trials", "escapes", "invalid", "max_pen", "radius", "trials/s");
            for (const auto& line : table) std::printf("%s\n", line.c_str());
            if (!st->json.empty()) {
              Json out;
              const bool single =
                  targets.size() == 1 && (st->cage >= 0 || !st->placement.empty()) && !st->control;
              if (single) {
                // DESIGN.md's shape for one run: {"engine": ...} or {"engines": {...}}, plus the cage.
                out = cages[0][st->exceed ? "exceeded" : "within"];
                out["mode"] = cages[0]["mode"];
                out["critical_value"] = cages[0]["critical_value"];
                out["placement"] = cages[0]["placement"];
                if (targets[0].id >= 0) out["cage"] = targets[0].id;
              } else {
                out = Json{{"object", scene.object_path}, {"seed", st->seed}, {"cages", cages}};
              }
              write_file_atomically(st->json, dump_json(out));
            }
            return 0;
          }};
}

}  // namespace caging::cli
