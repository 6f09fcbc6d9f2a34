#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/solvers/dispersion.h"

namespace caging {

/// A convex quadratic dispersion on stacked 2D placements z = (x_0, ...,
/// x_{n-1}): value(z) = z^T Q z + constant, Q symmetric positive semidefinite
/// whose null space is the translations (so the least value, `constant`, is
/// attained exactly at the collapsed placements). Combined squeezing and
/// stretching caging (thesis chapter VII) works with this form: the
/// formation-fixing dispersion delta_p^2 of section 7.2.1, or a quadratic
/// pair dispersion (adj2, lattice p = 2). 2D only. Immutable.
class QuadraticDispersion {
 public:
  /// delta_p^2 = lambda (r^T r - 1) + (1 - lambda) |x - A_p (r, t)|^2 with
  /// (r, t) = A_p^+ x (section 7.2.1) for the formation p (user frame; its
  /// position and orientation do not matter). Throws InputError for fewer
  /// than 2 points, non-finite numbers, a degenerate formation (all points
  /// equal) or lambda outside (0, 1).
  static QuadraticDispersion formation(const std::vector<Eigen::Vector2d>& formation, double lambda);
  /// A quadratic pair dispersion (kSumOfSquares): value = trace(X L X^T).
  /// Throws InputError for a norm-type dispersion.
  static QuadraticDispersion pair(const Dispersion& dispersion);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] int fingers() const { return fingers_; }
  [[nodiscard]] const Eigen::MatrixXd& form() const { return Q_; }
  [[nodiscard]] double constant() const { return constant_; }
  /// The least value (at every collapsed placement).
  [[nodiscard]] double collapsed_value() const { return constant_; }
  [[nodiscard]] bool is_formation() const { return lambda_ > 0.0; }
  [[nodiscard]] double lambda() const { return lambda_; }

  [[nodiscard]] double value(const Eigen::VectorXd& z) const { return z.dot(Q_ * z) + constant_; }
  [[nodiscard]] double value(const std::vector<Eigen::Vector2d>& x) const;
  /// Least value on the segment z + s d, s in [0, 1] (a convex parabola, in
  /// closed form); `at` receives the minimizing s.
  [[nodiscard]] double segment_minimum(const Eigen::VectorXd& z, const Eigen::VectorXd& d, double* at = nullptr) const;
  /// The least s in [0, 1] with value(z + s d) <= level, given value(z) >=
  /// level >= value(z + d) (the first crossing of the level along the segment).
  [[nodiscard]] double first_crossing(const Eigen::VectorXd& z, const Eigen::VectorXd& d, double level) const;

  /// The same dispersion of placements expressed in a frame whose lengths
  /// are those of this one divided by `length_unit` (the normalized frame of
  /// an object of scale `length_unit`): Q * length_unit^2. Values do not change.
  [[nodiscard]] QuadraticDispersion in_units_of(double length_unit) const;

  /// An upper bound on the largest distance between two fingers of any
  /// placement whose value is below `level` (this frame's lengths); +infinity
  /// when the value does not bound it (pair terms that leave a finger free).
  [[nodiscard]] double diameter_bound(double level) const;

  /// Finger permutations p that leave the value unchanged (value(Y) ==
  /// value(X) for Y.col(k) = X.col(p[k])), identity first; brute force up to
  /// 7 fingers, the identity alone above.
  [[nodiscard]] std::vector<std::vector<int>> symmetries() const;

 private:
  QuadraticDispersion() = default;
  std::string name_;
  int fingers_ = 0;
  Eigen::MatrixXd Q_;
  double constant_ = 0.0;
  double lambda_ = 0.0;              // the formation's lambda; 0 for a pair dispersion
  double formation_diameter_ = 0.0;  // formation: largest distance between two of its points (user lengths)
  double pair_weight_ = 0.0;         // pair: least summed weight of a pair on a spanning tree; 0: not connected
  double unit_ = 1.0;                // lengths of this frame = user lengths / unit_
};

}  // namespace caging
