// Heavier cover-versus-partition comparisons (ctest label "heavy"): four
// fingers around the convex polyhedron, where the partition takes seconds,
// and the non-smooth dispersions and a tighter maximum distance around the
// tetrahedron (seconds each on the partition). Three fingers cage no convex
// polyhedron, so every case here has four. The fast versions are in
// test_convex_cover.cpp.
#include <cstddef>
#include <utility>

#include <gtest/gtest.h>

#include "support/cover_cases.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

TEST(ConvexCoverHeavy, FourFingersAroundThePolyhedron) {
  NFingerOptions options;
  options.fingers = 4;
  EXPECT_EQ(test::expect_same_cages(test::canonical("convex_polyhedron.off"), options, "4 fingers adj2").critical.size(),
            6u);
}

TEST(ConvexCoverHeavy, FourFingersWithAMaximumDistanceAroundTheTetrahedron) {
  NFingerOptions options;
  options.fingers = 4;
  options.max_distances = {{0, 2, 1.2}};
  EXPECT_EQ(test::expect_same_cages(test::tetrahedron(), options, "4 fingers adj2 maxdist").critical.size(), 6u);
}

TEST(ConvexCoverHeavy, FourFingersNormDispersionsAroundTheTetrahedron) {
  // One cage for maxpair (every pair counts: the ring order does not), three for the ring dispersions.
  const std::pair<const char*, std::size_t> cases[] = {{"maxpair", 1}, {"ring1", 3}, {"adjmax", 3}};
  for (const auto& [dispersion, sets] : cases) {
    NFingerOptions options;
    options.fingers = 4;
    options.dispersion = dispersion;
    EXPECT_EQ(test::expect_same_cages(test::tetrahedron(), options, dispersion).critical.size(), sets) << dispersion;
  }
}

}  // namespace
}  // namespace caging
