#include "caging/solvers/deformation_subproblem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace caging {

Eigen::Vector2d ConvexRegion::point(const Eigen::Vector2d& xi) const {
  Eigen::Vector2d p = origin;
  for (int k = 0; k < dim; ++k) p += basis.col(k) * xi(k);
  return p;
}

Eigen::Vector2d ConvexRegion::closest(const Eigen::Vector2d& p) const {
  if (vertices.size() == 1) return vertices[0];
  if (dim == 2) {
    bool inside = true;
    for (std::size_t k = 0; k < rows.size() && inside; ++k) inside = rows[k].dot(p) <= offsets[k];
    if (inside) return p;
  }
  Eigen::Vector2d best = vertices[0];
  const std::size_t edges = vertices.size() == 2 ? 1 : vertices.size();
  for (std::size_t k = 0; k < edges; ++k) {
    const Eigen::Vector2d a = vertices[k], d = vertices[(k + 1) % vertices.size()] - a;
    const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((a + s * d - p).squaredNorm() < (best - p).squaredNorm()) best = a + s * d;
  }
  return best;
}

namespace {

double turn(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Andrew's monotone chain, counter-clockwise, collinear points dropped.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> q) {
  std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
  if (q.size() < 3) return q;
  std::vector<Eigen::Vector2d> hull(2 * q.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < q.size(); ++i) {
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
    hull[k++] = q[i];
  }
  for (std::size_t i = q.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && turn(hull[k - 2], hull[k - 1], q[i - 1]) <= 0) --k;
    hull[k++] = q[i - 1];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

ConvexRegion make_convex_region(const std::vector<Eigen::Vector2d>& points) {
  ConvexRegion region;
  region.origin = points.front();
  double size = 0.0;
  for (const auto& p : points) size = std::max(size, (p - points.front()).norm());
  const double scale = 1.0 + points.front().norm();
  region.vertices = {points.front()};
  if (size <= 1e-12 * scale) return region;  // a point
  // The two points farthest apart, and the width across their line.
  Eigen::Vector2d a = points.front(), b = a;
  double best = -1.0;
  for (const auto& p : points)
    for (const auto& q : points)
      if ((p - q).squaredNorm() > best) best = (p - q).squaredNorm(), a = p, b = q;
  const Eigen::Vector2d d = b - a;
  double width = 0.0;
  for (const auto& p : points) width = std::max(width, std::abs(turn(a, b, p)) / d.norm());
  if (width <= 1e-12 * d.norm()) {  // a segment: a + xi (b - a), 0 <= xi <= 1
    region.dim = 1;
    region.origin = a;
    region.basis.col(0) = d;
    region.rows = {Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(-1.0, 0.0)};
    region.offsets = {1.0, 0.0};
    region.start = Eigen::Vector2d(0.5, 0.0);
    region.vertices = {a, b};
    return region;
  }
  const std::vector<Eigen::Vector2d> hull = convex_hull(points);
  region.dim = 2;
  region.origin = Eigen::Vector2d::Zero();
  region.basis = Eigen::Matrix2d::Identity();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();
    region.rows.push_back(n);
    region.offsets.push_back(n.dot(hull[i]));
    mean += hull[i];
  }
  region.start = mean / static_cast<double>(hull.size());
  region.vertices = hull;
  return region;
}

namespace {

// One displacement Delta_bi = J y + d (2-vector affine in the variables).
// Sparse: at most 6 columns (the finger's xi, the rotation's xi, t).
struct Displacement {
  int count = 0;
  std::array<int, 6> cols{};
  std::array<Eigen::Vector2d, 6> vals{};
  Eigen::Vector2d d = Eigen::Vector2d::Zero();

