// CellComplex, simplicial_complex, merge_convex_cells and finish_decomposition
// on small hand-made complexes whose answers are known.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <stdexcept>
#include <vector>

#include "caging/decomposition/cell_complex.h"
#include "caging/decomposition/decomposition.h"

namespace caging {
namespace {

using P2 = Eigen::Vector2d;
using P3 = Eigen::Vector3d;

template <int D>
double max_violation(const CellComplex<D>& cx, int c, const Eigen::Matrix<double, D, 1>& p) {
  const auto& cell = cx.cells[c];
  double worst = -1e300;
  for (std::size_t k = 0; k < cell.normals.size(); ++k) worst = std::max(worst, cell.normals[k].dot(p) - cell.offsets[k]);
  return worst;
}

// Every cell contains all its vertices, normals are unit, facets are consistent.
template <int D>
void expect_valid(const CellComplex<D>& cx) {
  ASSERT_EQ(cx.cell_facets.size(), cx.cells.size());
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) {
    const auto& cell = cx.cells[c];
    ASSERT_EQ(cell.normals.size(), cell.offsets.size());
    ASSERT_EQ(cell.normals.size(), cell.facet_planes.size());
    for (const auto& n : cell.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-14);
    for (int v : cell.vertices) EXPECT_LE(max_violation(cx, c, cx.points[v]), 1e-12) << "cell " << c;
    for (std::size_t k = 0; k < cell.normals.size(); ++k)
      for (int v : cell.facet_planes[k]) EXPECT_NEAR(cell.normals[k].dot(cx.points[v]), cell.offsets[k], 1e-12);
  }
  for (int f = 0; f < static_cast<int>(cx.facets.size()); ++f) {
    const auto& facet = cx.facets[f];
    ASSERT_NE(facet.cells[0], facet.cells[1]);
    for (int c : facet.cells) {
      EXPECT_NE(std::find(cx.cell_facets[c].begin(), cx.cell_facets[c].end(), f), cx.cell_facets[c].end());
      for (int v : facet.vertices) EXPECT_NEAR(max_violation(cx, c, cx.points[v]), 0.0, 1e-12);
    }
  }
}

template <int D>
double total_measure(const CellComplex<D>& cx) {
  double s = 0.0;
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) s += cx.measure(c);
  return s;
}

// Unit square [0,1]^2 as two triangles; the second is given clockwise.
CellComplex<2> square() {
  return simplicial_complex<2>({P2(0, 0), P2(1, 0), P2(1, 1), P2(0, 1)}, {{{0, 1, 2}}, {{0, 3, 2}}});
}

