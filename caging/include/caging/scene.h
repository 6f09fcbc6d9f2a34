#pragma once
#include <optional>
#include <string>

#include "caging/object.h"

namespace caging {

/// What a run is about: an object and the caging settings. Loaded from a
/// scene JSON (DESIGN.md) or made from a bare object file with defaults.
struct Scene {
  std::string object_path;          ///< the object file, as the user would name it
  Object object;
  int fingers = 2;
  std::optional<std::string> mode;  ///< "squeeze", "stretch" or "both" when the scene says
  std::string dispersion = "distance";
};

/// True when the file is a scene (a JSON object with an "object" key).
[[nodiscard]] bool is_scene_file(const std::string& path);

/// Loads a scene file, or an object file as a scene with default settings.
/// Object paths in a scene are relative to the scene file. Unknown keys and
/// settings this version cannot honour are InputErrors naming the key.
[[nodiscard]] Scene load_scene(const std::string& path);

}  // namespace caging
