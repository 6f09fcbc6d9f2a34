// Robust caging in 3D about a fixed axis: invariances of the closed slot
// prism's tolerance (rigid motions with the axis, scaling, relabelling) and
// determinism across runs and threads. Several 3D roadmaps: label heavy.
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "caging/geometry/loaders.h"
#include "caging/io/robust_json.h"
#include "caging/roadmaps/robust_caging.h"
#include "support/robust_3d_shapes.h"

namespace caging {
namespace {

using V3 = Eigen::Vector3d;
using test::placement_3d;
using test::prism_options;
using test::slot_prism;

double base_tolerance(DeformationNorm norm, int m) {
  const RobustCaging rc(slot_prism(true), prism_options(norm, m));
  return rc.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(1.4, 0.0, 0.0)})).tolerance;
}

Object moved(const Object& o, const std::function<V3(const V3&)>& f) {
  Object m = o;
  for (auto& v : m.mesh.vertices) v = f(v);
  return m;
}

// The axis z taken to x by the cyclic permutation P (x -> y -> z -> x),
// then a turn about the new axis and a shift. P maps the frame (u, v) = (x,
// y) of z onto the frame (y, z) of x, and turns about the axis commute with
// the formation's, so the rotation pieces land on the same rotations: the
// relaxed bottleneck, hence the tolerance, is unchanged (up to the
// subproblems' tolerance; the decomposition differs).
TEST(RobustCaging3dHeavy, RigidMotionWithTheAxisKeepsTheTolerance) {
  const int m = 8;
  const double base = base_tolerance(DeformationNorm::kTwo, m);
  Eigen::Matrix3d P;
  P << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, V3::UnitX()).toRotationMatrix() * P;
  const V3 shift(3.0, -2.0, 0.5);
  auto f = [&](const V3& p) { return V3(Q * p + shift); };
  RobustOptions o = prism_options(DeformationNorm::kTwo, m, 0.0, Q * V3::UnitZ());
  for (auto& p : o.formation_3d.points) p = f(p);
  const RobustCaging rc(moved(slot_prism(true), f), o);
  const RobustAnswer a = rc.query(placement_3d({f(V3(-1.4, 0.0, 0.0)), f(V3(1.4, 0.0, 0.0))}));
  EXPECT_NEAR(a.tolerance, base, 1e-6);
  EXPECT_TRUE(a.caged);
}

TEST(RobustCaging3dHeavy, ToleranceScalesWithTheObject) {
  const int m = 8;
  const double base = base_tolerance(DeformationNorm::kInf, m), s = 2.5;
  auto f = [&](const V3& p) { return V3(s * p); };
  RobustOptions o = prism_options(DeformationNorm::kInf, m);
  for (auto& p : o.formation_3d.points) p = f(p);
  const RobustCaging rc(moved(slot_prism(true), f), o);
  EXPECT_NEAR(rc.query(placement_3d({f(V3(-1.4, 0.0, 0.0)), f(V3(1.4, 0.0, 0.0))})).tolerance, s * base, 1e-6 * s);
}

TEST(RobustCaging3dHeavy, RelabellingFingersLeavesTheToleranceUnchanged) {
  RobustOptions o = prism_options(DeformationNorm::kOne, 8);
  const RobustCaging a(slot_prism(true), o);
  std::swap(o.formation_3d.points[0], o.formation_3d.points[1]);
  const RobustCaging b(slot_prism(true), o);
  const double ta = a.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(1.4, 0.0, 0.0)})).tolerance;
  const double tb = b.query(placement_3d({V3(1.4, 0.0, 0.0), V3(-1.4, 0.0, 0.0)})).tolerance;
  EXPECT_NEAR(ta, tb, 1e-8);
  EXPECT_GT(ta, 0.3);
  ASSERT_EQ(a.result().solution_sets.size(), b.result().solution_sets.size());
  for (std::size_t k = 0; k < a.result().solution_sets.size(); ++k)
    EXPECT_NEAR(a.result().solution_sets[k].tolerance, b.result().solution_sets[k].tolerance, 1e-8);
}

// As in 2D: more pieces, a tolerance that never drops, below the truth
// (L - D) / 2 and above the chord bound (L cos(pi / m) - D) / 2.
TEST(RobustCaging3dHeavy, ToleranceRisesWithMTowardsTheTruth) {
  const double D = std::sqrt(4.0625), truth = (test::kL - D) / 2.0;
  double previous = 0.0;
  for (int m : {8, 16, 32}) {
    const double tol = base_tolerance(DeformationNorm::kInf, m);
    std::printf("closed slot prism, p = inf, m = %d: tolerance %.6f (truth %.6f)\n", m, tol, truth);
    EXPECT_GE(tol, previous - 1e-8) << m;
    EXPECT_LE(tol, truth + 1e-9) << m;
    EXPECT_GE(tol, (test::kL * std::cos(std::numbers::pi / m) - D) / 2.0 - 1e-6) << m;
    previous = tol;
  }
}

TEST(RobustCaging3dHeavy, JsonIsByteIdenticalAcrossRunsAndThreads) {
  RobustOptions o = prism_options(DeformationNorm::kInf, 8);
  const std::string one = robust_to_json(RobustCaging(slot_prism(true), o).result(), "prism", false).dump();
  const std::string again = robust_to_json(RobustCaging(slot_prism(true), o).result(), "prism", false).dump();
  o.threads = 2;
  const std::string two = robust_to_json(RobustCaging(slot_prism(true), o).result(), "prism", false).dump();
  EXPECT_EQ(one, again);
  EXPECT_EQ(one, two);
  EXPECT_NE(one.find("\"axis\":[0.0,0.0,1.0]"), std::string::npos) << one.substr(0, 300);
}

}  // namespace
}  // namespace caging
