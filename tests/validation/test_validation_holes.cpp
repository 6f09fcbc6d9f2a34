// Physics validation of hole cages (issue 16): the square ring (4 x 4 with a
// 2 x 2 hole) hangs on a finger in its hole in MuJoCo and Bullet whatever the
// finger does, and the finger stays in the hole at every step; the same
// motions from just outside the ring leave it behind; trials are determined
// by their seed; the rigid body has its hole; a hole too narrow for a finger
// is untestable; `caging validate` has a row per hole cage and engine.
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "caging/geometry/holes.h"
#include "caging/geometry/loaders.h"
#include "caging/validation/geometry.h"
#include "caging/validation/hole_cage.h"
#include "support/scratch_cli.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

using test::ci_trials;
using test::kEngines;

Object ring() { return load_object(std::string(CAGING_TEST_DATA_DIR) + "/good/ring_square.json"); }

TEST(HoleValidation, RingRigidBodyHasItsHole) {
  const Object o = ring();
  const RigidBodyModel body = make_rigid_body(o);
  EXPECT_NEAR(body.volume, 12.0 * body.thickness, 1e-9);  // 16 - 4
  EXPECT_NEAR(body.centroid.x(), 2.0, 1e-12);
  EXPECT_NEAR(body.centroid.y(), 2.0, 1e-12);
  // Jz about the centre: (4^4 - 2^4) / 6 per unit thickness.
  EXPECT_NEAR(body.inertia(2, 2), (256.0 - 16.0) / 6.0 * body.thickness, 1e-9);
  EXPECT_GE(body.pieces.size(), 4u);
  EXPECT_NEAR(signed_distance(o, Vec3(2, 2, 0)), 1.0, 1e-12);    // in the hole: outside the object
  EXPECT_NEAR(signed_distance(o, Vec3(0.5, 2, 0)), -0.5, 1e-12);  // in the wall
  EXPECT_NEAR(signed_distance(o, Vec3(-1, 2, 0)), 1.0, 1e-12);
  // Every piece lies in the solid (its centroid is not in the hole).
  for (const auto& piece : body.pieces) {
    Vec3 c = Vec3::Zero();
    for (const auto& v : piece.vertices) c += v;
    c = c / static_cast<double>(piece.vertices.size()) + body.centroid;
    EXPECT_LT(signed_distance(o, Vec3(c.x(), c.y(), 0)), 0.0);
  }
}

TEST(HoleValidation, FingerInTheHoleKeepsTheRingInBothEngines) {
  const Object o = ring();
  const HoleCage cage = hole_representative(o.nested, 0);
  ProtocolOptions within;
  within.trials = ci_trials(10);
  const HoleValidation v(o, cage, within);
  EXPECT_NEAR(v.setup().finger_radius, 0.02 * std::sqrt(8.0), 1e-12);
  EXPECT_EQ(v.setup().start.size(), 1u);
  for (const Engine e : kEngines) {
    const EngineResult r = v.run(e);
    std::printf("hole within %s: %d trials, %d escapes, %d invalid, max penetration %.3g r, %.1f trials/s\n",
                to_string(e), r.trials, r.escapes, r.invalid, r.max_penetration / v.setup().finger_radius,
                r.trials_per_second);
    EXPECT_EQ(r.trials, within.trials);
    EXPECT_EQ(r.escapes, 0) << to_string(e);
    EXPECT_EQ(r.invalid, 0) << to_string(e);
    EXPECT_GT(r.contact_fraction, 0.0) << to_string(e);  // the ring hangs on the finger
    for (const TrialResult& t : r.per_trial) {
      EXPECT_EQ(t.steps, 2000) << to_string(e) << " trial " << t.trial;
      EXPECT_LE(t.max_hole_exit, 0.0) << to_string(e) << " trial " << t.trial << " " << t.failure;
      EXPECT_TRUE(std::isfinite(t.max_hole_exit));
    }
  }
}

