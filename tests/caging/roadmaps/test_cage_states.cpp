// The cage states of section 2.4: the grasps squeezing (stretching) converges
// to inside each two-finger solution set, and which configuration cells lead
// to one grasp alone.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "caging/roadmaps/bottleneck_graph.h"
#include "caging/roadmaps/two_finger.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

// Two basins under a peak (2), a plateau (0 and 6 at 1, joined at 1), a
// vertex whose least point is interior (7: its edge is above it), all below
// the exit's saddle at 10:
//   4 (0.5) -2- 3 (2) -3- 2 (3) -3- 1 (2) -2- 0 (1) =1= 6 (1)
//   0 -2.5- 7 (1.5), 2 -10- exit 5
TEST(CageStates, DescentsOnAHandMadeRoadmap) {
  BottleneckGraph g;
  for (double v : {1.0, 2.0, 3.0, 2.0, 0.5}) g.add_vertex(v, false);
  g.add_vertex(10.0, true);  // 5
  g.add_vertex(1.0, false);  // 6
  g.add_vertex(1.5, false);  // 7
  g.edges = {{0, 1, 2.0}, {1, 2, 3.0}, {2, 3, 3.0}, {3, 4, 2.0}, {2, 5, 10.0}, {0, 6, 1.0}, {0, 7, 2.5}};
  const BottleneckSolution s = solve_bottleneck(g, 1e-12);
  ASSERT_EQ(s.set_count, 1);
  const DescentStates d = descent_states(g, s, 1e-12);
  // Minima by value: vertex 4 (0.5), the plateau {0, 6} (1, lowest vertex 0), vertex 7 (1.5).
  ASSERT_EQ(d.minimum_vertex, (std::vector<int>{4, 0, 7}));
  EXPECT_EQ(d.minimum_set, (std::vector<int>{0, 0, 0}));
  EXPECT_EQ(d.minimum_of_vertex, (std::vector<int>{1, 1, DescentStates::kSeveral, 0, 0, DescentStates::kNotCaging,
                                                   1, 2}));
}

// The C shape's one squeezing cage has one grasp, its representative (the
// fingers 1 apart across the bar), and every cell of the set leads to it.
TEST(CageStates, CShapeSqueezesIntoItsOneGrasp) {
  const TwoFingerCaging caging(test::c_shape());
  ASSERT_EQ(caging.result().solution_sets.size(), 1u);
  const SolutionSet& set = caging.result().solution_sets.front();
  ASSERT_EQ(set.grasps.size(), 1u);
  EXPECT_NEAR(set.grasps[0].dispersion, 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(set.grasps[0].dispersion, set.representative_dispersion);
  for (int f = 0; f < 2; ++f) EXPECT_EQ(set.grasps[0].placement[f], set.representative[f]);
  EXPECT_GT(set.grasps[0].unique_cells, 0);
  EXPECT_EQ(set.ambiguous_cells, 0);
  const auto answer = caging.query({Eigen::Vector2d(1.1, 2.0), Eigen::Vector2d(-0.1, 2.0)});
  ASSERT_TRUE(answer.squeeze.caged);
  ASSERT_TRUE(answer.squeeze.grasp.has_value());
  EXPECT_EQ(*answer.squeeze.grasp, 0);
  EXPECT_FALSE(caging.query({Eigen::Vector2d(5, 5), Eigen::Vector2d(-1, -1)}).squeeze.grasp.has_value());
}

// Every grasp of the maze is a local minimum (squeeze) or maximum (stretch)
// of the distance among free placements: no small free perturbation of the
// two fingers takes the distance past it. Grasps lie in their set, between
// its representative's dispersion and the critical value.
TEST(CageStates, MazeGraspsAreLocalExtremaOfTheDistance) {
  const Object maze = test::canonical("maze.json");
  const TwoFingerCaging caging(maze);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int grasps = 0, multi = 0;
  for (const auto& set : caging.result().solution_sets) {
    ASSERT_FALSE(set.grasps.empty()) << "set " << set.id;
    multi += set.grasps.size() > 1;
    const double sign = set.mode == CageMode::kSqueeze ? 1.0 : -1.0;
    EXPECT_DOUBLE_EQ(set.grasps.front().dispersion, set.representative_dispersion) << "set " << set.id;
    for (const auto& g : set.grasps) {
      ++grasps;
      const Vec2 a(g.placement[0](0), g.placement[0](1)), b(g.placement[1](0), g.placement[1](1));
      const double d = (a - b).norm();
      EXPECT_NEAR(d, g.dispersion, 1e-9);
      EXPECT_GE(sign * (d - set.representative_dispersion), -1e-9);
      EXPECT_LT(sign * (d - set.critical_value), 0.0);
      for (int k = 0; k < 300; ++k) {
        const Vec2 a2 = a + 1e-3 * Vec2(u(rng), u(rng)), b2 = b + 1e-3 * Vec2(u(rng), u(rng));
        if (test::strictly_inside(maze, a2) || test::strictly_inside(maze, b2)) continue;
        EXPECT_GE(sign * ((a2 - b2).norm() - d), -1e-9) << "set " << set.id << " grasp at " << a.transpose() << ", "
                                                        << b.transpose();
      }
    }
  }
  EXPECT_EQ(grasps, 64);  // measured; the maze's chambers hold several grasps per cage
  EXPECT_GE(multi, 6);
}

// Rigid motions and scaling move the grasps with the object.
TEST(CageStates, GraspsFollowRigidMotionAndScaling) {
  const Object maze = test::canonical("maze.json");
  const double angle = 0.6, scale = 2.5;
  const Vec2 shift(3.0, -1.0);
  const TwoFingerCaging a(maze), b(test::transformed(maze, angle, shift, scale));
  const auto& sa = a.result().solution_sets;
  const auto& sb = b.result().solution_sets;
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t k = 0; k < sa.size(); ++k) {
    ASSERT_EQ(sa[k].grasps.size(), sb[k].grasps.size()) << "set " << k;
    for (std::size_t i = 0; i < sa[k].grasps.size(); ++i)
      EXPECT_NEAR(sb[k].grasps[i].dispersion, scale * sa[k].grasps[i].dispersion, 1e-7 * scale) << "set " << k;
  }
}

}  // namespace
}  // namespace caging
