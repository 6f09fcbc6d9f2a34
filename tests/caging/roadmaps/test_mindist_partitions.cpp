// Minimum distances on partitions (section 6.6 step 1: the half-space exit
// cells laid over the merged cells or the triangulation), so non-convex meshes
// and shape bounds take a mindist; and thin cells (slivers of meshes with
// nearly coplanar faces), which the n-finger solvers see as well-conditioned
// supersets.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/geometry/loaders.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/io/result_json.h"
#include "caging/geometry/shape_bounds.h"
#include "support/scratch_cli.h"
#include "support/shapes_3d.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

FingerConstraint mindist(int i, int j, double d, int pieces = 12) {
  FingerConstraint c;
  c.kind = FingerConstraint::Kind::kMinDist;
  c.i = i, c.j = j, c.distance = d, c.pieces = pieces;
  return c;
}

NFingerOptions options(int fingers, const std::string& dispersion, std::vector<FingerConstraint> constraints,
                       SqueezeCells cells = SqueezeCells::kAuto) {
  NFingerOptions o;
  o.fingers = fingers;
  o.dispersion = dispersion;
  o.constraints = std::move(constraints);
  o.cells = cells;
  return o;
}

std::vector<double> critical_values(const CageResult& r) {
  std::vector<double> v;
  for (const auto& s : r.solution_sets) v.push_back(s.critical_value);
  std::sort(v.begin(), v.end());
  return v;
}

void expect_same_values(const std::vector<double>& a, const std::vector<double>& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (std::isinf(a[k])) {
      EXPECT_EQ(a[k], b[k]) << what << " set " << k;  // unbounded (toggleable constraints)
    } else {
      EXPECT_NEAR(a[k], b[k], 1e-7 * std::max(1.0, a[k])) << what << " set " << k;
    }
  }
}

const SolutionSet* set_at(const CageResult& r, double critical) {
  for (const auto& s : r.solution_sets)
    if (std::abs(s.critical_value - critical) < 1e-6) return &s;
  return nullptr;
}

Placement placement(const Vec3& a, const Vec3& b) { return {Eigen::VectorXd(a), Eigen::VectorXd(b)}; }

