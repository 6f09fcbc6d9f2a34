// Shape bounds (chapter V): P- = P+ equals the exact object, hand-derived
// bounded cages (C shape, jar), the two query answers, bad nesting; disc
// fingers (radius 0, nesting, monotonicity); conservative simplification;
// the CLI (cages --inner/--outer, simplify, scene files).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/bounds/offset.h"
#include "caging/io/result_json.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/bounds/simplify.h"
#include "support/validation_error.h"
#include "support/scratch_cli.h"
#include "support/equal_bounds_check.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using test::c_shape;
using test::polygon_object;

// The C shape grown outward by 0.05 everywhere (walls 1.1 thick, notch 1.9 tall).
Object c_outer() {
  return polygon_object({{{-0.05, -0.05}, {4.05, -0.05}, {4.05, 1.05}, {1.05, 1.05}, {1.05, 2.95}, {4.05, 2.95},
                          {4.05, 4.05}, {-0.05, 4.05}}});
}

// The jar of test_planners with a 1.2-wide channel: stretching cages in the cavity [1,3]^2.
Object jar() {
  return polygon_object(
      {{{0, 0}, {4, 0}, {4, 1.4}, {3, 1.4}, {3, 1}, {1, 1}, {1, 3}, {3, 3}, {3, 2.6}, {4, 2.6}, {4, 4}, {0, 4}}});
}
// The jar grown by 0.05 (outside and into the cavity and channel).
Object jar_outer() {
  return polygon_object({{{-0.05, -0.05}, {4.05, -0.05}, {4.05, 1.45}, {2.95, 1.45}, {2.95, 1.05}, {1.05, 1.05},
                          {1.05, 2.95}, {2.95, 2.95}, {2.95, 2.55}, {4.05, 2.55}, {4.05, 4.05}, {-0.05, 4.05}}});
}

Placement placement(double x1, double y1, double x2, double y2) {
  return {Eigen::Vector2d(x1, y1), Eigen::Vector2d(x2, y2)};
}

std::string json_of(const CageResult& r) { return dump_json(cages_to_json(r, "x", false)); }

TEST(ShapeBounds, EqualBoundsGiveTheExactResult) {
  for (const char* name : {"star.json", "jigsaw.json", "maze.json"})
    EXPECT_GT(test::expect_equal_bounds_match_exact(test::canonical(name)), 0u) << name;
}

TEST(ShapeBounds, CShapeHandDerived) {
  // P-'s maximal distance stays sqrt(2) (escape over the left wall's corners);
  // the fingers must stay outside P+, so the closest grasp is 1.1 across the wall.
  const TwoFingerCaging c(ShapeBounds{c_shape(), c_outer()});
  ASSERT_EQ(c.result().solution_sets.size(), 1u);
  const auto& s = c.result().solution_sets[0];
  EXPECT_EQ(s.mode, CageMode::kSqueeze);
  EXPECT_NEAR(s.critical_value, std::numbers::sqrt2, 1e-9);
  EXPECT_NEAR(s.representative_dispersion, 1.1, 1e-9);
  EXPECT_NEAR(s.representative[0].x(), -0.05, 1e-9);
  EXPECT_NEAR(s.representative[1].x(), 1.05, 1e-9);
}

TEST(ShapeBounds, JarStretchingHandDerived) {
  // Stretching in the cavity: P-'s minimal distance sqrt(2^2 + 1.6^2) (one
  // finger at the channel's mouth corner, the other in the far corner), and
  // the largest placement outside P+ is the diagonal of [1.05, 2.95]^2.
  const TwoFingerCaging c(ShapeBounds{jar(), jar_outer()});
  int stretch = 0, squeeze = 0;
  for (const auto& s : c.result().solution_sets) {
    if (s.mode == CageMode::kStretch) {
      ++stretch;
      EXPECT_NEAR(s.critical_value, std::sqrt(4.0 + 1.6 * 1.6), 1e-9);
      EXPECT_NEAR(s.representative_dispersion, 1.9 * std::numbers::sqrt2, 1e-9);
    } else {
      ++squeeze;
      EXPECT_NEAR(s.representative_dispersion, 1.1, 1e-9);
    }
  }
  EXPECT_EQ(stretch, 2);
  EXPECT_EQ(squeeze, 3);
  // Shrinking the outer bound's cavity until its diagonal is below the
  // minimal distance leaves no stretching cage (P+ cavity [1.2, 2.8]^2: 2.26 < 2.56).
  const Object tight = polygon_object({{{-0.05, -0.05}, {4.05, -0.05}, {4.05, 1.6}, {2.8, 1.6}, {2.8, 1.2}, {1.2, 1.2},
                                        {1.2, 2.8}, {2.8, 2.8}, {2.8, 2.4}, {4.05, 2.4}, {4.05, 4.05}, {-0.05, 4.05}}});
  const TwoFingerCaging t(ShapeBounds{jar(), tight});
  for (const auto& s : t.result().solution_sets) EXPECT_EQ(s.mode, CageMode::kSqueeze);
}

