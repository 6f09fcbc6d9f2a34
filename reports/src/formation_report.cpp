// The kept-formation part of an object's report: robust and combined sets,
// their figures and their cross-check.
#include "caging/reports/formation_report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>

#include "caging/io/combined_json.h"
#include "caging/io/robust_json.h"
#include "caging/planners/check_runs.h"
#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/support/error.h"
#include "caging/validation/campaign.h"
#include "caging/reports/formation_figures.h"
#include "caging/reports/scene_views.h"
#include "report_parts.h"

namespace caging::reports {
namespace {

Json number_or_text(double v) {
  if (std::isinf(v)) return v > 0 ? Json("inf") : Json("-inf");
  return Json(v);
}

template <typename Point>
Json formation_json(const std::vector<Point>& formation) {
  Json j = Json::array();
  for (const auto& p : formation) {
    Json q = Json::array();
    for (Eigen::Index k = 0; k < p.size(); ++k) q.push_back(p[k]);
    j.push_back(std::move(q));
  }
  return j;
}

// The first `count` claims (the sets come by decreasing quality).
std::vector<Claim> first_claims(std::vector<Claim> claims, int count) {
  if (static_cast<int>(claims.size()) > count) claims.resize(static_cast<std::size_t>(std::max(0, count)));
  return claims;
}

planners::CrossCheckRequest check_request(const ReportOptions& options, double eps) {
  planners::CrossCheckRequest r;
  r.eps = eps;
  r.time = options.crosscheck_time;
  r.iterations = options.crosscheck_iterations;
  r.seed = options.seed;
  r.perturbed = options.crosscheck_perturbed;
  return r;
}

// The checks by set id, from a run over `claims`.
std::map<int, const planners::CageCheck*> checks_by_id(const planners::CrossCheckReport& report) {
  std::map<int, const planners::CageCheck*> out;
  for (const auto& c : report.checks) out[c.id] = &c;
  return out;
}

// A 3D set's picture: the representative, the formation placed nearest to
// it and each finger's cells, rendered (MuJoCo on OSMesa).
struct SetPicture3d {
  std::string caption;
  Placement representative;
  FormationMarks marks;
};

// Draws a set (the first figure_sets, and every checked one) into the report's figures.
struct SetFigures {
  const Object& object;
  const ReportOptions& options;
  detail::ImageWriter writer;
  std::optional<PlotView> view;
  std::vector<std::string> notes;  ///< pictures that could not be rendered

  // A view of the object and every set's representative and formation.
  void fit(const std::vector<Vec2>& extra) { view = fit_view(object, extra, options.width, options.height); }

  std::string add(PlotFigure figure, const planners::CageCheck* check, const std::string& file) {
    if (check != nullptr) figure.path = check->tightness_path;
    writer.add(file,
               figure.caption + "; loops: where each finger may be in the set; dots: the representative; crosses: " +
                   "the formation placed nearest to it" +
                   (figure.crosses.empty() || figure.crosses.front().radius <= 0
                        ? std::string()
                        : "; dashed circles: how far each finger may drift on its own") +
                   (figure.path.empty() ? std::string() : "; dashed lines: the OMPL escape path just above the bound"),
               plot_figure(object, figure, *view));
    return file;
  }