  void add(int col, const Eigen::Vector2d& v) {
    cols[count] = col;
    vals[count++] = v;
  }
  [[nodiscard]] Eigen::Vector2d at(const Eigen::VectorXd& y) const {
    Eigen::Vector2d u = d;
    for (int k = 0; k < count; ++k) u += vals[k] * y(cols[k]);
    return u;
  }
};
// ||(Delta_k for k in terms)|| <= y[level].
struct NormCone {
  std::vector<int> terms;
  int level = 0;
  std::vector<int> support;  // the variables psi depends on (sorted)
};
// Sparse linear row: sum coef * y[idx] <= offset.
struct Row {
  std::vector<std::pair<int, double>> entries;
  double offset = 0.0;
};

struct Program {
  int N = 0;
  int objective = 0;  // minimize y[objective]
  std::vector<Displacement> displacements;
  std::vector<NormCone> cones;
  std::vector<Row> rows;
  Eigen::VectorXd start;
  [[nodiscard]] double nu() const { return static_cast<double>(rows.size() + 2 * cones.size()); }
};

// Variables: each finger's xi, then per rotation block its xi and t, then
// the epigraph variables (p = 1: s_bi), the level last.
Program build_program(const DeformationSubproblem& pb) {
  const Formation& o = *pb.formation;
  const int n = o.size();
  const int nb = static_cast<int>(pb.rotations.size());
  Program prog;
  std::vector<int> finger_at(n), rot_at(nb), t_at(nb);
  int N = 0;
  for (int i = 0; i < n; ++i) finger_at[i] = N, N += pb.fingers[i]->dim;
  for (int b = 0; b < nb; ++b) rot_at[b] = N, N += pb.rotations[b]->dim, t_at[b] = N, N += 2;
  const int s_at = N;
  if (pb.norm == DeformationNorm::kOne) N += nb * n;
  const int level = N++;
  prog.N = N;
  prog.objective = level;
  prog.start = Eigen::VectorXd::Zero(N);
  auto add_region_rows = [&](const ConvexRegion& r, int at) {
    for (std::size_t k = 0; k < r.rows.size(); ++k) {
      Row row;
      for (int c = 0; c < r.dim; ++c) row.entries.emplace_back(at + c, r.rows[k](c));
      row.offset = r.offsets[k];
      prog.rows.push_back(std::move(row));
    }
    for (int c = 0; c < r.dim; ++c) prog.start(at + c) = r.start(c);
  };
  for (int i = 0; i < n; ++i) add_region_rows(*pb.fingers[i], finger_at[i]);
  for (int b = 0; b < nb; ++b) add_region_rows(*pb.rotations[b], rot_at[b]);
  // Delta_bi = A_i (c_r + E_r xi_r) + t_b - (c_i + E_i xi_i), A_i = (o_i o_i^perp).
  double start_level = 0.0;
  for (int b = 0; b < nb; ++b) {
    const ConvexRegion& rot = *pb.rotations[b];
    const Eigen::Vector2d r0 = rot.point(rot.start.head(2));
    Eigen::Vector2d t0 = Eigen::Vector2d::Zero();
    for (int i = 0; i < n; ++i) t0 += pb.fingers[i]->point(pb.fingers[i]->start) - o.placed(i, r0, Eigen::Vector2d::Zero());
    t0 /= n;
    prog.start.segment<2>(t_at[b]) = t0;
    double block = 0.0, sum_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      const ConvexRegion& f = *pb.fingers[i];
      Eigen::Matrix2d A;
      A.col(0) = o.points[i];
      A.col(1) = Eigen::Vector2d(-o.points[i].y(), o.points[i].x());
      Displacement D;
      D.d = A * rot.origin - f.origin;
      const Eigen::Matrix2d AE = A * rot.basis;
      for (int c = 0; c < f.dim; ++c) D.add(finger_at[i] + c, Eigen::Vector2d(-f.basis(0, c), -f.basis(1, c)));
      for (int c = 0; c < rot.dim; ++c) D.add(rot_at[b] + c, Eigen::Vector2d(AE(0, c), AE(1, c)));
      D.add(t_at[b], Eigen::Vector2d(1.0, 0.0));
      D.add(t_at[b] + 1, Eigen::Vector2d(0.0, 1.0));
      const double len = D.at(prog.start).norm();
      prog.displacements.push_back(std::move(D));
      const int k = static_cast<int>(prog.displacements.size()) - 1;
      switch (pb.norm) {
        case DeformationNorm::kInf:
          prog.cones.push_back({{k}, level, {}});
          block = std::max(block, len);
          break;
        case DeformationNorm::kOne: {
          const int s = s_at + b * n + i;
          prog.cones.push_back({{k}, s, {}});
          prog.start(s) = 1.1 * len + 0.1;
          block += prog.start(s);
          break;
        }
        case DeformationNorm::kTwo:
          sum_sq += len * len;
          break;
      }
    }
    if (pb.norm == DeformationNorm::kTwo) {
      NormCone cone{{}, level, {}};
      for (int i = 0; i < n; ++i) cone.terms.push_back(b * n + i);
      prog.cones.push_back(std::move(cone));
      block = std::sqrt(sum_sq);
    }
    if (pb.norm == DeformationNorm::kOne) {
      Row row;
      for (int i = 0; i < n; ++i) row.entries.emplace_back(s_at + b * n + i, 1.0);
      row.entries.emplace_back(level, -1.0);
      prog.rows.push_back(std::move(row));
    }
    start_level = std::max(start_level, block);
  }
  prog.start(level) = 1.1 * start_level + 0.1;
  for (NormCone& c : prog.cones) {
    c.support = {c.level};
    for (int k : c.terms)
      for (int p = 0; p < prog.displacements[k].count; ++p) c.support.push_back(prog.displacements[k].cols[p]);
    std::sort(c.support.begin(), c.support.end());
    c.support.erase(std::unique(c.support.begin(), c.support.end()), c.support.end());
  }
  return prog;
}

// The barrier phi (and t y[objective]) with its gradient and Hessian; false
// outside the domain.
struct DeformationBarrier {
  const Program& prog;
  double t = 1.0;

