// decompose_3d: property tests on a cube, an L-shaped prism and an icosphere
// (meshes written inline, already in the normalized frame).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "caging/decomposition/decomposition.h"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/lsan_interface.h>
#endif

namespace caging {
namespace {

TriangleMesh cube_mesh(double s) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) m.vertices.emplace_back((i & 1) ? s : -s, (i & 2) ? s : -s, (i & 4) ? s : -s);
  // Outward quads (counter-clockwise from outside), two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// Prism over a counter-clockwise polygon (fan-triangulated by `caps`), z in [-hz, hz].
TriangleMesh prism_mesh(const std::vector<Eigen::Vector2d>& poly, const std::vector<std::array<int, 3>>& caps,
                        double hz) {
  TriangleMesh m;
  const int n = static_cast<int>(poly.size());
  for (const auto& p : poly) m.vertices.emplace_back(p[0], p[1], -hz);
  for (const auto& p : poly) m.vertices.emplace_back(p[0], p[1], hz);
  for (const auto& t : caps) {
    m.triangles.push_back({n + t[0], n + t[1], n + t[2]});
    m.triangles.push_back({t[0], t[2], t[1]});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

// L = [-0.6,0.6]x[-0.6,-0.2] u [-0.6,-0.2]x[-0.2,0.6], extruded to z in [-0.4, 0.4].
TriangleMesh l_mesh() {
  return prism_mesh({{-0.6, -0.6}, {0.6, -0.6}, {0.6, -0.2}, {-0.2, -0.2}, {-0.2, 0.6}, {-0.6, 0.6}},
                    {{3, 4, 5}, {3, 5, 0}, {3, 0, 1}, {3, 1, 2}}, 0.4);
}

bool inside_l(const Vec3& p) {
  if (std::abs(p[2]) >= 0.4) return false;
  const bool a = p[0] > -0.6 && p[0] < 0.6 && p[1] > -0.6 && p[1] < -0.2;
  const bool b = p[0] > -0.6 && p[0] < -0.2 && p[1] > -0.6 && p[1] < 0.6;
  return a || b;
}

// Icosahedron subdivided once and projected on the sphere of radius r: 42 vertices, 80 triangles.
TriangleMesh icosphere(double r) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  std::map<std::pair<int, int>, int> mid;
  auto midpoint = [&](int a, int b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    v.push_back(0.5 * (v[a] + v[b]));
    return mid[key] = static_cast<int>(v.size()) - 1;
  };
  std::vector<std::array<int, 3>> g;
  for (const auto& tri : f) {
    const int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
    g.push_back({tri[0], a, c});
    g.push_back({tri[1], b, a});
    g.push_back({tri[2], c, b});
    g.push_back({a, b, c});
  }
  TriangleMesh m;
  for (const auto& p : v) m.vertices.push_back(r * p.normalized());
  m.triangles = g;
  return m;
}

// Ten-pointed star (radii 0.9 and 0.45) extruded to z in [-0.35, 0.35], caps
// fanned from a center vertex: 42 vertices, 80 triangles, notched (non-convex).
constexpr int kStarCorners = 20;
Eigen::Vector2d star_corner(int k) {
  const double r = k % 2 == 0 ? 0.9 : 0.45;
  const double a = 2.0 * std::acos(-1.0) * k / kStarCorners;
  return {r * std::cos(a), r * std::sin(a)};
}

TriangleMesh star_mesh() {
  TriangleMesh m;
  const int n = kStarCorners;
  for (int z = 0; z < 2; ++z)
    for (int k = 0; k < n; ++k) m.vertices.emplace_back(star_corner(k)[0], star_corner(k)[1], z ? 0.35 : -0.35);
  m.vertices.emplace_back(0.0, 0.0, -0.35);  // 2n: bottom center
  m.vertices.emplace_back(0.0, 0.0, 0.35);   // 2n + 1: top center
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({2 * n + 1, n + i, n + j});
    m.triangles.push_back({2 * n, j, i});
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

bool inside_star(const Vec3& p) {
  if (std::abs(p[2]) >= 0.35) return false;
  const double a = std::atan2(p[1], p[0]);
  int k = static_cast<int>(std::floor(a / (2.0 * std::acos(-1.0) / kStarCorners)));
  k = ((k % kStarCorners) + kStarCorners) % kStarCorners;
  const Eigen::Vector2d u = star_corner(k), v = star_corner((k + 1) % kStarCorners);
  const Eigen::Vector2d e = v - u, q = Eigen::Vector2d(p[0], p[1]) - u;
  return e[0] * q[1] - e[1] * q[0] > 0.0;
}

double mesh_volume(const TriangleMesh& m) {
  double s = 0.0;
  for (const auto& t : m.triangles)
    s += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return s;
}

double max_violation(const CellComplex<3>& cx, int c, const Vec3& p) {
  const auto& cell = cx.cells[c];
  double worst = -1e300;
  for (std::size_t k = 0; k < cell.normals.size(); ++k) worst = std::max(worst, cell.normals[k].dot(p) - cell.offsets[k]);
  return worst;
}

int count_containing(const CellComplex<3>& cx, const Vec3& p) {
  int n = 0;
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) n += max_violation(cx, c, p) <= 0.0 ? 1 : 0;
  return n;
}

void expect_convex_and_face_to_face(const CellComplex<3>& cx, const char* name) {
  SCOPED_TRACE(name);
  ASSERT_EQ(cx.cell_facets.size(), cx.cells.size());
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) {
    const auto& cell = cx.cells[c];
    ASSERT_GE(cell.vertices.size(), 4u);
    ASSERT_GE(cell.normals.size(), 4u);
    for (const auto& n : cell.normals) ASSERT_NEAR(n.norm(), 1.0, 1e-14);
    for (int v : cell.vertices) ASSERT_LE(max_violation(cx, c, cx.points[v]), 1e-12) << "cell " << c;
    EXPECT_GT(cx.measure(c), 0.0);
  }
  std::set<std::pair<int, int>> pairs;
  for (int f = 0; f < static_cast<int>(cx.facets.size()); ++f) {
    const auto& facet = cx.facets[f];
    ASSERT_NE(facet.cells[0], facet.cells[1]);
    EXPECT_TRUE(pairs.insert(std::minmax(facet.cells[0], facet.cells[1])).second) << "facet " << f << " repeated";
    ASSERT_GE(facet.vertices.size(), 3u);
    for (int c : facet.cells) {
      const auto& cf = cx.cell_facets[c];
      EXPECT_EQ(std::count(cf.begin(), cf.end(), f), 1);
      for (int v : facet.vertices) {
        EXPECT_NEAR(max_violation(cx, c, cx.points[v]), 0.0, 1e-12) << "facet " << f << " vertex " << v;
        EXPECT_NE(std::find(cx.cells[c].vertices.begin(), cx.cells[c].vertices.end(), v), cx.cells[c].vertices.end());
      }
    }
  }
  std::size_t listed = 0;
  for (const auto& cf : cx.cell_facets) listed += cf.size();
  EXPECT_EQ(listed, 2 * cx.facets.size());
}

double total_measure(const CellComplex<3>& cx) {
  double s = 0.0;
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) s += cx.measure(c);
  return s;
}

