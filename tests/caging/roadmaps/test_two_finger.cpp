// Two-finger squeezing and stretching: hand-derived values, invariances, and a
// brute-force grid minimax search that any reported critical value must not beat.
#include <cmath>
#include <functional>
#include <iostream>
#include <queue>

#include <cctype>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "support/test_shapes.h"
#include "caging/io/result_json.h"

namespace caging {
namespace {

using test::c_shape;
using test::polygon_object;
using test::transformed;

// An E shape: two notches.
Object e_shape() {
  return polygon_object(
      {{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 2}, {4, 2}, {4, 3}, {1, 3}, {1, 4}, {4, 4}, {4, 5}, {0, 5}}});
}

int count(const CageResult& r, CageMode mode) {
  int n = 0;
  for (const auto& s : r.solution_sets) n += s.mode == mode;
  return n;
}

Placement placement(Vec2 a, Vec2 b) { return {Eigen::VectorXd(a), Eigen::VectorXd(b)}; }

TEST(TwoFinger, ConvexPolygonHasNoCages) {
  const Object hexagon = polygon_object(
      {{{1, 0}, {0.5, 0.8660254}, {-0.5, 0.8660254}, {-1, 0}, {-0.5, -0.8660254}, {0.5, -0.8660254}}});
  const TwoFingerCaging caging(hexagon);
  EXPECT_EQ(caging.result().solution_sets.size(), 0u);
  CageOptions triangulated;
  triangulated.decomposition.merge_cells = false;
  EXPECT_EQ(TwoFingerCaging(hexagon, triangulated).result().solution_sets.size(), 0u);
}

TEST(TwoFinger, CShapeHandDerived) {
  // Finger 1 in the notch against the inner wall, finger 2 outside the left
  // wall: distance 1. To escape, finger 2 must round a corner (0,0) or (0,4)
  // while finger 1 is still in the notch, nearest at (1,1) or (1,3): sqrt(2).
  const TwoFingerCaging caging(c_shape());
  const auto& r = caging.result();
  ASSERT_EQ(count(r, CageMode::kSqueeze), 1);
  EXPECT_EQ(count(r, CageMode::kStretch), 0);
  const SolutionSet& s = r.solution_sets[0];
  EXPECT_NEAR(s.critical_value, std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.representative_dispersion, 1.0, 1e-9);
  EXPECT_NEAR(s.quality, std::sqrt(2.0) - 1.0, 1e-9);
  // The representative is a grasp across the left wall: x = 0 and x = 1 at equal y.
  const double xa = std::min(s.representative[0](0), s.representative[1](0));
  const double xb = std::max(s.representative[0](0), s.representative[1](0));
  EXPECT_NEAR(xa, 0.0, 1e-9);
  EXPECT_NEAR(xb, 1.0, 1e-9);
  EXPECT_NEAR(s.representative[0](1), s.representative[1](1), 1e-9);
}

TEST(TwoFinger, TriangulationAndMergedCellsAgree) {
  for (const Object& o : {c_shape(), e_shape()}) {
    CageOptions triangulated;
    triangulated.decomposition.merge_cells = false;
    const auto a = TwoFingerCaging(o).result();
    const auto b = TwoFingerCaging(o, triangulated).result();
    ASSERT_EQ(a.solution_sets.size(), b.solution_sets.size());
    for (std::size_t i = 0; i < a.solution_sets.size(); ++i) {
      EXPECT_NEAR(a.solution_sets[i].critical_value, b.solution_sets[i].critical_value, 1e-9);
      EXPECT_NEAR(a.solution_sets[i].representative_dispersion, b.solution_sets[i].representative_dispersion, 1e-9);
    }
    EXPECT_LT(a.stats.workspace_cells, b.stats.workspace_cells);
  }
}

TEST(TwoFinger, RigidMotionAndScalingInvariance) {
  for (const Object& o : {c_shape(), e_shape()}) {
    const auto base = TwoFingerCaging(o).result();
    const double scale = 2.5;
    const auto moved = TwoFingerCaging(transformed(o, 0.7, {3.0, -2.0}, scale)).result();
    ASSERT_EQ(base.solution_sets.size(), moved.solution_sets.size());
    for (std::size_t i = 0; i < base.solution_sets.size(); ++i) {
      const auto& a = base.solution_sets[i];
      const auto& b = moved.solution_sets[i];
      EXPECT_EQ(a.mode, b.mode);
      EXPECT_NEAR(b.critical_value, scale * a.critical_value, 1e-9 * scale);
      EXPECT_NEAR(b.representative_dispersion, scale * a.representative_dispersion, 1e-9 * scale);
    }
  }
}

TEST(TwoFinger, QueriesAndRelabelling) {
  const TwoFingerCaging caging(c_shape());
  const auto inside = caging.query(placement({1.1, 2.0}, {-0.1, 2.0}));
  EXPECT_TRUE(inside.squeeze.caged);
  EXPECT_NEAR(*inside.squeeze.critical_value, std::sqrt(2.0), 1e-9);
  EXPECT_EQ(*inside.squeeze.solution_set, 0);
  EXPECT_NEAR(inside.squeeze.dispersion, 1.2, 1e-12);
  EXPECT_FALSE(inside.stretch.caged);
  const auto swapped = caging.query(placement({-0.1, 2.0}, {1.1, 2.0}));
  EXPECT_EQ(swapped.squeeze.caged, inside.squeeze.caged);
  EXPECT_EQ(*swapped.squeeze.critical_value, *inside.squeeze.critical_value);
  // Wider than the critical value: not caged.
  EXPECT_FALSE(caging.query(placement({1.1, 2.0}, {-0.4, 2.0})).squeeze.caged);
  // Both outside, or both in the notch: not caged.
  EXPECT_FALSE(caging.query(placement({-0.5, 2.0}, {-0.1, 2.0})).squeeze.caged);
  EXPECT_FALSE(caging.query(placement({2.0, 2.0}, {3.0, 1.5})).squeeze.caged);
  // Far outside the workspace box: not caged, no error.
  EXPECT_FALSE(caging.query(placement({100.0, 2.0}, {1.1, 2.0})).squeeze.caged);
}

TEST(TwoFinger, BadQueriesAreInputErrors) {
  const TwoFingerCaging caging(c_shape());
  try {
    (void)caging.query(placement({1.1, 2.0}, {0.5, 2.0}));
    FAIL() << "finger inside the object was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("finger 2 is inside the object"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)caging.query({Eigen::VectorXd(Vec2(1.1, 2.0))}), InputError);
  EXPECT_THROW((void)caging.query({Eigen::VectorXd(Vec2(1.1, 2.0)), Eigen::VectorXd(Vec3(1, 2, 3))}), InputError);
  EXPECT_THROW((void)caging.query(placement({NAN, 2.0}, {1.1, 2.0})), InputError);
}

TEST(TwoFinger, JsonIsByteIdenticalAcrossRuns) {
  const auto a = dump_json(cages_to_json(TwoFingerCaging(e_shape()).result(), "e", false));
  const auto b = dump_json(cages_to_json(TwoFingerCaging(e_shape()).result(), "e", false));
  EXPECT_EQ(a, b);
}

// ---- brute force: bottleneck search over a grid of finger placements ----
//
// The objects' vertices lie on the grid, so every grid cell is entirely inside
// or outside the object. A grid path moves one finger to one of its 8
// neighbours along a segment that avoids the object's interior; its cost is
// the greatest distance at its grid placements (the distance is convex along
// each move). Every grid path is a real escape path, so the grid's critical
// value is an upper bound: a reported squeezing critical value above it would
// be unsafe.

using caging::test::strictly_inside;

// A move is valid when it crosses no edge properly and no sample along it is
// strictly inside (exact enough for the test objects, all of whose vertices
// are off the sample points or on the grid).
bool segment_free(const Object& o, const Vec2& p, const Vec2& q) {
  auto cross = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  };
  for (const auto& poly : o.polygons)
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % poly.size()];
      const double d1 = cross(p, q, a), d2 = cross(p, q, b), d3 = cross(a, b, p), d4 = cross(a, b, q);
      if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return false;
    }
  for (int k = 1; k < 16; ++k)
    if (strictly_inside(o, p + (q - p) * (k / 16.0))) return false;
  return true;
}

