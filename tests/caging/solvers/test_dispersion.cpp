// Dispersion functions: hand values, rigid-motion invariance, convexity
// (Jensen and the subgradient inequality), homogeneity, symmetries, and the
// factory's input checking.
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "caging/solvers/dispersion.h"
#include "caging/support/error.h"

namespace caging {
namespace {

Eigen::MatrixXd unit_square() {
  Eigen::MatrixXd x(2, 4);
  x << 0, 1, 1, 0, 0, 0, 1, 1;
  return x;
}

Eigen::MatrixXd random_rotation(int w, std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd m(w, w);
  for (int i = 0; i < w; ++i)
    for (int j = 0; j < w; ++j) m(i, j) = g(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  Eigen::MatrixXd q = qr.householderQ();
  if (q.determinant() < 0) q.col(0) *= -1.0;  // proper rotation
  return q;
}

Eigen::MatrixXd random_placement(int w, int n, std::mt19937& rng, double s = 1.0) {
  std::uniform_real_distribution<double> u(-s, s);
  Eigen::MatrixXd x(w, n);
  for (int i = 0; i < w; ++i)
    for (int j = 0; j < n; ++j) x(i, j) = u(rng);
  return x;
}

// Every dispersion the factory makes, for n fingers (lattice in its three p).
std::vector<std::unique_ptr<Dispersion>> all_dispersions(int n) {
  std::vector<std::unique_ptr<Dispersion>> out;
  if (n == 2) out.push_back(make_dispersion("distance", 2));
  for (const char* name : {"maxpair", "adjmax", "adj2", "ring1"}) out.push_back(make_dispersion(name, n));
  DispersionParams lp;
  for (int i = 0; i + 1 < n; ++i) lp.edges.push_back({i, i + 1, 0.5 + i});
  lp.edges.push_back({0, n - 1, 2.0});
  for (double p : {1.0, 2.0, std::numeric_limits<double>::infinity()}) {
    lp.p = p;
    out.push_back(make_dispersion("lattice", n, lp));
  }
  return out;
}

TEST(Dispersion, HandValuesOnUnitSquare) {
  const Eigen::MatrixXd x = unit_square();
  EXPECT_DOUBLE_EQ(make_dispersion("adj2", 4)->value(x), 4.0);
  EXPECT_DOUBLE_EQ(make_dispersion("maxpair", 4)->value(x), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(make_dispersion("adjmax", 4)->value(x), 1.0);
  EXPECT_DOUBLE_EQ(make_dispersion("ring1", 4)->value(x), 4.0);
  DispersionParams ring;
  ring.edges = {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 0, 1.0}};
  ring.p = 2.0;
  EXPECT_DOUBLE_EQ(make_dispersion("lattice", 4, ring)->value(x), 4.0);
  ring.p = 1.0;
  EXPECT_DOUBLE_EQ(make_dispersion("lattice", 4, ring)->value(x), 4.0);
  ring.p = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(make_dispersion("lattice", 4, ring)->value(x), 1.0);
  // Diagonal-only lattice, weighted.
  DispersionParams diag;
  diag.edges = {{0, 2, 3.0}, {1, 3, 0.5}};
  diag.p = 2.0;
  EXPECT_DOUBLE_EQ(make_dispersion("lattice", 4, diag)->value(x), 3.0 * 2.0 + 0.5 * 2.0);
}

TEST(Dispersion, HandValuesTwoFingers) {
  Eigen::MatrixXd x(2, 2);
  x << 0, 3, 0, 4;
  EXPECT_DOUBLE_EQ(make_dispersion("distance", 2)->value(x), 5.0);
  EXPECT_DOUBLE_EQ(make_dispersion("maxpair", 2)->value(x), 5.0);
  EXPECT_DOUBLE_EQ(make_dispersion("adjmax", 2)->value(x), 5.0);
  EXPECT_DOUBLE_EQ(make_dispersion("adj2", 2)->value(x), 50.0);  // the ring has two edges
  EXPECT_DOUBLE_EQ(make_dispersion("ring1", 2)->value(x), 10.0);
  Eigen::MatrixXd y(3, 2);
  y << 1, 2, 1, 3, 1, 3;
  EXPECT_DOUBLE_EQ(make_dispersion("distance", 2)->value(y), 3.0);
}

TEST(Dispersion, RigidMotionInvariance) {
  std::mt19937 rng(11);
  for (int w : {2, 3})
    for (int n = 2; n <= 6; ++n)
      for (const auto& d : all_dispersions(n))
        for (int trial = 0; trial < 40; ++trial) {
          const Eigen::MatrixXd x = random_placement(w, n, rng);
          const Eigen::MatrixXd r = random_rotation(w, rng);
          const Eigen::VectorXd t = random_placement(w, 1, rng, 5.0);
          const Eigen::MatrixXd y = (r * x).colwise() + t;
          const double v = d->value(x);
          EXPECT_NEAR(d->value(y), v, 1e-12 * (1.0 + v)) << d->name() << " n=" << n << " w=" << w;
        }
}

TEST(Dispersion, ConvexAlongRandomSegments) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  for (int w : {2, 3})
    for (int n = 2; n <= 6; ++n)
      for (const auto& d : all_dispersions(n))
        for (int trial = 0; trial < 40; ++trial) {
          const Eigen::MatrixXd x = random_placement(w, n, rng), y = random_placement(w, n, rng);
          const double vx = d->value(x), vy = d->value(y);
          for (int k = 0; k < 5; ++k) {
            const double t = u01(rng);
            const double vm = d->value((1.0 - t) * x + t * y);
            EXPECT_LE(vm, (1.0 - t) * vx + t * vy + 1e-12) << d->name();
          }
          // Subgradient inequality f(y) >= f(x) + <g(x), y - x>.
          const Eigen::MatrixXd g = d->gradient(x);
          EXPECT_GE(vy, vx + (g.array() * (y - x).array()).sum() - 1e-12) << d->name();
        }
}

TEST(Dispersion, GradientMatchesFiniteDifferencesWhereSmooth) {
  std::mt19937 rng(13);
  for (int n = 2; n <= 5; ++n)
    for (const auto& d : all_dispersions(n)) {
      const Eigen::MatrixXd x = random_placement(2, n, rng);
      const Eigen::MatrixXd g = d->gradient(x);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < n; ++j) {
          Eigen::MatrixXd xp = x, xm = x;
          const double h = 1e-6;
          xp(i, j) += h;
          xm(i, j) -= h;
          // Random placements have distinct distances: max-type is smooth here.
          EXPECT_NEAR((d->value(xp) - d->value(xm)) / (2 * h), g(i, j), 1e-6) << d->name();
        }
    }
}

TEST(Dispersion, ZeroWhenCollapsedAndHomogeneous) {
  std::mt19937 rng(14);
  for (int n = 2; n <= 5; ++n)
    for (const auto& d : all_dispersions(n)) {
      Eigen::MatrixXd c(3, n);
      c.colwise() = Eigen::Vector3d(0.3, -2.0, 7.0);
      EXPECT_EQ(d->value(c), 0.0) << d->name();
      const Eigen::MatrixXd x = random_placement(3, n, rng);
      for (double s : {0.01, 3.0, 250.0})
        EXPECT_NEAR(d->value(s * x), std::pow(s, d->scaling_degree()) * d->value(x),
                    1e-12 * std::pow(s, d->scaling_degree()) * (1.0 + d->value(x)))
            << d->name();
    }
  EXPECT_EQ(make_dispersion("adj2", 3)->scaling_degree(), 2);
  EXPECT_EQ(make_dispersion("maxpair", 3)->scaling_degree(), 1);
  EXPECT_EQ(make_dispersion("ring1", 3)->scaling_degree(), 1);
}

TEST(Dispersion, QuadraticFormAndLaplacian) {
  std::mt19937 rng(15);
  for (int n = 2; n <= 5; ++n) {
    const auto d = make_dispersion("adj2", n);
    ASSERT_TRUE(d->is_quadratic());
    const Eigen::MatrixXd x = random_placement(3, n, rng);
    EXPECT_NEAR((x * d->laplacian() * x.transpose()).trace(), d->value(x), 1e-12);
    const Eigen::MatrixXd h = d->hessian(3);
    const Eigen::Map<const Eigen::VectorXd> z(x.data(), 3 * n);
    EXPECT_NEAR(0.5 * z.dot(h * z), d->value(x), 1e-12);
  }
  EXPECT_FALSE(make_dispersion("maxpair", 3)->is_quadratic());
  EXPECT_THROW((void)make_dispersion("maxpair", 3)->hessian(2), std::logic_error);
}

std::size_t factorial(int n) { return n <= 1 ? 1 : static_cast<std::size_t>(n) * factorial(n - 1); }

TEST(Dispersion, SymmetriesLeaveTheValueUnchanged) {
  std::mt19937 rng(16);
  for (int n = 2; n <= 6; ++n)
    for (const auto& d : all_dispersions(n)) {
      const auto sym = d->symmetries();
      ASSERT_FALSE(sym.empty());
      for (const auto& p : sym) {
        for (int trial = 0; trial < 5; ++trial) {
          const Eigen::MatrixXd x = random_placement(2, n, rng);
          Eigen::MatrixXd y(2, n);
          for (int k = 0; k < n; ++k) y.col(k) = x.col(p[k]);
          EXPECT_NEAR(d->value(y), d->value(x), 1e-12) << d->name();
        }
      }
    }
  // Group orders: the dihedral group for rings, everything for maxpair.
  for (int n = 3; n <= 6; ++n) {
    EXPECT_EQ(make_dispersion("adj2", n)->symmetries().size(), static_cast<std::size_t>(2 * n));
    EXPECT_EQ(make_dispersion("adjmax", n)->symmetries().size(), static_cast<std::size_t>(2 * n));
    EXPECT_EQ(make_dispersion("ring1", n)->symmetries().size(), static_cast<std::size_t>(2 * n));
    EXPECT_EQ(make_dispersion("maxpair", n)->symmetries().size(), factorial(n));
  }
  EXPECT_EQ(make_dispersion("distance", 2)->symmetries().size(), 2u);
  EXPECT_EQ(make_dispersion("adj2", 2)->symmetries().size(), 2u);
  // A weighted path 0-1-2 with equal weights: identity and reversal only.
  DispersionParams path;
  path.edges = {{0, 1, 1.0}, {1, 2, 1.0}};
  EXPECT_EQ(make_dispersion("lattice", 3, path)->symmetries().size(), 2u);
  path.edges = {{0, 1, 1.0}, {1, 2, 2.0}};
  EXPECT_EQ(make_dispersion("lattice", 3, path)->symmetries().size(), 1u);
  // A non-symmetry really changes the value (the check is not vacuous).
  const auto adj = make_dispersion("adj2", 4);
  Eigen::MatrixXd sq = unit_square();
  Eigen::MatrixXd swapped = sq;
  swapped.col(1).swap(swapped.col(2));  // (0 2 1 3) is not a ring symmetry
  EXPECT_GT(std::abs(adj->value(swapped) - adj->value(sq)), 1.0);
}

TEST(Dispersion, FactoryRejectsBadInput) {
  EXPECT_THROW((void)make_dispersion("adj3", 3), InputError);
  EXPECT_THROW((void)make_dispersion("distance", 3), InputError);
  EXPECT_THROW((void)make_dispersion("adj2", 1), InputError);
  DispersionParams e;
  e.edges = {{0, 1, 1.0}};
  EXPECT_THROW((void)make_dispersion("adj2", 3, e), InputError);
  EXPECT_THROW((void)make_dispersion("lattice", 3), InputError);  // no edges
  DispersionParams bad = e;
  bad.p = 3.0;
  EXPECT_THROW((void)make_dispersion("lattice", 3, bad), InputError);
  bad = e;
  bad.edges = {{0, 3, 1.0}};
  EXPECT_THROW((void)make_dispersion("lattice", 3, bad), InputError);
  bad.edges = {{1, 1, 1.0}};
  EXPECT_THROW((void)make_dispersion("lattice", 3, bad), InputError);
  bad.edges = {{0, 1, -1.0}};
  EXPECT_THROW((void)make_dispersion("lattice", 3, bad), InputError);
  bad.edges = {{0, 1, 0.0}};
  EXPECT_THROW((void)make_dispersion("lattice", 3, bad), InputError);
  bad.edges = {{0, 1, std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_THROW((void)make_dispersion("lattice", 3, bad), InputError);
  try {
    (void)make_dispersion("adj3", 3);
  } catch (const InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("unknown name 'adj3'"), std::string::npos) << ex.what();
  }
  // Placement shape errors.
  const auto d = make_dispersion("adj2", 3);
  EXPECT_THROW((void)d->value(Eigen::MatrixXd::Zero(2, 4)), InputError);
  EXPECT_THROW((void)d->value(Eigen::MatrixXd::Zero(4, 3)), InputError);
}

}  // namespace
}  // namespace caging
