// Ghost fingers (thesis section 6.4): points that obey the finger
// constraints but never collide with the object, do not count in the
// dispersion or the exit test, and are never relabelled onto a real finger;
// the 3D hinge's axis is one. Checked against equivalent ghost-free problems,
// under rigid motions and scaling, on bad specs, and by the OMPL checker.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "caging/support/error.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/planners/escape.h"
#include "support/escape_bracket.h"
#include "caging/io/scene.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using test::c_shape;

FingerConstraint maxdist(int i, int j, double d) {
  FingerConstraint c;
  c.kind = FingerConstraint::Kind::kMaxDist;
  c.i = i, c.j = j, c.distance = d;
  return c;
}

Eigen::VectorXd pt(double x, double y) { return (Eigen::VectorXd(2) << x, y).finished(); }

// Even-odd point in polygon, strictly inside (not within 1e-9 of an edge).
bool strictly_inside(const std::vector<Vec2>& ring, const Eigen::VectorXd& p) {
  bool in = false;
  for (std::size_t a = 0, b = ring.size() - 1; a < ring.size(); b = a++) {
    const Vec2 u = ring[a], v = ring[b];
    const Vec2 d = v - u;
    const double t = std::clamp((Vec2(p(0), p(1)) - u).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((u + t * d - Vec2(p(0), p(1))).norm() < 1e-9) return false;
    if ((u.y() > p(1)) != (v.y() > p(1)) && p(0) < (v.x() - u.x()) * (p(1) - u.y()) / (v.y() - u.y()) + u.x()) in = !in;
  }
  return in;
}

// (critical value, representative dispersion) of every set, sorted: the
// order of sets with equal quality may follow node numbering.
std::vector<std::pair<double, double>> values(const CageResult& r) {
  std::vector<std::pair<double, double>> v;
  for (const auto& s : r.solution_sets) v.emplace_back(s.critical_value, s.representative_dispersion);
  std::sort(v.begin(), v.end());
  // Critical values equal up to rounding: order those by the representative's value.
  for (std::size_t a = 0; a < v.size();) {
    std::size_t b = a + 1;
    while (b < v.size() && v[b].first - v[a].first <= 1e-7 * std::max(1.0, v[a].first)) ++b;
    std::sort(v.begin() + static_cast<std::ptrdiff_t>(a), v.begin() + static_cast<std::ptrdiff_t>(b),
              [](const auto& x, const auto& y) { return x.second < y.second; });
    a = b;
  }
  return v;
}

void expect_same_values(const CageResult& a, const CageResult& b, double scale = 1.0) {
  const auto va = values(a), vb = values(b);
  ASSERT_EQ(va.size(), vb.size());
  for (std::size_t k = 0; k < va.size(); ++k) {
    EXPECT_NEAR(va[k].first * scale, vb[k].first, 1e-7 * std::max(1.0, vb[k].first)) << k;
    EXPECT_NEAR(va[k].second * scale, vb[k].second, 1e-7 * std::max(1.0, vb[k].second)) << k;
  }
}

// Two fingers and the distance: a ghost within 0.8 of both is exactly the
// constraint |x1 - x2| <= 1.6 (the midpoint is such a ghost, continuously).
NFingerOptions ghost_pair(double a) {
  NFingerOptions o;
  o.fingers = 2;
  o.dispersion = "distance";
  o.ghost_fingers = 1;
  o.constraints = {maxdist(0, 2, a), maxdist(1, 2, a)};
  return o;
}

TEST(GhostFinger, TwoFingersGhostThroughTheWallEqualsTheImpliedMaxdist) {
  const Object c = c_shape();
  const NFingerCaging ghost(c, ghost_pair(0.8));
  NFingerOptions plain;
  plain.fingers = 2;
  plain.dispersion = "distance";
  plain.constraints = {maxdist(0, 1, 1.6)};
  const NFingerCaging reference(c, plain);
  const auto& r = ghost.result();
  const auto& p = reference.result();
  ASSERT_EQ(r.solution_sets.size(), 1u);
  ASSERT_EQ(p.solution_sets.size(), 1u);
  EXPECT_EQ(r.fingers, 2);
  EXPECT_EQ(r.ghost_fingers, 1);
  const auto& s = r.solution_sets[0];
  // The C shape's cage: across a wall of thickness 1, up to the corner sqrt 2.
  EXPECT_NEAR(s.critical_value, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.representative_dispersion, 1.0, 1e-7);
  expect_same_values(r, p);
  ASSERT_EQ(s.representative.size(), 3u);  // two real fingers, then the ghost
  EXPECT_EQ(s.finger_cells.size(), 2u);    // regions for the real fingers only
  EXPECT_LE((s.representative[0] - s.representative[2]).norm(), 0.8 + 1e-9);
  EXPECT_LE((s.representative[1] - s.representative[2]).norm(), 0.8 + 1e-9);
  // Within 0.8 of two points 1 apart across the wall: the ghost is inside the
  // wall. Its workspace includes the object's interior.
  EXPECT_TRUE(strictly_inside(c.polygons[0], s.representative[2]))
      << s.representative[2].transpose();
  EXPECT_EQ(ghost.numerical_failures(), 0);
}

TEST(GhostFinger, NeverCountsInTheDispersionAndQueriesTakeItLast) {
  const Object c = c_shape();
  NFingerOptions o;
  o.fingers = 3;
  o.dispersion = "adj2";
  o.ghost_fingers = 1;
  o.constraints = {maxdist(0, 3, 0.75), maxdist(1, 3, 0.75)};
  const NFingerCaging ghost(c, o);
  NFingerOptions plain = o;
  plain.ghost_fingers = 0;
  plain.constraints = {maxdist(0, 1, 1.5)};
  const NFingerCaging reference(c, plain);
  ASSERT_GT(ghost.result().solution_sets.size(), 0u);
  expect_same_values(ghost.result(), reference.result());
  const auto adj2 = make_dispersion("adj2", 3);
  for (const auto& s : ghost.result().solution_sets) {
    ASSERT_EQ(s.representative.size(), 4u);
    Eigen::MatrixXd x(2, 3);
    for (int i = 0; i < 3; ++i) x.col(i) = s.representative[i];
    EXPECT_NEAR(s.representative_dispersion, adj2->value(x), 1e-9);
    // The answer does not depend on where the ghost is, as long as the
    // constraints hold: the representative's ghost and the midpoint.
    Placement moved = s.representative;
    moved[3] = 0.5 * (moved[0] + moved[1]);
    const auto a = ghost.query(s.representative), b = ghost.query(moved);
    EXPECT_TRUE(a.caged);
    EXPECT_EQ(a.caged, b.caged);
    EXPECT_EQ(a.solution_set, b.solution_set);
    EXPECT_DOUBLE_EQ(a.dispersion, b.dispersion);
    EXPECT_NEAR(a.dispersion, s.representative_dispersion, 1e-9);
    // The same real fingers answer as in the ghost-free problem.
    const auto r = reference.query(Placement(s.representative.begin(), s.representative.begin() + 3));
    EXPECT_EQ(a.caged, r.caged);
    EXPECT_NEAR(*a.critical_value, *r.critical_value, 1e-7);
    // A ghost too far from finger 1 violates the constraint: not caged.
    moved[3] = moved[0] + pt(0.76, 0.0);
    EXPECT_FALSE(ghost.query(moved).caged);
  }
  // A ghost inside the object is a valid placement; the real fingers are not.
  Placement across{pt(3.0, 0.5 - 0.6), pt(3.0, 0.5 + 0.6), pt(2.0, 2.0), pt(3.0, 0.5)};
  EXPECT_NO_THROW((void)ghost.query(across));
  across[2] = pt(0.5, 0.5);
  EXPECT_THROW((void)ghost.query(across), InputError);
  // Wrong size: the ghost is required.
  EXPECT_THROW((void)ghost.query(Placement{pt(3, -0.5), pt(3, 1.5), pt(2, 2)}), InputError);
}

TEST(GhostFinger, InvariantUnderRigidMotionAndScaling) {
  const Object c = c_shape();
  const double s = 2.5, angle = 0.7;
  const Eigen::Rotation2Dd rot(angle);
  Object moved = c;
  for (auto& v : moved.polygons[0]) v = s * (rot * v) + Vec2(-3.0, 11.0);
  NFingerOptions o;
  o.fingers = 3;
  o.dispersion = "adj2";
  o.ghost_fingers = 1;
  o.constraints = {maxdist(0, 3, 0.75), maxdist(1, 3, 0.75)};
  NFingerOptions scaled = o;
  scaled.constraints = {maxdist(0, 3, 0.75 * s), maxdist(1, 3, 0.75 * s)};
  const auto a = NFingerCaging(c, o).result();
  const auto b = NFingerCaging(moved, scaled).result();
  ASSERT_GT(a.solution_sets.size(), 0u);
  expect_same_values(a, b, s * s);  // adj2 scales with the square
}

// The roadmap's size for a setting (the run is stopped before it is built).
RoadmapSize size_of(const Object& o, NFingerOptions opt) {
  RoadmapSize seen;
  opt.before_roadmap = [&](const RoadmapSize& size) {
    seen = size;
    throw std::runtime_error("sized");
  };
  try {
    (void)NFingerCaging(o, opt);
  } catch (const std::runtime_error&) {
  }
  return seen;
}

TEST(HingeAxis, ExpandsToFiveFixedDistancesWithANewGhost) {
  int ghosts = 0;
  const auto c = parse_constraint("hinge 1 2 3 0.8 0.6 0.5", 3, &ghosts);
  EXPECT_EQ(ghosts, 1);
  ASSERT_EQ(c.size(), 10u);  // five fixed distances, each a maxdist and a mindist
  std::vector<std::tuple<int, int, double>> fixed;
  for (std::size_t k = 0; k < c.size(); k += 2) {
    EXPECT_EQ(c[k].kind, FingerConstraint::Kind::kMaxDist);
    EXPECT_EQ(c[k + 1].kind, FingerConstraint::Kind::kMinDist);
    EXPECT_EQ(c[k].distance, c[k + 1].distance);
    EXPECT_FALSE(c[k].hinge_axis_spec.empty());
    fixed.emplace_back(c[k].i, c[k].j, c[k].distance);
  }
  const std::vector<std::tuple<int, int, double>> expected{
      {0, 1, 0.8}, {1, 2, 0.6}, {1, 3, 0.5}, {0, 3, std::sqrt(0.89)}, {2, 3, std::sqrt(0.61)}};
  ASSERT_EQ(fixed.size(), expected.size());
  for (std::size_t k = 0; k < fixed.size(); ++k) {
    EXPECT_EQ(std::get<0>(fixed[k]), std::get<0>(expected[k])) << k;
    EXPECT_EQ(std::get<1>(fixed[k]), std::get<1>(expected[k])) << k;
    EXPECT_NEAR(std::get<2>(fixed[k]), std::get<2>(expected[k]), 1e-15) << k;
  }
  // A second hinge gets the next ghost; ghosts may be named once declared.
  const auto d = parse_constraint("hinge 3 2 1 0.6 0.8 0.5 pieces=12", 3, &ghosts);
  EXPECT_EQ(ghosts, 2);
  EXPECT_EQ(d[4].j, 4);
  EXPECT_EQ(parse_constraint("maxdist 4 5 1", 3, &ghosts)[0].j, 4);
  // The ball-joint form adds no ghost.
  EXPECT_EQ(parse_constraint("hinge 1 2 3 0.8 0.6", 3, &ghosts).size(), 4u);
  EXPECT_EQ(ghosts, 2);
  // A scene: "value": [RA, RB, H] after one declared ghost makes ghost 5; the
  // axis's constraints keep their tag (none goes to the untagged maxdists).
  (void)test::write("c_scene_obj.json",
                    R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})");
  const Scene scene = load_scene(test::write("hinge_scene.json", R"({"object": "c_scene_obj.json", "fingers": 3,
      "ghost_fingers": 1, "constraints": [{"type": "maxdist", "fingers": [1, 4], "value": 1},
                                          {"type": "hinge", "fingers": [1, 2, 3], "value": [0.8, 0.6, 0.5]}]})"));
  EXPECT_EQ(scene.ghost_fingers, 2);
  EXPECT_EQ(scene.max_distances.size(), 1u);
  ASSERT_EQ(scene.constraints.size(), 10u);
  EXPECT_EQ(scene.constraints[4].j, 4);
}

