// Physics validation (MuJoCo and Bullet): the C shape's squeezing cage holds
// within tolerance and breaks when exceeded, seeds determine trials, MJCF
// parses, geometry helpers are right, a 3D cage of the culled box holds and
// its exceeded control escapes, and every cage of the star holds (the fast
// versions of test_validation_heavy). The cages to validate come from
// TwoFingerCaging (allowed in tests); the validation library itself never
// sees the roadmap.
#include <cmath>
#include <iostream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/validation/geometry.h"
#include "caging/validation/validation.h"
#include "support/test_shapes.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

using test::c_shape;
using test::cage_of;
using test::canonical;
using test::ci_trials;
using test::kEngines;
using test::run_engines;

CageSpec c_cage() {
  const Object o = c_shape();
  const TwoFingerCaging caging(o);
  CageSpec spec;
  int squeezing = 0;
  for (const auto& s : caging.result().solution_sets) {
    if (s.mode != CageMode::kSqueeze) continue;
    ++squeezing;
    spec = test::cage_spec(s);
  }
  EXPECT_EQ(squeezing, 1);
  EXPECT_NEAR(spec.critical_value, std::sqrt(2.0), 1e-9);
  return spec;
}

TEST(Validation, MazeSet0RigidFingersCrushCompliantFingersHold) {
  // Maze set 0 (c = 6.49): the cage lets the fingers drift to opposite sides
  // of the 5.4-wide block between the slot end x = 4.6 and the outer edge
  // x = 10; the formation then closing to 3.5-5 drives rigid kinematic
  // fingers into it (penetration grows ~2e-3 per step to r = 0.143: invalid).
  // Compliant fingers yield and every trial is valid and caged.
  const Object o = canonical("maze.json");
  const CageSpec spec = cage_of(o, 0);
  ProtocolOptions rigid;
  rigid.trials = 3;
  rigid.compliant = false;
  const Validation vr(o, spec, rigid);
  for (const EngineResult& r : run_engines(vr, "maze 0 rigid")) {
    EXPECT_GE(r.invalid, 2) << to_string(r.engine);
    for (const auto& t : r.per_trial)
      if (t.invalid) {
        EXPECT_NE(t.failure.find("deeper than the finger radius"), std::string::npos) << t.failure;
      }
    EXPECT_EQ(r.escapes, 0) << to_string(r.engine);
  }
  ProtocolOptions opt;
  opt.trials = ci_trials(3);
  const Validation v(o, spec, opt);
  for (const EngineResult& r : run_engines(v, "maze 0 compliant")) {
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
    EXPECT_EQ(r.escapes, 0) << to_string(r.engine);
    EXPECT_GT(r.yield_fraction, 0.0) << to_string(r.engine);  // the yield is what saves these trials
    EXPECT_LT(r.max_penetration, 0.7 * v.setup().finger_radius) << to_string(r.engine);
    for (const auto& t : r.per_trial) EXPECT_LE(t.max_distance_error, 0.0) << "the yield left the tolerance";
  }
}

TEST(Validation, EnginesApplyTheSameFriction) {
  // MuJoCo takes the larger geom friction, Bullet the product of the bodies'
  // coefficients: with 0.5 on both sides Bullet used 0.25 against MuJoCo's
  // 0.5. Read back from a real contact in each engine, 2D and 3D.
  const Validation v2(c_shape(), c_cage(), ProtocolOptions{});
  const Object box = canonical("culled.off");
  const Validation v3(box, cage_of(box, 0), ProtocolOptions{});
  for (const Validation* v : {&v2, &v3})
    for (Engine e : kEngines)
      EXPECT_NEAR(v->contact_friction(e), 0.5, 1e-6) << to_string(e) << " dimension " << v->setup().dimension;
}

