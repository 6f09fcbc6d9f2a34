#pragma once
#include <vector>

#include <Eigen/Core>

namespace caging {

/// A 2D convex polygon as its hull vertices in counter-clockwise order
/// (collinear points dropped): one point, a segment (two points) or a polygon.
/// Built once per cell so that many distance queries share the sorting.
struct ConvexRing2 {
  std::vector<Eigen::Vector2d> vertices;
  Eigen::Vector2d lower = Eigen::Vector2d::Zero();  ///< bounding box (prunes vertex-edge pairs)
  Eigen::Vector2d upper = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> direction;  ///< per edge (vertex i to i + 1; a segment has one)
  std::vector<double> length2;             ///< per edge, its squared length
};

/// The hull of the given points (indices into `points`), counter-clockwise.
[[nodiscard]] ConvexRing2 convex_ring(const std::vector<Eigen::Vector2d>& points, const std::vector<int>& ids);

/// Euclidean distance between two convex polygons whose hulls do not meet
/// (for example two cells of a face-to-face partition that share no vertex):
/// the least point-to-edge distance either way, exact up to rounding. A few
/// times cheaper than GJK for the small cells of a 2D decomposition. Callers
/// must know the hulls are disjoint (touching or overlapping hulls give the
/// boundary distance, not zero).
[[nodiscard]] double disjoint_convex_distance(const ConvexRing2& a, const ConvexRing2& b);

}  // namespace caging