TEST(HingeAxis, APrivateAxisCostsNothingAndASharedOneIsKept) {
  // A hinge's own axis takes nothing from the real fingers (see
  // private_hinge_axes): the roadmap is the ball joint's. A ghost named by
  // another constraint is a variable with its three mindist slots.
  const Object o = test::canonical("convex_polyhedron.off");
  NFingerOptions ball;
  ball.fingers = 3;
  int ghosts = 0;
  ball.constraints = parse_constraint("hinge 1 2 3 0.8 0.6", 3, &ghosts);
  NFingerOptions axis = ball;
  axis.constraints = parse_constraint("hinge 1 2 3 0.8 0.6 0.5", 3, &axis.ghost_fingers);
  NFingerOptions shared = axis;
  shared.constraints.push_back(maxdist(0, 3, 5.0));  // names the ghost
  const RoadmapSize a = size_of(o, ball), b = size_of(o, axis), c = size_of(o, shared);
  EXPECT_GT(a.configuration_cells, 0.0);
  EXPECT_EQ(a.configuration_cells, b.configuration_cells);
  EXPECT_EQ(a.subproblems, b.subproblems);
  EXPECT_NEAR(c.configuration_cells / a.configuration_cells, 12.0 * 12.0 * 12.0, 1e-6);
}

