// 3D shape bounds (chapter V): P- = P+ equals the exact result, a hand-derived
// cube between bounds, both query answers, exact nesting messages; sphere
// fingers (radius 0, nesting around the grown object, monotonicity of the
// squeezing maximal distance); the enclosing mesh of simplify; the CLI.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/bounds/offset.h"
#include "caging/io/result_json.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/bounds/simplify.h"
#include "support/validation_error.h"
#include "support/scratch_cli.h"
#include "support/shapes_3d.h"
#include "support/equal_bounds_check.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using test::box;

std::string json_of(const CageResult& r) { return dump_json(cages_to_json(r, "x", false)); }

Placement placement(const Vec3& a, const Vec3& b) { return {Eigen::VectorXd(a), Eigen::VectorXd(b)}; }

// The U prism: [0,3] x [0,2] with the groove [1,2] x [1,2] cut from the top, z in [0,1].
Object u_prism() {
  return test::prism({{0, 0}, {3, 0}, {3, 2}, {2, 2}, {2, 1}, {1, 1}, {1, 2}, {0, 2}},
                     {{0, 5, 7}, {5, 6, 7}, {0, 1, 4}, {0, 4, 5}, {1, 2, 4}, {2, 3, 4}}, 0, 1, "u");
}

TEST(ShapeBounds3D, EqualBoundsGiveTheExactResult) {
  std::size_t sets = 0;
  for (const char* name : {"convex_polyhedron.off", "hexagon.off"})
    sets += test::expect_equal_bounds_match_exact(test::canonical(name));
  EXPECT_GT(sets, 0u);  // the hexagon's floor pinch
}

TEST(ShapeBounds3D, NFingerEqualBoundsAndBoundedCup) {
  const Object inner = test::cup(2, 1, 0, 0.5, 2, "inner");
  NFingerOptions options;
  options.fingers = 3;
  options.cells = SqueezeCells::kMerged;
  const NFingerCaging exact(inner, options);
  const NFingerCaging equal(ShapeBounds{inner, inner}, options);
  EXPECT_EQ(json_of(exact.result()), json_of(equal.result()));
  ASSERT_GT(exact.result().solution_sets.size(), 0u);
  // Between the cup and a 0.05 thicker one: every set's representative is
  // off P+'s interior and caged there, its critical value at most P-'s best.
  const Object outer = test::cup(2.05, 0.95, -0.05, 0.55, 2.05, "outer");
  const NFingerCaging bounded(ShapeBounds{inner, outer}, options);
  ASSERT_GT(bounded.result().solution_sets.size(), 0u);
  double best = 0.0;
  for (const auto& s : exact.result().solution_sets) best = std::max(best, s.critical_value);
  for (const auto& s : bounded.result().solution_sets) {
    EXPECT_LE(s.critical_value, best + 1e-9);
    const auto q = bounded.query(s.representative);
    EXPECT_TRUE(q.caged) << s.id;
    for (const auto& x : s.representative) {
      const double e = 1e-9;  // representatives lie on P+'s boundary, up to rounding
      const bool inside_outer = std::abs(x(0)) < 2.05 - e && std::abs(x(1)) < 2.05 - e && x(2) > -0.05 + e &&
                                x(2) < 2.05 - e && !(std::abs(x(0)) < 0.95 + e && std::abs(x(1)) < 0.95 + e && x(2) > 0.55 - e);
      EXPECT_FALSE(inside_outer) << x.transpose();
    }
  }
}

// The squeezing set of the cup's floor: the one whose critical value is c.
const SolutionSet* floor_set(const CageResult& r, double c) {
  for (const auto& s : r.solution_sets)
    if (s.mode == CageMode::kSqueeze && std::abs(s.critical_value - c) < 1e-6) return &s;
  return nullptr;
}

