// The deformation measure about a fixed axis (3D robust caging, thesis 8.7):
// closed-form cases, the bounds around the exact value, the 3D regions and
// subproblems.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "caging/solvers/deformation.h"
#include "caging/solvers/deformation_subproblem.h"
#include "caging/support/error.h"

namespace caging {
namespace {

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

constexpr DeformationNorm kNorms[] = {DeformationNorm::kOne, DeformationNorm::kTwo, DeformationNorm::kInf};

AxisFormation tripod(const V3& axis) {
  AxisFormation o;
  o.points = {V3(0.0, 0.0, 0.0), V3(1.0, 0.0, 0.2), V3(0.3, 0.8, -0.5)};
  o.set_axis(axis);
  return o;
}

std::vector<V3> random_placement(std::mt19937& rng, int n, double spread) {
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<V3> x(n);
  for (auto& p : x) p = V3(u(rng), u(rng), u(rng));
  return x;
}

// min over 20000 angles of the closed-form translation's value.
double brute_force(const AxisFormation& o, const std::vector<V3>& x, DeformationNorm norm) {
  double best = 1e300;
  for (int k = 0; k < 20000; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 20000;
    best = std::min(best, deformation_at_rotation(o, x, V2(std::cos(a), std::sin(a)), norm));
  }
  return best;
}

TEST(DeformationAxis, TheFrameTurnsAboutTheAxis) {
  const AxisFormation o = tripod(V3(1.0, 2.0, 2.0));
  EXPECT_NEAR((o.axis() - V3(1.0, 2.0, 2.0) / 3.0).norm(), 0.0, 1e-15);
  // Rot_a(r) is the rotation by atan2(r) about a (Eigen's AngleAxis).
  const double angle = 0.9;
  const Eigen::AngleAxisd turn(angle, o.axis());
  for (int i = 0; i < o.size(); ++i)
    EXPECT_NEAR((o.placed(i, V2(std::cos(angle), std::sin(angle)), V3::Zero()) - turn * o.points[i]).norm(), 0.0, 1e-14);
  // For a = z the rotation acts on (x, y) as in 2D.
  const AxisFormation z = tripod(V3::UnitZ());
  const V3 q = z.placed(1, V2(0.0, 1.0), V3::Zero());
  EXPECT_NEAR((q - V3(0.0, 1.0, 0.2)).norm(), 0.0, 1e-15);
}

TEST(DeformationAxis, ZeroOnCopiesTurnedAboutTheAxisAndShifted) {
  const AxisFormation o = tripod(V3(1.0, 2.0, 2.0));
  const V2 r(std::cos(2.3), std::sin(2.3));
  const V3 t(2.0, -3.0, 0.7);
  std::vector<V3> x;
  for (int i = 0; i < o.size(); ++i) x.push_back(o.placed(i, r, t));
  for (auto norm : kNorms) EXPECT_NEAR(deformation_exact(o, x, norm), 0.0, 1e-9) << to_string(norm);
}

TEST(DeformationAxis, AnOffsetAlongTheAxisCostsNothing) {
  const AxisFormation o = tripod(V3(0.0, 1.0, 0.0));
  std::vector<V3> x;
  for (const auto& p : o.points) x.push_back(p + 5.0 * o.axis());
  for (auto norm : kNorms) EXPECT_NEAR(deformation_exact(o, x, norm), 0.0, 1e-9) << to_string(norm);
}

// Two fingers (+-L/2, 0, 0), about z, placed as the formation turned by
// theta about y: w = x_1 - x_2 = L (cos theta, 0, -sin theta). For two
// fingers the best translation splits w - Rot(r) L e_x evenly (p = 2, inf)
// or puts it on one finger (p = 1, the same sum), so delta_inf = |w - R L
// e_x| / 2, delta_2 = that times sqrt 2, delta_1 = twice it; the least |w -
// R L e_x|^2 = L^2 ((cos theta - c)^2 + s^2 + sin^2 theta) is at r = (1, 0):
// L^2 (2 - 2 cos theta), so |w - R L e_x| = 2 L sin(theta / 2). About y
// itself the same placement costs nothing.
TEST(DeformationAxis, ATurnAboutAnotherAxisCostsTheHandDerivedAmount) {
  const double L = 2.0, theta = 0.6;
  AxisFormation o;
  o.points = {V3(-L / 2, 0.0, 0.0), V3(L / 2, 0.0, 0.0)};
  o.set_axis(V3::UnitZ());
  const Eigen::AngleAxisd about_y(theta, V3::UnitY());
  const std::vector<V3> x{about_y * o.points[0] + V3(0.3, 0.1, 4.0), about_y * o.points[1] + V3(0.3, 0.1, 4.0)};
  const double gap = 2.0 * L * std::sin(theta / 2.0);
  EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kInf), gap / 2.0, 1e-9);
  EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kTwo), gap / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kOne), gap, 1e-9);
  AxisFormation y = o;
  y.set_axis(V3::UnitY());
  for (auto norm : kNorms) EXPECT_NEAR(deformation_exact(y, x, norm), 0.0, 1e-9) << to_string(norm);
}