// min_ratio: the coarse complex must have at most fine / min_ratio cells.
void check_decomposition(const TriangleMesh& mesh, const std::function<bool(const Vec3&)>& inside, const char* name,
                         double min_ratio) {
  SCOPED_TRACE(name);
  DecompositionOptions options;
  const double h = options.box_half_width;
  ASSERT_GT(mesh_volume(mesh), 0.0);
  const Decomposition<3> d = decompose_3d(mesh, options);
  const auto& fine = d.fine;
  const auto& coarse = d.coarse;
  std::printf("[%s] points %zu, fine cells %zu, coarse cells %zu, coarse facets %zu\n", name, fine.points.size(),
              fine.cells.size(), coarse.cells.size(), coarse.facets.size());
  EXPECT_EQ(d.box_half_width, h);
  ASSERT_EQ(d.fine_to_coarse.size(), fine.cells.size());
  ASSERT_EQ(coarse.points.size(), fine.points.size());

  // Every fine cell is a tetrahedron; every cell convex; facets shared by exactly two cells.
  for (const auto& cell : fine.cells) ASSERT_EQ(cell.vertices.size(), 4u);
  expect_convex_and_face_to_face(fine, "fine");
  expect_convex_and_face_to_face(coarse, "coarse");

  // Volumes: box minus object, both complexes, and per coarse cell.
  const double free_volume = std::pow(2.0 * h, 3) - mesh_volume(mesh);
  EXPECT_NEAR(total_measure(fine), free_volume, 1e-9);
  EXPECT_NEAR(total_measure(coarse), free_volume, 1e-9);
  std::vector<double> per_coarse(coarse.cells.size(), 0.0);
  for (int c = 0; c < static_cast<int>(fine.cells.size()); ++c) {
    ASSERT_GE(d.fine_to_coarse[c], 0);
    ASSERT_LT(d.fine_to_coarse[c], static_cast<int>(coarse.cells.size()));
    per_coarse[d.fine_to_coarse[c]] += fine.measure(c);
  }
  for (int c = 0; c < static_cast<int>(coarse.cells.size()); ++c)
    EXPECT_NEAR(per_coarse[c], coarse.measure(c), 1e-10) << "coarse cell " << c;

  // Fewer, larger cells.
  EXPECT_LE(min_ratio * static_cast<double>(coarse.cells.size()), static_cast<double>(fine.cells.size()));
  EXPECT_LT(coarse.cells.size(), fine.cells.size());

  // Euler characteristic of box minus a ball-like object (homotopic to S^2): V - E + F - T = 2.
  const long T = static_cast<long>(fine.cells.size());
  const long F = 4 * T - static_cast<long>(fine.facets.size());
  const long E = static_cast<long>(d.fine_edges.size());
  const long V = static_cast<long>(fine.points.size());
  EXPECT_EQ(V - E + F - T, 2);
  for (std::size_t i = 0; i < d.fine_edges.size(); ++i) {
    ASSERT_LT(d.fine_edges[i][0], d.fine_edges[i][1]);
    if (i > 0) {
      ASSERT_LT(d.fine_edges[i - 1], d.fine_edges[i]);
    }
  }

  // Box flags: exactly the points with a coordinate at +-h; the 8 corners among them; no mesh vertex.
  ASSERT_EQ(d.on_box_boundary.size(), fine.points.size());
  int corners = 0;
  int flagged = 0;
  for (std::size_t i = 0; i < fine.points.size(); ++i) {
    const Vec3& p = fine.points[i];
    const bool on = (p.array().abs() == h).any();
    EXPECT_EQ(d.on_box_boundary[i] != 0, on) << "point " << i;
    EXPECT_LE(p.cwiseAbs().maxCoeff(), h);
    corners += (p.array().abs() == h).all() ? 1 : 0;
    flagged += on ? 1 : 0;
  }
  EXPECT_EQ(corners, 8);
  EXPECT_GE(flagged, 8);
  for (const auto& v : mesh.vertices) {
    const auto it = std::find(fine.points.begin(), fine.points.end(), v);
    ASSERT_NE(it, fine.points.end());
    EXPECT_EQ(d.on_box_boundary[it - fine.points.begin()], 0);
  }
  // Boundary triangles (on one tetrahedron only) with all three points flagged tile the box surface.
  std::map<std::array<int, 3>, int> face_count;
  for (const auto& cell : fine.cells)
    for (int opp = 0; opp < 4; ++opp) {
      std::array<int, 3> key{};
      for (int k = 0, j = 0; k < 4; ++k)
        if (k != opp) key[j++] = cell.vertices[k];
      std::sort(key.begin(), key.end());
      ++face_count[key];
    }
  double box_area = 0.0;
  for (const auto& [key, count] : face_count) {
    if (count != 1) continue;
    if (d.on_box_boundary[key[0]] && d.on_box_boundary[key[1]] && d.on_box_boundary[key[2]])
      box_area += 0.5 * (fine.points[key[1]] - fine.points[key[0]]).cross(fine.points[key[2]] - fine.points[key[0]]).norm();
  }
  EXPECT_NEAR(box_area, 6.0 * 4.0 * h * h, 1e-9);

  // No overlap, full cover, locate: seeded random points.
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-h, h);
  std::uniform_real_distribution<double> near(-1.0, 1.0);
  int free_samples = 0;
  for (int s = 0; s < 3000; ++s) {
    // Half the samples near the object, where the cells are small.
    const Vec3 p = s % 2 == 0 ? Vec3(u(rng), u(rng), u(rng)) : Vec3(near(rng), near(rng), near(rng));
    const int expected = inside(p) ? 0 : 1;
    free_samples += expected;
    ASSERT_EQ(count_containing(fine, p), expected) << "fine, sample " << s;
    ASSERT_EQ(count_containing(coarse, p), expected) << "coarse, sample " << s;
    const int lf = fine.locate(p);
    const int lc = coarse.locate(p);
    if (expected == 0) {
      EXPECT_EQ(lf, -1);
      EXPECT_EQ(lc, -1);
    } else {
      ASSERT_GE(lf, 0);
      ASSERT_GE(lc, 0);
      EXPECT_LE(max_violation(fine, lf, p), 0.0);
      EXPECT_EQ(d.fine_to_coarse[lf], lc);
    }
  }
  EXPECT_GT(free_samples, 1500);
  // Cell vertices are located (within tolerance) in a cell that has them.
  for (int v : {0, 7, 8, 9}) EXPECT_GE(coarse.locate(fine.points[v]), 0);
}

