// Conservative simplification of objects with holes (issue 16): every ring
// simplified together, the inner bound's holes larger and islands smaller,
// the outer bound's the other way round, containment exact ring by ring; the
// run between bounds reports the outer bound's (smaller) holes as hole cages,
// and the cages outside stay conservative.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "caging/bounds/simplify.h"
#include "caging/geometry/holes.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/run/caging_run.h"
#include "caging/support/error.h"
#include "support/run_of.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using test::noisy_ring;
using test::polygon_object;

// n points on a circle of radius r, radii alternately +-amplitude (random size).
std::vector<Vec2> noisy_circle(int n, double r, double amplitude, std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.5, 1.0);
  std::vector<Vec2> ring;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    const double radius = r + (k % 2 == 0 ? 1 : -1) * amplitude * size(rng);
    ring.emplace_back(radius * std::cos(t), radius * std::sin(t));
  }
  return ring;
}

Object validated(std::vector<std::vector<Vec2>> rings) {
  Object o = polygon_object(std::move(rings));
  validate_polygons(o);
  return o;
}

// The 4,000-point noisy annulus: radius 4 outside, a hole of radius 2, noise 0.01.
Object noisy_annulus() {
  std::mt19937 rng(16);
  return validated({noisy_circle(2000, 4.0, 0.01, rng), noisy_circle(2000, 2.0, 0.01, rng)});
}

double ring_area(const std::vector<Vec2>& ring) { return std::abs(test::signed_area(ring)); }

// Outlines and islands counter-clockwise, holes clockwise: the signed sum is the area.
double area(const Object& o) {
  double a = 0.0;
  for (const auto& p : o.polygons) a += test::signed_area(p);
  for (const auto& r : o.nested) a += test::signed_area(r.points);
  return a;
}

std::vector<const std::vector<Vec2>*> all_rings(const Object& o) {
  std::vector<const std::vector<Vec2>*> out;
  for (const auto& p : o.polygons) out.push_back(&p);
  for (const auto& r : o.nested) out.push_back(&r.points);
  return out;
}

double distance_to_boundary(const Vec2& p, const Object& o) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto* ring : all_rings(o))
    for (std::size_t k = 0; k < ring->size(); ++k) {
      const Vec2 a = (*ring)[k], d = (*ring)[(k + 1) % ring->size()] - a;
      const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      best = std::min(best, (p - (a + t * d)).norm());
    }
  return best;
}

// The one-sided Hausdorff distance of the vertices of `from` to the boundary of `to`.
double vertex_distance(const Object& from, const Object& to) {
  double worst = 0.0;
  for (const auto* ring : all_rings(from))
    for (const auto& p : *ring) worst = std::max(worst, distance_to_boundary(p, to));
  return worst;
}

// small inside large region by region, checked independently of simplify.cpp:
// solid rings (even levels) of small inside large's, holes (odd) of large inside small's.
void expect_nested(const Object& small, const Object& large) {
  EXPECT_FALSE(polygon_containment_problem(small.polygons, large.polygons).has_value());
  ASSERT_EQ(small.nested.size(), large.nested.size());
  for (std::size_t i = 0; i < small.nested.size(); ++i) {
    ASSERT_EQ(small.nested[i].level, large.nested[i].level) << i;
    ASSERT_EQ(small.nested[i].parent, large.nested[i].parent) << i;
    const bool hole = small.nested[i].level % 2 == 1;
    const auto& a = hole ? large.nested[i].points : small.nested[i].points;
    const auto& b = hole ? small.nested[i].points : large.nested[i].points;
    EXPECT_FALSE(polygon_containment_problem({a}, {b}).has_value()) << "ring " << i;
  }
}

