#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "caging/roadmaps/two_finger.h"
#include "caging/decomposition/convex_cover.h"
#include "caging/solvers/dispersion.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/roadmaps/roadmap_size.h"

namespace caging {

/// A convex dispersion constraint on two fingers: |x_i - x_j| <= distance
/// (0-based fingers, the user's units). Always active: it holds while the
/// fingers are placed, too (section 4.5).
struct DistanceConstraint {
  int i = 0;
  int j = 1;
  double distance = 0.0;
};

/// Every constraint as the user wrote it, the always-active maxdists first
/// (user numbering and units): what queries and checks test.
[[nodiscard]] std::vector<FingerConstraint> constraints_as_written(const std::vector<DistanceConstraint>& max_distances,
                                                                  const std::vector<FingerConstraint>& constraints);

struct NFingerOptions {
  int fingers = 3;
  /// Ghost fingers (thesis section 6.4), numbered after the real ones
  /// (fingers .. fingers + ghost_fingers - 1 from 0): points that obey the
  /// constraints but never collide with the object (their workspace is the
  /// whole space, the object's interior included), never change cell, do not
  /// count in the dispersion or the exit test, and are never relabelled onto
  /// a real finger. A 3D hinge's axis is one. Each must be tied to a real
  /// finger by always-active maxdist constraints (else it is unconstrained:
  /// an InputError). Representatives and queries carry fingers + ghost_fingers
  /// points, the ghosts last.
  int ghost_fingers = 0;
  std::string dispersion = "adj2";
  DispersionParams dispersion_params;
  std::vector<DistanceConstraint> max_distances;
  /// Further constraints (finger_constraints.h): toggleable maxdist (the
  /// two-pass algorithm of section 4.6), mindist (by convex pieces, chapter
  /// VI) and between (linear). An always-active maxdist may be given here too.
  /// With a mindist the fingers cannot collapse: the exits are half-space
  /// cells (Proposition 16), slabs added to the overlapping cover or laid
  /// over the partition (merged, triangulation; so also non-convex meshes
  /// and shape bounds), whichever `cells` selects.
  std::vector<FingerConstraint> constraints;
  DecompositionOptions decomposition;
  /// The convex cells of the roadmap. kAuto: the overlapping cover when it has
  /// fewer cells than the partition that decomposition.merge_cells selects
  /// (merged, or the triangulation); tried for one convex component (3D: 8
  /// cells instead of 18 around the 6-vertex polyhedron; 2D convex: a tie, so
  /// the partition) and for polygons of at most 64 vertices (the star: 7
  /// instead of 11). kCover on a non-convex mesh is an InputError.
  SqueezeCells cells = SqueezeCells::kAuto;
  /// Threads for the subproblems; the result does not depend on it.
  int threads = 1;
  /// Called with the roadmap's size once the workspace is decomposed, before
  /// the roadmap is built; it may throw to refuse the run (the CLI's
  /// --max-subproblems limit).
  std::function<void(const RoadmapSize&)> before_roadmap;
};

/// n-finger squeezing caging by dispersion control (chapter IV): every
/// solution set with its maximal dispersion, representative, quality and the
/// workspace region of each finger; and queries. Immutable after construction.
class NFingerCaging {
 public:
  /// Throws InputError on bad options (fingers, dispersion, constraints).
  NFingerCaging(const Object& object, const NFingerOptions& options);
  /// Shape bounds (chapter V, 2D or 3D): solution sets that cage every shape between
  /// the bounds (cells inside the outer bound carry the propagation but no
  /// set); query() then answers for every shape between them.
  NFingerCaging(const ShapeBounds& bounds, const NFingerOptions& options);
  ~NFingerCaging();
  NFingerCaging(NFingerCaging&&) noexcept;
  NFingerCaging& operator=(NFingerCaging&&) noexcept;

  /// Solution sets (all squeezing), numbers in the user's units (the
  /// dispersion's: squared lengths for adj2).
  [[nodiscard]] const CageResult& result() const;

  /// Squeezing answer for a placement of n fingers (user frame). Throws
  /// InputError for a wrong size or a finger inside the object.
  [[nodiscard]] TwoFingerCaging::ModeAnswer query(const Placement& placement) const;

  /// Both questions of section 5.2 (as TwoFingerCaging::query): `squeeze` is
  /// query()'s answer (with shape bounds: caged for every shape between
  /// them); with shape bounds `inner` holds the fundamental query with the
  /// inner bound as the object and the fingers inside the outer bound's
  /// interior. `stretch` is never caged (n-finger caging is squeezing).
  [[nodiscard]] TwoFingerCaging::QueryAnswer query_both(const Placement& placement) const;

  /// Subproblems the solver could not decide (their cells were dropped).
  [[nodiscard]] long numerical_failures() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace caging
