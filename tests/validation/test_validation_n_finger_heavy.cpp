// Heavy n-finger physics validation (label heavy): every cage of 3 fingers
// with adj2 around the convex polygon, 4 fingers with maxpair around the
// convex polyhedron, and 3 fingers with a maxdist constraint in the C shape,
// with more trials per engine (CAGING_VALIDATION_TRIALS overrides): no escape
// and no invalid trial within tolerance, escapes in at least half the exceeded trials.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/n_finger_caging.h"
#include "caging/solvers/dispersion.h"
#include "caging/validation/validation.h"
#include "support/test_shapes.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

// Runs every cage of the roadmap; returns the number of cages tested.
int validate_all(const Object& o, const NFingerOptions& n, const std::vector<FingerConstraint>& constraints,
                 int trials, const char* what) {
  const NFingerCaging caging(o, n);
  std::vector<test::NumberedCage> cages;
  for (const auto& s : caging.result().solution_sets) {
    cages.push_back({s.id, test::cage_spec(s, make_dispersion(n.dispersion, n.fingers))});
    cages.back().spec.constraints = constraints;
  }
  const test::CageTally t = test::validate_cages(o, cages, test::ci_trials(trials), what);
  EXPECT_EQ(t.controls_mostly_escaping, 2 * t.cages) << what;  // every cage, on both engines
  return t.cages;
}

TEST(NFingerValidationHeavy, PolygonAdj2) {
  NFingerOptions n;
  n.fingers = 3;
  n.dispersion = "adj2";
  EXPECT_EQ(validate_all(test::canonical("convex_polygon.json"), n, {}, 50, "polygon adj2"), 2);
}

TEST(NFingerValidationHeavy, PolyhedronMaxpair) {
  NFingerOptions n;
  n.fingers = 4;
  n.dispersion = "maxpair";
  EXPECT_EQ(validate_all(test::canonical("convex_polyhedron.off"), n, {}, 50, "polyhedron maxpair"), 1);
}

TEST(NFingerValidationHeavy, CShapeThreeFingersMaxdist) {
  NFingerOptions n;
  n.fingers = 3;
  n.dispersion = "adj2";
  n.max_distances = {{0, 1, 1.5}};  // the CLI's "maxdist 1 2 1.5"
  const FingerConstraint c = test::finger_constraint(FingerConstraint::Kind::kMaxDist, 0, 1, 1.5);
  EXPECT_EQ(validate_all(test::c_shape(), n, {c}, 10, "C maxdist"), 10);
}

}  // namespace
}  // namespace caging::validation
