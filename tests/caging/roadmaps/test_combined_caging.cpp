// Combined squeezing and stretching caging (thesis chapter VII): the
// formation dispersion against its two-finger reduction, combined caging
// without a lower bound against squeezing caging (two and three fingers),
// with a lower bound against the two-finger squeezing values, invariances,
// determinism, queries and bad input.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "caging/io/combined_json.h"
#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/solvers/convex_solver.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/support/error.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using V = Eigen::Vector2d;
using test::transformed;
constexpr double kNoLower = -std::numeric_limits<double>::infinity();

std::vector<double> criticals(const CombinedResult& r) {
  std::vector<double> c;
  for (const auto& s : r.solution_sets) c.push_back(s.critical_value);
  std::sort(c.begin(), c.end());
  return c;
}

std::vector<double> minima(const CombinedResult& r) {
  std::vector<double> c;
  for (const auto& s : r.solution_sets) c.push_back(s.min_dispersion);
  std::sort(c.begin(), c.end());
  return c;
}

void expect_same_values(const std::vector<double>& a, const std::vector<double>& b, double tol, const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(a[k], b[k], tol) << what << " " << k;
}

CombinedOptions two_finger_formation(double lambda, double lower) {
  CombinedOptions o;
  o.formation = {V(0.8, 1.8), V(4.2, 1.8)};  // |p| = 3.4
  o.lambda = lambda;
  o.lower = lower;
  return o;
}

TEST(FormationDispersion, TwoFingersReduceToTheScaledSquaredDistance) {
  const std::vector<V> p{V(0.3, -1.0), V(2.0, 0.5)};
  const double L2 = (p[1] - p[0]).squaredNorm();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (double lambda : {0.1, 0.5, 0.9}) {
    const QuadraticDispersion d = QuadraticDispersion::formation(p, lambda);
    for (int k = 0; k < 50; ++k) {
      const std::vector<V> x{V(u(rng), u(rng)), V(u(rng), u(rng))};
      EXPECT_NEAR(d.value(x), lambda * ((x[1] - x[0]).squaredNorm() / L2 - 1.0), 1e-12);
    }
    EXPECT_DOUBLE_EQ(d.collapsed_value(), -lambda);
  }
}

TEST(FormationDispersion, ZeroExactlyOnRigidCopiesAndConvex) {
  const std::vector<V> p{V(0, 0), V(2, 0), V(0.5, 1.5)};
  const double lambda = 0.4;
  const QuadraticDispersion d = QuadraticDispersion::formation(p, lambda);
  const Eigen::Rotation2Dd R(1.1);
  for (double s : {1.0, 0.5, 2.0}) {
    std::vector<V> x;
    for (const V& q : p) x.push_back(s * (R * q) + V(3, -7));
    EXPECT_NEAR(d.value(x), lambda * (s * s - 1.0), 1e-12) << s;  // a similar copy: only the scale part
  }
  // A deformed copy at scale one pays (1 - lambda) times its squared misfit.
  std::vector<V> x = p;
  x[2] += V(0.3, 0.0);
  EXPECT_GT(d.value(x), 0.0);
  // Q is positive semidefinite with exactly the translations as null space.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(d.form());
  EXPECT_GT(es.eigenvalues()(0), -1e-12);
  EXPECT_LT(std::abs(es.eigenvalues()(1)), 1e-12);
  EXPECT_GT(es.eigenvalues()(2), 1e-6);
  // Relabelled formation and placement: the same value.
  const QuadraticDispersion r = QuadraticDispersion::formation({p[2], p[0], p[1]}, lambda);
  EXPECT_NEAR(r.value({x[2], x[0], x[1]}), d.value(x), 1e-12);
}

