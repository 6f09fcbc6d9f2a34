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

/// A ring of a 2D object that lies inside one of its outlines (a polygon of
/// the file inside another): a hole (odd level: the region inside it, minus
/// its islands, is free space enclosed by the object) or an island in a hole
/// (even level >= 2: solid again), and so on by nesting level.
struct NestedRing {
  std::vector<Vec2> points;  ///< holes clockwise, islands counter-clockwise (orientation by level)
  int level = 1;             ///< nesting depth: 1 = a hole of an outline, 2 = an island in a hole, ...
  /// The ring directly around it: for level 1 an index into Object::polygons,
  /// deeper an index into Object::nested.
  int parent = 0;
  int file_polygon = -1;     ///< its polygon number in the file (-1 when made by a union)
};

/// A rigid object in its own frame and the user's units, already validated:
/// 2D: simple, pairwise disjoint polygons, each counter-clockwise, no repeated
///     consecutive vertices, positive area, none inside another: the outlines
///     (nesting level 0). Rings inside them (holes, islands in holes) are in
///     `nested`, disjoint from each other and from the outlines. Code that
///     reads only `polygons` sees the object with its holes filled, which has
///     the same free space outside (a finger outside never reaches a hole);
/// 3D: a closed, edge-manifold, outward-oriented, non-self-intersecting
///     triangle mesh of positive volume (possibly several components). A
///     shell inside another that faces the other way (into the space it
///     bounds) is an enclosed void: it is in `voids`, and `mesh` is the
///     object with its voids filled (the same free space outside).
struct Object {
  int dimension = 2;
  std::vector<std::vector<Vec2>> polygons;  ///< 2D only: the outlines (holes filled)
  std::vector<NestedRing> nested;           ///< 2D only: holes and islands, in file order
  TriangleMesh mesh;                        ///< 3D only (voids filled)
  /// 3D only: each enclosed void as a closed mesh of the void's region,
  /// oriented outward from it (positive volume), in file order.
  std::vector<TriangleMesh> voids;
  std::string source;                       ///< the file it came from (for messages)
  std::vector<std::string> notes;           ///< repairs made while loading, for the user

  [[nodiscard]] int vertex_count() const;
};

}  // namespace caging
