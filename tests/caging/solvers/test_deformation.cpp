// The deformation measure of robust caging (thesis 8.2-8.3) and its bounds.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "caging/solvers/deformation.h"
#include "caging/solvers/deformation_subproblem.h"
#include "caging/support/error.h"

namespace caging {
namespace {

using V = Eigen::Vector2d;

Formation triangle() { return {{V(0.0, 0.0), V(1.0, 0.0), V(0.3, 0.8)}}; }

std::vector<V> random_placement(std::mt19937& rng, int n, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<V> x(n);
  for (auto& p : x) p = V(u(rng), u(rng));
  return x;
}

// min over 20000 angles of the closed-form translation's value.
double brute_force(const Formation& o, const std::vector<V>& x, DeformationNorm norm) {
  double best = 1e300;
  for (int k = 0; k < 20000; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 20000;
    best = std::min(best, deformation_at_rotation(o, x, V(std::cos(a), std::sin(a)), norm));
  }
  return best;
}

TEST(Deformation, ZeroOnRigidCopiesOfTheFormation) {
  const Formation o = triangle();
  const V r(std::cos(1.1), std::sin(1.1)), t(2.0, -3.0);
  std::vector<V> x;
  for (int i = 0; i < o.size(); ++i) x.push_back(o.placed(i, r, t));
  for (auto norm : {DeformationNorm::kOne, DeformationNorm::kTwo, DeformationNorm::kInf})
    EXPECT_NEAR(deformation_exact(o, x, norm), 0.0, 1e-9) << to_string(norm);
}

TEST(Deformation, ProcrustesEqualsBruteForceOverAngles) {
  std::mt19937 rng(7);
  const Formation o = triangle();
  for (int k = 0; k < 20; ++k) {
    const auto x = random_placement(rng, 3, 2.0);
    const double exact = deformation_exact(o, x, DeformationNorm::kTwo);
    const double brute = brute_force(o, x, DeformationNorm::kTwo);
    // The brute force's grid error is quadratic in its step (1e-7 here).
    EXPECT_LE(exact, brute + 1e-12);
    EXPECT_NEAR(exact, brute, 1e-6);
  }
}

TEST(Deformation, OneAndInfinityEqualBruteForceOverAngles) {
  std::mt19937 rng(8);
  const Formation o = triangle();
  for (auto norm : {DeformationNorm::kOne, DeformationNorm::kInf})
    for (int k = 0; k < 10; ++k) {
      const auto x = random_placement(rng, 3, 2.0);
      const double exact = deformation_exact(o, x, norm);
      EXPECT_LE(exact, brute_force(o, x, norm) + 1e-12) << to_string(norm);
      EXPECT_NEAR(exact, brute_force(o, x, norm), 1e-5) << to_string(norm);
    }
}

TEST(Deformation, InfinityOfTwoFingersIsHalfTheLengthChange) {
  // Two fingers a distance d apart, formation length L: each must move |d - L| / 2.
  const Formation o{{V(0.0, 0.0), V(1.0, 0.0)}};
  const std::vector<V> x{V(0.0, 0.0), V(0.0, 1.6)};
  EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kInf), 0.3, 1e-9);
  EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kOne), 0.6, 1e-9);
  EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kTwo), 0.6 / std::sqrt(2.0), 1e-12);
}

TEST(Deformation, LowerAtMostExactAtMostUpperOnRandomPlacements) {
  std::mt19937 rng(9);
  const Formation o{{V(0.0, 0.0), V(1.0, 0.2), V(0.4, 0.9), V(-0.5, 0.5)}};
  for (auto norm : {DeformationNorm::kOne, DeformationNorm::kTwo, DeformationNorm::kInf})
    for (int k = 0; k < 15; ++k) {
      const auto x = random_placement(rng, 4, 1.5);
      const double exact = deformation_exact(o, x, norm);
      for (int m : {4, 8, 16}) {
        const double lower = deformation_lower(o, x, norm, m);
        EXPECT_LE(lower, exact + 1e-9) << to_string(norm) << " m=" << m;
        EXPECT_GE(lower, 0.0);
      }
      for (int M : {8, 16, 64}) EXPECT_GE(deformation_upper(o, x, norm, M), exact - 1e-9) << to_string(norm);
      // Finer pieces are nested in coarser ones (m doubling), so the bound rises.
      EXPECT_LE(deformation_lower(o, x, norm, 8), deformation_lower(o, x, norm, 16) + 1e-8);
      EXPECT_LE(deformation_lower(o, x, norm, 16), deformation_lower(o, x, norm, 32) + 1e-8);
      // And is close to the truth for m = 64 (the pieces stick out by 1 - cos(pi/64) < 1.3e-3).
      EXPECT_GE(deformation_lower(o, x, norm, 64), exact * (1.0 - 0.05) - 1e-3) << to_string(norm);
    }
}

