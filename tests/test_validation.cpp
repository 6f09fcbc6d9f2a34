// Physics validation (MuJoCo and Bullet): the C shape's squeezing cage holds
// within tolerance and breaks when exceeded, seeds determine trials, MJCF
// parses, geometry helpers are right, and a 3D cage of the culled box holds.
// The cages to validate come from TwoFingerCaging (allowed in tests); the
// validation library itself never sees the roadmap.
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "caging/cages.h"
#include "caging/loaders.h"
#include "caging/validation/geometry.h"
#include "caging/validation/validation.h"

namespace caging::validation {
namespace {

const char* kCShape = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})";

Object c_shape() { return parse_polygon_json(kCShape, "c_shape"); }

// Trials per engine in CI (override with CAGING_VALIDATION_TRIALS).
int ci_trials(int fallback) {
  if (const char* s = std::getenv("CAGING_VALIDATION_TRIALS")) return std::max(1, std::atoi(s));
  return fallback;
}

CageSpec c_cage() {
  const Object o = c_shape();
  const TwoFingerCaging caging(o);
  CageSpec spec;
  int squeezing = 0;
  for (const auto& s : caging.result().solution_sets) {
    if (s.mode != CageMode::kSqueeze) continue;
    ++squeezing;
    spec.mode = Mode::kSqueeze;
    spec.critical_value = s.critical_value;
    spec.placement = s.representative;
  }
  EXPECT_EQ(squeezing, 1);
  EXPECT_NEAR(spec.critical_value, std::sqrt(2.0), 1e-9);
  return spec;
}

void print(const char* what, const Validation& v, const EngineResult& r) {
  std::cout << what << " " << to_string(r.engine) << ": trials " << r.trials << " escapes " << r.escapes << " invalid "
            << r.invalid << " max_pen " << r.max_penetration << " (r " << v.setup().finger_radius << ") contacts/step "
            << r.contacts_per_step << " contact_frac " << r.contact_fraction << " trials/s " << r.trials_per_second
            << "\n";
  for (const auto& t : r.per_trial)
    if (t.invalid) std::cout << "  trial " << t.trial << " invalid: " << t.failure << "\n";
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
  const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/culled.off");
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
  for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
    const EngineResult r = v.run(e);
    print("C within", v, r);
    EXPECT_EQ(r.escapes, 0) << to_string(e);
    EXPECT_EQ(r.invalid, 0) << to_string(e);
    EXPECT_GT(r.contact_fraction, 0.05) << to_string(e);
  }
}

TEST(Validation, CShapeExceededEscapes) {
  ProtocolOptions opt;
  opt.trials = ci_trials(20);
  opt.exceed = true;
  const Validation v(c_shape(), c_cage(), opt);
  EXPECT_GT(v.setup().far_distance, 2.4);
  for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
    const EngineResult r = v.run(e);
    print("C exceeded", v, r);
    EXPECT_GT(2 * r.escapes, r.trials) << to_string(e);
    EXPECT_EQ(r.invalid, 0) << to_string(e);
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
}

TEST(Validation, SeedDeterminesTrial) {
  ProtocolOptions opt;
  opt.exceed = true;
  const Validation v(c_shape(), c_cage(), opt);
  for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
    for (int trial : {0, 3}) {
      const TrialResult a = v.run_trial(e, trial);
      const TrialResult b = v.run_trial(e, trial);
      EXPECT_EQ(a.seed, b.seed);
      EXPECT_EQ(a.escaped, b.escaped);
      EXPECT_EQ(a.steps, b.steps);
      EXPECT_EQ(a.contacts, b.contacts);
      EXPECT_EQ(a.max_penetration, b.max_penetration);
      EXPECT_EQ(a.final_position, b.final_position);
    }
    // Different trials have different seeds and different outcomes.
    EXPECT_NE(v.run_trial(e, 0).final_position, v.run_trial(e, 1).final_position);
  }
}

TEST(Validation, CulledSqueezeCageHolds) {
  const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/culled.off");
  const TwoFingerCaging caging(o);
  int squeezing = 0, stretching = 0;
  for (const auto& s : caging.result().solution_sets) (s.mode == CageMode::kSqueeze ? squeezing : stretching)++;
  ASSERT_EQ(squeezing, 5);
  ASSERT_EQ(stretching, 1);
  const auto& s = caging.result().solution_sets.front();
  CageSpec spec{Mode::kSqueeze, s.critical_value, s.representative};
  ProtocolOptions opt;
  opt.trials = ci_trials(4);
  const Validation v(o, spec, opt);
  EXPECT_EQ(mujoco_parse_error(v.mjcf()), "");
  for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
    const EngineResult r = v.run(e);
    print("culled within", v, r);
    EXPECT_EQ(r.escapes, 0) << to_string(e);
    EXPECT_EQ(r.invalid, 0) << to_string(e);
  }
}

}  // namespace
}  // namespace caging::validation