TEST(Validation, StretchYieldBacksOffInsteadOfCrushing) {
  // In stretch mode the deformation closes the fingers (d_far < d_start).
  // The compliant yield took "s toward d_far" for "opening", so a finger
  // pressed into the object drove the formation deeper: snake set 23's
  // exceeded control (closing from 8.0 to 4.6) crushed all 10 trials in both
  // engines at t ~ 0.3 s (penetration > r), and set 18 within tolerance lost
  // 2 of 10 Bullet trials (trials 4 and 6) the same way.
  // (The control now follows a searched escape path, which never yields: the
  // random closing trajectory is what exercised the yield.)
  const Object o = canonical("snake.json");
  ProtocolOptions opt;
  opt.exceed = true;
  opt.control_search = false;
  const Validation control(o, cage_of(o, 23), opt);
  ASSERT_LT(control.setup().far_distance, control.setup().start_distance);
  for (Engine e : kEngines)
    for (int trial : {0, 1}) {
      const TrialResult t = control.run_trial(e, trial);
      EXPECT_FALSE(t.invalid) << to_string(e) << " trial " << trial << ": " << t.failure;
      EXPECT_GT(t.yield_steps, 0) << to_string(e);  // the yield is what keeps the trial valid
      EXPECT_LT(t.max_penetration, control.setup().finger_radius) << to_string(e);
    }
  const Validation within(o, cage_of(o, 18), ProtocolOptions{});
  for (int trial : {4, 6}) {
    const TrialResult t = within.run_trial(Engine::kBullet, trial);
    EXPECT_FALSE(t.invalid) << "set 18 trial " << trial << ": " << t.failure;
    EXPECT_FALSE(t.escaped) << "set 18 trial " << trial;
  }
}

TEST(Validation, SmallFingersGetAShorterTimestep) {
  // Snake sets 10 and 11 are thin squeezing cages (quality 1.2 % of c): the
  // automatic finger radius is 0.00105 L. At dt = 1 ms MuJoCo sank the fingers
  // deeper than r in set 10 trial 6 and set 11 trials 5 and 8 (the contact
  // sinks by about speed x 5 dt, independent of r); the timestep now shrinks
  // with r below kSmallFingerRadius L.
  const Object o = canonical("snake.json");
  for (const auto& [set, trials] : std::vector<std::pair<int, std::vector<int>>>{{10, {6}}, {11, {5, 8}}}) {
    const Validation v(o, cage_of(o, set), ProtocolOptions{});
    const auto& s = v.setup();
    ASSERT_LT(s.finger_radius, kSmallFingerRadius * s.circumradius);
    EXPECT_GE(s.finger_radius, kMinFingerRadius * s.circumradius);
    EXPECT_NEAR(s.timestep, 0.001 * s.finger_radius / (kSmallFingerRadius * s.circumradius), 1e-12);
    for (int trial : trials) {
      const TrialResult t = v.run_trial(Engine::kMuJoCo, trial);
      EXPECT_FALSE(t.invalid) << "set " << set << " trial " << trial << ": " << t.failure;
      EXPECT_FALSE(t.escaped) << "set " << set << " trial " << trial;
      EXPECT_LT(t.max_penetration, 0.8 * s.finger_radius) << "set " << set << " trial " << trial;
    }
  }
  // Fingers of the default radius keep the requested timestep.
  const Validation c(c_shape(), c_cage(), ProtocolOptions{});
  EXPECT_EQ(c.setup().timestep, 0.001);
}

TEST(Validation, ControlUsesDefaultFingersWhenTheSlackLimitsTheRadius) {
  // Gun set 22 (stretch, c = 0.9, the trigger guard): the tolerance run's
  // slack allows only r = 0.0032 L. The control used that radius too, and
  // after its escape path ended the object fell onto a held finger fast
  // enough to sink through it (MuJoCo trials 3 and 9 invalid). The control
  // does not start inside the tolerance, so it gets 0.02 L fingers.
  const Object o = canonical("gun.json");
  const CageSpec spec = cage_of(o, 22);
  const Validation within(o, spec, ProtocolOptions{});
  EXPECT_LT(within.setup().finger_radius, 0.004 * within.setup().circumradius);
  ProtocolOptions opt;
  opt.exceed = true;
  const Validation control(o, spec, opt);
  EXPECT_NEAR(control.setup().finger_radius, 0.02 * control.setup().circumradius, 1e-12);
  for (int trial : {3, 9}) {
    const TrialResult t = control.run_trial(Engine::kMuJoCo, trial);
    EXPECT_FALSE(t.invalid) << "trial " << trial << ": " << t.failure;
    EXPECT_TRUE(t.escaped) << "trial " << trial;
    EXPECT_TRUE(t.control_path) << "trial " << trial;
  }
}

