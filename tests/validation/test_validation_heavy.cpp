// The physics protocol on canonical objects, smaller than the 200-trial runs
// of `caging validate` (label heavy): every cage of star, saw_k3 and the
// hexagon, and culled sets 0-1, within tolerance and exceeded, both engines.
// Zero escapes and zero invalid trials within tolerance, the exceeded control
// escapes in most cages, and the culled box's control follows a searched path
// out. Trials per engine: CAGING_VALIDATION_TRIALS (default 8). The fast
// suite runs the star and the culled box with fewer trials (test_validation).
#include <string>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/validation/validation.h"
#include "support/test_shapes.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

using test::canonical;
using test::CageTally;

CageTally validate_object(const std::string& name, std::size_t max_sets = SIZE_MAX) {
  const Object o = canonical(name);
  return test::validate_cages(o, test::two_finger_cages(o, max_sets), test::ci_trials(8), name);
}

TEST(ValidationHeavy, CanonicalObjects) {
  CageTally t;
  t += validate_object("star.json");
  t += validate_object("saw_k3.json");
  t += validate_object("hexagon.off");
  t += validate_object("culled.off", 2);
  EXPECT_EQ(t.cages, 14 + 4 + 1 + 2);
  EXPECT_EQ(t.within_escapes, 0);
  EXPECT_EQ(t.differ_within, 0);
  EXPECT_GT(2 * t.controls_escaping, t.cages);
}

TEST(ValidationHeavy, CulledControlFollowsASearchedPathOut) {
  // The culled box's squeezing cage: fingers straddle a 0.5-thick wall; the
  // escape goes along the wall and around the rim of the top hole (distance
  // sqrt(0.5) = c). The control (fingers up to 1.75 c) searches that path once
  // per validation (translation and rotation moves of the formation) and the
  // object leaves.
  const Object o = canonical("culled.off");
  ProtocolOptions opt;
  opt.trials = test::ci_trials(8);
  opt.exceed = true;
  const Validation v(o, test::cage_of(o, 0), opt);
  for (const EngineResult& r : test::run_engines(v, "culled 0 exceeded")) {
    int followed = 0;
    for (const auto& t : r.per_trial) followed += t.control_path;
    EXPECT_EQ(followed, r.trials) << to_string(r.engine);
    EXPECT_GT(2 * r.escapes, r.trials) << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
  }
}

}  // namespace
}  // namespace caging::validation
