// caging silhouette: the exact projection of a mesh along an axis (an object
// lying on a table seen from above), written as a polygon file with holes.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "caging/geometry/loaders.h"
#include "caging/geometry/silhouette.h"
#include "caging/io/result_json.h"
#include "caging/support/error.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {
namespace {

struct SilhouetteArgs {
  std::string mesh;
  std::string axis;
  std::string out;
};

}  // namespace

Command add_silhouette_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "silhouette", "the exact projection of a mesh along an axis (holes included), as a 2D polygon file");
  auto state = std::make_shared<SilhouetteArgs>();
  app->add_option("MESH", state->mesh,
                  "a 3D mesh (OFF/OBJ/STL); a scan with defects is projected as a triangle soup, with a note")
      ->required();
  app->add_option("--axis", state->axis, "the direction of projection: x, y or z (the plane of the other two)")
      ->required()
      ->check(CLI::IsMember({"x", "y", "z"}));
  app->add_option("--out", state->out, "the polygon file (.json) to write, for `caging cages`")->required();
  return {app, [state]() {
            if (std::filesystem::path(state->out).extension() != ".json")
              throw InputError("--out: expected a .json polygon file name, got '" + state->out + "'");
            Object mesh;
            try {
              mesh = load_object(state->mesh);
            } catch (const InputError& e) {
              // The projection needs triangles only: a scan's defects (self-intersections,
              // holes, duplicated faces) do not change the union of its projected triangles.
              if (e.kind() != InputErrorKind::kMeshDefect) throw;
              std::string why = e.what();
              if (why.rfind(state->mesh + ": ", 0) == 0) why.erase(0, state->mesh.size() + 2);  // the note names the file
              mesh = load_mesh_soup(state->mesh);
              mesh.notes.push_back("the mesh is refused as a solid (" + why +
                                   "): its triangles are projected as they are (a soup; a hole in the surface "
                                   "shows only where nothing else covers it)");
            }
            const Object flat = silhouette(mesh, state->axis.front());  // refuses a 2D object first
            for (const auto& note : mesh.notes) std::fprintf(stderr, "note: %s: %s\n", state->mesh.c_str(), note.c_str());
            write_file_atomically(state->out, polygon_file_text(flat));
            std::printf("%s: %s; area %.6g; written to %s\n", state->mesh.c_str(), flat.notes.front().c_str(),
                        polygon_object_area(flat), state->out.c_str());
            return 0;
          }};
}

}  // namespace caging::cli
