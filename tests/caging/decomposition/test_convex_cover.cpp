// The overlapping convex cover of box minus a convex object (thesis 4.3) and
// the n-finger roadmap on it: the same cages as on the partition.
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/decomposition/convex_cover.h"
#include "caging/decomposition/decomposition.h"
#include "caging/support/error.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/geometry/normalization.h"
#include "support/cover_cases.h"
#include "support/cover_compare.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

using test::c_shape;
using test::canonical;
using test::polygon_object;
using test::expect_same_cages;
using test::Outcome;
using test::solve;
using test::tetrahedron;

template <int D>
bool inside(const CellComplex<D>& cx, int cell, const Eigen::Matrix<double, D, 1>& p, double tol) {
  const auto& c = cx.cells[cell];
  for (std::size_t k = 0; k < c.normals.size(); ++k)
    if (c.normals[k].dot(p) > c.offsets[k] + tol) return false;
  return true;
}

TEST(ConvexCover, PolytopeVerticesOfACutSquare) {
  HalfSpaces<2> p;
  p.normals = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, Eigen::Vector2d(1, 1).normalized()};
  p.offsets = {1, 1, 1, 1, 1.0 / std::sqrt(2.0)};  // x + y <= 1 cuts the corner (1, 1)
  auto v = polytope_vertices<2>(p);
  ASSERT_EQ(v.size(), 5u);
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1]; });
  const std::vector<Eigen::Vector2d> expected{{-1, -1}, {-1, 1}, {0, 1}, {1, -1}, {1, 0}};
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_LT((v[i] - expected[i]).norm(), 1e-12) << i;
  p.offsets[4] = -3.0;  // x + y <= -3 sqrt(2)/... misses the square
  EXPECT_TRUE(polytope_vertices<2>(p).empty());
}

TEST(ConvexCover, ConvexityIsExact) {
  EXPECT_TRUE(is_convex_object(canonical("convex_polygon.json")));
  EXPECT_TRUE(is_convex_object(canonical("convex_polyhedron.off")));
  EXPECT_FALSE(is_convex_object(c_shape()));
  EXPECT_FALSE(is_convex_object(canonical("star.json")));
  EXPECT_FALSE(is_convex_object(canonical("crate.off")));
  EXPECT_FALSE(is_convex_object(canonical("hexagon.off")));
  // Two convex components are not one convex component.
  EXPECT_FALSE(is_convex_object(polygon_object({{{0, 0}, {1, 0}, {1, 1}}, {{3, 0}, {4, 0}, {4, 1}}})));
  // A collinear vertex is still convex; its two edges give one plane.
  const Object square = polygon_object({{{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}}});
  ASSERT_TRUE(is_convex_object(square));
  EXPECT_EQ(convex_object_planes<2>(square, normalization_2d(square)).normals.size(), 4u);
  EXPECT_THROW((void)convex_object_planes<2>(c_shape(), normalization_2d(c_shape())), InputError);
}

