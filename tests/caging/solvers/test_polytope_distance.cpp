// GJK against a certified independent method: Frank-Wolfe on the same
// quadratic program gives an upper bound (its iterate) and a lower bound (its
// duality gap) on the squared distance.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "caging/solvers/convex_polygon_distance.h"
#include "caging/solvers/polytope_distance.h"

namespace caging {
namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
std::pair<double, double> frank_wolfe_bounds(const std::vector<Vec<D>>& a, const std::vector<Vec<D>>& b) {
  Vec<D> x = a[0], y = b[0];  // x in conv(a), y in conv(b); minimize |x - y|^2
  double lower = 0.0;
  for (int it = 0; it < 20000; ++it) {
    const Vec<D> g = x - y;  // half the gradient w.r.t. x; -g w.r.t. y
    int ia = 0, ib = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (a[i].dot(g) < a[ia].dot(g)) ia = static_cast<int>(i);
    for (std::size_t i = 0; i < b.size(); ++i)
      if (b[i].dot(g) > b[ib].dot(g)) ib = static_cast<int>(i);
    const Vec<D> dx = a[ia] - x, dy = b[ib] - y;
    const double gap = -2.0 * (g.dot(dx) - g.dot(dy));
    lower = std::max(lower, g.squaredNorm() - gap);
    const Vec<D> dir = dx - dy;
    const double dd = dir.squaredNorm();
    if (dd <= 0.0) break;
    const double step = std::clamp(-g.dot(dir) / dd, 0.0, 1.0);
    x += step * dx;
    y += step * dy;
  }
  return {std::max(0.0, lower), (x - y).squaredNorm()};
}

template <int D>
std::vector<Vec<D>> random_cloud(std::mt19937& rng, int n, const Vec<D>& center, double radius) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Vec<D>> out;
  for (int i = 0; i < n; ++i) {
    Vec<D> p;
    for (int k = 0; k < D; ++k) p(k) = u(rng);
    out.push_back(center + radius * p);
  }
  return out;
}

template <int D>
void check_random(int trials, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::uniform_int_distribution<int> size(1, 8);
  for (int t = 0; t < trials; ++t) {
    Vec<D> ca, cb;
    for (int k = 0; k < D; ++k) ca(k) = u(rng), cb(k) = u(rng);
    const auto a = random_cloud<D>(rng, size(rng), ca, 0.8);
    const auto b = random_cloud<D>(rng, size(rng), cb, 0.8);
    const auto r = polytope_distance<D>(a, b);
    const auto [lo, hi] = frank_wolfe_bounds<D>(a, b);
    ASSERT_TRUE(r.converged);
    EXPECT_LE(r.distance * r.distance, hi + 1e-9) << "trial " << t;
    EXPECT_GE(r.distance * r.distance, lo - 1e-9) << "trial " << t;
    // The witnesses are in the hulls and realize the distance.
    Vec<D> pa = Vec<D>::Zero(), pb = Vec<D>::Zero();
    double sa = 0.0, sb = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) pa += r.weights_a[i] * a[i], sa += r.weights_a[i];
    for (std::size_t i = 0; i < b.size(); ++i) pb += r.weights_b[i] * b[i], sb += r.weights_b[i];
    EXPECT_NEAR(sa, 1.0, 1e-12);
    EXPECT_NEAR(sb, 1.0, 1e-12);
    for (double w : r.weights_a) EXPECT_GE(w, 0.0);
    for (double w : r.weights_b) EXPECT_GE(w, 0.0);
    if (r.distance > 0) {
      EXPECT_NEAR((pa - pb).norm(), r.distance, 1e-9);
    }
    // The indexed variant agrees.
    std::vector<Vec<D>> all = a;
    all.insert(all.end(), b.begin(), b.end());
    std::vector<int> ia(a.size()), ib(b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ia[i] = static_cast<int>(i);
    for (std::size_t i = 0; i < b.size(); ++i) ib[i] = static_cast<int>(a.size() + i);
    EXPECT_NEAR(polytope_distance_indexed<D>(all, ia, ib), r.distance, 1e-12);
  }
}

TEST(PolytopeDistance, RandomHulls2DAgreeWithFrankWolfeBounds) { check_random<2>(2000, 1); }
TEST(PolytopeDistance, RandomHulls3DAgreeWithFrankWolfeBounds) { check_random<3>(2000, 2); }

