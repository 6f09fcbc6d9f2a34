#pragma once
// What kept-formation caging (`caging robust`, `caging combined`, their
// Python twins) takes from a scene: its "formation", "robust" and
// "combined" keys, checked against the commands' ranges with the key named.
#include <optional>
#include <string>

#include "caging/io/scene.h"
#include "caging/solvers/deformation.h"

namespace caging {

/// Refuses a scene for kept-formation caging (`command`: "robust" or
/// "combined"): its finger constraints or ghost fingers could not be honoured,
/// and a cage claimed without them would be one the user's fingers cannot hold.
void refuse_constraints_for_kept_formation(const Scene& scene, const std::string& path, const std::string& command);

/// A scene's "robust" settings, checked against the commands' ranges (p in
/// {1, 2, inf}, m >= kMinRotationPieces, M >= kMinRotationSamples); each
/// InputError names the scene and the key (`path: key 'robust.m': 2 is below 3`).
struct RobustSceneSettings {
  std::optional<DeformationNorm> norm;
  std::optional<int> m;
  std::optional<int> M;
  std::optional<std::string> axis;  ///< as SceneFormation::axis (checked when parsed)
};
[[nodiscard]] RobustSceneSettings robust_scene_settings(const SceneFormation& formation, const std::string& path);

/// A scene's "combined" settings: lambda checked to lie in (0, 1) (the
/// InputError names the scene and the key), lower as a number (-inf for "-inf").
struct CombinedSceneSettings {
  std::optional<double> lambda;
  std::optional<double> lower;
};
[[nodiscard]] CombinedSceneSettings combined_scene_settings(const SceneFormation& formation, const std::string& path);

}  // namespace caging