TEST(ShapeBounds, QueryAnswersBothQuestions) {
  const TwoFingerCaging c(ShapeBounds{c_shape(), c_outer()});
  const TwoFingerCaging inner_only(c_shape());
  // Finger 1 inside P+ (between the walls' two bounds): not certain for every
  // shape, but P- alone is caged with P-'s maximal distance.
  const auto a = c.query(placement(-0.02, 2, 1.2, 2));
  EXPECT_FALSE(a.squeeze.caged);
  ASSERT_TRUE(a.inner.has_value());
  EXPECT_EQ(a.inner->fingers_in_outer, std::vector<int>{1});
  EXPECT_TRUE(a.inner->squeeze.caged);
  EXPECT_NEAR(*a.inner->squeeze.critical_value, std::numbers::sqrt2, 1e-9);
  EXPECT_FALSE(a.inner->squeeze.solution_set.has_value());
  const auto exact = inner_only.query(placement(-0.02, 2, 1.2, 2));
  EXPECT_EQ(exact.squeeze.caged, a.inner->squeeze.caged);
  EXPECT_NEAR(*exact.squeeze.critical_value, *a.inner->squeeze.critical_value, 1e-12);
  // Both fingers outside P+: caged for every shape, in set 0.
  const auto b = c.query(placement(-0.1, 2, 1.2, 2));
  EXPECT_TRUE(b.squeeze.caged);
  EXPECT_EQ(b.squeeze.solution_set, std::optional<int>(0));
  EXPECT_TRUE(b.inner->fingers_in_outer.empty());
  // Above the critical value: neither.
  const auto d = c.query(placement(-0.3, 2, 1.2, 2));
  EXPECT_FALSE(d.squeeze.caged);
  EXPECT_FALSE(d.inner->squeeze.caged);
  // Inside P- is bad input naming the finger.
  try {
    (void)c.query(placement(0.5, 2, 1.2, 2));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("finger 1 is inside the object's inner bound"), std::string::npos);
  }
}

using test::validation_error;

TEST(ShapeBounds, InnerNotInsideOuterSaysWhere) {
  const Object square = polygon_object({{{0, 0}, {4, 0}, {4, 4}, {0, 4}}});
  const Object smaller = polygon_object({{{0.5, 0.5}, {3.5, 0.5}, {3.5, 3.5}, {0.5, 3.5}}});
  const std::string vertex = validation_error({square, smaller});
  EXPECT_NE(vertex.find("polygon 0 vertex 0 (0, 0) of the inner bound lies outside the outer bound"), std::string::npos)
      << vertex;
  // All inner vertices inside, but the top edge crosses a notch of the outer bound.
  const Object notched = polygon_object({{{-1, -1}, {5, -1}, {5, 5}, {2, 5}, {2, 3}, {1, 3}, {1, 5}, {-1, 5}}});
  const std::string edge = validation_error({square, notched});
  EXPECT_NE(edge.find("polygon 0 edge 2 of the inner bound leaves the outer bound at (1.5, 4)"), std::string::npos)
      << edge;
  EXPECT_THROW(TwoFingerCaging(ShapeBounds{square, smaller}), InputError);
  // Touching boundaries are fine (closed sets), also sharing an edge part.
  EXPECT_FALSE(polygon_containment_problem(smaller.polygons, square.polygons).has_value());
  const Object touching = polygon_object({{{0, 0}, {2, 0}, {2, 4}, {0, 4}}});
  EXPECT_FALSE(polygon_containment_problem(touching.polygons, square.polygons).has_value());
  EXPECT_FALSE(polygon_containment_problem(square.polygons, square.polygons).has_value());
}

double boundary_distance(const Object& o, const Vec2& p);

// p in the interior of the polygon object (even-odd rule, and not within 1e-9 of the boundary).
bool in_interior(const Object& o, const Vec2& p) {
  if (boundary_distance(o, p) <= 1e-9) return false;
  bool inside = false;
  for (const auto& ring : o.polygons)
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
      if ((ring[i].y() > p.y()) != (ring[j].y() > p.y()) &&
          p.x() < (ring[j].x() - ring[i].x()) * (p.y() - ring[i].y()) / (ring[j].y() - ring[i].y()) + ring[i].x())
        inside = !inside;
  return inside;
}