struct Grid {
  std::vector<Vec2> points;
  std::vector<std::vector<int>> neighbours;
};

Grid make_grid(const Object& o, double lo, double hi, double step) {
  const int n = static_cast<int>(std::round((hi - lo) / step)) + 1;
  Grid g;
  std::vector<int> id(n * n, -1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 p(lo + i * step, lo + j * step);
      if (!strictly_inside(o, p)) {
        id[i * n + j] = static_cast<int>(g.points.size());
        g.points.push_back(p);
      }
    }
  g.neighbours.resize(g.points.size());
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = id[i * n + j];
      if (a < 0) continue;
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          const int ii = i + di, jj = j + dj;
          if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= n || jj >= n) continue;
          const int b = id[ii * n + jj];
          if (b < 0) continue;
          if (!segment_free(o, g.points[a], g.points[b])) continue;
          g.neighbours[a].push_back(b);
        }
    }
  return g;
}

// Bottleneck search over ordered grid placements (i, j). `better(a, b)` is
// true when value a beats b; `combine` joins the path value with the next
// placement's distance (max for squeezing, min for stretching); exits start
// with their own distance.
template <class Better, class Combine>
std::vector<double> grid_bottleneck(const Grid& g, const std::vector<long>& exits, double worst, Better better,
                                    Combine combine) {
  const int n = static_cast<int>(g.points.size());
  std::vector<double> crit(static_cast<std::size_t>(n) * n, worst);
  using Entry = std::pair<double, long>;
  auto heap_order = [&](const Entry& a, const Entry& b) { return better(b.first, a.first); };
  std::priority_queue<Entry, std::vector<Entry>, decltype(heap_order)> heap(heap_order);
  for (long v : exits) {
    crit[v] = (g.points[v / n] - g.points[v % n]).norm();
    heap.push({crit[v], v});
  }
  while (!heap.empty()) {
    const auto [c, v] = heap.top();
    heap.pop();
    if (c != crit[v]) continue;
    const int i = static_cast<int>(v / n), j = static_cast<int>(v % n);
    auto relax = [&](int a, int b) {
      const long w = static_cast<long>(a) * n + b;
      const double cand = combine(c, (g.points[a] - g.points[b]).norm());
      if (better(cand, crit[w])) crit[w] = cand, heap.push({cand, w});
    };
    for (int k : g.neighbours[i]) relax(k, j);
    for (int k : g.neighbours[j]) relax(i, k);
  }
  return crit;
}

