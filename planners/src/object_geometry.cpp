#include "caging/planners/object_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Geometry>

#include "caging/geometry/closest_on_triangle.h"
#include "caging/support/error.h"

namespace caging::planners {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double cross2(const Vector2d& u, const Vector2d& v) { return u.x() * v.y() - u.y() * v.x(); }

double point_segment_distance(const Vector2d& p, const Vector2d& a, const Vector2d& b) {
  const Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

using caging::closest_on_triangle;

int sign_tol(double v, double tol) { return v > tol ? 1 : (v < -tol ? -1 : 0); }

// Sorts touch parameters and keeps those in [0, 1].
void normalize_params(std::vector<double>& ts) {
  for (double& t : ts) t = std::clamp(t, 0.0, 1.0);
  std::sort(ts.begin(), ts.end());
}

}  // namespace

ObjectGeometry::ObjectGeometry(const Object& object) : dimension_(object.dimension) {
  if (dimension_ == 2) {
    for (const auto& poly : object.polygons) {
      if (poly.size() >= 3) polygons_.push_back(poly);
    }
    if (polygons_.empty()) throw_input_error(object.source, "object has no polygons");
    Vector2d lo = polygons_[0][0], hi = lo;
    for (const auto& poly : polygons_)
      for (const auto& v : poly) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
    const Vector2d c = 0.5 * (lo + hi);
    double r = 0.0;
    for (const auto& poly : polygons_)
      for (const auto& v : poly) r = std::max(r, (v - c).norm());
    center_ = c;
    radius_ = r;
  } else if (dimension_ == 3) {
    vertices_ = object.mesh.vertices;
    triangles_ = object.mesh.triangles;
    if (triangles_.empty() || vertices_.empty()) throw_input_error(object.source, "object has no triangles");
    for (const auto& t : triangles_)
      for (int i : t)
        if (i < 0 || i >= static_cast<int>(vertices_.size()))
          throw_input_error(object.source, "triangle index out of range");
    Vector3d lo = vertices_[0], hi = lo;
    for (const auto& v : vertices_) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const Vector3d c = 0.5 * (lo + hi);
    double r = 0.0;
    for (const auto& v : vertices_) r = std::max(r, (v - c).norm());
    center_ = c;
    radius_ = r;
  } else {
    throw_input_error(object.source, "dimension must be 2 or 3");
  }
  if (!(radius_ > 0.0) || !std::isfinite(radius_)) throw_input_error(object.source, "object has zero or non-finite extent");
  tol_ = 1e-9 * radius_;
  if (dimension_ == 2) {
    for (const auto& poly : polygons_)
      for (const auto& v : poly) all_vertices_.emplace_back(v);
  } else {
    for (const auto& v : vertices_) all_vertices_.emplace_back(v);
  }
  build_critical_pairs();
  double total = 0.0;
  if (dimension_ == 2) {
    for (std::size_t k = 0; k < polygons_.size(); ++k) {
      const auto& poly = polygons_[k];
      for (std::size_t i = 0; i < poly.size(); ++i) {
        total += (poly[(i + 1) % poly.size()] - poly[i]).norm();
        edges_.push_back({static_cast<int>(k), static_cast<int>(i)});
        boundary_cdf_.push_back(total);
      }
    }
  } else {
    for (const auto& t : triangles_) {
      total += 0.5 * (vertices_[t[1]] - vertices_[t[0]]).cross(vertices_[t[2]] - vertices_[t[0]]).norm();
      boundary_cdf_.push_back(total);
    }
  }
}

void ObjectGeometry::build_critical_pairs() {
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> edges;
  if (dimension_ == 2) {
    for (const auto& poly : polygons_)
      for (std::size_t i = 0; i < poly.size(); ++i) edges.emplace_back(poly[i], poly[(i + 1) % poly.size()]);
  } else {
    std::vector<std::pair<int, int>> ids;
    for (const auto& t : triangles_)
      for (int k = 0; k < 3; ++k) ids.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    for (const auto& [i, j] : ids) edges.emplace_back(vertices_[i], vertices_[j]);
  }
  // Quadratic in the sizes: dense inputs use evenly spaced subsets (the pairs
  // only bias sampling; any subset is sound).
  auto thin = [](auto items, std::size_t cap) {
    if (items.size() <= cap) return items;
    decltype(items) kept;
    for (std::size_t k = 0; k < cap; ++k) kept.push_back(items[k * items.size() / cap]);
    return kept;
  };
  edges = thin(std::move(edges), 450);
  const std::vector<Eigen::VectorXd> vs = thin(all_vertices_, 300);
  const std::vector<std::array<int, 3>> triangles = thin(triangles_, 600);
  std::vector<BoundaryPair> pairs;
  auto add = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const double d = (a - b).norm();
    if (d > 1e3 * tol_) pairs.push_back({a, b, d});
  };
  for (std::size_t i = 0; i < vs.size(); ++i)
    for (std::size_t j = i + 1; j < vs.size(); ++j) add(vs[i], vs[j]);
  for (const auto& v : vs)
    for (const auto& [a, b] : edges) {
      const Eigen::VectorXd ab = b - a;
      const double t = (v - a).dot(ab) / ab.squaredNorm();
      if (t > 0.0 && t < 1.0) add(v, a + t * ab);
    }
  if (dimension_ == 3) {
    for (const auto& v : vs)
      for (const auto& tri : triangles) {
        const Vector3d v3(v[0], v[1], v[2]);
        const Vector3d a = vertices_[tri[0]], b = vertices_[tri[1]], c = vertices_[tri[2]];
        const Vector3d n = (b - a).cross(c - a);
        if (n.squaredNorm() == 0.0) continue;
        const Vector3d q = v3 - ((v3 - a).dot(n) / n.squaredNorm()) * n;
        const double area = n.norm();
        const double wa = (b - q).cross(c - q).dot(n) / (area * area);
        const double wb = (c - q).cross(a - q).dot(n) / (area * area);
        if (wa > 0.0 && wb > 0.0 && wa + wb < 1.0) add(Eigen::VectorXd(v3), Eigen::VectorXd(q));
      }
    for (std::size_t e = 0; e < edges.size(); ++e)
      for (std::size_t f = e + 1; f < edges.size(); ++f) {
        // Closest points of two segments with both parameters inside (0, 1).
        const Eigen::VectorXd d1 = edges[e].second - edges[e].first, d2 = edges[f].second - edges[f].first;
        const Eigen::VectorXd r = edges[e].first - edges[f].first;
        const double a = d1.dot(d1), b = d1.dot(d2), c = d2.dot(d2), d = d1.dot(r), g = d2.dot(r);
        const double den = a * c - b * b;
        if (den <= 1e-12 * a * c) continue;  // parallel
        const double s = (b * g - c * d) / den, t = (a * g - b * d) / den;
        if (s > 0.0 && s < 1.0 && t > 0.0 && t < 1.0) add(edges[e].first + s * d1, edges[f].first + t * d2);
      }
  }
  std::sort(pairs.begin(), pairs.end(), [](const BoundaryPair& x, const BoundaryPair& y) { return x.distance < y.distance; });
  if (pairs.size() > kMaxCriticalPairs) {
    std::vector<BoundaryPair> kept;
    kept.reserve(kMaxCriticalPairs);
    for (std::size_t k = 0; k < kMaxCriticalPairs; ++k) kept.push_back(pairs[k * pairs.size() / kMaxCriticalPairs]);
    pairs.swap(kept);
  }
  critical_pairs_ = std::move(pairs);
}

