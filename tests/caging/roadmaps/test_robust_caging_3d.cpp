// Robust caging in 3D with the rotation about a fixed axis (thesis 8.7): the
// slot box of test_robust_caging.cpp extruded along the axis, closed at both
// ends (its 2D tolerance) or open (no cage), invariances, bad input.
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
#include "caging/support/error.h"
#include "support/robust_3d_shapes.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

std::vector<V2> slot_box() {
  return {V2(-2, -1), V2(2, -1), V2(2, 1), V2(0.25, 1), V2(0.25, 0.5), V2(1.5, 0.5), V2(1.5, -0.5), V2(-1.5, -0.5),
          V2(-1.5, 0.5), V2(-0.25, 0.5), V2(-0.25, 1), V2(-2, 1)};
}

using test::kL;
using test::placement_3d;
using test::prism_options;
using test::slot_prism;
const double kD = std::sqrt(4.0625);  // the slit's bottom edge to the room's far edge, in the section

double slot_tolerance_2d(DeformationNorm norm, int m) {
  RobustOptions o;
  o.formation.points = {V2(-kL / 2, 0.0), V2(kL / 2, 0.0)};
  o.norm = norm;
  o.m = m;
  o.M = 16;
  const RobustCaging rc(test::polygon_object({slot_box()}), o);
  Placement p{Eigen::VectorXd(V2(-1.4, 0.0)), Eigen::VectorXd(V2(1.4, 0.0))};
  return rc.query(p).tolerance;
}

void print_stats(const char* what, const RobustResult& r) {
  const auto& st = r.stats;
  std::printf("%s: cells %d, configuration cells %ld, nodes %ld, edges %ld, caging %ld, robust %ld, upper %ld, "
              "failures %ld, sets %zu, %.2f s\n",
              what, st.workspace_cells, st.configuration_cells, st.lower_nodes_evaluated, st.lower_edges_evaluated,
              st.caging_nodes, st.robust_nodes, st.upper_subproblems, st.numerical_failures, r.solution_sets.size(),
              st.seconds);
}

// Closed at both ends the room is left only through the slit, one finger
// first: then the other is in the room at most D from it across the
// section, and a height difference dz between the fingers only adds to the
// deformation (two fingers: delta_inf = sqrt((|w_xy| - L)^2 + dz^2) / 2), so
// the tolerance is the 2D one, (L - D) / 2, and so is the relaxed bottleneck
// the roadmap computes: equal to the 2D result within the subproblems'
// tolerance, wherever along the axis the formation is given.
TEST(RobustCaging3d, ClosedSlotPrismKeepsThe2dTolerance) {
  const int m = 8;
  const double planar = slot_tolerance_2d(DeformationNorm::kInf, m);
  const RobustCaging rc(slot_prism(true), prism_options(DeformationNorm::kInf, m, 0.3));
  print_stats("closed slot prism", rc.result());
  const RobustAnswer a = rc.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(1.4, 0.0, 0.0)}));
  EXPECT_NEAR(a.deformation, 0.0, 1e-9);
  EXPECT_TRUE(a.caged);
  EXPECT_FALSE(a.capped);
  EXPECT_NEAR(a.tolerance, planar, 1e-6);
  EXPECT_LE(a.tolerance, (kL - kD) / 2.0 + 1e-9);
  EXPECT_GE(a.tolerance, (kL * std::cos(std::numbers::pi / m) - kD) / 2.0 - 1e-6);
  // Higher in the room, the same.
  const RobustAnswer b = rc.query(placement_3d({V3(-1.4, 0.0, 0.6), V3(1.4, 0.0, 0.6)}));
  EXPECT_NEAR(b.tolerance, planar, 1e-6);
  EXPECT_TRUE(b.caged);
  EXPECT_TRUE(a.solution_set.has_value());
  EXPECT_EQ(rc.result().stats.numerical_failures, 0);
  // Outside the prism nothing cages.
  const RobustAnswer c = rc.query(placement_3d({V3(-1.4, 3.0, 0.0), V3(1.4, 3.0, 0.0)}));
  EXPECT_FALSE(c.caged);
  EXPECT_LT(c.tolerance, 1e-6);
  // Queries: 3 coordinates per finger, none inside the object.
  EXPECT_THROW((void)rc.query(Placement{Eigen::VectorXd(V2(-1.4, 0.0)), Eigen::VectorXd(V2(1.4, 0.0))}), InputError);
  EXPECT_THROW((void)rc.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(1.8, 0.0, 0.0)})), InputError);
  EXPECT_THROW((void)rc.query(placement_3d({V3(-1.4, 0.0, 0.0)})), InputError);
}

