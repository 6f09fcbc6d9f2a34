#include "caging/io/combined_json.h"

#include <cmath>
#include <limits>

namespace caging {
namespace {

// JSON has no infinities: they are written as strings.
Json combined_number(double v) {
  if (std::isfinite(v)) return v;
  return v > 0 ? "inf" : "-inf";
}

Json combined_sets_to_json(const std::vector<CombinedSolutionSet>& solution_sets) {
  Json sets = Json::array();
  for (const auto& s : solution_sets) {
    Json e;
    e["id"] = s.id;
    e["critical_value"] = s.critical_value;
    e["capped"] = s.capped;
    e["min_dispersion"] = s.min_dispersion;
    e["quality"] = s.quality;
    e["representative"] = placement_to_json(s.representative);
    e["finger_cells"] = s.finger_cells;
    sets.push_back(std::move(e));
  }
  return sets;
}

}  // namespace

Json combined_to_json(const CombinedResult& result, const std::string& object, bool with_timing) {
  Json j;
  j["object"] = object;
  j["mode"] = "combined";
  j["fingers"] = result.fingers;
  j["dispersion"] = result.dispersion;
  if (result.dispersion == "formation") {
    j["lambda"] = result.lambda;
    Json formation = Json::array();
    for (const auto& p : result.formation) formation.push_back(Json::array({p.x(), p.y()}));
    j["formation"] = formation;
  }
  j["lower"] = combined_number(result.lower);
  j["squeezing"] = result.squeezing;
  j["solution_sets"] = combined_sets_to_json(result.solution_sets);
  const CombinedStats& st = result.stats;
  Json stats;
  stats["workspace_cells"] = st.workspace_cells;
  stats["workspace_points"] = st.workspace_points;
  stats["configuration_cells"] = st.configuration_cells;
  stats["configuration_vertices"] = st.configuration_vertices;
  stats["stretching_edges"] = st.stretching_edges;
  stats["removed_edges"] = st.removed_edges;
  stats["nodes"] = st.nodes;
  stats["exit_nodes"] = st.exit_nodes;
  stats["unreachable_nodes"] = st.unreachable_nodes;
  stats["transitions"] = st.transitions;
  stats["cell_subproblems"] = st.cell_subproblems;
  stats["facet_subproblems"] = st.facet_subproblems;
  stats["facets_decided"] = st.facets_decided;
  stats["numerical_failures"] = st.numerical_failures;
  stats["cap"] = combined_number(st.cap);
  stats["box_half_width"] = st.box_half_width;
  if (with_timing) {
    stats["subproblem_seconds"] = st.subproblem_seconds;
    stats["qp_seconds"] = st.qp_seconds;
    stats["seconds"] = st.seconds;
  }
  j["stats"] = std::move(stats);
  return j;
}

Json combined_snapshots_to_json(const std::vector<CombinedSnapshot>& snapshots) {
  Json out = Json::array();
  for (const auto& s : snapshots) {
    Json e;
    e["lower"] = combined_number(s.lower);
    e["cap"] = combined_number(s.stats.cap);
    e["solution_sets"] = combined_sets_to_json(s.solution_sets);
    out.push_back(std::move(e));
  }
  return out;
}

Json combined_answer_to_json(const Placement& placement, const CombinedAnswer& answer) {
  Json j;
  j["placement"] = placement_to_json(placement);
  j["dispersion"] = answer.dispersion;
  j["below_lower"] = answer.below_lower;
  j["unreachable"] = answer.unreachable;
  j["caged"] = answer.caged;
  j["critical_value"] = answer.critical_value ? combined_number(*answer.critical_value) : Json(nullptr);
  j["capped"] = answer.capped;
  j["solution_set"] = answer.solution_set ? Json(*answer.solution_set) : Json(nullptr);
  return j;
}

CheckedSetting combined_checked_setting(const Object& object, const std::string& name, const CombinedResult& result) {
  CheckedSetting setting;
  setting.object_path = name;
  setting.object = object;
  setting.fingers = result.fingers;
  setting.lower_bound = result.squeezing ? -std::numeric_limits<double>::infinity() : result.lower;
  if (result.dispersion == "formation") {
    setting.dispersion = "formation";
    setting.fixed_formation = result.formation;
    setting.lambda = result.lambda;
  } else {
    setting.dispersion = result.dispersion;
  }
  return setting;
}

std::vector<Claim> combined_claims(const CombinedResult& result) {
  std::vector<Claim> claims;
  for (const auto& s : result.solution_sets) claims.push_back({s.id, true, s.critical_value, s.quality, s.representative});
  return claims;
}

}  // namespace caging