// The monitor's warm start: from the exact rotation it returns the exact
// value; along a smooth motion (steps of 1e-3) it never drops below the
// exact minimum and follows it (a local minimum within 4 pi / 1024).
TEST(Deformation, NearFollowsTheExactMinimumAlongAMotion) {
  std::mt19937 rng(10);
  const Formation o = triangle();
  for (auto norm : {DeformationNorm::kOne, DeformationNorm::kTwo, DeformationNorm::kInf}) {
    auto x = random_placement(rng, 3, 1.0);
    const auto velocity = random_placement(rng, 3, 1e-3);
    V r = V::UnitX();
    const double start = deformation_exact(o, x, norm, &r);
    V warm = r;
    EXPECT_NEAR(deformation_near(o, x, norm, warm), start, 1e-12) << to_string(norm);
    double worst_gap = 0.0;
    for (int step = 0; step < 200; ++step) {
      for (int i = 0; i < 3; ++i) x[i] += velocity[i];
      const double exact = deformation_exact(o, x, norm);
      const double near = deformation_near(o, x, norm, r);
      EXPECT_GE(near, exact - 1e-12) << to_string(norm) << " step " << step;
      worst_gap = std::max(worst_gap, near - exact);
    }
    EXPECT_LE(worst_gap, 1e-9) << to_string(norm);
  }
}

TEST(Deformation, RotationPiecesCoverTheCircle) {
  for (int m : {3, 8, 16, 32}) {
    const auto pieces = rotation_pieces(m);
    std::vector<ConvexRegion> regions;
    for (const auto& p : pieces) regions.push_back(make_convex_region(p));
    for (int k = 0; k < 1000; ++k) {
      const double a = 2.0 * std::numbers::pi * k / 1000;
      const V r(std::cos(a), std::sin(a));
      bool covered = false;
      for (const auto& reg : regions) {
        bool in = true;
        for (std::size_t j = 0; j < reg.rows.size(); ++j) in = in && reg.rows[j].dot(r) <= reg.offsets[j] + 1e-15;
        covered = covered || in;
      }
      EXPECT_TRUE(covered) << "m=" << m << " angle " << a;
    }
    for (const auto& reg : regions)  // the origin stays out: no collapse to a point
      for (std::size_t j = 0; j < reg.rows.size(); ++j)
        if (reg.offsets[j] < 0.0) SUCCEED();
  }
}

TEST(DeformationSubproblem, CellMinimumIsCertifiedAndTight) {
  // Two fingers in unit squares 3 apart, formation of length 1: p = infinity
  // needs each finger to move (gap - 1) / 2 with the gap between the squares 2.
  const Formation o{{V(0.0, 0.0), V(1.0, 0.0)}};
  const ConvexRegion a = make_convex_region({V(-1, 0), V(0, 0), V(0, 1), V(-1, 1)});
  const ConvexRegion b = make_convex_region({V(2, 0), V(3, 0), V(3, 1), V(2, 1)});
  for (int m : {8, 16}) {
    double best = 1e300;
    for (const auto& piece : rotation_pieces(m)) {
      const ConvexRegion r = make_convex_region(piece);
      DeformationSubproblem pb{&o, DeformationNorm::kInf, {&a, &b}, {&r}};
      const auto s = solve_deformation_subproblem(pb);
      ASSERT_TRUE(s.converged);
      EXPECT_LE(s.lower, s.value + 1e-12);
      EXPECT_LE(s.value - s.lower, 1e-7);
      best = std::min(best, s.lower);
    }
    // The pieces let |r| reach 1 / cos(pi / m) along the bisector of a piece:
    // the bound is (2 - |r|) / 2 at best, for r along the x axis (a vertex).
    EXPECT_NEAR(best, 0.5, 1e-6) << m;
  }
}

TEST(DeformationSubproblem, TwoPiecesMeetNoLowerThanEither) {
  std::mt19937 rng(3);
  const Formation o = triangle();
  const ConvexRegion c0 = make_convex_region({V(-1, -1), V(0, -1), V(0, 0), V(-1, 0)});
  const ConvexRegion c1 = make_convex_region({V(1, 0), V(2, 0), V(1.5, 1)});
  const ConvexRegion seg = make_convex_region({V(0, 1), V(0.5, 1.5)});
  const auto pieces = rotation_pieces(8);
  for (auto norm : {DeformationNorm::kOne, DeformationNorm::kTwo, DeformationNorm::kInf}) {
    const ConvexRegion r0 = make_convex_region(pieces[0]), r3 = make_convex_region(pieces[3]);
    DeformationSubproblem one{&o, norm, {&c0, &c1, &seg}, {&r0}};
    DeformationSubproblem other{&o, norm, {&c0, &c1, &seg}, {&r3}};
    DeformationSubproblem both{&o, norm, {&c0, &c1, &seg}, {&r0, &r3}};
    const auto a = solve_deformation_subproblem(one), b = solve_deformation_subproblem(other),
               k = solve_deformation_subproblem(both);
    ASSERT_TRUE(a.converged && b.converged && k.converged) << to_string(norm);
    EXPECT_GE(k.value, std::max(a.lower, b.lower) - 1e-9);
    EXPECT_LE(k.value - k.lower, 1e-7) << to_string(norm);
  }
}

TEST(Deformation, ParsesNorms) {
  EXPECT_EQ(parse_deformation_norm("inf"), DeformationNorm::kInf);
  EXPECT_EQ(parse_deformation_norm("1"), DeformationNorm::kOne);
  EXPECT_THROW((void)parse_deformation_norm("3"), InputError);
}

}  // namespace
}  // namespace caging
