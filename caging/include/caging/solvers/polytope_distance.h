#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>

namespace caging {

/// Closest points between conv(A) and conv(B), with barycentric weights over
/// the input points so callers can tell which face each witness lies on.
template <int D>
struct PolytopeDistance {
  double distance = 0.0;
  Eigen::Matrix<double, D, 1> point_a = Eigen::Matrix<double, D, 1>::Zero();
  Eigen::Matrix<double, D, 1> point_b = Eigen::Matrix<double, D, 1>::Zero();
  std::vector<double> weights_a;  ///< point_a = sum weights_a[i] * A[i]
  std::vector<double> weights_b;  ///< point_b = sum weights_b[i] * B[i]
  int iterations = 0;
  bool converged = true;          ///< false if the iteration cap was hit (the distance is then an upper bound)
};

/// Settings of the GJK iteration; the tolerance is relative to the squared
/// distance (the result is within about sqrt(relative_tolerance) of exact).
struct GjkSettings {
  double relative_tolerance = 1e-13;
  int max_iterations = 64;
};

/// Euclidean distance between the convex hulls of two point sets (GJK with an
/// exhaustive sub-simplex search). Zero when the hulls intersect. A and B are
/// given as pointers to the points and index lists into them.
template <int D>
[[nodiscard]] PolytopeDistance<D> polytope_distance(const std::vector<Eigen::Matrix<double, D, 1>>& points_a,
                                                    const std::vector<Eigen::Matrix<double, D, 1>>& points_b,
                                                    const GjkSettings& settings = {});

/// Distance only (no witness weights), for the hot loops of the roadmaps.
/// The points are given as index lists into one shared point array.
template <int D>
[[nodiscard]] double polytope_distance_indexed(const std::vector<Eigen::Matrix<double, D, 1>>& points,
                                               const std::vector<int>& a, const std::vector<int>& b,
                                               const GjkSettings& settings = {});

/// Distance from point p to segment [a, b].
template <int D>
[[nodiscard]] double point_segment_distance(const Eigen::Matrix<double, D, 1>& p, const Eigen::Matrix<double, D, 1>& a,
                                            const Eigen::Matrix<double, D, 1>& b);

}  // namespace caging
