// Convex subproblem solver: hand-derived cells, infeasible, flat and badly
// scaled cells, and random cells solved by the fast path and by Ipopt.
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "caging/solvers/convex_solver.h"
#include "caging/solvers/dispersion.h"
#include "caging/support/error.h"
#include "caging/solvers/polytope_distance.h"
#include "support/random_cells.h"
#include "support/sweep_cases.h"

namespace caging {
namespace {

using testing::random_cell;
using testing::random_simplex;
using testing::simplex_hrep;

HPolytope triangle(double x0, double y0, double x1, double y1, double x2, double y2) {
  return simplex_hrep({Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)});
}

HPolytope box2(double x0, double x1, double y0, double y1) {
  HPolytope p;
  p.A.resize(4, 2);
  p.A << 1, 0, -1, 0, 0, 1, 0, -1;
  p.b.resize(4);
  p.b << x1, -x0, y1, -y0;
  return p;
}

// Checks a Farkas certificate independently from the original rows.
void expect_farkas(const ConfigurationCell& cell, const SolveResult& r, int w) {
  ASSERT_EQ(r.status, SolveStatus::kInfeasible) << r.message;
  ASSERT_GT(r.farkas_y.size(), 0);
  const int n = static_cast<int>(cell.fingers.size());
  Eigen::VectorXd comb = Eigen::VectorXd::Zero(n * w);
  double rhs = 0.0;
  int row = 0;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < cell.fingers[i].A.rows(); ++k, ++row) {
      EXPECT_GE(r.farkas_y(row), 0.0);
      comb.segment(i * w, w) += r.farkas_y(row) * cell.fingers[i].A.row(k).transpose();
      rhs += r.farkas_y(row) * cell.fingers[i].b(k);
    }
  for (int k = 0; k < cell.linear_A.rows(); ++k, ++row) {
    EXPECT_GE(r.farkas_y(row), 0.0);
    comb += r.farkas_y(row) * cell.linear_A.row(k).transpose();
    rhs += r.farkas_y(row) * cell.linear_b(k);
  }
  for (int k = 0; k < cell.equality_A.rows(); ++k) {
    comb += r.farkas_eta(k) * cell.equality_A.row(k).transpose();
    rhs += r.farkas_eta(k) * cell.equality_b(k);
  }
  EXPECT_LT(comb.norm(), 1e-12);
  EXPECT_LT(rhs, -1e-6);
}