TEST(Validation, ThinCageControlSearchesTheRightDistances) {
  // Snake set 10 (squeeze, quality 1.2 % of c): the control's 0.02 L fingers
  // push the start out to 4.03, beyond the bound c (1 - m') = 3.82. The path
  // search took "start beyond the bound" for a stretch and searched finger
  // distances in [6.73, 4.03]: nothing, so the control fell back to the
  // random trajectory and escaped in 0 of 10 trials per engine.
  const Object o = canonical("snake.json");
  ProtocolOptions opt;
  opt.exceed = true;
  const Validation v(o, cage_of(o, 10), opt);
  ASSERT_GT(v.setup().start_distance, v.setup().bound);
  ASSERT_GT(v.setup().far_distance, v.setup().start_distance);
  for (Engine e : kEngines) {
    const TrialResult t = v.run_trial(e, 0);
    EXPECT_TRUE(t.control_path) << to_string(e);
    EXPECT_TRUE(t.escaped) << to_string(e);
    EXPECT_FALSE(t.invalid) << to_string(e) << ": " << t.failure;
  }
}

TEST(Validation, ExternalControlPathsArePushedOutAndChecked) {
  // The C shape's cage pinches its left wall (fingers (0, 2), (1, 2)); the
  // control opens to D = 1.75 sqrt(2) = 2.47. A hand-made escape for point
  // fingers: finger 1 round the top-left corner and over the top, finger 2
  // out of the notch, then both away to the right (distances <= 1.98).
  ProtocolOptions opt;
  opt.exceed = true;
  Validation v(c_shape(), c_cage(), opt);
  const double D = v.setup().far_distance;
  ASSERT_NEAR(D, 1.75 * std::sqrt(2.0), 1e-12);
  using P = std::vector<Eigen::VectorXd>;
  auto pl = [](double x1, double y1, double x2, double y2) {
    return P{Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
  };
  const std::vector<P> good{pl(0, 2, 1, 2),         pl(-0.2, 3.0, 1.2, 2.5), pl(-0.2, 4.2, 1.2, 2.8),
                            pl(1.0, 4.2, 1.5, 2.8), pl(3.0, 4.2, 3.0, 2.5),  pl(7.0, 4.2, 7.0, 2.5)};
  // A waypoint on the boundary (y = 4, finger 1 on the top face) is pushed out to the clearance.
  std::vector<P> grazing = good;
  grazing[3] = pl(1.0, 4.0, 1.5, 2.8);
  // Finger distance 3.0 > D at a waypoint: the control would leave its own tolerance.
  std::vector<P> too_wide = good;
  too_wide[4] = pl(3.0, 5.5, 3.0, 2.5);
  // A waypoint inside the wall.
  std::vector<P> inside = good;
  inside[1] = pl(0.5, 2.0, 1.2, 2.5);
  EXPECT_EQ(v.add_control_paths({good}), 1);
  EXPECT_EQ(v.add_control_paths({grazing}), 1);
  EXPECT_EQ(v.add_control_paths({too_wide, inside}), 0);
  EXPECT_THROW((void)v.add_control_paths({{pl(0, 2, 1, 2), P{Eigen::Vector2d(1, 1)}}}), std::invalid_argument);
  // The trials follow paths (the own ones and these) and stay valid.
  for (Engine e : kEngines)
    for (int trial = 0; trial < 5; ++trial) {
      const TrialResult t = v.run_trial(e, trial);
      EXPECT_TRUE(t.control_path) << to_string(e) << " trial " << trial;
      EXPECT_FALSE(t.invalid) << to_string(e) << " trial " << trial << ": " << t.failure;
    }
  // Within tolerance there is no control to add paths to.
  Validation w(c_shape(), c_cage(), ProtocolOptions{});
  EXPECT_FALSE(w.control_path_found());
  EXPECT_EQ(w.add_control_paths({good}), 0);
}

TEST(ValidationGeometry, PushOutLeavesANarrowNotch) {
  // The saw's teeth gaps are V notches of half-angle atan(0.5 / 5): the
  // nearest point with clearance c lies on the bisector, c / sin(atan(0.1))
  // = 10.05 c from the apex (gradient steps zig-zag there and gave up).
  const Object o = canonical("saw_k6.json");
  const double c = 0.1;
  const Vec3 apex(0.15, 1.0, 0.0);
  const Vec3 p = push_out(o, apex, c, 1e-9);
  EXPECT_GE(signed_distance(o, p), c - 1e-12);
  EXPECT_NEAR((p - apex).norm(), c / std::sin(std::atan(0.1)), 0.01);
  EXPECT_NEAR(p.y(), 1.0, 0.01);
  // Sets 0 and 1 (fingers in the notches on both sides of the spine) now validate.
  for (int id : {0, 1}) {
    ProtocolOptions opt;
    opt.trials = ci_trials(2);
    const Validation v(o, cage_of(o, id), opt);
    EXPECT_LT(v.setup().start_distance, v.setup().bound);
    for (const EngineResult& r : run_engines(v, "saw_k6")) {
      EXPECT_EQ(r.escapes, 0);
      EXPECT_EQ(r.invalid, 0);
    }
  }
}

TEST(Validation, ThinCagesReducedMarginOrUntestable) {
  // Phone set 1: quality 0.00218 (0.12 % of c = 1.836): a finger must be
  // smaller than 0.00025 (5e-5 L) to start inside the tolerance; such fingers
  // sink deeper than their radius in both engines, so it is untestable.
  const Object phone = canonical("phone.json");
  const CageSpec thin = cage_of(phone, 1);
  try {
    const Validation v(phone, thin, ProtocolOptions{});
    ADD_FAILURE() << "phone set 1 should be untestable";
  } catch (const UntestableCage& e) {
    EXPECT_NE(std::string(e.what()).find("quality 0.00218"), std::string::npos) << e.what();
  }
  ProtocolOptions fixed;
  fixed.adapt_margin = false;  // margin 5 %: the bound is below the placement: plain bad input
  try {
    const Validation v(phone, thin, fixed);
    ADD_FAILURE() << "expected invalid_argument";
  } catch (const UntestableCage&) {
    ADD_FAILURE() << "not the untestable verdict without the thin-cage rule";
  } catch (const std::invalid_argument&) {
  }
  // Maze set 29: quality 0.0662 (1.4 % of c = 4.866): margin m' = q / 2c,
  // fingers of 0.0075 (0.00105 L), and the trials run.
  const Object maze = canonical("maze.json");
  const CageSpec spec = cage_of(maze, 29);
  const double quality = spec.critical_value - (spec.placement[1] - spec.placement[0]).norm();
  ProtocolOptions opt;
  opt.trials = ci_trials(2);
  const Validation v(maze, spec, opt);
  EXPECT_TRUE(v.setup().margin_reduced);
  EXPECT_NEAR(v.setup().margin, 0.5 * quality / spec.critical_value, 1e-12);
  EXPECT_NEAR(v.setup().bound, spec.critical_value - 0.5 * quality, 1e-9);
  EXPECT_GE(v.setup().finger_radius, kMinFingerRadius * v.setup().circumradius);
  for (const EngineResult& r : run_engines(v, "maze 29")) {
    EXPECT_EQ(r.escapes, 0);
    EXPECT_EQ(r.invalid, 0);
  }
  // Its control uses fingers of the default radius 0.02 L.
  opt.exceed = true;
  const Validation x(maze, spec, opt);
  EXPECT_NEAR(x.setup().finger_radius, 0.02 * x.setup().circumradius, 1e-12);
}

TEST(Validation, SeedDeterminesTrialAcrossInstancesAndOrder) {
  // A fresh validation running the trials in another order gives the same
  // results: a trial depends on its seed only, also with the compliant yield
  // (maze set 0) and in 3D (the control: SeedDeterminesTrial).
  struct Case {
    Object object;
    int set;
    bool exceed;
  };
  const std::vector<Case> cases{{canonical("maze.json"), 0, false}, {canonical("hexagon.off"), 0, false}};
  for (const auto& c : cases) {
    ProtocolOptions opt;
    opt.seconds = c.object.dimension == 3 ? 0.5 : 1.0;
    opt.exceed = c.exceed;
    const CageSpec spec = cage_of(c.object, c.set);
    const Validation a(c.object, spec, opt), b(c.object, spec, opt);
    for (Engine e : kEngines) {
      const TrialResult a1 = a.run_trial(e, 1), a0 = a.run_trial(e, 0);
      const TrialResult b0 = b.run_trial(e, 0), b1 = b.run_trial(e, 1);
      test::expect_same_trial(a0, b0, to_string(e));
      test::expect_same_trial(a1, b1, to_string(e));
      EXPECT_NE(a0.final_position, a1.final_position);
    }
  }
}

TEST(ValidationGeometry, CShapePartitionAndMass) {
  const Object o = c_shape();
  const auto pieces = convex_partition(o.polygons[0]);
  EXPECT_GE(pieces.size(), 3u);
  EXPECT_LE(pieces.size(), 6u);
  const RigidBodyModel b = make_rigid_body(o);
  const double area = 10.0;
  EXPECT_NEAR(b.volume, area * b.thickness, 1e-12);
  // Centroid of the C: (16 * (2,2) - 6 * (2.5,2)) / 10.
  EXPECT_NEAR(b.centroid.x(), (16 * 2.0 - 6 * 2.5) / 10, 1e-12);
  EXPECT_NEAR(b.centroid.y(), 2.0, 1e-12);
  EXPECT_LT(signed_distance(o, Vec3(0.5, 2, 0)), 0);
  EXPECT_NEAR(signed_distance(o, Vec3(2, 2, 0)), 1.0, 1e-12);
  const Vec3 p = push_out(o, Vec3(1, 2, 0), 0.1, 1e-9);
  EXPECT_NEAR(p.x(), 1.1, 1e-3);
  EXPECT_THROW((void)push_out(o, Vec3(0.5, 2, 0), 0.1, 1e-9), std::invalid_argument);
}

TEST(ValidationGeometry, CulledDecompositionVolume) {
  const Object o = canonical("culled.off");
  const RigidBodyModel b = make_rigid_body(o);
  EXPECT_NEAR(b.volume, 51.88, 1e-6);
  // The pieces' volumes (tetrahedra of each convex hull fan) add up to the mesh volume.
  EXPECT_GT(b.pieces.size(), 1u);
  std::cout << "culled: " << b.pieces.size() << " convex pieces\n";
  EXPECT_LT(signed_distance(o, Vec3(0, 0, 1.5)), 0.0 + 1e-12 + 10);  // inside the cavity: outside the solid
  EXPECT_GT(signed_distance(o, Vec3(0, 0, 1.5)), 0.0);
  EXPECT_LT(signed_distance(o, Vec3(3.25, 0, 1.5)), 0.0);
}

TEST(Validation, MjcfParses) {
  const Validation v(c_shape(), c_cage(), ProtocolOptions{});
  EXPECT_EQ(mujoco_parse_error(v.mjcf()), "");
  EXPECT_NE(mujoco_parse_error("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>"), "");
}

TEST(Validation, CShapeWithinToleranceHolds) {
  ProtocolOptions opt;
  opt.trials = ci_trials(20);
  const Validation v(c_shape(), c_cage(), opt);
  for (const EngineResult& r : run_engines(v, "C within")) {
    EXPECT_EQ(r.escapes, 0) << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
    EXPECT_GT(r.contact_fraction, 0.05) << to_string(r.engine);
  }
}

TEST(Validation, CShapeExceededEscapes) {
  ProtocolOptions opt;
  opt.trials = ci_trials(20);
  opt.exceed = true;
  const Validation v(c_shape(), c_cage(), opt);
  EXPECT_GT(v.setup().far_distance, 2.4);
  for (const EngineResult& r : run_engines(v, "C exceeded")) {
    EXPECT_GT(2 * r.escapes, r.trials) << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
  }
}

TEST(Validation, EnginesAgreeOnTheControl) {
  // The exceeded control on both engines: the same trials (same seeds, same
  // searched paths) should escape in both, up to a few that end near the fingers.
  ProtocolOptions opt;
  opt.trials = ci_trials(10);
  opt.exceed = true;
  const Validation v(c_shape(), c_cage(), opt);
  const EngineResult m = v.run(Engine::kMuJoCo), b = v.run(Engine::kBullet);
  int differ = 0;
  for (int i = 0; i < opt.trials; ++i) differ += m.per_trial[i].escaped != b.per_trial[i].escaped;
  std::cout << "control: trials whose verdict differs between engines: " << differ << " of " << opt.trials << "\n";
  EXPECT_LE(differ, std::max(2, opt.trials / 5));
}

TEST(Validation, RejectsBadPlacements) {
  CageSpec spec = c_cage();
  spec.placement[0] = Eigen::Vector2d(0.5, 2.0);  // inside the wall
  EXPECT_THROW(Validation(c_shape(), spec, ProtocolOptions{}), std::invalid_argument);
  spec = c_cage();
  spec.placement[1] = Eigen::Vector3d(1.0, 2.0, 0.0);  // wrong dimension
  EXPECT_THROW(Validation(c_shape(), spec, ProtocolOptions{}), std::invalid_argument);
  spec = c_cage();
  ProtocolOptions big;
  big.finger_radius = 0.3;  // the pushed-out start no longer fits below the bound
  EXPECT_THROW(Validation(c_shape(), spec, big), std::invalid_argument);
  // Regression (review): an infinite trial length passed the check and the
  // n-finger keyframe loop never ended.
  ProtocolOptions forever;
  forever.seconds = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Validation(c_shape(), spec, forever), std::invalid_argument);
}

