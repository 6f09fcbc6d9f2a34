// Physics validation of n-finger cages (MuJoCo and Bullet): 3 fingers with
// adj2 around the convex polygon and 4 fingers with maxpair around the convex
// polyhedron hold within tolerance and escape when exceeded; a seed
// determines a trial; maxdist, mindist and between constraints are kept by
// every commanded formation; bad input is refused. The cages come from
// NFingerCaging (allowed in tests); the validation library never sees it.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/n_finger_caging.h"
#include "caging/solvers/dispersion.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/validation/validation.h"
#include "support/test_shapes.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

using test::canonical;
using test::ci_trials;
using test::finger_constraint;
using test::kEngines;
using test::run_engines;


// The best (first) squeezing set of an n-finger roadmap as a CageSpec.
CageSpec n_finger_cage(const Object& o, int fingers, const std::string& dispersion, std::size_t expected_sets) {
  NFingerOptions options;
  options.fingers = fingers;
  options.dispersion = dispersion;
  const NFingerCaging caging(o, options);
  const auto& sets = caging.result().solution_sets;
  EXPECT_EQ(sets.size(), expected_sets);
  if (sets.empty()) return {};
  return test::cage_spec(sets.front(), make_dispersion(dispersion, fingers));
}

// Within tolerance: no escape, no invalid trial, every commanded dispersion
// at most the bound. Exceeded: escapes in most trials.
void expect_holds_and_breaks(const Object& o, const CageSpec& spec, int trials, const std::string& what) {
  ProtocolOptions opt;
  opt.trials = trials;
  const Validation v(o, spec, opt);
  EXPECT_TRUE(uses_formation_protocol(spec));
  EXPECT_EQ(v.setup().fingers, static_cast<int>(spec.placement.size()));
  EXPECT_EQ(mujoco_parse_error(v.mjcf()), "");
  EXPECT_LT(v.setup().start_distance, v.setup().bound);
  EXPECT_NEAR(v.setup().bound, spec.critical_value * (1 - v.setup().margin), 1e-12 * spec.critical_value);
  EXPECT_NEAR(v.setup().escape_radius,
              v.setup().circumradius + v.setup().formation_radius + v.setup().finger_radius, 1e-12);
  for (const EngineResult& r : run_engines(v, what)) {
    EXPECT_EQ(r.escapes, 0) << what << " " << to_string(r.engine);
    EXPECT_EQ(r.invalid, 0) << what << " " << to_string(r.engine);
    EXPECT_LT(r.max_penetration, v.setup().finger_radius) << what;
    for (const auto& t : r.per_trial) {
      EXPECT_LE(t.max_dispersion, v.setup().bound * (1 + 1e-9)) << what;
      // The keys open the formation most of the way to the bound.
      EXPECT_GT(t.max_dispersion, v.setup().start_distance + 0.3 * (v.setup().bound - v.setup().start_distance))
          << what;
    }
  }
  opt.exceed = true;
  const Validation x(o, spec, opt);
  EXPECT_GT(x.setup().control_paths, 0) << what;  // OMPL found escape paths at c x 1.75
  for (const EngineResult& r : run_engines(x, what)) {
    EXPECT_EQ(r.invalid, 0) << what << " " << to_string(r.engine);
    // Escapes (3D: the object must fall 2.5 away from the held fingers in
    // the rest of the trial; MuJoCo 8 / 8, Bullet 6 / 8 over 8 trials).
    EXPECT_GE(r.escapes, 1) << what << " " << to_string(r.engine);
    for (const auto& t : r.per_trial) EXPECT_TRUE(t.control_path);
  }
}

// The best cage of a canonical object (of `sets`): its critical value, then
// expect_holds_and_breaks.
struct BestCage {
  const char* object;
  int fingers;
  const char* dispersion;
  std::size_t sets;
  double critical_value, tolerance;
  int trials;
};

void expect_best_cage_holds_and_breaks(const BestCage& c) {
  const Object o = canonical(c.object);
  const CageSpec spec = n_finger_cage(o, c.fingers, c.dispersion, c.sets);
  ASSERT_EQ(spec.placement.size(), static_cast<std::size_t>(c.fingers));
  EXPECT_NEAR(spec.critical_value, c.critical_value, c.tolerance);
  expect_holds_and_breaks(o, spec, ci_trials(c.trials), std::string(c.object) + " " + c.dispersion);
}

TEST(NFingerValidation, ThreeFingersAdj2AroundTheConvexPolygon) {
  expect_best_cage_holds_and_breaks({"convex_polygon.json", 3, "adj2", 2, 48.7455, 1e-3, 4});
}

TEST(NFingerValidation, FourFingersMaxpairAroundTheConvexPolyhedron) {
  expect_best_cage_holds_and_breaks({"convex_polyhedron.off", 4, "maxpair", 1, 1.20447, 1e-4, 3});
}

TEST(NFingerValidation, ASeedDeterminesATrial) {
  const Object o = canonical("convex_polygon.json");
  const CageSpec spec = n_finger_cage(o, 3, "adj2", 2);
  for (bool exceed : {false, true}) {
    ProtocolOptions opt;
    opt.trials = 2;
    opt.exceed = exceed;
    const Validation v1(o, spec, opt), v2(o, spec, opt);
    for (Engine e : kEngines) {
      const TrialResult a = v1.run_trial(e, 1), b = v2.run_trial(e, 1);
      test::expect_same_trial(a, b, to_string(e));
      // Another trial of the same validation is another trial.
      EXPECT_NE(v1.run_trial(e, 0).final_position, a.final_position);
    }
  }
}

