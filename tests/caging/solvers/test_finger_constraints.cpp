// Finger constraints of chapters IV and VI: mindist by convex pieces (the
// over-approximation that keeps cages safe), between, hinge, toggleable
// maxdist (two passes), parsing, and an independent OMPL check of a mindist cage.
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "caging/support/error.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/planners/escape.h"
#include "support/escape_bracket.h"
#include "caging/io/result_json.h"
#include "caging/io/scene.h"
#include "support/scratch_cli.h"
#include "support/shapes_3d.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using test::c_shape;
using test::polygon_object;
const double kSqrt2 = std::sqrt(2.0);

NFingerOptions two_fingers(std::vector<FingerConstraint> constraints) {
  NFingerOptions o;
  o.fingers = 2;
  o.dispersion = "distance";
  o.constraints = std::move(constraints);
  return o;
}
FingerConstraint mindist(int i, int j, double d, int pieces = 12) {
  FingerConstraint c;
  c.kind = FingerConstraint::Kind::kMinDist;
  c.i = i, c.j = j, c.distance = d, c.pieces = pieces;
  return c;
}
FingerConstraint maxdist(int i, int j, double d, bool toggleable) {
  FingerConstraint c;
  c.kind = FingerConstraint::Kind::kMaxDist;
  c.i = i, c.j = j, c.distance = d, c.toggleable = toggleable;
  return c;
}
Placement placement(std::initializer_list<std::pair<double, double>> points) {
  Placement p;
  for (const auto& [x, y] : points) p.push_back((Eigen::VectorXd(2) << x, y).finished());
  return p;
}

TEST(MinDistPieces, SandwichTheExactConstraint) {
  // Union of pieces contains {|D| >= r} and lies in {|D| >= offset}, with
  // offset = r cos(pi/N) (2D) or r * 0.7946544723 (3D), and the bound is tight.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  const double r = 0.8;
  for (int dim : {2, 3}) {
    for (int n : dim == 2 ? std::vector<int>{8, 12, 16} : std::vector<int>{12}) {
      const MinDistPieces p = mindist_pieces(dim, r, n);
      ASSERT_EQ(static_cast<int>(p.normals.size()), n);
      const double expected = dim == 2 ? r * std::cos(std::numbers::pi / n) : r * 0.79465447229176612;
      EXPECT_NEAR(p.offset, expected, 1e-12);
      for (int k = 0; k < 20000; ++k) {
        Eigen::VectorXd d(dim);
        for (int a = 0; a < dim; ++a) d(a) = u(rng);
        bool in_some = false;
        for (const auto& nq : p.normals) in_some = in_some || nq.dot(d) >= p.offset;
        if (d.norm() >= r) {
          EXPECT_TRUE(in_some) << d.transpose();
        }
        if (in_some) {
          EXPECT_GE(d.norm(), p.offset - 1e-12);
        }
      }
      // Tight: the foot of piece 0 has norm offset.
      EXPECT_NEAR((p.offset * p.normals[0]).norm(), p.offset, 1e-12);
      // Negation maps pieces onto pieces (even N and 3D).
      for (int q = 0; q < n; ++q)
        if (p.negated[q] >= 0) {
          EXPECT_NEAR((p.normals[q] + p.normals[p.negated[q]]).norm(), 0.0, 1e-12);
        }
    }
  }
  EXPECT_LT(1.0 - std::cos(std::numbers::pi / 12), 0.035);  // 12 pieces: under 3.5 % closer than asked
  EXPECT_THROW((void)mindist_pieces(3, 1.0, 8), InputError);
  EXPECT_THROW((void)mindist_pieces(2, 1.0, 2), InputError);
}

// The C shape's only two-finger squeezing cage straddles the back wall
// (thickness 1) with critical distance sqrt 2: the outer finger must pass the
// corner (0, 4) while the inner one is at best at (1, 3).
TEST(NFingerMinDist, NeverBindingGivesExactlyTheUnconstrainedResult) {
  const auto free = NFingerCaging(c_shape(), two_fingers({})).result();
  const auto mild = NFingerCaging(c_shape(), two_fingers({mindist(0, 1, 0.1)})).result();
  ASSERT_EQ(free.solution_sets.size(), 1u);
  ASSERT_EQ(mild.solution_sets.size(), 1u);
  EXPECT_NEAR(free.solution_sets[0].critical_value, kSqrt2, 1e-9);
  EXPECT_NEAR(mild.solution_sets[0].critical_value, free.solution_sets[0].critical_value, 1e-9);
  EXPECT_NEAR(mild.solution_sets[0].representative_dispersion, 1.0, 1e-9);
}