TEST(HingeAxis, EveryBallJointPlacementHasAnAxisMeetingAllFiveDistances) {
  // Why a private axis is reduced exactly: for every placement with the two
  // link lengths (parallel and opposite links included) the axis point
  // satisfies the other three distances.
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  auto unit = [&] { return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized(); };
  const double ra = 0.8, rb = 1.3, h = 0.45;
  for (int t = 0; t < 1000; ++t) {
    const Eigen::Vector3d xj(g(rng), g(rng), g(rng)), a = unit();
    const Eigen::Vector3d b = t % 10 == 0 ? a : t % 10 == 1 ? Eigen::Vector3d(-a) : unit();
    const Eigen::Vector3d xi = xj + ra * a, xk = xj + rb * b;
    const Eigen::Vector3d xg = hinge_axis_point(xi, xj, xk, h);
    EXPECT_NEAR((xg - xj).norm(), h, 1e-12);
    EXPECT_NEAR((xg - xi).norm(), std::sqrt(ra * ra + h * h), 1e-12);
    EXPECT_NEAR((xg - xk).norm(), std::sqrt(rb * rb + h * h), 1e-12);
  }
}

// A hinge whose joint is a ghost: two real fingers, each on a link of length
// 0.8 to the ghost joint. Such a joint exists exactly when |x1 - x2| <= 1.6,
// and follows any motion of the fingers (the links' circles meet in two
// points that vary continuously and merge only at 1.6), so the equivalent
// problem is the maximum distance 1.6 (GhostFinger's first test): one cage,
// critical value sqrt 2. The hinge's fixed lengths are maxdist + mindist;
// the mindist's convex pieces hold more than the exact annulus, which can only
// add escapes: the hinge's sets lie in the equivalent cage, at most as
// tight, and this one is still attained (the corner pinch needs no slack).
TEST(Hinge, AGhostJointComputesTheCagesOfTwiceTheLinkLength) {
  const Object c = c_shape();
  const double link = 0.8;
  const int pieces = 6;
  NFingerOptions hinge;
  hinge.fingers = 2;
  hinge.dispersion = "distance";
  hinge.ghost_fingers = 1;
  int ghosts = 1;
  hinge.constraints = parse_constraint("hinge 1 3 2 0.8 0.8 pieces=6", 2, &ghosts);
  ASSERT_EQ(hinge.constraints.size(), 4u);  // two fixed distances
  EXPECT_EQ(ghosts, 1);
  const NFingerCaging jointed(c, hinge);
  NFingerOptions plain;
  plain.fingers = 2;
  plain.dispersion = "distance";
  plain.constraints = {maxdist(0, 1, 2 * link)};
  const NFingerCaging reference(c, plain);
  ASSERT_EQ(reference.result().solution_sets.size(), 1u);
  const auto& cage = reference.result().solution_sets[0];
  EXPECT_NEAR(cage.critical_value, std::sqrt(2.0), 1e-9);
  const auto& sets = jointed.result().solution_sets;
  ASSERT_EQ(sets.size(), 1u);
  const auto& s = sets[0];
  EXPECT_NEAR(s.critical_value, std::sqrt(2.0), 1e-7);
  EXPECT_GE(s.representative_dispersion, cage.representative_dispersion - 1e-9);
  EXPECT_LT(s.representative_dispersion, s.critical_value);
  ASSERT_EQ(s.representative.size(), 3u);
  // The links: exact maxdist, the mindist down to its pieces' inradius.
  for (int f : {0, 1}) {
    const double length = (s.representative[f] - s.representative[2]).norm();
    EXPECT_LE(length, link + 1e-9) << f;
    EXPECT_GE(length, link * std::cos(std::numbers::pi / pieces) - 1e-9) << f;
  }
  // Its real fingers are in the equivalent problem's cage, no less tightly.
  const auto q = reference.query(Placement(s.representative.begin(), s.representative.begin() + 2));
  ASSERT_TRUE(q.caged);
  EXPECT_EQ(*q.solution_set, cage.id);
  EXPECT_GE(*q.critical_value, s.critical_value - 1e-9);
  EXPECT_EQ(jointed.numerical_failures(), 0);
}

