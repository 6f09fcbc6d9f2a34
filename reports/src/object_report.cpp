// One object's part of the report: cross-check, physics, pictures.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include "caging/support/error.h"
#include "caging/planners/escape.h"
#include "caging/reports/finger_regions.h"
#include "caging/reports/plot_2d.h"
#include "caging/reports/report.h"
#include "caging/reports/scene_views.h"
#include "report_parts.h"
#include "caging/validation/hole_cage.h"
#include "caging/validation/validation.h"

namespace caging::reports {
namespace {

namespace val = caging::validation;
using detail::four_digits;
using Writer = detail::ImageWriter;
using Clock = std::chrono::steady_clock;
using detail::bounding_ball;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Json engine_json(const val::EngineResult& r, bool exceeded) {
  Json j{{"trials", r.trials}, {"escapes", r.escapes}, {"invalid", r.invalid}, {"max_penetration", r.max_penetration}};
  if (exceeded) {
    int paths = 0;
    for (const auto& t : r.per_trial) paths += t.control_path;
    j["control_paths"] = paths;
  }
  return j;
}

// The physics settings of the report, for every protocol it runs.
val::ProtocolOptions protocol_options(const ReportOptions& options) {
  val::ProtocolOptions po;
  po.trials = options.trials;
  po.seconds = options.seconds;
  po.margin = options.margin;
  po.seed = options.seed;
  po.exceed_factor = options.exceed_factor;
  return po;
}

std::string set_caption(const SolutionSet& s) {
  return "set " + std::to_string(s.id) + " (" + to_string(s.mode) + "): critical " + four_digits(s.critical_value) +
         ", quality " + four_digits(s.quality);
}

}  // namespace

ObjectReport build_object_report(const Scene& scene, const CageResult& cages, const CageOptions& cage_options,
                                 double cage_seconds, const std::string& name, const std::string& dir,
                                 const ReportOptions& options, Progress& progress, int progress_index) {
  ObjectReport rep;
  Json& d = rep.data;
  const Object& object = scene.object;
  const auto t_object = Clock::now();
  d["name"] = name;
  d["object"] = scene.object_path;
  d["dimension"] = object.dimension;
  d["vertices"] = object.vertex_count();
  d["fingers"] = cages.fingers;
  d["dispersion"] = cages.dispersion;
  d["modes"] = Json{{"squeeze", cage_options.squeeze}, {"stretch", cage_options.stretch}};
  d["stats"] = Json{{"workspace_cells", cages.stats.workspace_cells},
                    {"workspace_cells_fine", cages.stats.workspace_cells_fine},
                    {"configuration_cells", cages.stats.configuration_cells},
                    {"roadmap_vertices", cages.stats.roadmap_vertices},
                    {"subproblems", cages.stats.subproblems},
                    {"numerical_failures", cages.stats.numerical_failures}};
  rep.timings["cages"] = cage_seconds;
  Json notes = Json::array();
  for (const auto& n : object.notes) notes.push_back(n);
  // Caged between conservative bounds (a repaired scan, a dense mesh or contour): which, how large, how far.
  if (!scene.simplification.empty()) notes.push_back(scene.simplification);
  const bool two_distance = cages.fingers == 2 && cages.dispersion == "distance";
  if (!two_distance)
    notes.push_back("cross-check and physics validation not run: they cover two fingers with the distance dispersion");

  // The sets that get the cross-check and the physics: the first N of each mode.
  std::vector<const SolutionSet*> checked;
  {
    int squeeze = 0, stretch = 0;
    for (const auto& s : cages.solution_sets)
      if ((s.mode == CageMode::kSqueeze ? squeeze : stretch)++ < options.checked_sets) checked.push_back(&s);
  }
  auto say = [&](const std::string& what) { progress.update(progress_index, name + ": " + what); };

  // OMPL cross-check.
  std::map<int, planners::CageCheck> checks;
  std::map<int, std::string> check_errors;
  const auto t_check = Clock::now();
  if (options.crosscheck && two_distance && !checked.empty()) {
    planners::WorkspaceOptions ws;
    ws.box_half_width = cage_options.decomposition.box_half_width;
    std::optional<planners::EscapeProblem> problems[2];
    planners::CrossCheckOptions co;
    co.escape.time_limit = options.crosscheck_time;
    co.escape.max_iterations = options.crosscheck_iterations;
    co.escape.seed = options.seed;
    co.eps = options.crosscheck_eps;
    co.perturbed = options.crosscheck_perturbed;
    for (std::size_t k = 0; k < checked.size(); ++k) {
      const SolutionSet& s = *checked[k];
      say("cross-check set " + std::to_string(s.id) + " (" + std::to_string(k + 1) + "/" +
          std::to_string(checked.size()) + ")");
      const int m = s.mode == CageMode::kSqueeze ? 0 : 1;
      if (!problems[m])
        problems[m].emplace(object, 2, planners::distance_dispersion(),
                            m == 0 ? planners::LevelMode::kSqueeze : planners::LevelMode::kStretch, ws);
      planners::CageClaim claim;
      claim.id = s.id;
      claim.mode = m == 0 ? planners::LevelMode::kSqueeze : planners::LevelMode::kStretch;
      claim.critical_value = s.critical_value;
      claim.representative = s.representative;
      try {
        checks.emplace(s.id, planners::crosscheck_cage(*problems[m], claim, co));
      } catch (const InputError& e) {
        check_errors[s.id] = e.what();
      }
    }
  }
  rep.timings["crosscheck"] = since(t_check);

  // Physics validation, and snapshots of the first set that runs.
  Json snapshots = Json::array();
  Writer snap{dir, snapshots};
  std::map<int, Json> physics;
  const auto t_physics = Clock::now();
  std::vector<val::Engine> engines;
  if (options.mujoco) engines.push_back(val::Engine::kMuJoCo);
  if (options.bullet) engines.push_back(val::Engine::kBullet);
  double snapshot_seconds = 0.0;
  bool shot_within = false, shot_escape = false;
  if (options.physics && two_distance && !engines.empty()) {
    for (std::size_t k = 0; k < checked.size(); ++k) {
      const SolutionSet& s = *checked[k];
      say("physics set " + std::to_string(s.id) + " (" + std::to_string(k + 1) + "/" + std::to_string(checked.size()) +
          ")");
      val::CageSpec spec{s.mode == CageMode::kSqueeze ? val::Mode::kSqueeze : val::Mode::kStretch, s.critical_value,
                         s.representative};
      val::ProtocolOptions po = protocol_options(options);
      Json p;
      try {
        const val::Validation within(object, spec, po);
        po.exceed = true;
        const val::Validation exceeded(object, spec, po);
        p["finger_radius"] = within.setup().finger_radius;
        int escaped_trial = -1;
        for (const bool exceed : {false, true}) {
          const val::Validation& v = exceed ? exceeded : within;
          Json e = Json::object();
          for (val::Engine engine : engines) {
            const val::EngineResult r = v.run(engine);
            e[val::to_string(engine)] = engine_json(r, exceed);
            if (exceed && engine == val::Engine::kMuJoCo && escaped_trial < 0)
              for (const auto& t : r.per_trial)
                if (t.escaped && !t.invalid) {
                  escaped_trial = t.trial;
                  break;
                }
          }
          p[exceed ? "exceeded" : "within"] = e;
        }
        const std::string base = name + "_set" + std::to_string(s.id);
        const auto t_snap = Clock::now();
        try {
          val::TrialResult r;
          if (!shot_within) {
            say("snapshots of set " + std::to_string(s.id));
            for (const auto& shotk : trial_snapshots(within, 0, options.snapshot_width, options.snapshot_height, r))
              snap.add(base + "_within_" + shotk.what + ".png",
                       "set " + std::to_string(s.id) + ", within tolerance (trial 0, MuJoCo): " + shotk.what +
                           " at t = " + four_digits(shotk.time) + " s",
                       shotk.image);
            shot_within = true;
          }
          if (!shot_escape && escaped_trial >= 0) {
            say("escape snapshots of set " + std::to_string(s.id));
            for (const auto& shotk :
                 trial_snapshots(exceeded, escaped_trial, options.snapshot_width, options.snapshot_height, r))
              snap.add(base + "_exceeded_" + shotk.what + ".png",
                       "set " + std::to_string(s.id) + ", tolerance exceeded (trial " + std::to_string(escaped_trial) +
                           ", MuJoCo): " + shotk.what + " at t = " + four_digits(shotk.time) + " s",
                       shotk.image);
            if (options.frames >= 2) {
              int i = 0;
              for (const auto& f : trial_frames(exceeded, escaped_trial, options.frames, options.snapshot_width / 2,
                                                options.snapshot_height / 2)) {
                char file[64];
                std::snprintf(file, sizeof file, "_escape_frame%02d.png", i++);
                snap.add(base + file, "escape sequence, t = " + four_digits(f.time) + " s", f.image);
              }
            }
            shot_escape = true;
          }
        } catch (const InputError&) {
          throw;  // an output file that cannot be written
        } catch (const std::runtime_error& e) {
          // A picture that cannot be made is reported, not fatal: the numbers stand.
          notes.push_back("set " + std::to_string(s.id) + ": snapshot rendering failed: " + e.what());
          shot_within = shot_escape = true;
        }
        snapshot_seconds += since(t_snap);
      } catch (const std::invalid_argument& e) {
        p = Json{{"skipped", e.what()}};
      }
      physics[s.id] = p;
    }
  }
  // Hole cages (2D objects with holes): the hole-cage protocol (validation/hole_cage.h), within and the control.
  Json hole_cages = Json::array();
  for (const HoleCage& h : cages.hole_cages) {
    Json j{{"hole", h.hole},
           {"polygon", h.file_polygon >= 0 ? Json(h.file_polygon) : Json(nullptr)},
           {"point", Json::array({h.point.x(), h.point.y()})},
           {"clearance", h.clearance}};
    if (options.physics && !engines.empty()) {
      say("physics hole " + std::to_string(h.hole));
      Json p;
      try {
        for (const bool exceed : {false, true}) {
          val::ProtocolOptions po = protocol_options(options);
          po.exceed = exceed;
          const val::HoleValidation v(object, h, po);
          p["finger_radius"] = v.setup().finger_radius;
          Json e = Json::object();
          for (val::Engine engine : engines) e[val::to_string(engine)] = engine_json(v.run(engine), exceed);
          p[exceed ? "exceeded" : "within"] = e;
        }
      } catch (const std::invalid_argument& e) {
        p = Json{{"skipped", e.what()}};
      }
      j["physics"] = p;
    }
    hole_cages.push_back(j);
  }
  if (shot_within && !shot_escape)
    notes.push_back("no MuJoCo trial of an exceeded control escaped in the checked sets: no escape snapshot");
  rep.timings["physics"] = since(t_physics) - snapshot_seconds;

  // Figures.
  say("figures");
  const auto t_figures = Clock::now();
  Json figures = Json::array();
  Writer fig{dir, figures};
  std::map<int, std::string> set_figure;
  const auto [centre, radius] = bounding_ball(object);
  const double finger_radius = 0.03 * radius;  // a little larger than the physics fingers, to be seen
  auto path_of = [&](int id) -> std::vector<Placement> {
    auto it = checks.find(id);
    return it == checks.end() ? std::vector<Placement>{} : it->second.tightness_path;
  };
  // Figures: the first N sets, and every set that was cross-checked or simulated.
  std::vector<const SolutionSet*> drawn;
  for (const auto& s : cages.solution_sets)
    if (static_cast<int>(drawn.size()) < options.figure_sets ||
        std::find(checked.begin(), checked.end(), &s) != checked.end())
      drawn.push_back(&s);
  if (object.dimension == 2) {
    PlotFigure overview;
    std::vector<Vec2> extra;
    for (const auto& s : cages.solution_sets) {
      overview.placements.push_back({s.representative, std::to_string(s.id)});
      for (const auto& f : s.representative) extra.emplace_back(f[0], f[1]);
    }
    overview.caption = name + ": " + std::to_string(cages.solution_sets.size()) + " solution sets (representatives)";
    const PlotView view = fit_view(object, extra, options.width, options.height);
    fig.add(name + "_overview.png", "every solution set's representative placement, labelled by set id",
            plot_figure(object, overview, view));
    std::optional<RegionMap> regions;
    if (!drawn.empty()) regions.emplace(object, cage_options.decomposition);
    for (const SolutionSet* set : drawn) {
      const SolutionSet& s = *set;
      PlotFigure f;
      f.caption = set_caption(s);
      f.regions = regions->regions(s);
      f.placements.push_back({s.representative, ""});
      // The other grasps squeezing (stretching) may end in (section 2.4).
      for (std::size_t g = 1; g < s.grasps.size(); ++g)
        f.placements.push_back({s.grasps[g].placement, "grasp " + std::to_string(g)});
      f.path = path_of(s.id);
      const std::string file = name + "_set" + std::to_string(s.id) + ".png";
      fig.add(file,
              set_caption(s) + "; shaded loops: where each finger may be in the set" +
                  (s.grasps.size() > 1 ? "; labelled dots: the other grasps the fingers may converge to"
                                       : std::string()) +
                  (f.path.empty() ? std::string() : "; dashed: the OMPL escape path at the tightness level"),
              plot_figure(object, f, view));
      set_figure[s.id] = file;
    }
  } else try {
    const Camera camera = framing_camera(3, centre, 1.1 * radius, options.width, options.height);
    {
      OffscreenRenderer r(cage_view_mjcf(object, {}, {}, finger_radius), options.width, options.height);
      fig.add(name + "_view.png", "the object (MuJoCo on OSMesa)", r.render(camera, name));
    }
    for (const SolutionSet* set : drawn) {
      const SolutionSet& s = *set;
      const auto path = path_of(s.id);
      OffscreenRenderer r(cage_view_mjcf(object, s.representative, path, finger_radius), options.width,
                          options.height);
      const std::string file = name + "_set" + std::to_string(s.id) + ".png";
      fig.add(file,
              set_caption(s) + "; spheres: the representative placement" +
                  (path.empty() ? std::string() : "; tubes: the OMPL escape path at the tightness level"),
              r.render(camera, set_caption(s)));
      set_figure[s.id] = file;
    }
  } catch (const InputError&) {
    throw;  // an output file that cannot be written
  } catch (const std::runtime_error& e) {
    notes.push_back(std::string("3D figure rendering failed: ") + e.what());
  }
  // Every object gets at least one rendered snapshot: without physics, a view of its scene.
  if (snapshots.empty()) try {
    const Placement fingers = cages.solution_sets.empty() ? Placement{} : cages.solution_sets.front().representative;
    const Camera camera = framing_camera(object.dimension, centre, 1.1 * radius, options.snapshot_width,
                                         options.snapshot_height);
    OffscreenRenderer r(cage_view_mjcf(object, fingers, {}, finger_radius), options.snapshot_width,
                        options.snapshot_height);
    snap.add(name + "_scene.png",
             fingers.empty() ? "the object (no cage to validate)" : "the object and set 0's representative placement",
             r.render(camera, name));
  } catch (const InputError&) {
    throw;  // an output file that cannot be written
  } catch (const std::runtime_error& e) {
    notes.push_back(std::string("scene rendering failed: ") + e.what());
  }
  rep.timings["figures"] = since(t_figures);
  rep.timings["snapshots"] = snapshot_seconds;

  Json sets = Json::array();
  for (const auto& s : cages.solution_sets) {
    Json j{{"id", s.id},
           {"mode", to_string(s.mode)},
           {"critical_value", s.critical_value},
           {"representative_dispersion", s.representative_dispersion},
           {"quality", s.quality},
           {"representative", placement_to_json(s.representative)}};
    if (!s.grasps.empty()) j["grasps"] = static_cast<int>(s.grasps.size());
    if (auto it = checks.find(s.id); it != checks.end()) {
      j["crosscheck"] = detail::cage_check_json(it->second);
    } else if (auto e = check_errors.find(s.id); e != check_errors.end()) {
      j["crosscheck"] = Json{{"error", e->second}};
    }
    if (auto it = physics.find(s.id); it != physics.end()) j["physics"] = it->second;
    if (auto it = set_figure.find(s.id); it != set_figure.end()) j["figure"] = it->second;
    sets.push_back(j);
  }
  d["solution_sets"] = sets;
  if (!hole_cages.empty()) d["hole_cages"] = hole_cages;  // only for objects with holes: other reports unchanged
  d["figures"] = figures;
  d["snapshots"] = snapshots;
  d["notes"] = notes;
  rep.timings["total"] = since(t_object) + cage_seconds;
  return rep;
}

}  // namespace caging::reports
