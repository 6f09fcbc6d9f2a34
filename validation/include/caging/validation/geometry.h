#pragma once
#include <stdexcept>
// Rigid-body geometry for the physics scenes: convex decomposition and mass
// properties of an Object, signed distances and pushing finger points out of
// the object. Independent of the caging roadmap and its decomposition: it uses
// only the validated Object (object.h).
#include <array>
#include <vector>

#include <Eigen/Core>

#include "caging/geometry/object.h"

namespace caging::validation {

/// One convex piece of the object: the convex hull of these points, in the
/// body frame (object axes, origin at the object's centroid).
struct ConvexPiece {
  std::vector<Vec3> vertices;
};

/// The object as a rigid body of unit density. 2D objects are prisms of
/// `thickness` extruded symmetrically about z = 0.
struct RigidBodyModel {
  int dimension = 2;
  Vec3 centroid = Vec3::Zero();             ///< in the object frame (2D: z = 0)
  double volume = 0.0;                      ///< 2D: area x thickness
  double mass = 0.0;                        ///< unit density
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< about the centroid, object axes
  double circumradius = 0.0;                ///< largest distance centroid -> vertex (in the plane for 2D)
  double thickness = 0.0;                   ///< 2D prism thickness; 0 in 3D
  std::vector<ConvexPiece> pieces;          ///< convex decomposition (body frame)
};

/// Ear-clipping triangulation of a simple counter-clockwise polygon; indices into it.
[[nodiscard]] std::vector<std::array<int, 3>> ear_clip(const std::vector<Vec2>& polygon);

/// Convex partition (ear clipping, then Hertel-Mehlhorn merging of triangles
/// across diagonals while the union stays convex): each piece a CCW index list.
[[nodiscard]] std::vector<std::vector<int>> convex_partition(const std::vector<Vec2>& polygon);

/// Hertel-Mehlhorn merging of triangles (counter-clockwise, indexing
/// `points`) across shared edges while the union stays convex.
[[nodiscard]] std::vector<std::vector<int>> merge_convex(const std::vector<Vec2>& points,
                                                         const std::vector<std::array<int, 3>>& triangles);

/// Tetrahedralization of a closed mesh (TetGen -p, no quality refinement), then
/// greedy merging of face-adjacent pieces whose union is convex. Each piece a
/// list of points (object frame).
[[nodiscard]] std::vector<std::vector<Vec3>> convex_decomposition_3d(const TriangleMesh& mesh);

/// Convex pieces and mass properties (2D: holes are empty, islands in them
/// solid). thickness_fraction: 2D prism thickness as a fraction of the
/// circumradius.
[[nodiscard]] RigidBodyModel make_rigid_body(const Object& object, double thickness_fraction = 0.5);

/// Signed distance from p to the object boundary, negative inside (2D: p.z
/// ignored; a point in a hole is outside).
[[nodiscard]] double signed_distance(const Object& object, const Vec3& p);

/// Central-difference gradient of signed_distance at p with step h (the
/// outward normal there, not normalized; 2D: z component 0).
[[nodiscard]] Vec3 signed_distance_gradient(const Object& object, const Vec3& p, double h);

/// No straight ray from a point outside the object reaches the clearance
/// asked (a slit or notch narrower than the finger): the point is fine, the
/// finger is too large for it.
class NoRoomToPushOut : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Moves p outward until its signed distance is at least `clearance`
/// (numerical gradient steps, then straight rays). Throws
/// std::invalid_argument when p is inside the object by more than
/// `inside_tolerance`, NoRoomToPushOut when no ray reaches the clearance.
[[nodiscard]] Vec3 push_out(const Object& object, const Vec3& p, double clearance, double inside_tolerance);

}  // namespace caging::validation
