#pragma once
// Pieces shared by the parts of one object's report (object_report.cpp,
// formation_report.cpp): image files with their captions, numbers for
// captions, and a cross-check verdict as JSON. Private to reports/.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "caging/geometry/object.h"
#include "caging/io/json.h"
#include "caging/planners/escape.h"
#include "caging/reports/image.h"

namespace caging::reports::detail {

inline std::string four_digits(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

/// The bounding box's centre and the largest distance from it to a vertex
/// (the ball that framing cameras show whole).
inline std::pair<Vec3, double> bounding_ball(const Object& object) {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<Vec3> pts;
  if (object.dimension == 2) {
    for (const auto& poly : object.polygons)
      for (const auto& p : poly) pts.emplace_back(p.x(), p.y(), 0.0);
  } else {
    pts = object.mesh.vertices;
  }
  for (const auto& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Vec3 c = 0.5 * (lo + hi);
  double r = 0.0;
  for (const auto& p : pts) r = std::max(r, (p - c).norm());
  return {c, r};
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