TEST(SimplifyHoles, NoisyAnnulusWithinToleranceKeepsItsHole) {
  const Object ring = noisy_annulus();
  ASSERT_EQ(ring.vertex_count(), 4000);
  ASSERT_EQ(ring.nested.size(), 1u);
  const double tolerance = 0.05;
  const auto start = std::chrono::steady_clock::now();
  const ShapeBounds b = simplify_within(ring, tolerance);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("annulus: %d vertices -> inner %d, outer %d at tolerance %g in %.3f s\n", ring.vertex_count(),
              b.inner.vertex_count(), b.outer.vertex_count(), tolerance, seconds);
  EXPECT_LT(b.inner.vertex_count(), 400);
  EXPECT_LT(b.outer.vertex_count(), 400);
  // The hole is kept on both sides: larger in the inner bound, smaller in the outer one.
  ASSERT_EQ(b.inner.nested.size(), 1u);
  ASSERT_EQ(b.outer.nested.size(), 1u);
  EXPECT_EQ(b.inner.nested[0].file_polygon, 1);
  EXPECT_EQ(b.outer.nested[0].file_polygon, 1);
  EXPECT_GE(ring_area(b.inner.nested[0].points), ring_area(ring.nested[0].points));
  EXPECT_LE(ring_area(b.outer.nested[0].points), ring_area(ring.nested[0].points));
  EXPECT_LT(area(b.inner), area(ring));
  EXPECT_GT(area(b.outer), area(ring));
  expect_nested(b.inner, ring);
  expect_nested(ring, b.outer);
  // Within the tolerance both ways (input vertices to the bounds, bound vertices to the input).
  for (const Object* bound : {&b.inner, &b.outer}) {
    EXPECT_LE(vertex_distance(ring, *bound), tolerance + 1e-12);
    EXPECT_LE(vertex_distance(*bound, ring), tolerance + 1e-12);
  }
  EXPECT_LT(seconds, 30.0);
  const ShapeBounds again = simplify_within(ring, tolerance);
  EXPECT_EQ(again.inner.polygons, b.inner.polygons);
  EXPECT_EQ(again.outer.nested[0].points, b.outer.nested[0].points);
}

TEST(SimplifyHoles, IslandInAHoleFlipsAgain) {
  // A 10 x 10 square with a 6 x 6 hole holding a 2 x 2 island, each edge sampled every 0.05.
  std::mt19937 rng(3);
  const Object o = validated({noisy_ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}}, 0.05, 0.01, rng),
                              noisy_ring({{2, 2}, {8, 2}, {8, 8}, {2, 8}}, 0.05, 0.01, rng),
                              noisy_ring({{4, 4}, {6, 4}, {6, 6}, {4, 6}}, 0.05, 0.01, rng)});
  ASSERT_EQ(o.nested.size(), 2u);
  ASSERT_EQ(o.nested[1].level, 2);
  ASSERT_GT(o.vertex_count(), 1400);
  const ShapeBounds b = simplify_conservative(o, 30);
  EXPECT_LE(b.inner.vertex_count(), 30);
  EXPECT_LE(b.outer.vertex_count(), 30);
  ASSERT_EQ(b.inner.nested.size(), 2u);
  ASSERT_EQ(b.outer.nested.size(), 2u);
  // The island: smaller in the inner bound, larger in the outer one (the hole the other way).
  EXPECT_LE(ring_area(b.inner.nested[1].points), ring_area(o.nested[1].points));
  EXPECT_GE(ring_area(b.outer.nested[1].points), ring_area(o.nested[1].points));
  EXPECT_GE(ring_area(b.inner.nested[0].points), ring_area(o.nested[0].points));
  EXPECT_LE(ring_area(b.outer.nested[0].points), ring_area(o.nested[0].points));
  EXPECT_EQ(b.outer.nested[1].file_polygon, 2);
  expect_nested(b.inner, o);
  expect_nested(o, b.outer);
  EXPECT_LE(area(b.inner), area(o));
  EXPECT_GE(area(b.outer), area(o));
  // Three rings need 9 vertices at least.
  EXPECT_THROW((void)simplify_conservative(o, 8), InputError);
}