TEST(FormationDispersion, BadInputIsRefused) {
  const std::vector<V> p{V(0, 0), V(1, 0)};
  EXPECT_THROW((void)QuadraticDispersion::formation(p, 0.0), InputError);
  EXPECT_THROW((void)QuadraticDispersion::formation(p, 1.0), InputError);
  EXPECT_THROW((void)QuadraticDispersion::formation(p, std::nan("")), InputError);
  EXPECT_THROW((void)QuadraticDispersion::formation({V(0, 0)}, 0.5), InputError);
  EXPECT_THROW((void)QuadraticDispersion::formation({V(1, 1), V(1, 1), V(1, 1)}, 0.5), InputError);
  EXPECT_THROW((void)QuadraticDispersion::pair(*make_dispersion("maxpair", 3)), InputError);
}

TEST(FormationDispersion, ConvexSolverMinimizesTheQuadraticForm) {
  // Finger 0 in [0,1]^2, finger 1 in [3,4] x [0,1]: least distance 2.
  const double lambda = 0.3, L2 = 3.4 * 3.4;
  const QuadraticDispersion d = QuadraticDispersion::formation({V(0.8, 1.8), V(4.2, 1.8)}, lambda);
  const ConvexSolver solver(d.form(), 2, 2);
  auto square = [](double x0) {
    HPolytope h;
    h.A.resize(4, 2);
    h.A << 1, 0, -1, 0, 0, 1, 0, -1;
    h.b.resize(4);
    h.b << x0 + 1, -x0, 1, 0;
    return h;
  };
  ConfigurationCell cell;
  cell.fingers = {square(0.0), square(3.0)};
  const SolveResult r = solver.solve(cell);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.value + d.constant(), lambda * (4.0 / L2 - 1.0), 1e-12);
  EXPECT_NEAR(r.placement(0, 1) - r.placement(0, 0), 2.0, 1e-9);
}

// Lambda -> 1 and no lower bound: squeezing caging. For two fingers
// delta_p^2 = lambda (d^2 / |p|^2 - 1), so every two-finger squeezing set
// (critical distance d_c, least distance d_r) is a set with critical value
// lambda (d_c^2 / |p|^2 - 1) and least value lambda (d_r^2 / |p|^2 - 1).
TEST(CombinedCaging, WithoutALowerBoundTwoFingersAreTwoFingerSqueezing) {
  const Object star = test::canonical("star.json");
  const double lambda = 0.999, L2 = 3.4 * 3.4;
  const CombinedCaging combined(star, two_finger_formation(lambda, kNoLower));
  EXPECT_TRUE(combined.result().squeezing);
  CageOptions co;
  co.stretch = false;
  const TwoFingerCaging two(star, co);
  std::vector<double> crit, low;
  for (const auto& s : two.result().solution_sets) {
    crit.push_back(lambda * (s.critical_value * s.critical_value / L2 - 1.0));
    low.push_back(lambda * (s.representative_dispersion * s.representative_dispersion / L2 - 1.0));
  }
  std::sort(crit.begin(), crit.end());
  std::sort(low.begin(), low.end());
  ASSERT_EQ(crit.size(), 14u);
  expect_same_values(criticals(combined.result()), crit, 1e-6, "critical");
  expect_same_values(minima(combined.result()), low, 1e-6, "least");
}

// The same on every 2D canonical object.
TEST(CombinedCaging, WithoutALowerBoundEveryCanonicalObjectIsTwoFingerSqueezing) {
  const double lambda = 0.999, L2 = 3.4 * 3.4;
  for (const char* name : {"convex_polygon.json", "gun.json", "jigsaw.json", "maze.json", "phone.json", "saw_k3.json",
                           "saw_k4.json", "saw_k6.json", "snake.json"}) {
    const Object object = test::canonical(name);
    const CombinedCaging combined(object, two_finger_formation(lambda, kNoLower));
    CageOptions co;
    co.stretch = false;
    const TwoFingerCaging two(object, co);
    std::vector<double> crit;
    for (const auto& s : two.result().solution_sets)
      crit.push_back(lambda * (s.critical_value * s.critical_value / L2 - 1.0));
    std::sort(crit.begin(), crit.end());
    expect_same_values(criticals(combined.result()), crit, 1e-6, name);
  }
}

