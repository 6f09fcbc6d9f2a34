#include "caging/io/result_json.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "caging/support/cancellation.h"
#include "caging/support/error.h"

namespace caging {
namespace {

void check_finite(const Json& j, const std::string& where) {
  throw_if_cancelled();  // visits every value of a result that may be large
  if (j.is_number_float() && !std::isfinite(j.get<double>()))
    throw std::runtime_error("refusing to write a non-finite number at " + where);
  if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) check_finite(j[i], where + "[" + std::to_string(i) + "]");
  if (j.is_object())
    for (auto it = j.begin(); it != j.end(); ++it) check_finite(it.value(), where + "." + it.key());
}

Json mode_answer(const TwoFingerCaging::ModeAnswer& a) {
  Json j;
  j["caged"] = a.caged;
  // An unbounded cage (toggleable constraints: no escape at any dispersion)
  // has no finite critical value: null, and "unbounded": true.
  j["critical_value"] = a.critical_value && std::isfinite(*a.critical_value) ? Json(*a.critical_value) : Json(nullptr);
  if (a.critical_value && !std::isfinite(*a.critical_value)) j["unbounded"] = true;
  j["dispersion"] = a.dispersion;
  j["solution_set"] = a.solution_set ? Json(*a.solution_set) : Json(nullptr);
  if (a.grasp) j["grasp"] = *a.grasp;  // the one grasp squeezing (stretching) from here converges to
  return j;
}

}  // namespace

Json placement_to_json(const Placement& placement) {
  Json out = Json::array();
  for (const auto& x : placement) {
    Json p = Json::array();
    for (int i = 0; i < x.size(); ++i) p.push_back(x(i));
    out.push_back(p);
  }
  return out;
}

Json cages_to_json(const CageResult& result, const std::string& object, bool with_timing) {
  Json j;
  j["object"] = object;
  j["dimension"] = result.dimension;
  j["fingers"] = result.fingers;
  if (result.ghost_fingers > 0) j["ghost_fingers"] = result.ghost_fingers;  // the representatives' last points
  j["dispersion"] = result.dispersion;
  Json sets = Json::array();
  for (const auto& s : result.solution_sets) {
    Json e;
    e["id"] = s.id;
    e["mode"] = to_string(s.mode);
    const bool unbounded = !std::isfinite(s.critical_value);
    e["critical_value"] = unbounded ? Json(nullptr) : Json(s.critical_value);
    if (unbounded) e["unbounded"] = true;
    e["representative"] = placement_to_json(s.representative);
    e["representative_dispersion"] = s.representative_dispersion;
    e["quality"] = unbounded ? Json(nullptr) : Json(s.quality);
    e["finger_regions"] = s.finger_cells;
    if (!s.grasps.empty()) {  // two fingers: the cage states (section 2.4)
      Json grasps = Json::array();
      for (const auto& g : s.grasps)
        grasps.push_back(Json{{"placement", placement_to_json(g.placement)},
                              {"dispersion", g.dispersion},
                              {"unique_cells", g.unique_cells}});
      e["grasps"] = grasps;
      e["ambiguous_cells"] = s.ambiguous_cells;
    }
    sets.push_back(e);
  }
  j["solution_sets"] = sets;
  if (!result.hole_cages.empty()) {  // only for objects with holes: other results are unchanged
    Json holes = Json::array();
    for (const auto& h : result.hole_cages) {
      Json e;
      e["hole"] = h.hole;
      e["polygon"] = h.file_polygon >= 0 ? Json(h.file_polygon) : Json(nullptr);
      e["critical_value"] = nullptr;  // caged at every dispersion
      e["unbounded"] = true;
      e["fingers"] = h.fingers;
      e["point"] = Json::array({h.point.x(), h.point.y()});
      e["clearance"] = h.clearance;
      holes.push_back(e);
    }
    j["hole_cages"] = holes;
  }
  if (!result.void_cages.empty()) {  // only for 3D objects with enclosed voids
    Json voids = Json::array();
    for (const auto& v : result.void_cages)
      voids.push_back({{"void", v.void_index},
                       {"critical_value", nullptr},
                       {"unbounded", true},
                       {"fingers", v.fingers},
                       {"point", Json::array({v.point.x(), v.point.y(), v.point.z()})},
                       {"clearance", v.clearance}});
    j["void_cages"] = voids;
  }
  Json stats;
  stats["workspace_cells"] = result.stats.workspace_cells;
  stats["workspace_simplices"] = result.stats.workspace_cells_fine;
  stats["configuration_cells"] = result.stats.configuration_cells;
  stats["stretch_roadmap_vertices"] = result.stats.roadmap_vertices;
  stats["subproblems"] = result.stats.subproblems;
  stats["numerical_failures"] = result.stats.numerical_failures;
  if (result.stats.thin_cells > 0) stats["thin_cells"] = result.stats.thin_cells;  // absent before: goldens unchanged
  if (with_timing) stats["seconds"] = result.stats.seconds;
  j["stats"] = stats;
  if (result.quality_filter) {  // only with --min-quality: results without it are unchanged
    Json filter;
    filter["given"] = result.quality_filter->given;
    filter["min_quality"] = result.quality_filter->min_quality;
    filter["dropped_sets"] = result.quality_filter->dropped;
    j["quality_filter"] = filter;
  }
  return j;
}

Json query_to_json(const Placement& placement, const TwoFingerCaging::QueryAnswer& answer) {
  Json j;
  j["placement"] = placement_to_json(placement);
  j["squeeze"] = mode_answer(answer.squeeze);
  j["stretch"] = mode_answer(answer.stretch);
  if (answer.inner) {  // shape bounds: squeeze/stretch above hold for every shape between them
    Json inner;
    inner["squeeze"] = mode_answer(answer.inner->squeeze);
    inner["stretch"] = mode_answer(answer.inner->stretch);
    inner["fingers_in_outer"] = answer.inner->fingers_in_outer;
    j["inner_only"] = std::move(inner);
  }
  if (!answer.in_holes.empty()) {  // caged at every dispersion: a finger cannot leave a hole or a void
    Json holes = Json::array(), voids = Json::array();
    for (const auto& h : answer.in_holes) {
      if (h.in_void)
        voids.push_back({{"finger", h.finger}, {"void", h.hole}});
      else
        holes.push_back({{"finger", h.finger}, {"hole", h.hole},
                         {"polygon", h.file_polygon >= 0 ? Json(h.file_polygon) : Json(nullptr)}});
    }
    if (!holes.empty()) j["in_holes"] = holes;
    if (!voids.empty()) j["in_voids"] = voids;
  }
  return j;
}

std::string dump_json(const Json& json) {
  check_finite(json, "$");
  return json.dump(2) + "\n";
}

void write_file_atomically(const std::string& path, const std::string& content) {
  throw_if_cancelled();  // an interrupted run writes nothing
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path + ": cannot open for writing");
    out << content;
    out.flush();
    if (!out) throw InputError(path + ": write failed");
  }
  if (cancellation_requested()) {  // interrupted while writing: no file, no temporary
    std::remove(tmp.c_str());
    throw Cancelled();
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw InputError(path + ": cannot rename the temporary file into place");
  }
}

}  // namespace caging
