#include "caging/scene.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "caging/error.h"
#include "caging/loaders.h"

namespace caging {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw_input_error(path, "cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

bool is_scene_file(const std::string& path) {
  if (std::filesystem::path(path).extension() != ".json") return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  const auto j = nlohmann::json::parse(s.str(), nullptr, /*allow_exceptions=*/false);
  return j.is_object() && j.contains("object");
}

Scene load_scene(const std::string& path) {
  Scene scene;
  if (!is_scene_file(path)) {
    scene.object_path = path;
    scene.object = load_object(path);
    return scene;
  }
  const auto j = nlohmann::json::parse(read_text(path));
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string& key = it.key();
    const auto& v = it.value();
    if (key == "object") {
      if (!v.is_string())
        throw_input_error(path, "key 'object': expected a file name (shape bounds are not supported yet)");
      const auto base = std::filesystem::path(path).parent_path();
      scene.object_path = (base / v.get<std::string>()).lexically_normal().string();
    } else if (key == "fingers") {
      if (!v.is_number_integer()) throw_input_error(path, "key 'fingers': expected an integer");
      scene.fingers = v.get<int>();
      if (scene.fingers != 2)
        throw_input_error(path, "key 'fingers': only 2 fingers are supported by this version, got " +
                                    std::to_string(scene.fingers));
    } else if (key == "mode") {
      if (!v.is_string() || (v != "squeeze" && v != "stretch" && v != "both"))
        throw_input_error(path, "key 'mode': expected \"squeeze\", \"stretch\" or \"both\"");
      scene.mode = v.get<std::string>();
    } else if (key == "dispersion") {
      if (!v.is_object() || !v.contains("name") || v.size() != 1 || v["name"] != "distance")
        throw_input_error(path, "key 'dispersion': only {\"name\": \"distance\"} is supported by this version");
    } else if (key == "finger_radius") {
      if (!v.is_number() || v.get<double>() != 0.0)
        throw_input_error(path, "key 'finger_radius': only point fingers (0) are supported by this version");
    } else if (key == "constraints") {
      if (!v.is_array() || !v.empty())
        throw_input_error(path, "key 'constraints': constraints are not supported by this version");
    } else if (key == "validation") {
      if (!v.is_object()) throw_input_error(path, "key 'validation': expected an object");
    } else {
      throw_input_error(path, "unknown key '" + key + "'");
    }
  }
  scene.object = load_object(scene.object_path);
  return scene;
}

}  // namespace caging
