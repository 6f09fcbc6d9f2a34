// The independent OMPL escape-path checker (planners/): geometry predicates,
// escape verdicts on objects with hand-derived critical values, determinism,
// bracketing and cross-checking. No core roadmap code is used here.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "caging/support/error.h"
#include "caging/solvers/dispersion.h"
#include "caging/planners/escape.h"

namespace cp = caging::planners;
using caging::Object;
using cp::EscapeStatus;
using cp::LevelMode;
using cp::Placement;

namespace {

Eigen::VectorXd P(double x, double y) { return (Eigen::VectorXd(2) << x, y).finished(); }
Eigen::VectorXd P(double x, double y, double z) { return (Eigen::VectorXd(3) << x, y, z).finished(); }

Object polygon(std::vector<Eigen::Vector2d> pts) {
  Object o;
  o.dimension = 2;
  o.polygons.push_back(std::move(pts));
  return o;
}

// Unit square.
Object square() { return polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}}); }

// The C of DESIGN.md: a left bar x in [0,1] and two arms y in [0,1], [3,4]
// reaching x = 4; the cavity [1,4] x [1,3] opens to the right. Two fingers
// pinching the bar (one in the cavity, one left of it) escape only after one
// passes a corner of the bar's outer side, (0,4) or (0,0), while the other is
// at best at the inner corner (1,3) or (1,1): the maximal distance is sqrt(2).
Object c_shape() { return polygon({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}); }

// A jar: the square [0,4]^2 with the cavity [1,3]^2 and a channel x in [3,4],
// y in [1.8, 2.2] to the outside. Stretched fingers in the cavity escape when
// the first enters the channel at (3, 2.2) while the other waits in the far
// corner (1, 1): the minimal distance is sqrt(2^2 + 1.2^2) = 2.332.
Object jar() {
  return polygon({{0, 0}, {4, 0}, {4, 1.8}, {3, 1.8}, {3, 1}, {1, 1}, {1, 3}, {3, 3}, {3, 2.2}, {4, 2.2}, {4, 4}, {0, 4}});
}

Object cube() {
  Object o;
  o.dimension = 3;
  for (int i = 0; i < 8; ++i) o.mesh.vertices.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Outward (counter-clockwise seen from outside).
  o.mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                      {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return o;
}

cp::EscapeOptions budget(double seconds, std::uint32_t seed = 1, const char* planner = "RRTConnect") {
  cp::EscapeOptions o;
  o.planner = planner;
  o.time_limit = seconds;
  o.seed = seed;
  return o;
}

// No escape found at `caged_level` (1 s), an escape at `free_level` (2 s): its path.
std::vector<Placement> caged_below_free_above(const cp::EscapeProblem& problem, const Placement& start,
                                              double caged_level, double free_level) {
  const auto caged = cp::find_escape(problem, start, caged_level, budget(1.0));
  EXPECT_EQ(caged.status, EscapeStatus::kNotFound) << caged.detail;
  const auto free = cp::find_escape(problem, start, free_level, budget(2.0));
  EXPECT_EQ(free.status, EscapeStatus::kEscaped) << free.detail;
  return free.path;
}

const double kSqrt2 = std::numbers::sqrt2;
const double kJarCritical = std::sqrt(4.0 + 1.44);

}  // namespace

// ---------------------------------------------------------------- geometry

TEST(PlannerGeometry, PointInPolygonBoundaryIsOutside) {
  cp::ObjectGeometry g(square());
  EXPECT_TRUE(g.interior(P(0.5, 0.5)));
  EXPECT_FALSE(g.interior(P(1.5, 0.5)));
  EXPECT_FALSE(g.interior(P(1.0, 0.5)));  // on an edge
  EXPECT_FALSE(g.interior(P(0.0, 0.0)));  // on a vertex
  EXPECT_NEAR(g.circumradius(), std::sqrt(0.5), 1e-12);
}