  [[nodiscard]] bool value(const Eigen::VectorXd& y, double& F) const {
    F = t * y(prog.objective);
    for (const Row& r : prog.rows) {
      double s = r.offset;
      for (const auto& [k, c] : r.entries) s -= c * y(k);
      if (!(s > 0.0)) return false;
      F -= std::log(s);
    }
    for (const NormCone& c : prog.cones) {
      const double a = y(c.level);
      double q = 0.0;
      for (int k : c.terms) q += prog.displacements[k].at(y).squaredNorm();
      const double psi = a * a - q;
      if (!(a > 0.0) || !(psi > 0.0)) return false;
      F -= std::log(psi);
    }
    return true;
  }

  // g and H are sized by the caller (reused across steps: no allocation).
  void derivatives(const Eigen::VectorXd& y, Eigen::VectorXd& g, Eigen::MatrixXd& H, Eigen::VectorXd& gpsi) const {
    g.setZero();
    H.setZero();
    g(prog.objective) = t;
    for (const Row& r : prog.rows) {
      double s = r.offset;
      for (const auto& [k, c] : r.entries) s -= c * y(k);
      for (const auto& [k, c] : r.entries) {
        g(k) += c / s;
        for (const auto& [l, e] : r.entries) H(k, l) += c * e / (s * s);
      }
    }
    // psi = a^2 - sum |u_k|^2: grad psi = 2 a e_a - 2 sum J_k^T u_k,
    // Hess phi = grad psi grad psi^T / psi^2 - (2 e_a e_a^T - 2 sum J_k^T J_k) / psi.
    for (const NormCone& c : prog.cones) {
      const double a = y(c.level);
      gpsi.setZero();
      gpsi(c.level) = 2.0 * a;
      double q = 0.0;
      for (int k : c.terms) {
        const Displacement& D = prog.displacements[k];
        const Eigen::Vector2d u = D.at(y);
        q += u.squaredNorm();
        for (int p = 0; p < D.count; ++p) gpsi(D.cols[p]) -= 2.0 * D.vals[p].dot(u);
      }
      const double psi = a * a - q;
      // gpsi vanishes off the support: the rank-one term over it only.
      for (int p : c.support) {
        g(p) -= gpsi(p) / psi;
        const double w = gpsi(p) / (psi * psi);
        for (int r : c.support) H(p, r) += w * gpsi(r);
      }
      for (int k : c.terms) {
        const Displacement& D = prog.displacements[k];
        for (int p = 0; p < D.count; ++p)
          for (int r = 0; r < D.count; ++r) H(D.cols[p], D.cols[r]) += 2.0 * D.vals[p].dot(D.vals[r]) / psi;
      }
      H(c.level, c.level) -= 2.0 / psi;
    }
  }
};

constexpr double kGap = 1e-9;        // nu / t at the end (normalized units)
constexpr double kGrowth = 40.0;     // t's factor between centerings
constexpr int kMaxNewton = 400;      // in all, over every centering
constexpr double kCentered = 0.05;      // the last centering (the certificate allows up to 0.1)
constexpr double kRoughlyCentered = 0.5;  // the others: only a start for the next

}  // namespace