TEST(NFingerMinDist, BindingHandCase) {
  // mindist 1.3: the cage stays (the bottleneck at the corner is sqrt 2 > 1.3)
  // and the least placement is the wall crossing stretched to exactly 1.3.
  const auto r = NFingerCaging(c_shape(), two_fingers({mindist(0, 1, 1.3)})).result();
  ASSERT_EQ(r.solution_sets.size(), 1u);
  const auto& s = r.solution_sets[0];
  EXPECT_NEAR(s.critical_value, kSqrt2, 1e-9);
  EXPECT_NEAR(s.representative_dispersion, 1.3, 1e-7);
  EXPECT_GE((s.representative[0] - s.representative[1]).norm(), 1.3 - 1e-9);  // the user's constraint holds
  // Fewer pieces: the same cage (the pieces only change the approximation).
  const auto r8 = NFingerCaging(c_shape(), two_fingers({mindist(0, 1, 1.3, 8)})).result();
  ASSERT_EQ(r8.solution_sets.size(), 1u);
  EXPECT_NEAR(r8.solution_sets[0].critical_value, kSqrt2, 1e-9);
}

TEST(NFingerMinDist, ForbiddingTheOnlyCageRemovesIt) {
  // |x1 - x2| >= 1.5 > sqrt 2: no placement of the cage satisfies it.
  for (int pieces : {8, 12, 16}) {
    const auto r = NFingerCaging(c_shape(), two_fingers({mindist(0, 1, 1.5, pieces)})).result();
    EXPECT_EQ(r.solution_sets.size(), 0u) << pieces;
  }
}

TEST(NFingerMinDist, WiderThanTheExitSlabsIsRefused) {
  // The half-plane exits hold formations up to 3 object radii wide; a wider
  // minimum distance would leave no exit inside the box, and every placement
  // would look caged. Refused, with the limit in the message.
  try {
    (void)NFingerCaging(c_shape(), two_fingers({mindist(0, 1, 100.0)}));
    FAIL() << "a 100-unit mindist on the C shape was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("3 object radii"), std::string::npos) << e.what();
  }
}

TEST(NFingerMinDist, InvariantUnderRigidMotionScalingAndRelabelling) {
  // Rotation by 90 degrees (a multiple of 2 pi / 12, so the pieces map onto
  // themselves), scaling by 2 and a translation.
  std::vector<Vec2> ring;
  const Object c = c_shape();  // kept: a range over a temporary's member dangles
  for (const auto& v : c.polygons[0]) ring.push_back(Vec2(-2.0 * v.y() + 5.0, 2.0 * v.x() - 3.0));
  const Object moved = polygon_object({ring});
  const auto r = NFingerCaging(moved, two_fingers({mindist(1, 0, 2.6)})).result();  // relabelled: (2, 1)
  ASSERT_EQ(r.solution_sets.size(), 1u);
  EXPECT_NEAR(r.solution_sets[0].critical_value, 2.0 * kSqrt2, 1e-8);
  EXPECT_NEAR(r.solution_sets[0].representative_dispersion, 2.6, 1e-7);
}

TEST(NFingerMinDist, QueryChecksTheExactConstraint) {
  const NFingerCaging cage(c_shape(), two_fingers({mindist(0, 1, 1.3)}));
  const auto in = cage.query(placement({{-0.2, 2.0}, {1.15, 2.0}}));  // 1.35 apart across the wall
  EXPECT_TRUE(in.caged);
  ASSERT_TRUE(in.critical_value.has_value());
  EXPECT_NEAR(*in.critical_value, kSqrt2, 1e-9);
  // 1.28 apart: inside the pieces' approximation (>= 1.3 cos 15 deg), but not
  // the user's constraint: not caged by it.
  EXPECT_FALSE(cage.query(placement({{-0.1, 2.0}, {1.18, 2.0}})).caged);
}

TEST(NFingerMinDist, ThreeFingersOneAndTwoThreadsGiveIdenticalJson) {
  NFingerOptions o;
  o.fingers = 3;
  o.dispersion = "adj2";
  o.constraints = {mindist(0, 1, 0.5)};
  o.threads = 1;
  const auto a = cages_to_json(NFingerCaging(c_shape(), o).result(), "c", false).dump();
  o.threads = 2;
  const auto b = cages_to_json(NFingerCaging(c_shape(), o).result(), "c", false).dump();
  EXPECT_EQ(a, b);
  const auto r = NFingerCaging(c_shape(), o).result();
  EXPECT_GT(r.solution_sets.size(), 0u);
  for (const auto& s : r.solution_sets) {
    EXPECT_GE((s.representative[0] - s.representative[1]).norm(), 0.5 - 1e-9);
    EXPECT_GT(s.quality, 0.0);
  }
}