TEST(Decompose3d, Cube) {
  check_decomposition(cube_mesh(0.5), [](const Vec3& p) { return p.cwiseAbs().maxCoeff() < 0.5; }, "cube", 5.0);
}

TEST(Decompose3d, LShapedPrism) { check_decomposition(l_mesh(), inside_l, "L prism", 4.0); }

TEST(Decompose3d, NotchedStarPrism) {
  const TriangleMesh m = star_mesh();
  ASSERT_EQ(m.vertices.size(), 42u);
  check_decomposition(m, inside_star, "star prism", 2.0);
}

TEST(Decompose3d, Icosphere) {
  const TriangleMesh m = icosphere(0.9);
  ASSERT_EQ(m.vertices.size(), 42u);
  // Inside the polyhedron iff on the inner side of every face plane (it is convex).
  auto inside = [&m](const Vec3& p) {
    for (const auto& t : m.triangles) {
      const Vec3 n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
      if (n.dot(p - m.vertices[t[0]]) >= 0.0) return false;
    }
    return true;
  };
  // A convex cell of the free space touches at most one face of a convex
  // object, so 80 coarse cells is a lower bound here.
  check_decomposition(m, inside, "icosphere", 1.0);
  const Decomposition<3> d = decompose_3d(m);
  EXPECT_GE(d.coarse.cells.size(), 80u);
}

