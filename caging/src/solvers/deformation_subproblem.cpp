#include "caging/solvers/deformation_subproblem.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace caging {

template <int D>
typename ConvexRegionOf<D>::Point ConvexRegionOf<D>::point(const Point& xi) const {
  Point p = origin;
  for (int k = 0; k < dim; ++k) p += basis.col(k) * xi(k);
  return p;
}

template <int D>
typename ConvexRegionOf<D>::Point ConvexRegionOf<D>::closest(const Point& p) const {
  if (vertices.size() == 1) return vertices[0];
  if (dim == 3) return near_point_of_polytope(p);
  if (dim == 2) {
    // 2D polygons are in world coordinates (basis I); a 3D polygon's basis
    // is an orthonormal frame of its plane, so xi is p's projection there.
    Point xi = p, projection = p;
    if constexpr (D == 3) {
      xi = Point::Zero();
      xi.template head<2>() = basis.template leftCols<2>().transpose() * (p - origin);
      projection = point(xi);
    }
    bool inside = true;
    for (std::size_t k = 0; k < rows.size() && inside; ++k) inside = rows[k].dot(xi) <= offsets[k];
    if (inside) return projection;
  }
  Point best = vertices[0];
  const std::size_t edges = vertices.size() == 2 ? 1 : vertices.size();
  for (std::size_t k = 0; k < edges; ++k) {
    const Point a = vertices[k], d = vertices[(k + 1) % vertices.size()] - a;
    const double s = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((a + s * d - p).squaredNorm() < (best - p).squaredNorm()) best = a + s * d;
  }
  return best;
}

// Dykstra's alternating projections onto the rows' half-spaces (they
// converge to the closest point of their intersection), then the point is
// pulled along the segment to the interior point `start` until every row
// holds, so that the result lies in the region whatever the iterations left.
template <int D>
typename ConvexRegionOf<D>::Point ConvexRegionOf<D>::near_point_of_polytope(const Point& p) const {
  constexpr int kSweeps = 60;
  Point q = p;
  std::vector<Point> correction(rows.size(), Point::Zero());
  for (int sweep = 0; sweep < kSweeps; ++sweep)
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const Point y = q + correction[k];
      const double excess = rows[k].dot(y) - offsets[k];
      q = excess > 0.0 ? Point(y - excess / rows[k].squaredNorm() * rows[k]) : y;
      correction[k] = y - q;
    }
  double lambda = 1.0;  // q = start + lambda (q - start) stays in every half-space
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double towards = rows[k].dot(q - start), room = offsets[k] - rows[k].dot(start);
    if (towards > room) lambda = std::min(lambda, room / towards);
  }
  return start + lambda * (q - start);
}

template struct ConvexRegionOf<2>;
template struct ConvexRegionOf<3>;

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

ConvexRegionOf<2> make_convex_region(const std::vector<Eigen::Vector2d>& points) {
  ConvexRegionOf<2> region;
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

// The facet planes of the hull of full-dimensional points: every plane
// through three of them with all points on its closed side (within tol),
// outward, each kept once.
void add_facet_rows(const std::vector<Eigen::Vector3d>& p, double size, ConvexRegionOf<3>& region) {
  const double tol = 1e-9 * size;
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Eigen::Vector3d normal = (p[j] - p[i]).cross(p[k] - p[i]);
        if (normal.norm() <= 1e-9 * size * size) continue;
        normal.normalize();
        double offset = normal.dot(p[i]), above = -std::numeric_limits<double>::infinity(), below = -above;
        for (const auto& q : p) above = std::max(above, normal.dot(q) - offset), below = std::min(below, normal.dot(q) - offset);
        if (above > tol && below < -tol) continue;  // points on both sides: no facet
        if (above > tol) normal = -normal, offset = -offset;
        bool seen = false;
        for (std::size_t r = 0; r < region.rows.size() && !seen; ++r)
          seen = (region.rows[r] - normal).norm() <= 1e-9 && std::abs(region.offsets[r] - offset) <= tol;
        if (seen) continue;
        region.rows.push_back(normal);
        region.offsets.push_back(offset);
      }
}

}  // namespace

template <typename Point>
  requires std::same_as<Point, Eigen::Vector3d>
