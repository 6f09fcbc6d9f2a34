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


double slot_tolerance(DeformationNorm norm, int m) {
  const RobustCaging rc(slot_object(), slot_options(norm, m));
  return rc.query(placement_of({V(-1.4, 0.0), V(1.4, 0.0)})).tolerance;
}

TEST(RobustCaging, ToleranceRisesWithMTowardsTheTruth) {
  // For two fingers delta_1 = |d - L|, delta_2 = |d - L| / sqrt 2, delta_inf = |d - L| / 2.
  for (auto [norm, factor] : {std::pair{DeformationNorm::kInf, 0.5}, std::pair{DeformationNorm::kOne, 1.0},
                              std::pair{DeformationNorm::kTwo, 1.0 / std::sqrt(2.0)}}) {
    double previous = 0.0;
    for (int m : {8, 16, 32}) {
      const double tol = slot_tolerance(norm, m);
      std::printf("p=%s m=%d: tolerance %.6f (truth %.6f)\n", to_string(norm), m, tol, factor * (kL - kD));
      EXPECT_GE(tol, previous - 1e-8) << to_string(norm) << " m=" << m;
      EXPECT_LE(tol, factor * (kL - kD) + 1e-9) << to_string(norm) << " m=" << m;
      EXPECT_GE(tol, factor * (kL * std::cos(std::numbers::pi / m) - kD) - 1e-6) << to_string(norm) << " m=" << m;
      previous = tol;
    }
    EXPECT_NEAR(previous, factor * (kL - kD), factor * 0.02) << to_string(norm);  // m = 32: within 2% of L
  }
}

TEST(RobustCaging, ARobustCageExistsAroundTheFormationAndItsFlip) {
  const RobustCaging rc(slot_object(), slot_options(DeformationNorm::kInf, 16));
  const auto& sets = rc.result().solution_sets;
  // The formation and the formation turned half a turn (fingers swapped):
  // the cavity is too low to turn it within the tolerance.
  ASSERT_EQ(sets.size(), 2u);
  for (const auto& s : sets) {
    EXPECT_GT(s.tolerance, 0.36);
    EXPECT_LT(s.min_deformation, 1e-6);
    EXPECT_NEAR(s.quality, s.tolerance - s.min_deformation, 1e-12);
    EXPECT_GT(std::abs(s.representative[0](0) - s.representative[1](0)), 2.5);  // across the cavity
  }
  const RobustAnswer a = rc.query(placement_of({V(-1.4, 0.0), V(1.4, 0.0)}));
  ASSERT_TRUE(a.solution_set.has_value());
  const RobustAnswer b = rc.query(placement_of({V(1.4, 0.0), V(-1.4, 0.0)}));
  ASSERT_TRUE(b.solution_set.has_value());
  EXPECT_NE(*a.solution_set, *b.solution_set);
  // Outside, no cage: the formation above the object escapes at once.
  const RobustAnswer c = rc.query(placement_of({V(-1.4, 3.0), V(1.4, 3.0)}));
  EXPECT_FALSE(c.caged);
  EXPECT_LT(c.tolerance, 1e-6);
  EXPECT_FALSE(c.solution_set.has_value());
}

TEST(RobustCaging, InvariantUnderRigidMotionAndScaling) {
  const double base = slot_tolerance(DeformationNorm::kTwo, 16);
  const double angle = 0.7, scale = 2.5;
  const V shift(3.0, -2.0);
  auto move = [&](const V& p) { return V(scale * (std::cos(angle) * p.x() - std::sin(angle) * p.y()) + shift.x(),
                                         scale * (std::sin(angle) * p.x() + std::cos(angle) * p.y()) + shift.y()); };
  std::vector<V> poly;
  for (const auto& p : slot_box()) poly.push_back(move(p));
  RobustOptions o = slot_options(DeformationNorm::kTwo, 16);
  for (auto& p : o.formation.points) p = move(p);
  const RobustCaging rc(test::polygon_object({poly}), o);
  const RobustAnswer a = rc.query(placement_of({move(V(-1.4, 0.0)), move(V(1.4, 0.0))}));
  EXPECT_NEAR(a.tolerance, scale * base, 1e-6 * scale * base);
  EXPECT_EQ(rc.result().solution_sets.size(), 2u);
  for (const auto& s : rc.result().solution_sets) EXPECT_NEAR(s.tolerance, scale * base, 1e-6 * scale * base);
}