DeformationSolution solve_deformation_subproblem(const DeformationSubproblem& problem) {
  const Program prog = build_program(problem);
  DeformationSolution out;
  Eigen::VectorXd y = prog.start;
  const double nu = prog.nu();
  DeformationBarrier barrier{prog, nu / std::max(prog.start(prog.objective), 1e-3)};
  Eigen::VectorXd g(prog.N), dy(prog.N), trial(prog.N), gpsi(prog.N);
  Eigen::MatrixXd H(prog.N, prog.N);
  Eigen::LLT<Eigen::MatrixXd> ldlt(prog.N);
  double lambda = std::numeric_limits<double>::infinity();
  bool done = false;
  while (!done && out.newton_steps < kMaxNewton) {
    const bool last = nu / barrier.t <= kGap;
    // Centering: damped Newton on t y_obj + phi, to a Newton decrement of
    // kCentered (the certificate allows any decrement up to 0.1).
    for (; out.newton_steps < kMaxNewton; ++out.newton_steps) {
      barrier.derivatives(y, g, H, gpsi);
      ldlt.compute(H);
      dy = -ldlt.solve(g);
      const double dec2 = -g.dot(dy);
      if (!std::isfinite(dec2) || dec2 < 0.0) {  // no Newton step: nothing certifies this point
        lambda = std::numeric_limits<double>::infinity();
        break;
      }
      lambda = std::sqrt(dec2);
      if (lambda <= (last ? kCentered : kRoughlyCentered)) break;
      double F0 = 0.0, F1 = 0.0;
      (void)barrier.value(y, F0);
      double step = 1.0;
      for (int k = 0; k < 60; ++k, step *= 0.5) {
        trial = y + step * dy;
        if (barrier.value(trial, F1) && F1 <= F0 - 0.25 * step * dec2) break;
      }
      if (step < 1e-15) break;
      y = trial;
    }
    if (last) done = true;
    else barrier.t *= kGrowth;
  }
  // Finger positions and the true objective there (max over the blocks).
  const Formation& o = *problem.formation;
  const int n = o.size();
  out.x.resize(n);
  int at = 0;
  for (int i = 0; i < n; ++i) {
    const ConvexRegion& f = *problem.fingers[i];
    Eigen::Vector2d xi = Eigen::Vector2d::Zero();
    for (int c = 0; c < f.dim; ++c) xi(c) = y(at + c);
    out.x[i] = f.point(xi);
    at += f.dim;
  }
  for (std::size_t b = 0; b < problem.rotations.size(); ++b) {
    const ConvexRegion& rot = *problem.rotations[b];
    Eigen::Vector2d xi = Eigen::Vector2d::Zero();
    for (int c = 0; c < rot.dim; ++c) xi(c) = y(at + c);
    out.r.push_back(rot.point(xi));
    at += rot.dim + 2;
  }
  double value = 0.0;
  std::vector<double> lengths(n);
  for (std::size_t b = 0; b < problem.rotations.size(); ++b) {
    for (int i = 0; i < n; ++i)
      lengths[i] = prog.displacements[b * n + i].at(y).norm();
    value = std::max(value, norm_of(problem.norm, lengths));
  }
  out.value = value;
  if (done && lambda <= 0.1) {
    out.converged = true;
    const double objective = y(prog.objective);
    const double bound = objective - (nu + 2.0 * std::sqrt(nu) * lambda) / barrier.t - 1e-12 * (1.0 + objective);
    out.lower = std::max(0.0, std::min(bound, value));
  }
  return out;
}

}  // namespace caging