ConvexRegionOf<3> make_convex_region(const std::vector<Point>& points) {
  using V3 = Eigen::Vector3d;
  ConvexRegionOf<3> region;
  region.origin = points.front();
  double size = 0.0;
  for (const auto& p : points) size = std::max(size, (p - points.front()).norm());
  region.vertices = {points.front()};
  if (size <= 1e-12 * (1.0 + points.front().norm())) return region;  // a point
  V3 a = points.front(), b = a;
  double best = -1.0;
  for (const auto& p : points)
    for (const auto& q : points)
      if ((p - q).squaredNorm() > best) best = (p - q).squaredNorm(), a = p, b = q;
  const V3 e1 = (b - a).normalized();
  V3 c = a;
  double width = 0.0;
  for (const auto& p : points)
    if (const double w = ((p - a) - (p - a).dot(e1) * e1).norm(); w > width) width = w, c = p;
  const double length = (b - a).norm();
  if (width <= 1e-12 * length) {  // a segment: a + xi (b - a), 0 <= xi <= 1
    region.dim = 1;
    region.origin = a;
    region.basis.col(0) = b - a;
    region.rows = {V3::UnitX(), -V3::UnitX()};
    region.offsets = {1.0, 0.0};
    region.start = V3(0.5, 0.0, 0.0);
    region.vertices = {a, b};
    return region;
  }
  const V3 e2 = ((c - a) - (c - a).dot(e1) * e1).normalized(), normal = e1.cross(e2);
  double thickness = 0.0;
  for (const auto& p : points) thickness = std::max(thickness, std::abs((p - a).dot(normal)));
  if (thickness <= 1e-12 * length) {  // a polygon: its 2D hull in the frame (e1, e2) at a
    std::vector<Eigen::Vector2d> planar;
    for (const auto& p : points) planar.emplace_back((p - a).dot(e1), (p - a).dot(e2));
    const ConvexRegionOf<2> flat = make_convex_region(planar);
    // Lifted as it is (a polygon: origin a, basis (e1, e2), orthonormal).
    region.dim = flat.dim;
    region.origin = a + flat.origin.x() * e1 + flat.origin.y() * e2;
    for (int k = 0; k < flat.dim; ++k) region.basis.col(k) = flat.basis(0, k) * e1 + flat.basis(1, k) * e2;
    for (const auto& r : flat.rows) region.rows.emplace_back(r.x(), r.y(), 0.0);
    region.offsets = flat.offsets;
    region.start = V3(flat.start.x(), flat.start.y(), 0.0);
    region.vertices.clear();
    for (const auto& v : flat.vertices) region.vertices.push_back(a + v.x() * e1 + v.y() * e2);
    return region;
  }
  region.dim = 3;
  region.origin = V3::Zero();
  region.basis = Eigen::Matrix3d::Identity();
  add_facet_rows(points, length, region);
  V3 mean = V3::Zero();
  for (const auto& p : points) mean += p;
  region.start = mean / static_cast<double>(points.size());
  region.vertices = points;
  return region;
}

template ConvexRegionOf<3> make_convex_region<Eigen::Vector3d>(const std::vector<Eigen::Vector3d>& points);

namespace {

// One displacement Delta_bi = J y + d (D-vector affine in the variables).
// Sparse: at most 8 columns (the finger's xi, the rotation's xi, t).
template <int D>
struct Displacement {
  using Point = Eigen::Matrix<double, D, 1>;
  int count = 0;
  std::array<int, 8> cols{};
  std::array<Point, 8> vals{};
  Point d = Point::Zero();

