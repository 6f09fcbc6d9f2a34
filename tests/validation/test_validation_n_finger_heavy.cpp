// Heavy n-finger physics validation (label heavy): every cage of 3 fingers
// with adj2 around the convex polygon, 4 fingers with maxpair around the
// convex polyhedron, and 3 fingers with a maxdist constraint in the C shape,
// with more trials per engine (CAGING_VALIDATION_TRIALS overrides): no escape
// and no invalid trial within tolerance, escapes in at least half the exceeded trials.
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "caging/solvers/dispersion.h"
#include "caging/geometry/loaders.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/validation/validation.h"

namespace caging::validation {
namespace {

int trials(int fallback) {
  if (const char* s = std::getenv("CAGING_VALIDATION_TRIALS")) return std::max(1, std::atoi(s));
  return fallback;
}

const char* kCShape = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})";

// Runs every cage of the roadmap; returns the number of cages tested.
int validate_all(const Object& o, const NFingerOptions& n, const std::vector<FingerConstraint>& constraints,
                 int count, const char* what) {
  const NFingerCaging caging(o, n);
  int tested = 0;
  for (const auto& s : caging.result().solution_sets) {
    CageSpec spec;
    spec.critical_value = s.critical_value;
    spec.placement = s.representative;
    spec.dispersion = make_dispersion(n.dispersion, n.fingers);
    spec.constraints = constraints;
    ProtocolOptions opt;
    opt.trials = count;
    try {
      const Validation v(o, spec, opt);
      opt.exceed = true;
      const Validation x(o, spec, opt);
      ++tested;
      for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
        const EngineResult w = v.run(e), r = x.run(e);
        std::cout << what << " set " << s.id << " " << to_string(e) << ": within " << w.escapes << "/" << w.trials
                  << " escapes, " << w.invalid << " invalid; exceeded " << r.escapes << "/" << r.trials << ", "
                  << r.invalid << " invalid; r " << v.setup().finger_radius << "; trials/s " << w.trials_per_second
                  << "\n";
        EXPECT_EQ(w.escapes, 0) << what << " set " << s.id << " " << to_string(e);
        EXPECT_EQ(w.invalid, 0) << what << " set " << s.id << " " << to_string(e);
        EXPECT_GE(r.escapes * 2, r.trials) << what << " set " << s.id << " " << to_string(e);
        for (const auto& t : w.per_trial)
          for (double c : t.max_constraint_violation) EXPECT_LE(c, 1e-9 * v.setup().circumradius);
      }
    } catch (const UntestableCage& e) {
      std::cout << what << " set " << s.id << " untestable: " << e.what() << "\n";
    }
  }
  return tested;
}

TEST(NFingerValidationHeavy, PolygonAdj2) {
  NFingerOptions n;
  n.fingers = 3;
  n.dispersion = "adj2";
  EXPECT_EQ(validate_all(load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/convex_polygon.json"), n, {},
                         trials(50), "polygon adj2"),
            2);
}

TEST(NFingerValidationHeavy, PolyhedronMaxpair) {
  NFingerOptions n;
  n.fingers = 4;
  n.dispersion = "maxpair";
  EXPECT_EQ(validate_all(load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/convex_polyhedron.off"), n,
                         {}, trials(50), "polyhedron maxpair"),
            1);
}

TEST(NFingerValidationHeavy, CShapeThreeFingersMaxdist) {
  NFingerOptions n;
  n.fingers = 3;
  n.dispersion = "adj2";
  n.max_distances = {{0, 1, 1.5}};  // the CLI's "maxdist 1 2 1.5"
  FingerConstraint c;
  c.kind = FingerConstraint::Kind::kMaxDist;
  c.i = 0;
  c.j = 1;
  c.distance = 1.5;
  EXPECT_EQ(validate_all(parse_polygon_json(kCShape, "c_shape"), n, {c}, trials(10), "C maxdist"), 10);
}

}  // namespace
}  // namespace caging::validation
