// `caging robust` end to end: the tolerance it prints and writes, bad input
// (exit 2, one line), byte-identical JSON across runs.
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/robust_3d_shapes.h"
#include "support/scratch_cli.h"

namespace {

using caging::test::expect_refused_with;
using caging::test::run;
using caging::test::run_json;
using caging::test::slurp;
using caging::test::write;

// The slot box of tests/caging/roadmaps/test_robust_caging.cpp: a cavity
// 3 x 1 under a slot 0.5 wide.
const char* kSlotBox =
    R"({"dimension": 2, "polygons": [[[-2,-1],[2,-1],[2,1],[0.25,1],[0.25,0.5],[1.5,0.5],[1.5,-0.5],[-1.5,-0.5],[-1.5,0.5],[-0.25,0.5],[-0.25,1],[-2,1]]]})";

TEST(CliRobust, ToleranceOfTheFormationAsPlaced) {
  const std::string object = write("slot_box.json", kSlotBox);
  const auto r = run_json("robust " + object + " --formation -1.4,0,1.4,0 --p inf --m 16 --M 64", "robust.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("caged (set"), std::string::npos) << r.out;
  const auto& q = r.json["query"];
  // (2.8 cos(pi/16) - sqrt(4.0625)) / 2 = 0.3653 <= tolerance <= (2.8 - sqrt(4.0625)) / 2 = 0.3922.
  EXPECT_GE(q["tolerance"].get<double>(), 0.3653);
  EXPECT_LE(q["tolerance"].get<double>(), 0.3923);
  EXPECT_TRUE(q["caged"].get<bool>());
  EXPECT_EQ(r.json["solution_sets"].size(), 2u);
  EXPECT_EQ(r.json["p"], "inf");
}

TEST(CliRobust, AnotherPlacementIsRated) {
  const std::string object = write("slot_box.json", kSlotBox);
  const auto r = run_json("robust " + object + " --formation -1.4,0,1.4,0 --p 2 --m 8 --M 16 --placement -1.4,3,1.4,3",
                          "robust_above.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(r.json["query"]["caged"].get<bool>());
  EXPECT_LT(r.json["query"]["tolerance"].get<double>(), 1e-6);
}

TEST(CliRobust, JsonIsByteIdenticalAcrossRuns) {
  const std::string object = write("slot_box.json", kSlotBox);
  const std::string args = "robust " + object + " --formation -1.4,0,1.4,0 --p 1 --m 8 --M 16";
  const auto a = run_json(args, "robust_a.json");
  const auto b = run_json(args, "robust_b.json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(slurp(a.json_path), slurp(b.json_path));
}

// The OMPL checker on every set: no escape while the deformation stays
// below 0.9 x the tolerance (exit 0), the verdicts in the JSON.
TEST(CliRobust, CrosscheckFindsNoEscapeBelowAnyTolerance) {
  const std::string object = write("slot_box.json", kSlotBox);
  const auto r = run_json("robust " + object + " --formation -1.4,0,1.4,0 --p 2 --m 16 --M 64 --crosscheck --time 0.3",
                          "robust_checked.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("2 cages: 0 consistency failures"), std::string::npos) << r.out;
  const auto& check = r.json["crosscheck"];
  EXPECT_EQ(check["eps"].get<double>(), 0.1);
  EXPECT_EQ(check["dispersion"], "deformation p=2");
  ASSERT_EQ(check["cages"].size(), 2u);
  for (const auto& c : check["cages"]) {
    EXPECT_EQ(c["consistency"], "pass") << c.dump();
    // (2.8 - sqrt(4.0625)) / sqrt(2) = 0.5547 is the true tolerance, the claim a lower bound of it.
    EXPECT_GT(c["critical_value"].get<double>(), 0.5);
    EXPECT_LE(c["critical_value"].get<double>(), 0.5547);
  }
}

// Cages as pregrasps: the C shape's one squeezing cage holds two fingers 1
// apart across its bar, critical sqrt 2. Kept as a formation, the grasp
// lets the object go once the fingers' distance can reach sqrt 2: each
// moving (sqrt 2 - 1) / 2 (p = inf), the two together sqrt 2 - 1 (p = 1),
// or (sqrt 2 - 1) / sqrt 2 (p = 2).
TEST(CliRobust, PregraspToleranceOfTheCShapesCageIsHandDerived) {
  const std::string object =
      write("c_shape.json", R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})");
  const double room = std::sqrt(2.0) - 1.0;
  for (const auto& [p, expected] : {std::pair{"inf", room / 2.0}, std::pair{"1", room}, std::pair{"2", room / std::sqrt(2.0)}}) {
    const auto r = run_json("robust " + object + " --pregrasps both --p " + p, std::string("pregrasps_") + p + ".json");
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_EQ(r.json["pregrasps"].size(), 1u) << r.out;
    const auto& g = r.json["pregrasps"][0];
    EXPECT_EQ(g["mode"], "squeeze");
    EXPECT_NEAR(g["critical_value"].get<double>(), std::sqrt(2.0), 1e-9);
    EXPECT_NEAR(g["distance"].get<double>(), 1.0, 1e-9);
    EXPECT_TRUE(g["query"]["caged"].get<bool>());
    EXPECT_NEAR(g["query"]["tolerance"].get<double>(), expected, 1e-6) << p;
  }
}

// The star's squeezing cages: a grasp at distance d with critical value c
// keeps the object while each finger moves less than (c - d) / 2 (p = inf),
// so the certified tolerance is at least that less the rotation pieces'
// chord gap, d (1 - cos(pi / m)), and more pieces never lower it.
TEST(CliRobust, PregraspsOfTheStarHoldAtLeastHalfTheirSqueezeRoom) {
  const std::string object = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/star.json";
  const auto coarse = run_json("robust " + object + " --pregrasps squeeze --p inf --m 8 --M 16", "pregrasps_8.json");
  const auto fine = run_json("robust " + object + " --pregrasps squeeze --p inf --m 12 --M 16", "pregrasps_12.json");
  ASSERT_EQ(coarse.code, 0) << coarse.err;
  ASSERT_EQ(fine.code, 0) << fine.err;
  ASSERT_EQ(coarse.json["pregrasps"].size(), 14u);
  ASSERT_EQ(fine.json["pregrasps"].size(), 14u);
  for (std::size_t k = 0; k < 14; ++k) {
    const auto& g8 = coarse.json["pregrasps"][k];
    const auto& g12 = fine.json["pregrasps"][k];
    const double c = g8["critical_value"].get<double>(), d = g8["distance"].get<double>();
    for (const auto& [g, m] : {std::pair{&g8, 8.0}, std::pair{&g12, 12.0}}) {
      EXPECT_TRUE((*g)["query"]["caged"].get<bool>()) << k;
      EXPECT_GE((*g)["query"]["tolerance"].get<double>(), (c - d) / 2.0 - d * (1.0 - std::cos(M_PI / m))) << k;
    }
    EXPECT_GE(g12["query"]["tolerance"].get<double>(), g8["query"]["tolerance"].get<double>() - 1e-12) << k;
  }
}

// Figure 8.9: dispersion cages converted into robust ones. The convex
// polygon's two 3-finger adj2 cages (critical c, dispersion d at the grasp)
// as formations: fingers within t of the grasp (p = inf) keep every adjacent
// distance l within 2t, so adj2 stays below c while sum (l + 2t)^2 < c; the
// true tolerance is at least that root t*, the computed one (a lower bound)
// at least t* less the chord gap D (1 - cos(pi / m)), D the formation's diameter.
TEST(CliRobust, PregraspsOfThreeFingerDispersionCages) {
  const std::string object = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/convex_polygon.json";
  const auto r = run_json(
      "robust " + object + " --pregrasps squeeze --fingers 3 --dispersion adj2 --p inf --m 32 --M 16", "pregrasps_3.json");
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(r.json["pregrasps"].size(), 2u) << r.out;
  for (const auto& g : r.json["pregrasps"]) {
    const auto& x = g["query"]["placement"];
    ASSERT_EQ(x.size(), 3u);
    std::vector<Eigen::Vector2d> p;
    for (const auto& q : x) p.emplace_back(q[0].get<double>(), q[1].get<double>());
    double sum = 0.0, sum2 = 0.0, diameter = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double l = (p[(i + 1) % 3] - p[i]).norm();
      sum += l, sum2 += l * l, diameter = std::max(diameter, l);
    }
    const double c = g["critical_value"].get<double>();
    EXPECT_NEAR(g["dispersion"].get<double>(), sum2, 1e-9);
    // 12 t^2 + 4 sum t + sum2 - c = 0.
    const double t_star = (-4.0 * sum + std::sqrt(16.0 * sum * sum - 48.0 * (sum2 - c))) / 24.0;
    const double bound = t_star - diameter * (1.0 - std::cos(M_PI / 32.0));
    ASSERT_GT(bound, 0.0);
    EXPECT_TRUE(g["query"]["caged"].get<bool>());
    EXPECT_GE(g["query"]["tolerance"].get<double>(), bound) << g.dump();
  }
  const auto stretch = run("robust " + object + " --pregrasps stretch --fingers 3");
  EXPECT_EQ(stretch.code, 2) << stretch.err;
  const auto no_pregrasps = run("robust " + object + " --formation 0,-1,1,-1 --fingers 3");
  EXPECT_EQ(no_pregrasps.code, 2) << no_pregrasps.err;
}

// 3D pregrasps about the fixed axis: the hexagonal plate's one squeezing
// cage (fingers 0.4 apart on a vertical line, critical c). A deformation
// below (c - d) / 2 keeps the fingers' distance below c, so the tolerance is
// at least that (less the pieces' chord gap), and it is the tolerance
// `--formation` gives for the representative.
TEST(CliRobust3d, PregraspsOfTheHexagonalPlateAboutTheVerticalAxis) {
  const std::string object = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/hexagon.off";
  const auto r = run_json("robust " + object + " --pregrasps squeeze --p inf --m 4 --M 8", "pregrasps_3d.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.json["axis"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
  ASSERT_EQ(r.json["pregrasps"].size(), 1u) << r.out;
  const auto& g = r.json["pregrasps"][0];
  const double c = g["critical_value"].get<double>(), d = g["distance"].get<double>();
  EXPECT_NEAR(d, 0.4, 1e-9);
  EXPECT_GT(c, 1.6);
  ASSERT_TRUE(g["query"]["caged"].get<bool>()) << g.dump();
  const double tolerance = g["query"]["tolerance"].get<double>();
  EXPECT_GE(tolerance, (c - d) / 2.0 - d * (1.0 - std::cos(M_PI / 4.0))) << g.dump();
  std::string formation;
  for (const auto& point : g["query"]["placement"])
    for (const auto& x : point) {
      char buf[40];
      std::snprintf(buf, sizeof buf, "%.17g", x.get<double>());
      if (!formation.empty()) formation += ',';
      formation += buf;
    }
  const auto f = run_json("robust " + object + " --formation " + formation + " --p inf --m 4 --M 8", "pregrasp_3d_f.json");
  ASSERT_EQ(f.code, 0) << f.err;
  EXPECT_NEAR(f.json["query"]["tolerance"].get<double>(), tolerance, 1e-9);
  expect_refused_with(run("robust " + std::string(CAGING_SOURCE_DIR) + "/scenes/objects/star.json --pregrasps squeeze "
                          "--axis z"),
                      {"--axis: for a 3D object only"}, "axis of a 2D object");
}

TEST(CliRobust, BadInputExitsTwoWithOneLine) {
  const std::string object = write("slot_box.json", kSlotBox);
  const std::string base = "robust " + object + " ";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"--formation 1,2,3", "--formation: 3 numbers given, an odd count"},
      {"--formation 0,0", "--formation: 1 finger(s) given, at least 2 needed"},
      {"--formation -1.4,0,1.8,0", "--formation: finger 2 is inside the object"},
      {"--formation -1.4,0,1.4,0 --placement -1.4,0,1.8,0", "--placement: finger 2 is inside the object"},
      {"--formation -1.4,0,1.4,0 --placement 0,0", "--placement: 2 numbers given, expected 4"},
      {"--formation -1.4,0,1.4,0 --p 3", "--p: '3' is not 1, 2 or inf"},
      {"--formation -1.4,0,1.4,0 --m 2", "--m: 2 is below 3"},
      {"--formation -1.4,0,1.4,0 --M 1", "--M: 1 is below 3"},
      {"--formation -1.4,0,1.4,nan", "--formation: value 4 is not finite"},
      {"--formation -1.4,0,1.4,x", "--formation: value 4 ('x') is not a number"},
      {"--formation 1,1,1,1", "--formation: all fingers are at one point"},
      {"--formation -1.4,0,1.4,0 --crosscheck --eps 1.5", "--eps: must be in (0, 1)"},
      {"--pregrasps squeeze --placement 0,0,1,1", "--pregrasps: not with --crosscheck or --placement"},
      {"--p 2", "robust: give --formation (or --pregrasps"},
      {"--formation -1.4,0,1.4,0 --crosscheck --time 0", "--time: must be a positive number of seconds"},
  };
  for (const auto& c : cases) expect_refused_with(run(base + c.args), {c.message}, c.args);
}

// 3D with the rotation about z: the slot box extruded and closed at both
// ends (tests/caging/roadmaps/test_robust_caging_3d.cpp: its 2D tolerance).
std::string closed_prism() { return write("closed_slot_prism.off", caging::test::off_text(caging::test::slot_prism(true))); }

TEST(CliRobust3d, ClosedSlotPrismKeepsThe2dToleranceAndWritesTheAxis) {
  const std::string object = closed_prism();
  const auto r = run_json("robust " + object + " --formation -1.4,0,0,1.4,0,0 --axis z --p inf --m 8 --M 16", "robust_3d.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto& q = r.json["query"];
  // (2.8 cos(pi/8) - sqrt(4.0625)) / 2 = 0.2857 <= tolerance <= (2.8 - sqrt(4.0625)) / 2 = 0.3922.
  EXPECT_GE(q["tolerance"].get<double>(), 0.2857);
  EXPECT_LE(q["tolerance"].get<double>(), 0.3923);
  EXPECT_TRUE(q["caged"].get<bool>());
  EXPECT_EQ(r.json["axis"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
  EXPECT_EQ(r.json["formation"][1].size(), 3u);
  ASSERT_EQ(r.json["solution_sets"].size(), 2u);
  EXPECT_EQ(r.json["solution_sets"][0]["representative"][0].size(), 3u);
  // The axis as a vector, not normalized: the same run.
  const auto v = run_json("robust " + object + " --formation -1.4,0,0,1.4,0,0 --axis 0,0,2 --p inf --m 8 --M 16", "robust_3d_v.json");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(slurp(r.json_path), slurp(v.json_path));
}

// A scene gives the object, the formation and the settings ("formation",
// "robust"): the same result as the options, the options override the
// scene, bad keys are one line naming them; 3D with the axis in the scene.
TEST(CliRobust, ASceneGivesTheFormationAndSettings) {
  const std::string object = write("slot_box.json", kSlotBox);
  const std::string scene = write(
      "slot_scene.json", R"({"object": "slot_box.json", "formation": [[-1.4, 0], [1.4, 0]], "robust": {"p": "inf", "m": 16, "M": 64}})");
  const auto from_scene = run_json("robust " + scene, "robust_scene.json");
  const auto from_options = run_json("robust " + object + " --formation -1.4,0,1.4,0 --p inf --m 16 --M 64", "robust_opt.json");
  ASSERT_EQ(from_scene.code, 0) << from_scene.err;
  ASSERT_EQ(from_options.code, 0) << from_options.err;
  EXPECT_EQ(from_scene.json["p"], "inf");
  EXPECT_GE(from_scene.json["query"]["tolerance"].get<double>(), 0.3653);
  auto same = from_scene.json;
  same["object"] = from_options.json["object"];
  EXPECT_EQ(same.dump(), from_options.json.dump());
  const auto overridden = run_json("robust " + scene + " --p 2 --m 8", "robust_scene_p2.json");
  ASSERT_EQ(overridden.code, 0) << overridden.err;
  EXPECT_EQ(overridden.json["p"], "2");
  EXPECT_EQ(overridden.json["m"], 8);
  EXPECT_EQ(overridden.json["M"], 64);
  const std::string prism = write("closed_slot_prism_scene.off", caging::test::off_text(caging::test::slot_prism(true)));
  const std::string scene_3d = write("prism_scene.json", R"({"object": "closed_slot_prism_scene.off", "formation": [[-1.4, 0, 0], [1.4, 0, 0]], "robust": {"p": "inf", "m": 8, "M": 16, "axis": [0, 0, 2]}})");
  const auto r3 = run_json("robust " + scene_3d, "robust_scene_3d.json");
  ASSERT_EQ(r3.code, 0) << r3.err;
  EXPECT_EQ(r3.json["axis"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
  EXPECT_GE(r3.json["query"]["tolerance"].get<double>(), 0.2857);
  // Shape bounds as the scene's object: the same as --inner / --outer.
  const std::string po = std::string(CAGING_SOURCE_DIR) + "/scenes/partial_observation/";
  const std::string bounded = write("bounded_robust_scene.json", "{\"object\": {\"inner\": \"" + po +
                                                                     "observed.json\", \"outer\": \"" + po +
                                                                     "observed_plus_unseen.json\"}, \"formation\": [[0, 0], [1, 0]]}");
  const auto b1 = run_json("robust " + bounded, "robust_bounded_scene.json");
  const auto b2 = run_json("robust --inner " + po + "observed.json --outer " + po +
                               "observed_plus_unseen.json --formation 0,0,1,0",
                           "robust_bounded_options.json");
  ASSERT_EQ(b1.code, 0) << b1.err;
  ASSERT_EQ(b2.code, 0) << b2.err;
  ASSERT_EQ(b1.json["solution_sets"].size(), 2u);
  auto b1_same = b1.json;
  b1_same["object"] = b2.json["object"];
  EXPECT_EQ(b1_same.dump(), b2.json.dump());
  struct Case {
    std::string keys, message;
  };
  const std::vector<Case> cases{
      {R"("formation": [[-1.4, 0], [1.4, 0]], "robust": {"p": 3})", "key 'robust.p': expected 1, 2 or \"inf\", got 3"},
      {R"("formation": [[-1.4, 0], [1.4, 0]], "robust": {"m": 2})", "key 'robust.m': 2 is below 3"},
      {R"("formation": [[-1.4, 0], [1.4, 0]], "robust": {"M": 1})", "key 'robust.M': 1 is below 3"},
      {R"("formation": [[-1.4, 0], [1.4, 0]], "robust": {"axis": "w"})", "key 'robust.axis': expected"},
      {R"("formation": [[-1.4, 0], [1.4, 0]], "robust": {"axis": "z"})", "--axis: for a 3D object only"},
      {R"("formation": [[-1.4, 0], [1.8, 0]])", "key 'formation': finger 2 is inside the object"},
      {R"("formation": [[-1.4, 0], [1.4, 0]], "finger_radius": 0.1)", "robust caging takes no finger radius"},
      {R"("robust": {"p": 2})", "keys 'robust' and 'combined' need the key 'formation'"},
      {R"("formation": [[-1.4, 0], [1.4, 0]], "robust": {"q": 2})", "key 'robust': unknown key 'q'"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string bad =
        write("bad_robust_scene_" + std::to_string(k) + ".json", R"({"object": "slot_box.json", )" + cases[k].keys + "}");
    expect_refused_with(run("robust " + bad), {cases[k].message}, cases[k].keys);
  }
  expect_refused_with(run("robust " + object), {"robust: give --formation (or --pregrasps, or a scene"}, "no formation");
}

TEST(CliRobust3d, JsonIsByteIdenticalAcrossThreads) {
  const std::string object = closed_prism();
  const std::string args = "robust " + object + " --formation -1.4,0,0.2,1.4,0,0.2 --p 2 --m 8 --M 16";
  const auto a = run_json(args, "robust_3d_a.json");
  const auto b = run_json(args + " --threads 2", "robust_3d_b.json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(slurp(a.json_path), slurp(b.json_path));
}

// The OMPL checker, told the 3D formation and its axis only: no escape while
// the deformation stays below 0.9 x each tolerance.
TEST(CliRobust3d, CrosscheckFindsNoEscapeBelowTheTolerance) {
  const std::string object = closed_prism();
  const auto r = run_json("robust " + object + " --formation -1.4,0,0,1.4,0,0 --p inf --m 8 --M 16 --crosscheck --time 0.3",
                          "robust_3d_check.json");
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  std::printf("%s", r.out.c_str());
  EXPECT_NE(r.out.find("2 cages: 0 consistency failures"), std::string::npos) << r.out;
  const auto& check = r.json["crosscheck"];
  EXPECT_EQ(check["dispersion"], "deformation p=inf");
  ASSERT_EQ(check["cages"].size(), 2u);
  for (const auto& c : check["cages"]) EXPECT_EQ(c["consistency"], "pass") << c.dump();
}

TEST(CliRobust3d, BadInputExitsTwoWithOneLine) {
  const std::string object = closed_prism();
  const std::string base = "robust " + object + " ";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"--formation -1.4,0,1.4,0", "--formation: 4 numbers given, expected 3 per finger (x,y,z for a 3D object)"},
      {"--formation 0,0,0", "--formation: 1 finger(s) given, at least 2 needed"},
      {"--formation -1.4,0,0,1.8,0,0", "--formation: finger 2 is inside the object"},
      {"--formation -1.4,0,0,1.4,0,0 --placement -1.4,0,0,1.4,0.7,0", "--placement: finger 2 is inside the object"},
      {"--formation -1.4,0,0,1.4,0,0 --placement -1.4,0,1.4,0", "--placement: 4 numbers given, expected 6"},
      {"--formation -1.4,0,0,1.4,0,inf", "--formation: value 6 is not finite"},
      {"--formation -1.4,0,0,1.4,0,0 --axis 0,0,0", "--axis: the zero vector is no axis"},
      {"--formation -1.4,0,0,1.4,0,0 --axis 1,nan,0", "--axis: not finite"},
      {"--formation -1.4,0,0,1.4,0,0 --axis 1,2", "--axis: '1,2' is not x, y, z or ax,ay,az"},
      {"--formation 1,1,1,1,1,1", "--formation: all fingers are at one point"},
  };
  for (const auto& c : cases) expect_refused_with(run(base + c.args), {c.message}, c.args);
  // An axis for a 2D object.
  const std::string slot = write("slot_box.json", kSlotBox);
  expect_refused_with(run("robust " + slot + " --formation -1.4,0,1.4,0 --axis z"), {"--axis: for a 3D object only"}, "2D axis");
}

}  // namespace