TEST(ShapeBoundsNFinger, TwoFingersEqualTheTwoFingerRoadmap) {
  // n-finger squeezing with n = 2 and the greatest pairwise distance is the
  // two-finger separation distance: the same bounded sets.
  NFingerOptions o;
  o.fingers = 2;
  o.dispersion = "maxpair";
  for (const auto& [inner, outer] : {std::pair{c_shape(), c_outer()}, std::pair{jar(), jar_outer()}}) {
    const NFingerCaging many(ShapeBounds{inner, outer}, o);
    CageOptions squeeze_only;
    squeeze_only.stretch = false;
    const TwoFingerCaging two(ShapeBounds{inner, outer}, squeeze_only);
    ASSERT_EQ(many.result().solution_sets.size(), two.result().solution_sets.size());
    for (std::size_t k = 0; k < two.result().solution_sets.size(); ++k) {
      EXPECT_NEAR(many.result().solution_sets[k].critical_value, two.result().solution_sets[k].critical_value, 1e-9);
      EXPECT_NEAR(many.result().solution_sets[k].representative_dispersion,
                  two.result().solution_sets[k].representative_dispersion, 1e-9);
    }
    // A finger inside the outer bound: not caged for every shape.
    const auto q = many.query(placement(-0.02, 2, 1.2, 2));
    EXPECT_FALSE(q.caged);
  }
}

TEST(ShapeBoundsNFinger, ThreeFingerSetsAreSetsOfTheInnerBoundOutsideTheOuter) {
  NFingerOptions o;
  o.fingers = 3;
  o.dispersion = "adj2";
  const Object outer = c_outer();
  const NFingerCaging bounded(ShapeBounds{c_shape(), outer}, o);
  const NFingerCaging exact(c_shape(), o);
  const NFingerCaging equal(ShapeBounds{c_shape(), c_shape()}, o);
  EXPECT_EQ(json_of(exact.result()), json_of(equal.result()));
  ASSERT_GT(bounded.result().solution_sets.size(), 0u);
  EXPECT_LE(bounded.result().solution_sets.size(), exact.result().solution_sets.size() * 3);
  for (const auto& s : bounded.result().solution_sets) {
    for (const auto& x : s.representative) EXPECT_FALSE(in_interior(outer, Vec2(x(0), x(1)))) << "finger in P+";
    // The critical value is the inner bound's maximal dispersion there.
    const auto q = exact.query(s.representative);
    EXPECT_TRUE(q.caged);
    if (q.caged) {
      EXPECT_NEAR(*q.critical_value, s.critical_value, 1e-9);
    }
  }
}

TEST(ShapeBoundsNFinger, QueryAnswersBothQuestions) {
  // Two fingers, greatest pairwise distance: the two-finger C-shape answers
  // (QueryAnswersBothQuestions above), from the n-finger roadmap.
  NFingerOptions o;
  o.fingers = 2;
  o.dispersion = "maxpair";
  const NFingerCaging c(ShapeBounds{c_shape(), c_outer()}, o);
  const auto a = c.query_both(placement(-0.02, 2, 1.2, 2));
  EXPECT_FALSE(a.squeeze.caged);
  EXPECT_FALSE(c.query(placement(-0.02, 2, 1.2, 2)).caged);
  ASSERT_TRUE(a.inner.has_value());
  EXPECT_EQ(a.inner->fingers_in_outer, std::vector<int>{1});
  EXPECT_TRUE(a.inner->squeeze.caged);
  ASSERT_TRUE(a.inner->squeeze.critical_value.has_value());
  EXPECT_NEAR(*a.inner->squeeze.critical_value, std::numbers::sqrt2, 1e-9);
  EXPECT_FALSE(a.inner->squeeze.solution_set.has_value());
  EXPECT_FALSE(a.inner->stretch.caged);
  const auto b = c.query_both(placement(-0.1, 2, 1.2, 2));
  EXPECT_TRUE(b.squeeze.caged);
  EXPECT_EQ(b.squeeze.solution_set, std::optional<int>(0));
  EXPECT_TRUE(b.inner->squeeze.caged);
  EXPECT_EQ(b.inner->squeeze.solution_set, std::optional<int>(0));
  EXPECT_TRUE(b.inner->fingers_in_outer.empty());
  const auto d = c.query_both(placement(-0.3, 2, 1.2, 2));
  EXPECT_FALSE(d.squeeze.caged);
  EXPECT_FALSE(d.inner->squeeze.caged);
  // Both fingers inside P+ (in the ring on either side of the left wall).
  const auto e = c.query_both(placement(-0.02, 2, 1.03, 2));
  EXPECT_FALSE(e.squeeze.caged);
  EXPECT_EQ(e.inner->fingers_in_outer, (std::vector<int>{1, 2}));
  EXPECT_TRUE(e.inner->squeeze.caged);
  // Without bounds there is no second answer.
  EXPECT_FALSE(NFingerCaging(c_shape(), o).query_both(placement(-0.1, 2, 1.2, 2)).inner.has_value());
}

