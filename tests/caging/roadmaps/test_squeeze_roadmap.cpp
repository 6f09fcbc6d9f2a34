// The n-finger squeezing roadmap with n = 2 and the separation distance must
// reproduce the two-finger roadmap exactly.
#include <atomic>
#include <memory>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/decomposition/decomposition.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/normalization.h"
#include "caging/solvers/polytope_distance.h"
#include "caging/roadmaps/squeeze_roadmap.h"

namespace caging {
namespace {

template <int D>
SqueezeProblem<D> two_finger_distance(const CellComplex<D>& cx) {
  SqueezeProblem<D> p;
  p.fingers = 2;
  p.symmetries = {{0, 1}, {1, 0}};
  p.minimize = [&cx](const std::vector<FingerRegion>& r, bool want_point) {
    auto ids = [&](const FingerRegion& g) { return g.facet < 0 ? cx.cells[g.cell].vertices : cx.facets[g.facet].vertices; };
    SubproblemResult out;
    const auto a = ids(r[0]), b = ids(r[1]);
    std::vector<Eigen::Matrix<double, D, 1>> pa, pb;
    for (int i : a) pa.push_back(cx.points[i]);
    for (int i : b) pb.push_back(cx.points[i]);
    const auto d = polytope_distance<D>(pa, pb);
    out.value = d.distance;
    if (want_point) out.minimizer = {d.point_a, d.point_b};
    return out;
  };
  return p;
}

template <int D>
void compare(const std::string& name, const Decomposition<D>& d, const Object& o, int threads) {
  const SqueezeRoadmap<D> roadmap(d.coarse, two_finger_distance<D>(d.coarse), 1e-9, threads);
  CageOptions only_squeeze;
  only_squeeze.stretch = false;
  const auto reference = TwoFingerCaging(o, only_squeeze).result();
  ASSERT_EQ(roadmap.sets().size(), reference.solution_sets.size()) << name;
  std::vector<double> a, b;
  for (const auto& s : roadmap.sets()) a.push_back(s.critical);
  for (const auto& s : reference.solution_sets) b.push_back(s.critical_value);
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  const double scale = std::is_same_v<decltype(d), const Decomposition<2>&> ? normalization_2d(o).scale
                                                                             : normalization_3d(o).scale;
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i] * scale, b[i], 1e-12 * scale) << name;
  // Every set's representative is caging, with its regions containing its cells.
  for (const auto& s : roadmap.sets()) {
    const auto regions = roadmap.finger_regions(s.representative);
    const auto& cells = roadmap.cells_of(s.representative);
    for (int f = 0; f < 2; ++f)
      EXPECT_TRUE(std::binary_search(regions[f].begin(), regions[f].end(), cells[f])) << name;
    EXPECT_EQ(roadmap.minimizer(s.representative).size(), 2u);
  }
}

TEST(SqueezeRoadmap, TwoFingersEqualTheTwoFingerRoadmap2D) {
  for (const char* name : {"star.json", "maze.json", "gun.json", "saw_k4.json"}) {
    const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
    const auto n = normalization_2d(o);
    auto polygons = o.polygons;
    for (auto& p : polygons)
      for (auto& x : p) x = n.to_normalized(x);
    compare<2>(name, decompose_2d(polygons), o, 1);
  }
}

TEST(SqueezeRoadmap, TwoFingersEqualTheTwoFingerRoadmap3D) {
  for (const char* name : {"culled.off", "crate.off"}) {
    const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
    const auto n = normalization_3d(o);
    auto mesh = o.mesh;
    for (auto& x : mesh.vertices) x = n.to_normalized(x);
    compare<3>(name, decompose_3d(mesh), o, 2);
  }
}

// The maze's decomposition in its normalized frame.
Decomposition<2> maze_decomposition() {
  const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/maze.json");
  const auto n = normalization_2d(o);
  auto polygons = o.polygons;
  for (auto& p : polygons)
    for (auto& x : p) x = n.to_normalized(x);
  return decompose_2d(polygons);
}

TEST(SqueezeRoadmap, ThreadCountDoesNotChangeTheGraph) {
  const auto d = maze_decomposition();
  const SqueezeRoadmap<2> one(d.coarse, two_finger_distance<2>(d.coarse), 1e-9, 1);
  const SqueezeRoadmap<2> two(d.coarse, two_finger_distance<2>(d.coarse), 1e-9, 2);
  ASSERT_EQ(one.sets().size(), two.sets().size());
  for (std::size_t i = 0; i < one.sets().size(); ++i) {
    EXPECT_EQ(one.sets()[i].critical, two.sets()[i].critical);
    EXPECT_EQ(one.sets()[i].representative, two.sets()[i].representative);
  }
  EXPECT_EQ(one.stats().subproblems, two.stats().subproblems);
}

}  // namespace
}  // namespace caging

namespace caging {
namespace {

// Undecided subproblems (solver failures) never make or raise a cage: with
// about one subproblem in k failing, every reported set lies in a set of the
// exact roadmap, with a critical value no higher.
TEST(SqueezeRoadmap, FailedSubproblemsStayOnTheSafeSide) {
  const Decomposition<2> d = maze_decomposition();
  const SqueezeRoadmap<2> exact(d.coarse, two_finger_distance<2>(d.coarse), 1e-9, 1);
  for (int k : {2, 3, 7}) {
    SqueezeProblem<2> failing = two_finger_distance<2>(d.coarse);
    auto inner = failing.minimize;
    auto count = std::make_shared<std::atomic<int>>(0);
    failing.minimize = [inner, count, k](const std::vector<FingerRegion>& r, bool want) {
      SubproblemResult out = inner(r, want);
      // Fail by the subproblem itself (not call order), so threads do not matter.
      std::size_t h = 0;
      for (const auto& g : r) h = h * 131 + static_cast<std::size_t>(g.cell * 7 + g.facet + 3);
      if (h % static_cast<std::size_t>(k) == 0) {
        ++*count;
        SubproblemResult failed;
        failed.status = SubproblemResult::Status::kNumericalFailure;
        return failed;
      }
      return out;
    };
    const SqueezeRoadmap<2> safe(d.coarse, std::move(failing), 1e-9, 1);
    ASSERT_GT(count->load(), 0);
    EXPECT_GT(safe.stats().numerical_failures, 0);
    // A failed cell inside an exact set becomes an exit and may split the set
    // into pieces, each with a lower critical value: the count may grow, but
    // every piece is a true cage.
    for (const auto& s : safe.sets()) {
      // The set's representative cell is caged in the exact roadmap too, at a critical value no lower.
      const int node = exact.node_of(safe.cells_of(s.representative));
      ASSERT_GE(node, 0);
      ASSERT_GE(exact.set_of(node), 0) << "a cage the exact roadmap does not have (k = " << k << ")";
      EXPECT_LE(s.critical, exact.critical(node) + 1e-12);
    }
  }
}

}  // namespace
}  // namespace caging
