#pragma once
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace caging {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

/// A closed triangle mesh: triangles index into vertices, outward-facing
/// (counter-clockwise seen from outside).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// A rigid object in its own frame and the user's units, already validated:
/// 2D: simple, pairwise disjoint polygons, each counter-clockwise, no repeated
///     consecutive vertices, positive area, none inside another (that would be
///     an inaccessible hole);
/// 3D: a closed, edge-manifold, outward-oriented, non-self-intersecting
///     triangle mesh of positive volume (possibly several components).
struct Object {
  int dimension = 2;
  std::vector<std::vector<Vec2>> polygons;  ///< 2D only
  TriangleMesh mesh;                        ///< 3D only
  std::string source;                       ///< the file it came from (for messages)
  std::vector<std::string> notes;           ///< repairs made while loading, for the user

  [[nodiscard]] int vertex_count() const;
};

}  // namespace caging