// Every cell lies outside the object, every free point is in some cell, and
// the facets are exactly the pairs of cells that overlap in a full-dimensional set.
template <int D>
void check_cover(const Object& o, std::size_t faces) {
  using Point = Eigen::Matrix<double, D, 1>;
  Normalization<D> norm;
  if constexpr (D == 2) norm = normalization_2d(o);
  else norm = normalization_3d(o);
  const HalfSpaces<D> planes = convex_object_planes<D>(o, norm);
  ASSERT_EQ(planes.normals.size(), faces);
  const double h = 4.0;
  const CellComplex<D> cx = convex_object_cover<D>(planes, h);
  ASSERT_TRUE(cx.overlapping);
  ASSERT_EQ(cx.cells.size(), faces);
  for (std::size_t c = 0; c < faces; ++c) {
    // Cell c is {x in box : planes[c] . x >= offset}.
    for (int v : cx.cells[c].vertices) {
      EXPECT_GE(planes.normals[c].dot(cx.points[v]), planes.offsets[c] - 1e-12);
      EXPECT_LE(cx.points[v].cwiseAbs().maxCoeff(), h + 1e-12);
    }
    EXPECT_GT(cx.measure(static_cast<int>(c)), 0.0);
  }
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-h, h);
  for (int s = 0; s < 4000; ++s) {
    Point p;
    for (int k = 0; k < D; ++k) p(k) = u(rng);
    bool outside = false;
    for (std::size_t f = 0; f < faces; ++f) outside = outside || planes.normals[f].dot(p) >= planes.offsets[f];
    EXPECT_EQ(cx.locate(p, 0.0) >= 0, outside);
  }
  // Overlaps: sample each pair; a common sample point proves a full-dimensional overlap.
  std::vector<std::vector<char>> is_facet(faces, std::vector<char>(faces, 0));
  for (const auto& f : cx.facets) {
    is_facet[f.cells[0]][f.cells[1]] = is_facet[f.cells[1]][f.cells[0]] = 1;
    for (int v : f.vertices) {
      EXPECT_TRUE(inside(cx, f.cells[0], cx.points[v], 1e-9));
      EXPECT_TRUE(inside(cx, f.cells[1], cx.points[v], 1e-9));
    }
  }
  for (int s = 0; s < 20000; ++s) {
    Point p;
    for (int k = 0; k < D; ++k) p(k) = u(rng);
    std::vector<int> in;
    for (int c = 0; c < static_cast<int>(faces); ++c)
      if (inside(cx, c, p, -1e-6)) in.push_back(c);  // strictly inside: the overlap has interior there
    for (std::size_t a = 0; a < in.size(); ++a)
      for (std::size_t b = a + 1; b < in.size(); ++b) EXPECT_TRUE(is_facet[in[a]][in[b]]) << in[a] << " " << in[b];
    EXPECT_TRUE(in.empty() || cells_intersect<D>(cx, in));
  }
}

TEST(ConvexCover, CoverOfTheConvexPolygon) { check_cover<2>(canonical("convex_polygon.json"), 6); }
TEST(ConvexCover, CoverOfTheConvexPolyhedron) { check_cover<3>(canonical("convex_polyhedron.off"), 8); }

TEST(ConvexCover, HellyIntersectionOfCells) {
  // A square object: the cells beyond opposite sides are disjoint, neighbours meet.
  const Object square = polygon_object({{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}});
  const auto norm = normalization_2d(square);
  const CellComplex<2> cx = convex_object_cover<2>(convex_object_planes<2>(square, norm), 4.0);
  ASSERT_EQ(cx.cells.size(), 4u);  // bottom, right, top, left
  EXPECT_TRUE(cells_intersect<2>(cx, {0, 1}));
  EXPECT_FALSE(cells_intersect<2>(cx, {0, 2}));
  EXPECT_FALSE(cells_intersect<2>(cx, {0, 1, 2}));
  EXPECT_TRUE(cells_intersect<2>(cx, {1, 1, 2}));
  EXPECT_FALSE(cells_intersect<2>(cx, {0, 1, 2, 3}));  // four cells: every triple is tested
  // Opposite cells do not overlap; all four neighbour pairs do.
  EXPECT_EQ(cx.facets.size(), 4u);
}

// Every case has cages (two fingers never cage a convex polygon, so none has two).
TEST(ConvexCover, SameCagesAsThePartition2D) {
  const Object o = canonical("convex_polygon.json");
  struct Case {
    int fingers;
    const char* dispersion;
    std::vector<DistanceConstraint> max_distances;
  };
  const std::vector<Case> cases{{3, "adj2", {}},          {3, "maxpair", {}}, {3, "ring1", {}},
                                {3, "adjmax", {}},        {3, "adj2", {{0, 1, 4.0}}},
                                {4, "adj2", {}},          {4, "maxpair", {}}, {4, "adj2", {{0, 2, 3.0}}},
                                {4, "maxpair", {{0, 2, 3.0}}}};
  for (const auto& c : cases) {
    NFingerOptions options;
    options.fingers = c.fingers;
    options.dispersion = c.dispersion;
    options.max_distances = c.max_distances;
    const std::string what = std::to_string(c.fingers) + " fingers " + c.dispersion +
                             (c.max_distances.empty() ? "" : " maxdist");
    EXPECT_EQ(expect_same_cages(o, options, what).stats.workspace_cells, 6) << what;
  }
}

