// `caging report [SCENE...] --out DIR`: the whole pipeline per object - cages,
// OMPL cross-check, physics validation, figures and snapshots - written as
// DIR/index.html, DIR/report.json and PNGs. With no SCENE, the canonical
// objects of scenes/objects/.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "caging/error.h"
#include "caging/reports/report.h"
#include "caging/result_json.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// "WxH" with both in [16, 8192].
void parse_size(const std::string& text, const char* option, int& w, int& h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X') || a < 16 || b < 16 ||
      a > 8192 || b > 8192)
    throw InputError(std::string(option) + ": expected WIDTHxHEIGHT with both 16 to 8192, got '" + text + "'");
  w = a;
  h = b;
}

// The canonical objects: scenes/objects/*.json|off of the source tree (the
// build's), else of the working directory. Paths shown relative to that root.
std::vector<std::pair<std::string, std::string>> canonical_objects() {
  for (const fs::path& root : {fs::path(CAGING_SOURCE_DIR), fs::current_path()}) {
    const fs::path dir = root / "scenes" / "objects";
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      const std::string ext = e.path().extension().string();
      if (e.is_regular_file() && (ext == ".json" || ext == ".off" || ext == ".obj" || ext == ".stl"))
        out.emplace_back(e.path().string(), "scenes/objects/" + e.path().filename().string());
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    if (!out.empty()) return out;
  }
  throw InputError("report: no SCENE given and no scenes/objects/ directory found (looked in " +
                   std::string(CAGING_SOURCE_DIR) + " and the working directory)");
}

}  // namespace

Command add_report_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "report", "the whole pipeline (cages, OMPL cross-check, physics, figures) as DIR/index.html + report.json");
  struct State {
    std::vector<std::string> scenes;
    std::string out;
    CageCommandOptions cage;
    reports::ReportOptions report;
    std::string engine = "both";
    std::string size = "640x480";
    std::string snapshot_size = "480x360";
    bool no_crosscheck = false, no_physics = false, quiet = false;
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
  app->add_option("--sets", s->report.checked_sets, "cross-check and simulate the first N sets of each mode")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app->add_option("--figures", s->report.figure_sets, "figures for the first N sets of each object")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app->add_option("--iterations", s->report.crosscheck_iterations, "OMPL iterations per cross-check run")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app->add_option("--time", s->report.crosscheck_time, "cap in seconds per cross-check run")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  app->add_option("--trials", s->report.trials, "physics trials per engine (within and exceeded)")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app->add_option("--seconds", s->report.seconds, "simulated seconds per physics trial")
      ->check(CLI::Range(0.05, 600.0))
      ->capture_default_str();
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
            const auto t0 = Clock::now();
            reports::ReportOptions options = s->report;
            parse_size(s->size, "--size", options.width, options.height);
            parse_size(s->snapshot_size, "--snapshot-size", options.snapshot_width, options.snapshot_height);
            options.crosscheck = !s->no_crosscheck;
            options.physics = !s->no_physics;
            options.mujoco = s->engine != "bullet";
            options.bullet = s->engine != "mujoco";
            if (options.frames == 1) throw InputError("--frames: a sequence needs at least 2 frames (0: none)");

            // Every input is loaded before any work, so bad input fails fast.
            std::vector<std::pair<std::string, std::string>> inputs;  // path to load, path to show
            if (s->scenes.empty()) inputs = canonical_objects();
            else
              for (const auto& p : s->scenes) inputs.emplace_back(p, p);
            std::vector<Scene> scenes;
            for (const auto& [path, shown] : inputs) {
              CageCommandOptions o = s->cage;
              o.object = path;
              Scene scene = load_scene_for(o);
              scene.object_path = shown;
              (void)cage_options_for(o, scene);  // validates --box
              scenes.push_back(std::move(scene));
            }
            const fs::path out(s->out);
            std::error_code ec;
            if (fs::exists(out, ec) && !fs::is_directory(out, ec))
              throw InputError("--out: " + s->out + " exists and is not a directory");
            fs::create_directories(out, ec);
            if (ec) throw InputError("--out: cannot create directory " + s->out + ": " + ec.message());

            reports::Progress progress = reports::Progress::on_stderr(s->quiet);
            progress.set_total(static_cast<int>(scenes.size()));
            std::vector<std::string> taken;
            std::vector<reports::ObjectReport> objects;
            for (std::size_t i = 0; i < scenes.size(); ++i) {
              const Scene& scene = scenes[i];
              const std::string name = reports::object_name(scene.object_path, taken);
              progress.update(static_cast<int>(i), name + ": cages");
              CageCommandOptions o = s->cage;
              o.object = inputs[i].first;
              const auto tc = Clock::now();
              const CagingRun run(scene, o);
              const double cage_seconds = std::chrono::duration<double>(Clock::now() - tc).count();
              for (const auto& n : run.notes()) progress.message(name + ": " + n);
              objects.push_back(reports::build_object_report(scene, run.result(), cage_options_for(o, scene),
                                                             cage_seconds, name, out.string(), options, progress,
                                                             static_cast<int>(i)));
            }
            progress.finish();
            const double total = std::chrono::duration<double>(Clock::now() - t0).count();
            write_file_atomically((out / "report.json").string(), dump_json(reports::report_json(objects, options, total)));
            write_file_atomically((out / "index.html").string(), reports::report_html(objects, options, total));
            int sets = 0, images = 0, fails = 0;
            for (const auto& ob : objects) {
              sets += static_cast<int>(ob.data["solution_sets"].size());
              images += static_cast<int>(ob.data["figures"].size() + ob.data["snapshots"].size());
              for (const auto& st : ob.data["solution_sets"])
                if (st.contains("crosscheck") && st["crosscheck"].value("consistency", "") == "fail") ++fails;
            }
            std::printf("report: %zu objects, %d solution sets, %d images, %d cross-check consistency failures, %.1f s\n",
                        objects.size(), sets, images, fails, total);
            std::printf("report: wrote %s\n", (out / "index.html").string().c_str());
            return 0;
          }};
}

}  // namespace caging::cli