// Squeezing: exits are collapsed placements (i, i).
std::vector<double> grid_squeeze_critical(const Grid& g) {
  const long n = static_cast<long>(g.points.size());
  std::vector<long> exits;
  for (long i = 0; i < n; ++i) exits.push_back(i * n + i);
  return grid_bottleneck(
      g, exits, std::numeric_limits<double>::infinity(), [](double a, double b) { return a < b; },
      [](double a, double b) { return std::max(a, b); });
}

// Queries every ordered grid placement; each one caged in `mode` is compared
// with the grid's critical value there. Safety: every grid path is a real
// escape path, so a squeezing value above the grid's, or a stretching one
// below it, would be unsafe. Tightness on grid-aligned objects: some grid
// placement of every set attains its value. Returns the caged placements.
int expect_safe_and_tight_on_grid(const TwoFingerCaging& caging, const Grid& g, const std::vector<double>& crit,
                                  CageMode mode) {
  const int n = static_cast<int>(g.points.size());
  const auto& sets = caging.result().solution_sets;
  const double beyond = mode == CageMode::kSqueeze ? 1.0 : -1.0;  // the unsafe side of the grid's value
  std::vector<char> matched(sets.size(), 0);
  int caged = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto q = caging.query(placement(g.points[i], g.points[j]));
      const auto& a = mode == CageMode::kSqueeze ? q.squeeze : q.stretch;
      if (!a.caged) continue;
      ++caged;
      const double grid = crit[static_cast<std::size_t>(i) * n + j];
      if (beyond * (*a.critical_value - grid) > 1e-9) {
        ADD_FAILURE() << "unsafe " << to_string(mode) << " value " << *a.critical_value << " (grid " << grid << ") at "
                      << g.points[i].transpose() << " | " << g.points[j].transpose();
        return caged;
      }
      if (std::abs(*a.critical_value - grid) < 1e-9) matched[*a.solution_set] = 1;
    }
  for (std::size_t k = 0; k < sets.size(); ++k)
    if (sets[k].mode == mode) {
      EXPECT_TRUE(matched[k]) << to_string(mode) << " set " << k << " critical " << sets[k].critical_value;
    }
  return caged;
}