TEST(ShapeBounds3D, CupBetweenBoundsHandDerived) {
  // P-: the cup [-2,2]^2 x [0,2] with the hole [-1,1]^2 down to the floor at
  // 0.5. One finger on the floor and one under it pinch the 0.5 thick floor;
  // to escape, the outer finger must pass the bottom edge (x >= 2, z <= 0)
  // while the inner one is in the hole (x <= 1, z >= 0.5): the maximal
  // distance is sqrt(1 + 0.25). P+: everything 0.05 thicker, so the closest
  // grasp outside P+ is 0.6 across the floor, and the critical value stays P-'s.
  const Object inner = test::cup(2, 1, 0, 0.5, 2, "inner");
  const Object outer = test::cup(2.05, 0.95, -0.05, 0.55, 2.05, "outer");
  CageOptions options;
  options.stretch = false;
  const TwoFingerCaging exact(inner, options);
  const TwoFingerCaging bounded(ShapeBounds{inner, outer}, options);
  const double critical = std::sqrt(1.25);
  const SolutionSet* e = floor_set(exact.result(), critical);
  const SolutionSet* b = floor_set(bounded.result(), critical);
  ASSERT_NE(e, nullptr) << json_of(exact.result());
  ASSERT_NE(b, nullptr) << json_of(bounded.result());
  EXPECT_NEAR(e->representative_dispersion, 0.5, 1e-9);
  EXPECT_NEAR(b->representative_dispersion, 0.6, 1e-9);
  // The bounded sets are never more than P-'s: every bounded critical value is one of P-'s.
  for (const auto& s : bounded.result().solution_sets) EXPECT_LE(s.critical_value, e->critical_value + 1e-9);
  // Queries: a pinch across P+'s floor is caged for every shape between; with
  // the inner finger between the floors (inside P+) only P- is.
  const auto q = bounded.query(placement({0.2, 0.1, 0.7}, {0.2, 0.1, -0.2}));
  EXPECT_TRUE(q.squeeze.caged);
  EXPECT_NEAR(*q.squeeze.critical_value, critical, 1e-9);
  const auto r = bounded.query(placement({0.2, 0.1, 0.52}, {0.2, 0.1, -0.2}));
  EXPECT_FALSE(r.squeeze.caged);
  ASSERT_TRUE(r.inner.has_value());
  EXPECT_TRUE(r.inner->squeeze.caged);
  EXPECT_EQ(r.inner->fingers_in_outer, std::vector<int>{1});
  // Too far apart (1.2 > sqrt(1.25)): not caged.
  EXPECT_FALSE(bounded.query(placement({0.2, 0.1, 1.0}, {0.2, 0.1, -0.2})).squeeze.caged);
  EXPECT_THROW((void)bounded.query(placement({0, 0, 0.25}, {0, 0, -0.2})), InputError);
}

using test::validation_error;

TEST(ShapeBounds3D, NestingMessagesSayWhere) {
  const Object small = box({-1, -1, -1}, {1, 1, 1}, "small.off");
  const Object big = box({-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1}, "big.off");
  EXPECT_FALSE(mesh_containment_problem(small.mesh, big.mesh).has_value());
  EXPECT_FALSE(mesh_containment_problem(small.mesh, small.mesh).has_value());
  // A vertex outside.
  const auto v = mesh_containment_problem(big.mesh, small.mesh);
  ASSERT_TRUE(v.has_value());
  EXPECT_NE(v->find("vertex 0 (-1.1"), std::string::npos) << *v;
  EXPECT_NE(v->find("of the inner bound lies outside the outer bound"), std::string::npos) << *v;
  const std::string nested = validation_error(ShapeBounds{big, small});
  EXPECT_NE(nested.find("big.off (inner), small.off (outer): the inner bound is not inside"), std::string::npos)
      << nested;
  // Every vertex inside the U, but the top face y = 1.5 crosses the groove.
  const Object slab = box({0.1, 0.1, 0.1}, {2.9, 1.5, 0.9}, "slab");
  const Object u = u_prism();
  for (const auto& p : slab.mesh.vertices) EXPECT_TRUE(p.x() < 1 || p.x() > 2);
  const auto f = mesh_containment_problem(slab.mesh, u.mesh);
  ASSERT_TRUE(f.has_value());
  EXPECT_NE(f->find("triangle "), std::string::npos) << *f;
  EXPECT_NE(f->find("of the inner bound leaves the outer bound at ("), std::string::npos) << *f;
  // Lower, under the groove, it fits (touching nothing).
  EXPECT_FALSE(mesh_containment_problem(box({0.1, 0.1, 0.1}, {2.9, 0.9, 0.9}).mesh, u.mesh).has_value());
  // Dimensions must agree.
  const Object square = test::polygon_object({{{0, 0}, {1, 0}, {1, 1}, {0, 1}}});
  EXPECT_THROW(validate_shape_bounds(ShapeBounds{square, big}), InputError);
}