TEST(PlannerGeometry, SegmentThroughVerticesOnly) {
  cp::ObjectGeometry g(square());
  EXPECT_TRUE(g.segment_hits_interior(P(-1, -1), P(2, 2)));     // the diagonal, through two vertices
  EXPECT_FALSE(g.segment_hits_interior(P(-1, 1), P(1, -1)));    // touches the corner (0,0) only
  EXPECT_FALSE(g.segment_hits_interior(P(-1, 0), P(2, 0)));     // along the bottom edge
  EXPECT_TRUE(g.segment_hits_interior(P(0.5, -1), P(0.5, 2)));  // transversal
  EXPECT_FALSE(g.segment_hits_interior(P(2, -1), P(2, 2)));
}

TEST(PlannerGeometry, NonConvexPolygon) {
  cp::ObjectGeometry g(c_shape());
  EXPECT_FALSE(g.interior(P(2.5, 2)));  // in the cavity
  EXPECT_TRUE(g.interior(P(0.5, 2)));
  EXPECT_FALSE(g.segment_hits_interior(P(1.5, 2), P(5, 2)));  // out through the mouth
  EXPECT_TRUE(g.segment_hits_interior(P(1.5, 2), P(-1, 2)));  // through the bar
  EXPECT_TRUE(g.segment_hits_interior(P(1, 1), P(4, 4)));     // from the inner corner across the top arm
}

TEST(PlannerGeometry, PointInMeshAndSegments) {
  cp::ObjectGeometry g(cube());
  EXPECT_TRUE(g.interior(P(0.5, 0.5, 0.5)));
  EXPECT_TRUE(g.interior(P(0.01, 0.99, 0.5)));
  EXPECT_FALSE(g.interior(P(1.5, 0.5, 0.5)));
  EXPECT_FALSE(g.interior(P(1.0, 0.5, 0.5)));  // on a face
  EXPECT_FALSE(g.interior(P(1.0, 1.0, 1.0)));  // on a vertex
  EXPECT_TRUE(g.segment_hits_interior(P(0.5, 0.5, -1), P(0.5, 0.5, 2)));
  EXPECT_TRUE(g.segment_hits_interior(P(-1, -1, -1), P(2, 2, 2)));      // through two vertices
  EXPECT_TRUE(g.segment_hits_interior(P(0.5, -1, 0.5), P(0.5, 2, 0.5)));  // through face diagonals' edges
  EXPECT_FALSE(g.segment_hits_interior(P(-1, 0, 0), P(2, 0, 0)));      // along an edge
  EXPECT_FALSE(g.segment_hits_interior(P(0.2, 0.3, 1), P(0.8, 0.9, 1)));  // in a face
  EXPECT_FALSE(g.segment_hits_interior(P(2, 2, 2), P(3, 0, 0)));
}

// ---------------------------------------------------------------- verdicts

TEST(EscapeChecker, ConvexSquareSqueezeEscapes) {
  // Pinching the unit square: the fingers slide to two corners of one side
  // and meet, never wider than the square: escape at any level above the start.
  cp::EscapeProblem problem(square(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(0.5, -0.05), P(0.5, 1.05)};
  const auto r = cp::find_escape(problem, start, 1.15, budget(2.0));
  ASSERT_EQ(r.status, EscapeStatus::kEscaped) << r.detail;
  EXPECT_GE(r.path.size(), 2u);
  EXPECT_FALSE(problem.dense_problem(r.path, 1.15, 1e-3).has_value());
  EXPECT_EQ(r.planner, "RRTConnect");
}

TEST(EscapeChecker, CShapeSqueezeBelowAndAboveCritical) {
  cp::EscapeProblem problem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(1.1, 2.0), P(-0.1, 2.0)};  // dispersion 1.2 < sqrt(2)
  const auto path = caged_below_free_above(problem, start, 1.3, 1.8);
  ASSERT_FALSE(path.empty());
  // The path certifies an upper bound: its largest dispersion is below 1.8 and at least sqrt(2).
  double worst = 0.0;
  for (const auto& x : path) worst = std::max(worst, problem.dispersion_of(x));
  EXPECT_LT(worst, 1.8);
  EXPECT_GE(worst, kSqrt2 - 1e-6);
}

