#pragma once
// Which polygons of a 2D file lie inside which (holes, islands in holes, and
// so on by nesting level), decided exactly once the boundaries are known to be
// pairwise disjoint.
#include <cstddef>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "caging/geometry/object.h"

namespace caging::internal {

/// The nesting of simple rings: level = how many rings enclose it; parent =
/// the ring directly around it (-1 at level 0).
struct RingNesting {
  std::vector<int> level;
  std::vector<int> parent;
  [[nodiscard]] bool any_nested() const;
};

/// Nesting of rings whose boundaries do not meet, except the pairs listed in
/// `meeting` (i < j), which are never taken as nested. With disjoint
/// boundaries one vertex decides whether a ring lies inside another (exact
/// predicate).
[[nodiscard]] RingNesting nest_rings(const std::vector<std::vector<Vec2>>& rings,
                                     const std::set<std::pair<std::size_t, std::size_t>>& meeting = {});

/// Puts validated counter-clockwise rings into `object` by level: level 0
/// into polygons, the others into nested (holes reversed to clockwise),
/// parents renumbered. `file_numbers`: ring i is the file's polygon i.
/// Returns a note describing the holes and islands (empty when there are none).
std::string assign_rings_by_level(Object& object, std::vector<std::vector<Vec2>> rings, const RingNesting& nesting,
                                  bool file_numbers);

}  // namespace caging::internal
