// n-finger squeezing by dispersion control (chapter IV).
#include <cmath>
#include <cstdio>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "support/test_shapes.h"
#include "caging/roadmaps/n_finger_caging.h"

namespace caging {
namespace {

using test::c_shape;
using test::polygon_object;

Object load(const std::string& name) { return test::canonical(name); }

std::vector<double> criticals(const CageResult& r) {
  std::vector<double> v;
  for (const auto& s : r.solution_sets)
    if (s.mode == CageMode::kSqueeze) v.push_back(s.critical_value);
  std::sort(v.begin(), v.end());
  return v;
}

TEST(NFinger, TwoFingersWithDistanceEqualTheTwoFingerRoadmap) {
  for (const char* name : {"star.json", "maze.json", "saw_k4.json", "culled.off"}) {
    const Object o = load(name);
    NFingerOptions options;
    options.fingers = 2;
    options.dispersion = "distance";
    const auto a = criticals(NFingerCaging(o, options).result());
    const auto b = criticals(TwoFingerCaging(o).result());
    ASSERT_EQ(a.size(), b.size()) << name;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9 * b[i]) << name;
  }
}

// Regression: on gun.json the second-order-cone path (maxpair, which for two
// fingers is the distance) gave up on 4 of 539 subproblems; the roadmap
// dropped them and reported a 21st, false cage. Undecided subproblems now go
// to Ipopt, and any still undecided stay on the safe side.
TEST(NFinger, SolverFailuresNeverMakeACage) {
  const Object o = load("gun.json");
  NFingerOptions options;
  options.fingers = 2;
  options.dispersion = "maxpair";
  options.cells = SqueezeCells::kMerged;
  const NFingerCaging caging(o, options);
  EXPECT_EQ(caging.numerical_failures(), 0);
  const auto a = criticals(caging.result());
  const auto b = criticals(TwoFingerCaging(o).result());
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-7 * b[i]) << i;
}

TEST(NFinger, ThreeFingersAdj2InvariantUnderSimilarity) {
  NFingerOptions options;
  options.fingers = 3;
  const Object o = c_shape();
  const auto base = NFingerCaging(o, options);
  const auto a = criticals(base.result());
  ASSERT_FALSE(a.empty());
  Object moved = o;
  const double scale = 1.7;
  const Eigen::Rotation2Dd r(2.1);
  for (auto& p : moved.polygons[0]) p = scale * (r * p) + Vec2(-4, 9);
  const auto b = criticals(NFingerCaging(moved, options).result());
  ASSERT_EQ(a.size(), b.size());
  // adj2 is a sum of squared lengths: critical values scale by s^2.
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(b[i], scale * scale * a[i], 1e-8 * b[i]);
  // Relabelling the fingers along the ring (rotation, reflection) changes nothing.
  for (const auto& s : base.result().solution_sets) {
    const auto& x = s.representative;
    for (const Placement& y : {Placement{x[1], x[2], x[0]}, Placement{x[2], x[1], x[0]}}) {
      const auto q = base.query(y);
      ASSERT_TRUE(q.caged);
      EXPECT_EQ(*q.solution_set, s.id);
      EXPECT_NEAR(*q.critical_value, s.critical_value, 1e-12);
    }
  }
}

TEST(NFinger, RepresentativesAreCagedAndSetsAreOrderedByQuality) {
  NFingerOptions options;
  options.fingers = 3;
  const NFingerCaging caging(load("star.json"), options);
  const auto& sets = caging.result().solution_sets;
  ASSERT_FALSE(sets.empty());
  for (std::size_t k = 0; k < sets.size(); ++k) {
    EXPECT_GT(sets[k].quality, 0.0);
    if (k > 0) {
      EXPECT_LE(sets[k].quality, sets[k - 1].quality);
    }
    const auto q = caging.query(sets[k].representative);
    ASSERT_TRUE(q.caged) << k;
    EXPECT_EQ(*q.solution_set, sets[k].id);
    ASSERT_EQ(sets[k].finger_cells.size(), 3u);
  }
  EXPECT_EQ(caging.numerical_failures(), 0);
}

// The six relabellings of a three-finger placement that leave adj2 unchanged
// (rotations and reflections of the ring).
std::vector<Placement> ring_relabellings(const Placement& x) {
  return {{x[0], x[1], x[2]}, {x[1], x[2], x[0]}, {x[2], x[0], x[1]},
          {x[2], x[1], x[0]}, {x[1], x[0], x[2]}, {x[0], x[2], x[1]}};
}

// A maximum distance only removes escape paths (and the exits stay: the
// formation still translates away), so at a placement that obeys it the
// constrained critical value is at least the free one: a free cage stays
// caged, possibly more tightly, and a constrained cage may be no free cage.
TEST(NFinger, MaxDistanceConstraintNeverLowersACriticalValue) {
  NFingerOptions free;
  free.fingers = 3;
  NFingerOptions constrained = free;
  const double d = 1.5;
  constrained.max_distances = {{0, 1, d}};
  const Object o = c_shape();
  const NFingerCaging a(o, free), b(o, constrained);
  ASSERT_GT(a.result().solution_sets.size(), 0u);
  ASSERT_GT(b.result().solution_sets.size(), 0u);
  int compared = 0, free_caged = 0;
  auto compare_at = [&](const Placement& x) {
    if ((x[0] - x[1]).norm() > d) return;
    const auto qa = a.query(x), qb = b.query(x);
    ++compared;
    if (!qa.caged) return;
    ++free_caged;
    ASSERT_TRUE(qb.caged) << x[0].transpose() << " | " << x[1].transpose() << " | " << x[2].transpose();
    EXPECT_GE(*qb.critical_value, *qa.critical_value - 1e-9 * *qa.critical_value);
  };
  for (const auto& s : b.result().solution_sets) {
    // Every constrained cage's representative obeys the constraint.
    EXPECT_LE((s.representative[0] - s.representative[1]).norm(), d + 1e-7);
    compare_at(s.representative);
  }
  for (const auto& s : a.result().solution_sets)
    for (const auto& x : ring_relabellings(s.representative)) compare_at(x);
  EXPECT_GT(free_caged, 0) << compared << " placements compared";
  std::printf("C shape, 3 fingers adj2: %zu sets free, %zu with |x1 - x2| <= 1.5; %d placements obey it, %d caged free\n",
              a.result().solution_sets.size(), b.result().solution_sets.size(), compared, free_caged);
}

TEST(NFinger, BadOptionsAreInputErrors) {
  NFingerOptions o;
  o.fingers = 3;
  o.dispersion = "nonsense";
  EXPECT_THROW(NFingerCaging(c_shape(), o), InputError);
  o.dispersion = "adj2";
  o.max_distances = {{0, 3, 1.0}};
  EXPECT_THROW(NFingerCaging(c_shape(), o), InputError);
  o.max_distances = {{0, 1, -1.0}};
  EXPECT_THROW(NFingerCaging(c_shape(), o), InputError);
  o.max_distances = {};
  const NFingerCaging caging(c_shape(), o);
  EXPECT_THROW((void)caging.query({Eigen::Vector2d(1, 1), Eigen::Vector2d(2, 2)}), InputError);
  EXPECT_THROW((void)caging.query({Eigen::Vector2d(0.5, 2), Eigen::Vector2d(1.5, 2), Eigen::Vector2d(-1, 2)}),
               InputError);
}

}  // namespace
}  // namespace caging
