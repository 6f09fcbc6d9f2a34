// Physics validation of kept formations (MuJoCo and Bullet): a robust cage
// (the slot box's cavity formation, thesis chapter VIII) holds while the
// fingers keep the formation within the tolerance and lets the object go
// when it is exceeded; a combined cage (the C shape's pinch, chapter VII)
// holds while the dispersion stays inside its interval; every commanded
// formation is inside the band; a seed determines a trial; bad specs are
// refused. The cages come from RobustCaging and CombinedCaging (allowed in
// tests); the validation library never sees them.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/solvers/deformation.h"
#include "caging/solvers/dispersion.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/validation/validation.h"
#include "support/test_shapes.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

using test::ci_trials;
using test::run_engines;

// The slot box of tests/apps/test_cli_robust.cpp: a cavity 3 x 1 under a
// slot 0.5 wide; the formation's two fingers at the cavity's ends.
Object slot_box() {
  return test::polygon_object({{{-2, -1}, {2, -1}, {2, 1}, {0.25, 1}, {0.25, 0.5}, {1.5, 0.5}, {1.5, -0.5},
                                {-1.5, -0.5}, {-1.5, 0.5}, {-0.25, 0.5}, {-0.25, 1}, {-2, 1}}});
}

using test::c_shape;  // the bar x in [0, 1] with two arms to x = 4

const Formation kSlotFormation{{Eigen::Vector2d(-1.4, 0.0), Eigen::Vector2d(1.4, 0.0)}};
const std::vector<Eigen::Vector2d> kPinch{Eigen::Vector2d(-0.1, 2.0), Eigen::Vector2d(1.1, 2.0)};

// The robust set of the slot box's formation (p = 2) that holds the
// formation as placed (the set of least deformation) as a CageSpec.
CageSpec robust_slot_cage() {
  RobustOptions options;
  options.formation = kSlotFormation;
  options.norm = DeformationNorm::kTwo;
  const RobustCaging robust(slot_box(), options);
  const auto& sets = robust.result().solution_sets;
  EXPECT_FALSE(sets.empty());
  const RobustSolutionSet* best = nullptr;
  for (const auto& s : sets)
    if (!best || s.min_deformation < best->min_deformation) best = &s;
  CageSpec spec;
  if (!best) return spec;
  spec.critical_value = best->tolerance;
  spec.placement = best->representative;
  spec.deformation = DeformationTolerance{kSlotFormation, DeformationNorm::kTwo, {}};
  return spec;
}

// The C shape's pinch kept by the formation dispersion (lambda 0.5) in
// [0, critical): one set, critical 0.5 (2 / 1.44 - 1) (the fingers' distance
// reaching sqrt 2).
CageSpec combined_pinch_cage() {
  CombinedOptions options;
  options.formation = kPinch;
  options.lambda = 0.5;
  options.lower = 0.0;
  const CombinedCaging combined(c_shape(), options);
  const auto& sets = combined.result().solution_sets;
  EXPECT_EQ(sets.size(), 1u);
  CageSpec spec;
  if (sets.empty()) return spec;
  spec.critical_value = sets[0].critical_value;
  spec.placement = sets[0].representative;
  DispersionInterval interval;
  interval.dispersion = std::make_shared<const QuadraticDispersion>(QuadraticDispersion::formation(kPinch, 0.5));
  interval.lower = 0.0;
  interval.formation = kPinch;
  spec.interval = interval;
  return spec;
}

TEST(KeptFormationValidation, TheRobustSlotBoxHoldsWithinTheToleranceAndNotBeyond) {
  const Object o = slot_box();
  const CageSpec spec = robust_slot_cage();
  // The hand-derived tolerance (2.8 - sqrt(4.0625)) / sqrt 2 = 0.5547, the set's a lower bound of it.
  ASSERT_GT(spec.critical_value, 0.5);
  ASSERT_LE(spec.critical_value, 0.5547);
  ProtocolOptions opt;
  opt.trials = ci_trials(4);
  const Validation within(o, spec, opt);
  const ProtocolSetup& s = within.setup();
  EXPECT_TRUE(uses_formation_protocol(spec));
  EXPECT_EQ(s.dispersion, "deformation p=2");
  EXPECT_DOUBLE_EQ(s.bound, spec.critical_value * (1 - s.margin));
  EXPECT_LT(s.start_distance, s.bound);
  EXPECT_EQ(mujoco_parse_error(within.mjcf()), "");
  for (const EngineResult& r : run_engines(within, "slot box robust within")) {
    EXPECT_EQ(r.escapes, 0) << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
    double reached = 0.0;
    for (const TrialResult& t : r.per_trial) {
      // The monitor's deformation_exact of every commanded formation: at most
      // t (1 - m); the fingers did deform (a key is ||u||_p = 40-100 % of the
      // bound, its delta_p at most that: another rigid copy may fit better).
      EXPECT_LE(t.max_dispersion, s.bound * (1 + 1e-9)) << t.trial;
      EXPECT_GT(t.max_dispersion, 0.1 * s.bound) << t.trial;
      EXPECT_LE(t.max_distance_error, 1e-9 * s.bound) << t.trial;
      reached = std::max(reached, t.max_dispersion);
    }
    EXPECT_GT(reached, 0.5 * s.bound) << to_string(r.engine);
  }
  // The control: the fingers leave the cavity on an OMPL path, then hold;
  // the object must then fall L + rho + r = 3.8 from their centroid, which
  // 2 s leave short in about half the trials, 4 s in few.
  opt.exceed = true;
  opt.seconds = 4.0;
  const Validation exceeded(o, spec, opt);
  EXPECT_DOUBLE_EQ(exceeded.setup().far_distance, spec.critical_value * opt.exceed_factor);
  EXPECT_GT(exceeded.setup().control_paths, 0);
  for (const EngineResult& r : run_engines(exceeded, "slot box robust exceeded")) {
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
    EXPECT_GE(2 * r.escapes, r.trials + 1) << to_string(r.engine);  // most trials
    // The control's paths keep the exceeded level at every waypoint.
    for (const TrialResult& t : r.per_trial) EXPECT_LE(t.max_dispersion, exceeded.setup().far_distance * (1 + 1e-9));
  }
}

