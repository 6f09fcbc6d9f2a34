// Golden results of combined caging (tests/golden/combined/*.json): the
// settings below recomputed with the library and compared with the stored
// numbers. CAGING_REGENERATE_GOLDEN=1 rewrites the files instead (review the diff).
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "caging/io/combined_json.h"
#include "caging/io/json.h"
#include "caging/roadmaps/combined_caging.h"
#include "support/golden_files.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

struct Setting {
  std::string file;    // tests/golden/combined/<file>
  std::string object;  // scenes/objects/<object>
  std::vector<Eigen::Vector2d> formation;
  double lambda;
  double lower;
};

std::vector<Setting> settings() {
  const std::vector<Eigen::Vector2d> across{{0.8, 1.8}, {4.2, 1.8}};  // the maze's first chamber, stretched
  const std::vector<Eigen::Vector2d> triangle{{-2.0, 0.0}, {2.0, 0.5}, {0.0, 2.5}};
  const double none = -std::numeric_limits<double>::infinity();
  return {{"maze.2f-l05-a0.json", "maze.json", across, 0.5, 0.0},
          {"maze.2f-l05-none.json", "maze.json", across, 0.5, none},
          {"star.2f-l09-a0.json", "star.json", across, 0.9, 0.0},
          {"convex_polygon.3f-l05-a0.json", "convex_polygon.json", triangle, 0.5, 0.0}};
}

// What is compared: the sets' numbers (cells and subproblem counts name the
// decomposition, not the cages).
Json summary(const Setting& s) {
  CombinedOptions o;
  o.formation = s.formation;
  o.lambda = s.lambda;
  o.lower = s.lower;
  const CombinedCaging cc(test::canonical(s.object), o);
  Json full = combined_to_json(cc.result(), s.object, /*with_timing=*/false);
  Json j;
  j["object"] = s.object;
  j["formation"] = full["formation"];
  j["lambda"] = s.lambda;
  j["lower"] = full["lower"];
  Json sets = Json::array();
  for (const auto& e : full["solution_sets"])
    sets.push_back({{"critical_value", e["critical_value"]}, {"min_dispersion", e["min_dispersion"]}, {"quality", e["quality"]}});
  j["solution_sets"] = sets;
  return j;
}

std::string path_of(const Setting& s) { return std::string(CAGING_SOURCE_DIR) + "/tests/golden/combined/" + s.file; }

class CombinedGolden : public ::testing::TestWithParam<Setting> {};

TEST_P(CombinedGolden, MatchesTheStoredNumbers) {
  const Setting& s = GetParam();
  const Json now = summary(s);
  const auto stored = test::golden_or_regenerate(path_of(s), now);
  if (!stored) GTEST_SKIP() << "regenerated or missing: " << s.file;
  const nlohmann::json& golden = *stored;
  const double tol = 1e-6;  // solver noise is ~1e-9
  ASSERT_EQ(now["solution_sets"].size(), golden["solution_sets"].size()) << s.file;
  for (std::size_t k = 0; k < golden["solution_sets"].size(); ++k)
    for (const char* key : {"critical_value", "min_dispersion", "quality"})
      EXPECT_NEAR(now["solution_sets"][k][key].get<double>(), golden["solution_sets"][k][key].get<double>(), tol)
          << s.file << ": set " << k << " " << key;
}

INSTANTIATE_TEST_SUITE_P(Canonical, CombinedGolden, ::testing::ValuesIn(settings()),
                         [](const auto& info) { return test::golden_test_name(info.param.file); });

}  // namespace
}  // namespace caging
