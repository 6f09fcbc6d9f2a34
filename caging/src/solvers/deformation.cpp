#include "caging/solvers/deformation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "caging/solvers/deformation_subproblem.h"
#include "caging/support/error.h"

namespace caging {

DeformationNorm parse_deformation_norm(const std::string& name) {
  if (name == "1") return DeformationNorm::kOne;
  if (name == "2") return DeformationNorm::kTwo;
  if (name == "inf" || name == "infinity") return DeformationNorm::kInf;
  throw InputError("--p: '" + name + "' is not 1, 2 or inf");
}

const char* to_string(DeformationNorm norm) {
  switch (norm) {
    case DeformationNorm::kOne: return "1";
    case DeformationNorm::kTwo: return "2";
    case DeformationNorm::kInf: return "inf";
  }
  return "?";
}

double norm_of(DeformationNorm norm, const std::vector<double>& a) {
  double s = 0.0;
  for (double v : a) {
    switch (norm) {
      case DeformationNorm::kOne: s += v; break;
      case DeformationNorm::kTwo: s += v * v; break;
      case DeformationNorm::kInf: s = std::max(s, v); break;
    }
  }
  return norm == DeformationNorm::kTwo ? std::sqrt(s) : s;
}

Eigen::Vector2d Formation::placed(int i, const Eigen::Vector2d& r, const Eigen::Vector2d& t) const {
  const Eigen::Vector2d& o = points[i];
  return Eigen::Vector2d(o.x() * r.x() - o.y() * r.y(), o.y() * r.x() + o.x() * r.y()) + t;
}

Eigen::Vector2d Formation::rotated(const Eigen::Vector2d& p, const Eigen::Vector2d& r) {
  return Eigen::Vector2d(p.x() * r.x() - p.y() * r.y(), p.y() * r.x() + p.x() * r.y());
}

Eigen::Matrix2d Formation::lever(const Eigen::Vector2d& p) {
  Eigen::Matrix2d A;
  A.col(0) = p;
  A.col(1) = Eigen::Vector2d(-p.y(), p.x());
  return A;
}

namespace {

template <typename Point>
double diameter_of(const std::vector<Point>& points) {
  double d = 0.0;
  for (const auto& p : points)
    for (const auto& q : points) d = std::max(d, (p - q).norm());
  return d;
}

}  // namespace

double Formation::diameter() const { return diameter_of(points); }

void AxisFormation::set_axis(const Eigen::Vector3d& a) {
  if (!a.allFinite()) throw InputError("--axis: not finite");
  if (!(a.norm() > 0.0)) throw InputError("--axis: the zero vector is no axis");
  axis_ = a.normalized();
  // u: the coordinate axis least aligned with a, made orthogonal to it (the
  // first such, so a = z gives u = x and v = y).
  int k = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(axis_(c)) < std::abs(axis_(k))) k = c;
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(k);
  u_ = (e - e.dot(axis_) * axis_).normalized();
  v_ = axis_.cross(u_);
}

Eigen::Vector3d AxisFormation::placed(int i, const Eigen::Vector2d& r, const Eigen::Vector3d& t) const {
  return rotated(points[i], r) + t;
}

Eigen::Vector3d AxisFormation::rotated(const Eigen::Vector3d& p, const Eigen::Vector2d& r) const {
  return lever(p) * r + along(p);
}

Eigen::Matrix<double, 3, 2> AxisFormation::lever(const Eigen::Vector3d& p) const {
  const double alpha = p.dot(u_), beta = p.dot(v_);
  Eigen::Matrix<double, 3, 2> L;
  L.col(0) = alpha * u_ + beta * v_;
  L.col(1) = alpha * v_ - beta * u_;
  return L;
}

Eigen::Vector3d AxisFormation::along(const Eigen::Vector3d& p) const { return p.dot(axis_) * axis_; }

double AxisFormation::diameter() const { return diameter_of(points); }

