// Distance between disjoint small convex polygons by their vertex-edge pairs.
#include "caging/convex_polygon_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace caging {
namespace {

using Vec2 = Eigen::Vector2d;

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

double point_segment_squared(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).squaredNorm();
}

// Least squared distance from the vertices of `from` to the edges of `to`.
double vertices_to_edges(const ConvexRing2& from, const ConvexRing2& to, double best) {
  const auto& q = to.vertices;
  const std::size_t m = q.size();
  for (const Vec2& p : from.vertices) {
    if (m == 1) {
      best = std::min(best, (p - q[0]).squaredNorm());
      continue;
    }
    const std::size_t edges = m == 2 ? 1 : m;
    for (std::size_t i = 0; i < edges; ++i) best = std::min(best, point_segment_squared(p, q[i], q[(i + 1) % m]));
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
  if (p.size() <= 2) {
    ring.vertices = p;
    return ring;
  }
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
  return ring;
}

double disjoint_convex_distance(const ConvexRing2& a, const ConvexRing2& b) {
  double best = std::numeric_limits<double>::infinity();
  best = vertices_to_edges(a, b, best);
  best = vertices_to_edges(b, a, best);
  return std::sqrt(best);
}

}  // namespace caging
