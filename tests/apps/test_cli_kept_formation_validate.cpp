// `caging robust --validate` and `caging combined --validate` end to end:
// the physics protocol on every set of a kept formation, the table on
// stdout, the verdicts in the JSON, bad physics options refused.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/robust_3d_shapes.h"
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

// 3D robust cages about the fixed axis: the closed slot prism's two sets
// (the formation across the room, tolerance 0.415 at p = 2, m = 8). The
// object is hinged about the axis in both engines (the claim's model: with
// a free body it swings about the line of the two fingers, a turn the
// claim says nothing about), and the monitor measures the fingers in the
// object's frame. Within: no escape, no invalid trial; exceeded: escapes.
TEST(CliKeptFormationValidate, TheClosedSlotPrismHoldsAboutItsAxis) {
  const std::string prism = write("closed_slot_prism_validate.off", caging::test::off_text(caging::test::slot_prism(true)));
  const auto r = run_json("robust " + prism + " --formation -1.4,0,0,1.4,0,0 --p 2 --m 8 --M 16 --validate --trials 3",
                          "robust_3d_validate.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("2 fingers keep the formation (-1.4, 0, 0) (1.4, 0, 0) within the p = 2 deformation tolerance, "
                       "turning about (0, 0, 1)"),
            std::string::npos)
      << r.out;
  const auto& v = r.json["validation"];
  EXPECT_EQ(v["summary"]["cages_run"].get<int>(), 2) << v.dump();
  EXPECT_EQ(v["summary"]["escapes_within_tolerance"].get<int>(), 0);
  EXPECT_EQ(v["summary"]["invalid_trials"].get<int>(), 0);
  EXPECT_EQ(v["summary"]["control_cages_escaping"].get<int>(), 2);
  EXPECT_EQ(v["dispersion"], "deformation p=2");
  for (const auto& cage : v["cages"]) {
    const double t = cage["critical_value"].get<double>();
    EXPECT_GT(t, 0.38);
    EXPECT_LE(t, 0.3923 * std::sqrt(2.0));  // p = 2: at most sqrt 2 x the p = inf truth
    const auto& setup = cage["within"]["setup"];
    EXPECT_EQ(setup["turning_axis"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
    for (const char* engine : {"mujoco", "bullet"}) {
      const auto& w = cage["within"]["engines"][engine];
      EXPECT_EQ(w["escapes"].get<int>(), 0) << engine;
      EXPECT_LE(w["max_dispersion"].get<double>(), 0.95 * t * (1 + 1e-9)) << engine;
      EXPECT_GE(w["max_dispersion"].get<double>(), 0.5 * t) << engine;  // the keys went most of the way
      EXPECT_GE(cage["exceeded"]["engines"][engine]["escapes"].get<int>(), 2) << engine;
    }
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