// Three fingers cage no convex polyhedron (every 3D case of the convex
// polyhedron had no cage); four cage the tetrahedron with one finger on each
// face, in 3 solution sets (the three orders around the ring) of critical
// value 4 and least dispersion 3.2.
TEST(ConvexCover, SameCagesAsThePartition3D) {
  const Object o = tetrahedron();
  // `sets` solution sets, each of critical value 4 and least dispersion 3.2.
  auto expect_sets_of_4_and_3_2 = [](const Outcome& r, std::size_t sets, const std::string& what) {
    ASSERT_EQ(r.critical.size(), sets) << what;
    for (std::size_t k = 0; k < sets; ++k) {
      EXPECT_NEAR(r.critical[k], 4.0, 1e-7) << what << " " << k;
      EXPECT_NEAR(r.representative[k], 3.2, 1e-7) << what << " " << k;
    }
  };
  NFingerOptions options;
  options.fingers = 4;
  const Outcome free = expect_same_cages(o, options, "tetrahedron 4 fingers adj2");
  EXPECT_EQ(free.stats.workspace_cells, 4);
  expect_sets_of_4_and_3_2(free, 3, "free");
  // A maximum distance on fingers 1 and 2 tells the fingers apart, so the
  // labellings of a cage become distinct sets: 12, of the same values.
  options.max_distances = {{0, 1, 1.5}};
  expect_sets_of_4_and_3_2(expect_same_cages(o, options, "tetrahedron 4 fingers adj2 maxdist"), 12, "maxdist");
}

// Query answers agree on random placements (caged, critical value), so the
// solution sets are the same sets, not only the same numbers.
TEST(ConvexCover, QueriesAgreeWithThePartition) {
  const Object o = canonical("convex_polygon.json");
  NFingerOptions options;
  options.fingers = 3;
  options.cells = SqueezeCells::kCover;
  const NFingerCaging cover(o, options);
  options.cells = SqueezeCells::kMerged;
  const NFingerCaging merged(o, options);
  const auto norm = normalization_2d(o);
  const auto planes = convex_object_planes<2>(o, norm);
  std::mt19937 rng(11);
  std::normal_distribution<double> jitter(0.0, 1.0);
  const double scales[] = {0.003, 0.01, 0.03, 0.1, 0.3};
  std::uniform_int_distribution<std::size_t> pick(0, cover.result().solution_sets.size() - 1);
  int caged = 0;
  for (int s = 0; s < 400; ++s) {
    // Near a representative (often caged), jittered, fingers outside the object.
    const auto& rep = cover.result().solution_sets[pick(rng)].representative;
    Placement x = rep;
    bool free = true;
    for (auto& p : x) {
      p += Eigen::Vector2d(jitter(rng), jitter(rng)) * scales[s % 5];
      Eigen::Vector2d q = norm.to_normalized(Eigen::Vector2d(p));
      bool out = false;
      for (std::size_t f = 0; f < planes.normals.size(); ++f) out = out || planes.normals[f].dot(q) > planes.offsets[f] + 1e-9;
      free = free && out && q.cwiseAbs().maxCoeff() < 4.0;
    }
    if (!free) continue;
    const auto a = cover.query(x), b = merged.query(x);
    ASSERT_EQ(a.caged, b.caged) << s;
    if (a.caged) {
      ++caged;
      EXPECT_NEAR(*a.critical_value, *b.critical_value, 1e-7 * *b.critical_value);
      // The sets are ordered the same way (by quality), so the ids agree too.
      EXPECT_EQ(*a.solution_set, *b.solution_set);
    }
  }
  EXPECT_GT(caged, 20);
}