TEST(Validation, SeedDeterminesTrial) {
  ProtocolOptions opt;
  opt.exceed = true;
  const Validation v(c_shape(), c_cage(), opt);
  for (Engine e : kEngines) {
    for (int trial : {0, 3})
      test::expect_same_trial(v.run_trial(e, trial), v.run_trial(e, trial),
                              std::string(to_string(e)) + " trial " + std::to_string(trial));
    // Different trials have different seeds and different outcomes.
    EXPECT_NE(v.run_trial(e, 0).final_position, v.run_trial(e, 1).final_position);
  }
}

TEST(Validation, CulledSqueezeCageHolds) {
  const Object o = canonical("culled.off");
  const TwoFingerCaging caging(o);
  int squeezing = 0, stretching = 0;
  for (const auto& s : caging.result().solution_sets) (s.mode == CageMode::kSqueeze ? squeezing : stretching)++;
  ASSERT_EQ(squeezing, 5);
  ASSERT_EQ(stretching, 1);
  ASSERT_EQ(caging.result().solution_sets.front().mode, CageMode::kSqueeze);
  ProtocolOptions opt;
  opt.trials = ci_trials(4);
  const Validation v(o, test::cage_spec(caging.result().solution_sets.front()), opt);
  EXPECT_EQ(mujoco_parse_error(v.mjcf()), "");
  for (const EngineResult& r : run_engines(v, "culled within")) {
    EXPECT_EQ(r.escapes, 0) << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << to_string(r.engine);
  }
}