void check_against_grid(const Object& o, double lo, double hi, double step, int expected_cages) {
  const TwoFingerCaging caging(o);
  const Grid g = make_grid(o, lo, hi, step);
  EXPECT_GT(expect_safe_and_tight_on_grid(caging, g, grid_squeeze_critical(g), CageMode::kSqueeze), 0);
  EXPECT_EQ(count(caging.result(), CageMode::kSqueeze), expected_cages);
}

// Stretching critical value (greatest, over grid paths to an exit, of the least
// distance on the path); exits have both fingers outside the circumscribed
// ball, from where the formation translates away (Proposition 5).
std::vector<double> grid_stretch_critical(const Grid& g, const Vec2& center, double radius) {
  const long n = static_cast<long>(g.points.size());
  std::vector<long> exits;
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < n; ++j)
      if ((g.points[i] - center).norm() > radius && (g.points[j] - center).norm() > radius) exits.push_back(i * n + j);
  return grid_bottleneck(
      g, exits, -1.0, [](double a, double b) { return a > b; }, [](double a, double b) { return std::min(a, b); });
}

void check_stretch_against_grid(const Object& o, double lo, double hi, double step) {
  const TwoFingerCaging caging(o);
  Vec2 bmin = o.polygons[0][0], bmax = bmin;
  for (const auto& p : o.polygons)
    for (const auto& x : p) bmin = bmin.cwiseMin(x), bmax = bmax.cwiseMax(x);
  const Vec2 center = 0.5 * (bmin + bmax);
  double radius = 0.0;
  for (const auto& p : o.polygons)
    for (const auto& x : p) radius = std::max(radius, (x - center).norm());
  const Grid g = make_grid(o, lo, hi, step);
  const int caged = expect_safe_and_tight_on_grid(caging, g, grid_stretch_critical(g, center, radius), CageMode::kStretch);
  EXPECT_EQ(caged > 0, count(caging.result(), CageMode::kStretch) > 0);
}

// Canonical objects (vertices off the grid): safety at every grid placement, and
// each solution set that the grid resolves is matched within the grid error.
class CanonicalBruteForce : public ::testing::TestWithParam<std::string> {};

