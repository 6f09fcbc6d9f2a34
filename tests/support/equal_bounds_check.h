#pragma once
// Shape bounds with P- = P+ = the object must give exactly the object's
// result: the same JSON, the same cells, and the same query answers at every
// representative (2D and 3D tests share this).
#include <cstddef>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/io/result_json.h"
#include "caging/geometry/shape_bounds.h"

namespace caging::test {

/// Checks the equal-bounds run against the exact one; returns the number of solution sets.
inline std::size_t expect_equal_bounds_match_exact(const Object& o) {
  auto json_of = [](const CageResult& r) { return dump_json(cages_to_json(r, "x", false)); };
  const TwoFingerCaging exact(o);
  const TwoFingerCaging bounded(ShapeBounds{o, o});
  EXPECT_EQ(json_of(exact.result()), json_of(bounded.result())) << o.source;
  EXPECT_EQ(exact.result().stats.workspace_cells, bounded.result().stats.workspace_cells) << o.source;
  EXPECT_EQ(exact.result().stats.workspace_cells_fine, bounded.result().stats.workspace_cells_fine) << o.source;
  for (const auto& set : exact.result().solution_sets) {
    const auto a = exact.query(set.representative);
    const auto b = bounded.query(set.representative);
    EXPECT_TRUE(b.inner.has_value()) << o.source;
    if (!b.inner) continue;
    EXPECT_TRUE(b.inner->fingers_in_outer.empty());
    EXPECT_EQ(a.squeeze.caged, b.squeeze.caged);
    EXPECT_EQ(a.stretch.caged, b.stretch.caged);
    EXPECT_EQ(a.squeeze.solution_set, b.squeeze.solution_set);
    EXPECT_EQ(a.stretch.solution_set, b.stretch.solution_set);
    EXPECT_EQ(a.squeeze.caged, b.inner->squeeze.caged);
  }
  return exact.result().solution_sets.size();
}

}  // namespace caging::test
