// Sphere fingers on a non-convex mesh (heavy: the grown cup's bounds have
// hundreds of vertices, so a thousand convex cells and seconds per roadmap):
// convex pieces, a radius that closes the hole in P+ only, a radius that
// would close a cavity, and the monotonicity of the squeezing maximal
// distance in the radius for fixed valid placements (section 3.6.1).
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/bounds/offset.h"
#include "caging/geometry/shape_bounds.h"
#include "support/scratch_cli.h"
#include "support/shapes_3d.h"

namespace caging {
namespace {

Placement placement(const Vec3& a, const Vec3& b) { return {Eigen::VectorXd(a), Eigen::VectorXd(b)}; }

// Regression (stop 25): sphere fingers on the YCB mustard bottle's four
// collision hulls grow its 150 convex pieces and unite them; CGAL 5.5's
// corefinement ordered that work by the heap's layout, so the estimate (1.25e8
// or 1.27e8 subproblems) changed with MALLOC_TOP_PAD_. Unions now retriangulate
// their flat patches canonically: the same refusal, byte for byte.
TEST(SphereFingers, GrownHullUnionsDoNotDependOnTheHeap) {
  const std::string args = std::string(CAGING_TEST_DATA_DIR) +
                           "/real/YcbMustardBottle_collision_vhacd.obj --finger-radius 0.004";
  const auto a = caging::test::run("cages " + args, "CAGING_PROGRESS=0 MALLOC_TOP_PAD_=0");
  const auto b = caging::test::run("cages " + args, "CAGING_PROGRESS=0 MALLOC_TOP_PAD_=4194304");
  EXPECT_EQ(a.code, 2) << a.err;
  EXPECT_NE(a.err.find("two-finger roadmaps too large"), std::string::npos) << a.err;
  EXPECT_EQ(a.err, b.err);
  EXPECT_EQ(a.out, b.out);
}

TEST(SphereFingers, NonConvexMeshFromConvexPieces) {
  // The cup is split into convex pieces; the grown bounds nest around it
  // (checked exactly), and a radius of 0.3 keeps the hole (2 wide) open.
  const Object c = test::cup(2, 1, 0, 0.5, 2);
  const ShapeBounds b = grow_by_sphere(c, 0.3);
  EXPECT_FALSE(mesh_containment_problem(c.mesh, b.inner.mesh).has_value());
  EXPECT_FALSE(mesh_containment_problem(b.inner.mesh, b.outer.mesh).has_value());
  CageOptions options;
  options.stretch = false;
  const TwoFingerCaging open(b, options);
  // Centres on the grown floor and under the grown bottom: caged.
  const auto q = open.query(placement({0, 0.1, 0.9}, {0, 0.1, -0.4}));
  EXPECT_TRUE(q.squeeze.caged);
  // A radius between the outer polyhedron's reach and the hole's half-width
  // closes the hole in the outer bound only: the hole stays free for P- (its
  // escape paths may pass there) but lies inside P+, so no cage there.
  const double r = 0.99;
  const ShapeBounds shut = grow_by_sphere(c, r);
  const TwoFingerCaging closed(shut, options);
  const auto d = closed.query(placement({0, 0, 1.8}, {0, 0, -1.2}));
  ASSERT_TRUE(d.inner.has_value());
  EXPECT_EQ(d.inner->fingers_in_outer, std::vector<int>{1});
  EXPECT_FALSE(d.squeeze.caged);
  // A radius that closes the window of a hollow box but not its cavity: the
  // grown outer bound would enclose a void. Refused, and said so.
  const Object hollow = test::hollow_box(3, 2, 0.3);
  try {
    (void)grow_by_sphere(hollow, 0.4);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("closes a cavity"), std::string::npos) << e.what();
  }
}

TEST(SphereFingers, GrowingTheRadiusOnlyRaisesTheMaximalDistance) {
  const Object cube = test::cup(2, 1, 0, 0.5, 2);
  const std::vector<double> radii{0.0, 0.05, 0.15};
  std::vector<TwoFingerCaging> engines;
  std::vector<ShapeBounds> bounds;
  CageOptions options;
  options.stretch = false;
  for (double r : radii) {
    bounds.push_back(grow_by_sphere(cube, r));
    engines.emplace_back(bounds.back(), options);
  }
  // Finger centres valid for the largest radius (outside its outer bound,
  // which contains every smaller radius' bounds): one on the cup's floor, one
  // under it.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> across(-0.7, 0.7), up(0.75, 1.1), down(-0.55, -0.25);
  int checked = 0, caged = 0;
  while (checked < 60) {
    const Vec3 a(across(rng), across(rng), up(rng)), b(across(rng), across(rng), down(rng));
    ++checked;
    double previous = 0.0;
    for (std::size_t k = 0; k < radii.size(); ++k) {
      const auto q = engines[k].query(placement(a, b));
      ASSERT_TRUE(q.inner.has_value());
      ASSERT_TRUE(q.inner->fingers_in_outer.empty());
      const double maximal = q.inner->squeeze.caged ? *q.inner->squeeze.critical_value : q.inner->squeeze.dispersion;
      EXPECT_GE(maximal, previous - 1e-9) << "radius " << radii[k] << " at " << a.transpose() << " / " << b.transpose();
      previous = maximal;
      if (k + 1 == radii.size() && q.squeeze.caged) ++caged;
    }
  }
  EXPECT_GT(caged, 0);
  EXPECT_LT(caged, checked);
}

}  // namespace
}  // namespace caging