TEST_P(CanonicalBruteForce, SqueezeAgreesWithGridWithinGridError) {
  const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + GetParam());
  Vec2 bmin = o.polygons[0][0], bmax = bmin;
  for (const auto& p : o.polygons)
    for (const auto& x : p) bmin = bmin.cwiseMin(x), bmax = bmax.cwiseMax(x);
  const double extent = (bmax - bmin).maxCoeff();
  const double step = extent / 24.0;
  const double lo = std::min(bmin.x(), bmin.y()) - 0.2 * extent, hi = std::max(bmax.x(), bmax.y()) + 0.2 * extent;
  const TwoFingerCaging caging(o);
  const Grid g = make_grid(o, lo, hi, step);
  const auto crit = grid_squeeze_critical(g);
  const int n = static_cast<int>(g.points.size());
  const auto& sets = caging.result().solution_sets;
  std::vector<double> best_gap(sets.size(), std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j) {  // the labellings are one cage (tested elsewhere)
      const auto a = caging.query(placement(g.points[i], g.points[j]));
      if (!a.squeeze.caged) continue;
      const double gap = crit[static_cast<std::size_t>(i) * n + j] - *a.squeeze.critical_value;
      ASSERT_GE(gap, -1e-9) << GetParam() << ": unsafe at " << g.points[i].transpose() << " | "
                            << g.points[j].transpose();
      best_gap[*a.squeeze.solution_set] = std::min(best_gap[*a.squeeze.solution_set], gap);
    }
  int resolved = 0, squeeze = 0;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    if (sets[k].mode != CageMode::kSqueeze) continue;
    ++squeeze;
    if (!std::isfinite(best_gap[k])) continue;  // the set is too small for the grid
    ++resolved;
    EXPECT_LE(best_gap[k], 4.0 * step) << GetParam() << " set " << k << " critical " << sets[k].critical_value;
  }
  std::cout << GetParam() << ": grid step " << step << ", resolved " << resolved << " of " << squeeze << " sets\n";
  EXPECT_GE(2 * resolved, squeeze) << GetParam() << ": the grid resolved " << resolved << " of " << squeeze;
}

INSTANTIATE_TEST_SUITE_P(Objects, CanonicalBruteForce, ::testing::Values("star.json", "jigsaw.json", "saw_k3.json"));

// A square with a sack-like pocket whose mouth (width 1) is narrower than the pocket.
Object sack() {
  return polygon_object({{{0, 0}, {4, 0}, {4, 4}, {2.5, 4}, {2.5, 3}, {3, 3}, {3, 1}, {1, 1}, {1, 3}, {1.5, 3},
                          {1.5, 4}, {0, 4}}});
}

TEST(TwoFingerBruteForce, CShapeGrid) { check_against_grid(c_shape(), -1.0, 5.0, 0.25, 1); }
TEST(TwoFingerBruteForce, EShapeGrid) { check_against_grid(e_shape(), -1.0, 6.0, 0.25, 2); }
TEST(TwoFingerBruteForce, SackStretchGrid) {
  // Two fingers pressing apart in the 2 x 2 pocket, on either diagonal
  // (2 sqrt 2 apart): one leaves through the mouth [1.5, 2.5] x {3} while the
  // other waits in the far corner, at best (1.5, 3) | (3, 1), 2.5 apart.
  const auto r = TwoFingerCaging(sack()).result();
  ASSERT_EQ(count(r, CageMode::kStretch), 2);
  for (const auto& s : r.solution_sets)
    if (s.mode == CageMode::kStretch) {
      EXPECT_NEAR(s.critical_value, 2.5, 1e-9);
      EXPECT_NEAR(s.representative_dispersion, std::sqrt(8.0), 1e-9);
    }
  check_stretch_against_grid(sack(), -1.5, 5.5, 0.25);
}
TEST(TwoFingerBruteForce, CShapeStretchGrid) { check_stretch_against_grid(c_shape(), -1.5, 5.5, 0.25); }

}  // namespace
}  // namespace caging

