// caging simplify: conservative simplification of a dense polygon into a
// pair of shape bounds (section 5.3), written as two polygon files and a scene.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <Eigen/Geometry>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "caging/io/result_json.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/bounds/simplify.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {
namespace {

std::string off_file_text(const Object& object) {
  std::string out = "OFF\n" + std::to_string(object.mesh.vertices.size()) + " " +
                    std::to_string(object.mesh.triangles.size()) + " 0\n";
  char buf[160];
  for (const auto& p : object.mesh.vertices) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    out += buf;
  }
  for (const auto& t : object.mesh.triangles) {
    std::snprintf(buf, sizeof buf, "3 %d %d %d\n", t[0], t[1], t[2]);
    out += buf;
  }
  return out;
}

double volume(const Object& object) {
  double v = 0.0;
  for (const auto& t : object.mesh.triangles) {
    const auto& a = object.mesh.vertices[t[0]];
    v += a.dot(object.mesh.vertices[t[1]].cross(object.mesh.vertices[t[2]])) / 6.0;
  }
  return v;
}

struct SimplifyArgs {
  std::string object;
  int max_vertices = 40;
  double tolerance = 0.0;
  std::string out;
  std::string inner;
};

// How one dimension's bounds are written and measured.
struct BoundsFormat {
  const char* extension;  // of the bound files
  std::string (*file_text)(const Object&);
  const char* measure_name;
  double (*measure)(const Object&);
};

// The two bound files beside the scene (FILE-stem.inner/.outer), the scene naming them, and the summary lines.
void write_bounds(const SimplifyArgs& args, const Object& object, const ShapeBounds& b, const BoundsFormat& format) {
  const std::filesystem::path out(args.out);
  const std::filesystem::path dir = out.parent_path();
  const std::string stem = out.stem().string();
  const std::string inner_name = stem + ".inner" + format.extension, outer_name = stem + ".outer" + format.extension;
  write_file_atomically((dir / inner_name).string(), format.file_text(b.inner));
  write_file_atomically((dir / outer_name).string(), format.file_text(b.outer));
  Json scene;
  scene["object"] = {{"inner", inner_name}, {"outer", outer_name}};
  write_file_atomically(args.out, dump_json(scene));
  std::printf("object: %s, %d vertices, %s %.6g\n", args.object.c_str(), object.vertex_count(), format.measure_name,
              format.measure(object));
  std::printf("inner bound: %d vertices, %s %.6g (%s)\n", b.inner.vertex_count(), format.measure_name,
              format.measure(b.inner), (dir / inner_name).string().c_str());
  std::printf("outer bound: %d vertices, %s %.6g (%s)\n", b.outer.vertex_count(), format.measure_name,
              format.measure(b.outer), (dir / outer_name).string().c_str());
  std::printf("containment verified exactly; scene: %s\n", args.out.c_str());
}

}  // namespace

Command add_simplify_command(CLI::App& root) {
  auto* app = root.add_subcommand(
      "simplify", "conservative simplification: an inner bound inside and an outer bound around a dense polygon (3D: the outer bound of a mesh)");
  auto state = std::make_shared<SimplifyArgs>();
  app->add_option("OBJECT", state->object, "2D polygon JSON, or a 3D mesh (OFF/OBJ/STL)")->required();
  app->add_option("--inner", state->inner,
                  "3D: the inner bound P- (a mesh inside OBJECT; default OBJECT itself); the outer bound is "
                  "computed");
  app->add_option("--max-vertices", state->max_vertices, "vertices of each bound, at most")->capture_default_str();
  app->add_option("--tolerance", state->tolerance,
                  "2D: instead of --max-vertices, simplify as far as every bound stays within this distance of "
                  "the object (simplify_within)");
  app->add_option("--out", state->out,
                  "scene file to write (FILE); the bounds go beside it as FILE-stem.inner.json and .outer.json")
      ->required();
  return {app, [state]() {
            const Object object = load_object(state->object);
            if (std::filesystem::path(state->out).extension() != ".json")
              throw InputError("--out: expected a .json scene file name");
            if (object.dimension == 3) {
              if (state->tolerance != 0.0) throw InputError("--tolerance: only for a 2D polygon object");
              // The outer side only (a convex enclosing polyhedron); the inner
              // bound is the user's, checked to lie inside the object.
              const Object inner = state->inner.empty() ? object : load_object(state->inner);
              if (inner.dimension != 3) throw_input_error(state->inner, "--inner: a 3D mesh is needed");
              if (auto problem = mesh_containment_problem(inner.mesh, object.mesh, "inner bound", "object"))
                throw InputError(state->inner + ": the inner bound is not inside " + state->object + ": " + *problem);
              const ShapeBounds b{inner, enclosing_mesh(object, state->max_vertices)};
              validate_shape_bounds(b);
              write_bounds(*state, object, b, {".off", off_file_text, "volume", volume});
              return 0;
            }
            if (!state->inner.empty()) throw InputError("--inner: only for a 3D mesh (2D computes both bounds)");
            const ShapeBounds b = state->tolerance != 0.0 ? simplify_within(object, state->tolerance)
                                                              : simplify_conservative(object, state->max_vertices);
            write_bounds(*state, object, b, {".json", polygon_file_text, "area", polygon_object_area});
            return 0;
          }};
}

}  // namespace caging::cli