// The plain dispersion (adj2, three fingers) and no lower bound: the n-finger
// squeezing sets and critical values.
TEST(CombinedCaging, WithoutALowerBoundAdj2IsNFingerSqueezing) {
  const Object object = test::canonical("convex_polygon.json");
  CombinedOptions o;
  o.dispersion = "adj2";
  o.fingers = 3;
  o.lower = kNoLower;
  const CombinedCaging combined(object, o);
  NFingerOptions no;
  no.fingers = 3;
  no.dispersion = "adj2";
  const NFingerCaging squeeze(object, no);
  std::vector<double> crit, low;
  for (const auto& s : squeeze.result().solution_sets) {
    crit.push_back(s.critical_value);
    low.push_back(s.representative_dispersion);
  }
  std::sort(crit.begin(), crit.end());
  std::sort(low.begin(), low.end());
  ASSERT_FALSE(crit.empty());
  expect_same_values(criticals(combined.result()), crit, 1e-6, "critical");
  expect_same_values(minima(combined.result()), low, 1e-6, "least");
}

// A lower bound (0.1) below every set only restricts the escapes: the same
// sets as without it, critical values no lower, none cut by the cap (the box
// grows until the cap clears them).
TEST(CombinedCaging, ALowerBoundBelowEverySetKeepsTheSqueezingSets) {
  const Object object = test::canonical("convex_polygon.json");
  CombinedOptions o;
  o.dispersion = "adj2";
  o.fingers = 3;
  o.lower = kNoLower;
  const std::vector<double> crit = criticals(CombinedCaging(object, o).result());
  ASSERT_EQ(crit.size(), 2u);
  o.lower = 0.1;
  const CombinedCaging bounded(object, o);
  const std::vector<double> b = criticals(bounded.result());
  ASSERT_EQ(b.size(), crit.size());
  for (std::size_t k = 0; k < b.size(); ++k) EXPECT_GE(b[k], crit[k] - 1e-9);
  for (const auto& s : bounded.result().solution_sets) EXPECT_FALSE(s.capped);
  EXPECT_GT(bounded.result().stats.cap, b.back());
}

// Lower bound 0 (the fingers at least |p| apart): the squeezing sets whose
// critical distance is above |p| remain, with the same critical value; their
// least value is clipped at the lower bound; the others are gone.
TEST(CombinedCaging, TwoFingersWithALowerBoundKeepTheSqueezingSetsAboveIt) {
  const Object star = test::canonical("star.json");
  const double lambda = 0.5, L = 3.4;
  const CombinedCaging combined(star, two_finger_formation(lambda, 0.0));
  EXPECT_FALSE(combined.result().squeezing);
  CageOptions co;
  co.stretch = false;
  const TwoFingerCaging two(star, co);
  std::vector<double> crit, low;
  for (const auto& s : two.result().solution_sets)
    if (s.critical_value > L) {
      crit.push_back(lambda * (s.critical_value * s.critical_value / (L * L) - 1.0));
      low.push_back(std::max(0.0, lambda * (s.representative_dispersion * s.representative_dispersion / (L * L) - 1.0)));
    }
  std::sort(crit.begin(), crit.end());
  std::sort(low.begin(), low.end());
  ASSERT_EQ(crit.size(), 7u);
  expect_same_values(criticals(combined.result()), crit, 1e-6, "critical");
  expect_same_values(minima(combined.result()), low, 1e-9, "least");
  for (const auto& s : combined.result().solution_sets) {
    EXPECT_FALSE(s.capped);
    EXPECT_LT(s.critical_value, combined.result().stats.cap);
  }
}

// For two fingers the blend does not matter: the critical distances
// |p| sqrt(1 + critical / lambda) are the same for every lambda, and the same
// as adj2 (2 d^2) with the lower bound 2 |p|^2.
TEST(CombinedCaging, TwoFingerCriticalDistancesDoNotDependOnLambda) {
  const Object maze = test::canonical("maze.json");
  const double L = 3.4;
  std::vector<std::vector<double>> distances;
  for (double lambda : {0.25, 0.75}) {
    const CombinedCaging c(maze, two_finger_formation(lambda, 0.0));
    std::vector<double> d;
    for (double v : criticals(c.result())) d.push_back(L * std::sqrt(1.0 + v / lambda));
    distances.push_back(d);
  }
  CombinedOptions o;
  o.dispersion = "adj2";
  o.fingers = 2;
  o.lower = 2.0 * L * L;
  const CombinedCaging c(maze, o);
  std::vector<double> d;
  for (double v : criticals(c.result())) d.push_back(std::sqrt(v / 2.0));
  distances.push_back(d);
  ASSERT_EQ(distances[0].size(), 16u);
  expect_same_values(distances[0], distances[1], 1e-6, "lambda");
  expect_same_values(distances[0], distances[2], 1e-6, "adj2");
}