TEST(EscapeChecker, JarStretchBelowAndAboveCritical) {
  cp::EscapeProblem problem(jar(), 2, cp::distance_dispersion(), LevelMode::kStretch);
  const Placement start{P(1.05, 1.05), P(2.95, 2.95)};  // dispersion 2.69 > 2.332
  const auto path = caged_below_free_above(problem, start, 2.5, 2.0);
  ASSERT_FALSE(path.empty());
  double least = 1e9;
  for (const auto& x : path) least = std::min(least, problem.dispersion_of(x));
  EXPECT_GT(least, 2.0);
  EXPECT_LE(least, kJarCritical + 1e-6);
}

TEST(EscapeChecker, CubeSqueezeEscapes3D) {
  cp::EscapeProblem problem(cube(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(0.5, 0.5, -0.1), P(0.5, 0.5, 1.1)};
  const auto r = cp::find_escape(problem, start, 1.5, budget(2.0));
  ASSERT_EQ(r.status, EscapeStatus::kEscaped) << r.detail;
}

TEST(EscapeChecker, SameSeedSamePath) {
  cp::EscapeProblem problem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(1.1, 2.0), P(-0.1, 2.0)};
  for (const char* planner : {"RRTConnect", "RRT", "RRTstar"}) {
    auto o = budget(3.0, 42, planner);
    o.max_iterations = 200000;  // binds before the time limit would
    const auto a = cp::find_escape(problem, start, 1.6, o);
    (void)cp::find_escape(problem, start, 1.6, budget(0.2, 7, planner));  // unrelated history in between
    const auto b = cp::find_escape(problem, start, 1.6, o);
    ASSERT_EQ(a.status, EscapeStatus::kEscaped) << planner << ": " << a.detail;
    ASSERT_EQ(a.status, b.status) << planner;
    ASSERT_EQ(a.path.size(), b.path.size()) << planner;
    for (std::size_t k = 0; k < a.path.size(); ++k)
      for (int i = 0; i < 2; ++i) EXPECT_EQ(a.path[k][i], b.path[k][i]) << planner << " state " << k;
  }
}

TEST(EscapeChecker, ApproximateSolutionIsNeverAnEscape) {
  // RRT and RRTConnect (OMPL 1.5) report an approximate solution when the
  // budget runs out short of the goal: discarded, the verdict is not_found.
  cp::EscapeProblem problem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(1.1, 2.0), P(-0.1, 2.0)};
  for (const char* planner : {"RRT", "RRTConnect"}) {
    const auto r = cp::find_escape(problem, start, 1.3, budget(0.5, 3, planner));
    EXPECT_EQ(r.status, EscapeStatus::kNotFound) << planner << ": " << r.detail;
    EXPECT_NE(r.detail.find("approximate"), std::string::npos) << planner << ": " << r.detail;
    EXPECT_TRUE(r.path.empty());
  }
}