// Non-convex polygons: the cover by the object's convex pieces.
TEST(PiecesCover, CoversExactlyTheFreeSpace) {
  for (const char* name : {"star.json", "saw_k3.json"}) {
    const Object o = canonical(name);
    const auto norm = normalization_2d(o);
    auto polygons = o.polygons;
    for (auto& p : polygons)
      for (auto& x : p) x = norm.to_normalized(x);
    const Decomposition<2> d = decompose_2d(polygons);
    ASSERT_FALSE(d.object_pieces.cells.empty());
    const CellComplex<2> cx = pieces_cover<2>(d.object_pieces, d.box_half_width);
    ASSERT_TRUE(cx.overlapping);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.2, 1.2);  // mostly near the object
    int free = 0;
    for (int s = 0; s < 20000; ++s) {
      const Eigen::Vector2d p(u(rng), u(rng));
      // Strictly inside the object: in some piece by more than 1e-9.
      bool in_object = false;
      for (int c = 0; c < static_cast<int>(d.object_pieces.cells.size()) && !in_object; ++c)
        in_object = inside(d.object_pieces, c, p, -1e-9);
      const bool covered = cx.locate(p, 1e-9) >= 0;
      if (in_object) {
        // No cover cell reaches into the object.
        for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) EXPECT_FALSE(inside(cx, c, p, -1e-9)) << name;
      } else {
        EXPECT_TRUE(covered) << name << " " << p.transpose();
        ++free;
      }
    }
    EXPECT_GT(free, 1000);
  }
}

TEST(PiecesCover, TwoFingersEqualTheTwoFingerRoadmap) {
  for (const char* name : {"star.json", "saw_k4.json", "jigsaw.json"}) {
    const Object o = canonical(name);
    NFingerOptions options;
    options.fingers = 2;
    options.dispersion = "distance";
    const Outcome cover = solve(o, options, SqueezeCells::kCover);
    CageOptions squeeze_only;
    squeeze_only.stretch = false;
    std::vector<double> reference;
    const TwoFingerCaging two(o, squeeze_only);
    for (const auto& s : two.result().solution_sets) reference.push_back(s.critical_value);
    std::sort(reference.begin(), reference.end());
    ASSERT_EQ(cover.critical.size(), reference.size()) << name;
    for (std::size_t i = 0; i < reference.size(); ++i) EXPECT_NEAR(cover.critical[i], reference[i], 1e-9 * reference[i]) << name;
  }
}

TEST(PiecesCover, SameCagesAsThePartition) {
  NFingerOptions options;
  options.fingers = 3;
  for (const char* name : {"star.json", "saw_k3.json"}) (void)expect_same_cages(canonical(name), options, name);
  options.max_distances = {{0, 1, 1.5}};
  (void)expect_same_cages(c_shape(), options, "C shape maxdist");
  options.fingers = 4;
  options.max_distances = {};
  (void)expect_same_cages(c_shape(), options, "C shape 4 fingers");
}

TEST(ConvexCover, ThreadCountDoesNotChangeTheResult) {
  NFingerOptions options;
  options.fingers = 4;
  options.cells = SqueezeCells::kCover;
  const Object o = canonical("convex_polygon.json");
  const NFingerCaging one(o, options);
  options.threads = 2;
  const NFingerCaging two(o, options);
  const auto& a = one.result().solution_sets;
  const auto& b = two.result().solution_sets;
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].critical_value, b[k].critical_value);
    EXPECT_EQ(a[k].representative_dispersion, b[k].representative_dispersion);
    EXPECT_EQ(a[k].finger_cells, b[k].finger_cells);
  }
  EXPECT_EQ(one.result().stats.subproblems, two.result().stats.subproblems);
}

