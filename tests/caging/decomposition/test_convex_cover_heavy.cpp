// Heavier cover-versus-partition comparisons (ctest label "heavy"): four
// fingers around the convex polyhedron, where the partition takes seconds.
#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/decomposition/convex_cover.h"
#include "support/cover_compare.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

TEST(ConvexCoverHeavy, FourFingersAroundThePolyhedron) {
  const Object o = test::canonical("convex_polyhedron.off");
  NFingerOptions options;
  options.fingers = 4;
  const test::Outcome cover = test::solve(o, options, SqueezeCells::kCover);
  EXPECT_EQ(cover.critical.size(), 6u);
  test::expect_same(cover, test::solve(o, options, SqueezeCells::kMerged), "4 fingers adj2");
}

TEST(ConvexCoverHeavy, ThreeFingersWithAMaximumDistanceAroundThePolyhedron) {
  const Object o = test::canonical("convex_polyhedron.off");
  NFingerOptions options;
  options.fingers = 3;
  options.max_distances = {{0, 1, 1.2}};
  test::expect_same(test::solve(o, options, SqueezeCells::kCover), test::solve(o, options, SqueezeCells::kMerged),
                    "3 fingers adj2 maxdist");
}

TEST(ConvexCoverHeavy, ThreeFingersNormDispersionsAroundThePolyhedron) {
  const Object o = test::canonical("convex_polyhedron.off");
  for (const char* dispersion : {"maxpair", "ring1"}) {
    NFingerOptions options;
    options.fingers = 3;
    options.dispersion = dispersion;
    test::expect_same(test::solve(o, options, SqueezeCells::kCover), test::solve(o, options, SqueezeCells::kMerged),
                      dispersion);
  }
}

}  // namespace
}  // namespace caging