TEST(ShapeBoundsNFinger, InnerOnlyAnswersAreTheInnerBoundsAnswers) {
  // The second question is the fundamental query on P-: on random placements
  // around the C shape (many inside P+), 3 fingers adj2 and 2 fingers
  // maxpair, it matches the exact roadmap of P- and, where every finger is
  // off P+'s interior, every bounded "caged" is caged for P- too.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.6, 4.6);
  for (const auto& [fingers, dispersion] : {std::pair{3, "adj2"}, std::pair{2, "maxpair"}}) {
    NFingerOptions o;
    o.fingers = fingers;
    o.dispersion = dispersion;
    const NFingerCaging bounded(ShapeBounds{c_shape(), c_outer()}, o);
    const NFingerCaging exact(c_shape(), o);
    const auto& sets = exact.result().solution_sets;
    ASSERT_FALSE(sets.empty());
    std::normal_distribution<double> jitter(0.0, 0.06);
    int compared = 0, caged_inner = 0, in_outer = 0, caged_all = 0;
    for (int trial = 0; trial < 4000 && compared < 400; ++trial) {
      // Odd trials: uniform; even: a representative of P-'s sets, jittered
      // (its fingers touch P-, so many land in the ring inside P+).
      Placement x;
      const auto& rep = sets[(trial / 2) % sets.size()].representative;
      for (int i = 0; i < fingers; ++i)
        x.push_back(trial % 2 ? Eigen::Vector2d(u(rng), u(rng))
                              : Eigen::Vector2d(rep[i](0) + jitter(rng), rep[i](1) + jitter(rng)));
      TwoFingerCaging::QueryAnswer b;
      try {
        b = bounded.query_both(x);
      } catch (const InputError&) {
        continue;  // a finger inside P-
      }
      const auto q = exact.query(x);
      ASSERT_TRUE(b.inner.has_value());
      if (q.critical_value && std::abs(b.squeeze.dispersion - *q.critical_value) < 1e-6) continue;  // a tie
      ++compared;
      in_outer += !b.inner->fingers_in_outer.empty();
      EXPECT_EQ(b.inner->squeeze.caged, q.caged) << dispersion << " trial " << trial;
      if (q.caged && b.inner->squeeze.caged) {
        EXPECT_NEAR(*b.inner->squeeze.critical_value, *q.critical_value, 1e-7);
      }
      caged_inner += q.caged;
      if (b.squeeze.caged) {
        ++caged_all;
        EXPECT_TRUE(b.inner->fingers_in_outer.empty());
        EXPECT_TRUE(q.caged);
      }
    }
    EXPECT_GE(compared, 400) << dispersion;
    EXPECT_GT(caged_inner, 20) << dispersion;
    EXPECT_GT(in_outer, 50) << dispersion;
    EXPECT_GT(caged_all, 5) << dispersion;
  }
}

// Distance from p to the polygon boundary.
double boundary_distance(const Object& o, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ring : o.polygons)
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
      best = std::min(best, (a + t * (b - a) - p).norm());
    }
  return best;
}

TEST(DiscFingers, RadiusZeroIsPointFingers) {
  const Object o = test::canonical("jigsaw.json");
  const ShapeBounds b = grow_by_disc(o, 0.0);
  EXPECT_EQ(json_of(TwoFingerCaging(o).result()), json_of(TwoFingerCaging(b).result()));
  EXPECT_THROW((void)grow_by_disc(o, -1.0), InputError);
  EXPECT_THROW((void)grow_by_disc(o, std::nan("")), InputError);
}

TEST(DiscFingers, BoundsNestAroundTheGrownObject) {
  const Object o = c_shape();
  const double r = 0.2;
  const ShapeBounds b = grow_by_disc(o, r);
  EXPECT_FALSE(polygon_containment_problem(o.polygons, b.inner.polygons).has_value());
  EXPECT_FALSE(polygon_containment_problem(b.inner.polygons, b.outer.polygons).has_value());
  // Inner vertices within r of the object (inside the disc sum); outer
  // boundary points at least r from it (outside the disc sum).
  for (const auto& ring : b.inner.polygons)
    for (const auto& p : ring) EXPECT_LE(boundary_distance(o, p), r + 1e-12);
  for (const auto& ring : b.outer.polygons)
    for (std::size_t i = 0; i < ring.size(); ++i)
      for (double t : {0.0, 0.25, 0.5, 0.75}) {
        const Vec2 p = ring[i] + t * (ring[(i + 1) % ring.size()] - ring[i]);
        EXPECT_GE(boundary_distance(o, p), r * (1 - 1e-12));
      }
  // A radius that closes the notch (2 tall) makes a hole: not supported, said so.
  const Object jar_shape = jar();
  try {
    (void)grow_by_disc(jar_shape, 0.7);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("closes a cavity"), std::string::npos) << e.what();
  }
}

