// `caging validate`: the physics protocol (MuJoCo and Bullet) on every cage
// `caging cages` reports: per cage and engine, the trials within tolerance,
// the exceeded control, invalid trials and the deepest penetration. The cages
// come from the roadmap here in the CLI; the validation library sees only the
// object, the placement, the mode and the critical value.
#include <algorithm>
#include <cstdio>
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

struct ValidateState {
  CageCommandOptions options;
  int cage = -1;
  std::string engine = "both";
  int trials = 200;
  double seconds = 2.0;
  double margin = 0.05;
  std::uint64_t seed = 1;
  bool no_control = false;
  double exceed_factor = 1.75;
  double finger_radius = 0.0;
  double timestep = 0.001;
  std::string json;
};

Json engine_json(const val::EngineResult& r) {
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
    if (t.invalid) invalid.push_back(Json{{"trial", t.trial}, {"failure", t.failure}});
    else if (t.escaped) escaped.push_back(t.trial);
  }
  j["escaped_trials"] = escaped;
  if (!invalid.empty()) j["invalid_trials"] = invalid;
  j["control_paths_followed"] = paths;
  add_formation_trials_json(j, r);
  return j;
}

// Trials whose verdict (escaped / held / invalid) differs between two engines.
int verdict_differences(const val::EngineResult& a, const val::EngineResult& b) {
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
  std::vector<val::EngineResult> engines;
  val::ProtocolSetup setup;
  int differ = 0;
  int ompl_paths = 0;  ///< control paths from the OMPL checker (the own search found none)
};

ModeRun run_mode(const Object& object, const val::CageSpec& spec, const ValidateState& st, bool exceed) {
  val::Validation v(object, spec, protocol_options(st, exceed));
  ModeRun out;
  out.ompl_paths = exceed ? add_ompl_control_paths(v, object, spec) : 0;
  out.setup = v.setup();
  for (val::Engine e : engines_for(st.engine)) out.engines.push_back(v.run(e));
  if (out.engines.size() == 2) out.differ = verdict_differences(out.engines[0], out.engines[1]);
  return out;
}

Json mode_json(const ModeRun& m) {
  Json engines = Json::object();
  for (const auto& r : m.engines) engines[val::to_string(r.engine)] = engine_json(r);
  const auto& s = m.setup;
  Json j{{"engines", engines},
         {"setup",
          Json{{"finger_radius", s.finger_radius},
               {"margin", s.margin},
               {"margin_reduced", s.margin_reduced},
               {"start_distance", s.start_distance},
               {"bound", s.bound},
               {"far_distance", s.far_distance},
               {"escape_radius", s.escape_radius},
               {"timestep", s.timestep},
               {"pieces", s.pieces}}}};
  if (s.fingers != 2 || s.dispersion != "distance") {
    j["setup"]["fingers"] = s.fingers;
    j["setup"]["dispersion"] = s.dispersion;
    j["setup"]["formation_radius"] = s.formation_radius;
    j["setup"]["control_paths"] = s.control_paths;
  }
  if (m.engines.size() == 2) j["verdicts_differ"] = m.differ;
  if (m.ompl_paths > 0) j["ompl_control_paths"] = m.ompl_paths;
  return j;
}

}  // namespace