Eigen::VectorXd ObjectGeometry::boundary_point(double u, double v, double w) const {
  const double target = std::clamp(u, 0.0, 1.0) * boundary_measure();
  const auto it = std::upper_bound(boundary_cdf_.begin(), boundary_cdf_.end(), target);
  const std::size_t k = std::min<std::size_t>(static_cast<std::size_t>(it - boundary_cdf_.begin()), boundary_cdf_.size() - 1);
  if (dimension_ == 2) {
    const auto& poly = polygons_[edges_[k][0]];
    const std::size_t i = static_cast<std::size_t>(edges_[k][1]);
    const Vector2d p = poly[i] + std::clamp(v, 0.0, 1.0) * (poly[(i + 1) % poly.size()] - poly[i]);
    return Eigen::VectorXd(p);
  }
  // Uniform on the triangle: fold the unit square onto it.
  double s = std::clamp(v, 0.0, 1.0), t = std::clamp(w, 0.0, 1.0);
  if (s + t > 1.0) {
    s = 1.0 - s;
    t = 1.0 - t;
  }
  const auto& tri = triangles_[k];
  const Vector3d p = vertices_[tri[0]] + s * (vertices_[tri[1]] - vertices_[tri[0]]) + t * (vertices_[tri[2]] - vertices_[tri[0]]);
  return Eigen::VectorXd(p);
}

