// Shape bounds against the independent OMPL checker: random polygons nested
// between P- and P+ are drawn, and no reported cage may let any of them escape
// below its critical value (Proposition 15).
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/planners/escape.h"
#include "caging/geometry/shape_bounds.h"
#include "support/shapes_3d.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

namespace cp = caging::planners;

// Star-shaped polygons on common rays: radius r(k) at angle 2 pi k / n. Any
// radii between two such polygons' give a polygon between them (the radial
// function of a chord grows with its end radii).
Object star(const std::vector<double>& radii) {
  std::vector<Vec2> ring;
  const int n = static_cast<int>(radii.size());
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    ring.emplace_back(radii[k] * std::cos(t), radii[k] * std::sin(t));
  }
  return test::polygon_object({ring});
}

// The squeezing and stretching cages for bounds and shape, each checked by the
// planner below the critical value (squeeze) / above it (stretch).
void expect_no_escape(const TwoFingerCaging& caging, const Object& shape, const std::string& what,
                      int per_mode = 1 << 30) {
  int seen[2] = {0, 0};
  for (const auto& set : caging.result().solution_sets) {
    if (seen[set.mode == CageMode::kSqueeze ? 0 : 1]++ >= per_mode) continue;
    const bool sq = set.mode == CageMode::kSqueeze;
    cp::EscapeProblem problem(shape, 2, cp::distance_dispersion(), sq ? cp::LevelMode::kSqueeze : cp::LevelMode::kStretch);
    // Halfway between the representative's distance and the critical value.
    const double level = 0.5 * (set.critical_value + set.representative_dispersion);
    cp::EscapeOptions options;
    options.time_limit = 0.5;
    options.max_iterations = 20000;
    options.seed = 11 + set.id;
    const auto r = cp::find_escape(problem, set.representative, level, options);
    EXPECT_NE(r.status, cp::EscapeStatus::kEscaped) << what << ": set " << set.id << " (" << to_string(set.mode)
                                                    << ", critical " << set.critical_value << ") escaped at " << level;
  }
}

TEST(ShapeBoundsEscape, EveryCageHoldsForRandomShapesBetweenTheBounds) {
  // A gear: 12 rays, teeth at radius 1 and gaps at 0.55; the outer bound adds
  // up to 8% per ray (seeded), so the bounds differ ray by ray.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> grow(0.02, 0.08), between(0.0, 1.0);
  std::vector<double> lower, upper;
  for (int k = 0; k < 12; ++k) {
    lower.push_back(k % 2 == 0 ? 1.0 : 0.55);
    upper.push_back(lower.back() * (1.0 + grow(rng)));
  }
  const ShapeBounds bounds{star(lower), star(upper)};
  const TwoFingerCaging caging(bounds);
  ASSERT_GT(caging.result().solution_sets.size(), 0u);
  for (int trial = 0; trial < 3; ++trial) {
    std::vector<double> radii;
    for (int k = 0; k < 12; ++k) radii.push_back(lower[k] + between(rng) * (upper[k] - lower[k]));
    const Object shape = star(radii);
    ASSERT_FALSE(polygon_containment_problem(bounds.inner.polygons, shape.polygons).has_value());
    ASSERT_FALSE(polygon_containment_problem(shape.polygons, bounds.outer.polygons).has_value());
    expect_no_escape(caging, shape, "random shape " + std::to_string(trial));
  }
  // The bounds themselves are shapes between the bounds.
  expect_no_escape(caging, bounds.inner, "inner bound");
  expect_no_escape(caging, bounds.outer, "outer bound");
  // The checker is not blind: for the inner bound the critical value is exact,
  // so 15% above it the fingers of the first cage get out.
  const auto& first = caging.result().solution_sets[0];
  cp::EscapeProblem problem(bounds.inner, 2, cp::distance_dispersion(), cp::LevelMode::kSqueeze);
  cp::EscapeOptions options;
  options.time_limit = 2.0;
  options.seed = 3;
  EXPECT_EQ(cp::find_escape(problem, first.representative, 1.15 * first.critical_value, options).status,
            cp::EscapeStatus::kEscaped);
}

