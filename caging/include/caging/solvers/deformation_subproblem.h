#pragma once
#include <vector>

#include <Eigen/Core>

#include "caging/solvers/deformation.h"

namespace caging {

/// A compact convex region of the plane (a polygon, a segment or a point)
/// prepared for the deformation subproblems: a point of it is origin +
/// basis * xi for xi in R^dim with rows . xi <= offsets (dim 2: the hull's
/// edges; dim 1: 0 <= xi <= 1; dim 0: no row). Built once per cell, facet or
/// rotation piece and shared by every subproblem that uses it.
struct ConvexRegion {
  int dim = 0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  Eigen::Matrix2d basis = Eigen::Matrix2d::Zero();  ///< first dim columns used
  std::vector<Eigen::Vector2d> rows;                 ///< dim 1: only x() used
  std::vector<double> offsets;
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  ///< a strictly interior xi (the vertices' mean)
  std::vector<Eigen::Vector2d> vertices;  ///< the hull (counter-clockwise), the segment's ends, or the point

  [[nodiscard]] Eigen::Vector2d point(const Eigen::Vector2d& xi) const;
  /// The point of the region closest to p.
  [[nodiscard]] Eigen::Vector2d closest(const Eigen::Vector2d& p) const;
};

/// The region spanned by the points (their convex hull): a point when they
/// all lie within 1e-12 (relative) of the first, a segment when the hull's
/// width is below 1e-12 times its length, else a polygon.
[[nodiscard]] ConvexRegion make_convex_region(const std::vector<Eigen::Vector2d>& points);

/// One subproblem of the robust-caging roadmaps (sections 8.4-8.5): the least
/// value of max_b ||s(x, r_b, t_b)||_p over x_i in fingers[i], r_b in
/// rotations[b] and t_b in R^2, for one rotation region b (a node: the
/// minimum of delta^j over a cell or a transition) or two ((KP)_{i,j}: the
/// lowest level at which the sublevel sets of delta^i and delta^j meet in
/// the cell). A rotation region is a piece R_j (lower bound) or one unit
/// vector r_j (upper bound).
struct DeformationSubproblem {
  const Formation* formation = nullptr;
  DeformationNorm norm = DeformationNorm::kTwo;
  std::vector<const ConvexRegion*> fingers;
  std::vector<const ConvexRegion*> rotations;  ///< 1 or 2
};

struct DeformationSolution {
  bool converged = false;
  /// Certified: never above the true minimum. From the barrier method's
  /// duality gap: at a point whose Newton decrement for t f + phi is lambda
  /// (<= 0.1 required), f - p* <= (nu + 2 sqrt(nu) lambda) / t, nu the
  /// barrier's parameter; the bound subtracts that and a relative 1e-12 for
  /// rounding, then clamps at 0 (a norm). Not converged: 0, which is safe.
  double lower = 0.0;
  /// The objective at the returned point (an upper bound on the minimum).
  double value = 0.0;
  std::vector<Eigen::Vector2d> x;  ///< the finger positions of that point
  std::vector<Eigen::Vector2d> r;  ///< the rotation of each block there
  int newton_steps = 0;
};

/// Solves one subproblem by a primal barrier method (Newton with
/// backtracking on the second-order-cone epigraph form: p = infinity, one
/// level l >= |Delta_bi|; p = 1, s_bi >= |Delta_bi| and sum_i s_bi <= l;
/// p = 2, ||Delta_b|| <= l), from the regions' interior points, until the
/// gap nu / t is below 1e-9 (normalized units). Thread-safe.
[[nodiscard]] DeformationSolution solve_deformation_subproblem(const DeformationSubproblem& problem);

}  // namespace caging
