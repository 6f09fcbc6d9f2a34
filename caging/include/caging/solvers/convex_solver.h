#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/geometry/half_spaces.h"
#include "caging/solvers/dispersion.h"

namespace caging {

/// A convex polytope in H-representation {x in R^w : A x <= b} (A is m x w).
/// Rows need not be normalized; two rows with opposite normals whose offsets
/// cancel (a facet shared by two cells) are treated as one equality.
struct HPolytope {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
};

/// The solvers' dense form of a polytope: one row of A and b per half-space,
/// in order.
template <int D>
[[nodiscard]] HPolytope to_hpolytope(const HalfSpaces<D>& p) {
  HPolytope out;
  out.A.resize(static_cast<Eigen::Index>(p.normals.size()), D);
  out.b.resize(static_cast<Eigen::Index>(p.normals.size()));
  for (std::size_t k = 0; k < p.normals.size(); ++k) {
    out.A.row(static_cast<Eigen::Index>(k)) = p.normals[k].transpose();
    out.b(static_cast<Eigen::Index>(k)) = p.offsets[k];
  }
  return out;
}

/// |x_i - x_j| <= distance (0-based fingers), a second-order-cone constraint.
struct MaxDistanceConstraint {
  int i = 0;
  int j = 1;
  double distance = 0.0;
};

/// The feasible set of one convex subproblem: finger i in fingers[i], plus
/// optional convex constraints. Linear rows act on the stacked placement
/// z = (x_0, ..., x_{n-1}) (n w columns, see dispersion.h); they express the
/// convex pieces of approximated non-convex constraints (thesis chapter VI).
struct ConfigurationCell {
  std::vector<HPolytope> fingers;
  std::vector<MaxDistanceConstraint> max_distances;
  Eigen::MatrixXd linear_A;  ///< linear_A z <= linear_b (0 rows: none)
  Eigen::VectorXd linear_b;
  Eigen::MatrixXd equality_A;  ///< equality_A z == equality_b (0 rows: none)
  Eigen::VectorXd equality_b;
};

enum class SolveStatus {
  kOptimal,           ///< value and placement are optimal within the tolerances, placement re-checked feasible
  kInfeasible,        ///< the cell is empty (certificate in SolveResult)
  kNumericalFailure,  ///< no verdict: neither optimality nor infeasibility could be certified
};
[[nodiscard]] const char* to_string(SolveStatus status);

/// Tolerances of the solvers. Distances are in placement units; every row is
/// normalized to a unit normal before tolerances are applied.
struct SolverSettings {
  /// The returned placement violates no constraint by more than this (re-checked).
  double feasibility_tolerance = 1e-9;
  /// Interior-point path: stop when the certified duality gap is below
  /// value_tolerance * max(1, |value|).
  double value_tolerance = 1e-10;
  /// Opposite rows whose normalized offsets cancel within this are one equality.
  double equality_tolerance = 1e-12;
  /// Cap on active-set changes / Newton steps.
  int max_iterations = 1000;
};

struct SolveResult {
  SolveStatus status = SolveStatus::kNumericalFailure;
  /// Dispersion at `placement` (optimal status only; NaN otherwise).
  double value = std::numeric_limits<double>::quiet_NaN();
  /// Upper bound on value - optimum certified by the method (0: exact up to
  /// rounding, as the active-set path with its KKT check; the barrier's gap).
  double gap = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd placement;  ///< w x n minimizer (optimal status only)
  /// Largest constraint violation of `placement` (unit rows), re-checked.
  double max_violation = std::numeric_limits<double>::quiet_NaN();
  int iterations = 0;
  /// Infeasible status, linear constraints: Farkas multipliers y >= 0 over all
  /// inequality rows in order (finger 0's rows, ..., finger n-1's rows, then
  /// linear_A's rows), eta over equality_A's rows, such that
  /// y^T A_all + eta^T E = 0 and y^T b_all + eta^T e = -infeasibility_bound < 0
  /// (unnormalized rows). Empty when the certificate is a barrier bound instead.
  Eigen::VectorXd farkas_y;
  Eigen::VectorXd farkas_eta;
  /// Infeasible status: a certified lower bound (> 0) on the constraint violation
  /// of every placement (for the Farkas case, of the combination above).
  double infeasibility_bound = 0.0;
  std::string method;   ///< "active-set", "interior-point" or "ipopt"
  std::string message;  ///< what went wrong, for a numerical failure
};

/// Fast path: minimizes a dispersion over configuration cells. Quadratic
/// dispersions (adj2, lattice p = 2) with linear constraints only: a
/// Goldfarb-Idnani dual active-set QP on a Hessian regularized along its
/// (translation) null space, then an exact primal active-set phase on the true
/// semidefinite Hessian finished by a KKT check. Norm-type dispersions, or any
/// maximum-distance constraint: an epigraph second-order-cone program solved by
/// a primal barrier method (Newton, gap certified), after a dual active-set
/// feasibility phase that certifies linear infeasibility with a Farkas vector.
/// Construction copies what it needs from the dispersion; solve() is const and
/// thread-safe.
class ConvexSolver {
 public:
  /// Throws InputError if dimension is not 2 or 3.
  ConvexSolver(const Dispersion& dispersion, int dimension, SolverSettings settings = {});
  /// A convex quadratic z^T Q z on stacked placements (Q symmetric positive
  /// semidefinite, n w x n w, its null space the translations), e.g. the
  /// formation dispersion of formation_dispersion.h without its constant.
  /// Takes the active-set path. Throws InputError on a wrong size.
  ConvexSolver(const Eigen::MatrixXd& quadratic_form, int fingers, int dimension, SolverSettings settings = {});
  ~ConvexSolver();
  ConvexSolver(const ConvexSolver& other);
  ConvexSolver& operator=(const ConvexSolver& other);
  ConvexSolver(ConvexSolver&&) noexcept;
  ConvexSolver& operator=(ConvexSolver&&) noexcept;