TEST(CombinedCaging, InvariantUnderRigidMotionScalingAndRelabelling) {
  const Object star = test::canonical("star.json");
  const CombinedOptions o = two_finger_formation(0.5, 0.0);
  const CombinedCaging base(star, o);
  const double angle = 0.7, scale = 2.5;
  const V shift(3.0, -2.0);
  CombinedOptions moved = o;
  const Eigen::Rotation2Dd R(angle);
  for (auto& p : moved.formation) p = scale * (R * p) + shift;
  const CombinedCaging other(transformed(star, angle, shift, scale), moved);
  // Two fingers: delta_p^2 depends on d / |p| only, so scaling keeps every value.
  expect_same_values(criticals(other.result()), criticals(base.result()), 1e-6, "moved critical");
  expect_same_values(minima(other.result()), minima(base.result()), 1e-6, "moved least");
  CombinedOptions swapped = o;
  std::swap(swapped.formation[0], swapped.formation[1]);
  const CombinedCaging relabelled(star, swapped);
  expect_same_values(criticals(relabelled.result()), criticals(base.result()), 1e-9, "relabelled");
}

TEST(CombinedCaging, ThreeFingerFormationInvariantUnderRigidMotionAndRelabelling) {
  // A triangle held by a triangle of fingers around it (few cells: fast).
  const Object object = test::polygon_object({{{0, 0}, {3, 0}, {1.5, 2.6}}});
  CombinedOptions o;
  o.formation = {V(1.5, -0.6), V(3.3, 2.0), V(-0.3, 2.0)};
  o.lambda = 0.5;
  o.lower = 0.0;
  const CombinedCaging base(object, o);
  ASSERT_FALSE(base.result().solution_sets.empty());
  const double angle = -0.4;
  const V shift(1.0, 2.0);
  CombinedOptions moved = o;
  const Eigen::Rotation2Dd R(angle);
  for (auto& p : moved.formation) p = R * p + shift;
  const CombinedCaging other(transformed(object, angle, shift, 1.0), moved);
  expect_same_values(criticals(other.result()), criticals(base.result()), 1e-6, "moved");
  CombinedOptions relabel = o;
  std::rotate(relabel.formation.begin(), relabel.formation.begin() + 1, relabel.formation.end());
  const CombinedCaging relabelled(object, relabel);
  expect_same_values(criticals(relabelled.result()), criticals(base.result()), 1e-9, "relabelled");
  for (const auto& s : base.result().solution_sets) {
    EXPECT_GE(s.min_dispersion, 0.0);
    EXPECT_GT(s.quality, 0.0);
  }
}

TEST(CombinedCaging, JsonIsByteIdenticalAcrossThreads) {
  const Object maze = test::canonical("maze.json");
  CombinedOptions o = two_finger_formation(0.5, 0.0);
  const std::string one = dump_json(combined_to_json(CombinedCaging(maze, o).result(), "maze", false));
  o.threads = 2;
  const std::string two = dump_json(combined_to_json(CombinedCaging(maze, o).result(), "maze", false));
  EXPECT_EQ(one, two);
}

