// caging simplify: conservative simplification of a dense polygon into a
// pair of shape bounds (section 5.3), written as two polygon files and a scene.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "caging/error.h"
#include "caging/loaders.h"
#include "caging/result_json.h"
#include "caging/simplify.h"
#include "commands.h"

namespace caging::cli {
namespace {

std::string polygon_file_text(const Object& object) {
  // %.17g round-trips every double, so the written bounds are the verified ones.
  std::string out = "{\"dimension\": 2, \"polygons\": [";
  char buf[96];
  for (std::size_t i = 0; i < object.polygons.size(); ++i) {
    out += i ? ",\n  [" : "\n  [";
    for (std::size_t k = 0; k < object.polygons[i].size(); ++k) {
      const auto& p = object.polygons[i][k];
      std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", k ? ", " : "", p.x(), p.y());
      out += buf;
    }
    out += "]";
  }
  out += "\n]}\n";
  return out;
}

double area(const Object& object) {
  double a = 0.0;
  for (const auto& ring : object.polygons)
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const auto& p = ring[i];
      const auto& q = ring[(i + 1) % ring.size()];
      a += 0.5 * (p.x() * q.y() - p.y() * q.x());
    }
  return a;
}

}  // namespace

Command add_simplify_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "simplify", "conservative simplification: an inner bound inside and an outer bound around a dense polygon");
  struct State {
    std::string object;
    int max_vertices = 40;
    std::string out;
  };
  auto state = std::make_shared<State>();
  app->add_option("OBJECT", state->object, "2D polygon JSON")->required();
  app->add_option("--max-vertices", state->max_vertices, "vertices of each bound, at most")->capture_default_str();
  app->add_option("--out", state->out,
                  "scene file to write (FILE); the bounds go beside it as FILE-stem.inner.json and .outer.json")
      ->required();
  return {app, [state]() {
            const Object object = load_object(state->object);
            if (object.dimension != 2)
              throw_input_error(state->object, "simplify: 3D meshes are not supported by this version");
            const ShapeBounds b = simplify_conservative(object, state->max_vertices);
            const std::filesystem::path out(state->out);
            if (out.extension() != ".json") throw InputError("--out: expected a .json scene file name");
            const std::string stem = out.stem().string();
            const std::filesystem::path dir = out.parent_path();
            const std::string inner_name = stem + ".inner.json", outer_name = stem + ".outer.json";
            write_file_atomically((dir / inner_name).string(), polygon_file_text(b.inner));
            write_file_atomically((dir / outer_name).string(), polygon_file_text(b.outer));
            Json scene;
            scene["object"] = {{"inner", inner_name}, {"outer", outer_name}};
            write_file_atomically(state->out, dump_json(scene));
            std::printf("object: %s, %d vertices, area %.6g\n", state->object.c_str(), object.vertex_count(),
                        area(object));
            std::printf("inner bound: %d vertices, area %.6g (%s)\n", b.inner.vertex_count(), area(b.inner),
                        (dir / inner_name).string().c_str());
            std::printf("outer bound: %d vertices, area %.6g (%s)\n", b.outer.vertex_count(), area(b.outer),
                        (dir / outer_name).string().c_str());
            std::printf("containment verified exactly; scene: %s\n", state->out.c_str());
            return 0;
          }};
}

}  // namespace caging::cli
