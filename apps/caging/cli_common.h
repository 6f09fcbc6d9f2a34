#pragma once
// What the subcommands share: the cage options' flags (filling the library's
// CageRequest), loading the scene with the user told of repairs, ranged
// options and the --json file.
#include <string>
#include <vector>

#include <Eigen/Core>

#include <CLI/CLI.hpp>

#include "caging/io/json.h"
#include "caging/run/caging_run.h"

namespace caging::cli {

/// Adds OBJECT, --inner/--outer, --finger-radius, --mode, --fingers, --dispersion,
/// --constraint, --threads, --box, --decomposition, --triangulation to a subcommand.
/// disc_fingers = false leaves out --finger-radius/--arc-segments (for a
/// subcommand that has its own --finger-radius, such as simulate).
void add_cage_options(CLI::App& app, CageRequest& request, bool object_required, bool disc_fingers = true);

/// An option CLI11 checks against [lo, hi], its default shown in --help.
template <class T, class Bound>
CLI::Option* add_ranged_option(CLI::App& app, const std::string& name, T& value, const std::string& help, Bound lo,
                               Bound hi) {
  return app.add_option(name, value, help)->check(CLI::Range(lo, hi))->capture_default_str();
}

/// The polygon file of a 2D object (DESIGN.md): its outlines, then its holes
/// and islands (the loader finds their nesting again); %.17g round-trips every
/// double, so the file loads as exactly the object written.
[[nodiscard]] std::string polygon_file_text(const Object& object);

/// A formation "x1,y1,x2,y2,...": an even count of finite numbers, at least
/// two fingers; InputError naming `option` otherwise (robust, combined).
[[nodiscard]] std::vector<Eigen::Vector2d> parse_formation_points(const std::string& text, const std::string& option);
/// 3D likewise: x1,y1,z1,x2,y2,z2,... (a count not a multiple of 3 says so).
[[nodiscard]] std::vector<Eigen::Vector3d> parse_formation_points_3d(const std::string& text, const std::string& option);

/// A lower bound of a dispersion: a finite number, or "-inf" for none;
/// InputError naming `option` otherwise (combined caging).
[[nodiscard]] double parse_dispersion_floor(const std::string& text, const std::string& option);

/// Writes the JSON to path unless path is empty (no --json given).
void write_json_if_asked(const std::string& path, const Json& json);

/// load_scene_for, with the loader's repairs (merged vertices, removed
/// zero-area faces, flipped orientation) printed as note: lines on stderr.
[[nodiscard]] Scene load_scene_noting_repairs(const CageRequest& request);
/// The reader of a scene's MuJoCo body for load_scene (none without the importers).
[[nodiscard]] ModelReader scene_model_reader();
/// The scene (or object file) of `caging robust` / `caging combined`: loaded
/// with the model reader, its loader notes on stderr; finger constraints or
/// ghost fingers, which keeping a formation cannot honour, are refused
/// (InputError naming `command`) rather than dropped.
[[nodiscard]] Scene load_kept_formation_scene(const std::string& path, const std::string& command);

/// A CagingRun whose estimates (and, with_notes, notes) go to stderr.
[[nodiscard]] CagingRun run_announced(const Scene& scene, const CageRequest& request, bool with_notes = true);

/// The area of a 2D object: its outlines and islands less its holes.
double polygon_object_area(const Object& object);

}  // namespace caging::cli