// p = 2 about z is the 2D Procrustes of the (x, y) parts plus the residual
// of the z offsets about their mean.
TEST(DeformationAxis, TwoNormIsTheProjectedProcrustesPlusTheAxialResidual) {
  std::mt19937 rng(3);
  const AxisFormation o = tripod(V3::UnitZ());
  Formation flat;
  for (const auto& p : o.points) flat.points.emplace_back(p.x(), p.y());
  for (int k = 0; k < 10; ++k) {
    const auto x = random_placement(rng, 3, 2.0);
    std::vector<V2> xy;
    double dz_mean = 0.0;
    for (int i = 0; i < 3; ++i) xy.emplace_back(x[i].x(), x[i].y()), dz_mean += (x[i].z() - o.points[i].z()) / 3.0;
    double axial = 0.0;
    for (int i = 0; i < 3; ++i) axial += std::pow(x[i].z() - o.points[i].z() - dz_mean, 2);
    const double planar = deformation_exact(flat, xy, DeformationNorm::kTwo);
    EXPECT_NEAR(deformation_exact(o, x, DeformationNorm::kTwo), std::sqrt(planar * planar + axial), 1e-12);
  }
}

TEST(DeformationAxis, ExactEqualsBruteForceOverAngles) {
  std::mt19937 rng(11);
  const AxisFormation o = tripod(V3(0.3, -0.4, 1.0));
  for (auto norm : kNorms)
    for (int k = 0; k < 8; ++k) {
      const auto x = random_placement(rng, 3, 2.0);
      const double exact = deformation_exact(o, x, norm), brute = brute_force(o, x, norm);
      EXPECT_LE(exact, brute + 1e-12) << to_string(norm);
      EXPECT_NEAR(exact, brute, 1e-6) << to_string(norm);
    }
}

TEST(DeformationAxis, LowerBelowExactBelowUpperAndLowerRisesWithM) {
  std::mt19937 rng(5);
  const AxisFormation o = tripod(V3(1.0, 0.0, 1.0));
  for (auto norm : kNorms)
    for (int k = 0; k < 6; ++k) {
      const auto x = random_placement(rng, 3, 1.5);
      const double exact = deformation_exact(o, x, norm);
      EXPECT_GE(deformation_upper(o, x, norm, 64), exact - 1e-12) << to_string(norm);
      double previous = 0.0;
      for (int m : {8, 16, 32}) {
        const double lower = deformation_lower(o, x, norm, m);
        EXPECT_LE(lower, exact + 1e-9) << to_string(norm) << " m=" << m;
        EXPECT_GE(lower, previous - 1e-8) << to_string(norm) << " m=" << m;  // the pieces shrink with m
        previous = lower;
      }
      // m = 32: the pieces' chords are within 1 - cos(pi / 32) = 0.5% of the circle.
      EXPECT_GE(previous, exact - 0.01 * (1.0 + exact)) << to_string(norm);
    }
}

