// A defective scan caged between its scan bounds, checked on the ORIGINAL
// geometry: every representative is collision-free for it, and the
// (heavy: about 20 s, a 2,600-cell roadmap)
// independent OMPL checker finds no escape below each critical value.
#include <cmath>

#include <gtest/gtest.h>

#include "caging/bounds/scan_bounds.h"
#include "caging/planners/escape.h"
#include "caging/roadmaps/two_finger.h"
#include "support/shapes_3d.h"
#include "support/winding_number.h"

namespace caging {
namespace {

namespace cp = caging::planners;

TEST(ScanBoundsEscape, DefectiveCupKeepsItsCageAndTheOriginalCannotEscape) {
  // The cup [-2.5,2.5]^2 x [0,2] with the hole [-1.5,1.5]^2 down to 1: one
  // squeezing cage (a finger on the floor, one under it: distance 1,
  // critical sqrt 2). As a soup with a hole punched and a face duplicated.
  const Object cup = test::cup(2.5, 1.5, 0, 1, 2, "cup");
  const TwoFingerCaging exact(cup);
  ASSERT_EQ(exact.result().solution_sets.size(), 1u);
  EXPECT_NEAR(exact.result().solution_sets[0].critical_value, std::sqrt(2.0), 1e-9);
  TriangleMesh soup = cup.mesh;
  soup.triangles.push_back(soup.triangles[3]);
  soup.triangles.erase(soup.triangles.begin());
  ScanBoundsOptions options;
  options.tolerance = 0.4;
  options.max_cells = 3000;
  const ScanBounds b = scan_bounds(soup, "cup soup", options);
  const TwoFingerCaging caging(b.bounds);
  const auto& sets = caging.result().solution_sets;
  ASSERT_EQ(sets.size(), 1u);
  for (const auto& set : sets) {
    SCOPED_TRACE("set " + std::to_string(set.id));
    ASSERT_EQ(set.mode, CageMode::kSqueeze);
    // Conservative: no more room than the exact cup's cage.
    EXPECT_LE(set.critical_value, std::sqrt(2.0));
    EXPECT_GT(set.critical_value, set.representative_dispersion);
    for (int f = 0; f < 2; ++f)
      EXPECT_NEAR(test::winding_number(cup.mesh, Vec3(set.representative[static_cast<std::size_t>(f)].head<3>())), 0.0,
                  1e-6);
    cp::EscapeProblem problem(cup, 2, cp::distance_dispersion(), cp::LevelMode::kSqueeze);
    cp::EscapeOptions escape;
    escape.time_limit = 2.0;
    escape.max_iterations = 100000;
    escape.seed = 5;
    const double level = 0.5 * (set.critical_value + set.representative_dispersion);
    EXPECT_NE(cp::find_escape(problem, set.representative, level, escape).status, cp::EscapeStatus::kEscaped);
  }
}

}  // namespace
}  // namespace caging