TEST(ShapeBoundsEscape, JarStretchingCagesHoldForShapesBetween) {
  const Object inner = test::polygon_object(
      {{{0, 0}, {4, 0}, {4, 1.4}, {3, 1.4}, {3, 1}, {1, 1}, {1, 3}, {3, 3}, {3, 2.6}, {4, 2.6}, {4, 4}, {0, 4}}});
  const Object outer =
      test::polygon_object({{{-0.05, -0.05}, {4.05, -0.05}, {4.05, 1.45}, {2.95, 1.45}, {2.95, 1.05}, {1.05, 1.05},
                             {1.05, 2.95}, {2.95, 2.95}, {2.95, 2.55}, {4.05, 2.55}, {4.05, 4.05}, {-0.05, 4.05}}});
  const TwoFingerCaging caging(ShapeBounds{inner, outer});
  // A shape between: the jar with its cavity walls moved in by random amounts below 0.05.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> in(0.0, 0.05);
  const double a = in(rng), b = in(rng), c = in(rng), d = in(rng);
  const Object shape = test::polygon_object({{{0, 0}, {4, 0}, {4, 1.4 + a}, {3 - b, 1.4 + a}, {3 - b, 1 + c},
                                              {1 + d, 1 + c}, {1 + d, 3 - c}, {3 - b, 3 - c}, {3 - b, 2.6 - a},
                                              {4, 2.6 - a}, {4, 4}, {0, 4}}});
  ASSERT_FALSE(polygon_containment_problem(inner.polygons, shape.polygons).has_value());
  ASSERT_FALSE(polygon_containment_problem(shape.polygons, outer.polygons).has_value());
  expect_no_escape(caging, shape, "jar between");
}

TEST(ShapeBoundsEscape, EveryCageHoldsForRandomCupsBetweenTheBounds3D) {
  // P-: the cup [-2,2]^2 x [0,2] with the hole [-1,1]^2 down to 0.5; P+: 0.05
  // thicker everywhere. A cup whose five dimensions (half-width, hole
  // half-width, bottom, floor, top) lie between theirs lies between them.
  const Object inner = test::cup(2, 1, 0, 0.5, 2, "inner");
  const Object outer = test::cup(2.05, 0.95, -0.05, 0.55, 2.05, "outer");
  const ShapeBounds bounds{inner, outer};
  const TwoFingerCaging caging(bounds);
  ASSERT_GT(caging.result().solution_sets.size(), 0u);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (int trial = 0; trial < 3; ++trial) {
    const Object shape = test::cup(2 + 0.05 * t(rng), 1 - 0.05 * t(rng), -0.05 * t(rng), 0.5 + 0.05 * t(rng),
                                   2 + 0.05 * t(rng), "between");
    ASSERT_FALSE(mesh_containment_problem(inner.mesh, shape.mesh).has_value());
    ASSERT_FALSE(mesh_containment_problem(shape.mesh, outer.mesh).has_value());
    expect_no_escape(caging, shape, "random cup " + std::to_string(trial), 3);
  }
  expect_no_escape(caging, inner, "inner bound", 3);
  expect_no_escape(caging, outer, "outer bound", 3);
  // Not blind: 15% above P-'s exact critical value the first cage escapes.
  const auto& first = caging.result().solution_sets[0];
  ASSERT_EQ(first.mode, CageMode::kSqueeze);
  cp::EscapeProblem problem(inner, 2, cp::distance_dispersion(), cp::LevelMode::kSqueeze);
  cp::EscapeOptions options;
  options.time_limit = 3.0;
  options.seed = 3;
  EXPECT_EQ(cp::find_escape(problem, first.representative, 1.15 * first.critical_value, options).status,
            cp::EscapeStatus::kEscaped);
}

}  // namespace
}  // namespace caging
