#pragma once
// The report as the user asks for it: objects in (files or scenes, or the
// canonical set), cages computed by the core's facade, then the report's
// cross-check, physics and pictures, written as DIR/index.html,
// DIR/report.json and PNGs. The CLI and the Python module call this.
#include <string>
#include <utility>
#include <vector>

#include "caging/run/caging_run.h"
#include "caging/reports/formation_report.h"
#include "caging/reports/progress.h"
#include "caging/reports/report.h"

namespace caging::reports {

/// The canonical objects, scenes/objects/*.json|off|obj|stl of `source_dir`,
/// else of the working directory: (path to load, path shown relative to that
/// root), sorted. InputError when neither has any.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> canonical_objects(const std::string& source_dir);

struct ReportSummary {
  int objects = 0;
  int solution_sets = 0;
  int images = 0;
  int consistency_failures = 0;
  double seconds = 0.0;
  std::string index_html;  ///< the page written
  Json json;               ///< report.json as written
};

/// Loads every input first (bad input fails before any work), then computes
/// each object's cages with `cage` (its object replaced), builds its part and
/// writes the report into `out` (created). Repairs made while loading and
/// roadmap estimates go to `notes` (never silenced, unlike the progress).
/// With a formation, each 2D object also gets its kept-formation part
/// (formation_report.h); consistency_failures counts those sets too.
[[nodiscard]] ReportSummary write_report(const std::vector<std::pair<std::string, std::string>>& inputs,
                                         const CageRequest& cage, const ReportOptions& options, const std::string& out,
                                         Progress& progress, const LineSink& notes,
                                         const FormationRequest& formation = {});

/// "WxH" with both in [16, 8192], into w and h; InputError naming `option` otherwise.
void parse_size(const std::string& text, const char* option, int& w, int& h);

}  // namespace caging::reports
