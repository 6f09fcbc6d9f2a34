#include "caging/solvers/deformation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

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

double Formation::diameter() const {
  double d = 0.0;
  for (const auto& p : points)
    for (const auto& q : points) d = std::max(d, (p - q).norm());
  return d;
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

double sum_of_distances(const std::vector<Eigen::Vector2d>& p, const Eigen::Vector2d& t) {
  double s = 0.0;
  for (const auto& q : p) s += (q - t).norm();
  return s;
}

// Geometric median by Weiszfeld's iteration from the mean; each data point
// is tried too (the median may sit on one, where the iteration stalls).
Eigen::Vector2d geometric_median(const std::vector<Eigen::Vector2d>& p) {
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  for (const auto& q : p) t += q;
  t /= static_cast<double>(p.size());
  for (int it = 0; it < 200; ++it) {
    Eigen::Vector2d num = Eigen::Vector2d::Zero();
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
    const Eigen::Vector2d next = num / den;
    const double moved = (next - t).norm();
    t = next;
    if (moved <= 1e-13 * (1.0 + t.norm())) break;
  }
  double best = sum_of_distances(p, t);
  for (const auto& q : p)
    if (const double v = sum_of_distances(p, q); v < best) best = v, t = q;
  return t;
}

}  // namespace

double deformation_at_rotation(const Formation& o, const std::vector<Eigen::Vector2d>& x, const Eigen::Vector2d& r,
                               DeformationNorm norm, Eigen::Vector2d* translation) {
  const int n = o.size();
  // z_i = x_i - (o_i o_i^perp) r: the displacement of finger i is |z_i - t|.
  std::vector<Eigen::Vector2d> z(n);
  for (int i = 0; i < n; ++i) z[i] = x[i] - o.placed(i, r, Eigen::Vector2d::Zero());
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  switch (norm) {
    case DeformationNorm::kTwo:
      for (const auto& q : z) t += q;
      t /= n;
      break;
    case DeformationNorm::kInf: t = enclosing_circle(z).c; break;
    case DeformationNorm::kOne: t = geometric_median(z); break;
  }
  if (translation != nullptr) *translation = t;
  std::vector<double> d(n);
  for (int i = 0; i < n; ++i) d[i] = (z[i] - t).norm();
  return norm_of(norm, d);
}

namespace {

// Procrustes: with centred o' and x', sum |A'_i r - x'_i|^2 = s |r|^2 -
// 2 r . b + sum |x'_i|^2 (s = sum |o'_i|^2, b = sum A'_i^T x'_i), least
// over unit r at r = b / |b|.
double procrustes(const Formation& o, const std::vector<Eigen::Vector2d>& x, Eigen::Vector2d* rotation) {
  const int n = o.size();
  Eigen::Vector2d om = Eigen::Vector2d::Zero(), xm = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) om += o.points[i], xm += x[i];
  om /= n;
  xm /= n;
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d op = o.points[i] - om, xp = x[i] - xm;
    b += Eigen::Vector2d(op.dot(xp), Eigen::Vector2d(-op.y(), op.x()).dot(xp));
  }
  const Eigen::Vector2d r = b.norm() > 0.0 ? Eigen::Vector2d(b / b.norm()) : Eigen::Vector2d(1.0, 0.0);
  if (rotation != nullptr) *rotation = r;
  // Summed directly (s - 2 |b| + sum |x'|^2 cancels to rounding noise near
  // 0), with the best translation t = mean(x) - (rotated mean(o)).
  const Eigen::Vector2d t = xm - Eigen::Vector2d(om.x() * r.x() - om.y() * r.y(), om.y() * r.x() + om.x() * r.y());
  double sum = 0.0;
  for (int i = 0; i < n; ++i) sum += (o.placed(i, r, t) - x[i]).squaredNorm();
  return std::sqrt(sum);
}

double at_angle(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm, double a) {
  return deformation_at_rotation(o, x, Eigen::Vector2d(std::cos(a), std::sin(a)), norm);
}

}  // namespace

double deformation_exact(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm,
                         Eigen::Vector2d* rotation) {
  if (norm == DeformationNorm::kTwo) return procrustes(o, x, rotation);
  constexpr int kSamples = 1024;
  constexpr int kRefined = 8;
  std::vector<std::pair<double, int>> samples(kSamples);
  for (int k = 0; k < kSamples; ++k) samples[k] = {at_angle(o, x, norm, 2.0 * std::numbers::pi * k / kSamples), k};
  std::partial_sort(samples.begin(), samples.begin() + kRefined, samples.end());
  double best = samples[0].first, best_angle = 2.0 * std::numbers::pi * samples[0].second / kSamples;
  const double h = 2.0 * std::numbers::pi / kSamples;
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  for (int s = 0; s < kRefined; ++s) {
    double lo = 2.0 * std::numbers::pi * samples[s].second / kSamples - h, hi = lo + 2.0 * h;
    double a = hi - g * (hi - lo), b = lo + g * (hi - lo);
    double fa = at_angle(o, x, norm, a), fb = at_angle(o, x, norm, b);
    while (hi - lo > 1e-12) {
      if (fa < fb) hi = b, b = a, fb = fa, a = hi - g * (hi - lo), fa = at_angle(o, x, norm, a);
      else lo = a, a = b, fa = fb, b = lo + g * (hi - lo), fb = at_angle(o, x, norm, b);
    }
    for (const auto& [v, ang] : {std::pair{fa, a}, std::pair{fb, b}})
      if (v < best) best = v, best_angle = ang;
  }
  if (rotation != nullptr) *rotation = Eigen::Vector2d(std::cos(best_angle), std::sin(best_angle));
  return best;
}

double deformation_upper(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm, int M) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& r : rotation_samples(M)) best = std::min(best, deformation_at_rotation(o, x, r, norm));
  return best;
}

double deformation_lower(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm, int m) {
  std::vector<ConvexRegion> points;
  for (const auto& p : x) points.push_back(make_convex_region({p}));
  DeformationSubproblem pb;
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

}  // namespace caging
