// `caging combined` end to end: the sets and the query it prints and writes,
// bad input (exit 2, one line), byte-identical JSON across runs and threads.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace {

using caging::test::expect_refused_with;
using caging::test::run;
using caging::test::run_json;
using caging::test::slurp;

// Two fingers held across the maze's first chamber: 16 sets with the lower
// bound 0, the formation itself caged in the best one.
TEST(CliCombined, FormationCagesTheMaze) {
  const std::string maze = caging::test::canonical_path("maze.json");
  const auto r = run_json("combined " + maze + " --formation 6,4.6,4.6,4.4 --lambda 0.5", "combined.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("caged below"), std::string::npos) << r.out;
  EXPECT_EQ(r.json["mode"], "combined");
  EXPECT_EQ(r.json["dispersion"], "formation");
  EXPECT_EQ(r.json["lower"].get<double>(), 0.0);
  const auto& q = r.json["query"];
  EXPECT_TRUE(q["caged"].get<bool>());
  // Two fingers: lambda (d_c^2 / |p|^2 - 1) with the squeezing critical distance of the README's query (6.49).
  const double L2 = 1.4 * 1.4 + 0.2 * 0.2;
  const double dc = std::sqrt(L2 * (1.0 + q["critical_value"].get<double>() / 0.5));
  EXPECT_NEAR(dc, 6.49, 0.005);
  ASSERT_FALSE(r.json["solution_sets"].empty());
}

TEST(CliCombined, WithoutALowerBoundItIsSqueezing) {
  const std::string maze = caging::test::canonical_path("maze.json");
  const auto r = run_json("combined " + maze + " --dispersion adj2 --fingers 2 --lower -inf", "combined_adj2.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.json["squeezing"].get<bool>());
  EXPECT_EQ(r.json["lower"], "-inf");
  EXPECT_EQ(r.json["stats"]["cap"], "inf");
  EXPECT_FALSE(r.json.contains("query"));
}

TEST(CliCombined, JsonIsByteIdenticalAcrossRunsAndThreads) {
  const std::string maze = caging::test::canonical_path("maze.json");
  const std::string args = "combined " + maze + " --formation 0.8,1.8,4.2,1.8 --lambda 0.3";
  const auto a = run_json(args, "combined_a.json");
  const auto b = run_json(args + " --threads 2", "combined_b.json");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(slurp(a.json_path), slurp(b.json_path));
}

// The OMPL checker with the dispersion kept in [0, c (1 - eps)): the C
// shape's pinch (fingers 1.2 apart around its bar, lambda 0.5) gets out
// once their distance reaches sqrt 2, delta_p^2 = 0.5 (2 / 1.44 - 1); no
// escape below it, exit 0, the verdicts in the JSON.
TEST(CliCombined, CrosscheckFindsNoEscapeInsideTheInterval) {
  const std::string c_shape = caging::test::write(
      "c_shape.json", R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})");
  const auto r = run_json("combined " + c_shape + " --formation -0.1,2,1.1,2 --lower 0 --crosscheck --time 0.2",
                          "combined_checked.json");
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  ASSERT_EQ(r.json["solution_sets"].size(), 1u);
  EXPECT_NEAR(r.json["solution_sets"][0]["critical_value"].get<double>(), 0.5 * (2.0 / 1.44 - 1.0), 1e-9);
  const auto& check = r.json["crosscheck"];
  EXPECT_EQ(check["lower_bound"].get<double>(), 0.0);
  ASSERT_EQ(check["cages"].size(), 1u);
  EXPECT_EQ(check["cages"][0]["consistency"], "pass") << check.dump();
  EXPECT_NE(r.out.find("1 cages: 0 consistency failures"), std::string::npos) << r.out;
}

TEST(CliCombined, BadInputExitsTwoWithOneLine) {
  const std::string base = "combined " + caging::test::canonical_path("maze.json") + " ";
  struct Case {
    std::string args, message;
  };
  const std::vector<Case> cases{
      {"--formation 1,2,3", "--formation: 3 numbers given, an odd count"},
      {"--formation 0,0", "--formation: 1 finger(s) given, at least 2 needed"},
      {"--formation 0.8,1.8,5,5", "--formation: finger 2 is inside the object"},
      {"--formation 0.8,1.8,4.2,1.8 --placement 0.8,1.8,5,5", "--placement: finger 2 is inside the object"},
      {"--formation 0.8,1.8,4.2,1.8 --placement 0,0", "--placement: 2 numbers given, expected 4"},
      {"--formation 0.8,1.8,4.2,1.8 --lambda 1", "--lambda: 1.000000 is not in (0, 1)"},
      {"--formation 0.8,1.8,4.2,1.8 --lambda 0", "--lambda: 0.000000 is not in (0, 1)"},
      {"--formation 0.8,1.8,0.8,1.8", "--formation: all 2 fingers are at one point"},
      {"--formation 0.8,1.8,4.2,1.8 --lower x", "--lower: 'x' is not a finite number or -inf"},
      {"--formation 0.8,1.8,4.2,x", "--formation: value 4 ('x') is not a number"},
      {"--dispersion ring1 --fingers 3", "--dispersion: ring1 is not a sum of squares"},
      {"", "combined: give --formation or --dispersion"},
  };
  for (const auto& c : cases) expect_refused_with(run(base + c.args), {c.message}, c.args);
}

// A scene names the formation and the settings ("formation", "combined"):
// the same sets as the options give, the options override the scene, and a
// bad key is one line naming it.
TEST(CliCombined, ASceneGivesTheFormationAndSettings) {
  const std::string maze = caging::test::canonical_path("maze.json");
  const std::string scene = caging::test::write(
      "maze_combined.json", "{\"object\": \"" + maze +
                                "\", \"formation\": [[0.8, 1.8], [4.2, 1.8]], \"combined\": {\"lambda\": 0.3, "
                                "\"lower\": 0}}");
  const auto from_scene = run_json("combined " + scene, "combined_scene.json");
  const auto from_options = run_json("combined " + maze + " --formation 0.8,1.8,4.2,1.8 --lambda 0.3", "combined_opt.json");
  ASSERT_EQ(from_scene.code, 0) << from_scene.err;
  ASSERT_EQ(from_options.code, 0) << from_options.err;
  EXPECT_EQ(from_scene.json["lambda"].get<double>(), 0.3);
  ASSERT_GT(from_scene.json["solution_sets"].size(), 1u);
  auto same = from_scene.json;
  same["object"] = from_options.json["object"];
  EXPECT_EQ(same.dump(), from_options.json.dump());
  // --lambda overrides the scene's 0.3 (and changes the sets' critical values).
  const auto overridden = run_json("combined " + scene + " --lambda 0.5", "combined_scene_05.json");
  ASSERT_EQ(overridden.code, 0) << overridden.err;
  EXPECT_EQ(overridden.json["lambda"].get<double>(), 0.5);
  EXPECT_NE(overridden.json["solution_sets"][0]["critical_value"], from_scene.json["solution_sets"][0]["critical_value"]);
  struct Case {
    std::string keys, message;
  };
  const std::vector<Case> cases{
      {R"("formation": [[6, 4.6, 1], [4.6, 4.4, 1]])", "key 'formation': 3 coordinates per finger for a 2D object"},
      {R"("formation": [[6, 4.6], [4.6]])", "key 'formation': finger 2: expected [x, y] or [x, y, z]"},
      {R"("formation": [[6, 4.6], [4.6, "a"]])", "key 'formation': finger 2: not a finite number"},
      {R"("formation": [[6, 4.6]])", "key 'formation': expected a list of at least 2 fingers"},
      {R"("combined": {"lambda": 0.5})", "keys 'robust' and 'combined' need the key 'formation'"},
      {R"("formation": [[6, 4.6], [4.6, 4.4]], "combined": {"lambda": 2})", "key 'combined.lambda': 2 is not in (0, 1)"},
      {R"("formation": [[6, 4.6], [4.6, 4.4]], "combined": {"lower": "x"})", "key 'combined.lower': expected a number"},
      {R"("formation": [[6, 4.6], [4.6, 4.4]], "combined": {"lamda": 0.5})", "key 'combined': unknown key 'lamda'"},
      {R"("formation": [[6, 4.6], [4.6, 4.4]], "robust": {"m": 0})", "key 'robust.m': expected an integer from 1"},
      {R"("formation": [[6, 4.6], [4.6, 4.4]], "finger_radius": 0.1)", "combined caging takes an exact object"},
      {R"("formation": [[6, 4.6], [5, 5]])", "key 'formation': finger 2 is inside the object"},
      {R"("formation": [[6, 4.6], [6, 4.6]])", "key 'formation': all 2 fingers are at one point"},
      {R"("formation": [[6, 4.6], [4.6, 4.4]], "constraints": [{"type": "maxdist", "fingers": [1, 2], "value": 3}])",
       "combined caging takes no finger constraints"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const std::string bad = caging::test::write("bad_combined_" + std::to_string(k) + ".json",
                                                "{\"object\": \"" + maze + "\", " + cases[k].keys + "}");
    expect_refused_with(run("combined " + bad), {cases[k].message}, cases[k].keys);
  }
}

}  // namespace