  // Empty when the renderer fails (the reason joins the notes).
  std::string add(const SetPicture3d& picture, const planners::CageCheck* check, const std::string& file) {
    const auto [centre, radius] = detail::bounding_ball(object);
    const double finger_radius = 0.03 * radius;  // as the object report's cage pictures
    const std::vector<Placement> path = check != nullptr ? check->tightness_path : std::vector<Placement>{};
    try {
      OffscreenRenderer r(formation_view_mjcf(object, picture.representative, path, finger_radius, picture.marks),
                          options.width, options.height);
      const Camera camera = framing_camera(3, centre, 1.1 * radius, options.width, options.height);
      writer.add(file,
                 picture.caption + "; translucent cells: where each finger may be in the set (its colour); " +
                     "spheres: the representative; grey: the formation placed nearest to it" +
                     (path.empty() ? std::string() : "; tubes: the OMPL escape path just above the bound"),
                 r.render(camera, picture.caption));
    } catch (const InputError&) {
      throw;  // an output file that cannot be written
    } catch (const std::runtime_error& e) {
      notes.push_back(file + ": 3D figure rendering failed: " + e.what());
      return "";
    }
    return file;
  }
};

// How one set is drawn (empty: not drawn): its check's escape path joins it.
using SetDrawer = std::function<std::string(const planners::CageCheck* check, const std::string& file)>;

bool drawn(int index, int checked, const ReportOptions& options) {
  return index < options.figure_sets || index < checked;
}

std::vector<Vec2> extent(const std::vector<PlotFigure>& figures) {
  std::vector<Vec2> pts;
  for (const auto& f : figures) {
    for (const auto& x : f.placements)
      for (const auto& p : x.fingers) pts.emplace_back(p(0), p(1));
    for (const auto& c : f.crosses) pts.push_back(c.at);
  }
  return pts;
}

using Say = std::function<void(const std::string&)>;

// The report's physics for the checked sets: the protocol for kept
// formations (validation/campaign.h), within tolerance and the exceeded
// control, reduced to its deterministic numbers (trials, escapes, invalid
// and the deepest penetration per engine; the radius), by set id.
std::map<int, Json> physics_by_id(const CheckedSetting& setting, const std::vector<Claim>& claims,
                                  const ReportOptions& options) {
  std::map<int, Json> out;
  if (!options.physics || claims.empty() || (!options.mujoco && !options.bullet)) return out;
  validation::ValidateRequest request;
  request.physics.engine = options.mujoco && options.bullet ? "both" : options.mujoco ? "mujoco" : "bullet";
  request.physics.trials = options.trials;
  request.physics.seconds = options.seconds;
  request.physics.margin = options.margin;
  request.physics.seed = options.seed;
  request.physics.exceed_factor = options.exceed_factor;
  const validation::ValidateReport report = validation::validate_solution_sets(setting, claims, request);
  for (const auto& cage : report.json["cages"]) {
    Json p;
    if (cage.contains("untestable")) {
      p["skipped"] = "untestable: " + cage["untestable"].get<std::string>();
    } else {
      for (const char* side : {"within", "exceeded"}) {
        if (!cage.contains(side)) continue;
        Json engines = Json::object();
        for (const auto& [engine, r] : cage[side]["engines"].items())
          engines[engine] = Json{{"trials", r["trials"]},
                                 {"escapes", r["escapes"]},
                                 {"invalid", r["invalid"]},
                                 {"max_penetration", r["max_penetration"]}};
        p[side] = engines;
      }
      p["finger_radius"] = cage["within"]["setup"]["finger_radius"];
    }
    out[cage["id"].get<int>()] = p;
  }
  return out;
}

// One kind's sets: each row (its numbers, by decreasing quality, as the
// claims) with the cross-check of the first options.checked_sets and the
// figures of the first options.figure_sets and every checked one.
Json checked_sets(std::vector<Json> rows, const std::vector<SetDrawer>& drawers, const CheckedSetting& setting,
                  const std::vector<Claim>& claims, double eps, const std::string& stem, const ReportOptions& options,
                  const Say& say) {
  const int checked = std::min<int>(options.checked_sets, static_cast<int>(rows.size()));
  std::optional<planners::CrossCheckReport> report;
  if (options.crosscheck && checked > 0) {
    say("cross-check of " + std::to_string(checked) + " sets (" + stem + ")");
    report = planners::crosscheck_cages(setting, first_claims(claims, checked), check_request(options, eps));
  }
  const auto checks = report ? checks_by_id(*report) : std::map<int, const planners::CageCheck*>{};
  if (options.physics && checked > 0) say("physics of " + std::to_string(checked) + " sets (" + stem + ")");
  const auto physics = physics_by_id(setting, first_claims(claims, checked), options);
  Json sets = Json::array();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    Json& j = rows[k];
    const auto it = checks.find(j["id"].get<int>());
    if (it != checks.end()) j["crosscheck"] = detail::cage_check_json(*it->second);
    if (const auto p = physics.find(j["id"].get<int>()); p != physics.end()) j["physics"] = p->second;
    if (k < drawers.size() && drawn(static_cast<int>(k), checked, options)) {
      const std::string file =
          drawers[k](it == checks.end() ? nullptr : it->second, stem + "_set" + j["id"].dump() + ".png");
      if (!file.empty()) j["figure"] = file;
    }
    sets.push_back(std::move(j));
  }
  return sets;
}

// 2D sets: plots in one view that holds every set's representative and formation.
std::vector<SetDrawer> plot_drawers(std::vector<PlotFigure> plots, SetFigures& figures) {
  if (plots.empty()) return {};
  figures.fit(extent(plots));
  std::vector<SetDrawer> out;
  for (auto& plot : plots)
    out.push_back([&figures, plot = std::move(plot)](const planners::CageCheck* check, const std::string& file) {
      return figures.add(plot, check, file);
    });
  return out;
}

// 3D robust sets: the formation turned about the axis as the deformation's
// minimum places it (p = inf, as the 2D figures), the fingers' cells without
// the exit slabs (the last 6).
std::vector<SetDrawer> picture_drawers(const RobustResult& r, SetFigures& figures) {
  // Cells clipped to the box the camera shows (the outer cells of the
  // workspace reach far beyond the object).
  const auto [centre, radius] = detail::bounding_ball(figures.object);
  const Eigen::AlignedBox3d view(centre - Vec3::Constant(1.2 * radius), centre + Vec3::Constant(1.2 * radius));
  std::vector<SetDrawer> out;
  // Built when drawn: the clipping and the fit are for drawn sets only.
  for (const auto& s : r.solution_sets)
    out.push_back([&r, &s, &figures, view](const planners::CageCheck* check, const std::string& file) {
      SetPicture3d picture;
      picture.representative = s.representative;
      std::vector<Eigen::Vector3d> x;
      for (const auto& p : s.representative) x.emplace_back(p(0), p(1), p(2));
      Eigen::Vector2d rotation = Eigen::Vector2d::UnitX();
      Eigen::Vector3d translation = Eigen::Vector3d::Zero();
      (void)deformation_exact(r.formation_3d, x, DeformationNorm::kInf, &rotation);
      (void)deformation_at_rotation(r.formation_3d, x, rotation, DeformationNorm::kInf, &translation);
      for (int i = 0; i < r.formation_3d.size(); ++i)
        picture.marks.formation.push_back(r.formation_3d.placed(i, rotation, translation));
      const int slabs_from = static_cast<int>(r.cells_3d.size()) - 6;
      for (const auto& ids : s.finger_cells) {
        std::vector<std::vector<Vec3>> cells;
        for (const int id : ids)
          if (id < slabs_from)
            if (auto clipped = clip_convex_cell(r.cells_3d[static_cast<std::size_t>(id)], view); !clipped.empty())
              cells.push_back(std::move(clipped));
        picture.marks.regions.push_back(std::move(cells));
      }
      picture.caption = robust_set_caption(r, s);
      return figures.add(picture, check, file);
    });
  return out;
}

Json robust_part(const Scene& scene, const FormationRequest& request, const std::string& name, SetFigures& figures,
                 const ReportOptions& options, const Say& say) {
  const bool planar = scene.object.dimension == 2;
  RobustOptions ro;
  if (planar) {
    ro.formation.points = request.formation;
  } else {
    ro.formation_3d.points = request.formation_3d;
    ro.formation_3d.set_axis(parse_axis(request.axis));
  }
  ro.norm = request.norm;
  ro.m = request.m;
  ro.M = request.M;
  say("robust caging (p = " + std::string(to_string(request.norm)) + ")");
  const RobustCaging robust = scene.bounds ? RobustCaging(*scene.bounds, ro) : RobustCaging(scene.object, ro);
  const RobustResult& r = robust.result();
  Json part{{"formation", planar ? formation_json(request.formation) : formation_json(request.formation_3d)}};
  if (!planar) {
    const Eigen::Vector3d& a = r.formation_3d.axis();
    part["axis"] = Json::array({a.x(), a.y(), a.z()});
  }
  part.update(Json{{"p", to_string(r.norm)},
            {"m", r.m},
            {"M", r.M},
            {"stats",
             Json{{"workspace_cells", r.stats.workspace_cells},
                  {"lower_subproblems", r.stats.lower_subproblems},
                  {"numerical_failures", r.stats.numerical_failures}}}});
  if (options.crosscheck) part["crosscheck_eps"] = request.robust_eps;
  std::vector<Json> rows;
  std::vector<PlotFigure> plots;
  for (const auto& s : r.solution_sets) {
    rows.push_back(Json{{"id", s.id},
                        {"tolerance", s.tolerance},
                        {"min_deformation", s.min_deformation},
                        {"quality", s.quality},
                        {"representative", placement_to_json(s.representative)}});
    if (planar) plots.push_back(robust_set_figure(r, s));
  }
  part["solution_sets"] =
      checked_sets(std::move(rows), planar ? plot_drawers(std::move(plots), figures) : picture_drawers(r, figures),
                   robust_checked_setting(scene.object, scene.object_path, r), robust_claims(r, {}, {}),
                   request.robust_eps, name + "_robust", options, say);
  return part;
}

Json combined_part(const Scene& scene, const FormationRequest& request, const std::string& name, SetFigures& figures,
                   const ReportOptions& options, const Say& say) {
  CombinedOptions co;
  co.formation = request.formation;
  co.lambda = request.lambda;
  co.lower = request.lower;
  say("combined caging (lambda " + detail::four_digits(request.lambda) + ")");
  const CombinedCaging combined(scene.object, co);
  const CombinedResult& r = combined.result();
  Json part{{"formation", formation_json(request.formation)},
            {"lambda", r.lambda},
            {"lower", number_or_text(r.lower)},
            {"squeezing", r.squeezing},
            {"stats",
             Json{{"workspace_cells", r.stats.workspace_cells},
                  {"cell_subproblems", r.stats.cell_subproblems},
                  {"facet_subproblems", r.stats.facet_subproblems},
                  {"numerical_failures", r.stats.numerical_failures}}}};
  std::vector<Json> rows;
  std::vector<PlotFigure> plots;
  for (const auto& s : r.solution_sets) {
    rows.push_back(Json{{"id", s.id},
                        {"critical_value", s.critical_value},
                        {"capped", s.capped},
                        {"min_dispersion", s.min_dispersion},
                        {"quality", s.quality},
                        {"representative", placement_to_json(s.representative)}});
    plots.push_back(combined_set_figure(r, s));
  }
  part["solution_sets"] =
      checked_sets(std::move(rows), plot_drawers(std::move(plots), figures),
                   combined_checked_setting(scene.object, scene.object_path, r), combined_claims(r),
                   options.crosscheck_eps, name + "_combined", options, say);
  return part;
}

}  // namespace

