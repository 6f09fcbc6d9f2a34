#pragma once
// Internal: exact orientation predicates on the points of a CellComplex
// (CGAL Epick: filtered, exact signs from double input). Included only by
// cell_complex.cpp and convex_merge.cpp to keep CGAL in few translation units.
#include <array>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <Eigen/Core>

namespace caging::internal {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

template <int D>
struct ExactPoints;

template <>
struct ExactPoints<2> {
  std::vector<Epick::Point_2> p;
  explicit ExactPoints(const std::vector<Eigen::Matrix<double, 2, 1>>& points) {
    p.reserve(points.size());
    for (const auto& q : points) p.emplace_back(q[0], q[1]);
  }
  /// Sign (-1, 0, +1) of det[b - a, x - a]: > 0 when (a, b, x) turns left.
  [[nodiscard]] int orient(const std::array<int, 2>& plane, int x) const {
    if (x == plane[0] || x == plane[1]) return 0;
    return static_cast<int>(CGAL::orientation(p[plane[0]], p[plane[1]], p[x]));
  }
  /// Sign of the orientation of a full simplex (a, b, c).
  [[nodiscard]] int orient_simplex(const std::array<int, 3>& s) const {
    return static_cast<int>(CGAL::orientation(p[s[0]], p[s[1]], p[s[2]]));
  }
};

template <>
struct ExactPoints<3> {
  std::vector<Epick::Point_3> p;
  explicit ExactPoints(const std::vector<Eigen::Matrix<double, 3, 1>>& points) {
    p.reserve(points.size());
    for (const auto& q : points) p.emplace_back(q[0], q[1], q[2]);
  }
  /// Sign (-1, 0, +1) of det[b - a, c - a, x - a].
  [[nodiscard]] int orient(const std::array<int, 3>& plane, int x) const {
    if (x == plane[0] || x == plane[1] || x == plane[2]) return 0;
    return static_cast<int>(CGAL::orientation(p[plane[0]], p[plane[1]], p[plane[2]], p[x]));
  }
  /// Sign of the orientation of a full simplex (a, b, c, d).
  [[nodiscard]] int orient_simplex(const std::array<int, 4>& s) const {
    return static_cast<int>(CGAL::orientation(p[s[0]], p[s[1]], p[s[2]], p[s[3]]));
  }
};

}  // namespace caging::internal
