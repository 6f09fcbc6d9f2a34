// The quadratic dispersions of combined squeezing and stretching caging
// (thesis chapter VII): the formation-fixing delta_p^2 of section 7.2.1 and
// the quadratic pair dispersions, both as z^T Q z + constant.
//
// delta_p^2. With A_p the 2n x 4 matrix whose rows for finger i are
// (p_i, p_i^perp, I_2), A_p (r, t) is the formation rotated and scaled by r
// (as a complex number) and translated by t. (r, t) = A_p^+ x = M x is
// linear in x, so with R the first two rows of M and P = A_p M the
// projection onto the similar copies of p:
//   delta_p^2 = lambda x^T R^T R x - lambda + (1 - lambda) x^T (I - P) x,
// a convex quadratic (both parts are squared norms of linear maps) whose
// null space is the translations (r = 0 and x = A_p (0, t)): least value
// -lambda at the collapsed placements.
#include "caging/solvers/formation_dispersion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include <Eigen/Dense>

#include "caging/support/disjoint_sets.h"
#include "caging/support/error.h"

namespace caging {

QuadraticDispersion QuadraticDispersion::formation(const std::vector<Eigen::Vector2d>& formation, double lambda) {
  if (!(lambda > 0.0 && lambda < 1.0))
    throw InputError("--lambda: " + std::to_string(lambda) + " is not in (0, 1)");
  const int n = static_cast<int>(formation.size());
  if (n < 2) throw InputError("--formation: " + std::to_string(n) + " finger(s) given, at least 2 needed");
  double diameter = 0.0, size = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!formation[i].allFinite()) throw InputError("--formation: finger " + std::to_string(i + 1) + " is not finite");
    size = std::max(size, formation[i].norm());
    for (int j = 0; j < i; ++j) diameter = std::max(diameter, (formation[i] - formation[j]).norm());
  }
  if (!(diameter > 1e-9 * std::max(1.0, size)))
    throw InputError("--formation: all " + std::to_string(n) + " fingers are at one point (a degenerate formation)");
  // Centre first: A_p^+ is then well conditioned whatever the formation's position.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : formation) mean += p;
  mean /= n;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 4);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d p = formation[i] - mean;
    A.row(2 * i) << p(0), -p(1), 1.0, 0.0;
    A.row(2 * i + 1) << p(1), p(0), 0.0, 1.0;
  }
  const Eigen::MatrixXd M = (A.transpose() * A).ldlt().solve(A.transpose());  // A^+ (full column rank)
  const Eigen::MatrixXd R = M.topRows(2);
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(2 * n, 2 * n);
  QuadraticDispersion d;
  d.name_ = "formation";
  d.fingers_ = n;
  d.Q_ = lambda * R.transpose() * R + (1.0 - lambda) * (I - A * M);
  d.Q_ = 0.5 * (d.Q_ + d.Q_.transpose());
  d.constant_ = -lambda;
  d.lambda_ = lambda;
  d.formation_diameter_ = diameter;
  return d;
}

QuadraticDispersion QuadraticDispersion::pair(const Dispersion& dispersion) {
  if (!dispersion.is_quadratic())
    throw InputError("--dispersion: " + dispersion.name() +
                     " is not a sum of squares; combined caging takes adj2, lattice (p = 2) or --formation");
  const int n = dispersion.fingers();
  QuadraticDispersion d;
  d.name_ = dispersion.name();
  d.fingers_ = n;
  d.Q_ = 0.5 * dispersion.hessian(2);
  // The bottleneck spanning tree: the largest weight w such that the pairs of
  // summed weight >= w connect every finger; then each tree pair is within
  // sqrt(value / w) and every two fingers within n - 1 of those.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  for (const DistanceTerm& t : dispersion.terms()) {
    w(std::min(t.i, t.j), std::max(t.i, t.j)) += t.weight;
  }
  std::vector<std::pair<double, std::pair<int, int>>> pairs;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (w(i, j) > 0.0) pairs.push_back({w(i, j), {i, j}});
  std::sort(pairs.begin(), pairs.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  DisjointSets sets(n);
  int components = n;
  for (const auto& [weight, ij] : pairs) {
    if (sets.find(ij.first) == sets.find(ij.second)) continue;
    sets.unite(ij.first, ij.second);
    if (--components == 1) {
      d.pair_weight_ = weight;
      break;
    }
  }
  return d;
}

