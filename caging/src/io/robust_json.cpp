#include "caging/io/robust_json.h"

namespace caging {

Json robust_to_json(const RobustResult& result, const std::string& object, bool with_timing) {
  Json j;
  j["object"] = object;
  j["mode"] = "robust";
  j["fingers"] = result.fingers;
  j["p"] = to_string(result.norm);
  j["m"] = result.m;
  j["M"] = result.M;
  Json formation = Json::array();
  if (result.dimension == 3) {
    for (const auto& p : result.formation_3d.points) formation.push_back(Json::array({p.x(), p.y(), p.z()}));
    const Eigen::Vector3d& a = result.formation_3d.axis();
    j["axis"] = Json::array({a.x(), a.y(), a.z()});
  } else {
    for (const auto& p : result.formation.points) formation.push_back(Json::array({p.x(), p.y()}));
  }
  j["formation"] = formation;
  Json sets = Json::array();
  for (const auto& s : result.solution_sets) {
    Json e;
    e["id"] = s.id;
    e["tolerance"] = s.tolerance;
    e["min_deformation"] = s.min_deformation;
    e["quality"] = s.quality;
    e["representative"] = placement_to_json(s.representative);
    e["finger_cells"] = s.finger_cells;
    sets.push_back(std::move(e));
  }
  j["solution_sets"] = std::move(sets);
  const RobustStats& st = result.stats;
  Json stats;
  stats["workspace_cells"] = st.workspace_cells;
  stats["configuration_cells"] = st.configuration_cells;
  stats["lower_nodes_evaluated"] = st.lower_nodes_evaluated;
  stats["lower_edges_evaluated"] = st.lower_edges_evaluated;
  stats["lower_subproblems"] = st.lower_subproblems;
  stats["caging_nodes"] = st.caging_nodes;
  stats["robust_nodes"] = st.robust_nodes;
  stats["upper_cells"] = st.upper_cells;
  stats["upper_subproblems"] = st.upper_subproblems;
  stats["numerical_failures"] = st.numerical_failures;
  stats["tolerance_cap"] = st.tolerance_cap;
  if (with_timing) {
    stats["lower_seconds"] = st.lower_seconds;
    stats["upper_seconds"] = st.upper_seconds;
    stats["seconds"] = st.seconds;
  }
  j["stats"] = std::move(stats);
  return j;
}

Json robust_answer_to_json(const Placement& placement, const RobustAnswer& answer) {
  Json j;
  j["placement"] = placement_to_json(placement);
  j["deformation"] = answer.deformation;
  j["tolerance"] = answer.tolerance;
  j["caged"] = answer.caged;
  j["capped"] = answer.capped;
  j["fingers_in_outer"] = answer.fingers_in_outer;
  j["solution_set"] = answer.solution_set ? Json(*answer.solution_set) : Json(nullptr);
  return j;
}

CheckedSetting robust_checked_setting(const Object& object, const std::string& name, const RobustResult& result) {
  CheckedSetting setting;
  setting.object_path = name;
  setting.object = object;
  setting.fingers = result.fingers;
  if (result.dimension == 3) setting.formation_3d = result.formation_3d;
  else setting.formation = result.formation;
  setting.deformation_norm = result.norm;
  return setting;
}

std::vector<Claim> robust_claims(const RobustResult& result, const Placement& placement, const RobustAnswer& answer) {
  std::vector<Claim> claims;
  for (const auto& s : result.solution_sets) claims.push_back({s.id, true, s.tolerance, s.quality, s.representative});
  if (answer.caged && !answer.solution_set) claims.push_back({-1, true, answer.tolerance, 0.0, placement});
  return claims;
}

}  // namespace caging
