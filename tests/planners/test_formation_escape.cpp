// The escape checker with a formation-keeping measure (robust caging, thesis
// chapter VIII): its own least-over-rotations deformation against the
// closed forms for two fingers, and escapes of a kept formation from the
// slot box found only above its hand-derived tolerance. No roadmap code.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "caging/support/error.h"
#include "caging/planners/escape.h"

namespace cp = caging::planners;
using caging::DeformationNorm;
using caging::Formation;
using caging::Object;
using cp::EscapeStatus;
using cp::LevelMode;
using cp::Placement;

namespace {

Eigen::VectorXd P(double x, double y) { return (Eigen::VectorXd(2) << x, y).finished(); }

// The slot box of tests/apps/test_cli_robust.cpp: the cavity [-1.5, 1.5] x
// [-0.5, 0.5] under a slot 0.5 wide. Two fingers 2.8 apart in the cavity get
// out only when the slot's corner (0.25, 0.5) and the cavity's far corner
// (-1.5, -0.5) hold them, sqrt(4.0625) apart: each finger then has to move
// (2.8 - sqrt(4.0625)) / 2 towards the other (p = inf).
Object slot_box() {
  Object o;
  o.dimension = 2;
  o.polygons.push_back({{-2, -1}, {2, -1}, {2, 1}, {0.25, 1}, {0.25, 0.5}, {1.5, 0.5}, {1.5, -0.5}, {-1.5, -0.5},
                        {-1.5, 0.5}, {-0.25, 0.5}, {-0.25, 1}, {-2, 1}});
  return o;
}

Formation across() {
  Formation f;
  f.points = {{-1.4, 0.0}, {1.4, 0.0}};
  return f;
}

constexpr std::uint64_t kIterations = 5000;
const double kSlotToleranceInf = (2.8 - std::sqrt(4.0625)) / 2.0;  // 0.39219

// An iteration budget far below the time limit: verdicts that do not depend on the machine's load.
cp::EscapeOptions budget(std::uint64_t iterations, std::uint32_t seed = 1, const char* planner = "RRTConnect") {
  cp::EscapeOptions o;
  o.planner = planner;
  o.time_limit = 60.0;
  o.max_iterations = iterations;
  o.seed = seed;
  return o;
}

}  // namespace

// Two fingers: the least displacement keeps the pair's midpoint and moves
// each finger along the line by half the change of distance (p = inf), the
// change split anyhow (p = 1), or evenly (p = 2).
TEST(FormationEscape, DeformationOfTwoFingersIsTheClosedForm) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (const auto norm : {DeformationNorm::kOne, DeformationNorm::kTwo, DeformationNorm::kInf}) {
    const cp::Dispersion d = cp::deformation_dispersion(across(), norm);
    EXPECT_FALSE(d.formation.empty());
    for (int k = 0; k < 200; ++k) {
      const Placement x{P(u(rng), u(rng)), P(u(rng), u(rng))};
      const double change = std::abs((x[0] - x[1]).norm() - 2.8);
      const double expected = norm == DeformationNorm::kOne   ? change
                              : norm == DeformationNorm::kTwo ? change / std::numbers::sqrt2
                                                              : change / 2.0;
      // Never below the least (certified), above it by at most 1e-4 of the formation's spread.
      EXPECT_GE(d.value(x), expected - 1e-9) << caging::to_string(norm) << " " << k;
      EXPECT_LE(d.value(x), expected + 1e-4 * 2.8) << caging::to_string(norm) << " " << k;
    }
  }
}

// Three fingers: zero on rigid copies, the same value after a rigid motion of the fingers.
TEST(FormationEscape, DeformationIsRigidInvariant) {
  Formation f;
  f.points = {{0, 0}, {2, 0}, {0.5, 1.5}};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const auto norm : {DeformationNorm::kOne, DeformationNorm::kInf}) {
    const cp::Dispersion d = cp::deformation_dispersion(f, norm);
    for (int k = 0; k < 50; ++k) {
      const double a = u(rng);
      const Eigen::Vector2d t(u(rng), u(rng));
      Eigen::Matrix2d r;
      r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
      Placement copy, x, moved;
      for (const auto& p : f.points) {
        copy.push_back(Eigen::VectorXd(r * p + t));
        const Eigen::Vector2d q = p + Eigen::Vector2d(0.3 * u(rng), 0.3 * u(rng));
        x.push_back(Eigen::VectorXd(q));
        moved.push_back(Eigen::VectorXd(r * q + t));
      }
      EXPECT_LE(d.value(copy), 1e-3) << k;
      EXPECT_NEAR(d.value(x), d.value(moved), 1e-3) << k;
      EXPECT_GT(d.value(x), 0.0) << k;
    }
  }
}