TEST(NFingerMinDist, OddPieceCountsKeepTheRingReflectionWhateverTheOrientation) {
  // Three fingers adj2, mindist on the ring pairs (1, 2) and (2, 3) with 3
  // pieces (no opposite faces). The reflection 1 <-> 3 maps pair (1, 2) onto
  // (3, 2): written as "2 3" it is reversed, and without orienting the slots
  // the mirrored cages were not merged. Both spellings now give the same
  // sets, and every set holds the mirror image of its representative.
  auto options = [](int a, int b) {
    NFingerOptions o;
    o.fingers = 3;
    o.dispersion = "adj2";
    o.constraints = {mindist(0, 1, 0.5, 3), mindist(a, b, 0.5, 3)};
    return o;
  };
  const NFingerCaging forward(c_shape(), options(1, 2)), reversed(c_shape(), options(2, 1));
  const auto& f = forward.result().solution_sets;
  const auto& r = reversed.result().solution_sets;
  ASSERT_GT(f.size(), 0u);
  ASSERT_EQ(f.size(), r.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    EXPECT_EQ(f[k].critical_value, r[k].critical_value) << k;
    EXPECT_EQ(f[k].representative_dispersion, r[k].representative_dispersion) << k;
    const Placement mirror{f[k].representative[2], f[k].representative[1], f[k].representative[0]};
    const auto a = forward.query(f[k].representative), b = forward.query(mirror);
    ASSERT_TRUE(a.caged) << k;
    ASSERT_TRUE(b.caged) << k;
    EXPECT_EQ(*a.solution_set, *b.solution_set) << k;
  }
  std::cout << "C shape, 3 fingers adj2, two mindist 0.5 with 3 pieces: " << f.size() << " sets\n";
}

TEST(NFingerBetween, RepresentativesLieOnTheSegment) {
  NFingerOptions o;
  o.fingers = 3;
  o.dispersion = "adj2";
  FingerConstraint b;
  b.kind = FingerConstraint::Kind::kBetween;
  b.i = 0, b.j = 1, b.k = 2, b.ratio = 0.5;
  o.constraints = {b};
  const auto r = NFingerCaging(c_shape(), o).result();
  ASSERT_GT(r.solution_sets.size(), 0u);
  for (const auto& s : r.solution_sets)
    EXPECT_NEAR((s.representative[2] - 0.5 * (s.representative[0] + s.representative[1])).norm(), 0.0, 1e-7);
  // Translation and scaling: the same counts, critical values x 4 (adj2).
  std::vector<Vec2> ring;
  const Object c = c_shape();  // kept: a range over a temporary's member dangles
  for (const auto& v : c.polygons[0]) ring.push_back(Vec2(2.0 * v.x() + 1.0, 2.0 * v.y() - 7.0));
  const auto m = NFingerCaging(polygon_object({ring}), o).result();
  ASSERT_EQ(m.solution_sets.size(), r.solution_sets.size());
  for (std::size_t k = 0; k < r.solution_sets.size(); ++k)
    EXPECT_NEAR(m.solution_sets[k].critical_value, 4.0 * r.solution_sets[k].critical_value,
                1e-7 * m.solution_sets[k].critical_value);
}

TEST(NFingerToggleable, DiffersFromAlwaysActiveOnTheHandCase) {
  // maxdist 1.2 < sqrt 2. Always active: the fingers can never get to both
  // sides of the wall, so there is no cage. Toggleable: placed across the
  // wall first, once the constraint is on they can never pass the corner:
  // a cage at every dispersion (unbounded).
  const auto always = NFingerCaging(c_shape(), two_fingers({maxdist(0, 1, 1.2, false)}));
  EXPECT_EQ(always.result().solution_sets.size(), 0u);
  const NFingerCaging toggle(c_shape(), two_fingers({maxdist(0, 1, 1.2, true)}));
  ASSERT_EQ(toggle.result().solution_sets.size(), 1u);
  EXPECT_TRUE(std::isinf(toggle.result().solution_sets[0].critical_value));
  EXPECT_NEAR(toggle.result().solution_sets[0].representative_dispersion, 1.0, 1e-9);
  const auto q = toggle.query(placement({{-0.05, 2.0}, {1.05, 2.0}}));
  EXPECT_TRUE(q.caged);
  EXPECT_FALSE(always.query(placement({{-0.05, 2.0}, {1.05, 2.0}})).caged);
  EXPECT_FALSE(toggle.query(placement({{-0.5, 2.0}, {1.05, 2.0}})).caged);  // 1.55 apart: violates it
  // JSON: null critical value, "unbounded": true.
  const auto j = cages_to_json(toggle.result(), "c", false);
  EXPECT_TRUE(j["solution_sets"][0]["critical_value"].is_null());
  EXPECT_TRUE(j["solution_sets"][0]["unbounded"].get<bool>());
  // maxdist 1.5 > sqrt 2: toggleable and always active give the same cage.
  const auto a = NFingerCaging(c_shape(), two_fingers({maxdist(0, 1, 1.5, false)})).result();
  const auto t = NFingerCaging(c_shape(), two_fingers({maxdist(0, 1, 1.5, true)})).result();
  ASSERT_EQ(a.solution_sets.size(), 1u);
  ASSERT_EQ(t.solution_sets.size(), 1u);
  EXPECT_NEAR(a.solution_sets[0].critical_value, kSqrt2, 1e-9);
  EXPECT_NEAR(t.solution_sets[0].critical_value, kSqrt2, 1e-9);
}