// The fast versions of the heavy claims (test_validation_heavy runs 8 trials
// per engine, on more objects).

TEST(Validation, CulledExceededControlEscapesIn3D) {
  // Culled set 0, 2 trials per engine: within tolerance the box stays; with
  // the tolerance exceeded it escapes in both trials on both engines.
  const Object o = canonical("culled.off");
  const test::CageTally t = test::validate_cages(o, test::two_finger_cages(o, 1), ci_trials(2), "culled");
  EXPECT_EQ(t.cages, 1);
  EXPECT_EQ(t.within_escapes, 0);
  EXPECT_EQ(t.within_invalid, 0);
  EXPECT_EQ(t.exceeded_invalid, 0);
  EXPECT_EQ(t.controls_mostly_escaping, 2);  // MuJoCo and Bullet
}

TEST(Validation, EveryStarCageHolds) {
  // Every cage of the star, 2 trials per engine within tolerance and
  // exceeded: none untestable, no escape within tolerance, and the exceeded
  // control escapes in most cages (9 of 14, both engines alike).
  const Object o = canonical("star.json");
  const auto cages = test::two_finger_cages(o);
  ASSERT_EQ(cages.size(), 14u);
  const test::CageTally t = test::validate_cages(o, cages, ci_trials(2), "star");
  EXPECT_EQ(t.cages, static_cast<int>(cages.size()));
  EXPECT_EQ(t.within_escapes, 0);
  EXPECT_EQ(t.within_invalid, 0);
  EXPECT_EQ(t.exceeded_invalid, 0);
  EXPECT_GT(2 * t.controls_escaping, t.cages);
}

}  // namespace
}  // namespace caging::validation
