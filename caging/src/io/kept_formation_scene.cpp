#include "caging/io/kept_formation_scene.h"

#include <cstdio>
#include <limits>

#include "caging/support/error.h"

namespace caging {

void refuse_constraints_for_kept_formation(const Scene& scene, const std::string& path, const std::string& command) {
  if (!scene.constraints.empty() || !scene.max_distances.empty() || scene.ghost_fingers > 0)
    throw InputError(path + ": " + command + " caging takes no finger constraints or ghost fingers (the scene has them)");
}

RobustSceneSettings robust_scene_settings(const SceneFormation& formation, const std::string& path) {
  const std::string key = path + ": key 'robust";
  RobustSceneSettings out;
  if (formation.p) {
    try {
      out.norm = parse_deformation_norm(*formation.p);
    } catch (const InputError& e) {
      throw InputError(key + ".p': " + e.what());
    }
  }
  if (formation.m && *formation.m < kMinRotationPieces)
    throw InputError(key + ".m': " + std::to_string(*formation.m) + " is below " + std::to_string(kMinRotationPieces));
  if (formation.M && *formation.M < kMinRotationSamples)
    throw InputError(key + ".M': " + std::to_string(*formation.M) + " is below " + std::to_string(kMinRotationSamples));
  out.m = formation.m;
  out.M = formation.M;
  out.axis = formation.axis;
  return out;
}

CombinedSceneSettings combined_scene_settings(const SceneFormation& formation, const std::string& path) {
  CombinedSceneSettings out;
  if (formation.lambda) {
    const double lambda = *formation.lambda;
    if (!(lambda > 0.0 && lambda < 1.0)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.6g", lambda);
      throw InputError(path + ": key 'combined.lambda': " + buf + " is not in (0, 1)");
    }
    out.lambda = lambda;
  }
  // The loader checked the text: "-inf" or a finite number.
  if (formation.lower)
    out.lower = *formation.lower == "-inf" ? -std::numeric_limits<double>::infinity() : std::stod(*formation.lower);
  return out;
}

}  // namespace caging