  /// Throws InputError if the cell does not match (finger count, polytope
  /// columns, row counts, linear columns != n w, finger index out of range,
  /// non-finite data, negative distance).
  [[nodiscard]] SolveResult solve(const ConfigurationCell& cell) const;

  [[nodiscard]] int fingers() const;
  [[nodiscard]] int dimension() const;

  struct Impl;

 private:
  std::unique_ptr<const Impl> impl_;
};

/// Reference path settings (Ipopt 3.11, MUMPS).
struct IpoptSettings {
  double tolerance = 1e-10;  ///< Ipopt `tol` and `constr_viol_tol`
  int max_iterations = 3000;
  int print_level = 0;
  /// The returned point must violate no constraint by more than this.
  double feasibility_tolerance = 1e-9;
};

/// Reference path: the same subproblem through Ipopt with smooth constraints:
/// quadratic dispersions directly; max-type ones as min s s.t.
/// w_e^2 |x_i - x_j|^2 <= s; sum-of-norm ones as min sum w_e t_e s.t.
/// t_e^2 >= |x_i - x_j|^2, t_e >= 0 (smooth but not convex as written, and
/// degenerate where a term vanishes); maximum distances as |x_i - x_j|^2 <= d^2.
/// Ipopt's status is mapped to a verdict and the point re-checked. The value is
/// the dispersion evaluated at the returned placement. Slow (milliseconds).
[[nodiscard]] SolveResult solve_with_ipopt(const Dispersion& dispersion, int dimension,
                                           const ConfigurationCell& cell, const IpoptSettings& settings = {});

/// Largest violation of the cell's constraints at a w x n placement, every row
/// normalized to a unit normal (equalities count |residual|; distances in units).
[[nodiscard]] double cell_violation(const ConfigurationCell& cell, const Eigen::Ref<const Eigen::MatrixXd>& placement);

/// Checks that a cell matches n fingers in dimension w; throws InputError naming the problem.
void validate_cell(const ConfigurationCell& cell, int fingers, int dimension);

}  // namespace caging