TEST(HoleValidation, FingerOutsideTheRingLeavesIt) {
  const Object o = ring();
  const HoleCage cage = hole_representative(o.nested, 0);
  ProtocolOptions exceeded;
  exceeded.trials = ci_trials(10);
  exceeded.exceed = true;
  const HoleValidation v(o, cage, exceeded);
  // It starts just outside the outline, 1.1 r from it.
  const double start_distance = signed_distance(o, v.setup().start[0]);
  EXPECT_GE(start_distance, v.setup().clearance - 1e-9);
  EXPECT_LT(start_distance, 2.0 * v.setup().clearance);
  for (const Engine e : kEngines) {
    const EngineResult r = v.run(e);
    std::printf("hole exceeded %s: %d trials, %d escapes, %d invalid, %.1f trials/s\n", to_string(e), r.trials,
                r.escapes, r.invalid, r.trials_per_second);
    EXPECT_EQ(r.invalid, 0) << to_string(e);
    EXPECT_GE(r.escapes, (9 * r.trials + 9) / 10) << to_string(e);
    for (const TrialResult& t : r.per_trial) EXPECT_GT(t.max_hole_exit, 0.0);  // never in the hole
  }
}

TEST(HoleValidation, SeedDeterminesTrial) {
  const Object o = ring();
  const HoleCage cage = hole_representative(o.nested, 0);
  ProtocolOptions options;
  options.trials = 1;
  options.seed = 7;
  for (const Engine e : kEngines) {
    const HoleValidation a(o, cage, options), b(o, cage, options);
    const TrialResult x = a.run_trial(e, 3);
    (void)b.run_trial(e, 0);  // another trial first: a trial depends on its seed only
    const TrialResult y = b.run_trial(e, 3);
    EXPECT_EQ(x.seed, y.seed);
    EXPECT_EQ(x.steps, y.steps);
    EXPECT_EQ(x.final_position, y.final_position) << to_string(e);
    EXPECT_EQ(x.max_hole_exit, y.max_hole_exit);
    EXPECT_EQ(x.contacts, y.contacts);
    const TrialResult z = a.run_trial(e, 4);
    EXPECT_NE(x.final_position, z.final_position);
  }
}

TEST(HoleValidation, NarrowHoleIsUntestableAndBadHoleIsRefused) {
  Object thin;
  thin.dimension = 2;
  thin.source = "thin";
  thin.polygons = {{{0, 0}, {4, 0}, {4, 4}, {0, 4}}, {{1, 2}, {3, 2}, {3, 2.004}, {1, 2.004}}};
  validate_polygons(thin);
  ASSERT_EQ(thin.nested.size(), 1u);
  const HoleCage cage = hole_representative(thin.nested, 0);
  EXPECT_THROW(HoleValidation(thin, cage, ProtocolOptions{}), UntestableCage);
  HoleCage missing = hole_representative(ring().nested, 0);
  missing.hole = 1;
  EXPECT_THROW(HoleValidation(ring(), missing, ProtocolOptions{}), std::invalid_argument);
}

TEST(HoleValidationCli, ValidateHasARowPerHoleCageAndEngine) {
  const std::string path = std::string(CAGING_TEST_DATA_DIR) + "/good/ring_square.json";
  const test::JsonRun r = test::run_json("validate " + path + " --trials 2", "validate_ring.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("ring_square.json: 0 cages and 1 hole cage; seed 1, 2 trials"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("h0    hole           inf mujoco"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("h0    hole           inf bullet"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary: 1 cages run, 0 untestable; escapes within tolerance: 0; exceeded control escaped in 1 of 1"),
            std::string::npos)
      << r.out;
  ASSERT_EQ(r.json["hole_cages"].size(), 1u);
  const auto& h = r.json["hole_cages"][0];
  EXPECT_EQ(h["hole"], 0);
  EXPECT_EQ(h["polygon"], 1);
  EXPECT_DOUBLE_EQ(h["clearance"].get<double>(), 1.0);
  for (const char* engine : {"mujoco", "bullet"}) {
    EXPECT_EQ(h["within"]["engines"][engine]["escapes"], 0) << engine;
    EXPECT_LE(h["within"]["engines"][engine]["max_hole_exit"].get<double>(), 0.0) << engine;
    EXPECT_EQ(h["exceeded"]["engines"][engine]["trials"], 2) << engine;
  }
}

}  // namespace
}  // namespace caging::validation
