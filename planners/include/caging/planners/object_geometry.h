#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>

#include "caging/geometry/object.h"

namespace caging::planners {

/// The checker's own geometry of an object (user frame and units), written
/// independently of the core library's decomposition code.
///
/// "Interior" means the open object: a point on the boundary, or within
/// `tolerance()` of it, is outside (fingers may touch the object).
///
/// 2D: crossing-number parity against every polygon edge. 3D: generalized
/// winding number (sum of signed solid angles / 4 pi, threshold 1/2), which is
/// robust for closed meshes. Segment tests are exact up to `tolerance()`:
/// a transversal crossing of an edge (2D) or of a triangle's relative interior
/// (3D) is a hit; otherwise the segment is split at every parameter where it
/// touches the boundary and the midpoint of every piece is tested for interior.
/// Two boundary points and their distance.
struct BoundaryPair {
  Eigen::VectorXd a, b;
  double distance = 0.0;
};

class ObjectGeometry {
 public:
  /// Precondition: `object` is validated (loaders). Throws InputError when it
  /// has no polygons / triangles.
  explicit ObjectGeometry(const Object& object);

  [[nodiscard]] int dimension() const { return dimension_; }
  /// Middle of the axis-aligned bounding box.
  [[nodiscard]] const Eigen::VectorXd& center() const { return center_; }
  /// Largest distance from center() to a vertex: the object lies in the closed
  /// ball of this radius around center().
  [[nodiscard]] double circumradius() const { return radius_; }
  /// Distance below which a point counts as on the boundary (1e-9 x circumradius).
  [[nodiscard]] double tolerance() const { return tol_; }

  /// True when p lies in the open interior of the object (farther than
  /// tolerance() from the boundary). p.size() must equal dimension().
  [[nodiscard]] bool interior(const Eigen::VectorXd& p) const;
  /// Distance from p to the object's boundary.
  [[nodiscard]] double boundary_distance(const Eigen::VectorXd& p) const;
  /// True when the closed segment [a, b] meets the open interior.
  [[nodiscard]] bool segment_hits_interior(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;

  /// Total boundary measure (2D: perimeter; 3D: surface area).
  [[nodiscard]] double boundary_measure() const { return boundary_cdf_.empty() ? 0.0 : boundary_cdf_.back(); }
  /// The point of the boundary at arc length / area fraction u in [0, 1) of
  /// boundary piece selection, with (v, w) in [0, 1) placing it on the piece:
  /// uniform in (u, v, w) gives a uniform boundary point. Narrow passages of
  /// the escape problem lie along the boundary (bottleneck placements touch
  /// the object), which is why the state sampler draws from it.
  [[nodiscard]] Eigen::VectorXd boundary_point(double u, double v, double w) const;
  /// The object's vertices (every polygon's, or the mesh's): critical
  /// placements of a distance-based dispersion have fingers at vertices.
  [[nodiscard]] const std::vector<Eigen::VectorXd>& vertices() const { return all_vertices_; }
  /// The boundary point pairs where the distance between two boundary points
  /// can be critical (vertex-vertex, vertex and the foot of its perpendicular
  /// on an edge, and in 3D on a triangle, and the closest points of two
  /// edges), sorted by distance; at most kMaxCriticalPairs (an evenly spaced
  /// subset beyond). Bottleneck placements of two fingers sit at such pairs.
  [[nodiscard]] const std::vector<BoundaryPair>& critical_pairs() const { return critical_pairs_; }
  static constexpr std::size_t kMaxCriticalPairs = 200000;

 private:
  bool interior2(const Eigen::Vector2d& p) const;
  bool interior3(const Eigen::Vector3d& p) const;
  double boundary_distance2(const Eigen::Vector2d& p) const;
  double boundary_distance3(const Eigen::Vector3d& p) const;
  bool segment2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const;
  bool segment3(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const;

  int dimension_ = 2;
  std::vector<std::vector<Eigen::Vector2d>> polygons_;
  std::vector<Eigen::Vector3d> vertices_;
  std::vector<std::array<int, 3>> triangles_;
  /// Cumulative boundary measure over the edges (2D, polygon-major) or triangles (3D).
  std::vector<double> boundary_cdf_;
  std::vector<std::array<int, 2>> edges_;
  std::vector<Eigen::VectorXd> all_vertices_;
  std::vector<BoundaryPair> critical_pairs_;
  void build_critical_pairs();  // 2D: (polygon, first vertex) of each edge
  Eigen::VectorXd center_;
  double radius_ = 1.0;
  double tol_ = 1e-9;
};

}  // namespace caging::planners