// Regression: bounds touching in overlapping coplanar triangles reached
// TetGen, which refused them as self-intersecting input (exit 1, "internal
// error"); they are bad input (exit 2) named with the place. Touching in a
// shared vertex, a shared edge or identical triangles is allowed and cages.
TEST(ShapeBounds3D, TouchingBoundsNamedOrAllowed) {
  const Object cube = box({-1, -1, -1}, {1, 1, 1}, "cube.off");
  // Same floor plane, wider floor: the faces overlap but are not identical.
  const Object open_box = box({-2, -2, -1}, {2, 2, 2}, "wide.off");
  EXPECT_FALSE(mesh_containment_problem(cube.mesh, open_box.mesh).has_value());
  const auto p = mesh_contact_problem(cube.mesh, open_box.mesh);
  ASSERT_TRUE(p.has_value());
  EXPECT_NE(p->find("of the inner bound meets triangle "), std::string::npos) << *p;
  EXPECT_NE(p->find(", -1) (the bounds may touch only in shared vertices"), std::string::npos) << *p;
  const std::string touching = validation_error(ShapeBounds{cube, open_box});
  EXPECT_NE(touching.find("cube.off (inner), wide.off (outer): triangle "), std::string::npos) << touching;
  // A frustum on the cube's floor: the same floor triangles, the side faces
  // meet the cube's only along the floor's edges.
  Object frustum = cube;
  frustum.source = "frustum";
  for (auto& v : frustum.mesh.vertices)
    if (v.z() > 0) v = Vec3(2 * v.x(), 2 * v.y(), 2);
  EXPECT_FALSE(mesh_containment_problem(cube.mesh, frustum.mesh).has_value());
  EXPECT_FALSE(mesh_contact_problem(cube.mesh, frustum.mesh).has_value());
  // A tetrahedron with one vertex at the big cube's corner, the rest inside.
  const Object big = box({-2, -2, -2}, {2, 2, 2}, "big");
  Object tip;
  tip.dimension = 3;
  tip.mesh.vertices = {{-2, -2, -2}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  tip.mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  EXPECT_FALSE(mesh_contact_problem(tip.mesh, big.mesh).has_value());
  // Both allowed contacts go through the bounded decomposition. The inner
  // bounds are convex, so no two fingers cage them; a finger between the
  // bounds is named as such.
  CageOptions options;
  options.stretch = false;
  const TwoFingerCaging cube_in_frustum(ShapeBounds{cube, frustum}, options);
  EXPECT_EQ(cube_in_frustum.result().solution_sets.size(), 0u);
  const auto q = cube_in_frustum.query(placement({1.5, 0, 1.5}, {0, 0, 3}));  // the first inside the frustum only
  EXPECT_FALSE(q.squeeze.caged);
  ASSERT_TRUE(q.inner.has_value());
  EXPECT_EQ(q.inner->fingers_in_outer, std::vector<int>{1});  // numbered from 1
  EXPECT_NEAR(q.inner->squeeze.dispersion, std::sqrt(4.5), 1e-12);
  EXPECT_EQ(TwoFingerCaging(ShapeBounds{tip, big}, options).result().solution_sets.size(), 0u);
}

// The cup between itself and a flared cup on the same floor: the bounds share
// the bottom face and its edges. The floor pinch keeps P-'s critical value
// sqrt(1 + 0.25) (the escape around the shared bottom edge, as in
// CupBetweenBoundsHandDerived), and its closest grasp off P+ is across P+'s
// floor: from the bottom at 0 to P+'s hole floor at 0.55.
TEST(ShapeBounds3D, CupTouchingItsBoundAlongTheBottomCages) {
  const Object inner = test::cup(2, 1, 0, 0.5, 2, "inner");
  test::QuadMesh m;
  const auto base = m.ring(2, 0), rim = m.ring(2.5, 2.5), mouth = m.ring(0.9, 2.5), ground = m.ring(0.9, 0.55);
  m.cap(base, false);
  m.walls(base, rim, true);  // leans out from the shared bottom edges
  m.annulus(rim, mouth, true);
  m.walls(ground, mouth, false);
  m.cap(ground, true);
  const Object outer = m.done("flared");
  EXPECT_FALSE(mesh_containment_problem(inner.mesh, outer.mesh).has_value());
  EXPECT_FALSE(mesh_contact_problem(inner.mesh, outer.mesh).has_value());
  CageOptions options;
  options.stretch = false;
  const TwoFingerCaging bounded(ShapeBounds{inner, outer}, options);
  ASSERT_EQ(bounded.result().solution_sets.size(), 1u) << json_of(bounded.result());
  const SolutionSet& s = bounded.result().solution_sets[0];
  EXPECT_NEAR(s.critical_value, std::sqrt(1.25), 1e-9);
  EXPECT_NEAR(s.representative_dispersion, 0.55, 1e-9);
}

TEST(SphereFingers, RadiusZeroIsPointFingers) {
  // The cup has a cage (the floor pinch), so the comparison compares one.
  const Object o = test::cup(2, 1, 0, 0.5, 2);
  const ShapeBounds b = grow_by_sphere(o, 0.0);
  const TwoFingerCaging exact(o);
  const TwoFingerCaging grown(b);
  ASSERT_GT(exact.result().solution_sets.size(), 0u);
  ASSERT_NE(floor_set(exact.result(), std::sqrt(1.25)), nullptr) << json_of(exact.result());
  EXPECT_EQ(json_of(exact.result()), json_of(grown.result()));
  EXPECT_THROW((void)grow_by_sphere(o, -0.1), InputError);
  EXPECT_THROW((void)grow_by_sphere(test::c_shape(), 0.1), InputError);
}

// Distance from p to the region of a convex object given by its vertices'
// hull: here for the cube [-1,1]^3, exactly.
double cube_distance(const Vec3& p) { return (p.cwiseAbs() - Vec3::Ones()).cwiseMax(0.0).norm(); }

TEST(SphereFingers, BoundsNestAroundTheGrownCube) {
  const Object cube = box({-1, -1, -1}, {1, 1, 1}, "cube");
  const double r = 0.2;
  for (int subdivisions : {0, 1}) {
    SphereOptions options;
    options.subdivisions = subdivisions;
    const ShapeBounds b = grow_by_sphere(cube, r, options);
    EXPECT_FALSE(mesh_containment_problem(cube.mesh, b.inner.mesh).has_value());
    // The inner bound's vertices are within r of the cube (inside cube + ball),
    // hence so is their hull; every outer vertex is at least r away and every
    // outer face plane is at least r from the cube (it contains cube + ball).
    for (const auto& p : b.inner.mesh.vertices) EXPECT_LE(cube_distance(p), r + 1e-12);
    for (const auto& t : b.outer.mesh.triangles) {
      const auto& m = b.outer.mesh.vertices;
      const Vec3 n = (m[t[1]] - m[t[0]]).cross(m[t[2]] - m[t[0]]).normalized();
      // Support of the cube in direction n is |n|_1; the plane's offset must exceed it by r.
      EXPECT_GE(n.dot(m[t[0]]) - n.cwiseAbs().sum(), r * (1 - 1e-9));
    }
  }
}

// The floor pinch of the cup grown by a ball of radius s (the fast version of
// SphereFingers.NonConvexMeshFromConvexPieces): the inner finger waits in the
// hole's floor corner (1 - s, 0.5 + s) (in the xz section) while the outer one
// rounds the bottom edge, an arc of radius s around (2, 0), whose farthest
// point from the corner is |corner - (2, 0)| + s away.
double grown_cup_floor_critical(double s) { return std::hypot(1 + s, 0.5 + s) + s; }

TEST(SphereFingers, NonConvexCupGrownBetweenBallBounds) {
  const Object c = test::cup(2, 1, 0, 0.5, 2);
  const double r = 0.3;
  const ShapeBounds b = grow_by_sphere(c, r);  // icosahedra: inside the ball, and around it
  EXPECT_FALSE(mesh_containment_problem(c.mesh, b.inner.mesh).has_value());
  EXPECT_FALSE(mesh_containment_problem(b.inner.mesh, b.outer.mesh).has_value());
  CageOptions options;
  options.stretch = false;
  const TwoFingerCaging grown(b, options);
  ASSERT_EQ(grown.result().solution_sets.size(), 1u) << json_of(grown.result());
  const SolutionSet& s = grown.result().solution_sets[0];
  // P- lies between the cup grown by the icosahedron's inscribed ball
  // (radius 0.7946544723 r) and by the ball, so its critical value lies between theirs.
  const double inradius = 0.7946544723;
  EXPECT_GE(s.critical_value, grown_cup_floor_critical(inradius * r) - 1e-9);
  EXPECT_LE(s.critical_value, grown_cup_floor_critical(r) + 1e-9);
  // The closest grasp off P+ (which holds cup + ball and lies within r / inradius
  // of the cup) is across the floor: from 0.5 + 2 r to 0.5 + 2 r / inradius.
  EXPECT_GE(s.representative_dispersion, 0.5 + 2 * r - 1e-9);
  EXPECT_LE(s.representative_dispersion, 0.5 + 2 * r / inradius + 1e-9);
  const auto q = grown.query(placement({0, 0.1, 0.9}, {0, 0.1, -0.4}));  // centres on the grown floor and under it
  EXPECT_TRUE(q.squeeze.caged);
  EXPECT_EQ(*q.squeeze.solution_set, s.id);
}

TEST(Simplify3D, EnclosingMeshContainsTheMesh) {
  // A dense star polyhedron (642 vertices): its hull has too many vertices for
  // K = 40, so a discrete-orientation polytope is used.
  const auto g = test::geodesic(3);
  std::vector<double> radii;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> jitter(0.9, 1.0);
  for (std::size_t k = 0; k < g.directions.size(); ++k) radii.push_back(jitter(rng));
  const Object dense = test::star_polyhedron(g, radii, "dense");
  const Object outer = enclosing_mesh(dense, 40);
  EXPECT_LE(outer.vertex_count(), 40);
  EXPECT_FALSE(mesh_containment_problem(dense.mesh, outer.mesh).has_value());
  // Deterministic.
  const Object again = enclosing_mesh(dense, 40);
  EXPECT_EQ(outer.mesh.vertices, again.mesh.vertices);
  // A convex object with few vertices: its hull, moved out a hair.
  const Object cube = box({-1, -1, -1}, {1, 1, 1}, "cube");
  const Object hull = enclosing_mesh(cube, 40);
  EXPECT_EQ(hull.vertex_count(), 8);
  EXPECT_FALSE(mesh_containment_problem(cube.mesh, hull.mesh).has_value());
  for (const auto& p : hull.mesh.vertices) EXPECT_NEAR(p.cwiseAbs().maxCoeff(), 1.0, 1e-5);
  EXPECT_THROW((void)enclosing_mesh(cube, 3), InputError);
  // Between the cup and its enclosing mesh (the hull fills the hole): the
  // floor pinch is a cage of P- only, its inner finger inside P+.
  const Object c = test::cup(2, 1, 0, 0.5, 2);
  const Object cup_hull = enclosing_mesh(c, 40);
  EXPECT_EQ(cup_hull.vertex_count(), 8);
  CageOptions options;
  options.stretch = false;
  const TwoFingerCaging between(ShapeBounds{c, cup_hull}, options);
  EXPECT_EQ(between.result().solution_sets.size(), 0u);
  const auto q = between.query(placement({0, 0, 0.7}, {0, 0, -0.2}));
  EXPECT_FALSE(q.squeeze.caged);
  ASSERT_TRUE(q.inner.has_value());
  EXPECT_TRUE(q.inner->squeeze.caged);
  EXPECT_NEAR(*q.inner->squeeze.critical_value, std::sqrt(1.25), 1e-9);
  EXPECT_EQ(q.inner->fingers_in_outer, std::vector<int>{1});
}

using test::run;
using test::scratch;
using test::write;

using test::off_text;

TEST(ShapeBounds3DCli, BoundsSphereFingersAndSimplify) {
  const std::string small = write("cube1.off", off_text(box({-1, -1, -1}, {1, 1, 1})));
  const std::string big = write("cube11.off", off_text(box({-1.1, -1.1, -1.1}, {1.1, 1.1, 1.1})));
  const auto r = run("cages --inner " + small + " --outer " + big + " --mode squeeze");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("shape bounds: inner 8 vertices, outer 8 vertices"), std::string::npos) << r.out;
  const auto bad = run("cages --inner " + big + " --outer " + small);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("the inner bound is not inside the outer bound: vertex 0"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1);
  const auto q = run("query --inner " + small + " --outer " + big + " --placement -1.2,0.1,0,1.2,0.1,0");
  ASSERT_EQ(q.code, 0) << q.err;
  const auto sphere = run("cages " + small + " --finger-radius 0.1 --mode squeeze");
  ASSERT_EQ(sphere.code, 0) << sphere.err;
  EXPECT_NE(sphere.out.find("sphere fingers of radius 0.1"), std::string::npos) << sphere.out;
  const auto s = run("simplify " + small + " --max-vertices 12 --out " + (scratch() / "cube_bounds.json").string());
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("outer bound: 8 vertices"), std::string::npos) << s.out;
  const auto between = run("cages " + (scratch() / "cube_bounds.json").string() + " --mode squeeze");
  ASSERT_EQ(between.code, 0) << between.err;
  EXPECT_NE(between.out.find("shape bounds: inner 8 vertices, outer 8 vertices"), std::string::npos) << between.out;
  const auto outside = run("simplify " + small + " --inner " + big + " --out " + (scratch() / "x.json").string());
  EXPECT_EQ(outside.code, 2);
  EXPECT_NE(outside.err.find("the inner bound is not inside"), std::string::npos) << outside.err;
}

// Regression: the hexagonal plate grown for spheres of radius 0.05 aborts
// TetGen with the first switch sets (segment recovery on nearly coplanar
// faces; since its union's flat patches are retriangulated canonically, all
// four at the default coplanarity tolerance); a tighter tolerance
// tetrahedralizes it, and the run refuses before allocating, with its
// estimate, instead of an internal error (exit 1).
TEST(ShapeBounds3DCli, GrownBoundsThatAbortTetgenAreTetrahedralizedAnotherWay) {
  const auto r = run("cages " + test::canonical_path("hexagon.off") + " --finger-radius 0.05");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("two-finger roadmaps too large: estimated"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace caging