TEST(ParseConstraint, AllKindsAndPreciseErrors) {
  auto one = [](const std::string& s, int n = 3) { return parse_constraint(s, n); };
  auto c = one("mindist 1 3 0.5 pieces=8");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, FingerConstraint::Kind::kMinDist);
  EXPECT_EQ(c[0].i, 0);
  EXPECT_EQ(c[0].j, 2);
  EXPECT_EQ(c[0].pieces, 8);
  EXPECT_EQ(one("mindist 1 2 0.5")[0].pieces, 12);
  EXPECT_TRUE(one("maxdist 1 2 2 toggleable")[0].toggleable);
  EXPECT_FALSE(one("maxdist 1 2 2 always")[0].toggleable);
  c = one("between 1 2 3 0.25");
  EXPECT_EQ(c[0].kind, FingerConstraint::Kind::kBetween);
  EXPECT_EQ(c[0].k, 2);
  EXPECT_DOUBLE_EQ(c[0].ratio, 0.25);
  EXPECT_DOUBLE_EQ(one("between 1 2 3")[0].ratio, 0.5);
  EXPECT_EQ(one("hinge 1 2 3 1.5 2")[0].kind, FingerConstraint::Kind::kMaxDist);
  EXPECT_EQ(one("hinge 1 2 3 1.5 2").size(), 4u);
  auto message = [&](const std::string& s) {
    try {
      (void)one(s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("mindist 1 1 0.5").find("must differ"), std::string::npos);
  EXPECT_NE(message("mindist 1 2 -1").find("positive"), std::string::npos);
  EXPECT_NE(message("mindist 1 2 0.5 pieces=2").find("pieces"), std::string::npos);
  EXPECT_NE(message("mindist 1 4 0.5").find("from 1 to 3"), std::string::npos);
  EXPECT_NE(message("between 1 2 2").find("three fingers"), std::string::npos);
  EXPECT_NE(message("between 1 2 3 1.5").find("strictly between"), std::string::npos);
  EXPECT_NE(message("maxdist 1 2 1 sometimes").find("toggleable"), std::string::npos);
  EXPECT_NE(message("hinge 1 2 3 1").find("expected"), std::string::npos);
  EXPECT_NE(message("wedge 1 2 3").find("unknown type"), std::string::npos);
  EXPECT_NE(message("mindist 1 2 abc").find("not a number"), std::string::npos);
}

TEST(SceneConstraints, JsonListAcceptsEveryKind) {
  const auto object = test::write("c_object.json",
                                  R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})");
  const auto scene_path = test::write("c_scene.json", R"({"object": "c_object.json", "fingers": 3, "constraints": [
    {"type": "maxdist", "fingers": [1, 2], "value": 3, "active": "toggleable"},
    {"type": "mindist", "fingers": [2, 3], "value": 0.5, "pieces": 8},
    {"type": "between", "fingers": [1, 2, 3], "value": 0.5},
    {"type": "maxdist", "fingers": [1, 3], "value": 4}]})");
  const Scene s = load_scene(scene_path);
  EXPECT_EQ(s.max_distances.size(), 1u);
  ASSERT_EQ(s.constraints.size(), 3u);
  EXPECT_TRUE(s.constraints[0].toggleable);
  EXPECT_EQ(s.constraints[1].pieces, 8);
  EXPECT_EQ(s.constraints[2].k, 2);
  const auto bad = test::write("c_bad.json", R"({"object": "c_object.json", "fingers": 3, "constraints": [
    {"type": "maxdist", "fingers": [1, 2], "value": 3, "pieces": 8}]})");
  try {
    (void)load_scene(bad);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("constraint 0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pieces"), std::string::npos) << e.what();
  }
}