// Open at both ends the formation slides out along the axis at no
// deformation: no cage, tolerance 0.
TEST(RobustCaging3d, OpenSlotPrismLosesTheCage) {
  const RobustCaging rc(slot_prism(false), prism_options(DeformationNorm::kInf, 8));
  print_stats("open slot prism", rc.result());
  const RobustAnswer a = rc.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(1.4, 0.0, 0.0)}));
  EXPECT_FALSE(a.caged);
  EXPECT_LT(a.tolerance, 1e-6);
  EXPECT_TRUE(rc.result().solution_sets.empty());
}

// Shape bounds in 3D (section 8.6.1): P- = the slit widened to 0.35 (less
// material), P+ = the prism as it is. The tolerance is that of P-: (L - D-)
// / 2 with D- = |(0.35, 0.5) - (-1.5, -0.5)| across the section, the pieces'
// shrinking as before; a finger in the widening (inside P+, outside P-) is
// not claimed caged.
TEST(RobustCaging3d, ShapeBoundsLowerTheToleranceToTheInnerBounds) {
  const int m = 8;
  const ShapeBounds bounds{test::closed_slot_prism_on_bounds_grid(true), test::closed_slot_prism_on_bounds_grid(false)};
  const RobustCaging rc(bounds, prism_options(DeformationNorm::kInf, m));
  print_stats("slot prism bounds", rc.result());
  const RobustAnswer a = rc.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(1.4, 0.0, 0.0)}));
  const double d_inner = std::hypot(1.85, 1.0);
  EXPECT_LE(a.tolerance, (kL - d_inner) / 2.0 + 1e-9);
  EXPECT_GE(a.tolerance, (kL * std::cos(std::numbers::pi / m) - d_inner) / 2.0 - 1e-6);
  EXPECT_TRUE(a.caged);
  EXPECT_FALSE(rc.result().solution_sets.empty());
  const RobustAnswer b = rc.query(placement_3d({V3(-1.4, 0.0, 0.0), V3(0.3, 0.75, 0.0)}));
  EXPECT_TRUE(b.fingers_in_outer);
  EXPECT_FALSE(b.caged);
}

// The node guard refuses before the roadmap is allocated: 31 cells ^ 2
// fingers x m = 8 is 7688 nodes.
TEST(RobustCaging3d, TheNodeGuardRefusesBeforeAllocating) {
  RobustOptions o = prism_options(DeformationNorm::kInf, 8);
  o.max_nodes = 7000;
  try {
    const RobustCaging rc(slot_prism(true), o);
    FAIL() << "no refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the roadmap would have 7688 nodes (31 cells ^ 2 fingers x m = 8), more than 7000"),
              std::string::npos)
        << e.what();
  }
}

TEST(RobustCaging3d, BadInputIsAnInputError) {
  const Object prism = slot_prism(true);
  RobustOptions o = prism_options(DeformationNorm::kInf, 8);
  o.formation_3d.points.resize(1);
  EXPECT_THROW(RobustCaging(prism, o), InputError);
  o = prism_options(DeformationNorm::kInf, 8);
  o.formation_3d.points[1] = V3(1.4, 0.0, std::nan(""));
  EXPECT_THROW(RobustCaging(prism, o), InputError);
  o = prism_options(DeformationNorm::kInf, 8);
  o.formation_3d.points[1] = o.formation_3d.points[0];
  EXPECT_THROW(RobustCaging(prism, o), InputError);
  // A 2D formation for a 3D object has no 3D fingers.
  RobustOptions planar;
  planar.formation.points = {V2(-1.4, 0.0), V2(1.4, 0.0)};
  EXPECT_THROW(RobustCaging(prism, planar), InputError);
  EXPECT_THROW(check_fingers_outside(prism, std::vector<V3>{V3(-1.4, 0.0, 0.0), V3(1.8, 0.0, 0.0)}, "x"), InputError);
  check_fingers_outside(prism, std::vector<V3>{V3(-1.5, 0.0, 0.0), V3(0.0, 1.0, 0.0), V3(0.0, 3.0, 0.0)}, "x");  // the boundary is free
}

}  // namespace
}  // namespace caging