TEST(HingeAxis, BadSpecsAreOneLineErrors) {
  int ghosts = 0;
  auto message = [&](const std::string& s, int* g) {
    try {
      (void)parse_constraint(s, 3, g);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("hinge 1 2 3 1 1 0", &ghosts).find("axis length H must be a positive"), std::string::npos);
  EXPECT_NE(message("hinge 1 2 3 1 1 -2", &ghosts).find("positive"), std::string::npos);
  EXPECT_NE(message("hinge 1 2 3 1 1 0.5 7", &ghosts).find("expected"), std::string::npos);
  EXPECT_NE(message("hinge 1 2 3 1 1 0.5", nullptr).find("ghost"), std::string::npos);
  ghosts = 1;
  EXPECT_NE(message("maxdist 1 5 1", &ghosts).find("from 1 to 4 (1 of them ghost fingers)"), std::string::npos);
  EXPECT_EQ(ghosts, 1);
  // In 2D the axis is refused (there it would force the links onto a line).
  NFingerOptions o;
  o.fingers = 3;
  o.constraints = parse_constraint("hinge 1 2 3 1 1 0.5", 3, &o.ghost_fingers);
  try {
    (void)NFingerCaging(c_shape(), o);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("for 3D objects"), std::string::npos) << e.what();
  }
  // A ghost no maxdist ties to a real finger.
  NFingerOptions loose;
  loose.fingers = 2;
  loose.dispersion = "distance";
  loose.ghost_fingers = 1;
  loose.constraints = {maxdist(0, 1, 3.0)};
  EXPECT_THROW((void)NFingerCaging(c_shape(), loose), InputError);
  loose.constraints = {maxdist(0, 3, 3.0)};  // out of range
  EXPECT_THROW((void)NFingerCaging(c_shape(), loose), InputError);
}