// Within the band [a + m (c - a), c - m (c - a)]: no escape, no invalid
// trial, every commanded dispersion inside it and the keys most of the way
// to both ends. Exceeded (a + 1.75 (c - a) or as much higher as sphere
// fingers need, the floor a kept): escapes in most trials, every commanded
// dispersion between a and that level.
void expect_interval_holds_and_breaks(const CageSpec& spec, const std::string& what) {
  const Object o = c_shape();
  const double c = spec.critical_value, a = spec.interval->lower;
  ProtocolOptions opt;
  opt.trials = ci_trials(4);
  // Fingers of radius 0.02 (0.0066 L): a sphere finger's centre must open
  // about 2.2 r wider than a point finger to get round the bar's corners, so
  // with the default 0.02 L (0.061) the spheres need a distance of about
  // 1.58 (formation delta 0.37), beyond the exceeded level's 1.555 (delta
  // 0.34), and the control could not show an escape.
  opt.finger_radius = 0.02;
  const Validation within(o, spec, opt);
  const ProtocolSetup& s = within.setup();
  EXPECT_NEAR(s.floor, a + s.margin * (c - a), 1e-12 * c) << what;
  EXPECT_NEAR(s.bound, c - s.margin * (c - a), 1e-12 * c) << what;
  // The representative (1, 1.337) (0, 0.673) has the least dispersion a on
  // the bar's corners; pushed out by 1.1 r (and lifted) it is inside the band.
  EXPECT_GT(s.start_distance, s.floor) << what;
  EXPECT_LT(s.start_distance, s.bound) << what;
  for (const EngineResult& r : run_engines(within, what + " within")) {
    EXPECT_EQ(r.escapes, 0) << what << " " << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << what << " " << to_string(r.engine);
    double highest = -1e300, lowest = 1e300;
    for (const TrialResult& t : r.per_trial) {
      EXPECT_LE(t.max_dispersion, s.bound + 1e-9 * c) << what << " " << t.trial;
      EXPECT_GE(t.min_dispersion, s.floor - 1e-9 * c) << what << " " << t.trial;
      highest = std::max(highest, t.max_dispersion);
      lowest = std::min(lowest, t.min_dispersion);
    }
    EXPECT_GT(highest, s.start_distance + 0.5 * (s.bound - s.start_distance)) << what << " " << to_string(r.engine);
    EXPECT_LT(lowest, s.start_distance - 0.5 * (s.start_distance - s.floor)) << what << " " << to_string(r.engine);
  }
  opt.exceed = true;
  // The exceeded level a + 1.75 (c - a), raised as far as a pushed-out
  // escape path needs, at most to a + 1.5 x 1.75 (c - a); with the default
  // radius (0.061: the spheres need delta 0.37 > 0.34) the level must rise,
  // and the control still escapes (before the raise it found no path).
  for (const double radius : {0.02, 0.0}) {
    opt.finger_radius = radius;
    const std::string run = what + (radius > 0 ? " exceeded, r 0.02" : " exceeded, default radius");
    const Validation exceeded(o, spec, opt);
    const double far = exceeded.setup().far_distance;
    EXPECT_GE(far, a + opt.exceed_factor * (c - a) - 1e-12 * c) << run;
    EXPECT_LE(far, a + 1.5 * opt.exceed_factor * (c - a) + 1e-12 * c) << run;
    EXPECT_GT(exceeded.setup().control_paths, 0) << run;
    if (radius == 0.0) {
      EXPECT_GT(far, a + opt.exceed_factor * (c - a)) << run;
    }
    for (const EngineResult& r : run_engines(exceeded, run)) {
      EXPECT_EQ(r.invalid, 0) << run << " " << to_string(r.engine);
      EXPECT_GE(2 * r.escapes, r.trials + 1) << run << " " << to_string(r.engine);
      for (const TrialResult& t : r.per_trial) {
        EXPECT_GE(t.min_dispersion, a - 1e-9 * c) << run << " " << t.trial;
        EXPECT_LE(t.max_dispersion, far + 1e-9 * c) << run << " " << t.trial;
      }
    }
  }
}

