#pragma once
// What an independent check (the OMPL escape checker, the physics protocol)
// is told of a caging run: the object, how the fingers are measured and
// constrained, and the claims to test; nothing of the roadmap that made them
// (this header includes no decomposition, cell complex or roadmap header).
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "caging/solvers/deformation.h"
#include "caging/solvers/dispersion.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/geometry/object.h"
#include "caging/geometry/placement.h"

namespace caging {

/// The setting a cage is claimed in.
struct CheckedSetting {
  std::string object_path;  ///< as results name it
  Object object;            ///< with shape bounds: the inner bound
  int fingers = 2;
  int ghost_fingers = 0;  ///< after the real fingers: in constraints only
  std::string dispersion = "distance";
  DispersionParams dispersion_params;
  /// Every constraint as the user wrote it, always-active maxdists first.
  std::vector<FingerConstraint> constraints;
  /// Robust caging (thesis chapter VIII, 2D): the formation the fingers try
  /// to keep. When given, the fingers are measured by the deformation
  /// delta_p from it (`deformation_norm`), not by `dispersion`, and a claim's
  /// critical value is a tolerance on that measure.
  Formation formation;
  /// 3D robust caging: the formation and the axis it may turn about (then
  /// `formation` is empty).
  AxisFormation formation_3d;
  DeformationNorm deformation_norm = DeformationNorm::kTwo;
  /// Combined squeezing-stretching caging (thesis chapter VII, 2D): the
  /// fingers also keep the dispersion at or above this lower bound (-inf:
  /// none), and with `fixed_formation` given the dispersion is the
  /// formation-fixing delta_p^2 of that formation with blend `lambda`.
  double lower_bound = -std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> fixed_formation;
  double lambda = 0.5;
};

/// Two fingers, the distance, no constraints: the two-finger protocols.
[[nodiscard]] inline bool two_finger_distance(const CheckedSetting& s) {
  return s.fingers == 2 && s.dispersion == "distance" && s.constraints.empty();
}

/// One claim: a solution set's (id >= 0) or a queried placement's (id = -1)
/// placement caged while the dispersion stays below (squeeze) or above
/// (stretch) the critical value.
struct Claim {
  int id = -1;
  bool squeeze = true;
  double critical_value = 0.0;
  double quality = 0.0;  ///< the set's (0 for a queried placement)
  Placement placement;
};

}  // namespace caging
