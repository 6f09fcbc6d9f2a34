// `caging robust --validate` and `caging combined --validate` end to end:
// the physics protocol on every set of a kept formation, the table on
// stdout, the verdicts in the JSON, bad physics options refused.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/scratch_cli.h"

namespace {

using caging::test::expect_refused_with;
using caging::test::run;
using caging::test::run_json;
using caging::test::write;

const char* kCShape = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})";

// The C shape's pinch (lambda 0.5, lower 0): one set, critical 0.5 (2 / 1.44
// - 1); 0.02-radius fingers (the default 0.02 L needs more than the exceeded
// level to get round the bar, test_validation_kept_formation.cpp).
TEST(CliKeptFormationValidate, TheCombinedPinchHoldsWithinAndEscapesExceeded) {
  const std::string c_shape = write("c_shape_validate.json", kCShape);
  const auto r = run_json("combined " + c_shape +
                              " --formation -0.1,2,1.1,2 --lower 0 --validate --trials 3 --finger-radius 0.02 --seed 7",
                          "combined_validate.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("2 fingers keep the formation dispersion (lambda 0.5) in [0, critical)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("summary: 1 cages run, 0 untestable; escapes within tolerance: 0"), std::string::npos) << r.out;
  const auto& v = r.json["validation"];
  EXPECT_EQ(v["seed"].get<int>(), 7);
  EXPECT_EQ(v["trials"].get<int>(), 3);
  EXPECT_EQ(v["lower_bound"].get<double>(), 0.0);
  EXPECT_EQ(v["summary"]["escapes_within_tolerance"].get<int>(), 0);
  EXPECT_EQ(v["summary"]["invalid_trials"].get<int>(), 0);
  EXPECT_EQ(v["summary"]["control_cages_escaping"].get<int>(), 1);
  ASSERT_EQ(v["cages"].size(), 1u);
  const auto& cage = v["cages"][0];
  const double c = 0.5 * (2.0 / 1.44 - 1.0);
  EXPECT_NEAR(cage["critical_value"].get<double>(), c, 1e-9);
  const auto& setup = cage["within"]["setup"];
  EXPECT_NEAR(setup["floor"].get<double>(), 0.05 * c, 1e-12);
  EXPECT_NEAR(setup["bound"].get<double>(), 0.95 * c, 1e-12);
  for (const char* engine : {"mujoco", "bullet"}) {
    const auto& w = cage["within"]["engines"][engine];
    EXPECT_EQ(w["trials"].get<int>(), 3) << engine;
    EXPECT_EQ(w["escapes"].get<int>(), 0) << engine;
    EXPECT_LE(w["max_dispersion"].get<double>(), 0.95 * c * (1 + 1e-9)) << engine;
    EXPECT_GE(w["min_dispersion"].get<double>(), 0.05 * c * (1 - 1e-9)) << engine;
    const auto& x = cage["exceeded"]["engines"][engine];
    EXPECT_GE(x["escapes"].get<int>(), 2) << engine;
    EXPECT_LE(x["max_dispersion"].get<double>(), 1.75 * c * (1 + 1e-9)) << engine;
  }
}

TEST(CliKeptFormationValidate, BadPhysicsOptionsExitTwoWithOneLine) {
  const std::string c_shape = write("c_shape_validate.json", kCShape);
  const std::string combined = "combined " + c_shape + " --formation -0.1,2,1.1,2 --validate ";
  expect_refused_with(run(combined + "--engine ode"), {"--engine"}, "an unknown engine");
  expect_refused_with(run(combined + "--trials 0"), {"--trials"}, "no trials");
  const std::string robust = "robust " + c_shape + " --formation -0.1,2,1.1,2 --validate ";
  expect_refused_with(run(robust + "--seconds 0"), {"--seconds"}, "no time");
  expect_refused_with(run(robust + "--margin 0.95"), {"--margin"}, "a margin beyond the range");
  expect_refused_with(run("robust " + c_shape + " --pregrasps squeeze --validate"), {"--pregrasps: not with --validate"},
                      "pregrasps are not validated");
}

}  // namespace
