#pragma once
#include <string>

#include <CLI/CLI.hpp>

#include "caging/cages.h"
#include "caging/scene.h"

namespace caging::cli {

/// Options shared by the subcommands that build cages.
struct CageCommandOptions {
  std::string object;       ///< OBJECT argument; empty = the embedded default object
  std::string mode;         ///< squeeze | stretch | both (empty: the scene's, else both)
  int fingers = 0;          ///< 0: the scene's
  std::string dispersion;   ///< empty: the scene's
  double box = 4.0;         ///< box half-width in object radii
  bool triangulation = false;
};

/// Adds OBJECT, --mode, --fingers, --dispersion, --box, --triangulation to a subcommand.
void add_cage_options(CLI::App& app, CageCommandOptions& options, bool object_required);

/// Loads the scene (or the embedded default object) and applies the command-line overrides.
[[nodiscard]] Scene load_scene_for(const CageCommandOptions& options);

/// CageOptions for the scene and overrides.
[[nodiscard]] CageOptions cage_options_for(const CageCommandOptions& options, const Scene& scene);

/// Parses "x1,y1,x2,y2" (2D) or with z (3D) into a placement of `fingers` fingers.
[[nodiscard]] Placement parse_placement(const std::string& text, int dimension, int fingers);

/// Reads a JSON array of placements (each a list of finger points).
[[nodiscard]] std::vector<Placement> read_placements(const std::string& path, int dimension, int fingers);

/// The readable table of solution sets.
[[nodiscard]] std::string format_cage_table(const Scene& scene, const CageResult& result);

}  // namespace caging::cli