TEST(MinDistOnPartitions, PolygonPartitionsGiveTheCoverResult) {
  // The critical values belong to the continuous problem, not to its cells:
  // the cover and both partitions (with the exit slabs laid over them) agree.
  const Object c = test::c_shape();
  struct Case {
    int fingers;
    std::string dispersion;
    std::vector<FingerConstraint> constraints;
    std::size_t sets;
  };
  const std::vector<Case> cases{{2, "distance", {mindist(0, 1, 1.3)}, 1},
                                {2, "distance", {mindist(0, 1, 1.5, 8)}, 0},
                                {3, "adj2", {mindist(0, 1, 0.5, 8)}, 0}};
  for (const auto& k : cases) {
    const auto cover = NFingerCaging(c, options(k.fingers, k.dispersion, k.constraints, SqueezeCells::kCover)).result();
    const auto merged = NFingerCaging(c, options(k.fingers, k.dispersion, k.constraints, SqueezeCells::kMerged)).result();
    const std::string what = std::to_string(k.fingers) + " fingers " + k.dispersion;
    if (k.fingers == 2) {
      EXPECT_EQ(cover.solution_sets.size(), k.sets) << what;
    }
    expect_same_values(critical_values(cover), critical_values(merged), what + " merged");
    EXPECT_EQ(merged.stats.squeeze_cells, SqueezeCells::kMerged);
    std::vector<const CageResult*> partitions{&merged};
    // The triangulation for two fingers only (three take a minute there).
    CageResult tri;
    if (k.fingers == 2) {
      tri = NFingerCaging(c, options(k.fingers, k.dispersion, k.constraints, SqueezeCells::kTriangulation)).result();
      expect_same_values(critical_values(cover), critical_values(tri), what + " triangulation");
      EXPECT_EQ(tri.stats.squeeze_cells, SqueezeCells::kTriangulation);
      partitions.push_back(&tri);
    }
    for (const auto* r : partitions)
      for (const auto& s : r->solution_sets) {
        // Representatives keep the user's distance; finger regions are partition cells.
        for (const auto& con : k.constraints)
          EXPECT_GE((s.representative[con.i] - s.representative[con.j]).norm(), con.distance - 1e-9) << what;
        for (const auto& cells : s.finger_cells)
          for (int id : cells) EXPECT_LT(id, r->stats.workspace_cells - 4) << what;  // not one of the 4 slabs
      }
  }
  // The hand case on the merged cells: the corner bottleneck sqrt 2, the
  // least placement the wall crossing stretched to 1.3.
  const auto r = NFingerCaging(c, options(2, "distance", {mindist(0, 1, 1.3)}, SqueezeCells::kMerged)).result();
  ASSERT_EQ(r.solution_sets.size(), 1u);
  EXPECT_NEAR(r.solution_sets[0].critical_value, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(r.solution_sets[0].representative_dispersion, 1.3, 1e-7);
}

TEST(MinDistOnPartitions, OneAndTwoThreadsAndAToggleableMaxdist) {
  // The merged C shape: mindist and a toggleable maxdist (two passes, the
  // second seeded by the first) give the cover's values, and the JSON is
  // byte-identical for 1 and 2 threads.
  FingerConstraint toggle;
  toggle.kind = FingerConstraint::Kind::kMaxDist;
  toggle.i = 0, toggle.j = 1, toggle.distance = 1.2, toggle.toggleable = true;
  const std::vector<FingerConstraint> cons{mindist(0, 1, 1.0), toggle};
  const auto cover = NFingerCaging(test::c_shape(), options(2, "distance", cons, SqueezeCells::kCover)).result();
  auto o = options(2, "distance", cons, SqueezeCells::kMerged);
  const auto one = NFingerCaging(test::c_shape(), o).result();
  o.threads = 2;
  const auto two = NFingerCaging(test::c_shape(), o).result();
  EXPECT_GT(one.solution_sets.size(), 0u);
  expect_same_values(critical_values(cover), critical_values(one), "toggleable");
  EXPECT_EQ(dump_json(cages_to_json(one, "c", false)), dump_json(cages_to_json(two, "c", false)));
}

TEST(MinDistOnPartitions, CupFloorPinchOnANonConvexMesh) {
  // The cup [-2,2]^2 x [0,2] with the hole [-1,1]^2 down to the floor at 0.5
  // (tests/caging/bounds/test_shape_bounds_3d.cpp): two fingers pinching the 0.5 thick
  // floor escape only past the bottom edge, at distance sqrt(1 + 0.25). A
  // non-convex mesh: the roadmap is the merged partition with 6 exit slabs.
  const Object cup = test::cup(2, 1, 0, 0.5, 2);
  const double critical = std::sqrt(1.25);
  for (const auto& [r, least] : std::vector<std::pair<double, double>>{{0.3, 0.5}, {0.55, 0.55}}) {
    const NFingerCaging cage(cup, options(2, "distance", {mindist(0, 1, r)}));
    const SolutionSet* s = set_at(cage.result(), critical);
    ASSERT_NE(s, nullptr) << "mindist " << r;
    EXPECT_EQ(cage.result().stats.squeeze_cells, SqueezeCells::kMerged);
    // Below the pinch the floor's thickness decides (exactly); above it the
    // constraint, through the 12 pieces: the vertical pinch needs
    // n_q . Delta >= r for a dodecahedron face normal n_q, and none is
    // vertical (the nearest is 6.3 degrees off: 0.55 / cos 6.3 = 0.5534).
    if (least > r) {
      EXPECT_NEAR(s->representative_dispersion, least, 1e-7) << "mindist " << r;
    } else {
      EXPECT_GE(s->representative_dispersion, r - 1e-9);
      EXPECT_LE(s->representative_dispersion, r / std::cos(6.4 * std::numbers::pi / 180.0));
    }
    EXPECT_GE((s->representative[0] - s->representative[1]).norm(), r - 1e-9);
    const auto q = cage.query(placement({0.2, 0.1, 0.7}, {0.2, 0.1, -0.2}));
    EXPECT_TRUE(q.caged) << "mindist " << r << " set " << (q.solution_set ? *q.solution_set : -1) << " rep "
                         << s->representative[0].transpose() << " / " << s->representative[1].transpose();
    ASSERT_TRUE(q.critical_value.has_value());
    EXPECT_NEAR(*q.critical_value, critical, 1e-7);
    // Closer than the constraint: not a placement the cage holds.
    EXPECT_FALSE(cage.query(placement({0.2, 0.1, 0.7}, {0.2, 0.1, 0.7 + 0.9 * r})).caged);
  }
  // Wider than the pinch's critical value: the floor cage is gone.
  const NFingerCaging wide(cup, options(2, "distance", {mindist(0, 1, 1.2)}));
  EXPECT_EQ(set_at(wide.result(), critical), nullptr);
}

TEST(MinDistOnPartitions, ShapeBoundsTakeAMinimumDistance) {
  // The cups between the bounds (P+ 0.05 thicker): the closest grasp off P+
  // is 0.6 across the floor, the critical value stays P-'s.
  const Object inner = test::cup(2, 1, 0, 0.5, 2, "inner");
  const Object outer = test::cup(2.05, 0.95, -0.05, 0.55, 2.05, "outer");
  const NFingerCaging cage(ShapeBounds{inner, outer}, options(2, "distance", {mindist(0, 1, 0.3)}));
  const SolutionSet* s = set_at(cage.result(), std::sqrt(1.25));
  ASSERT_NE(s, nullptr);
  EXPECT_NEAR(s->representative_dispersion, 0.6, 1e-7);
  for (const auto& set : cage.result().solution_sets) EXPECT_LE(set.critical_value, std::sqrt(1.25) + 1e-9);
}

TEST(ThinCells, SliversOfNearlyCoplanarFacesInventNoCages) {
  // hexagon.off has rounded coordinates (2.598076 for 3 sqrt 3 / 2), so its
  // side quads are not quite planar and the free space holds slivers about
  // 1e-8 thick. The solvers once failed on them (8 % of the cell pairs) and
  // the fallback's inexact values invented 12 cages (32 on the
  // triangulation). A maxdist that never binds must give exactly the exact
  // two-finger result, on both partitions.
  const Object hexagon = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/hexagon.off");
  const auto exact = NFingerCaging(hexagon, options(2, "distance", {})).result();
  ASSERT_EQ(exact.solution_sets.size(), 1u);
  FingerConstraint far;
  far.kind = FingerConstraint::Kind::kMaxDist;
  far.i = 0, far.j = 1, far.distance = 10.0;
  for (SqueezeCells cells : {SqueezeCells::kMerged, SqueezeCells::kTriangulation}) {
    const auto r = NFingerCaging(hexagon, options(2, "distance", {far}, cells)).result();
    EXPECT_EQ(r.stats.numerical_failures, 0) << to_string(cells);
    EXPECT_GE(r.stats.thin_cells, 3) << to_string(cells);  // the slivers were there
    ASSERT_EQ(r.solution_sets.size(), 1u) << to_string(cells);
    EXPECT_NEAR(r.solution_sets[0].critical_value, exact.solution_sets[0].critical_value, 1e-7);
    EXPECT_NEAR(r.solution_sets[0].representative_dispersion, exact.solution_sets[0].representative_dispersion, 1e-7);
  }
}

TEST(MinDistOnPartitions, CliAcceptsEveryDecomposition) {
  const std::string object = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/star.json";
  std::string first;
  for (const std::string dec : {"cover", "merged", "triangulation"}) {
    const auto r = test::run("cages " + object + " --fingers 2 --dispersion distance --mode squeeze --decomposition " +
                             dec + " --constraint 'mindist 1 2 0.3'");
    ASSERT_EQ(r.code, 0) << dec << ": " << r.err;
    EXPECT_NE(r.out.find("solution sets: 14 squeezing"), std::string::npos) << dec << ": " << r.out;
  }
}

}  // namespace
}  // namespace caging