double coord_of(std::uniform_real_distribution<double>& d, std::mt19937& rng) { return d(rng); }

TEST(DiscFingers, GrowingTheRadiusOnlyRaisesTheMaximalDistance) {
  const Object o = c_shape();
  const std::vector<double> radii{0.0, 0.05, 0.1, 0.15};
  std::vector<TwoFingerCaging> engines;
  std::vector<ShapeBounds> bounds;
  for (double r : radii) {
    bounds.push_back(grow_by_disc(o, r));
    CageOptions options;
    options.stretch = false;
    engines.emplace_back(bounds.back(), options);
  }
  // Placements of finger centres valid for the largest radius (outside its
  // outer bound, which contains every smaller radius' bounds): one finger left
  // of the C's left wall, the other in the notch, where the cage is.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> left(-0.5, -0.2), in_notch(1.2, 1.6), height(1.4, 2.6);
  int checked = 0, caged = 0;
  auto outside = [&](const Vec2& p) { return !in_interior(bounds.back().outer, p); };
  while (checked < 100) {
    const Vec2 a(coord_of(left, rng), coord_of(height, rng)), b(coord_of(in_notch, rng), coord_of(height, rng));
    if (!outside(a) || !outside(b)) continue;
    ++checked;
    double previous = 0.0;
    for (std::size_t k = 0; k < radii.size(); ++k) {
      const auto q = engines[k].query(placement(a.x(), a.y(), b.x(), b.y()));
      // The maximal distance: the critical value when caged, else the distance itself.
      const double maximal = q.inner->squeeze.caged ? *q.inner->squeeze.critical_value : q.inner->squeeze.dispersion;
      EXPECT_GE(maximal, previous - 1e-9) << "radius " << radii[k] << " at " << a.transpose() << " " << b.transpose();
      previous = maximal;
      if (k + 1 == radii.size() && q.inner->squeeze.caged) ++caged;
    }
  }
  EXPECT_GT(caged, 0);  // some random placements are cages (the test sees real values)
}

using test::dense_star;

TEST(DiscFingers, StretchingCriticalValueIsTheInscribedChordsAndBoundsTheArc) {
  // Section 3.6.2: stretching with disc fingers (radius r) on the jar. The
  // grown object's cavity is [1 + r, 3 - r]^2 with sharp corners; the channel's
  // mouth corner C = (3, 1.4) becomes a quarter arc of radius r. One finger
  // at the far corner B = (1 + r, 3 - r), the other escaping around the arc:
  // the exact minimal distance is |B - C| - r. The inner bound replaces the
  // arc by chords whose vertices lie on it (C + r (cos t, sin t), t every
  // 360/k degrees from 90 to 180), so P-'s minimal distance, the reported
  // critical value, is the distance from B to that chord chain: at least
  // the exact value (conservative: P- ⊆ grown object, more escape paths), and
  // falling to it as k grows. No arc-distance correction is needed for
  // stretching: the thesis defines one for squeezing only (3.6.1).
  const double r = 0.1;
  const Eigen::Vector2d b(1 + r, 3 - r), c(3, 1.4);
  const double exact = (b - c).norm() - r;
  double previous = std::numeric_limits<double>::infinity();
  for (const int k : {8, 16, 64}) {
    OffsetOptions o;
    o.arc_segments = k;
    const TwoFingerCaging cages(grow_by_disc(jar(), r, o));
    double chords = std::numeric_limits<double>::infinity();
    for (int i = 0; i < k / 4; ++i) {
      const double t0 = std::numbers::pi / 2 + 2 * std::numbers::pi * i / k, t1 = t0 + 2 * std::numbers::pi / k;
      const Eigen::Vector2d p = c + r * Eigen::Vector2d(std::cos(t0), std::sin(t0));
      const Eigen::Vector2d q = c + r * Eigen::Vector2d(std::cos(t1), std::sin(t1));
      const double t = std::clamp((b - p).dot(q - p) / (q - p).squaredNorm(), 0.0, 1.0);
      chords = std::min(chords, (p + t * (q - p) - b).norm());
    }
    int stretch = 0;
    for (const auto& s : cages.result().solution_sets) {
      if (s.mode != CageMode::kStretch) continue;
      ++stretch;
      EXPECT_NEAR(s.critical_value, chords, 1e-7) << "k = " << k;
      EXPECT_GE(s.critical_value, exact - 1e-9) << "k = " << k;
      EXPECT_LE(s.critical_value, previous + 1e-9) << "k = " << k;
      // The largest placement off P+: the diagonal of P+'s cavity, whose
      // walls the circumscribed polygon (a vertex at angle 0) offsets by
      // r / cos(pi / k), not r: the price of the polygonal outer bound.
      const double wall = r / std::cos(std::numbers::pi / k);
      EXPECT_NEAR(s.representative_dispersion, (2 - 2 * wall) * std::numbers::sqrt2, 1e-7) << "k = " << k;
    }
    EXPECT_EQ(stretch, 2) << "k = " << k;
    previous = chords;
  }
  EXPECT_LT(previous - exact, r * (1 - std::cos(std::numbers::pi / 64)) + 1e-9);
}