TEST(PolytopeDistance, HandDerived2D) {
  // Unit square and a triangle whose nearest vertex is (3, 0.5): distance 2.
  const std::vector<Vec<2>> square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const std::vector<Vec<2>> tri{{3, 0.5}, {4, 0}, {4, 1}};
  const auto r = polytope_distance<2>(square, tri);
  EXPECT_NEAR(r.distance, 2.0, 1e-14);
  EXPECT_NEAR(r.point_a.x(), 1.0, 1e-14);
  EXPECT_NEAR(r.point_b.x(), 3.0, 1e-14);
  // Overlapping hulls: zero.
  const std::vector<Vec<2>> inside{{0.5, 0.5}, {2, 2}, {0.5, 2}};
  EXPECT_EQ(polytope_distance<2>(square, inside).distance, 0.0);
}

TEST(PolytopeDistance, HandDerived3DEdgeEdge) {
  // Two skew segments at unit separation along z.
  const std::vector<Vec<3>> a{{-1, 0, 0}, {1, 0, 0}};
  const std::vector<Vec<3>> b{{0, -1, 1}, {0, 1, 1}};
  EXPECT_NEAR(polytope_distance<3>(a, b).distance, 1.0, 1e-14);
  // Tetrahedron above a triangle: vertex (0.2, 0.2, 0.5) over the plane z = 0.
  const std::vector<Vec<3>> tri{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<Vec<3>> tet{{0.2, 0.2, 0.5}, {0.2, 0.2, 2}, {1, 1, 2}, {-1, 1, 3}};
  EXPECT_NEAR(polytope_distance<3>(tri, tet).distance, 0.5, 1e-14);
}

TEST(PointSegmentDistance, Cases) {
  EXPECT_DOUBLE_EQ(point_segment_distance<2>({0, 1}, {-1, 0}, {1, 0}), 1.0);
  EXPECT_DOUBLE_EQ(point_segment_distance<2>({3, 0}, {-1, 0}, {1, 0}), 2.0);
  EXPECT_DOUBLE_EQ(point_segment_distance<3>({0, 0, 2}, {1, 1, 0}, {1, 1, 0}), std::sqrt(6.0));
}

// The vertex-edge routine used for the ring cells of shape bounds agrees
// with GJK on disjoint random convex polygons (points given in any order,
// interior and collinear points included), and with a segment and a point.
TEST(ConvexPolygonDistance, AgreesWithGjkOnDisjointPolygons) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int na = 1 + trial % 6, nb = 1 + (trial / 6) % 6;
    std::vector<Vec<2>> points;
    for (int i = 0; i < na; ++i) points.emplace_back(u(rng), u(rng));
    const Vec<2> shift(2.0 + 3.0 * std::abs(u(rng)), u(rng));  // disjoint when the offset exceeds both diameters
    for (int i = 0; i < nb; ++i) points.push_back(Vec<2>(u(rng), u(rng)) + shift);
    points.push_back(0.5 * (points[0] + points[na - 1]));  // a flat or interior point of A
    std::vector<int> a, b;
    for (int i = 0; i < na; ++i) a.push_back(i);
    a.push_back(na + nb);
    std::shuffle(a.begin(), a.end(), rng);
    for (int i = 0; i < nb; ++i) b.push_back(na + i);
    const double gjk = polytope_distance_indexed<2>(points, a, b);
    if (!(gjk > 0.0)) continue;
    const double fast = disjoint_convex_distance(convex_ring(points, a), convex_ring(points, b));
    EXPECT_NEAR(fast, gjk, 1e-9 * (1.0 + gjk)) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 300);
  // Hand-derived: unit square [0,1]^2 against the segment (2,0.5)-(3,4): 1.
  std::vector<Vec<2>> p{{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0.5}, {3, 4}};
  EXPECT_DOUBLE_EQ(disjoint_convex_distance(convex_ring(p, {2, 0, 3, 1}), convex_ring(p, {4, 5})), 1.0);
  EXPECT_EQ(convex_ring(p, {2, 0, 3, 1}).vertices.size(), 4u);
  EXPECT_EQ(convex_ring(p, {4, 5, 4}).vertices.size(), 2u);
}

}  // namespace
}  // namespace caging
