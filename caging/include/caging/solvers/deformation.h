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
  static constexpr int kDimension = 2;
  std::vector<Eigen::Vector2d> points;

  [[nodiscard]] int size() const { return static_cast<int>(points.size()); }
  /// (o_i o_i^perp) r + t.
  [[nodiscard]] Eigen::Vector2d placed(int i, const Eigen::Vector2d& r, const Eigen::Vector2d& t) const;
  /// (p p^perp) r: any point turned by r (linear in r).
  [[nodiscard]] static Eigen::Vector2d rotated(const Eigen::Vector2d& p, const Eigen::Vector2d& r);
  /// The matrix (p p^perp) of that linear map, the derivative in r.
  [[nodiscard]] static Eigen::Matrix2d lever(const Eigen::Vector2d& p);
  /// Largest distance between two of its points.
  [[nodiscard]] double diameter() const;
};

/// A formation of 3D fingers that may turn about one fixed axis a only (the
/// thesis's three-dimensional reading of chapter VIII, section 8.7): finger
/// i sits at Rot_a(r) o_i + t, r a unit 2-vector (the rotation in the plane
/// orthogonal to a) and t any 3D translation. In the right-handed
/// orthonormal frame (u, v, a), with o_i = alpha u + beta v + gamma a,
///   Rot_a(r) o_i = (alpha r_x - beta r_y) u + (beta r_x + alpha r_y) v + gamma a
///               = L_i r + gamma a,   L_i = (alpha u + beta v, -beta u + alpha v),
/// affine in r as in 2D (equation 8.1), so every convexity argument of
/// sections 8.3-8.5 carries over: the displacement x_i - L_i r - gamma a - t
/// is affine in (x, r, t), its length convex, and with r relaxed from the
/// circle to a convex piece R_j (a superset of its arc) the minimum over the
/// piece is at most the minimum over the arc: a lower bound.
struct AxisFormation {
  static constexpr int kDimension = 3;
  std::vector<Eigen::Vector3d> points;

  /// Sets a (normalized) and its frame; InputError for a zero or non-finite axis.
  void set_axis(const Eigen::Vector3d& a);
  [[nodiscard]] const Eigen::Vector3d& axis() const { return axis_; }
  [[nodiscard]] int size() const { return static_cast<int>(points.size()); }
  /// Rot_a(r) o_i + t.
  [[nodiscard]] Eigen::Vector3d placed(int i, const Eigen::Vector2d& r, const Eigen::Vector3d& t) const;
  /// L(p) r + (p . a) a: any point turned by r about the axis through the origin.
  [[nodiscard]] Eigen::Vector3d rotated(const Eigen::Vector3d& p, const Eigen::Vector2d& r) const;
  /// L(p), the derivative in r (3 x 2; its columns are orthogonal to a).
  [[nodiscard]] Eigen::Matrix<double, 3, 2> lever(const Eigen::Vector3d& p) const;
  /// (p . a) a, the part of p that no rotation moves.
  [[nodiscard]] Eigen::Vector3d along(const Eigen::Vector3d& p) const;
  [[nodiscard]] double diameter() const;

 private:
  // (u, v, a) right-handed; for a = z, u = x and v = y (so r acts as in 2D).
  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d u_ = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v_ = Eigen::Vector3d::UnitY();
};

/// "x", "y", "z" or "ax,ay,az" (a non-zero finite vector, not yet
/// normalized); InputError naming --axis otherwise.
[[nodiscard]] Eigen::Vector3d parse_axis(const std::string& text);

/// The formation type of a dimension: Formation (2D), AxisFormation (3D).
template <int D>
struct FormationOfDimension;
template <>
struct FormationOfDimension<2> {
  using type = Formation;
};
template <>
struct FormationOfDimension<3> {
  using type = AxisFormation;
};
template <int D>
using FormationOf = typename FormationOfDimension<D>::type;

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
/// circle (2D) or ball (3D) of the points x_i - (o_i o_i^perp) r (Welzl in
/// 2D; in 3D the least ball through each support set of at most 4 points,
/// exact up to rounding), p = 1 by Weiszfeld's iteration for the geometric
/// median (converged to 1e-12 relative; the value is that of a feasible t,
/// so never below the true minimum by more than rounding). Writes the
/// translation. 3D: the rotation is about the formation's axis.
[[nodiscard]] double deformation_at_rotation(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                             const Eigen::Vector2d& r, DeformationNorm norm,
                                             Eigen::Vector2d* translation = nullptr);
[[nodiscard]] double deformation_at_rotation(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x,
                                             const Eigen::Vector2d& r, DeformationNorm norm,
                                             Eigen::Vector3d* translation = nullptr);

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
///
/// 3D (rotation about the axis a): with centred o'_i, x'_i, sum_i |L'_i r +
/// gamma'_i a - x'_i|^2 = s |r|^2 - 2 r . b + const, s = sum_i (alpha'_i^2 +
/// beta'_i^2) (L'_i^T L'_i = (alpha'_i^2 + beta'_i^2) I) and b = sum L'_i^T x'_i (L'^T a =
/// 0), so p = 2 is the 2D Procrustes of the points projected on the plane
/// orthogonal to a, r = b / |b|, plus the mean offset along a; p = 1,
/// infinity sample and refine the angle as in 2D.
[[nodiscard]] double deformation_exact(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                       DeformationNorm norm, Eigen::Vector2d* rotation = nullptr);
[[nodiscard]] double deformation_exact(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x,
                                       DeformationNorm norm, Eigen::Vector2d* rotation = nullptr);

/// The local minimum of the deformation over rotations within 4 pi / 1024
/// of `rotation` (golden section to 1e-12 rad; p = 2: the exact value), and
/// its rotation written back. The value of a feasible rigid motion, so never
/// below deformation_exact's minimum; along a smooth motion of the fingers
/// it follows that minimum from a rotation deformation_exact gave, at a
/// thirtieth of the cost (the physics monitor's warm start).
[[nodiscard]] double deformation_near(const Formation& o, const std::vector<Eigen::Vector2d>& x, DeformationNorm norm,
                                      Eigen::Vector2d& rotation);
[[nodiscard]] double deformation_near(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x,
                                      DeformationNorm norm, Eigen::Vector2d& rotation);

/// The upper bound min_j min_t ||s(x, r_j, t)||_p over the M samples.
[[nodiscard]] double deformation_upper(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                       DeformationNorm norm, int M);
[[nodiscard]] double deformation_upper(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x,
                                       DeformationNorm norm, int M);

/// The lower bound min_j min over r in R_j and t (certified: never above
/// the true minimum, see deformation_subproblem.h).
[[nodiscard]] double deformation_lower(const Formation& o, const std::vector<Eigen::Vector2d>& x,
                                       DeformationNorm norm, int m);
[[nodiscard]] double deformation_lower(const AxisFormation& o, const std::vector<Eigen::Vector3d>& x,
                                       DeformationNorm norm, int m);

}  // namespace caging