TEST(RobustCaging, RelabellingFingersLeavesTheToleranceUnchanged) {
  RobustOptions o = slot_options(DeformationNorm::kInf, 16);
  const RobustCaging a(slot_object(), o);
  std::swap(o.formation.points[0], o.formation.points[1]);
  const RobustCaging b(slot_object(), o);
  const double ta = a.query(placement_of({V(-1.4, 0.0), V(1.4, 0.0)})).tolerance;
  const double tb = b.query(placement_of({V(1.4, 0.0), V(-1.4, 0.0)})).tolerance;
  EXPECT_NEAR(ta, tb, 1e-8);
  ASSERT_EQ(a.result().solution_sets.size(), b.result().solution_sets.size());
  for (std::size_t k = 0; k < a.result().solution_sets.size(); ++k)
    EXPECT_NEAR(a.result().solution_sets[k].tolerance, b.result().solution_sets[k].tolerance, 1e-8);
}

TEST(RobustCaging, ThreeFingersAroundAnEHoldAPinchedProng) {
  // An E; three fingers: two pinching the middle prong (1 apart across it)
  // and one at the back. Each reported set's tolerance exceeds its deformation,
  // and the pinch placement itself is caged.
  const Object e = test::polygon_object({{V(0.5, 0), V(4, 0), V(4, 1), V(1, 1), V(1, 2), V(3, 2), V(3, 3), V(1, 3),
                                          V(1, 4), V(4, 4), V(4, 5), V(0, 5), V(0, 0.5)}});
  RobustOptions o;
  o.formation.points = {V(2, 2), V(2, 3), V(-0.3, 2.5)};
  o.norm = DeformationNorm::kInf;
  o.m = 8;
  o.M = 16;
  const RobustCaging rc(e, o);
  EXPECT_GE(rc.result().solution_sets.size(), 1u);
  for (const auto& s : rc.result().solution_sets) {
    EXPECT_GT(s.tolerance, s.min_deformation);
    EXPECT_LE(s.tolerance, rc.result().stats.tolerance_cap);
  }
  EXPECT_EQ(rc.result().stats.numerical_failures, 0);
  const RobustAnswer a = rc.query(placement_of(o.formation.points));
  EXPECT_TRUE(a.caged);
  EXPECT_GT(a.tolerance, 0.01);
  // An explicit escape bounds the true tolerance from above: fingers 1 and 2
  // stay, finger 3 goes round the top of the E to the right of the prong
  // (deforming), then the three translate out of the notches to the right.
  // delta_inf is 1-Lipschitz in one finger's position, so the path's
  // supremum is at most the largest sample plus the step.
  std::vector<V> route{V(-0.3, 2.5), V(-0.3, 5.3), V(4.3, 5.3), V(4.3, 2.5)};
  const double step = 0.01;
  double sup = 0.0;
  std::vector<V> x = o.formation.points;
  for (std::size_t k = 0; k + 1 < route.size(); ++k) {
    const int steps = static_cast<int>(std::ceil((route[k + 1] - route[k]).norm() / step));
    for (int s = 0; s <= steps; ++s) {
      x[2] = route[k] + (route[k + 1] - route[k]) * (static_cast<double>(s) / steps);
      sup = std::max(sup, deformation_exact(o.formation, x, DeformationNorm::kInf));
    }
  }
  // Then a rigid translation to x > 5 keeps the deformation at its value at the end.
  sup += step;
  std::printf("three fingers on the E: tolerance %.4f, an explicit escape at %.4f\n", a.tolerance, sup);
  EXPECT_LE(a.tolerance, sup);
}

