// Distance between disjoint small convex polygons by their vertex-edge pairs.
#include "caging/solvers/convex_polygon_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace caging {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Squared distance from p to a box (a lower bound of its distance to what the box holds).
double box_squared(const Vec2& p, const Vec2& lower, const Vec2& upper) {
  const double dx = std::max({lower.x() - p.x(), 0.0, p.x() - upper.x()});
  const double dy = std::max({lower.y() - p.y(), 0.0, p.y() - upper.y()});
  return dx * dx + dy * dy;
}

// The vertex-vertex distances first; a vertex-edge pair can only be closer
// through the edge's interior, where the distance is the perpendicular one.
double vertices_to_edges(const ConvexRing2& from, const ConvexRing2& to, double best) {
  const auto& q = to.vertices;
  const std::size_t m = q.size();
  const std::size_t edges = m < 2 ? 0 : (m == 2 ? 1 : m);
  for (const Vec2& p : from.vertices) {
    if (box_squared(p, to.lower, to.upper) >= best) continue;  // nothing of `to` can be closer
    for (std::size_t i = 0; i < edges; ++i) {
      const Vec2& a = q[i];
      const Vec2 ab = to.direction[i];
      const double wx = p.x() - a.x(), wy = p.y() - a.y();
      const double along = wx * ab.x() + wy * ab.y();
      if (!(along > 0.0) || !(along < to.length2[i])) continue;  // the closest point is a vertex
      const double across = wx * ab.y() - wy * ab.x();
      best = std::min(best, across * across / to.length2[i]);
    }
  }
  return best;
}

}  // namespace

ConvexRing2 convex_ring(const std::vector<Vec2>& points, const std::vector<int>& ids) {
  std::vector<Vec2> p;
  p.reserve(ids.size());
  for (int i : ids) p.push_back(points[i]);
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  ConvexRing2 ring;
  if (p.empty()) return ring;
  ring.lower = ring.upper = p[0];
  for (const Vec2& x : p) ring.lower = ring.lower.cwiseMin(x), ring.upper = ring.upper.cwiseMax(x);
  if (p.size() <= 2) {
    ring.vertices = p;
  } else {
    // Andrew's monotone chain; collinear points are dropped (they add no edge).
    std::vector<Vec2> hull(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
      hull[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
      while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0.0) --k;
      hull[k++] = p[i];
    }
    hull.resize(k - 1);
    ring.vertices = std::move(hull);
  }
  const std::size_t m = ring.vertices.size();
  const std::size_t edges = m < 2 ? 0 : (m == 2 ? 1 : m);
  for (std::size_t i = 0; i < edges; ++i) {
    ring.direction.push_back(ring.vertices[(i + 1) % m] - ring.vertices[i]);
    ring.length2.push_back(ring.direction.back().squaredNorm());
  }
  return ring;
}

double disjoint_convex_distance(const ConvexRing2& a, const ConvexRing2& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const Vec2& p : a.vertices)
    for (const Vec2& q : b.vertices) best = std::min(best, (p - q).squaredNorm());
  best = vertices_to_edges(a, b, best);
  best = vertices_to_edges(b, a, best);
  return std::sqrt(best);
}

}  // namespace caging