TEST(Decompose3d, NoMergeCopiesFine) {
  DecompositionOptions options;
  options.merge_cells = false;
  const Decomposition<3> d = decompose_3d(l_mesh(), options);
  ASSERT_EQ(d.coarse.cells.size(), d.fine.cells.size());
  EXPECT_EQ(d.coarse.facets.size(), d.fine.facets.size());
  for (int c = 0; c < static_cast<int>(d.fine.cells.size()); ++c) EXPECT_EQ(d.fine_to_coarse[c], c);
}

TEST(Decompose3d, Deterministic) {
  const Decomposition<3> a = decompose_3d(l_mesh());
  const Decomposition<3> b = decompose_3d(l_mesh());
  ASSERT_EQ(a.fine.points.size(), b.fine.points.size());
  for (std::size_t i = 0; i < a.fine.points.size(); ++i) EXPECT_EQ(a.fine.points[i], b.fine.points[i]);
  EXPECT_EQ(a.fine_to_coarse, b.fine_to_coarse);
  ASSERT_EQ(a.coarse.facets.size(), b.coarse.facets.size());
  for (std::size_t f = 0; f < a.coarse.facets.size(); ++f) {
    EXPECT_EQ(a.coarse.facets[f].cells, b.coarse.facets[f].cells);
    EXPECT_EQ(a.coarse.facets[f].vertices, b.coarse.facets[f].vertices);
  }
}

TEST(Decompose3d, LargerBox) {
  DecompositionOptions options;
  options.box_half_width = 7.5;
  const Decomposition<3> d = decompose_3d(cube_mesh(0.5), options);
  EXPECT_NEAR(total_measure(d.coarse), 15.0 * 15.0 * 15.0 - 1.0, 1e-8);
  int flagged = 0;
  for (char f : d.on_box_boundary) flagged += f;
  EXPECT_GE(flagged, 8);
}

TEST(Decompose3d, InwardOrientedMeshGivesTheSameFreeSpace) {
  TriangleMesh m = l_mesh();
  for (auto& t : m.triangles) std::swap(t[1], t[2]);
  const Decomposition<3> d = decompose_3d(m);
  EXPECT_NEAR(total_measure(d.fine), 512.0 + mesh_volume(m), 1e-9);
  EXPECT_EQ(d.coarse.cells.size(), decompose_3d(l_mesh()).coarse.cells.size());
}

TEST(Decompose3d, RejectsBadInput) {
  TriangleMesh m = cube_mesh(0.5);
  m.vertices[3] = Vec3(5.0, 0.0, 0.0);  // outside the box of half-width 4
  EXPECT_THROW((void)decompose_3d(m), std::invalid_argument);
  m = cube_mesh(0.5);
  m.triangles[2][1] = 99;
  EXPECT_THROW((void)decompose_3d(m), std::invalid_argument);
  DecompositionOptions options;
  options.box_half_width = std::nan("");
  EXPECT_THROW((void)decompose_3d(cube_mesh(0.5), options), std::invalid_argument);
}

// Two interpenetrating cubes in one mesh: TetGen reports the self-intersection,
// we turn it into a runtime_error and nothing is printed to stdout.
TEST(Decompose3d, TetgenFailureIsAnException) {
  TriangleMesh m = cube_mesh(0.4);
  const TriangleMesh b = cube_mesh(0.4);
  const int n = static_cast<int>(m.vertices.size());
  for (const auto& v : b.vertices) m.vertices.push_back(v + Vec3(0.3, 0.2, 0.1));
  for (const auto& t : b.triangles) m.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  testing::internal::CaptureStdout();
  {
#if defined(__SANITIZE_ADDRESS__)
    // TetGen 1.5.0 leaks a few of its own buffers when it gives up (144 bytes here).
    __lsan::ScopedDisabler no_leak_check;
#endif
    EXPECT_THROW((void)decompose_3d(m), std::runtime_error);
  }
  const std::string out = testing::internal::GetCapturedStdout();
  EXPECT_EQ(out, "");
}

}  // namespace
}  // namespace caging
