// Property tests of the 2D free-space decomposition on the canonical objects.
#include <random>

#include <gtest/gtest.h>

#include "caging/decomposition/decomposition.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/normalization.h"

namespace caging {
namespace {

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

bool inside_polygons(const std::vector<std::vector<Vec2>>& polygons, const Vec2& q) {
  bool inside = false;
  for (const auto& p : polygons)
    for (std::size_t i = 0, j = p.size() - 1; i < p.size(); j = i++)
      if ((p[i].y() > q.y()) != (p[j].y() > q.y()) &&
          q.x() < p[j].x() + (q.y() - p[j].y()) * (p[i].x() - p[j].x()) / (p[i].y() - p[j].y()))
        inside = !inside;
  return inside;
}

void check_complex(const CellComplex<2>& cx, const std::vector<std::vector<Vec2>>& polygons, double h,
                   const std::string& what) {
  double object_area = 0.0;
  for (const auto& p : polygons) object_area += polygon_area(p);
  double total = 0.0;
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) {
    const auto& cell = cx.cells[c];
    total += cx.measure(c);
    EXPECT_GT(cx.measure(c), 0.0) << what << " cell " << c;
    // Convex, and the H- and V-representations agree.
    for (int v : cell.vertices)
      for (std::size_t k = 0; k < cell.normals.size(); ++k)
        EXPECT_LE(cell.normals[k].dot(cx.points[v]) - cell.offsets[k], 1e-12) << what << " cell " << c;
  }
  EXPECT_NEAR(total, 4 * h * h - object_area, 1e-9) << what;
  // Every interior facet joins two different cells and lies on both.
  for (const auto& f : cx.facets) {
    EXPECT_NE(f.cells[0], f.cells[1]);
    EXPECT_GE(f.vertices.size(), 2u);
    for (int side = 0; side < 2; ++side) {
      const auto& verts = cx.cells[f.cells[side]].vertices;
      for (int v : f.vertices) EXPECT_NE(std::find(verts.begin(), verts.end(), v), verts.end()) << what;
    }
  }
  // Random points: in exactly one cell (strictly), or inside the object.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-h, h);
  for (int t = 0; t < 2000; ++t) {
    const Vec2 q(u(rng), u(rng));
    int hits = 0;
    for (const auto& cell : cx.cells) {
      bool in = true;
      for (std::size_t k = 0; k < cell.normals.size(); ++k) in = in && cell.normals[k].dot(q) < cell.offsets[k] - 1e-9;
      hits += in;
    }
    const bool near_boundary = cx.locate(q, 1e-9) >= 0 && hits == 0;
    if (near_boundary) continue;
    EXPECT_EQ(hits, inside_polygons(polygons, q) ? 0 : 1) << what << " at " << q.transpose();
    if (hits == 1) {
      EXPECT_GE(cx.locate(q), 0);
    }
  }
}

class CanonicalDecomposition : public ::testing::TestWithParam<std::string> {};

TEST_P(CanonicalDecomposition, CellsAreConvexDisjointAndFillTheFreeSpace) {
  const Object object = load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + GetParam());
  const auto n = normalization_2d(object);
  auto polygons = object.polygons;
  for (auto& p : polygons)
    for (auto& x : p) x = n.to_normalized(x);
  for (const auto& p : polygons)
    for (const auto& x : p) EXPECT_LE(x.norm(), 1.0 + 1e-12);
  const Decomposition<2> d = decompose_2d(polygons);
  check_complex(d.fine, polygons, d.box_half_width, GetParam() + " fine");
  check_complex(d.coarse, polygons, d.box_half_width, GetParam() + " coarse");
  for (const auto& cell : d.fine.cells) EXPECT_EQ(cell.vertices.size(), 3u);
  EXPECT_LT(d.coarse.cells.size(), d.fine.cells.size());
  // A polygon with v vertices in a box: v + 4 points, v + 4 triangles (Euler).
  EXPECT_EQ(d.fine.points.size(), static_cast<std::size_t>(object.vertex_count() + 4));
  EXPECT_EQ(d.fine.cells.size(), static_cast<std::size_t>(object.vertex_count() + 4));
  // Coarse cells are unions of fine cells.
  ASSERT_EQ(d.fine_to_coarse.size(), d.fine.cells.size());
  std::vector<double> area(d.coarse.cells.size(), 0.0);
  for (std::size_t i = 0; i < d.fine.cells.size(); ++i) area[d.fine_to_coarse[i]] += d.fine.measure(static_cast<int>(i));
  for (std::size_t c = 0; c < area.size(); ++c) EXPECT_NEAR(area[c], d.coarse.measure(static_cast<int>(c)), 1e-9);
  // Box boundary flags: exactly the four corners.
  int on_box = 0;
  for (char b : d.on_box_boundary) on_box += b;
  EXPECT_EQ(on_box, 4);
}

INSTANTIATE_TEST_SUITE_P(Objects, CanonicalDecomposition,
                         ::testing::Values("star.json", "phone.json", "jigsaw.json", "snake.json", "gun.json",
                                           "maze.json", "convex_polygon.json", "saw_k4.json"));

TEST(Decomposition2D, TwoComponents) {
  const std::vector<std::vector<Vec2>> polygons{{{-0.9, -0.2}, {-0.1, -0.2}, {-0.1, 0.2}, {-0.9, 0.2}},
                                                {{0.1, -0.2}, {0.9, -0.2}, {0.5, 0.3}}};
  const Decomposition<2> d = decompose_2d(polygons);
  check_complex(d.fine, polygons, d.box_half_width, "two components fine");
  check_complex(d.coarse, polygons, d.box_half_width, "two components coarse");
  // Two polygons (7 vertices) in a box: 7 + 4 + 2 triangles.
  EXPECT_EQ(d.fine.cells.size(), 13u);
}

TEST(Decomposition2D, RejectsSmallBox) { EXPECT_THROW((void)decompose_2d({{{0, 0}, {1, 0}, {0, 1}}}, {2.0, true}), std::invalid_argument); }

}  // namespace
}  // namespace caging
