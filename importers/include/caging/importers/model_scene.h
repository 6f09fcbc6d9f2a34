#pragma once
// The scene of a run whose object may be a MuJoCo model: what the CLI, the
// Python module and the report load, so `--body` works the same in each.
#include "caging/io/scene.h"
#include "caging/run/caging_run.h"
#include "caging/support/line_sink.h"

namespace caging {

/// load_scene_for, with a MuJoCo model (.xml, .mjcf) as request.object read
/// through MuJoCo: the collision geoms of request.body as one object, exact,
/// or between inner and outer polytopes when a geom is curved (the notes say
/// which). Throws InputError for --body without a model, --piece with one, or
/// a model, body or geom MuJoCo or the loader refuses (load_mjcf_body).
/// A scene file may name a body too ("object": {"model": FILE, "body": NAME}).
[[nodiscard]] Scene load_scene_with_models(const CageRequest& request, const LineSink& notes = {});

/// The reader load_scene takes for a scene's MuJoCo body (load_mjcf_body;
/// its notes go to the object's notes).
[[nodiscard]] ModelReader mjcf_model_reader();

}  // namespace caging
