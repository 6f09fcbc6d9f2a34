#pragma once
// Small objects with hand-derived cages, shared by the suites.
#include <string>
#include <vector>

#include "caging/loaders.h"
#include "caging/object.h"

namespace caging::test {

inline Object polygon_object(std::vector<std::vector<Vec2>> polygons) {
  Object o;
  o.dimension = 2;
  o.polygons = std::move(polygons);
  o.source = "test";
  return o;
}

/// The C shape of DESIGN.md: a 4 x 4 square with a 3 x 2 notch from the right.
/// One squeezing cage, critical value sqrt(2); no stretching cage.
inline Object c_shape() {
  return polygon_object({{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}});
}

/// A canonical object from scenes/objects.
inline Object canonical(const std::string& name) {
  return load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
}

}  // namespace caging::test
