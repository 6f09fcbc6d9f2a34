#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

namespace caging {

/// The norm of the fingers' displacement vector in the deformation measure
/// (thesis 8.2): the sum (p = 1), the root of the sum of squares (p = 2) or
/// the largest (p = infinity) of the Euclidean finger displacements.
enum class DeformationNorm { kOne, kTwo, kInf };

/// "1", "2" or "inf"; throws InputError otherwise.
[[nodiscard]] DeformationNorm parse_deformation_norm(const std::string& name);
[[nodiscard]] const char* to_string(DeformationNorm norm);
/// ||(a_1, ..., a_n)||_p of non-negative numbers.
[[nodiscard]] double norm_of(DeformationNorm norm, const std::vector<double>& a);

/// A formation o = (o_1, ..., o_n): the finger placement to keep, up to a
/// rigid motion. A rotation r (a vector; unit for a rotation) and a
/// translation t place finger i at (o_i o_i^perp) r + t (equation 8.1).
struct Formation {
  std::vector<Eigen::Vector2d> points;

  [[nodiscard]] int size() const { return static_cast<int>(points.size()); }
  /// (o_i o_i^perp) r + t.
  [[nodiscard]] Eigen::Vector2d placed(int i, const Eigen::Vector2d& r, const Eigen::Vector2d& t) const;
  /// Largest distance between two of its points.
  [[nodiscard]] double diameter() const;
};

/// The m convex pieces R_j whose union covers the unit circle (section 8.3,
/// Figure 8.1): piece j is the triangle between the chord of the arc
/// [2 pi j / m, 2 pi (j + 1) / m] and the tangent lines at its ends (a
/// superset of the arc, so the lower bound is a lower bound). m >= 3 keeps
/// the origin out of every piece (the chord's distance to it is cos(pi / m)
/// > 0), so no piece lets the formation shrink to a point.
[[nodiscard]] std::vector<std::vector<Eigen::Vector2d>> rotation_pieces(int m);
/// The M unit vectors r_j = (cos 2 pi j / M, sin 2 pi j / M) of the upper bound.
[[nodiscard]] std::vector<Eigen::Vector2d> rotation_samples(int M);

/// Least number of pieces / samples accepted (rotation_pieces needs 3).
inline constexpr int kMinRotationPieces = 3;
inline constexpr int kMinRotationSamples = 3;

/// min over t of the p-norm of the displacements for a fixed r (any vector):
/// p = 2 in closed form (t = mean), p = infinity by the smallest enclosing
/// circle of the points x_i - (o_i o_i^perp) r (Welzl, exact up to
/// rounding), p = 1 by Weiszfeld's iteration for the geometric median
/// (converged to 1e-12 relative; the value is that of a feasible t, so never
/// below the true minimum by more than rounding). Writes the translation.
[[nodiscard]] double deformation_at_rotation(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                             const Eigen::Vector2d& r, DeformationNorm norm,
                                             Eigen::Vector2d* translation = nullptr);

/// The deformation measure delta_p(x) (section 8.2). p = 2: the Procrustes
/// solution in closed form. p = 1, infinity: the best of 1024 equally
/// spaced angles, then golden-section refinement on the bracket around each
/// of the best few samples down to 1e-12 rad. deformation_at_rotation is
/// Lipschitz in the angle with constant sum_i |o_i - mean| (p = 1; its max
/// for p = infinity), so a local minimum missed between samples differs from
/// the returned value by less than that constant times pi / 1024 only when
/// it lies in an unrefined bracket; in practice the refinement of the eight
/// best brackets finds the global minimum (tests compare with a 20000-angle
/// brute force).
[[nodiscard]] double deformation_exact(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                       DeformationNorm norm, Eigen::Vector2d* rotation = nullptr);

/// The upper bound min_j min_t ||s(x, r_j, t)||_p over the M samples.
[[nodiscard]] double deformation_upper(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                       DeformationNorm norm, int M);

/// The lower bound min_j min over r in R_j and t (certified: never above
/// the true minimum, see deformation_subproblem.h).
[[nodiscard]] double deformation_lower(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                       DeformationNorm norm, int m);

}  // namespace caging
