#include "caging/importers/model_scene.h"

#include "caging/importers/mjcf_body.h"
#include "caging/support/error.h"

namespace caging {

Scene load_scene_with_models(const CageRequest& request, const LineSink& notes) {
  if (request.object.empty() || !is_mjcf_file(request.object)) {
    if (!request.body.empty()) throw InputError("--body: only with a MuJoCo model (an .xml OBJECT)");
    return load_scene_for(request, notes, mjcf_model_reader());
  }
  if (!request.pieces.empty()) throw InputError("--piece: not with a MuJoCo model (its body's geoms are the pieces)");
  MjcfBody body = load_mjcf_body(request.object, request.body);
  Scene scene;
  scene.object_path = request.object + "#" + request.body;
  for (const auto& note : body.notes) say(notes, "note: " + scene.object_path + ": " + note);
  scene.object = body.bounds.inner;
  if (!body.exact) scene.bounds = std::move(body.bounds);
  return apply_request(std::move(scene), request);
}

ModelReader mjcf_model_reader() {
  return [](const std::string& model_path, const std::string& body_name) {
    MjcfBody body = load_mjcf_body(model_path, body_name);
    ModelObject model;
    model.object = body.bounds.inner;
    model.object.notes.insert(model.object.notes.end(), body.notes.begin(), body.notes.end());
    if (!body.exact) model.bounds = std::move(body.bounds);
    return model;
  };
}

}  // namespace caging
