// The n-finger roadmap's size, estimated before it is built (Burnside).
#include <cmath>

#include <gtest/gtest.h>

#include "caging/roadmaps/n_finger_caging.h"
#include "caging/roadmaps/roadmap_size.h"
#include "caging/roadmaps/two_finger.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

TEST(RoadmapSize, BurnsideCountsByHand) {
  // No symmetry: every tuple; 3 fingers on 10 cells with 12 facets.
  RoadmapSize s = estimate_squeeze_roadmap(10, 12, 2, 3, {});
  EXPECT_DOUBLE_EQ(s.configuration_cells, 1000.0);
  EXPECT_DOUBLE_EQ(s.intersections, 3 * 12 * 100.0);
  // Two fingers swapped: multisets of 2 cells, C (C + 1) / 2; with one facet
  // entry the swap fixes nothing, so F * C tuples pair up into F * C orbits.
  s = estimate_squeeze_roadmap(10, 12, 2, 2, {{0, 1}, {1, 0}});
  EXPECT_DOUBLE_EQ(s.configuration_cells, 55.0);
  EXPECT_DOUBLE_EQ(s.intersections, 12 * 10.0);
  // The full symmetric group on 3 fingers: multisets of size 3, C(C+2, 3).
  s = estimate_squeeze_roadmap(10, 12, 2, 3, {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}});
  EXPECT_DOUBLE_EQ(s.configuration_cells, 220.0);
  // One facet finger and a multiset of 2 cells for the others: F * C (C + 1) / 2.
  EXPECT_DOUBLE_EQ(s.intersections, 12 * 55.0);
  EXPECT_DOUBLE_EQ(s.subproblems, s.configuration_cells + s.intersections);
  EXPECT_GT(s.bytes, 0.0);
}

// Without constraints every tuple is feasible and reached: the cell count is
// exact. The subproblem count is an upper bound: the roadmap decides an
// intersection without solving it when a cell's minimizer lies in it.
TEST(RoadmapSize, ExactCellsWithoutConstraints) {
  for (const char* dispersion : {"adj2", "maxpair"}) {
    NFingerOptions options;
    options.fingers = 3;
    options.dispersion = dispersion;
    RoadmapSize estimate;
    options.before_roadmap = [&](const RoadmapSize& s) { estimate = s; };
    const NFingerCaging caging(test::canonical("convex_polygon.json"), options);
    EXPECT_EQ(estimate.configuration_cells, static_cast<double>(caging.result().stats.configuration_cells))
        << dispersion;
    EXPECT_GE(estimate.subproblems, static_cast<double>(caging.result().stats.subproblems)) << dispersion;
    EXPECT_GT(static_cast<double>(caging.result().stats.subproblems), estimate.configuration_cells) << dispersion;
  }
}

TEST(RoadmapSize, AnUpperBoundWithConstraints) {
  NFingerOptions options;
  options.fingers = 3;
  options.max_distances = {{0, 1, 1.0}};
  RoadmapSize estimate;
  options.before_roadmap = [&](const RoadmapSize& s) { estimate = s; };
  const NFingerCaging caging(test::canonical("convex_polygon.json"), options);
  EXPECT_GE(estimate.subproblems, static_cast<double>(caging.result().stats.subproblems));
  EXPECT_GE(estimate.configuration_cells, static_cast<double>(caging.result().stats.configuration_cells));
}

TEST(RoadmapSize, TheCallbackMayRefuse) {
  NFingerOptions options;
  options.fingers = 3;
  options.before_roadmap = [](const RoadmapSize&) { throw std::runtime_error("refused"); };
  EXPECT_THROW(NFingerCaging(test::canonical("convex_polygon.json"), options), std::runtime_error);
}

// Two fingers: cell pairs and facet-cell pairs (squeeze), point pairs and
// edge-point pairs (stretch), exactly what the roadmaps then count.
TEST(RoadmapSize, TwoFingerCountsAreExact) {
  const RoadmapSize both = estimate_two_finger_roadmaps(10, 12, 20, 40, true, true);
  EXPECT_DOUBLE_EQ(both.configuration_cells, 55.0 + 210.0);
  EXPECT_DOUBLE_EQ(both.subproblems, 55.0 + 120.0 + 210.0 + 800.0);
  EXPECT_DOUBLE_EQ(estimate_two_finger_roadmaps(10, 12, 20, 40, false, true).subproblems, 210.0 + 800.0);
  for (const bool squeeze : {true, false}) {
    CageOptions options;
    options.squeeze = squeeze;
    options.stretch = !squeeze;
    RoadmapSize estimate;
    options.before_roadmap = [&](const RoadmapSize& s) { estimate = s; };
    const TwoFingerCaging caging(test::canonical("maze.json"), options);
    EXPECT_DOUBLE_EQ(estimate.subproblems, static_cast<double>(caging.result().stats.subproblems));
    EXPECT_GT(estimate.bytes, 0.0);
  }
  CageOptions refuse;
  refuse.before_roadmap = [](const RoadmapSize&) { throw std::runtime_error("refused"); };
  EXPECT_THROW(TwoFingerCaging(test::canonical("maze.json"), refuse), std::runtime_error);
}

}  // namespace
}  // namespace caging