TEST(NFingerValidation, ConstraintsAreKeptByEveryFormation) {
  // The polygon's adj2 cage with extra constraints (they only restrict the
  // fingers, so the set still cages): |x1 - x2| at most 0.1 % above its
  // start value and |x2 - x3| at least 2 % below its placement value: the
  // keys, which open the formation toward the bound (about 0.5 % in
  // scale here), run into the maxdist.
  const Object o = canonical("convex_polygon.json");
  CageSpec spec = n_finger_cage(o, 3, "adj2", 2);
  ProtocolOptions opt;
  opt.trials = ci_trials(3);
  const Validation plain(o, spec, opt);
  const double d01 = (plain.setup().start[1] - plain.setup().start[0]).norm();
  const double d12 = (spec.placement[2] - spec.placement[1]).norm();
  spec.constraints = {finger_constraint(FingerConstraint::Kind::kMaxDist, 0, 1, 1.001 * d01),
                      finger_constraint(FingerConstraint::Kind::kMinDist, 1, 2, 0.98 * d12)};
  const Validation v(o, spec, opt);
  const double L = v.setup().circumradius;
  for (const EngineResult& r : run_engines(v, "polygon adj2 maxdist+mindist")) {
    EXPECT_EQ(r.escapes, 0);
    EXPECT_EQ(r.invalid, 0);
    double worst_max = -std::numeric_limits<double>::infinity(), worst_min = worst_max;
    for (const auto& t : r.per_trial) {
      ASSERT_EQ(t.max_constraint_violation.size(), 2u);
      worst_max = std::max(worst_max, t.max_constraint_violation[0]);
      worst_min = std::max(worst_min, t.max_constraint_violation[1]);
    }
    // Never violated, and the maxdist was reached (within 1e-4 of it).
    EXPECT_LE(worst_max, 1e-9 * L) << to_string(r.engine);
    EXPECT_GT(worst_max, -1e-4 * d01) << to_string(r.engine);
    EXPECT_LE(worst_min, 1e-9 * L) << to_string(r.engine);
  }
  // A between constraint: finger 3 halfway between 1 and 2 (a placement that
  // keeps it). The control then uses the random trajectory opened to the
  // exceeded level (the OMPL problem cannot state it).
  CageSpec between = spec;
  between.constraints = {finger_constraint(FingerConstraint::Kind::kBetween, 0, 1, 0.0, 2)};
  between.constraints[0].ratio = 0.5;
  // Not a cage (three collinear fingers beside the polygon, which lies in
  // [-0.8, 4.5] x [-0.5, 4.2]): only the checks matter.
  between.placement = {Eigen::Vector2d(-2.0, 0.0), Eigen::Vector2d(-2.0, 4.0), Eigen::Vector2d(-2.0, 2.0)};
  between.critical_value = 2.0 * between.dispersion->value([&] {
    Eigen::MatrixXd m(2, 3);
    for (int f = 0; f < 3; ++f) m.col(f) = between.placement[static_cast<std::size_t>(f)];
    return m;
  }());
  opt.trials = 2;
  opt.exceed = true;
  const Validation b(o, between, opt);
  EXPECT_EQ(b.setup().control_paths, 0);
  const EngineResult r = b.run(Engine::kBullet);
  for (const auto& t : r.per_trial) {
    EXPECT_FALSE(t.control_path);
    ASSERT_EQ(t.max_constraint_violation.size(), 1u);
    EXPECT_LE(t.max_constraint_violation[0], 1e-9 * L);
  }
}

TEST(NFingerValidation, BadInputIsRefused) {
  const Object o = canonical("convex_polygon.json");
  const CageSpec spec = n_finger_cage(o, 3, "adj2", 2);
  ProtocolOptions opt;
  opt.trials = 1;
  auto message = [&](const CageSpec& s) {
    try {
      const Validation v(o, s, opt);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CageSpec two = spec;
  two.placement.pop_back();
  EXPECT_EQ(message(two), "validation: the placement has 2 fingers, the dispersion adj2 is for 3");
  CageSpec inside = spec;
  inside.placement[1] = Eigen::Vector2d(2.0, 2.0);  // the polygon's interior
  EXPECT_NE(message(inside).find("validation: finger 2"), std::string::npos) << message(inside);
  CageSpec stretch = spec;
  stretch.mode = Mode::kStretch;
  EXPECT_EQ(message(stretch), "validation: the n-finger protocol (a dispersion or constraints) is for squeezing only");
  CageSpec violated = spec;
  violated.constraints = {finger_constraint(FingerConstraint::Kind::kMaxDist, 0, 1, 0.1)};
  EXPECT_NE(message(violated).find("validation: the placement violates the constraint"), std::string::npos)
      << message(violated);
  CageSpec loose = spec;
  loose.critical_value = 0.5 * spec.critical_value;  // the placement is beyond the bound
  EXPECT_NE(message(loose).find("is not inside the tolerance bound"), std::string::npos) << message(loose);
}

}  // namespace
}  // namespace caging::validation
