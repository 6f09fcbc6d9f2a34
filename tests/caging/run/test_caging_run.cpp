// The core's facade (caging/run/caging_run.h): a request's overrides on a scene,
// the choice between the two-finger and n-finger roadmaps, queries, and that
// the embedded default object is the maze.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "caging/run/caging_run.h"
#include "caging/support/error.h"
#include "caging/io/result_json.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

const std::string kObjects = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/";

TEST(CagingRun, DefaultObjectIsTheMazeFile) {
  CageRequest embedded;
  CageRequest file;
  file.object = kObjects + "maze.json";
  const Scene a = load_scene_for(embedded), b = load_scene_for(file);
  EXPECT_EQ(a.object_path, "embedded:maze.json");
  EXPECT_EQ(std::string(default_object_name()), "maze.json");
  const CagingRun ra(a, embedded), rb(b, file);
  ASSERT_EQ(ra.result().solution_sets.size(), 54u);  // README: the maze's sets, squeeze and stretch
  EXPECT_EQ(dump_json(cages_to_json(ra.result(), "x", false)), dump_json(cages_to_json(rb.result(), "x", false)));
  EXPECT_NEAR(ra.result().solution_sets[0].critical_value, 6.49, 5e-3);
  CageRequest required;
  required.object_required = true;
  EXPECT_THROW((void)load_scene_for(required), InputError);
}

TEST(CagingRun, RequestOverridesTheScene) {
  Scene scene;
  scene.object = test::c_shape();
  scene.object_path = "c";
  CageRequest r;
  r.fingers = 3;
  r.constraints = {"maxdist 1 2 3"};
  const Scene s = apply_request(scene, r);
  EXPECT_EQ(s.fingers, 3);
  EXPECT_EQ(s.dispersion, "adj2");  // more than two fingers: the distance becomes adj2
  ASSERT_EQ(s.max_distances.size(), 1u);
  EXPECT_EQ(s.max_distances[0].j, 1);
  EXPECT_FALSE(two_finger_scene(s));
  EXPECT_TRUE(two_finger_scene(apply_request(scene, CageRequest{})));
  r.fingers = 9;
  EXPECT_THROW((void)apply_request(scene, r), InputError);
}

TEST(CagingRun, ChoosesTheRoadmapAndChecksPlacements) {
  Scene scene;
  scene.object = test::c_shape();
  scene.object_path = "c";
  CageRequest two;
  const CagingRun a(apply_request(scene, two), two);
  EXPECT_TRUE(a.notes().empty());
  ASSERT_FALSE(a.result().solution_sets.empty());
  CageRequest three;
  three.fingers = 3;
  three.mode = "both";
  const CagingRun b(apply_request(scene, three), three);
  EXPECT_EQ(b.result().fingers, 3);
  ASSERT_EQ(b.notes().size(), 1u);  // stretching is not computed for n fingers
  EXPECT_NE(b.notes()[0].find("stretching is not computed"), std::string::npos);
  // A representative is caged below its set's critical value; a wrong size is bad input.
  const SolutionSet& set = a.result().solution_sets[0];
  const auto answer = a.query(set.representative);
  const auto& mode = set.mode == CageMode::kSqueeze ? answer.squeeze : answer.stretch;
  ASSERT_TRUE(mode.caged);
  EXPECT_NEAR(*mode.critical_value, set.critical_value, 1e-9);
  EXPECT_THROW((void)a.query(Placement{set.representative[0]}), InputError);
  EXPECT_THROW((void)b.query(set.representative), InputError);
  three.mode = "stretch";
  EXPECT_THROW((void)CagingRun(apply_request(scene, three), three), InputError);
}

TEST(CagingRun, AnnouncesLargeRoadmapsAndRefusesTooLargeOnes) {
  CageRequest r;
  r.object = kObjects + "convex_polyhedron.off";
  r.fingers = 5;
  r.decomposition = "merged";
  r.max_subproblems = 1e5;  // the merged partition needs about 2.3e6
  const Scene scene = load_scene_for(r);
  try {
    (void)CagingRun(scene, r);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("over the limit of 1e+05"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace caging