TEST(ConvexSolver, TwoTrianglesDistanceIsThePolytopeDistance) {
  // Hand-derived: the closest points are (1, 0) and (2, 0).
  ConfigurationCell cell;
  cell.fingers = {triangle(0, 0, 1, 0, 0, 1), triangle(2, 0, 3, 0, 2, 1)};
  for (const char* name : {"distance", "maxpair", "adjmax"}) {
    const auto d = make_dispersion(name, 2);
    const SolveResult r = ConvexSolver(*d, 2).solve(cell);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    EXPECT_NEAR(r.value, 1.0, 1e-9) << name;
    EXPECT_LE(r.max_violation, 1e-9);
  }
  const auto adj2 = make_dispersion("adj2", 2);
  const SolveResult q = ConvexSolver(*adj2, 2).solve(cell);
  ASSERT_EQ(q.status, SolveStatus::kOptimal);
  EXPECT_NEAR(q.value, 2.0, 1e-12);  // 2 |x_0 - x_1|^2
  EXPECT_NEAR(q.placement(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(q.placement(0, 1), 2.0, 1e-12);
  const auto ring1 = make_dispersion("ring1", 2);
  EXPECT_NEAR(ConvexSolver(*ring1, 2).solve(cell).value, 2.0, 1e-9);
}

TEST(ConvexSolver, RandomTrianglePairsMatchGjk) {
  std::mt19937 rng(21);
  const auto dist = make_dispersion("distance", 2);
  const auto adj2 = make_dispersion("adj2", 2);
  const ConvexSolver sd(*dist, 2), sq(*adj2, 2);
  for (int w : {2, 3}) {
    const ConvexSolver sd_w(*dist, w), sq_w(*adj2, w);
    for (int trial = 0; trial < 300; ++trial) {
      const auto a = random_simplex(w, rng), b = random_simplex(w, rng);
      ConfigurationCell cell;
      cell.fingers = {simplex_hrep(a), simplex_hrep(b)};
      double ref;
      if (w == 2) {
        std::vector<Eigen::Vector2d> pa, pb;
        for (const auto& v : a) pa.emplace_back(v);
        for (const auto& v : b) pb.emplace_back(v);
        ref = polytope_distance<2>(pa, pb).distance;
      } else {
        std::vector<Eigen::Vector3d> pa, pb;
        for (const auto& v : a) pa.emplace_back(v);
        for (const auto& v : b) pb.emplace_back(v);
        ref = polytope_distance<3>(pa, pb).distance;
      }
      const SolveResult r = sd_w.solve(cell);
      ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
      EXPECT_NEAR(r.value, ref, 1e-9);
      const SolveResult q = sq_w.solve(cell);
      ASSERT_EQ(q.status, SolveStatus::kOptimal) << q.message;
      EXPECT_NEAR(q.value, 2.0 * ref * ref, 1e-11);
      EXPECT_LE(q.max_violation, 1e-9);
    }
  }
}

TEST(ConvexSolver, OverlappingCellsCollapseToZero) {
  ConfigurationCell cell;
  cell.fingers = {triangle(0, 0, 2, 0, 0, 2), triangle(1, 0.5, 3, 0.5, 1, 3), box2(0.5, 4, -1, 1)};
  for (const char* name : {"adj2", "maxpair", "adjmax", "ring1"}) {
    const auto d = make_dispersion(name, 3);
    const SolveResult r = ConvexSolver(*d, 2).solve(cell);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    EXPECT_NEAR(r.value, 0.0, 1e-9) << name;
  }
}

TEST(ConvexSolver, EmptyPolytopeIsInfeasibleWithFarkasCertificate) {
  ConfigurationCell cell;
  cell.fingers = {triangle(0, 0, 1, 0, 0, 1), box2(2, 1, 0, 1)};  // x >= 2 and x <= 1
  for (const char* name : {"adj2", "maxpair", "ring1"}) {
    const auto d = make_dispersion(name, 2);
    const SolveResult r = ConvexSolver(*d, 2).solve(cell);
    expect_farkas(cell, r, 2);
    EXPECT_NEAR(r.infeasibility_bound, 0.5, 1e-12) << name;  // (2 - 1) split over two unit rows
  }
  // A zero row with a negative offset.
  ConfigurationCell z;
  z.fingers = {triangle(0, 0, 1, 0, 0, 1), triangle(0, 0, 1, 0, 0, 1)};
  z.fingers[1].A.conservativeResize(4, 2);
  z.fingers[1].b.conservativeResize(4);
  z.fingers[1].A.row(3).setZero();
  z.fingers[1].b(3) = -1.0;
  const auto d = make_dispersion("adj2", 2);
  expect_farkas(z, ConvexSolver(*d, 2).solve(z), 2);
  // Contradicting general linear constraints: x_0 - x_1 >= 5 in x while both in [0, 1].
  ConfigurationCell l;
  l.fingers = {box2(0, 1, 0, 1), box2(0, 1, 0, 1)};
  l.linear_A = Eigen::MatrixXd::Zero(1, 4);
  l.linear_A(0, 0) = -1.0;
  l.linear_A(0, 2) = 1.0;
  l.linear_b = Eigen::VectorXd::Constant(1, -5.0);
  expect_farkas(l, ConvexSolver(*d, 2).solve(l), 2);
}

TEST(ConvexSolver, UnreachableMaximumDistanceIsInfeasible) {
  ConfigurationCell cell;
  cell.fingers = {triangle(0, 0, 1, 0, 0, 1), triangle(2, 0, 3, 0, 2, 1)};  // distance 1
  cell.max_distances = {{0, 1, 0.5}};
  for (const char* name : {"adj2", "maxpair", "ring1"}) {
    const auto d = make_dispersion(name, 2);
    const SolveResult r = ConvexSolver(*d, 2).solve(cell);
    EXPECT_EQ(r.status, SolveStatus::kInfeasible) << name << ": " << r.message;
    EXPECT_GT(r.infeasibility_bound, 0.0);
    EXPECT_LE(r.infeasibility_bound, 0.5 + 1e-9);
  }
  // Reachable: then the value is unchanged (distance 1 <= 1.5).
  cell.max_distances = {{0, 1, 1.5}};
  const auto d = make_dispersion("distance", 2);
  const SolveResult r = ConvexSolver(*d, 2).solve(cell);
  ASSERT_EQ(r.status, SolveStatus::kOptimal);
  EXPECT_NEAR(r.value, 1.0, 1e-9);
}

TEST(ConvexSolver, BindingMaximumDistanceWithAdj2) {
  // Three fingers on a line: x_0 in [0, 1] x [0, 0], x_2 in [4, 5] x [0, 0],
  // x_1 free in a big box. adj2 = |x0-x1|^2 + |x1-x2|^2 + |x2-x0|^2 is least at
  // x0 = 1, x2 = 4, x1 = 2.5: 2.25 + 2.25 + 9 = 13.5. With |x_1 - x_0| <= 1
  // the minimizer moves x_1 to 2 and the value is 1 + 4 + 9 = 14.
  ConfigurationCell cell;
  cell.fingers = {box2(0, 1, 0, 0), box2(-10, 10, -10, 10), box2(4, 5, 0, 0)};
  const auto d = make_dispersion("adj2", 3);
  const ConvexSolver s(*d, 2);
  SolveResult r = s.solve(cell);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.value, 13.5, 1e-12);
  cell.max_distances = {{0, 1, 1.0}};
  r = s.solve(cell);
  ASSERT_EQ(r.status, SolveStatus::kOptimal) << r.message;
  EXPECT_NEAR(r.value, 14.0, 1e-9);
  EXPECT_NEAR(r.placement(0, 1), 2.0, 1e-6);
  EXPECT_LE(r.max_violation, 1e-9);
}

TEST(ConvexSolver, FlatCells) {
  // Facets (opposite rows) and single points, for the quadratic and the
  // interior-point paths.
  ConfigurationCell seg;
  seg.fingers = {box2(0, 1, 0, 0), box2(0.5, 2, 2, 2)};
  ConfigurationCell pt;
  pt.fingers = {box2(0.25, 0.25, 0.5, 0.5), triangle(1, 1, 2, 1, 1, 2)};
  // A point written without opposite rows: y <= 0, y >= x, y >= -x.
  ConfigurationCell hidden;
  hidden.fingers.push_back(HPolytope{});
  hidden.fingers[0].A.resize(3, 2);
  hidden.fingers[0].A << 0, 1, 1, -1, -1, -1;
  hidden.fingers[0].b = Eigen::Vector3d::Zero();
  hidden.fingers.push_back(triangle(3, 4, 4, 4, 3, 5));
  for (const char* name : {"adj2", "distance", "ring1"}) {
    const auto d = make_dispersion(name, 2);
    const ConvexSolver s(*d, 2);
    const double k = std::string(name) == "adj2" ? 2.0 : std::string(name) == "ring1" ? 2.0 : 1.0;
    const auto val = [&](double dist) { return std::string(name) == "adj2" ? k * dist * dist : k * dist; };
    SolveResult r = s.solve(seg);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    EXPECT_NEAR(r.value, val(2.0), 1e-9) << name;
    EXPECT_LE(r.max_violation, 1e-9);
    r = s.solve(pt);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    EXPECT_NEAR(r.value, val(std::hypot(0.75, 0.5)), 1e-9) << name;
    r = s.solve(hidden);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    EXPECT_NEAR(r.value, val(5.0), 1e-8) << name;
    EXPECT_LE(r.max_violation, 1e-9) << name;
  }
  // Equality constraints on the stacked placement (chapter 6.5): x_1 is the
  // midpoint of x_0 and x_2.
  ConfigurationCell mid;
  mid.fingers = {box2(0, 1, 0, 1), box2(-5, 5, -5, 5), box2(3, 4, 0, 1)};
  mid.equality_A = Eigen::MatrixXd::Zero(2, 6);
  for (int k = 0; k < 2; ++k) {
    mid.equality_A(k, 0 + k) = 0.5;
    mid.equality_A(k, 2 + k) = -1.0;
    mid.equality_A(k, 4 + k) = 0.5;
  }
  mid.equality_b = Eigen::VectorXd::Zero(2);
  for (const char* name : {"adj2", "maxpair"}) {
    const auto d = make_dispersion(name, 3);
    const SolveResult r = ConvexSolver(*d, 2).solve(mid);
    ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << ": " << r.message;
    // x_0 = (1, y), x_2 = (3, y), x_1 = (2, y): adj2 = 1 + 1 + 4, maxpair = 2.
    EXPECT_NEAR(r.value, std::string(name) == "adj2" ? 6.0 : 2.0, 1e-9) << name;
    EXPECT_LE(r.max_violation, 1e-9);
  }
}

TEST(ConvexSolver, BadlyScaledCells) {
  std::mt19937 rng(22);
  for (const char* name : {"adj2", "maxpair", "ring1"}) {
    const auto d = make_dispersion(name, 3);
    const ConvexSolver s(*d, 2);
    for (int trial = 0; trial < 20; ++trial) {
      const ConfigurationCell base = random_cell(3, 2, rng);
      const SolveResult r0 = s.solve(base);
      ASSERT_EQ(r0.status, SolveStatus::kOptimal) << r0.message;
      for (double scale : {1e-3, 1e3}) {
        ConfigurationCell c = base;
        for (HPolytope& p : c.fingers) {
          p.b *= scale;
          p.A *= 1e6;  // badly scaled rows too
          p.b *= 1e6;
        }
        const SolveResult r = s.solve(c);
        ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << " scale " << scale << ": " << r.message;
        const double expected = r0.value * std::pow(scale, d->scaling_degree());
        EXPECT_NEAR(r.value, expected, 1e-9 * std::max(1.0, expected)) << name << " scale " << scale;
        EXPECT_LE(r.max_violation, 1e-9 * std::max(1.0, scale));
      }
    }
  }
}

TEST(ConvexSolver, RejectsMismatchedCells) {
  const auto d = make_dispersion("adj2", 3);
  const ConvexSolver s(*d, 2);
  ConfigurationCell c;
  c.fingers = {box2(0, 1, 0, 1), box2(0, 1, 0, 1)};
  EXPECT_THROW((void)s.solve(c), InputError);  // 2 polytopes for 3 fingers
  c.fingers.push_back(box2(0, 1, 0, 1));
  c.max_distances = {{0, 3, 1.0}};
  EXPECT_THROW((void)s.solve(c), InputError);
  c.max_distances = {{0, 1, -1.0}};
  EXPECT_THROW((void)s.solve(c), InputError);
  c.max_distances.clear();
  c.linear_A = Eigen::MatrixXd::Zero(1, 5);
  c.linear_b = Eigen::VectorXd::Zero(1);
  EXPECT_THROW((void)s.solve(c), InputError);
  EXPECT_THROW(ConvexSolver(*d, 4), InputError);
}

// Random cells through both paths (random_cells.h). The Ipopt part is
// limited to keep the suite fast; test_convex_solver_heavy runs a bigger sweep.
TEST(ConvexSolver, RandomCellsAgreeWithIpopt) {
  std::mt19937 rng(23);
  // 440 cells through Ipopt, every kind of case (ConvexSolverHeavy runs more).
  const std::vector<testing::SweepCase> cases{
      {"adj2", 2, 2, 50, false},    {"adj2", 3, 2, 80, false},     {"adj2", 4, 2, 50, false},
      {"adj2", 2, 3, 50, false},    {"adj2", 3, 3, 50, false},     {"maxpair", 3, 2, 30, false},
      {"adjmax", 4, 2, 20, false},  {"maxpair", 3, 3, 20, false},  {"ring1", 3, 2, 20, false},
      {"lattice", 3, 2, 20, false}, {"adj2", 3, 2, 30, true},      {"maxpair", 3, 2, 20, true},
  };
  EXPECT_GE(testing::check_sweeps(cases, rng), 400);
}

// Thousands of random cells through the fast path alone: every one optimal,
// feasible within 1e-9, and no worse than random feasible placements.
TEST(ConvexSolver, ManyRandomCellsFastPathOnly) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int solved = 0;
  for (const char* name : {"adj2", "maxpair", "ring1"})
    for (int w : {2, 3})
      for (int n = 2; n <= (w == 2 ? 4 : 3); ++n) {
        const auto d = make_dispersion(name, n);
        const ConvexSolver s(*d, w);
        for (int k = 0; k < 400; ++k) {
          std::vector<std::vector<Eigen::VectorXd>> simplices;
          ConfigurationCell cell;
          for (int i = 0; i < n; ++i) {
            simplices.push_back(random_simplex(w, rng));
            cell.fingers.push_back(simplex_hrep(simplices.back()));
          }
          const SolveResult r = s.solve(cell);
          ASSERT_EQ(r.status, SolveStatus::kOptimal) << name << " n=" << n << " w=" << w << ": " << r.message;
          EXPECT_LE(cell_violation(cell, r.placement), 1e-9);
          for (int sample = 0; sample < 5; ++sample) {
            Eigen::MatrixXd x = Eigen::MatrixXd::Zero(w, n);
            for (int i = 0; i < n; ++i) {
              std::vector<double> bc(w + 1);
              double sum = 0.0;
              for (double& b : bc) sum += (b = -std::log(u(rng) + 1e-300));
              for (int v = 0; v <= w; ++v) x.col(i) += bc[v] / sum * simplices[i][v];
            }
            EXPECT_GE(d->value(x), r.value - 1e-12 * (1.0 + r.value));
          }
          ++solved;
        }
      }
  EXPECT_EQ(solved, 3 * 5 * 400);
}

}  // namespace
}  // namespace caging