bool ObjectGeometry::interior(const Eigen::VectorXd& p) const {
  if (dimension_ == 2) return interior2(Vector2d(p[0], p[1]));
  return interior3(Vector3d(p[0], p[1], p[2]));
}

double ObjectGeometry::boundary_distance(const Eigen::VectorXd& p) const {
  if (dimension_ == 2) return boundary_distance2(Vector2d(p[0], p[1]));
  return boundary_distance3(Vector3d(p[0], p[1], p[2]));
}

bool ObjectGeometry::segment_hits_interior(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  if (dimension_ == 2) return segment2(Vector2d(a[0], a[1]), Vector2d(b[0], b[1]));
  return segment3(Vector3d(a[0], a[1], a[2]), Vector3d(b[0], b[1], b[2]));
}

// ---------------------------------------------------------------- 2D

double ObjectGeometry::boundary_distance2(const Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& poly : polygons_) {
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) best = std::min(best, point_segment_distance(p, poly[i], poly[(i + 1) % m]));
  }
  return best;
}

namespace {
bool parity_inside(const std::vector<Vector2d>& poly, const Vector2d& p) {
  bool inside = false;
  const std::size_t m = poly.size();
  for (std::size_t i = 0, j = m - 1; i < m; j = i++) {
    const Vector2d& vi = poly[i];
    const Vector2d& vj = poly[j];
    if ((vi.y() > p.y()) != (vj.y() > p.y())) {
      const double x = vj.x() + (p.y() - vj.y()) * (vi.x() - vj.x()) / (vi.y() - vj.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}
}  // namespace

bool ObjectGeometry::interior2(const Vector2d& p) const {
  for (const auto& poly : polygons_) {
    if (!parity_inside(poly, p)) continue;
    // Inside by parity: interior unless within tolerance of this polygon's boundary.
    double d = std::numeric_limits<double>::infinity();
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % m]));
    if (d > tol_) return true;
  }
  return false;
}

bool ObjectGeometry::segment2(const Vector2d& a, const Vector2d& b) const {
  const Vector2d ab = b - a;
  const double len = ab.norm();
  if (len <= tol_) return interior2(a) || interior2(b);
  for (const auto& poly : polygons_) {
    std::vector<double> ts{0.0, 1.0};
    const std::size_t m = poly.size();
    for (std::size_t i = 0; i < m; ++i) {
      const Vector2d& c = poly[i];
      const Vector2d& d = poly[(i + 1) % m];
      const Vector2d cd = d - c;
      const double clen = cd.norm();
      // Signed distances of a, b from line cd and of c, d from line ab.
      const int s1 = sign_tol(cross2(cd, a - c) / clen, tol_);
      const int s2 = sign_tol(cross2(cd, b - c) / clen, tol_);
      const int s3 = sign_tol(cross2(ab, c - a) / len, tol_);
      const int s4 = sign_tol(cross2(ab, d - a) / len, tol_);
      if (s1 * s2 < 0 && s3 * s4 < 0) return true;  // transversal crossing of the edge
      // A vertex touching the segment splits it.
      if (point_segment_distance(c, a, b) <= tol_) ts.push_back((c - a).dot(ab) / (len * len));
    }
    normalize_params(ts);
    for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
      if (ts[k + 1] - ts[k] <= 1e-12) continue;
      const Vector2d mid = a + 0.5 * (ts[k] + ts[k + 1]) * ab;
      if (parity_inside(poly, mid) && boundary_distance2(mid) > tol_) return true;
    }
    if (interior2(a) || interior2(b)) return true;
  }
  return false;
}