TEST(SimplicialComplex, SquareOfTwoTriangles) {
  const CellComplex<2> cx = square();
  ASSERT_EQ(cx.cells.size(), 2u);
  ASSERT_EQ(cx.facets.size(), 1u);  // only the diagonal; the four sides are boundary
  EXPECT_EQ(cx.facets[0].cells, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(cx.facets[0].vertices, (std::vector<int>{0, 2}));
  expect_valid(cx);
  EXPECT_DOUBLE_EQ(cx.measure(0), 0.5);
  EXPECT_DOUBLE_EQ(cx.measure(1), 0.5);
  // Both cells are positively oriented after the fix.
  for (const auto& cell : cx.cells) {
    const P2 a = cx.points[cell.vertices[1]] - cx.points[cell.vertices[0]];
    const P2 b = cx.points[cell.vertices[2]] - cx.points[cell.vertices[0]];
    EXPECT_GT(a[0] * b[1] - a[1] * b[0], 0.0);
  }
  // Outward normals of triangle 0 (0,0),(1,0),(1,1): -y, +x and the diagonal (-1,1)/sqrt2.
  std::vector<P2> n = cx.cells[0].normals;
  std::sort(n.begin(), n.end(), [](const P2& a, const P2& b) { return a[0] != b[0] ? a[0] < b[0] : a[1] < b[1]; });
  EXPECT_NEAR(n[0][0], -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(n[0][1], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(n[1][1], -1.0, 1e-15);
  EXPECT_NEAR(n[2][0], 1.0, 1e-15);
  EXPECT_EQ(cx.locate(P2(0.7, 0.2)), 0);
  EXPECT_EQ(cx.locate(P2(0.2, 0.7)), 1);
  EXPECT_EQ(cx.locate(P2(1.5, 0.5)), -1);
  EXPECT_NE(cx.locate(P2(0.5, 0.5)), -1);  // on the shared diagonal
  EXPECT_EQ(cx.locate(P2(1.0 + 1e-9, 0.5)), -1);
  EXPECT_EQ(cx.locate(P2(1.0 + 1e-9, 0.5), 1e-6), 0);
}

TEST(SimplicialComplex, RejectsBadInput) {
  EXPECT_THROW((void)simplicial_complex<2>({P2(0, 0), P2(1, 0), P2(2, 0)}, {{{0, 1, 2}}}), std::invalid_argument);
  EXPECT_THROW((void)simplicial_complex<2>({P2(0, 0), P2(1, 0), P2(1, 1)}, {{{0, 1, 3}}}), std::invalid_argument);
  // Three triangles on one edge.
  EXPECT_THROW((void)simplicial_complex<2>({P2(0, 0), P2(1, 0), P2(0.5, 1), P2(0.5, -1), P2(0.5, 2)},
                                           {{{0, 1, 2}}, {{0, 1, 3}}, {{0, 1, 4}}}),
               std::invalid_argument);
}

TEST(MergeConvexCells, SquareMergesIntoOneCell) {
  std::vector<int> f2c;
  const CellComplex<2> coarse = merge_convex_cells(square(), f2c);
  ASSERT_EQ(coarse.cells.size(), 1u);
  EXPECT_EQ(coarse.facets.size(), 0u);
  EXPECT_EQ(f2c, (std::vector<int>{0, 0}));
  EXPECT_EQ(coarse.cells[0].vertices, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(coarse.cells[0].normals.size(), 4u);
  EXPECT_DOUBLE_EQ(coarse.measure(0), 1.0);
  expect_valid(coarse);
}

// L = [0,2]x[0,1] u [0,1]x[1,2]: three unit squares, six triangles.
CellComplex<2> l_shape() {
  std::vector<P2> p = {P2(0, 0), P2(1, 0), P2(2, 0), P2(0, 1), P2(1, 1), P2(2, 1), P2(0, 2), P2(1, 2)};
  return simplicial_complex<2>(p, {{{0, 1, 4}}, {{0, 4, 3}}, {{1, 2, 5}}, {{1, 5, 4}}, {{3, 4, 7}}, {{3, 7, 6}}});
}

// An L of three unit squares or cubes merges into a unit cell and a 2-cell
// block, meeting in one facet; the merged complex is valid.
template <int D>
void expect_l_merged_into_two_cells(const CellComplex<D>& coarse) {
  ASSERT_EQ(coarse.cells.size(), 2u);
  ASSERT_EQ(coarse.facets.size(), 1u);
  expect_valid(coarse);
  EXPECT_NEAR(total_measure(coarse), 3.0, 1e-13);
  std::vector<double> m = {coarse.measure(0), coarse.measure(1)};
  std::sort(m.begin(), m.end());
  EXPECT_NEAR(m[0], 1.0, 1e-14);
  EXPECT_NEAR(m[1], 2.0, 1e-14);
}

TEST(MergeConvexCells, LShapeMergesIntoTwoCells) {
  const CellComplex<2> fine = l_shape();
  EXPECT_EQ(fine.facets.size(), 5u);
  expect_valid(fine);
  std::vector<int> f2c;
  const CellComplex<2> coarse = merge_convex_cells(fine, f2c);
  expect_l_merged_into_two_cells(coarse);
  if (HasFatalFailure()) return;
  // The 2x1 rectangle keeps its flat vertex; both cells are 4-sided.
  for (const auto& cell : coarse.cells) EXPECT_EQ(cell.normals.size(), 4u);
  const int big = coarse.measure(0) > coarse.measure(1) ? 0 : 1;
  EXPECT_EQ(coarse.cells[big].vertices.size(), 6u);
  EXPECT_EQ(coarse.facets[0].vertices.size(), 2u);
  for (int c = 0; c < 6; ++c) EXPECT_TRUE(f2c[c] == 0 || f2c[c] == 1);
  // Every coarse cell's measure is the sum of its fine cells'.
  std::vector<double> sum(2, 0.0);
  for (int c = 0; c < 6; ++c) sum[f2c[c]] += fine.measure(c);
  EXPECT_DOUBLE_EQ(sum[0], coarse.measure(0));
  EXPECT_DOUBLE_EQ(sum[1], coarse.measure(1));
  // Deterministic.
  std::vector<int> f2c_again;
  const CellComplex<2> again = merge_convex_cells(fine, f2c_again);
  EXPECT_EQ(f2c_again, f2c);
  EXPECT_EQ(again.cells[0].vertices, coarse.cells[0].vertices);
}

// Rectangle [0,2]x[0,1] (two squares) under the triangle (0,1),(2,1),(3,2),
// which is split at (1,1) to meet the squares face to face. The union is not
// convex (reflex at (2,1)), so the result is the rectangle and the triangle,
// sharing a facet with three collinear vertices.
TEST(MergeConvexCells, CoarseFacetKeepsCollinearVertices) {
  std::vector<P2> p = {P2(0, 0), P2(1, 0), P2(2, 0), P2(0, 1), P2(1, 1), P2(2, 1), P2(3, 2)};
  const CellComplex<2> fine =
      simplicial_complex<2>(p, {{{0, 1, 4}}, {{0, 4, 3}}, {{1, 2, 5}}, {{1, 5, 4}}, {{3, 4, 6}}, {{4, 5, 6}}});
  std::vector<int> f2c;
  const CellComplex<2> coarse = merge_convex_cells(fine, f2c);
  ASSERT_EQ(coarse.cells.size(), 2u);
  ASSERT_EQ(coarse.facets.size(), 1u);
  expect_valid(coarse);
  EXPECT_EQ(coarse.facets[0].vertices, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(coarse.cells[0].vertices, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(coarse.cells[1].vertices, (std::vector<int>{3, 4, 5, 6}));
  EXPECT_EQ(coarse.cells[0].normals.size(), 4u);
  EXPECT_EQ(coarse.cells[1].normals.size(), 3u);
  EXPECT_DOUBLE_EQ(coarse.measure(0), 2.0);
  EXPECT_DOUBLE_EQ(coarse.measure(1), 1.0);
  EXPECT_EQ(f2c, (std::vector<int>{0, 0, 0, 0, 1, 1}));
  EXPECT_EQ(coarse.locate(P2(2.2, 1.3)), 1);
  EXPECT_EQ(coarse.locate(P2(1.5, 0.5)), 0);
  EXPECT_EQ(coarse.locate(P2(2.5, 0.5)), -1);
}

// Kuhn triangulation of the cube o + [0,1]^3: six tetrahedra around the diagonal.
void add_kuhn_cube(std::vector<P3>& pts, std::vector<std::array<int, 4>>& tets, const P3& o) {
  auto index = [&](const P3& p) {
    for (int i = 0; i < static_cast<int>(pts.size()); ++i)
      if (pts[i] == p) return i;
    pts.push_back(p);
    return static_cast<int>(pts.size()) - 1;
  };
  const std::array<std::array<int, 3>, 6> perms = {
      {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
  for (const auto& s : perms) {
    P3 p = o;
    std::array<int, 4> t{};
    t[0] = index(p);
    for (int k = 0; k < 3; ++k) {
      p[s[k]] += 1.0;
      t[k + 1] = index(p);
    }
    tets.push_back(t);
  }
}

TEST(MergeConvexCells, TriangulatedCubeMergesIntoOneCell) {
  std::vector<P3> pts;
  std::vector<std::array<int, 4>> tets;
  add_kuhn_cube(pts, tets, P3(0, 0, 0));
  const CellComplex<3> fine = simplicial_complex<3>(pts, tets);
  ASSERT_EQ(fine.cells.size(), 6u);
  EXPECT_EQ(fine.facets.size(), 6u);
  expect_valid(fine);
  for (int c = 0; c < 6; ++c) EXPECT_NEAR(fine.measure(c), 1.0 / 6.0, 1e-15);
  EXPECT_EQ(fine.locate(P3(0.5, 0.5, 0.5)) >= 0, true);
  EXPECT_EQ(fine.locate(P3(0.5, 0.5, 1.5)), -1);

  std::vector<int> f2c;
  const CellComplex<3> coarse = merge_convex_cells(fine, f2c);
  ASSERT_EQ(coarse.cells.size(), 1u);
  EXPECT_EQ(coarse.facets.size(), 0u);
  EXPECT_EQ(coarse.cells[0].vertices.size(), 8u);
  EXPECT_EQ(coarse.cells[0].normals.size(), 6u);  // coplanar half-spaces merged
  EXPECT_NEAR(coarse.measure(0), 1.0, 1e-14);
  expect_valid(coarse);
  EXPECT_EQ(coarse.locate(P3(0.9, 0.1, 0.5)), 0);
}

TEST(MergeConvexCells, LOfThreeCubesMergesIntoTwoCells) {
  std::vector<P3> pts;
  std::vector<std::array<int, 4>> tets;
  add_kuhn_cube(pts, tets, P3(0, 0, 0));
  add_kuhn_cube(pts, tets, P3(1, 0, 0));
  add_kuhn_cube(pts, tets, P3(0, 1, 0));
  const CellComplex<3> fine = simplicial_complex<3>(pts, tets);
  ASSERT_EQ(fine.cells.size(), 18u);
  EXPECT_EQ(fine.facets.size(), 18u + 2u * 2u);  // 6 per cube + 2 triangles per shared square
  expect_valid(fine);
  std::vector<int> f2c;
  const CellComplex<3> coarse = merge_convex_cells(fine, f2c);
  expect_l_merged_into_two_cells(coarse);
  if (HasFatalFailure()) return;
  EXPECT_EQ(coarse.facets[0].vertices.size(), 4u);  // one unit square
  for (const auto& cell : coarse.cells) EXPECT_EQ(cell.normals.size(), 6u);
}

TEST(FinishDecomposition, EdgesBoxFlagsAndNoMerge) {
  Decomposition<2> d;
  d.box_half_width = 1.0;
  d.fine = simplicial_complex<2>({P2(-1, -1), P2(1, -1), P2(1, 1), P2(-1, 1), P2(0, 0.25)},
                                 {{{0, 1, 4}}, {{1, 2, 4}}, {{2, 3, 4}}, {{3, 0, 4}}});
  finish_decomposition<2>(d, false);
  EXPECT_EQ(d.fine_edges, (std::vector<std::array<int, 2>>{{0, 1}, {0, 3}, {0, 4}, {1, 2}, {1, 4}, {2, 3}, {2, 4}, {3, 4}}));
  EXPECT_EQ(d.on_box_boundary, (std::vector<char>{1, 1, 1, 1, 0}));
  EXPECT_EQ(d.coarse.cells.size(), 4u);
  EXPECT_EQ(d.fine_to_coarse, (std::vector<int>{0, 1, 2, 3}));

  finish_decomposition<2>(d, true);
  // Fan around (0, 0.25): bottom+left merge first (longest edge); every other
  // union has a reflex vertex at the center, so three cells remain.
  EXPECT_EQ(d.coarse.cells.size(), 3u);
  EXPECT_EQ(d.fine_to_coarse, (std::vector<int>{0, 1, 2, 0}));
  EXPECT_NEAR(total_measure(d.coarse), 4.0, 1e-14);
  expect_valid(d.coarse);
}

}  // namespace
}  // namespace caging
