// Conservative bounds of defective and dense 3D soups (scan_bounds): valid,
// nested meshes, the inner bound inside the input, the outer around it,
// handles kept, within the cell budget; the wrapped inner bound closer to
// the surface than the voxel one, and a cup's cage kept between the bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "caging/bounds/scan_bounds.h"
#include "caging/geometry/geodesic_sphere.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/support/error.h"
#include "caging/bounds/round_cup.h"
#include "support/mesh_volume.h"
#include "support/shapes_3d.h"
#include "support/winding_number.h"

namespace caging {
namespace {

// The torus around the z axis: ring radius R, tube radius r, n x m quads.
TriangleMesh torus(double R, double r, int n, int m) {
  TriangleMesh t;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      t.vertices.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      t.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      t.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return t;
}

// V - E + F of a closed triangle mesh (2 - 2 genus per component).
int euler_characteristic(const TriangleMesh& m) {
  std::set<std::pair<int, int>> edges;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  return static_cast<int>(m.vertices.size()) - static_cast<int>(edges.size()) + static_cast<int>(m.triangles.size());
}

void expect_valid_nested(const ScanBounds& b, const TriangleMesh& truth, const ScanBoundsOptions& options) {
  Object inner = b.bounds.inner, outer = b.bounds.outer;
  EXPECT_NO_THROW(validate_mesh(inner));
  EXPECT_NO_THROW(validate_mesh(outer));
  EXPECT_NO_THROW(validate_shape_bounds(b.bounds));
  EXPECT_FALSE(mesh_contact_problem(b.bounds.inner.mesh, b.bounds.outer.mesh));
  EXPECT_LE(b.cells, options.max_cells);
  EXPECT_GT(b.cells, 0);
  // Every input vertex strictly inside P+, every P- vertex inside the input.
  for (const auto& v : truth.vertices) EXPECT_NEAR(test::winding_number(b.bounds.outer.mesh, v), 1.0, 1e-6);
  for (const auto& v : b.bounds.inner.mesh.vertices) EXPECT_GT(test::winding_number(truth, v), 0.999);
}

// The inner bound is the verified wrap of the eroded inside (no fallback),
// at a clearance above the wrap's offset.
void expect_eroded_wrap(const ScanBounds& b) {
  EXPECT_EQ(b.inner_construction, "alpha wrap of the eroded inside");
  EXPECT_GT(b.clearance, b.offset);
  EXPECT_GT(b.voxel, 0.0);
}

// P- inside the clean solid and without contact with it (exact).
void expect_inside(const ScanBounds& b, const TriangleMesh& clean) {
  EXPECT_FALSE(mesh_containment_problem(b.bounds.inner.mesh, clean));
  EXPECT_FALSE(mesh_contact_problem(b.bounds.inner.mesh, clean));
}

// The same bounds, byte for byte.
void expect_same_bounds(const ScanBounds& a, const ScanBounds& b) {
  EXPECT_EQ(a.bounds.inner.mesh.vertices, b.bounds.inner.mesh.vertices);
  EXPECT_EQ(a.bounds.inner.mesh.triangles, b.bounds.inner.mesh.triangles);
  EXPECT_EQ(a.bounds.outer.mesh.vertices, b.bounds.outer.mesh.vertices);
  EXPECT_EQ(a.bounds.outer.mesh.triangles, b.bounds.outer.mesh.triangles);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.cells, b.cells);
}

TEST(ScanBounds, TorusKeepsItsHoleInBothBounds) {
  const TriangleMesh t = torus(1.0, 0.4, 40, 20);
  ScanBoundsOptions options;
  options.max_cells = 3000;
  const ScanBounds b = scan_bounds(t, "torus", options);
  expect_valid_nested(b, t, options);
  expect_eroded_wrap(b);
  expect_inside(b, t);
  EXPECT_FALSE(mesh_containment_problem(t, b.bounds.outer.mesh));
  EXPECT_EQ(euler_characteristic(b.bounds.inner.mesh), 0);
  EXPECT_EQ(euler_characteristic(b.bounds.outer.mesh), 0);
  // The centre of the ring is outside both bounds.
  EXPECT_NEAR(test::winding_number(b.bounds.outer.mesh, Vec3::Zero()), 0.0, 1e-9);
  EXPECT_NEAR(test::winding_number(b.bounds.inner.mesh, Vec3::Zero()), 0.0, 1e-9);
  EXPECT_TRUE(b.repairs.empty());
  EXPECT_GT(b.offset, 0.0);
}

TEST(ScanBounds, TorusAtATolerance) {
  const TriangleMesh t = torus(1.0, 0.4, 40, 20);
  ScanBoundsOptions options;
  options.tolerance = 0.25;
  options.max_cells = 6000;
  const ScanBounds b = scan_bounds(t, "torus", options);
  expect_valid_nested(b, t, options);
  EXPECT_DOUBLE_EQ(b.alpha, 0.25);
  EXPECT_DOUBLE_EQ(b.offset, 0.25 / 8);
  EXPECT_DOUBLE_EQ(b.voxel, 0.25 / 8);  // the eroded inside's voxels
  EXPECT_DOUBLE_EQ(b.clearance, 0.25 / 4);
  expect_eroded_wrap(b);
  EXPECT_LE(b.outer_distance, 0.25);
  EXPECT_LE(b.inner_distance, 0.5);
  EXPECT_EQ(euler_characteristic(b.bounds.inner.mesh), 0);
  EXPECT_EQ(euler_characteristic(b.bounds.outer.mesh), 0);
}

TEST(ScanBounds, DefectiveBoxesAreRepaired) {
  const TriangleMesh clean = test::box({0, 0, 0}, {2, 1, 1}).mesh;
  // Holes: two triangles removed; a duplicated and a flipped face.
  TriangleMesh holed = clean;
  holed.triangles.erase(holed.triangles.begin() + 1);  // one triangle of the top and one of the bottom
  holed.triangles.erase(holed.triangles.begin());
  TriangleMesh duplicated = clean;
  duplicated.triangles.push_back(clean.triangles[3]);
  duplicated.triangles.push_back(clean.triangles[5]);
  TriangleMesh flipped = clean;
  std::swap(flipped.triangles[2][1], flipped.triangles[2][2]);
  std::swap(flipped.triangles[7][1], flipped.triangles[7][2]);
  ScanBoundsOptions options;
  options.max_cells = 400;
  const std::map<std::string, TriangleMesh> cases{{"holes", holed}, {"duplicated", duplicated}, {"flipped", flipped}};
  for (const auto& [name, soup] : cases) {
    SCOPED_TRACE(name);
    const ScanBounds b = scan_bounds(soup, name, options);
    expect_valid_nested(b, clean, options);
    expect_eroded_wrap(b);
    expect_inside(b, clean);
    EXPECT_FALSE(b.repairs.empty());
  }
  EXPECT_EQ(scan_bounds(holed, "holes", options).repairs.back(), "2 holes closed");
  EXPECT_EQ(scan_bounds(flipped, "flipped", options).repairs.back(), "2 faces flipped to a consistent orientation");
  EXPECT_EQ(scan_bounds(duplicated, "duplicated", options).repairs.back(), "2 duplicate or degenerate faces removed");
}

TEST(ScanBounds, SelfIntersectingSoupIsTheUnion) {
  // Two boxes crossing each other, as one soup (faces intersect on purpose).
  const TriangleMesh a = test::box({0, 0, 0}, {3, 1, 1}).mesh, b = test::box({1, -1, 0.3}, {2, 2, 0.7}).mesh;
  TriangleMesh soup = a;
  const int base = static_cast<int>(a.vertices.size());
  soup.vertices.insert(soup.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (auto t : b.triangles) soup.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  ScanBoundsOptions options;
  options.max_cells = 800;
  const ScanBounds bounds = scan_bounds(soup, "crossed", options);
  Object inner = bounds.bounds.inner;
  EXPECT_NO_THROW(validate_shape_bounds(bounds.bounds));
  EXPECT_LE(bounds.cells, 800);
  auto in_box = [](const Vec3& p, const Vec3& lo, const Vec3& hi) {
    return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all();
  };
  for (const auto& v : bounds.bounds.inner.mesh.vertices)
    EXPECT_TRUE(in_box(v, {0, 0, 0}, {3, 1, 1}) || in_box(v, {1, -1, 0.3}, {2, 2, 0.7}));
  for (const auto& v : soup.vertices) EXPECT_NEAR(test::winding_number(bounds.bounds.outer.mesh, v), 1.0, 1e-6);
  EXPECT_EQ(bounds.repairs.back(), "self-intersections kept (inside: winding number >= 1)");
  // The wrap of the eroded inside bridges the faces inside the union (it
  // cannot be verified against them): the voxel bound, which keeps off them.
  EXPECT_EQ(bounds.inner_construction, "voxels");
  EXPECT_FALSE(mesh_contact_problem(bounds.bounds.inner.mesh, soup));
}

TEST(ScanBounds, DenseSphereStaysWithinTheBudget) {
  const GeodesicSphere g = geodesic_sphere(4);  // 5,120 triangles
  TriangleMesh sphere;
  sphere.vertices = g.directions;
  sphere.triangles = g.triangles;
  ScanBoundsOptions options;
  options.max_cells = 300;
  const ScanBounds b = scan_bounds(sphere, "sphere", options);
  expect_valid_nested(b, sphere, options);
  expect_eroded_wrap(b);
  EXPECT_LT(b.bounds.inner.mesh.triangles.size() + b.bounds.outer.mesh.triangles.size(), sphere.triangles.size() / 4);
}

TEST(ScanBounds, DeterministicAndIndependentOfTriangleOrder) {
  TriangleMesh holed = test::box({0, 0, 0}, {2, 1, 1}).mesh;
  holed.triangles.erase(holed.triangles.begin() + 3);
  ScanBoundsOptions options;
  options.max_cells = 400;
  const ScanBounds a = scan_bounds(holed, "a", options), b = scan_bounds(holed, "b", options);
  expect_same_bounds(a, b);
  // The same soup listed backwards: the same voxels (the inner bound's volume).
  TriangleMesh reversed = holed;
  std::reverse(reversed.triangles.begin(), reversed.triangles.end());
  const ScanBounds c = scan_bounds(reversed, "c", options);
  EXPECT_NEAR(test::mesh_volume(c.bounds.inner.mesh), test::mesh_volume(a.bounds.inner.mesh), 1e-12);
  EXPECT_GT(test::mesh_volume(a.bounds.inner.mesh), 0.0);
  EXPECT_LT(test::mesh_volume(a.bounds.inner.mesh), 2.0);
  EXPECT_GT(test::mesh_volume(a.bounds.outer.mesh), 2.0);
}

TEST(ScanBounds, ErodedWrapLiesCloserToTheSurfaceThanVoxels) {
  // The same budget, both inner constructions: the wrap of the eroded inside
  // keeps every input vertex nearer to P- (fewer triangles: finer bounds fit).
  const GeodesicSphere g = geodesic_sphere(4);
  TriangleMesh sphere;
  sphere.vertices = g.directions;
  sphere.triangles = g.triangles;
  struct Case {
    std::string name;
    TriangleMesh mesh;
    int max_cells;
    double wrap_below, voxels_above;  // measured: wrap 0.098 and 0.096, voxels 0.288 and 0.249
  };
  const std::vector<Case> cases{{"sphere", sphere, 1500, 0.12, 0.25}, {"torus", torus(1.0, 0.4, 40, 20), 3000, 0.12, 0.22}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    ScanBoundsOptions wrap_options;
    wrap_options.max_cells = c.max_cells;
    ScanBoundsOptions voxel_options = wrap_options;
    voxel_options.inner = ScanInner::kVoxels;
    const ScanBounds wrap = scan_bounds(c.mesh, c.name, wrap_options), voxels = scan_bounds(c.mesh, c.name, voxel_options);
    expect_valid_nested(wrap, c.mesh, wrap_options);
    expect_eroded_wrap(wrap);
    expect_inside(wrap, c.mesh);
    EXPECT_EQ(voxels.inner_construction, "voxels");
    EXPECT_DOUBLE_EQ(voxels.clearance, 0.0);
    EXPECT_LT(wrap.inner_distance, c.wrap_below);
    EXPECT_GT(voxels.inner_distance, c.voxels_above);
    EXPECT_LT(wrap.inner_distance, 0.5 * voxels.inner_distance);
  }
}

TEST(ScanBounds, ErodedWrapIsDeterministicAndIndependentOfTriangleOrder) {
  // A torus with a hole punched and a face flipped, listed forwards and backwards.
  TriangleMesh t = torus(1.0, 0.4, 40, 20);
  t.triangles.erase(t.triangles.begin() + 7);
  std::swap(t.triangles[30][1], t.triangles[30][2]);
  ScanBoundsOptions options;
  options.max_cells = 3000;
  const ScanBounds a = scan_bounds(t, "a", options), b = scan_bounds(t, "b", options);
  expect_eroded_wrap(a);
  expect_same_bounds(a, b);
  TriangleMesh reversed = t;
  std::reverse(reversed.triangles.begin(), reversed.triangles.end());
  expect_same_bounds(scan_bounds(reversed, "c", options), a);
}

TEST(ScanBounds, DefectiveCupKeepsItsFloorCageBetweenTheBounds) {
  // The round cup (a U in section; round_cup.h derives its critical value,
  // 1.965 to 1.98) as a soup with a hole punched and a face flipped, caged
  // between its scan bounds (a 45-degree cone: the inner wrap bridges no
  // sharp concave edge): one squeezing cage whose critical value is at most
  // the exact one, above the representative's distance (at least the
  // floor's thickness), both fingers outside the cup.
  const Object cup = test::round_cup();
  CageOptions cage;
  cage.stretch = false;
  const TwoFingerCaging exact(cup, cage);
  ASSERT_EQ(exact.result().solution_sets.size(), 1u);
  const double critical = exact.result().solution_sets[0].critical_value;
  EXPECT_GE(critical, 1.965 - 1e-3);
  EXPECT_LE(critical, 1.98 + 1e-3);
  EXPECT_NEAR(exact.result().solution_sets[0].representative_dispersion, 1.0, 1e-9);
  ScanBoundsOptions options;
  options.tolerance = 0.6;
  options.max_cells = 1500;
  const ScanBounds b = scan_bounds(test::defective(cup.mesh), "cup soup", options);
  expect_eroded_wrap(b);
  expect_inside(b, cup.mesh);
  EXPECT_LE(b.cells, 1500);
  EXPECT_LT(b.inner_distance, 0.6);
  const TwoFingerCaging caging(b.bounds, cage);
  const auto& sets = caging.result().solution_sets;
  ASSERT_EQ(sets.size(), 1u);
  const SolutionSet& set = sets[0];
  EXPECT_EQ(set.mode, CageMode::kSqueeze);
  EXPECT_LE(set.critical_value, critical + 1e-9);
  EXPECT_GE(set.representative_dispersion, 1.0);
  EXPECT_GT(set.critical_value, set.representative_dispersion + 0.2);
  for (int f = 0; f < 2; ++f)
    EXPECT_NEAR(test::winding_number(cup.mesh, Vec3(set.representative[static_cast<std::size_t>(f)].head<3>())), 0.0,
                1e-6);
}

TEST(ScanBounds, BadOptionsAreRefused) {
  const TriangleMesh t = test::box({0, 0, 0}, {1, 1, 1}).mesh;
  ScanBoundsOptions zero;
  zero.max_cells = 0;
  EXPECT_THROW((void)scan_bounds(t, "box", zero), InputError);
  ScanBoundsOptions negative;
  negative.tolerance = -0.5;
  EXPECT_THROW((void)scan_bounds(t, "box", negative), InputError);
  EXPECT_THROW((void)scan_bounds(TriangleMesh{}, "empty", {}), InputError);
  TriangleMesh bad = t;
  bad.triangles[0][0] = 99;
  EXPECT_THROW((void)scan_bounds(bad, "bad", {}), InputError);
}

}  // namespace
}  // namespace caging
