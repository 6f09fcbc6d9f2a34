// Random configuration cells for the convex-solver suites: each finger in its
// own random triangle (2D) or tetrahedron (3D), in H-representation.
#pragma once
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "caging/solvers/convex_solver.h"
#include "caging/solvers/dispersion.h"

namespace caging::testing {

/// H-representation (outward unit normals) of the simplex with the given w + 1 vertices.
inline HPolytope simplex_hrep(const std::vector<Eigen::VectorXd>& v) {
  const int w = static_cast<int>(v[0].size());
  HPolytope p;
  p.A.resize(w + 1, w);
  p.b.resize(w + 1);
  for (int f = 0; f <= w; ++f) {
    // Facet opposite vertex f.
    std::vector<Eigen::VectorXd> pts;
    for (int k = 0; k <= w; ++k)
      if (k != f) pts.push_back(v[k]);
    Eigen::VectorXd nrm(w);
    if (w == 2) {
      const Eigen::VectorXd d = pts[1] - pts[0];
      nrm << d(1), -d(0);
    } else {
      const Eigen::Vector3d a = pts[1] - pts[0], b = pts[2] - pts[0];
      nrm = a.cross(b);
    }
    nrm.normalize();
    double off = nrm.dot(pts[0]);
    if (nrm.dot(v[f]) > off) {
      nrm = -nrm;
      off = -off;
    }
    p.A.row(f) = nrm.transpose();
    p.b(f) = off;
  }
  return p;
}

/// A random simplex inside [-extent, extent]^w with size about `size`, not too flat.
inline std::vector<Eigen::VectorXd> random_simplex(int w, std::mt19937& rng, double extent = 1.0, double size = 0.6) {
  std::uniform_real_distribution<double> c(-extent, extent), u(-size, size);
  for (;;) {
    Eigen::VectorXd center(w);
    for (int k = 0; k < w; ++k) center(k) = c(rng);
    std::vector<Eigen::VectorXd> v;
    Eigen::MatrixXd m(w, w);
    for (int k = 0; k <= w; ++k) {
      Eigen::VectorXd p(w);
      for (int j = 0; j < w; ++j) p(j) = center(j) + u(rng);
      v.push_back(p);
    }
    for (int k = 0; k < w; ++k) m.col(k) = v[k + 1] - v[0];
    double vol = std::abs(m.determinant());
    double edge = 0.0;
    for (int k = 0; k < w; ++k) edge = std::max(edge, m.col(k).norm());
    if (vol > 0.02 * std::pow(edge, w)) return v;
  }
}

inline ConfigurationCell random_cell(int n, int w, std::mt19937& rng, double extent = 1.0) {
  ConfigurationCell cell;
  for (int i = 0; i < n; ++i) cell.fingers.push_back(simplex_hrep(random_simplex(w, rng, extent)));
  return cell;
}

// Random cells through both paths. The Ipopt part is limited to keep the
// suite fast; test_convex_solver_heavy runs a bigger sweep.
struct Sweep {
  int agree = 0, ipopt_failed = 0, fast_failed = 0;
  double worst = 0.0;
};

inline Sweep sweep(const std::string& name, int n, int w, int count, std::mt19937& rng, bool with_maxdist) {
  Sweep out;
  DispersionParams params;
  if (name == "lattice") {
    params.edges = {{0, 1, 1.0}, {1, n - 1, 0.5}};
    params.p = std::numeric_limits<double>::infinity();
  }
  const auto d = make_dispersion(name, n, params);
  const ConvexSolver s(*d, w);
  std::uniform_real_distribution<double> u(0.2, 1.5);
  for (int k = 0; k < count; ++k) {
    ConfigurationCell cell = random_cell(n, w, rng);
    if (with_maxdist) cell.max_distances = {{0, 1, u(rng)}};
    const SolveResult f = s.solve(cell);
    const SolveResult g = solve_with_ipopt(*d, w, cell);
    if (f.status == SolveStatus::kNumericalFailure) {
      ++out.fast_failed;
      ADD_FAILURE() << name << " n=" << n << " w=" << w << ": fast path failed: " << f.message;
      continue;
    }
    if (f.status == SolveStatus::kOptimal) {
      EXPECT_LE(f.max_violation, 1e-9);
      EXPECT_LE(cell_violation(cell, f.placement), 1e-9);
      EXPECT_NEAR(d->value(f.placement), f.value, 1e-12 * (1.0 + f.value));
    }
    if (g.status == SolveStatus::kNumericalFailure) {
      ++out.ipopt_failed;
      continue;
    }
    EXPECT_EQ(f.status, g.status) << name << " n=" << n << " w=" << w << " fast " << f.message << " ipopt "
                                  << g.message;
    if (f.status == SolveStatus::kOptimal && g.status == SolveStatus::kOptimal) {
      const double diff = std::abs(f.value - g.value);
      out.worst = std::max(out.worst, diff);
      EXPECT_LE(diff, 1e-6) << name << " n=" << n << " w=" << w << " fast " << f.value << " ipopt " << g.value;
      // The fast path is never worse than Ipopt's feasible point beyond its tolerance.
      EXPECT_LE(f.value, g.value + 1e-9) << name;
      ++out.agree;
    }
  }
  return out;
}

}  // namespace caging::testing