// The query: the representatives are caged in their own sets, below the
// lower bound nothing is, and the formation held across the maze's first
// chamber cages it as the two-finger query says (critical distance 6.49).
TEST(CombinedCaging, QueriesAgreeWithTheSets) {
  const Object maze = test::canonical("maze.json");
  CombinedOptions o;
  o.formation = {V(6, 4.6), V(4.6, 4.4)};
  o.lambda = 0.5;
  const CombinedCaging c(maze, o);
  for (const auto& s : c.result().solution_sets) {
    const CombinedAnswer a = c.query(s.representative);
    EXPECT_TRUE(a.caged) << s.id;
    ASSERT_TRUE(a.solution_set.has_value()) << s.id;
    EXPECT_EQ(*a.solution_set, s.id);
    EXPECT_NEAR(*a.critical_value, s.critical_value, 1e-9);
  }
  Placement held{Eigen::VectorXd(V(6, 4.6)), Eigen::VectorXd(V(4.6, 4.4))};
  const CombinedAnswer a = c.query(held);
  ASSERT_TRUE(a.caged);
  const double L2 = V(1.4, 0.2).squaredNorm();
  const TwoFingerCaging two(maze, {});
  const auto q = two.query(held);
  ASSERT_TRUE(q.squeeze.caged);
  EXPECT_NEAR(*a.critical_value, 0.5 * (*q.squeeze.critical_value * *q.squeeze.critical_value / L2 - 1.0), 1e-6);
  Placement close{Eigen::VectorXd(V(6, 4.6)), Eigen::VectorXd(V(6.5, 4.6))};  // on the wall, 0.5 apart
  EXPECT_TRUE(c.query(close).below_lower);
  EXPECT_FALSE(c.query(close).caged);
  EXPECT_THROW((void)c.query({Eigen::VectorXd(V(6, 4.6))}), InputError);
  EXPECT_THROW((void)c.query({Eigen::VectorXd(V(6, 4.6)), Eigen::VectorXd(V(100, 100))}), InputError);
}

// The lower-bound sweep (section 7.4's last paragraph): without a lower bound
// all 14 squeezing sets of the star; above -0.2146 (the low sets' critical
// value) only the 7 whose critical value is 0.1591; above that none.
TEST(CombinedCaging, SweepSnapshotsAreTheRunsAtEachLowerBound) {
  const Object star = test::canonical("star.json");
  const auto snapshots = sweep_lower_bound(star, two_finger_formation(0.5, 0.0), {kNoLower, -0.2, 0.2});
  ASSERT_EQ(snapshots.size(), 3u);
  EXPECT_EQ(snapshots[0].solution_sets.size(), 14u);
  EXPECT_EQ(snapshots[1].solution_sets.size(), 7u);
  EXPECT_EQ(snapshots[2].solution_sets.size(), 0u);
  const CombinedCaging direct(star, two_finger_formation(0.5, -0.2));
  ASSERT_EQ(direct.result().solution_sets.size(), 7u);
  for (std::size_t k = 0; k < 7; ++k) {
    EXPECT_EQ(snapshots[1].solution_sets[k].critical_value, direct.result().solution_sets[k].critical_value);
    EXPECT_NEAR(snapshots[1].solution_sets[k].critical_value, 0.159112, 1e-6);
  }
}

TEST(CombinedCaging, BadOptionsAreRefused) {
  const Object maze = test::canonical("maze.json");
  CombinedOptions o = two_finger_formation(1.5, 0.0);
  EXPECT_THROW(CombinedCaging(maze, o), InputError);
  o = two_finger_formation(0.5, std::nan(""));
  EXPECT_THROW(CombinedCaging(maze, o), InputError);
  o = two_finger_formation(0.5, 0.0);
  o.dispersion = "adj2";
  EXPECT_THROW(CombinedCaging(maze, o), InputError);  // both
  CombinedOptions d;
  d.dispersion = "ring1";
  d.fingers = 3;
  EXPECT_THROW(CombinedCaging(maze, d), InputError);  // not quadratic
  d.dispersion = "lattice";
  d.dispersion_params.edges = {{0, 1, 1.0}};
  d.lower = 0.5;
  EXPECT_THROW(CombinedCaging(maze, d), InputError);  // finger 2 free: no cap
  EXPECT_THROW(CombinedCaging(test::canonical("crate.off"), two_finger_formation(0.5, 0.0)), InputError);  // 3D
}

}  // namespace
}  // namespace caging
