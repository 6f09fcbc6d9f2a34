#pragma once
// What the offscreen renderer is pointed at: cage pictures of 3D objects
// (object, finger spheres, escape path) and snapshots of the validation
// module's physics trials (its own MJCF, in the recorded states).
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "caging/roadmaps/two_finger.h"
#include "caging/geometry/object.h"
#include "caging/reports/image.h"
#include "caging/reports/offscreen_renderer.h"
#include "caging/validation/validation.h"

namespace caging::reports {

/// A camera that shows the ball (centre, radius) whole in a width x height
/// picture: 2D straight down (+x right, +y up), 3D from above at an angle.
[[nodiscard]] Camera framing_camera(int dimension, const Vec3& centre, double radius, int width, int height,
                                    double fovy = 45.0);

/// MJCF of a cage picture: the object (2D: the physics prism; 3D: its mesh),
/// a sphere of `finger_radius` per finger, each finger's escape path as thin
/// capsules (path: placements from the start to the escape set; may be empty).
[[nodiscard]] std::string cage_view_mjcf(const Object& object, const Placement& fingers,
                                         const std::vector<Placement>& path, double finger_radius);

/// What a kept-formation set's picture adds to a cage picture (3D objects).
struct FormationMarks {
  /// The formation placed nearest to the fingers: small grey spheres, one per finger.
  std::vector<Vec3> formation;
  /// Per finger, the convex workspace cells it may occupy in the set (each
  /// a vertex list), drawn as translucent hulls in the finger's colour.
  std::vector<std::vector<std::vector<Vec3>>> regions;
};

/// cage_view_mjcf with the formation and the fingers' regions. At most
/// kMaxRegionCells cells per finger are drawn (the first ones).
[[nodiscard]] std::string formation_view_mjcf(const Object& object, const Placement& fingers,
                                              const std::vector<Placement>& path, double finger_radius,
                                              const FormationMarks& marks);
inline constexpr int kMaxRegionCells = 400;

/// The vertices of the convex hull of `cell` (a few dozen points) clipped to
/// `box`: `cell` itself when it lies inside, empty when too little remains
/// to draw (fewer than 4 vertices, or flat to 1e-6 of the box).
[[nodiscard]] std::vector<Vec3> clip_convex_cell(const std::vector<Vec3>& cell, const Eigen::AlignedBox3d& box);

/// The validation scene's joint positions (2D: slide x, slide y, hinge z;
/// 3D: free joint) for a recorded frame.
[[nodiscard]] std::vector<double> validation_qpos(const validation::RigidBodyModel& body,
                                                  const validation::TrialFrame& frame);

/// One picture of a physics trial.
struct Snapshot {
  std::string what;     ///< "start", "shaking", "escape", ...
  double time = 0.0;    ///< simulated seconds
  Image image;
};

/// Pictures of trial `trial` of a validation (MuJoCo, recorded): the start,
/// the middle of the trial (or of the way to the escape), and the last state
/// (the escape, when the trial escapes). `result` receives the trial's result.
[[nodiscard]] std::vector<Snapshot> trial_snapshots(const validation::Validation& validation, int trial,
                                                    int width, int height, validation::TrialResult& result);

/// Pictures of `count` evenly spaced moments of the trial (count >= 2).
[[nodiscard]] std::vector<Snapshot> trial_frames(const validation::Validation& validation, int trial, int count,
                                                 int width, int height);

}  // namespace caging::reports