void validate_formation_request(const FormationRequest& request) {
  if (request.formation.empty() && request.formation_3d.empty()) return;
  if (request.formation.size() == 1 || (request.formation.empty() && request.formation_3d.size() < 2))
    throw InputError("--formation: needs at least 2 fingers, got " +
                     std::to_string(std::max(request.formation.size(), request.formation_3d.size())));
  if (!request.formation_3d.empty()) (void)parse_axis(request.axis);
  if (request.m < kMinRotationPieces)
    throw InputError("--m: " + std::to_string(request.m) + " is below " + std::to_string(kMinRotationPieces));
  if (request.M < kMinRotationSamples)
    throw InputError("--M: " + std::to_string(request.M) + " is below " + std::to_string(kMinRotationSamples));
  if (request.combined && !(request.lambda > 0.0 && request.lambda < 1.0))
    throw InputError("--lambda: must be in (0, 1), got " + detail::four_digits(request.lambda));
  if (!(request.robust_eps > 0.0 && request.robust_eps < 1.0))
    throw InputError("--formation-eps: must be in (0, 1), got " + detail::four_digits(request.robust_eps));
}

void add_formation_report(ObjectReport& report, const Scene& scene, const FormationRequest& request,
                          const std::string& name, const std::string& dir, const ReportOptions& options,
                          Progress& progress, int progress_index) {
  if (request.formation.empty() && request.formation_3d.empty()) return;
  Json& d = report.data;
  const bool planar = scene.object.dimension == 2;
  if (planar ? request.formation.size() < 2 : request.formation_3d.size() < 2) {
    d["notes"].push_back(std::string("kept formations (--formation): the numbers given make no ") +
                         (planar ? "2D formation (2 per finger, at least 2 fingers)"
                                 : "3D formation (3 per finger, at least 2 fingers)") +
                         " for this object; not run");
    return;
  }
  auto say = [&](const std::string& what) { progress.update(progress_index, name + ": " + what); };
  const auto t0 = std::chrono::steady_clock::now();
  // Collected apart: d is an ordered_json, whose insertions move its members.
  Json images = Json::array();
  SetFigures figures{scene.object, options, detail::ImageWriter{dir, images}, std::nullopt, {}};
  Json robust = robust_part(scene, request, name, figures, options, say);
  Json combined;
  if (request.combined && planar && !scene.bounds) combined = combined_part(scene, request, name, figures, options, say);
  d["robust"] = std::move(robust);
  if (request.combined && !planar)
    d["notes"].push_back("combined caging (--combined) is 2D only: not run for this 3D object");
  else if (request.combined && scene.bounds)
    d["notes"].push_back("combined caging (--combined) takes no shape bounds: not run for this object");
  else if (request.combined)
    d["combined"] = std::move(combined);
  for (auto& im : images) d["figures"].push_back(std::move(im));
  for (auto& note : figures.notes) d["notes"].push_back(std::move(note));
  report.timings["formation"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace caging::reports