double QuadraticDispersion::value(const std::vector<Eigen::Vector2d>& x) const {
  Eigen::VectorXd z(2 * static_cast<Eigen::Index>(x.size()));
  for (std::size_t i = 0; i < x.size(); ++i) z.segment<2>(2 * static_cast<Eigen::Index>(i)) = x[i];
  return value(z);
}

double QuadraticDispersion::segment_minimum(const Eigen::VectorXd& z, const Eigen::VectorXd& d, double* at) const {
  // value(z + s d) = a s^2 + b s + c.
  const Eigen::VectorXd Qd = Q_ * d;
  const double a = d.dot(Qd), b = 2.0 * z.dot(Qd), c = value(z);
  double s = 0.0;
  if (a > 0.0) s = std::clamp(-b / (2.0 * a), 0.0, 1.0);
  else if (a + b < 0.0) s = 1.0;
  double best = (a * s + b) * s + c;
  // Endpoints are evaluated exactly: the minimum reported is never above them.
  const double v1 = a + b + c;
  if (c <= best) best = c, s = 0.0;
  if (v1 < best) best = v1, s = 1.0;
  if (at != nullptr) *at = s;
  return best;
}

double QuadraticDispersion::first_crossing(const Eigen::VectorXd& z, const Eigen::VectorXd& d, double level) const {
  const Eigen::VectorXd Qd = Q_ * d;
  const double a = d.dot(Qd), b = 2.0 * z.dot(Qd), c = value(z) - level;
  if (c <= 0.0) return 0.0;
  // Bisection on the convex parabola: robust where a is tiny.
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    if ((a * mid + b) * mid + c > 0.0) lo = mid;
    else hi = mid;
  }
  return hi;
}

QuadraticDispersion QuadraticDispersion::in_units_of(double length_unit) const {
  QuadraticDispersion d = *this;
  d.Q_ *= length_unit * length_unit;
  d.unit_ *= length_unit;
  return d;
}

double QuadraticDispersion::diameter_bound(double level) const {
  if (is_formation()) {
    // lambda (|r|^2 - 1) < level (the other part is >= 0) and (1 - lambda)
    // |Delta|^2 < level + lambda; every finger is r p_i + t + Delta_i, so two
    // fingers are within |r| diam(p) + sqrt(2) |Delta|.
    const double r2 = std::max(0.0, 1.0 + level / lambda_);
    const double delta2 = std::max(0.0, (level + lambda_) / (1.0 - lambda_));
    return (std::sqrt(r2) * formation_diameter_ + std::sqrt(2.0 * delta2)) / unit_;
  }
  if (!(pair_weight_ > 0.0)) return std::numeric_limits<double>::infinity();
  return (fingers_ - 1) * std::sqrt(std::max(0.0, level) / pair_weight_) / unit_;
}

std::vector<std::vector<int>> QuadraticDispersion::symmetries() const {
  std::vector<int> p(fingers_);
  std::iota(p.begin(), p.end(), 0);
  std::vector<std::vector<int>> out{p};
  if (fingers_ > 7) return out;
  const double tol = 1e-12 * std::max(1.0, Q_.cwiseAbs().maxCoeff());
  while (std::next_permutation(p.begin(), p.end())) {
    bool same = true;
    for (int a = 0; a < fingers_ && same; ++a)
      for (int b = 0; b < fingers_ && same; ++b)
        for (int k = 0; k < 2 && same; ++k)
          for (int l = 0; l < 2 && same; ++l)
            same = std::abs(Q_(2 * p[a] + k, 2 * p[b] + l) - Q_(2 * a + k, 2 * b + l)) <= tol;
    if (same) out.push_back(p);
  }
  return out;
}

}  // namespace caging