TEST(CliConstraints, BadSpecsExitTwoWithOneLine) {
  const auto object = test::write("c_cli.json",
                                  R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})");
  for (const std::string spec : {"mindist 1 1 0.5", "mindist 1 2 0", "mindist 1 2 0.5 pieces=99", "between 1 2 2",
                                 "maxdist 1 2 1 later", "hinge 1 2 3", "nothing 1 2 3", "mindist 1 9 1"}) {
    const auto r = test::run("cages " + object + " --fingers 3 --mode squeeze --constraint '" + spec + "'");
    EXPECT_EQ(r.code, 2) << spec << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << spec << ": " << r.err;
    EXPECT_NE(r.err.find("--constraint"), std::string::npos) << r.err;
  }
  // A good one runs and reports the cage, on the cover and on the merged
  // partition (which once refused a mindist).
  for (const std::string dec : {"auto", "merged"}) {
    const auto ok = test::run("cages " + object + " --fingers 2 --dispersion distance --mode squeeze --decomposition " +
                              dec + " --constraint 'mindist 1 2 1.3'");
    EXPECT_EQ(ok.code, 0) << dec << ": " << ok.err;
    EXPECT_NE(ok.out.find("1.41421"), std::string::npos) << dec << ": " << ok.out;
  }
}

TEST(CrossCheckMinDist, OmplFindsNoEscapeBelowTheCriticalValueAndOneAbove) {
  // The cage of the hand case, checked by the independent OMPL checker with
  // the exact constraint |x1 - x2| >= 1.3 (no pieces).
  const auto r = NFingerCaging(c_shape(), two_fingers({mindist(0, 1, 1.3)})).result();
  ASSERT_EQ(r.solution_sets.size(), 1u);
  const auto& s = r.solution_sets[0];
  namespace cp = caging::planners;
  const cp::EscapeProblem problem(c_shape(), 2, cp::distance_dispersion(), cp::LevelMode::kSqueeze, {}, {},
                                  {{0, 1, 1.3}});
  EXPECT_FALSE(problem.placement_problem(s.representative, s.critical_value).has_value());
  const auto path = test::expect_escape_only_above(problem, s.representative, s.critical_value);
  ASSERT_FALSE(path.empty());
  for (const auto& x : path) EXPECT_GE((x[0] - x[1]).norm(), 1.3 - 1e-12);
  // A straight motion through a too-close placement is refused exactly.
  EXPECT_FALSE(problem.motion_valid(placement({{-2, 0}, {-0.5, 0}}), placement({{-2, 2}, {-3.5, 2}}), 100.0, 0.01));
  EXPECT_TRUE(problem.placement_problem(placement({{-2, 0}, {-1, 0}}), 100.0)->find("mindist") != std::string::npos);
}

TEST(CrossCheckMinDist, CupFloorPinchOnThePartition3D) {
  // A non-convex mesh: the roadmap runs on the merged partition with the
  // exit slabs laid over it. OMPL, which never sees that roadmap, finds no
  // escape from the floor pinch below its critical value sqrt(1.25) and one
  // above, keeping the fingers 0.3 apart all the way.
  const Object cup = test::cup(2, 1, 0, 0.5, 2);
  const auto r = NFingerCaging(cup, two_fingers({mindist(0, 1, 0.3)})).result();
  const SolutionSet* s = nullptr;
  for (const auto& set : r.solution_sets)
    if (std::abs(set.critical_value - std::sqrt(1.25)) < 1e-7) s = &set;
  ASSERT_NE(s, nullptr);
  namespace cp = caging::planners;
  const cp::EscapeProblem problem(cup, 2, cp::distance_dispersion(), cp::LevelMode::kSqueeze, {}, {}, {{0, 1, 0.3}});
  EXPECT_FALSE(problem.placement_problem(s->representative, s->critical_value).has_value());
  cp::EscapeOptions opt;
  opt.time_limit = 2.0;
  opt.max_iterations = 200000;
  opt.seed = 5;
  const auto below = cp::find_escape(problem, s->representative, 0.97 * s->critical_value, opt);
  EXPECT_EQ(below.status, cp::EscapeStatus::kNotFound) << below.detail;
  opt.time_limit = 30.0;
  opt.max_iterations = 3000000;
  const auto above = cp::find_escape(problem, s->representative, 1.1 * s->critical_value, opt);
  ASSERT_EQ(above.status, cp::EscapeStatus::kEscaped) << above.detail;
  for (const auto& x : above.path) EXPECT_GE((x[0] - x[1]).norm(), 0.3 - 1e-12);
}

}  // namespace
}  // namespace caging