namespace caging {
namespace {

struct Expected {
  const char* name;
  int squeeze;
  int stretch;
};

class CanonicalCounts : public ::testing::TestWithParam<Expected> {};

// Counts pinned from this implementation; the 3D ones equal the thesis's
// Table 3.1 (hexagon 1/0, culled box 5/1, crate 6/0), the saw blades the
// (k-1)^2 distinct cages of Figure 1.3, the convex objects none.
TEST_P(CanonicalCounts, SolutionSetCounts) {
  const Expected e = GetParam();
  const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + e.name);
  const auto r = TwoFingerCaging(o).result();
  EXPECT_EQ(count(r, CageMode::kSqueeze), e.squeeze) << e.name;
  EXPECT_EQ(count(r, CageMode::kStretch), e.stretch) << e.name;
  for (const auto& s : r.solution_sets) {
    EXPECT_GT(s.quality, 0.0);
    if (s.mode == CageMode::kSqueeze) {
      EXPECT_LT(s.representative_dispersion, s.critical_value);
    } else {
      EXPECT_GT(s.representative_dispersion, s.critical_value);
    }
    // The representative is a caging placement of its own set.
    const auto a = TwoFingerCaging(o).query(s.representative);
    const auto& m = s.mode == CageMode::kSqueeze ? a.squeeze : a.stretch;
    EXPECT_NEAR(m.dispersion, s.representative_dispersion, 1e-9);
  }
}

INSTANTIATE_TEST_SUITE_P(Objects, CanonicalCounts,
                         ::testing::Values(Expected{"saw_k3.json", 4, 0}, Expected{"saw_k4.json", 9, 0},
                                           Expected{"saw_k6.json", 25, 0}, Expected{"convex_polygon.json", 0, 0},
                                           Expected{"convex_polyhedron.off", 0, 0}, Expected{"hexagon.off", 1, 0},
                                           Expected{"culled.off", 5, 1}, Expected{"crate.off", 6, 0}),
                         [](const auto& info) {
                           std::string n = info.param.name;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

Object transformed_mesh(const Object& o, const Eigen::Matrix3d& r, const Vec3& shift, double scale) {
  Object out = o;
  for (auto& p : out.mesh.vertices) p = scale * (r * p) + shift;
  return out;
}

TEST(TwoFinger3D, RigidMotionAndScalingInvariance) {
  for (const char* name : {"culled.off", "crate.off"}) {
    const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
    const auto base = TwoFingerCaging(o).result();
    const Eigen::Matrix3d r =
        (Eigen::AngleAxisd(0.4, Vec3::UnitZ()) * Eigen::AngleAxisd(-1.1, Vec3(1, 2, 3).normalized())).toRotationMatrix();
    const double scale = 0.3;
    const auto moved = TwoFingerCaging(transformed_mesh(o, r, {5, -7, 2}, scale)).result();
    ASSERT_EQ(count(base, CageMode::kSqueeze), count(moved, CageMode::kSqueeze)) << name;
    ASSERT_EQ(count(base, CageMode::kStretch), count(moved, CageMode::kStretch)) << name;
    std::vector<double> a, b;
    for (const auto& s : base.solution_sets) a.push_back(s.critical_value * scale);
    for (const auto& s : moved.solution_sets) b.push_back(s.critical_value);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-9) << name;
  }
}

TEST(TwoFinger3D, CulledBoxQueries) {
  const Object o = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/culled.off");
  const TwoFingerCaging caging(o);
  const auto& sets = caging.result().solution_sets;
  // Every representative answers as caged in its own set, under both labellings.
  for (const auto& s : sets) {
    const auto a = caging.query(s.representative);
    const auto b = caging.query({s.representative[1], s.representative[0]});
    const auto& ma = s.mode == CageMode::kSqueeze ? a.squeeze : a.stretch;
    const auto& mb = s.mode == CageMode::kSqueeze ? b.squeeze : b.stretch;
    ASSERT_TRUE(ma.caged) << "set " << s.id;
    EXPECT_EQ(*ma.solution_set, s.id);
    EXPECT_NEAR(*ma.critical_value, s.critical_value, 1e-12);
    ASSERT_TRUE(mb.caged);
    EXPECT_EQ(*mb.solution_set, s.id);
  }
}

}  // namespace
}  // namespace caging