TEST(EscapeChecker, OtherPlannersRun) {
  cp::EscapeProblem problem(square(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(0.5, -0.05), P(0.5, 1.05)};
  for (const char* planner : {"rrt-connect", "RRT*", "RRT"}) {
    const auto r = cp::find_escape(problem, start, 1.3, budget(1.0, 5, planner));
    EXPECT_EQ(r.status, EscapeStatus::kEscaped) << planner << ": " << r.detail;
  }
  // BIT* and PRM are weaker on this problem: any verdict but inconclusive, and a valid path when escaped.
  for (const char* planner : {"BITstar", "PRM"}) {
    const auto r = cp::find_escape(problem, start, 1.3, budget(0.5, 1, planner));
    EXPECT_NE(r.status, EscapeStatus::kInconclusive) << planner << ": " << r.detail;
    if (r.status == EscapeStatus::kEscaped) {
      EXPECT_FALSE(problem.dense_problem(r.path, 1.3, 1e-3).has_value());
    }
    EXPECT_EQ(r.planner, std::string(planner));
  }
}

TEST(EscapeChecker, BadInputThrows) {
  cp::EscapeProblem problem(square(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const auto o = budget(0.1);
  EXPECT_THROW((void)cp::find_escape(problem, {P(0.5, 0.5), P(2, 2)}, 5.0, o), caging::InputError);  // finger 1 inside
  try {
    (void)cp::find_escape(problem, {P(2, 2), P(0.5, 0.5)}, 5.0, o);
    FAIL();
  } catch (const caging::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("finger 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)cp::find_escape(problem, {P(2, 2)}, 5.0, o), caging::InputError);              // one finger
  EXPECT_THROW((void)cp::find_escape(problem, {P(2, 2), P(3, 2)}, 0.5, o), caging::InputError);     // level violated
  EXPECT_THROW((void)cp::find_escape(problem, {P(2, 2), P(2, 2, 0)}, 5.0, o), caging::InputError);  // wrong size
  EXPECT_THROW((void)cp::find_escape(problem, {P(2, 2), P(3, 2)}, 5.0, budget(0.1, 1, "Dijkstra")), caging::InputError);
  EXPECT_THROW((void)cp::find_escape(problem, {P(2, 2), P(3, 2)}, 5.0, budget(0.0)), caging::InputError);
  EXPECT_THROW(cp::EscapeProblem(square(), 0, cp::distance_dispersion(), LevelMode::kSqueeze), caging::InputError);
}

TEST(EscapeChecker, StartInEscapeSet) {
  cp::EscapeProblem problem(square(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const auto r = cp::find_escape(problem, {P(3, 3), P(3.5, 3)}, 1.0, budget(0.1));
  EXPECT_EQ(r.status, EscapeStatus::kEscaped);
  EXPECT_EQ(r.path.size(), 1u);
}

TEST(EscapeChecker, ThreeFingersSqueezeSquare) {
  cp::EscapeProblem problem(square(), 3, cp::distance_dispersion(), LevelMode::kSqueeze);
  const Placement start{P(-0.1, 0.5), P(1.1, 0.5), P(0.5, 1.1)};
  const auto r = cp::find_escape(problem, start, 1.6, budget(2.0));
  EXPECT_EQ(r.status, EscapeStatus::kEscaped) << r.detail;
}

// ---------------------------------------------------------------- bisection, cross-check

TEST(EscapeChecker, BracketCShapeIsSound) {
  cp::EscapeProblem problem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  cp::BracketOptions o;
  o.escape = budget(0.4, 11);
  o.relative_tolerance = 0.1;
  const auto b = cp::bracket_critical_value(problem, {P(1.1, 2.0), P(-0.1, 2.0)}, o);
  ASSERT_TRUE(b.escape_level.has_value());
  EXPECT_GE(*b.escape_level, kSqrt2 - 1e-9);  // an escape below the true value is impossible
  EXPECT_LE(*b.escape_level, 2.0);
  EXPECT_LE(b.no_escape_level, *b.escape_level);
  EXPECT_FALSE(problem.dense_problem(b.path, *b.escape_level, 1e-3).has_value());
}

TEST(EscapeChecker, CrossCheckTrueAndWrongCriticalValue) {
  cp::EscapeProblem problem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  cp::CrossCheckOptions o;
  o.escape = budget(0.5, 2);
  o.eps = 0.1;
  o.perturbed = 1;
  cp::CageClaim claim{0, LevelMode::kSqueeze, kSqrt2, {P(1.1, 2.0), P(-0.1, 2.0)}};
  const auto good = cp::crosscheck_cage(problem, claim, o);
  EXPECT_EQ(good.consistency, cp::Verdict::kPass) << good.detail;
  EXPECT_EQ(good.consistency_runs, 2);
  EXPECT_EQ(good.tightness, cp::Verdict::kPass) << good.detail;

  claim.critical_value = 1.2 * kSqrt2;  // deliberately wrong
  o.eps = 0.02;
  o.escape.time_limit = 2.0;
  const auto bad = cp::crosscheck_cage(problem, claim, o);
  EXPECT_EQ(bad.consistency, cp::Verdict::kFail) << bad.detail;
  EXPECT_FALSE(bad.counterexample.empty());
}

// ---------------------------------------------------------------- boundary sampling, constraints, library dispersions

TEST(PlannerGeometry, BoundaryPointsLieOnTheBoundary) {
  const cp::ObjectGeometry square_geometry(square());
  const cp::ObjectGeometry cube_geometry(cube());
  EXPECT_NEAR(square_geometry.boundary_measure(), 4.0, 1e-12);
  EXPECT_NEAR(cube_geometry.boundary_measure(), 6.0, 1e-12);
  int bottom = 0;
  for (int a = 0; a < 40; ++a) {
    const double u = (a + 0.5) / 40.0;
    const Eigen::VectorXd p = square_geometry.boundary_point(u, 0.3, 0.0);
    EXPECT_LT(square_geometry.boundary_distance(p), 1e-12);
    const Eigen::VectorXd q = cube_geometry.boundary_point(u, 0.7, 0.6);  // folded onto the triangle
    EXPECT_LT(cube_geometry.boundary_distance(q), 1e-12);
    bottom += std::abs(p[1]) < 1e-12;
  }
  EXPECT_EQ(bottom, 10);  // uniform in arc length: a quarter of the perimeter
}

TEST(PlannerGeometry, CriticalPairsOfASquareAndACube) {
  // Square: 4 sides and 2 diagonals; no perpendicular foot falls strictly inside an edge.
  const cp::ObjectGeometry square_geometry(square());
  const auto& square_pairs = square_geometry.critical_pairs();
  ASSERT_EQ(square_pairs.size(), 6u);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(square_pairs[k].distance, 1.0, 1e-12);
  EXPECT_NEAR(square_pairs[5].distance, kSqrt2, 1e-12);
  // Cube: 28 vertex pairs (12 edges, 12 face diagonals, 4 space diagonals);
  // the vertex feet on the 6 face-diagonal edges of the other triangles, and
  // the edge pairs that cross (face diagonals of opposite faces, skew edges).
  const cp::ObjectGeometry cube_geometry(cube());
  const auto& cube_pairs = cube_geometry.critical_pairs();
  int vertex_pairs = 0;
  for (const auto& p : cube_pairs) {
    EXPECT_NEAR((p.a - p.b).norm(), p.distance, 1e-12);
    vertex_pairs += std::abs(p.distance - std::sqrt(3.0)) < 1e-12;
  }
  EXPECT_EQ(vertex_pairs, 4);  // only vertex-vertex pairs are sqrt 3 apart
  EXPECT_TRUE(std::is_sorted(cube_pairs.begin(), cube_pairs.end(),
                             [](const auto& x, const auto& y) { return x.distance < y.distance; }));
}

TEST(EscapeChecker, MaxDistanceConstraintActsLikeTheLevel) {
  // With no dispersion limit, maxdist |x1 - x2| <= d cages the C's bar exactly
  // when d < sqrt 2 (the squeezing critical distance).
  const Placement start{P(1.1, 2.0), P(-0.1, 2.0)};
  const cp::EscapeProblem tight(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze, {},
                                {{0, 1, 0.95 * kSqrt2}});
  EXPECT_EQ(cp::find_escape(tight, start, 100.0, budget(1.0, 3)).status, EscapeStatus::kNotFound);
  const cp::EscapeProblem loose(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze, {},
                                {{0, 1, 1.1 * kSqrt2}});
  const auto r = cp::find_escape(loose, start, 100.0, budget(2.0, 3));
  ASSERT_EQ(r.status, EscapeStatus::kEscaped) << r.detail;
  for (const auto& x : r.path) EXPECT_FALSE(loose.constraint_problem(x).has_value());
  EXPECT_TRUE(tight.placement_problem({P(-0.1, 2.0), P(2.0, 2.0)}, 100.0)->find("maxdist") != std::string::npos);
  EXPECT_THROW(cp::EscapeProblem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze, {}, {{0, 2, 1.0}}),
               caging::InputError);
  EXPECT_THROW(cp::EscapeProblem(c_shape(), 2, cp::distance_dispersion(), LevelMode::kSqueeze, {}, {{0, 1, -1.0}}),
               caging::InputError);
}

TEST(EscapeChecker, LibraryDispersionIsTheCoreValue) {
  const cp::Dispersion adj2 = cp::library_dispersion(caging::make_dispersion("adj2", 3));
  // Ring 1-2-3-1 with sides 3, 4, 5: 9 + 16 + 25.
  EXPECT_NEAR(adj2.value({P(0, 0), P(3, 0), P(3, 4)}), 50.0, 1e-12);
  EXPECT_EQ(adj2.name, "adj2");
  // Three fingers around the C's bar, adj2 level far above the start: escapes.
  const cp::EscapeProblem problem(c_shape(), 3, adj2, LevelMode::kSqueeze);
  const auto r = cp::find_escape(problem, {P(1.1, 2.0), P(-0.1, 2.0), P(-0.1, 2.5)}, 40.0, budget(2.0, 5));
  EXPECT_EQ(r.status, EscapeStatus::kEscaped) << r.detail;
}

// Caging by a dispersion inside an interval (chapter VII): the fingers keep
// floor <= distance < level. Crossing each other or collapsing breaks the
// floor; an escape from the jar's cavity still exists above it, along a
// path that never brings the fingers closer than the floor.
TEST(EscapeChecker, FloorKeepsTheDispersionInAnInterval) {
  cp::Dispersion floored = cp::distance_dispersion();
  floored.floor = 0.9;
  const cp::EscapeProblem free(jar(), 2, cp::distance_dispersion(), LevelMode::kSqueeze);
  const cp::EscapeProblem held(jar(), 2, floored, LevelMode::kSqueeze);
  const Placement a{P(1.5, 1.5), P(2.5, 1.5)}, swapped{P(2.5, 1.5), P(1.5, 1.5)};
  EXPECT_TRUE(free.motion_valid(a, swapped, 2.5, 0.01));
  EXPECT_FALSE(held.motion_valid(a, swapped, 2.5, 0.01));  // they meet halfway
  const Placement together{P(2.0, 2.0), P(2.0005, 2.0)};
  EXPECT_TRUE(free.in_escape_set(together, 2.5));   // collapsed
  EXPECT_FALSE(held.in_escape_set(together, 2.5));  // below the floor: not even a valid state
  EXPECT_NE(held.placement_problem(together, 2.5)->find("below the floor 0.9"), std::string::npos);
  cp::EscapeResult res;
  for (std::uint32_t seed = 1; seed <= 3 && res.status != EscapeStatus::kEscaped; ++seed)
    res = cp::find_escape(held, a, 2.5, budget(2.0, seed));
  ASSERT_EQ(res.status, EscapeStatus::kEscaped) << res.detail;
  EXPECT_FALSE(held.dense_problem(res.path, 2.5, 0.002).has_value());
  double closest = 1e9;
  for (const auto& x : res.path) closest = std::min(closest, (x[0] - x[1]).norm());
  EXPECT_GE(closest, 0.9);
}