TEST(RobustCaging, DeterministicAcrossRunsAndThreads) {
  const RobustCaging a(slot_object(), slot_options(DeformationNorm::kOne, 8));
  RobustOptions two = slot_options(DeformationNorm::kOne, 8);
  two.threads = 2;
  const RobustCaging b(slot_object(), two);
  ASSERT_EQ(a.result().solution_sets.size(), b.result().solution_sets.size());
  for (std::size_t k = 0; k < a.result().solution_sets.size(); ++k) {
    EXPECT_EQ(a.result().solution_sets[k].tolerance, b.result().solution_sets[k].tolerance);
    EXPECT_EQ(a.result().solution_sets[k].representative, b.result().solution_sets[k].representative);
  }
  EXPECT_EQ(a.result().stats.lower_subproblems, b.result().stats.lower_subproblems);
  EXPECT_EQ(a.result().stats.newton_steps, b.result().stats.newton_steps);
}

TEST(RobustCaging, BadInputIsAnInputError) {
  RobustOptions o = slot_options(DeformationNorm::kInf, 16);
  o.m = 2;
  EXPECT_THROW(RobustCaging(slot_object(), o), InputError);
  o = slot_options(DeformationNorm::kInf, 16, 2);
  EXPECT_THROW(RobustCaging(slot_object(), o), InputError);
  o = slot_options(DeformationNorm::kInf, 16);
  o.formation.points.resize(1);
  EXPECT_THROW(RobustCaging(slot_object(), o), InputError);
  o = slot_options(DeformationNorm::kInf, 16);
  o.formation.points[1] = V(std::nan(""), 0.0);
  EXPECT_THROW(RobustCaging(slot_object(), o), InputError);
  const RobustCaging rc(slot_object(), slot_options(DeformationNorm::kInf, 8, 8));
  EXPECT_THROW((void)rc.query(placement_of({V(-1.4, 0.0), V(1.8, 0.0)})), InputError);  // in the wall
  EXPECT_THROW((void)rc.query(placement_of({V(-1.4, 0.0)})), InputError);
}

TEST(RobustCaging, ShapeBoundsLowerTheToleranceToTheInnerBounds) {
  // P- = the slot box with its slot widened to 0.7 (less material), P+ = the
  // box as it is. The tolerance is that of P- (more room to escape):
  // (L - D-) / 2 with D- = |(0.35, 0.5) - (-1.5, -0.5)|, and the pieces'
  // shrinking as before.
  std::vector<V> widened = slot_box();
  for (auto& p : widened)
    if (std::abs(p.x()) == 0.25) p.x() = std::copysign(0.35, p.x());
  const ShapeBounds bounds{test::polygon_object({widened}), slot_object()};
  const RobustCaging rc(bounds, slot_options(DeformationNorm::kInf, 16));
  const RobustAnswer a = rc.query(placement_of({V(-1.4, 0.0), V(1.4, 0.0)}));
  const double d_inner = std::hypot(1.85, 1.0);
  EXPECT_LE(a.tolerance, (kL - d_inner) / 2.0 + 1e-9);
  EXPECT_GE(a.tolerance, (kL * std::cos(std::numbers::pi / 16) - d_inner) / 2.0 - 1e-6);
  EXPECT_LT(a.tolerance, slot_tolerance(DeformationNorm::kInf, 16));
  EXPECT_TRUE(a.caged);
  EXPECT_EQ(rc.result().solution_sets.size(), 2u);
  // A finger in the slot's widening (inside P+, outside P-): not claimed caged.
  const RobustAnswer b = rc.query(placement_of({V(-1.4, 0.0), V(0.3, 0.75)}));
  EXPECT_TRUE(b.fingers_in_outer);
  EXPECT_FALSE(b.caged);
  // Equal bounds: the object itself.
  const RobustCaging same(ShapeBounds{slot_object(), slot_object()}, slot_options(DeformationNorm::kInf, 16));
  EXPECT_NEAR(same.query(placement_of({V(-1.4, 0.0), V(1.4, 0.0)})).tolerance, slot_tolerance(DeformationNorm::kInf, 16), 1e-7);
}
}  // namespace
}  // namespace caging
