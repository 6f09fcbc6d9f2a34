#pragma once
// Finger placements as users write them: a --placement string or a JSON file
// of placements (the fuzz target fuzz_placements_json reads through these).
#include <string>
#include <vector>

#include "caging/geometry/placement.h"

namespace caging {

/// Parses "x1,y1,x2,y2" (2D) or with z (3D) into a placement of `fingers` fingers.
[[nodiscard]] Placement parse_placement(const std::string& text, int dimension, int fingers);

/// Reads a JSON array of placements (each a list of finger points).
[[nodiscard]] std::vector<Placement> read_placements(const std::string& path, int dimension, int fingers);

}  // namespace caging