TEST(ConvexCover, AutoSelectsTheCoverWhenItHasFewerCells) {
  NFingerOptions options;
  options.fingers = 3;
  auto chosen = [&](const Object& o) { return NFingerCaging(o, options).result().stats; };
  // 3D convex: 8 face cells instead of 18 merged cells.
  EXPECT_EQ(chosen(canonical("convex_polyhedron.off")).squeeze_cells, SqueezeCells::kCover);
  EXPECT_EQ(chosen(canonical("convex_polyhedron.off")).workspace_cells, 8);
  // 2D convex: 6 cells either way, the partition wins the tie.
  EXPECT_EQ(chosen(canonical("convex_polygon.json")).squeeze_cells, SqueezeCells::kMerged);
  // The star's convex pieces give 7 cover cells against 11 merged cells; the C shape 7 against 5.
  EXPECT_EQ(chosen(canonical("star.json")).squeeze_cells, SqueezeCells::kCover);
  EXPECT_EQ(chosen(canonical("star.json")).workspace_cells, 7);
  EXPECT_EQ(chosen(c_shape()).squeeze_cells, SqueezeCells::kMerged);
  options.cells = SqueezeCells::kCover;  // valid for a polygon (convex pieces), not for a non-convex mesh
  EXPECT_EQ(chosen(c_shape()).squeeze_cells, SqueezeCells::kCover);
  EXPECT_THROW(NFingerCaging(canonical("crate.off"), options), InputError);
  options.cells = SqueezeCells::kTriangulation;
  EXPECT_EQ(chosen(canonical("convex_polygon.json")).squeeze_cells, SqueezeCells::kTriangulation);
  EXPECT_EQ(parse_squeeze_cells("cover"), SqueezeCells::kCover);
  EXPECT_THROW((void)parse_squeeze_cells("voronoi"), InputError);
}

TEST(ConvexCover, InvariantUnderSimilarityAndRelabelling) {
  const Object o = canonical("convex_polygon.json");
  NFingerOptions options;
  options.fingers = 4;
  options.cells = SqueezeCells::kCover;
  const NFingerCaging base(o, options);
  const Outcome a = solve(o, options, SqueezeCells::kCover);
  Object moved = o;
  const double scale = 0.6;
  const Eigen::Rotation2Dd r(-0.7);
  for (auto& p : moved.polygons[0]) p = scale * (r * p) + Vec2(3, -2);
  const Outcome b = solve(moved, options, SqueezeCells::kCover);
  ASSERT_EQ(a.critical.size(), b.critical.size());
  for (std::size_t i = 0; i < a.critical.size(); ++i)
    EXPECT_NEAR(b.critical[i], scale * scale * a.critical[i], 1e-8 * std::max(1.0, a.critical[i]));
  for (const auto& s : base.result().solution_sets) {
    const auto& x = s.representative;
    for (const Placement& y : {Placement{x[1], x[2], x[3], x[0]}, Placement{x[3], x[2], x[1], x[0]}}) {
      const auto q = base.query(y);
      ASSERT_TRUE(q.caged);
      EXPECT_EQ(*q.solution_set, s.id);
    }
  }
}

TEST(ConvexCover, PolyhedronInvariantUnderSimilarity) {
  const Object o = canonical("convex_polyhedron.off");
  NFingerOptions options;
  options.fingers = 4;
  const Outcome a = solve(o, options, SqueezeCells::kCover);
  ASSERT_EQ(a.critical.size(), 6u);
  Object moved = o;
  const double scale = 2.5;
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  for (auto& p : moved.mesh.vertices) p = scale * (r * p) + Vec3(1, 7, -3);
  const Outcome b = solve(moved, options, SqueezeCells::kCover);
  ASSERT_EQ(b.critical.size(), a.critical.size());
  for (std::size_t i = 0; i < a.critical.size(); ++i)
    EXPECT_NEAR(b.critical[i], scale * scale * a.critical[i], 1e-7 * b.critical[i]);
}

}  // namespace
}  // namespace caging
