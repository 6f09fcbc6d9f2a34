#pragma once
// Pieces shared by the parts of one object's report (object_report.cpp,
// formation_report.cpp): image files with their captions, numbers for
// captions, and a cross-check verdict as JSON. Private to reports/.
#include <cstdio>
#include <filesystem>
#include <string>

#include "caging/io/json.h"
#include "caging/planners/escape.h"
#include "caging/reports/image.h"

namespace caging::reports::detail {

inline std::string four_digits(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// Writes PNGs into `dir` and lists each (file, caption, size) in `list`.
struct ImageWriter {
  std::string dir;
  Json& list;
  void add(const std::string& file, const std::string& caption, const Image& image) {
    write_png((std::filesystem::path(dir) / file).string(), image);
    list.push_back(Json{{"file", file}, {"caption", caption}, {"width", image.width}, {"height", image.height}});
  }
};

/// One set's cross-check verdicts (report.json's "crosscheck" of a set).
inline Json cage_check_json(const planners::CageCheck& c) {
  Json j{{"consistency", planners::to_string(c.consistency)},
         {"tightness", planners::to_string(c.tightness)},
         {"consistency_level", c.consistency_level},
         {"tightness_level", c.tightness_level},
         {"consistency_runs", c.consistency_runs},
         {"escape_path_states", c.tightness_path.size()}};
  if (!c.detail.empty()) j["detail"] = c.detail;
  if (!c.counterexample.empty()) {
    Json path = Json::array();
    for (const auto& x : c.counterexample) path.push_back(placement_to_json(x));
    j["counterexample"] = path;
  }
  return j;
}

}  // namespace caging::reports::detail