  void add(int col, const Point& v) {
    cols[count] = col;
    vals[count++] = v;
  }
  [[nodiscard]] Point at(const Eigen::VectorXd& y) const {
    Point u = d;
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

template <int D>
struct Program {
  int N = 0;
  int objective = 0;  // minimize y[objective]
  std::vector<Displacement<D>> displacements;
  std::vector<NormCone> cones;
  std::vector<Row> rows;
  Eigen::VectorXd start;
  [[nodiscard]] double nu() const { return static_cast<double>(rows.size() + 2 * cones.size()); }
};

// Variables: each finger's xi, then per rotation block its xi and t, then
// the epigraph variables (p = 1: s_bi), the level last.
template <int D>
Program<D> build_program(const DeformationSubproblemOf<D>& pb) {
  using Point = Eigen::Matrix<double, D, 1>;
  const FormationOf<D>& o = *pb.formation;
  const int n = o.size();
  const int nb = static_cast<int>(pb.rotations.size());
  Program<D> prog;
  std::vector<int> finger_at(n), rot_at(nb), t_at(nb);
  int N = 0;
  for (int i = 0; i < n; ++i) finger_at[i] = N, N += pb.fingers[i]->dim;
  for (int b = 0; b < nb; ++b) rot_at[b] = N, N += pb.rotations[b]->dim, t_at[b] = N, N += D;
  const int s_at = N;
  if (pb.norm == DeformationNorm::kOne) N += nb * n;
  const int level = N++;
  prog.N = N;
  prog.objective = level;
  prog.start = Eigen::VectorXd::Zero(N);
  auto add_region_rows = [&](const auto& r, int at) {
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
  // Delta_bi = A_i (c_r + E_r xi_r) + g_i + t_b - (c_i + E_i xi_i), A_i =
  // (o_i o_i^perp) in 2D, L_i in 3D, g_i = 0 in 2D, (o_i . a) a in 3D.
  double start_level = 0.0;
  for (int b = 0; b < nb; ++b) {
    const ConvexRegionOf<2>& rot = *pb.rotations[b];
    const Eigen::Vector2d r0 = rot.point(rot.start.head(2));
    Point t0 = Point::Zero();
    for (int i = 0; i < n; ++i) t0 += pb.fingers[i]->point(pb.fingers[i]->start) - o.placed(i, r0, Point::Zero());
    t0 /= n;
    prog.start.template segment<D>(t_at[b]) = t0;
    double block = 0.0, sum_sq = 0.0;
    for (int i = 0; i < n; ++i) {
      const ConvexRegionOf<D>& f = *pb.fingers[i];
      const Eigen::Matrix<double, D, 2> A = o.lever(o.points[i]);
      Displacement<D> Dp;
      if constexpr (D == 3) Dp.d = A * rot.origin + o.along(o.points[i]) - f.origin;
      else Dp.d = A * rot.origin - f.origin;
      const Eigen::Matrix<double, D, 2> AE = A * rot.basis;
      for (int c = 0; c < f.dim; ++c) Dp.add(finger_at[i] + c, -f.basis.col(c));
      for (int c = 0; c < rot.dim; ++c) Dp.add(rot_at[b] + c, AE.col(c));
      for (int k = 0; k < D; ++k) Dp.add(t_at[b] + k, Point::Unit(k));
      const double len = Dp.at(prog.start).norm();
      prog.displacements.push_back(std::move(Dp));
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
template <int D>
struct DeformationBarrier {
  const Program<D>& prog;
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
        const Displacement<D>& Dk = prog.displacements[k];
        const Eigen::Matrix<double, D, 1> u = Dk.at(y);
        q += u.squaredNorm();
        for (int p = 0; p < Dk.count; ++p) gpsi(Dk.cols[p]) -= 2.0 * Dk.vals[p].dot(u);
      }
      const double psi = a * a - q;
      // gpsi vanishes off the support: the rank-one term over it only.
      for (int p : c.support) {
        g(p) -= gpsi(p) / psi;
        const double w = gpsi(p) / (psi * psi);
        for (int r : c.support) H(p, r) += w * gpsi(r);
      }
      for (int k : c.terms) {
        const Displacement<D>& Dk = prog.displacements[k];
        for (int p = 0; p < Dk.count; ++p)
          for (int r = 0; r < Dk.count; ++r) H(Dk.cols[p], Dk.cols[r]) += 2.0 * Dk.vals[p].dot(Dk.vals[r]) / psi;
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

template <int D>
DeformationSolutionOf<D> solve(const DeformationSubproblemOf<D>& problem) {
  using Point = Eigen::Matrix<double, D, 1>;
  const Program<D> prog = build_program(problem);
  DeformationSolutionOf<D> out;
  Eigen::VectorXd y = prog.start;
  const double nu = prog.nu();
  DeformationBarrier<D> barrier{prog, nu / std::max(prog.start(prog.objective), 1e-3)};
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
  const FormationOf<D>& o = *problem.formation;
  const int n = o.size();
  out.x.resize(n);
  int at = 0;
  for (int i = 0; i < n; ++i) {
    const ConvexRegionOf<D>& f = *problem.fingers[i];
    Point xi = Point::Zero();
    for (int c = 0; c < f.dim; ++c) xi(c) = y(at + c);
    out.x[i] = f.point(xi);
    at += f.dim;
  }
  for (std::size_t b = 0; b < problem.rotations.size(); ++b) {
    const ConvexRegionOf<2>& rot = *problem.rotations[b];
    Eigen::Vector2d xi = Eigen::Vector2d::Zero();
    for (int c = 0; c < rot.dim; ++c) xi(c) = y(at + c);
    out.r.push_back(rot.point(xi));
    at += rot.dim + D;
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

}  // namespace

DeformationSolutionOf<2> solve_deformation_subproblem(const DeformationSubproblemOf<2>& problem) {
  return solve(problem);
}

DeformationSolutionOf<3> solve_deformation_subproblem(const DeformationSubproblemOf<3>& problem) {
  return solve(problem);
}

}  // namespace caging
