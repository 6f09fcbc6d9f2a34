// Robust caging (thesis chapter VIII): tolerances and solution sets of a
// formation, against hand-derived values, monotonicity in m, invariances.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "caging/roadmaps/robust_caging.h"
#include "caging/support/error.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using V = Eigen::Vector2d;

// A closed box with a cavity [-1.5, 1.5] x [-0.5, 0.5] open through a slot
// x in [-0.25, 0.25] in its top wall (y in [0.5, 1]).
std::vector<V> slot_box() {
  return {V(-2, -1), V(2, -1), V(2, 1), V(0.25, 1), V(0.25, 0.5), V(1.5, 0.5), V(1.5, -0.5), V(-1.5, -0.5),
          V(-1.5, 0.5), V(-0.25, 0.5), V(-0.25, 1), V(-2, 1)};
}

// Two fingers 2.8 apart stretched across the cavity. For two fingers
// delta_inf = |(|x_1 - x_2| - L)| / 2. To escape, one finger must pass the
// slot while the other is in the cavity, at most D = |(0.25, 0.5) -
// (-1.5, -0.5)| = sqrt(4.0625) away (the slot's bottom corner to the far
// cavity corner; higher in the slot is farther): the true tolerance is
// (2.8 - D) / 2 = 0.39222. The lower bound's pieces let the formation shrink
// to L cos(pi / m), so its tolerance is at least (L cos(pi / m) - D) / 2.
constexpr double kL = 2.8;
const double kD = std::sqrt(4.0625);
const double kTrue = (kL - kD) / 2.0;

Object slot_object() { return test::polygon_object({slot_box()}); }

RobustOptions slot_options(DeformationNorm norm, int m, int M = 64) {
  RobustOptions o;
  o.formation.points = {V(-kL / 2, 0.0), V(kL / 2, 0.0)};
  o.norm = norm;
  o.m = m;
  o.M = M;
  return o;
}

Placement placement_of(const std::vector<V>& points) {
  Placement p;
  for (const auto& q : points) p.push_back(Eigen::VectorXd(q));
  return p;
}

TEST(RobustCaging, SlotToleranceMatchesTheHandDerivedValue) {
  const RobustCaging rc(slot_object(), slot_options(DeformationNorm::kInf, 16));
  const RobustAnswer a = rc.query(placement_of({V(-1.4, 0.0), V(1.4, 0.0)}));
  const auto& st = rc.result().stats;
  std::printf("cells %d, configuration cells %ld, nodes %ld, edges %ld, caging %ld, robust %ld, upper cells %d, upper %ld, failures %ld, %.3f s\n",
              st.workspace_cells, st.configuration_cells, st.lower_nodes_evaluated, st.lower_edges_evaluated,
              st.caging_nodes, st.robust_nodes, st.upper_cells, st.upper_subproblems, st.numerical_failures, st.seconds);
  for (const auto& s : rc.result().solution_sets)
    std::printf("set %d: tolerance %.6f, min %.6f, quality %.6f at (%.3f, %.3f) (%.3f, %.3f)\n", s.id, s.tolerance,
                s.min_deformation, s.quality, s.representative[0](0), s.representative[0](1), s.representative[1](0),
                s.representative[1](1));
  EXPECT_NEAR(a.deformation, 0.0, 1e-9);
  EXPECT_TRUE(a.caged);
  EXPECT_FALSE(a.capped);
  EXPECT_LE(a.tolerance, kTrue + 1e-9);
  EXPECT_GE(a.tolerance, (kL * std::cos(std::numbers::pi / 16) - kD) / 2.0 - 1e-6);
}

}  // namespace
}  // namespace caging