Eigen::Vector3d parse_axis(const std::string& text) {
  if (text == "x") return Eigen::Vector3d::UnitX();
  if (text == "y") return Eigen::Vector3d::UnitY();
  if (text == "z") return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  std::size_t at = 0;
  for (int k = 0; k < 3; ++k) {
    const std::size_t end = k < 2 ? text.find(',', at) : text.size();
    if (end == std::string::npos) throw InputError("--axis: '" + text + "' is not x, y, z or ax,ay,az");
    const std::string item = text.substr(at, end - at);
    std::size_t used = 0;
    try {
      a(k) = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (item.empty() || used != item.size()) throw InputError("--axis: '" + text + "' is not x, y, z or ax,ay,az");
    at = end + 1;
  }
  if (!a.allFinite()) throw InputError("--axis: not finite");
  if (!(a.norm() > 0.0)) throw InputError("--axis: the zero vector is no axis");
  return a;
}

std::vector<std::vector<Eigen::Vector2d>> rotation_pieces(int m) {
  std::vector<std::vector<Eigen::Vector2d>> pieces;
  const double half = std::numbers::pi / m;
  for (int j = 0; j < m; ++j) {
    const double a = 2.0 * std::numbers::pi * j / m, b = 2.0 * std::numbers::pi * (j + 1) / m;
    // The tangents at both ends meet on the bisector at distance 1 / cos(half).
    // Grown about its centroid by a relative 1e-12 so that rounding never
    // leaves a point of the arc outside the union of the pieces.
    std::vector<Eigen::Vector2d> t{Eigen::Vector2d(std::cos(a), std::sin(a)), Eigen::Vector2d(std::cos(b), std::sin(b)),
                                   Eigen::Vector2d(std::cos(a + half), std::sin(a + half)) / std::cos(half)};
    const Eigen::Vector2d c = (t[0] + t[1] + t[2]) / 3.0;
    for (auto& v : t) v = c + (v - c) * (1.0 + 1e-12);
    pieces.push_back(std::move(t));
  }
  return pieces;
}

std::vector<Eigen::Vector2d> rotation_samples(int M) {
  std::vector<Eigen::Vector2d> r;
  for (int j = 0; j < M; ++j) {
    const double a = 2.0 * std::numbers::pi * j / M;
    r.emplace_back(std::cos(a), std::sin(a));
  }
  return r;
}

namespace {

struct Circle {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double r = -1.0;
  [[nodiscard]] bool holds(const Eigen::Vector2d& p) const { return (p - c).norm() <= r * (1.0 + 1e-14) + 1e-300; }
};

Circle circle_of(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return {(a + b) / 2.0, (a - b).norm() / 2.0}; }

Circle circle_of(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-300) {  // collinear: the widest pair
    Circle best = circle_of(a, b);
    for (const Circle& k : {circle_of(a, c), circle_of(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const Eigen::Vector2d u((ac.y() * ab.squaredNorm() - ab.y() * ac.squaredNorm()) / d,
                          (ab.x() * ac.squaredNorm() - ac.x() * ab.squaredNorm()) / d);
  return {a + u, u.norm()};
}

// Smallest enclosing circle (incremental; deterministic, O(n^3) worst case,
// fine for a hand's few fingers). Its centre is the best translation for
// p = infinity and its radius the value.
Circle enclosing_circle(const std::vector<Eigen::Vector2d>& p) {
  Circle c{p[0], 0.0};
  for (std::size_t i = 1; i < p.size(); ++i) {
    if (c.holds(p[i])) continue;
    c = {p[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (c.holds(p[j])) continue;
      c = circle_of(p[i], p[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!c.holds(p[k])) c = circle_of(p[i], p[j], p[k]);
    }
  }
  return c;
}

// The smallest ball through every point of `support` (1 to 4 affinely
// independent points), centred in their affine hull: c = p_0 + sum_k l_k
// e_k with e_k = p_k - p_0 solves G l = diag(G) / 2, G the Gram matrix of
// the e_k. Radius -1 when the points are affinely dependent.
struct Ball {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double r = -1.0;
};

Ball ball_through(const std::vector<Eigen::Vector3d>& p, const std::vector<int>& support) {
  const int k = static_cast<int>(support.size()) - 1;
  const Eigen::Vector3d& p0 = p[support[0]];
  if (k == 0) return {p0, 0.0};
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
  for (int j = 0; j < k; ++j) E.col(j) = p[support[j + 1]] - p0;
  const Eigen::MatrixXd G = E.leftCols(k).transpose() * E.leftCols(k);
  const Eigen::VectorXd rhs = G.diagonal() / 2.0;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(G);
  lu.setThreshold(1e-12);
  if (lu.rank() < k) return {};
  const Eigen::Vector3d c = p0 + E.leftCols(k) * lu.solve(rhs);
  return {c, (c - p0).norm()};
}

// Smallest enclosing ball in 3D: the least ball through a support set of at
// most 4 of the points that holds them all (the optimum is one such: its
// centre lies in the hull of the points on its sphere). Enumerating the
// subsets is O(n^5), nothing for a hand's few fingers; deterministic. Any
// ball's centre is a feasible translation, so the value stays an upper
// value even where rounding picks a slightly larger ball.
Ball enclosing_ball(const std::vector<Eigen::Vector3d>& p) {
  const int n = static_cast<int>(p.size());
  // Holding is judged to rounding of the points' spread (a ball through
  // points a few ulps apart is computed to that scale only).
  double spread = 0.0;
  for (const auto& q : p) spread = std::max(spread, (q - p[0]).norm());
  const double slack = 1e-12 * spread + 1e-300;
  // Never empty: the ball about the centroid through the farthest point.
  Ball best;
  for (const auto& q : p) best.c += q / static_cast<double>(n);
  best.r = 0.0;
  for (const auto& q : p) best.r = std::max(best.r, (q - best.c).norm());
  std::vector<int> support;
  auto consider = [&] {
    const Ball b = ball_through(p, support);
    if (b.r < 0.0 || b.r >= best.r) return;
    for (const auto& q : p)
      if ((q - b.c).norm() > b.r + slack) return;
    best = b;
  };
  for (int a = 0; a < n; ++a) {
    support = {a};
    consider();
    for (int b = a + 1; b < n; ++b) {
      support = {a, b};
      consider();
      for (int c = b + 1; c < n; ++c) {
        support = {a, b, c};
        consider();
        for (int d = c + 1; d < n; ++d) {
          support = {a, b, c, d};
          consider();
        }
      }
    }
  }
  return best;
}

template <typename Point>
double sum_of_distances(const std::vector<Point>& p, const Point& t) {
  double s = 0.0;
  for (const auto& q : p) s += (q - t).norm();
  return s;
}

// Geometric median by Weiszfeld's iteration from the mean; each data point
// is tried too (the median may sit on one, where the iteration stalls).
template <typename Point>
Point geometric_median(const std::vector<Point>& p) {
  Point t = Point::Zero();
  for (const auto& q : p) t += q;
  t /= static_cast<double>(p.size());
  for (int it = 0; it < 200; ++it) {
    Point num = Point::Zero();
    double den = 0.0;
    bool on_point = false;
    for (const auto& q : p) {
      const double d = (q - t).norm();
      if (d < 1e-15) {
        on_point = true;
        continue;
      }
      num += q / d;
      den += 1.0 / d;
    }
    if (on_point || den == 0.0) break;
    const Point next = num / den;
    const double moved = (next - t).norm();
    t = next;
    if (moved <= 1e-13 * (1.0 + t.norm())) break;
  }
  double best = sum_of_distances(p, t);
  for (const auto& q : p)
    if (const double v = sum_of_distances(p, q); v < best) best = v, t = q;
  return t;
}

// The centre of the smallest enclosing circle (2D) or ball (3D).
Eigen::Vector2d enclosing_centre(const std::vector<Eigen::Vector2d>& z) { return enclosing_circle(z).c; }
Eigen::Vector3d enclosing_centre(const std::vector<Eigen::Vector3d>& z) { return enclosing_ball(z).c; }

// The best translation for a fixed rotation: the mean (p = 2), the centre
// of the smallest enclosing circle or ball (p = infinity), the geometric
// median (p = 1).
template <typename Point>
Point best_translation(const std::vector<Point>& z, DeformationNorm norm) {
  Point t = Point::Zero();
  switch (norm) {
    case DeformationNorm::kTwo:
      for (const auto& q : z) t += q;
      t /= static_cast<double>(z.size());
      break;
    case DeformationNorm::kInf: t = enclosing_centre(z); break;
    case DeformationNorm::kOne: t = geometric_median(z); break;
  }
  return t;
}

template <typename F>
using PointOf = Eigen::Matrix<double, F::kDimension, 1>;

template <typename F>
double at_rotation(const F& o, const std::vector<PointOf<F>>& x, const Eigen::Vector2d& r, DeformationNorm norm,
                   PointOf<F>* translation) {
  const int n = o.size();
  // z_i = x_i - (o_i o_i^perp) r: the displacement of finger i is |z_i - t|.
  std::vector<PointOf<F>> z(n);
  for (int i = 0; i < n; ++i) z[i] = x[i] - o.placed(i, r, PointOf<F>::Zero());
  const PointOf<F> t = best_translation(z, norm);
  if (translation != nullptr) *translation = t;
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = (z[i] - t).norm();
  return norm_of(norm, d);
}

// Procrustes: with centred o' and x', sum |A'_i r - x'_i|^2 = s |r|^2 -
// 2 r . b + sum |x'_i|^2 (s = sum |o'_i|^2, b = sum A'_i^T x'_i), least
// over unit r at r = b / |b|. 3D: A'_i = L(o'_i), whose columns are
// orthogonal to the axis, so the offsets along it do not enter b (see the
// header).
template <typename F>
double procrustes(const F& o, const std::vector<PointOf<F>>& x, Eigen::Vector2d* rotation) {
  const int n = o.size();
  PointOf<F> om = PointOf<F>::Zero(), xm = PointOf<F>::Zero();
  for (int i = 0; i < n; ++i) om += o.points[i], xm += x[i];
  om /= n;
  xm /= n;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const PointOf<F> op = o.points[i] - om, xp = x[i] - xm;
    b += o.lever(op).transpose() * xp;
  }
  const Eigen::Vector2d r = b.norm() > 0.0 ? Eigen::Vector2d(b / b.norm()) : Eigen::Vector2d(1.0, 0.0);
  if (rotation != nullptr) *rotation = r;
  // Summed directly (s - 2 |b| + sum |x'|^2 cancels to rounding noise near
  // 0), with the best translation t = mean(x) - (rotated mean(o)).
  const PointOf<F> t = xm - o.rotated(om, r);
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += (o.placed(i, r, t) - x[i]).squaredNorm();
  return std::sqrt(sum);
}

}  // namespace

double deformation_at_rotation(const Formation& o, const std::vector<Eigen::Vector2d>& x, const Eigen::Vector2d& r,
                               DeformationNorm norm, Eigen::Vector2d* translation) {
  return at_rotation(o, x, r, norm, translation);
}

double deformation_at_rotation(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x, const Eigen::Vector2d& r,
                               DeformationNorm norm, Eigen::Vector3d* translation) {
  return at_rotation(o, x, r, norm, translation);
}

namespace {

template <typename F>
double at_angle(const F& o, const std::vector<PointOf<F>>& x, DeformationNorm norm, double a) {
  return deformation_at_rotation(o, x, Eigen::Vector2d(std::cos(a), std::sin(a)), norm);
}

// Golden-section search of the angle over [lo, hi] down to 1e-12 rad: the
// best of its last two points, (value, angle).
template <typename F>
std::pair<double, double> golden_minimum(const F& o, const std::vector<PointOf<F>>& x, DeformationNorm norm, double lo,
                                         double hi) {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
  double fa = at_angle(o, x, norm, a), fb = at_angle(o, x, norm, b);
  while (hi - lo > 1e-12) {
    if (fa < fb) hi = b, b = a, fb = fa, a = hi - g * (hi - lo), fa = at_angle(o, x, norm, a);
    else lo = a, a = b, fa = fb, b = lo + g * (hi - lo), fb = at_angle(o, x, norm, b);
  }
  return fb < fa ? std::pair{fb, b} : std::pair{fa, a};  // a on a tie, as before
}

template <typename F>
double exact(const F& o, const std::vector<PointOf<F>>& x, DeformationNorm norm, Eigen::Vector2d* rotation) {
  if (norm == DeformationNorm::kTwo) return procrustes(o, x, rotation);
  constexpr int kSamples = 1024;
  constexpr int kRefined = 8;
  std::vector<std::pair<double, int>> samples(kSamples);
  for (int k = 0; k < kSamples; ++k) samples[k] = {at_angle(o, x, norm, 2.0 * std::numbers::pi * k / kSamples), k};
  std::partial_sort(samples.begin(), samples.begin() + kRefined, samples.end());
  double best = samples[0].first, best_angle = 2.0 * std::numbers::pi * samples[0].second / kSamples;
  const double h = 2.0 * std::numbers::pi / kSamples;
  for (int s = 0; s < kRefined; ++s) {
    const double lo = 2.0 * std::numbers::pi * samples[s].second / kSamples - h;
    const auto [v, angle] = golden_minimum(o, x, norm, lo, lo + 2.0 * h);
    if (v < best) best = v, best_angle = angle;
  }
  if (rotation != nullptr) *rotation = Eigen::Vector2d(std::cos(best_angle), std::sin(best_angle));
  return best;
}

// Golden-section search of the angle in [a0 - 2 h, a0 + 2 h], h the exact
// search's sample spacing: the local minimum near a0 (and a0's own value).
template <typename F>
double near(const F& o, const std::vector<PointOf<F>>& x, DeformationNorm norm, Eigen::Vector2d& rotation) {
  if (norm == DeformationNorm::kTwo) return procrustes(o, x, &rotation);
  const double a0 = std::atan2(rotation.y(), rotation.x());
  const double h = 2.0 * std::numbers::pi / 1024;
  double best = at_angle(o, x, norm, a0), best_angle = a0;
  const auto [v, angle] = golden_minimum(o, x, norm, a0 - 2.0 * h, a0 + 2.0 * h);
  if (v < best) best = v, best_angle = angle;
  rotation = Eigen::Vector2d(std::cos(best_angle), std::sin(best_angle));
  return best;
}

template <typename F>
double upper(const F& o, const std::vector<PointOf<F>>& x, DeformationNorm norm, int M) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : rotation_samples(M)) best = std::min(best, at_rotation(o, x, r, norm, nullptr));
  return best;
}

template <typename F>
double lower(const F& o, const std::vector<PointOf<F>>& x, DeformationNorm norm, int m) {
  constexpr int D = F::kDimension;
  std::vector<ConvexRegionOf<D>> points;
  for (const auto& p : x) points.push_back(make_convex_region(std::vector<PointOf<F>>{p}));
  DeformationSubproblemOf<D> pb;
  pb.formation = &o;
  pb.norm = norm;
  for (const auto& p : points) pb.fingers.push_back(&p);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& piece : rotation_pieces(m)) {
    const ConvexRegion region = make_convex_region(piece);
    pb.rotations = {&region};
    best = std::min(best, solve_deformation_subproblem(pb).lower);
  }
  return best;
}

}  // namespace

double deformation_exact(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm,
                         Eigen::Vector2d* rotation) {
  return exact(o, x, norm, rotation);
}

double deformation_near(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm,
                        Eigen::Vector2d& rotation) {
  return near(o, x, norm, rotation);
}

double deformation_near(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x, DeformationNorm norm,
                        Eigen::Vector2d& rotation) {
  return near(o, x, norm, rotation);
}

double deformation_exact(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x, DeformationNorm norm,
                         Eigen::Vector2d* rotation) {
  return exact(o, x, norm, rotation);
}

double deformation_upper(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm, int M) {
  return upper(o, x, norm, M);
}

double deformation_upper(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x, DeformationNorm norm, int M) {
  return upper(o, x, norm, M);
}

double deformation_lower(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm, int m) {
  return lower(o, x, norm, m);
}

double deformation_lower(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x, DeformationNorm norm, int m) {
  return lower(o, x, norm, m);
}

}  // namespace caging
