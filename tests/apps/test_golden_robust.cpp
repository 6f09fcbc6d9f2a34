// Golden results of robust caging (tests/golden/robust/*.json): the settings
// below recomputed with the library and compared with the stored numbers.
// CAGING_REGENERATE_GOLDEN=1 rewrites the files instead (review the diff).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "caging/io/json.h"
#include "caging/io/robust_json.h"
#include "caging/roadmaps/robust_caging.h"
#include "support/golden_files.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

struct Setting {
  std::string file;    // tests/golden/robust/<file>
  std::string object;  // scenes/objects/<object>
  std::vector<Eigen::Vector2d> formation;
  DeformationNorm norm;
  int m;
  int M;
  std::vector<Eigen::Vector3d> formation_3d = {};  // a 3D object's formation, turning about z
};

std::vector<Setting> settings() {
  const std::vector<Eigen::Vector2d> across{{0.8, 1.8}, {4.2, 1.8}};  // the maze's first chamber, stretched
  // The hexagonal plate's squeezing grasp (its pregrasp): two fingers on a vertical line.
  const std::vector<Eigen::Vector3d> pinch{{0.6, -1.03923, 0.4}, {0.6, -1.03923, 0.0}};
  return {{"maze.2f-pinf-m16-M64.json", "maze.json", across, DeformationNorm::kInf, 16, 64},
          {"maze.2f-p1-m8-M16.json", "maze.json", across, DeformationNorm::kOne, 8, 16},
          {"maze.2f-p2-m8-M16.json", "maze.json", across, DeformationNorm::kTwo, 8, 16},
          {"hexagon.2f-p2-m4-M8-axis-z.json", "hexagon.off", {}, DeformationNorm::kTwo, 4, 8, pinch}};
}

// What is compared: the sets' numbers and the formation's own tolerance
// (cells and subproblem counts name the decomposition, not the cages).
Json summary(const Setting& s) {
  RobustOptions o;
  o.formation.points = s.formation;
  o.formation_3d.points = s.formation_3d;
  o.norm = s.norm;
  o.m = s.m;
  o.M = s.M;
  const RobustCaging rc(test::canonical(s.object), o);
  Placement grasp;
  for (const auto& p : s.formation) grasp.push_back(Eigen::VectorXd(p));
  for (const auto& p : s.formation_3d) grasp.push_back(Eigen::VectorXd(p));
  Json full = robust_to_json(rc.result(), s.object, /*with_timing=*/false);
  Json j;
  j["object"] = s.object;
  j["formation"] = full["formation"];
  j["p"] = full["p"];
  if (full.contains("axis")) j["axis"] = full["axis"];
  j["m"] = s.m;
  j["M"] = s.M;
  Json sets = Json::array();
  for (const auto& e : full["solution_sets"])
    sets.push_back({{"tolerance", e["tolerance"]}, {"min_deformation", e["min_deformation"]}, {"quality", e["quality"]}});
  j["solution_sets"] = sets;
  j["grasp_tolerance"] = rc.query(grasp).tolerance;
  return j;
}

std::string path_of(const Setting& s) { return std::string(CAGING_SOURCE_DIR) + "/tests/golden/robust/" + s.file; }

class RobustGolden : public ::testing::TestWithParam<Setting> {};

TEST_P(RobustGolden, MatchesTheStoredNumbers) {
  const Setting& s = GetParam();
  const Json now = summary(s);
  const auto stored = test::golden_or_regenerate(path_of(s), now);
  if (!stored) GTEST_SKIP() << "regenerated or missing: " << s.file;
  const nlohmann::json& golden = *stored;
  // Solver noise is ~1e-9 (object units); 1e-6 relative of the object's scale.
  const double tol = 1e-6 * 10.0;
  EXPECT_NEAR(now["grasp_tolerance"].get<double>(), golden["grasp_tolerance"].get<double>(), tol) << s.file;
  ASSERT_EQ(now["solution_sets"].size(), golden["solution_sets"].size()) << s.file;
  for (std::size_t k = 0; k < golden["solution_sets"].size(); ++k)
    for (const char* key : {"tolerance", "min_deformation", "quality"})
      EXPECT_NEAR(now["solution_sets"][k][key].get<double>(), golden["solution_sets"][k][key].get<double>(), tol)
          << s.file << ": set " << k << " " << key;
}

INSTANTIATE_TEST_SUITE_P(Canonical, RobustGolden, ::testing::ValuesIn(settings()),
                         [](const auto& info) { return test::golden_test_name(info.param.file); });

}  // namespace
}  // namespace caging