// ---------------------------------------------------------------- 3D

double ObjectGeometry::boundary_distance3(const Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : triangles_) {
    const Vector3d q = closest_on_triangle(p, vertices_[t[0]], vertices_[t[1]], vertices_[t[2]]);
    best = std::min(best, (q - p).norm());
  }
  return best;
}

bool ObjectGeometry::interior3(const Vector3d& p) const {
  double omega = 0.0;
  for (const auto& t : triangles_) {
    const Vector3d a = vertices_[t[0]] - p, b = vertices_[t[1]] - p, c = vertices_[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    omega += 2.0 * std::atan2(num, den);
  }
  const double winding = omega / (4.0 * std::numbers::pi);
  if (winding <= 0.5) return false;
  return boundary_distance3(p) > tol_;
}

bool ObjectGeometry::segment3(const Vector3d& a, const Vector3d& b) const {
  const Vector3d ab = b - a;
  const double len = ab.norm();
  if (len <= tol_) return interior3(a) || interior3(b);
  std::vector<double> ts{0.0, 1.0};
  for (const auto& tri : triangles_) {
    const Vector3d& P = vertices_[tri[0]];
    const Vector3d& Q = vertices_[tri[1]];
    const Vector3d& R = vertices_[tri[2]];
    Vector3d n = (Q - P).cross(R - P);
    const double nn = n.norm();
    if (!(nn > 0.0)) continue;
    n /= nn;
    const double da = n.dot(a - P), db = n.dot(b - P);
    const int sa = sign_tol(da, tol_), sb = sign_tol(db, tol_);
    const std::array<Vector3d, 3> v{P, Q, R};
    // In-plane signed distances of x from the three edge lines (positive inside).
    auto edge_dist = [&](const Vector3d& x, int e) {
      const Vector3d& u = v[e];
      const Vector3d& w = v[(e + 1) % 3];
      return n.dot((w - u).cross(x - u)) / (w - u).norm();
    };
    if (sa * sb < 0) {
      const double t = da / (da - db);
      const Vector3d x = a + t * ab;
      int inside = 0, on = 0;
      for (int e = 0; e < 3; ++e) {
        const int s = sign_tol(edge_dist(x, e), tol_);
        inside += s > 0;
        on += s == 0;
      }
      if (inside == 3) return true;        // transversal crossing of the triangle's interior
      if (inside + on == 3) ts.push_back(t);  // through an edge or vertex: split there
    } else if (sa == 0 && sb == 0) {
      // Coplanar: clip the segment to the triangle (grown by the tolerance).
      double t0 = 0.0, t1 = 1.0;
      for (int e = 0; e < 3 && t0 <= t1; ++e) {
        const double fa = edge_dist(a, e) + tol_, fb = edge_dist(b, e) + tol_;
        if (fa < 0.0 && fb < 0.0) {
          t0 = 2.0;
        } else if (fa < 0.0) {
          t0 = std::max(t0, fa / (fa - fb));
        } else if (fb < 0.0) {
          t1 = std::min(t1, fa / (fa - fb));
        }
      }
      if (t0 <= t1) {
        ts.push_back(t0);
        ts.push_back(t1);
      }
    }
  }
  normalize_params(ts);
  for (std::size_t k = 0; k + 1 < ts.size(); ++k) {
    if (ts[k + 1] - ts[k] <= 1e-12) continue;
    if (interior3(a + 0.5 * (ts[k] + ts[k + 1]) * ab)) return true;
  }
  return interior3(a) || interior3(b);
}

}  // namespace caging::planners