TEST(Simplify, DensePolygonToFortyVerticesNestsExactly) {
  const Object dense = dense_star(2000, 3);
  const ShapeBounds b = simplify_conservative(dense, 40);
  EXPECT_LE(b.inner.vertex_count(), 40);
  EXPECT_LE(b.outer.vertex_count(), 40);
  EXPECT_GE(b.inner.vertex_count(), 3);
  EXPECT_FALSE(polygon_containment_problem(b.inner.polygons, dense.polygons).has_value());
  EXPECT_FALSE(polygon_containment_problem(dense.polygons, b.outer.polygons).has_value());
  EXPECT_TRUE(polygon_containment_problem(dense.polygons, b.inner.polygons).has_value());  // strictly simpler
  // Caging between them finds the five-lobed star's squeezing cages.
  const TwoFingerCaging c(b);
  int squeeze = 0;
  for (const auto& s : c.result().solution_sets) squeeze += s.mode == CageMode::kSqueeze;
  EXPECT_GT(squeeze, 0);
  EXPECT_THROW((void)simplify_conservative(dense, 2), InputError);
}

TEST(Simplify, CagesBetweenBoundsCageTheDenseObject) {
  // A smaller dense object so that its exact roadmap is quick to build.
  const Object dense = dense_star(150, 5);
  const ShapeBounds b = simplify_conservative(dense, 24);
  CageOptions squeeze_only;
  squeeze_only.stretch = false;
  const TwoFingerCaging between(b, squeeze_only);
  const TwoFingerCaging exact(dense, squeeze_only);
  int checked = 0;
  for (const auto& s : between.result().solution_sets) {
    // Valid for the dense object, caged, with at least the bounded critical value.
    const auto q = exact.query(s.representative);
    EXPECT_TRUE(q.squeeze.caged) << "set " << s.id;
    if (q.squeeze.caged) {
      EXPECT_GE(*q.squeeze.critical_value, s.critical_value - 1e-9);
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

TEST(Simplify, IsDeterministic) {
  const Object dense = dense_star(500, 4);
  const ShapeBounds a = simplify_conservative(dense, 30), b = simplify_conservative(dense, 30);
  EXPECT_EQ(a.inner.polygons, b.inner.polygons);
  EXPECT_EQ(a.outer.polygons, b.outer.polygons);
}

// The C shape's outline sampled every `spacing` along its edges, each sample
// but the corners moved off the edge by +-amplitude (alternating, random
// size): a noisy contour whose pockets hold cages of their own.
Object noisy_c_shape(double spacing, double amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  return polygon_object({test::noisy_ring(c_shape().polygons[0], spacing, amplitude, rng)});
}

double distance_to_boundary(const Vec2& p, const Object& o) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& ring : o.polygons)
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const Vec2 a = ring[k], d = ring[(k + 1) % ring.size()] - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * d)).norm());
    }
  return best;
}

TEST(SimplifyWithin, BoundsStayWithinTheToleranceOfTheNoisyContour) {
  const Object noisy = noisy_c_shape(0.04, 0.01, 7);
  ASSERT_GT(noisy.vertex_count(), 500);
  const double tolerance = 0.05;
  const ShapeBounds b = simplify_within(noisy, tolerance);
  // Most of the noise is gone (the greedy moves stop where any further one
  // would leave the tolerance).
  EXPECT_LT(b.inner.vertex_count(), noisy.vertex_count() / 4);
  EXPECT_LT(b.outer.vertex_count(), noisy.vertex_count() / 4);
  EXPECT_FALSE(polygon_containment_problem(b.inner.polygons, noisy.polygons).has_value());
  EXPECT_FALSE(polygon_containment_problem(noisy.polygons, b.outer.polygons).has_value());
  // Every input vertex within the tolerance of each bound, every bound vertex within it of the input.
  for (const Object* bound : {&b.inner, &b.outer}) {
    for (const auto& p : noisy.polygons[0]) EXPECT_LE(distance_to_boundary(p, *bound), tolerance + 1e-12);
    for (const auto& p : bound->polygons[0]) EXPECT_LE(distance_to_boundary(p, noisy), tolerance + 1e-12);
  }
  // A tolerance below the noise keeps most of it.
  EXPECT_GT(simplify_within(noisy, 0.002).outer.vertex_count(), noisy.vertex_count() / 2);
  // Deterministic.
  const ShapeBounds again = simplify_within(noisy, tolerance);
  EXPECT_EQ(again.inner.polygons, b.inner.polygons);
  EXPECT_EQ(again.outer.polygons, b.outer.polygons);
}

