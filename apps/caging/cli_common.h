#pragma once
#include <string>

#include <CLI/CLI.hpp>

#include "caging/cages.h"
#include "caging/n_finger_caging.h"
#include "caging/scene.h"

namespace caging::cli {

/// Options shared by the subcommands that build cages.
struct CageCommandOptions {
  std::string object;       ///< OBJECT argument; empty = the embedded default object
  std::string mode;         ///< squeeze | stretch | both (empty: the scene's, else both)
  int fingers = 0;          ///< 0: the scene's
  int ghost_fingers = -1;   ///< --ghost-fingers; -1: the scene's
  std::string dispersion;   ///< empty: the scene's
  double box = 4.0;         ///< box half-width in object radii
  bool triangulation = false;  ///< --triangulation: the same as --decomposition triangulation
  std::string decomposition = "auto";  ///< auto | cover | merged | triangulation
  std::vector<std::string> constraints;  ///< --constraint specs, appended to the scene's
  int threads = 1;
  /// n-finger runs whose roadmap would need more convex subproblems are refused.
  double max_subproblems = 5e7;
  std::string inner;                 ///< --inner FILE (shape bounds, with --outer; instead of OBJECT)
  std::string outer;                 ///< --outer FILE
  double finger_radius = 0.0;        ///< --finger-radius R (when given; else the scene's)
  bool finger_radius_given = false;
  int arc_segments = 16;             ///< --arc-segments: sides of the polygons standing for the disc
  int sphere_subdivisions = 0;       ///< --sphere-subdivisions: geodesic polyhedra standing for a 3D ball
  bool object_required = false;      ///< OBJECT (or --inner/--outer) must be given
};

/// The caging computation a scene asks for: the two-finger roadmaps (distance,
/// both modes) or the n-finger squeezing roadmap (any other dispersion or
/// finger count, or with constraints).
class CagingRun {
 public:
  CagingRun(const Scene& scene, const CageCommandOptions& options);
  [[nodiscard]] const CageResult& result() const;
  /// Squeeze and stretch answers; stretch is never caged for the n-finger roadmap.
  [[nodiscard]] TwoFingerCaging::QueryAnswer query(const Placement& placement) const;
  /// Lines to tell the user (for example that stretching was not computed).
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }

 private:
  std::unique_ptr<TwoFingerCaging> two_;
  std::unique_ptr<NFingerCaging> many_;
  std::vector<std::string> notes_;
};

/// Adds OBJECT, --inner/--outer, --finger-radius, --mode, --fingers, --dispersion,
/// --constraint, --threads, --box, --decomposition, --triangulation to a subcommand.
/// disc_fingers = false leaves out --finger-radius/--arc-segments (for a
/// subcommand that has its own --finger-radius, such as simulate).
void add_cage_options(CLI::App& app, CageCommandOptions& options, bool object_required, bool disc_fingers = true);

/// Loads the scene (or the embedded default object, or the --inner/--outer
/// bounds) and applies the command-line overrides; a finger radius > 0 grows
/// the object into polygonal bounds (grow_by_disc) or, for a 3D mesh,
/// polyhedral ones (grow_by_sphere).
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
