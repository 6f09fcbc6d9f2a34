// `caging report [SCENE...] --out DIR`: the whole pipeline per object - cages,
// OMPL cross-check, physics validation, figures and snapshots - written as
// DIR/index.html, DIR/report.json and PNGs. With no SCENE, the canonical
// objects of scenes/objects/.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "caging/reports/report_run.h"
#include "caging/support/progress.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {

Command add_report_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "report", "the whole pipeline (cages, OMPL cross-check, physics, figures) as DIR/index.html + report.json");
  struct State {
    std::vector<std::string> scenes;
    std::string out;
    CageRequest cage;
    reports::ReportOptions report;
    std::string engine = "both";
    std::string size = "640x480";
    std::string snapshot_size = "480x360";
    bool no_crosscheck = false, no_physics = false, quiet = false;
    std::string formation, p = "2", lower = "0", axis = "z";  // p as `caging robust`
    reports::FormationRequest kept;
  };
  auto s = std::make_shared<State>();
  app->add_option("SCENE", s->scenes, "objects or scene files (default: the canonical set, scenes/objects/*)");
  app->add_option("--out", s->out, "output directory (created)")->required();
  app->add_option("--mode", s->cage.mode, "squeeze, stretch or both (default: the scene's, else both)")
      ->check(CLI::IsMember({"squeeze", "stretch", "both"}));
  app->add_option("--fingers", s->cage.fingers, "number of fingers, 2 to 8 (default: the scene's, else 2)");
  app->add_option("--dispersion", s->cage.dispersion,
                  "distance (2 fingers), maxpair, adjmax, adj2, ring1 (default: the scene's)");
  app->add_option("--constraint", s->cage.constraints, "\"maxdist I J D\": fingers I and J at most D apart");
  app->add_option("--box", s->cage.box, "half-width of the workspace box in object radii (>= 3)")->capture_default_str();
  app->add_option("--threads", s->cage.threads, "threads for the n-finger subproblems")->check(CLI::Range(1, 64));
  // Real objects, as `caging cages` takes them (issue 16): the same scene loading.
  app->add_option("--body", s->cage.body, "with a MuJoCo model (.xml) as SCENE: the body whose collision geoms are the object");
  app->add_flag("--repair", s->cage.repair, "3D: read meshes as triangle soups and cage between conservative bounds");
  app->add_option("--max-cells", s->cage.max_cells, "3D: meshes denser than this are caged between scan bounds")
      ->capture_default_str();
  app->add_option("--tolerance", s->cage.tolerance, "the scale below which the shape is not known (object units)")
      ->check(CLI::PositiveNumber);
  app->add_option("--max-vertices", s->cage.max_vertices, "2D: denser contours are caged between bounds of this many")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app->add_option("--min-quality", s->cage.min_quality, "drop sets of quality below Q (object units) or Q%");
  app->add_option("--formation", s->formation,
                  "also the robust cages of this formation x1,y1,x2,y2,... (object frame), with figures and the "
                  "cross-check; 3D objects read x1,y1,z1,... (no figures), turning about --axis");
  app->add_option("--p", s->p, "--formation: the norm of the fingers' displacements, 1, 2 or inf")->capture_default_str();
  app->add_option("--axis", s->axis,
                  "--formation, 3D objects: the fixed axis the formation turns about: x, y, z or ax,ay,az")
      ->capture_default_str();
  app->add_option("--m", s->kept.m, "--formation: convex pieces covering the unit circle, >= 3")->capture_default_str();
  app->add_option("--M", s->kept.M, "--formation: rotations of the upper bound, >= 3")->capture_default_str();
  app->add_option("--formation-eps", s->kept.robust_eps,
                  "--formation: the cross-check's relative margin about each tolerance")->capture_default_str();
  app->add_flag("--combined", s->kept.combined,
                "--formation: also combined squeezing-stretching caging with the formation's delta_p^2");
  app->add_option("--lambda", s->kept.lambda, "--combined: delta_p^2's blend, in (0, 1)")->capture_default_str();
  app->add_option("--lower", s->lower, "--combined: the dispersion's lower bound (a number or -inf)")
      ->capture_default_str();
  add_ranged_option(*app, "--sets", s->report.checked_sets, "cross-check and simulate the first N sets of each mode", 0,
                    1000);
  add_ranged_option(*app, "--figures", s->report.figure_sets, "figures for the first N sets of each object", 0, 1000);
  add_ranged_option(*app, "--iterations", s->report.crosscheck_iterations, "OMPL iterations per cross-check run", 1,
                    100000000);
  add_ranged_option(*app, "--time", s->report.crosscheck_time, "cap in seconds per cross-check run", 0.01, 3600.0);
  add_ranged_option(*app, "--trials", s->report.trials, "physics trials per engine (within and exceeded)", 1, 100000);
  add_ranged_option(*app, "--seconds", s->report.seconds, "simulated seconds per physics trial", 0.05, 600.0);
  app->add_option("--engine", s->engine, "mujoco, bullet or both")
      ->check(CLI::IsMember({"mujoco", "bullet", "both"}))
      ->capture_default_str();
  app->add_option("--seed", s->report.seed, "seed of the cross-check and the physics trials")->capture_default_str();
  app->add_option("--size", s->size, "figure size WIDTHxHEIGHT")->capture_default_str();
  app->add_option("--snapshot-size", s->snapshot_size, "physics snapshot size WIDTHxHEIGHT")->capture_default_str();
  app->add_option("--frames", s->report.frames, "also a frame sequence of the escape with N frames (0: none)")
      ->check(CLI::Range(0, 200));
  app->add_flag("--no-crosscheck", s->no_crosscheck, "skip the OMPL cross-check");
  app->add_flag("--no-physics", s->no_physics, "skip the physics validation");
  app->add_flag("--timing", s->report.timing, "put wall-clock seconds into report.json (always in the HTML)");
  app->add_flag("--quiet", s->quiet, "no progress on stderr");
  return {app, [s]() {
            reports::ReportOptions options = s->report;
            reports::parse_size(s->size, "--size", options.width, options.height);
            reports::parse_size(s->snapshot_size, "--snapshot-size", options.snapshot_width, options.snapshot_height);
            options.crosscheck = !s->no_crosscheck;
            options.physics = !s->no_physics;
            options.mujoco = s->engine != "bullet";
            options.bullet = s->engine != "mujoco";
            reports::FormationRequest kept = s->kept;
            if (!s->formation.empty()) {
              // The numbers as 2D fingers and as 3D ones (each object takes its dimension's).
              try {
                kept.formation_3d = parse_formation_points_3d(s->formation, "--formation");
              } catch (const InputError&) {
                kept.formation_3d.clear();
              }
              try {
                kept.formation = parse_formation_points(s->formation, "--formation");
              } catch (const InputError&) {
                if (kept.formation_3d.empty()) throw;
              }
              kept.axis = s->axis;
              kept.norm = parse_deformation_norm(s->p);
              kept.lower = parse_dispersion_floor(s->lower, "--lower");
            } else if (kept.combined) {
              throw InputError("--combined: give --formation");
            }
            std::vector<std::pair<std::string, std::string>> inputs;  // path to load, path to show
            if (s->scenes.empty()) inputs = reports::canonical_objects(CAGING_SOURCE_DIR);
            else
              for (const auto& p : s->scenes) inputs.emplace_back(p, p);
            reports::Progress progress = reports::Progress::on_stderr(s->quiet);
            // The core's stages show after the report's own bar, not over it.
            struct StagesOnTheBar {
              ProgressHandler previous;
              ~StagesOnTheBar() { set_progress_handler(std::move(previous)); }
            } stages{set_progress_handler([&progress](const std::string& stage, double fraction) {
              progress.detail(fraction >= 1.0   ? ""
                              : fraction > 0.0 ? stage + " " + std::to_string(static_cast<int>(100 * fraction)) + "%"
                                               : stage);
            })};
            const reports::ReportSummary r = reports::write_report(
                inputs, s->cage, options, s->out, progress, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); },
                kept);
            std::printf("report: %d objects, %d solution sets, %d images, %d cross-check consistency failures, %.1f s\n",
                        r.objects, r.solution_sets, r.images, r.consistency_failures, r.seconds);
            std::printf("report: wrote %s\n", r.index_html.c_str());
            return 0;
          }};
}

}  // namespace caging::cli