TEST(SimplifyWithin, PocketsNarrowerThanTheNoiseHoldNoCage) {
  // The clean C shape has one squeezing cage (critical value sqrt 2, over the
  // left wall) and no stretching cage; its noisy contour has hundreds more,
  // in the pockets between the noise. Between bounds within a tolerance above
  // the noise a few are left, and only the wall's has a quality above the
  // tolerance, its critical value within the noise and tolerance of sqrt 2.
  const Object noisy = noisy_c_shape(0.04, 0.01, 7);
  const TwoFingerCaging exact(noisy);
  EXPECT_GT(exact.result().solution_sets.size(), 500u);
  const double tolerance = 0.05;
  const TwoFingerCaging within(simplify_within(noisy, tolerance));
  EXPECT_LE(within.result().solution_sets.size(), 15u);
  int above = 0;
  for (const SolutionSet& s : within.result().solution_sets) {
    // Conservative: each representative is caged for the noisy contour, at least as tightly.
    const auto q = exact.query(s.representative);
    ASSERT_TRUE(q.squeeze.caged || q.stretch.caged) << "set " << s.id;
    if (s.mode == CageMode::kSqueeze) {
      ASSERT_TRUE(q.squeeze.caged);
      EXPECT_GE(*q.squeeze.critical_value, s.critical_value - 1e-9);
    }
    if (s.quality < tolerance) continue;
    ++above;
    EXPECT_EQ(s.mode, CageMode::kSqueeze);
    EXPECT_NEAR(s.critical_value, std::numbers::sqrt2, 2 * (tolerance + 0.01) * std::numbers::sqrt2);
  }
  EXPECT_EQ(above, 1);
}

TEST(SimplifyWithin, BadToleranceOr3DIsInputError) {
  const Object noisy = noisy_c_shape(0.2, 0.01, 1);
  for (double bad : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW((void)simplify_within(noisy, bad), InputError) << bad;
  Object cube;
  cube.dimension = 3;
  cube.source = "cube";
  EXPECT_THROW((void)simplify_within(cube, 0.1), InputError);
}

// --- CLI ---

namespace fs = std::filesystem;

using test::CliRun;
using test::run;
using test::scratch;
using test::slurp;
using test::write;

const char* kC = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})";
const char* kCOuter =
    R"({"dimension": 2, "polygons": [[[-0.05,-0.05],[4.05,-0.05],[4.05,1.05],[1.05,1.05],[1.05,2.95],[4.05,2.95],[4.05,4.05],[-0.05,4.05]]]})";