// The kept formation stays in the slot box at 0.37 (6% below the tolerance)
// and escapes at 0.45 (15% above), along a path whose largest deformation is
// at least the tolerance: the checker finds the bottleneck of hand.
TEST(FormationEscape, SlotBoxEscapesOnlyAboveTheTolerance) {
  const cp::EscapeProblem problem(slot_box(), 2, cp::deformation_dispersion(across(), DeformationNorm::kInf),
                                  LevelMode::kSqueeze);
  const Placement start{P(-1.4, 0.0), P(1.4, 0.0)};
  const auto held = cp::find_escape(problem, start, 0.37, budget(kIterations, 1, "RRT"));
  EXPECT_EQ(held.status, EscapeStatus::kNotFound) << held.detail;
  cp::EscapeResult free;
  for (std::uint32_t seed = 1; seed <= 6 && free.status != EscapeStatus::kEscaped; ++seed) {
    free = cp::find_escape(problem, start, 0.45, budget(kIterations, seed, seed % 2 ? "RRT" : "RRTConnect"));
  }
  ASSERT_EQ(free.status, EscapeStatus::kEscaped) << free.detail;
  double worst = 0.0;
  for (const auto& x : free.path) worst = std::max(worst, problem.dispersion_of(x));
  EXPECT_LT(worst, 0.45);
  EXPECT_GE(worst, kSlotToleranceInf - 2e-3);
  EXPECT_FALSE(problem.dense_problem(free.path, 0.45, 0.002).has_value());
}

// A straight motion that rotates the formation by a half-turn about its
// middle keeps the ends rigid copies but not the states between: rejected,
// where a convex dispersion would have been judged by its ends.
TEST(FormationEscape, MotionsAreSampledNotJudgedByTheirEnds) {
  Object far;  // a small square far away: the fingers' motion does not meet it
  far.dimension = 2;
  far.polygons.push_back({{10, 10}, {11, 10}, {11, 11}, {10, 11}});
  const cp::EscapeProblem problem(far, 2, cp::deformation_dispersion(across(), DeformationNorm::kTwo),
                                  LevelMode::kSqueeze);
  const Placement a{P(-1.4, 0.0), P(1.4, 0.0)}, b{P(1.4, 0.0), P(-1.4, 0.0)};
  EXPECT_LT(problem.dispersion_of(a), 1e-9);
  EXPECT_LT(problem.dispersion_of(b), 1e-9);
  EXPECT_FALSE(problem.motion_valid(a, b, 0.5, 0.01));  // halfway both fingers meet at the middle
  const Placement c{P(-1.3, 0.2), P(1.5, 0.2)};
  EXPECT_TRUE(problem.motion_valid(a, c, 0.5, 0.01));  // a translation keeps the formation
}

TEST(FormationEscape, BadFormationsAreInputErrors) {
  Formation one;
  one.points = {{0, 0}};
  EXPECT_THROW((void)cp::deformation_dispersion(one, DeformationNorm::kTwo), caging::InputError);
  Formation same;
  same.points = {{1, 1}, {1, 1}};
  EXPECT_THROW((void)cp::deformation_dispersion(same, DeformationNorm::kInf), caging::InputError);
  // Ghost fingers do not keep a formation.
  EXPECT_THROW(cp::EscapeProblem(slot_box(), 3, cp::deformation_dispersion(across(), DeformationNorm::kTwo),
                                 LevelMode::kSqueeze, {}, {{0, 2, 1.0}}, {}, 1),
               caging::InputError);
  // Three fingers against a formation of two.
  EXPECT_THROW(cp::EscapeProblem(slot_box(), 3, cp::deformation_dispersion(across(), DeformationNorm::kTwo),
                                 LevelMode::kSqueeze),
               caging::InputError);
}