using test::RunOf;

std::string polygon_json(const Object& o) {
  nlohmann::json polygons = nlohmann::json::array();
  for (const auto* ring : all_rings(o)) {
    nlohmann::json r = nlohmann::json::array();
    for (const auto& p : *ring) r.push_back({p.x(), p.y()});
    polygons.push_back(r);
  }
  return nlohmann::json{{"dimension", 2}, {"polygons", polygons}}.dump();
}

TEST(SimplifyHoles, DenseRingRunReportsTheOuterBoundsHoleCage) {
  const Object ring = noisy_annulus();
  const std::string path = test::write("noisy_annulus.json", polygon_json(ring));
  for (const double tolerance : {0.0, 0.05}) {
    SCOPED_TRACE(tolerance);
    CageRequest request;  // 4,000 vertices: over --max-vertices (200 here, to keep the roadmaps quick)
    request.max_vertices = 200;
    request.tolerance = tolerance;
    const RunOf r(path, request);
    ASSERT_TRUE(r.scene.bounds.has_value());
    ASSERT_EQ(r.scene.bounds->outer.nested.size(), 1u);
    EXPECT_NE(r.scene.simplification.find("conservative bounds"), std::string::npos);
    const auto& cages = r.run.result().hole_cages;
    ASSERT_EQ(cages.size(), 1u);
    EXPECT_EQ(cages[0].file_polygon, 1);
    // The representative lies in the outer bound's (smaller) hole, so in the object's.
    EXPECT_EQ(hole_containing(r.scene.bounds->outer.nested, cages[0].point), 0);
    EXPECT_EQ(hole_containing(ring.nested, cages[0].point), 0);
    EXPECT_GT(cages[0].clearance, 1.5);  // the hole has radius 2 less the noise and the tolerance
    EXPECT_LE(cages[0].clearance, hole_clearance(ring.nested, 0, cages[0].point) + 1e-12);
    // A query with a finger in the hole is caged at every dispersion.
    const auto a = r.run.query(Placement{Vec2(0.5, 0.2), Vec2(9, 9)});
    ASSERT_EQ(a.in_holes.size(), 1u);
    EXPECT_EQ(a.in_holes[0].finger, 1);
    EXPECT_TRUE(a.squeeze.caged);
    EXPECT_EQ(*a.squeeze.critical_value, std::numeric_limits<double>::infinity());
  }
}

