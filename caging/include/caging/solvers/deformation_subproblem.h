#pragma once
#include <concepts>
#include <vector>

#include <Eigen/Core>

#include "caging/solvers/deformation.h"

namespace caging {

/// A compact convex region of R^D (a polytope, a polygon, a segment or a
/// point) prepared for the deformation subproblems: a point of it is origin
/// + basis * xi for xi in R^dim with rows . xi <= offsets (dim = D or, in
/// 3D, a planar polygon: the hull's edges, or facets, in xi; dim 1: 0 <= xi
/// <= 1; dim 0: no row). Built once per cell, facet or rotation piece and
/// shared by every subproblem that uses it. Rotation pieces are 2D regions
/// whatever the workspace's dimension.
template <int D>
struct ConvexRegionOf {
  using Point = Eigen::Matrix<double, D, 1>;
  int dim = 0;
  Point origin = Point::Zero();
  Eigen::Matrix<double, D, D> basis = Eigen::Matrix<double, D, D>::Zero();  ///< first dim columns used
  std::vector<Point> rows;                                                  ///< first dim coordinates used
  std::vector<double> offsets;
  Point start = Point::Zero();  ///< a strictly interior xi (the vertices' mean)
  /// 2D: the hull (counter-clockwise), the segment's ends, or the point; 3D:
  /// the polytope's or polygon's hull vertices, the segment's ends, or the point.
  std::vector<Point> vertices;

  [[nodiscard]] Point point(const Point& xi) const;
  /// The point of the region closest to p; for a 3D polytope a point of it
  /// near that one (Dykstra's projections, then pulled towards `start` until
  /// every row holds: always in the region, which is what the roadmap's
  /// cheap upper bounds need).
  [[nodiscard]] Point closest(const Point& p) const;

 private:
  [[nodiscard]] Point near_point_of_polytope(const Point& p) const;
};
using ConvexRegion = ConvexRegionOf<2>;

/// The region spanned by the points (their convex hull): a point when they
/// all lie within 1e-12 (relative) of the first, a segment when the hull's
/// width is below 1e-12 times its length, else a polygon.
[[nodiscard]] ConvexRegionOf<2> make_convex_region(const std::vector<Eigen::Vector2d>& points);
/// 3D likewise: a point, a segment, a planar polygon when the points lie
/// within 1e-12 (relative) of a plane (its 2D hull in an orthonormal frame of
/// the plane), else a polytope whose rows are its facet planes (found by
/// enumerating the planes through three of the points that have every point
/// on one side; cells and facets have few vertices).
/// (A template only so that a braced list of 2D points picks the 2D overload.)
template <typename Point>
  requires std::same_as<Point, Eigen::Vector3d>
[[nodiscard]] ConvexRegionOf<3> make_convex_region(const std::vector<Point>& points);

/// One subproblem of the robust-caging roadmaps (sections 8.4-8.5): the least
/// value of max_b ||s(x, r_b, t_b)||_p over x_i in fingers[i], r_b in
/// rotations[b] and t_b in R^D, for one rotation region b (a node: the
/// minimum of delta^j over a cell or a transition) or two ((KP)_{i,j}: the
/// lowest level at which the sublevel sets of delta^i and delta^j meet in
/// the cell). A rotation region is a piece R_j (lower bound) or one unit
/// vector r_j (upper bound). In 3D the rotation is about the formation's
/// axis: s_i = x_i - L_i r - (o_i . a) a - t is affine in (x, r, t) as in 2D,
/// so the problem stays a second-order-cone program (3D cones).
template <int D>
struct DeformationSubproblemOf {
  const FormationOf<D>* formation = nullptr;
  DeformationNorm norm = DeformationNorm::kTwo;
  std::vector<const ConvexRegionOf<D>*> fingers;
  std::vector<const ConvexRegionOf<2>*> rotations;  ///< 1 or 2
};
using DeformationSubproblem = DeformationSubproblemOf<2>;

template <int D>
struct DeformationSolutionOf {
  bool converged = false;
  /// Certified: never above the true minimum. From the barrier method's
  /// duality gap: at a point whose Newton decrement for t f + phi is lambda
  /// (<= 0.1 required), f - p* <= (nu + 2 sqrt(nu) lambda) / t, nu the
  /// barrier's parameter; the bound subtracts that and a relative 1e-12 for
  /// rounding, then clamps at 0 (a norm). Not converged: 0, which is safe.
  double lower = 0.0;
  /// The objective at the returned point (an upper bound on the minimum).
  double value = 0.0;
  std::vector<Eigen::Matrix<double, D, 1>> x;  ///< the finger positions of that point
  std::vector<Eigen::Vector2d> r;              ///< the rotation of each block there
  int newton_steps = 0;
};
using DeformationSolution = DeformationSolutionOf<2>;

/// Solves one subproblem by a primal barrier method (Newton with
/// backtracking on the second-order-cone epigraph form: p = infinity, one
/// level l >= |Delta_bi|; p = 1, s_bi >= |Delta_bi| and sum_i s_bi <= l;
/// p = 2, ||Delta_b|| <= l), from the regions' interior points, until the
/// gap nu / t is below 1e-9 (normalized units). Thread-safe.
[[nodiscard]] DeformationSolutionOf<2> solve_deformation_subproblem(const DeformationSubproblemOf<2>& problem);
[[nodiscard]] DeformationSolutionOf<3> solve_deformation_subproblem(const DeformationSubproblemOf<3>& problem);

}  // namespace caging
