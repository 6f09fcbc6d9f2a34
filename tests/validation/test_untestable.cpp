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

TEST(Untestable, OneCageAloneIsStillBadInputForSimulate) {
  // simulate of a single cage has nothing else to run: its reason is the error.
  const auto r = test::run("simulate " + kStar + " --cage 0 --trials 1 --seconds 0.05 --finger-radius 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("pushed-out start distance"), std::string::npos) << r.err;
}

}  // namespace