TEST(DeformationAxis, EnclosingBallIsTheInfinityTranslation) {
  // Four points of a regular tetrahedron (centre 0, circumradius sqrt 3) and
  // one inside: p = inf at r = (1, 0) of the zero formation's copy is sqrt 3.
  AxisFormation o;
  o.points = {V3::Zero(), V3::Zero(), V3::Zero(), V3::Zero(), V3::Zero()};
  o.set_axis(V3::UnitZ());
  const std::vector<V3> x{V3(1, 1, 1), V3(1, -1, -1), V3(-1, 1, -1), V3(-1, -1, 1), V3(0.2, 0.1, 0.0)};
  V3 t = V3::Constant(9.0);
  EXPECT_NEAR(deformation_at_rotation(o, x, V2(1.0, 0.0), DeformationNorm::kInf, &t), std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(t.norm(), 0.0, 1e-12);
}

TEST(DeformationAxis, BadAxesAreRefused) {
  AxisFormation o;
  EXPECT_THROW(o.set_axis(V3::Zero()), InputError);
  EXPECT_THROW(o.set_axis(V3(1.0, std::nan(""), 0.0)), InputError);
  EXPECT_THROW((void)parse_axis("0,0,0"), InputError);
  EXPECT_THROW((void)parse_axis("1,2"), InputError);
  EXPECT_THROW((void)parse_axis("w"), InputError);
  EXPECT_THROW((void)parse_axis("1,inf,0"), InputError);
  EXPECT_EQ(parse_axis("y"), V3::UnitY());
  EXPECT_EQ(parse_axis("1, 2,3"), V3(1, 2, 3));
}

TEST(ConvexRegion3d, PointsSegmentsPolygonsAndPolytopes) {
  EXPECT_EQ(make_convex_region(std::vector<V3>{V3(1, 2, 3)}).dim, 0);
  EXPECT_EQ(make_convex_region(std::vector<V3>{V3(0, 0, 0), V3(1, 1, 1), V3(2, 2, 2)}).dim, 1);
  // A unit square in a tilted plane: corners c + (+-u +-v) / 2.
  const V3 c(0.2, 0.3, 0.5), u = V3(1, -1, 0).normalized(), v = V3(1, 1, -2).normalized();
  const auto square = make_convex_region(std::vector<V3>{c - u / 2 - v / 2, c + u / 2 - v / 2, c + u / 2 + v / 2, c - u / 2 + v / 2});
  ASSERT_EQ(square.dim, 2);
  EXPECT_EQ(square.rows.size(), 4u);
  const V3 normal = u.cross(v);
  EXPECT_NEAR((square.closest(c + 0.1 * u + 3.0 * normal) - (c + 0.1 * u)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((square.closest(c + 2.0 * u + 1.0 * normal) - (c + 0.5 * u)).norm(), 0.0, 1e-12);
  std::vector<V3> cube;
  for (int k = 0; k < 8; ++k) cube.emplace_back(k & 1, (k >> 1) & 1, (k >> 2) & 1);
  cube.emplace_back(0.5, 0.0, 0.5);  // a point on a facet adds no row
  const auto region = make_convex_region(cube);
  ASSERT_EQ(region.dim, 3);
  EXPECT_EQ(region.rows.size(), 6u);
  for (std::size_t k = 0; k < region.rows.size(); ++k) EXPECT_LT(region.rows[k].dot(region.start), region.offsets[k]);
}

// Two fingers (+-1, 0, 0) kept about z, in unit cubes 4 apart along x (the
// closest points 4 apart, level): delta_inf = (4 - 2) / 2 = 1 at r = (1, 0).
// Piece 0 of the lower bound lies in the half-plane r_x <= 1 (the tangent at
// angle 0), so it cannot stretch the formation along x either: 1 again. The
// best piece stretches it to at most 2 / cos(pi / m).
TEST(DeformationSubproblem3d, TwoCubesApartMatchTheHandDerivedMinimum) {
  AxisFormation o;
  o.points = {V3(-1, 0, 0), V3(1, 0, 0)};
  o.set_axis(V3::UnitZ());
  auto cube_at = [](double x0) {
    std::vector<V3> p;
    for (int k = 0; k < 8; ++k) p.emplace_back(x0 + (k & 1), ((k >> 1) & 1) - 0.5, ((k >> 2) & 1) - 0.5);
    return make_convex_region(p);
  };
  const auto a = cube_at(-3.0), b = cube_at(2.0);
  auto solve_in = [&](const ConvexRegion& rotation) {
    return solve_deformation_subproblem(DeformationSubproblemOf<3>{&o, DeformationNorm::kInf, {&a, &b}, {&rotation}});
  };
  const auto fixed = solve_in(make_convex_region(std::vector<V2>{V2(1.0, 0.0)}));
  ASSERT_TRUE(fixed.converged);
  EXPECT_NEAR(fixed.lower, 1.0, 1e-7);
  EXPECT_LE(fixed.lower, 1.0 + 1e-12);
  EXPECT_NEAR(fixed.value, 1.0, 1e-7);
  EXPECT_NEAR(fixed.x[1].x() - fixed.x[0].x(), 4.0, 1e-6);
  const int m = 16;
  const auto pieces = rotation_pieces(m);
  const auto first = solve_in(make_convex_region(pieces[0]));
  ASSERT_TRUE(first.converged);
  EXPECT_NEAR(first.lower, 1.0, 1e-7);
  double best = 1e300;
  for (const auto& piece : pieces) best = std::min(best, solve_in(make_convex_region(piece)).lower);
  EXPECT_LE(best, 1.0 + 1e-12);
  EXPECT_GE(best, (4.0 - 2.0 / std::cos(std::numbers::pi / m)) / 2.0 - 1e-9);
}

}  // namespace
}  // namespace caging