TEST(ShapeBoundsCli, CagesQueryAndScene) {
  const std::string inner = write("c.json", kC), outer = write("c_outer.json", kCOuter);
  const auto r = run("cages --inner " + inner + " --outer " + outer);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("solution sets: 1 squeezing, 0 stretching"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shape bounds: inner 8 vertices, outer 8 vertices"), std::string::npos) << r.out;
  // The same as a scene file.
  write("scene.json", R"({"object": {"inner": "c.json", "outer": "c_outer.json"}, "mode": "squeeze"})");
  const auto s = run("cages " + (scratch() / "scene.json").string() + " --json " + (scratch() / "r.json").string());
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(slurp(scratch() / "r.json").find("\"critical_value\": 1.4142135623730951"), std::string::npos);
  const auto q = run("query --inner " + inner + " --outer " + outer + " --placement -0.02,2,1.2,2 --json " +
                     (scratch() / "q.json").string());
  ASSERT_EQ(q.code, 0) << q.err;
  EXPECT_NE(q.out.find("finger 1 is inside the outer bound"), std::string::npos) << q.out;
  EXPECT_NE(slurp(scratch() / "q.json").find("\"inner_only\""), std::string::npos);
  // n-finger squeezing answers both questions too (3 fingers, adj2).
  const auto n = run("query --inner " + inner + " --outer " + outer +
                     " --fingers 3 --placement -0.02,2,1.2,2,0.5,4.3 --json " + (scratch() / "qn.json").string());
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_NE(n.out.find("squeeze (inner bound only)"), std::string::npos) << n.out;
  EXPECT_NE(n.out.find("finger 1 is inside the outer bound"), std::string::npos) << n.out;
  const std::string qn = slurp(scratch() / "qn.json");
  EXPECT_NE(qn.find("\"inner_only\""), std::string::npos) << qn;
  EXPECT_NE(qn.find("\"fingers_in_outer\": [\n      1\n    ]"), std::string::npos) << qn;
}

TEST(ShapeBoundsCli, PartialObservationScene) {
  const auto r = run(std::string("cages ") + CAGING_SOURCE_DIR + "/scenes/partial_observation.json --json " +
                     (scratch() / "partial.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("solution sets: 1 squeezing, 0 stretching"), std::string::npos) << r.out;
  EXPECT_NE(slurp(scratch() / "partial.json").find("\"critical_value\": 1.41421356237309"), std::string::npos);
}

TEST(ShapeBoundsCli, BadNestingIsExitTwoWithWhere) {
  const std::string inner = write("c2.json", kC), outer = write("c2_outer.json", kCOuter);
  const auto r = run("cages --inner " + outer + " --outer " + inner);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("the inner bound is not inside the outer bound: polygon 0 vertex 0 (-0.05"), std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  const auto missing = run("cages --inner " + inner);
  EXPECT_NE(missing.code, 0);
  write("bad_scene.json", R"({"object": {"inner": "c2.json", "outer": "c2_outer.json", "extra": 1}})");
  const auto b = run("cages " + (scratch() / "bad_scene.json").string());
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.err.find("unknown key 'extra'"), std::string::npos) << b.err;
}

TEST(ShapeBoundsCli, FingerRadiusAndSimplify) {
  const std::string c = write("c3.json", kC);
  const auto zero = run("cages " + c + " --finger-radius 0");
  const auto point = run("cages " + c);
  ASSERT_EQ(zero.code, 0);
  // Identical apart from the timing on the workspace line.
  EXPECT_EQ(zero.out.substr(zero.out.find("solution sets")), point.out.substr(point.out.find("solution sets")));
  const auto grown = run("cages " + c + " --finger-radius 0.05");
  ASSERT_EQ(grown.code, 0) << grown.err;
  EXPECT_NE(grown.out.find("disc fingers of radius 0.05"), std::string::npos);
  const auto negative = run("cages " + c + " --finger-radius -1");
  EXPECT_EQ(negative.code, 2);
  const auto s = run("simplify " + c + " --max-vertices 6 --out " + (scratch() / "simple.json").string());
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.out.find("inner bound: 6 vertices"), std::string::npos) << s.out;
  const auto between = run("cages " + (scratch() / "simple.json").string());
  ASSERT_EQ(between.code, 0) << between.err;
  EXPECT_NE(between.out.find("shape bounds: inner 6 vertices, outer 6 vertices"), std::string::npos) << between.out;
  const auto low = run("simplify " + c + " --max-vertices 2 --out " + (scratch() / "x.json").string());
  EXPECT_EQ(low.code, 2);
}

TEST(ShapeBoundsCli, ToleranceAndMaxVerticesCageBetweenBoundsWithANote) {
  const Object contour = noisy_c_shape(0.04, 0.01, 7);
  nlohmann::json ring = nlohmann::json::array();
  for (const auto& p : contour.polygons[0]) ring.push_back({p.x(), p.y()});
  nlohmann::json doc;
  doc["dimension"] = 2;
  doc["polygons"] = nlohmann::json::array();
  doc["polygons"].push_back(ring);
  const std::string noisy = write("noisy_c.json", doc.dump());
  const auto within = run("cages " + noisy + " --tolerance 0.05");
  ASSERT_EQ(within.code, 0) << within.err;
  EXPECT_NE(within.err.find("note: --tolerance 0.05: caged between conservative bounds within 0.05 of the object's"),
            std::string::npos)
      << within.err;
  // With --tolerance and no --min-quality, sets of quality below the tolerance are dropped.
  EXPECT_NE(within.out.find("solution sets: 1 squeezing, 0 stretching"), std::string::npos) << within.out;
  EXPECT_NE(within.err.find("note: --min-quality 0.05: dropped "), std::string::npos) << within.err;
  // Denser than --max-vertices: bounds of at most that many, said in a note.
  const auto capped = run("cages " + noisy + " --max-vertices 60");
  ASSERT_EQ(capped.code, 0) << capped.err;
  EXPECT_NE(capped.err.find("more than --max-vertices 60: caged between conservative bounds"), std::string::npos)
      << capped.err;
  EXPECT_NE(capped.out.find("shape bounds: inner "), std::string::npos);
  // --max-vertices 0 cages the contour as it is: no bounds.
  const auto exact = run("cages " + noisy + " --max-vertices 0");
  ASSERT_EQ(exact.code, 0) << exact.err;
  EXPECT_EQ(exact.out.find("shape bounds:"), std::string::npos);
  EXPECT_EQ(run("cages " + noisy + " --tolerance -1").code, 2);
  const std::string c = write("c4.json", kC);
  const std::string outer = write("c4_outer.json", kCOuter);
  const auto both = run("cages --inner " + c + " --outer " + outer + " --tolerance 0.1");
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("--tolerance: the object is already given by shape bounds"), std::string::npos) << both.err;
}

}  // namespace
}  // namespace caging