TEST(KeptFormationValidation, TheCombinedPinchHoldsInsideItsInterval) {
  const CageSpec spec = combined_pinch_cage();
  ASSERT_NEAR(spec.critical_value, 0.5 * (2.0 / 1.44 - 1.0), 1e-9);
  expect_interval_holds_and_breaks(spec, "C pinch, formation dispersion");
}

// adj2 for two fingers is 2 d^2: the pinch's lower end 2 x 1.2^2 = 2.88,
// the critical value 2 x sqrt(2)^2 = 4.
TEST(KeptFormationValidation, TheAdj2PinchHoldsInsideItsInterval) {
  CombinedOptions options;
  options.dispersion = "adj2";
  options.fingers = 2;
  options.lower = 2.88;
  const CombinedCaging combined(c_shape(), options);
  const auto& sets = combined.result().solution_sets;
  ASSERT_EQ(sets.size(), 1u);
  ASSERT_NEAR(sets[0].critical_value, 4.0, 1e-9);
  CageSpec spec;
  spec.critical_value = sets[0].critical_value;
  spec.placement = sets[0].representative;
  DispersionInterval interval;
  interval.dispersion = std::make_shared<const QuadraticDispersion>(QuadraticDispersion::pair(*make_dispersion("adj2", 2)));
  interval.lower = 2.88;
  spec.interval = interval;
  expect_interval_holds_and_breaks(spec, "C pinch, adj2");
}

TEST(KeptFormationValidation, ASeedDeterminesATrial) {
  const Object o = c_shape();
  const CageSpec spec = combined_pinch_cage();
  ProtocolOptions opt;
  opt.trials = 3;
  opt.seconds = 1.0;
  for (bool exceed : {false, true}) {
    opt.exceed = exceed;
    const Validation a(o, spec, opt);
    const Validation b(o, spec, opt);
    for (Engine e : test::kEngines) {
      // Trial 2 first in b: a trial depends only on its seed.
      const TrialResult b2 = b.run_trial(e, 2), b0 = b.run_trial(e, 0);
      test::expect_same_trial(a.run_trial(e, 0), b0, "trial 0");
      test::expect_same_trial(a.run_trial(e, 2), b2, "trial 2");
      EXPECT_EQ(a.run_trial(e, 0).min_dispersion, b0.min_dispersion);
    }
  }
}

TEST(KeptFormationValidation, BadSpecsAreRefused) {
  const Object o = c_shape();
  const CageSpec good = combined_pinch_cage();
  ProtocolOptions opt;
  opt.trials = 1;
  auto refused = [&](const CageSpec& spec, const std::string& what) {
    EXPECT_THROW(Validation(o, spec, opt), std::invalid_argument) << what;
  };
  CageSpec both = good;
  both.deformation = DeformationTolerance{Formation{kPinch}, DeformationNorm::kTwo, {}};
  refused(both, "a deformation tolerance and an interval");
  CageSpec wrong_size = good;
  wrong_size.placement.push_back(Eigen::VectorXd(Eigen::Vector2d(2.0, 2.0)));
  refused(wrong_size, "three fingers for a two-finger dispersion");
  CageSpec upside_down = good;
  upside_down.interval->lower = good.critical_value;
  refused(upside_down, "a lower end at the critical value");
  CageSpec no_dispersion = good;
  no_dispersion.interval->dispersion = nullptr;
  refused(no_dispersion, "no dispersion");
  CageSpec robust;
  robust.critical_value = 0.1;
  robust.placement = {Eigen::VectorXd(Eigen::Vector2d(-0.1, 2.0)), Eigen::VectorXd(Eigen::Vector2d(1.1, 2.0))};
  robust.deformation = DeformationTolerance{Formation{{Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0)}}, DeformationNorm::kInf, {}};
  refused(robust, "a formation at one point");
  // A grasp whose own deformation from the formation exceeds t (1 - m): the
  // cage is untestable (a reason, never an error for the run).
  robust.deformation->formation = Formation{{Eigen::Vector2d(0, 0), Eigen::Vector2d(1.5, 0)}};
  try {
    const Validation v(o, robust, opt);
    ADD_FAILURE() << "not refused";
  } catch (const UntestableCage& e) {
    EXPECT_NE(std::string(e.what()).find("not inside the tolerance bound"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace caging::validation