TEST(HingeAxis, CliAndSceneErrorsExitTwoWithOneLine) {
  const auto object = test::write("c_ghost.json",
                                  R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})");
  for (const std::string args :
       {"--constraint 'hinge 1 2 3 1 1 0.5'", "--constraint 'hinge 1 2 3 1 1 0'", "--ghost-fingers 1",
        "--ghost-fingers 1 --constraint 'maxdist 1 5 1'", "--ghost-fingers 9 --constraint 'maxdist 1 4 1'"}) {
    const auto r = test::run("cages " + object + " --fingers 3 --mode squeeze " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
  const auto scene = test::write("ghost_scene.json", R"({"object": "c_ghost.json", "fingers": 2, "ghost_fingers": 1,
      "dispersion": {"name": "distance"}, "mode": "squeeze",
      "constraints": [{"type": "maxdist", "fingers": [1, 3], "value": 0.8},
                      {"type": "maxdist", "fingers": [2, 3], "value": 0.8}]})");
  const auto ok = test::run("cages " + scene);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("ghost fingers: 1"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("ghost:("), std::string::npos) << ok.out;
  const auto bad = test::write("ghost_bad.json", R"({"object": "c_ghost.json", "fingers": 2, "ghost_fingers": -1})");
  const auto r = test::run("cages " + bad);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("ghost_fingers"), std::string::npos) << r.err;
  // Physics cannot model a ghost.
  const auto v = test::run("validate " + scene);
  EXPECT_EQ(v.code, 2) << v.err;
}

TEST(GhostFinger, OmplFindsNoEscapeBelowTheCriticalValueAndOneAbove) {
  const Object c = c_shape();
  const auto r = NFingerCaging(c, ghost_pair(0.8)).result();
  ASSERT_EQ(r.solution_sets.size(), 1u);
  const auto& s = r.solution_sets[0];
  namespace cp = caging::planners;
  // Three fingers for the checker, the last a ghost: it skips collisions and
  // the escape test, and the dispersion sees the real two.
  const cp::EscapeProblem problem(c, 3, cp::distance_dispersion(), cp::LevelMode::kSqueeze, {},
                                  {{0, 2, 0.8}, {1, 2, 0.8}}, {}, 1);
  EXPECT_EQ(problem.real_fingers(), 2);
  EXPECT_FALSE(problem.placement_problem(s.representative, s.critical_value).has_value());
  EXPECT_NEAR(problem.dispersion_of(s.representative), s.representative_dispersion, 1e-9);
  const auto path = test::expect_escape_only_above(problem, s.representative, s.critical_value);
  ASSERT_FALSE(path.empty());
  for (const auto& x : path) {
    EXPECT_LE((x[0] - x[2]).norm(), 0.8 + 1e-12);
    EXPECT_LE((x[1] - x[2]).norm(), 0.8 + 1e-12);
  }
  // A real finger inside the object is refused, a ghost there is not.
  EXPECT_TRUE(problem.placement_problem({pt(0.5, 2), pt(-0.5, 2), pt(0, 2)}, 10.0).has_value());
  EXPECT_FALSE(problem.placement_problem({pt(-0.2, 2), pt(1.2, 2), pt(0.5, 2)}, 10.0).has_value());
}

}  // namespace
}  // namespace caging
