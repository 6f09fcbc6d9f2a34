// A cage the physics protocol cannot set up (the fingers pushed out of the
// object start beyond the tolerance) is reported untestable, with the
// reason, and the campaign goes on: never exit 2 for the whole run (issue 16:
// a real contour's fifth cage stopped `validate` at exit 2).
#include <gtest/gtest.h>

#include <string>

#include "support/scratch_cli.h"

namespace {

namespace test = caging::test;

const std::string kStar = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/star.json";

TEST(Untestable, FingersTooLargeForTheToleranceAreReportedNotFatal) {
  // Fingers of radius 2 (the star's radius is about 1): every squeezing cage's
  // pushed-out start lies beyond its bound. Exit 0, each cage untestable with
  // the distances, the summary counts them.
  const auto r = test::run("validate " + kStar + " --mode squeeze --trials 1 --seconds 0.05 --finger-radius 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("untestable: with fingers of radius 2.000000 (--finger-radius) the pushed-out start distance"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("summary: 0 cages run"), std::string::npos) << r.out;
}

TEST(Untestable, AFingerInASlitBetweenCollisionHullsIsReportedNotFatal) {
  // The YCB mustard bottle's hulls: its one cage has a finger at the apex of
  // a 0.9-degree slit where hull 1's bottom face leaves hull 0's top, so no
  // straight ray takes a sphere out of it at any radius the engines resolve.
  // Regression: `validate` stopped at exit 2 ("push_out: no free straight ray").
  const std::string mustard = std::string(CAGING_SOURCE_DIR) + "/tests/data/real/YcbMustardBottle_collision_vhacd.obj";
  const auto r = test::run("validate " + mustard + " --trials 1 --seconds 0.05");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("0     squeeze 0.00744358 untestable: untestable with fingers of radius"), std::string::npos)
      << r.out;
  // Which finger is the first depends on the union's triangulation (canonical since stop 26).
  EXPECT_NE(r.out.find(" sits where push_out: no free straight ray"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary: 0 cages run, 1 untestable"), std::string::npos) << r.out;
}

TEST(Untestable, OneCageAloneIsStillBadInputForSimulate) {
  // simulate of a single cage has nothing else to run: its reason is the error.
  const auto r = test::run("simulate " + kStar + " --cage 0 --trials 1 --seconds 0.05 --finger-radius 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pushed-out start distance"), std::string::npos) << r.err;
}

}  // namespace
