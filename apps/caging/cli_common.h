#pragma once
// What the subcommands share: the cage options' flags (filling the library's
// CageRequest) and loading the scene with the user told of repairs.
#include <string>

#include <CLI/CLI.hpp>

#include "caging/run/caging_run.h"

namespace caging::cli {

/// Adds OBJECT, --inner/--outer, --finger-radius, --mode, --fingers, --dispersion,
/// --constraint, --threads, --box, --decomposition, --triangulation to a subcommand.
/// disc_fingers = false leaves out --finger-radius/--arc-segments (for a
/// subcommand that has its own --finger-radius, such as simulate).
void add_cage_options(CLI::App& app, CageRequest& request, bool object_required, bool disc_fingers = true);

/// load_scene_for, with the loader's repairs (merged vertices, removed
/// zero-area faces, flipped orientation) printed as note: lines on stderr.
[[nodiscard]] Scene load_scene_noting_repairs(const CageRequest& request);

/// A CagingRun whose estimates (and, with_notes, notes) go to stderr.
[[nodiscard]] CagingRun run_announced(const Scene& scene, const CageRequest& request, bool with_notes = true);

}  // namespace caging::cli
