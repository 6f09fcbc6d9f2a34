#include "caging/reports/report_run.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "caging/support/error.h"
#include "caging/importers/model_scene.h"
#include "caging/io/result_json.h"

namespace caging::reports {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

}  // namespace

void parse_size(const std::string& text, const char* option, int& w, int& h) {
  int a = 0, b = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &a, &x, &b, &extra) != 3 || (x != 'x' && x != 'X') || a < 16 || b < 16 ||
      a > 8192 || b > 8192)
    throw InputError(std::string(option) + ": expected WIDTHxHEIGHT with both 16 to 8192, got '" + text + "'");
  w = a;
  h = b;
}

std::vector<std::pair<std::string, std::string>> canonical_objects(const std::string& source_dir) {
  for (const fs::path& root : {fs::path(source_dir), fs::current_path()}) {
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
  throw InputError("report: no SCENE given and no scenes/objects/ directory found (looked in " + source_dir +
                   " and the working directory)");
}

ReportSummary write_report(const std::vector<std::pair<std::string, std::string>>& inputs, const CageRequest& cage,
                           const ReportOptions& options, const std::string& out_dir, Progress& progress,
                           const LineSink& notes, const FormationRequest& formation) {
  const auto t0 = Clock::now();
  if (options.frames == 1) throw InputError("--frames: a sequence needs at least 2 frames (0: none)");
  validate_formation_request(formation);
  // Every input is loaded before any work, so bad input fails fast.
  std::vector<Scene> scenes;
  for (const auto& [path, shown] : inputs) {
    CageRequest o = cage;
    o.object = path;
    Scene scene = load_scene_with_models(o, notes);
    scene.object_path = shown;
    (void)cage_options_for(o, scene);  // validates the box
    scenes.push_back(std::move(scene));
  }
  const fs::path out(out_dir);
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_directory(out, ec))
    throw InputError("--out: " + out_dir + " exists and is not a directory");
  fs::create_directories(out, ec);
  if (ec) throw InputError("--out: cannot create directory " + out_dir + ": " + ec.message());

  progress.set_total(static_cast<int>(scenes.size()));
  std::vector<std::string> taken;
  std::vector<ObjectReport> objects;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const Scene& scene = scenes[i];
    const std::string name = object_name(scene.object_path, taken);
    progress.update(static_cast<int>(i), name + ": cages");
    CageRequest o = cage;
    o.object = inputs[i].first;
    const auto tc = Clock::now();
    const CagingRun run(scene, o, notes);
    const double cage_seconds = std::chrono::duration<double>(Clock::now() - tc).count();
    for (const auto& n : run.notes()) progress.message(name + ": " + n);
    objects.push_back(build_object_report(scene, run.result(), cage_options_for(o, scene), cage_seconds, name,
                                          out.string(), options, progress, static_cast<int>(i)));
    add_formation_report(objects.back(), scene, formation, name, out.string(), options, progress,
                         static_cast<int>(i));
  }
  progress.finish();
  ReportSummary summary;
  summary.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  summary.json = report_json(objects, options, summary.seconds);
  summary.index_html = (out / "index.html").string();
  write_file_atomically((out / "report.json").string(), dump_json(summary.json));
  write_file_atomically(summary.index_html, report_html(objects, options, summary.seconds));
  summary.objects = static_cast<int>(objects.size());
  for (const auto& ob : objects) {
    summary.solution_sets += static_cast<int>(ob.data["solution_sets"].size());
    summary.images += static_cast<int>(ob.data["figures"].size() + ob.data["snapshots"].size());
    auto count_failures = [&](const Json& sets) {
      for (const auto& st : sets)
        if (st.contains("crosscheck") && st["crosscheck"].value("consistency", "") == "fail")
          ++summary.consistency_failures;
    };
    count_failures(ob.data["solution_sets"]);
    for (const char* part : {"robust", "combined"})
      if (ob.data.contains(part)) count_failures(ob.data[part]["solution_sets"]);
  }
  return summary;
}

}  // namespace caging::reports