TEST(SimplifyHoles, OuterCagesBetweenBoundsBracketTheExactOnes) {
  // The noisy C shape (one squeezing cage over its left wall, critical value
  // sqrt 2 when clean) with a 0.4 x 1 hole in that wall. Every set between
  // the bounds whose quality is above the tolerance is caged for the noisy
  // object at a critical value at least its own, and both are within the
  // noise and tolerance of sqrt 2; the hole is a hole cage.
  std::mt19937 rng(7);
  const Object noisy = validated(
      {noisy_ring({{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}, 0.08, 0.01, rng),
       noisy_ring({{0.3, 1.5}, {0.7, 1.5}, {0.7, 2.5}, {0.3, 2.5}}, 0.08, 0.01, rng)});
  ASSERT_EQ(noisy.nested.size(), 1u);
  const double tolerance = 0.05;
  const ShapeBounds b = simplify_within(noisy, tolerance);
  expect_nested(b.inner, noisy);
  expect_nested(noisy, b.outer);
  CageOptions squeeze_only;
  squeeze_only.stretch = false;
  const TwoFingerCaging exact(noisy, squeeze_only);
  const TwoFingerCaging between(b, squeeze_only);
  int above = 0;
  for (const SolutionSet& s : between.result().solution_sets) {
    if (s.quality < tolerance) continue;
    ++above;
    const auto q = exact.query(s.representative);
    ASSERT_TRUE(q.squeeze.caged) << "set " << s.id;
    EXPECT_GE(*q.squeeze.critical_value, s.critical_value - 1e-9);
    EXPECT_NEAR(s.critical_value, std::numbers::sqrt2, 2 * (tolerance + 0.01) * std::numbers::sqrt2);
    EXPECT_NEAR(*q.squeeze.critical_value, std::numbers::sqrt2, 2 * 0.01 * std::numbers::sqrt2 + 1e-9);
  }
  EXPECT_EQ(above, 1);
  // Through the run: the same bounds, and the wall's hole as a hole cage.
  CageRequest request;
  request.tolerance = tolerance;
  request.mode = "squeeze";
  const RunOf r(test::write("noisy_c_hole.json", polygon_json(noisy)), request);
  ASSERT_EQ(r.run.result().hole_cages.size(), 1u);
  EXPECT_EQ(hole_containing(noisy.nested, r.run.result().hole_cages[0].point), 0);
}

TEST(SimplifyHoles, BoundsGivenAsFilesHaveTheOuterBoundsHolesInsideTheInnerBoundsHoles) {
  // P- = the 4 x 4 square with the hole [0.9, 3.1]^2, P+ = the 4.2 x 4.2
  // square with the hole [1.1, 2.9]^2: a finger in P+'s hole is in a hole of
  // every shape between them.
  const std::string inner = test::write("bounds_inner.json", R"({"dimension": 2, "polygons": [
    [[0, 0], [4, 0], [4, 4], [0, 4]], [[0.9, 0.9], [3.1, 0.9], [3.1, 3.1], [0.9, 3.1]]]})");
  const std::string outer = test::write("bounds_outer.json", R"({"dimension": 2, "polygons": [
    [[-0.1, -0.1], [4.1, -0.1], [4.1, 4.1], [-0.1, 4.1]], [[1.1, 1.1], [2.9, 1.1], [2.9, 2.9], [1.1, 2.9]]]})");
  CageRequest request;
  request.inner = inner;
  request.outer = outer;
  const Scene scene = load_scene_for(request);
  const CagingRun run(scene, request);
  ASSERT_EQ(run.result().hole_cages.size(), 1u);
  EXPECT_EQ(run.result().hole_cages[0].file_polygon, 1);
  EXPECT_NEAR(run.result().hole_cages[0].clearance, 0.9, 1e-12);
  const auto a = run.query(Placement{Vec2(2, 2), Vec2(9, 9)});
  EXPECT_TRUE(a.squeeze.caged);
  EXPECT_EQ(a.in_holes.size(), 1u);
  // P- only the ring's left wall: P+'s hole is not enclosed by it, so not by
  // every shape between them (P- itself): no hole cage.
  request.inner = test::write("bounds_inner_wall.json", R"({"dimension": 2, "polygons": [
    [[0, 0], [0.9, 0], [0.9, 4], [0, 4]]]})");
  const Scene wall = load_scene_for(request);
  EXPECT_TRUE(CagingRun(wall, request).result().hole_cages.empty());
}

TEST(SimplifyHolesCli, SimplifyWritesBoundsWithHoles) {
  const std::string path = test::write("cli_noisy_annulus.json", polygon_json(noisy_annulus()));
  const std::string out = (test::scratch() / "annulus_bounds.json").string();
  const auto r = test::run("simplify " + path + " --tolerance 0.05 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("object: " + path + ", 4000 vertices"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("containment verified exactly"), std::string::npos) << r.out;
  const Object inner = load_object((test::scratch() / "annulus_bounds.inner.json").string());
  const Object outer = load_object((test::scratch() / "annulus_bounds.outer.json").string());
  EXPECT_EQ(inner.nested.size(), 1u);
  EXPECT_EQ(outer.nested.size(), 1u);
  EXPECT_LT(outer.vertex_count(), 400);
  const auto bad = test::run("simplify " + path + " --tolerance -1 --out " + out);
  EXPECT_EQ(bad.code, 2);
}

}  // namespace
}  // namespace caging