Command add_validate_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "validate",
      "physics validation (MuJoCo and Bullet) of every cage `caging cages` reports: shaking within the tolerance "
      "must never free the object, the exceeded control should");
  auto st = std::make_shared<ValidateState>();
  add_cage_options(*app, st->options, /*object_required=*/true, /*disc_fingers=*/false);
  app->add_option("--cage", st->cage, "validate only this solution set id");
  add_shared_physics_options(*app, *st);
  app->add_option("--trials", st->trials, "trials per cage, per engine and per experiment")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app->add_option("--margin", st->margin,
                  "tolerance margin m: squeeze below c(1-m), stretch above c(1+m) (thin cages: quality / 2c)")
      ->check(CLI::Range(0.0, 0.9))
      ->capture_default_str();
  app->add_flag("--no-control", st->no_control, "skip the exceeded control");
  app->add_option("--json", st->json, "write the result JSON here");
  return {app, [st]() {
            const Scene scene = load_scene_for(st->options);
            if (scene.ghost_fingers > 0)
              throw InputError("validate: physics validation does not model ghost fingers (they would collide)");
            // Two fingers with the distance: the two-finger roadmaps and
            // protocol; otherwise the n-finger roadmap (squeezing) and the
            // n-finger protocol on the scene's dispersion and constraints.
            const bool two = two_finger_scene(scene);
            std::unique_ptr<TwoFingerCaging> two_caging;
            std::unique_ptr<CagingRun> many_caging;
            if (two) two_caging = std::make_unique<TwoFingerCaging>(scene.object, cage_options_for(st->options, scene));
            else many_caging = std::make_unique<CagingRun>(scene, st->options);
            const val::CageSpec formation = formation_spec(scene);
            const auto& sets = two ? two_caging->result().solution_sets : many_caging->result().solution_sets;
            if (st->cage >= 0 && std::none_of(sets.begin(), sets.end(), [&](const auto& s) { return s.id == st->cage; }))
              throw InputError("--cage: no solution set " + std::to_string(st->cage) + " (" +
                               std::to_string(sets.size()) + " sets)");
            std::printf("%s: %zu cages; seed %llu, %d trials of %g s per cage, engine and experiment, margin %g\n",
                        scene.object_path.c_str(), sets.size(), static_cast<unsigned long long>(st->seed), st->trials,
                        st->seconds, st->margin);
            if (!two) {
              std::printf("%s\n", formation_label(scene).c_str());
              for (const auto& note : many_caging->notes()) std::printf("%s\n", note.c_str());
            }
            std::printf("%-5s %-7s %10s %-7s %6s %7s %8s %7s %10s %9s %7s %6s\n", "cage", "mode", "critical",
                        "engine", "trials", "esc_tol", "esc_exc", "invalid", "pen/r", "radius", "margin", "differ");
            Json cages = Json::array();
            int tested = 0, untestable = 0, within_escapes = 0, control_cages = 0, control_escaping = 0;
            int invalid_total = 0, differ_within = 0, differ_exceeded = 0;
            for (const auto& s : sets) {
              if (st->cage >= 0 && s.id != st->cage) continue;
              val::CageSpec spec = formation;
              spec.mode = s.mode == CageMode::kSqueeze ? val::Mode::kSqueeze : val::Mode::kStretch;
              spec.critical_value = s.critical_value;
              spec.placement = s.representative;
              Json entry{{"id", s.id},
                         {"mode", val::to_string(spec.mode)},
                         {"critical_value", s.critical_value},
                         {"quality", s.quality}};
              try {
                const ModeRun within = run_mode(scene.object, spec, *st, false);
                ModeRun exceeded;
                if (!st->no_control) exceeded = run_mode(scene.object, spec, *st, true);
                ++tested;
                entry["within"] = mode_json(within);
                if (!st->no_control) entry["exceeded"] = mode_json(exceeded);
                differ_within += within.differ;
                differ_exceeded += exceeded.differ;
                bool any_control_escape = false;
                for (std::size_t k = 0; k < within.engines.size(); ++k) {
                  const auto& w = within.engines[k];
                  const val::EngineResult* x = st->no_control ? nullptr : &exceeded.engines[k];
                  within_escapes += w.escapes;
                  invalid_total += w.invalid + (x ? x->invalid : 0);
                  if (x && x->escapes > 0) any_control_escape = true;
                  char inv[32], exc[16];
                  std::snprintf(inv, sizeof inv, "%d+%d", w.invalid, x ? x->invalid : 0);
                  if (x) std::snprintf(exc, sizeof exc, "%d", x->escapes);
                  else std::snprintf(exc, sizeof exc, "-");
                  std::printf("%-5d %-7s %10.6g %-7s %6d %7d %8s %7s %10.2f %9.3g %7.3g %6s\n", s.id,
                              val::to_string(spec.mode), s.critical_value, val::to_string(w.engine), w.trials,
                              w.escapes, exc, inv,
                              std::max(w.max_penetration / within.setup.finger_radius,
                                       x ? x->max_penetration / exceeded.setup.finger_radius : 0.0),
                              within.setup.finger_radius, within.setup.margin,
                              within.engines.size() == 2 ? (std::to_string(within.differ) + "+" +
                                                            std::to_string(exceeded.differ)).c_str()
                                                         : "-");
                }
                if (!st->no_control) {
                  ++control_cages;
                  control_escaping += any_control_escape;
                }
              } catch (const val::UntestableCage& e) {
                ++untestable;
                entry["untestable"] = e.what();
                std::printf("%-5d %-7s %10.6g untestable: %s\n", s.id, val::to_string(spec.mode), s.critical_value,
                            e.what());
              } catch (const std::invalid_argument& e) {
                throw InputError(scene.object_path + ": cage " + std::to_string(s.id) + ": " + e.what());
              }
              std::fflush(stdout);
              cages.push_back(entry);
            }
            std::printf(
                "summary: %d cages run, %d untestable; escapes within tolerance: %d; exceeded control escaped in %d "
                "of %d cages; invalid trials: %d; trials whose verdict differs between engines: %d within, %d "
                "exceeded\n",
                tested, untestable, within_escapes, control_escaping, control_cages, invalid_total, differ_within,
                differ_exceeded);
            if (!st->json.empty()) {
              Json out{{"object", scene.object_path},
                       {"seed", st->seed},
                       {"trials", st->trials},
                       {"seconds", st->seconds},
                       {"margin", st->margin},
                       {"timestep", st->timestep},
                       {"cages", cages},
                       {"summary",
                        Json{{"cages_run", tested},
                             {"untestable", untestable},
                             {"escapes_within_tolerance", within_escapes},
                             {"control_cages", control_cages},
                             {"control_cages_escaping", control_escaping},
                             {"invalid_trials", invalid_total},
                             {"verdicts_differ_within", differ_within},
                             {"verdicts_differ_exceeded", differ_exceeded}}}};
              if (!two) {
                out["fingers"] = scene.fingers;
                out["dispersion"] = scene.dispersion;
                Json constraints = Json::array();
                for (const auto& c : formation.constraints) constraints.push_back(to_string(c));
                out["constraints"] = constraints;
              }
              write_file_atomically(st->json, dump_json(out));
            }
            return 0;
          }};
}

}  // namespace caging::cli
