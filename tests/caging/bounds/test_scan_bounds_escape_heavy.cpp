// A defective scan caged between its scan bounds, checked on the ORIGINAL
// geometry: every representative is collision-free for it, and the
// (heavy: about 20 s, a 2,600-cell roadmap; the round cup about 6 s)
// independent OMPL checker finds no escape below each critical value.
#include <cmath>

#include <gtest/gtest.h>

#include "caging/bounds/round_cup.h"
#include "caging/bounds/scan_bounds.h"
#include "caging/planners/escape.h"
#include "caging/roadmaps/two_finger.h"
#include "support/shapes_3d.h"
#include "support/winding_number.h"

namespace caging {
namespace {

namespace cp = caging::planners;

// The OMPL checker's answer for two squeezing fingers from `start` kept
// below `level` around the original object (seeded: deterministic).
cp::EscapeStatus squeeze_escape(const Object& object, const cp::Placement& start, double level, double seconds) {
  cp::EscapeProblem problem(object, 2, cp::distance_dispersion(), cp::LevelMode::kSqueeze);
  cp::EscapeOptions escape;
  escape.time_limit = seconds;
  escape.max_iterations = 100000;
  escape.seed = 5;
  return cp::find_escape(problem, start, level, escape).status;
}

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
  options.inner = ScanInner::kVoxels;  // the staircase inner bound (the wrapped one: the round cup below)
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
    const double level = 0.5 * (set.critical_value + set.representative_dispersion);
    EXPECT_NE(squeeze_escape(cup, set.representative, level, 2.0), cp::EscapeStatus::kEscaped);
  }
}

TEST(ScanBoundsEscape, DefectiveRoundCupBetweenWrappedBoundsTheOriginalCannotEscape) {
  // The round cup's floor cage (critical value 1.965 to 1.98, round_cup.h)
  // between the wrapped scan bounds of a defective soup of it: no escape of
  // the original below the bounded critical value, and one just above the
  // exact one (the cage is the cup's: tightness).
  const Object cup = test::round_cup();
  ScanBoundsOptions options;
  options.tolerance = 0.6;
  options.max_cells = 1500;
  const ScanBounds b = scan_bounds(test::defective(cup.mesh), "cup soup", options);
  ASSERT_EQ(b.inner_construction, "alpha wrap of the eroded inside");
  CageOptions cage;
  cage.stretch = false;
  const TwoFingerCaging caging(b.bounds, cage);
  const auto& sets = caging.result().solution_sets;
  ASSERT_EQ(sets.size(), 1u);
  const auto& set = sets[0];
  const double below = 0.5 * (set.critical_value + set.representative_dispersion);
  EXPECT_NE(squeeze_escape(cup, set.representative, below, 2.0), cp::EscapeStatus::kEscaped);
  EXPECT_EQ(squeeze_escape(cup, set.representative, 1.98 * 1.1, 10.0), cp::EscapeStatus::kEscaped);
}

}  // namespace
}  // namespace caging
