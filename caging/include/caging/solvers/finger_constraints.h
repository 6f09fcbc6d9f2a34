#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

namespace caging {

/// A finger constraint as the user wrote it (fingers from 0, the user's
/// units). Every kind is invariant under translating the whole formation, so
/// the half-space exits of Proposition 16 apply.
///  - kMaxDist: |x_i - x_j| <= distance (convex; always active or toggleable).
///  - kMinDist: |x_i - x_j| >= distance (non-convex, section 6.2; the roadmap
///    works with `pieces` convex pieces whose union contains the allowed set).
///  - kBetween: x_k = (1 - ratio) x_i + ratio x_j, finger k on the segment
///    between i and j (section 6.5; linear, exact).
/// Hinge constraints (section 6.4) are meshes of these: a fixed distance is a
/// maxdist and a mindist on the same pair (see parse_constraint's "hinge").
/// Finger indices may name ghost fingers (numbered after the real ones, see
/// NFingerOptions::ghost_fingers): points that obey the constraints but never
/// touch the object and do not count in the dispersion.
struct FingerConstraint {
  enum class Kind { kMaxDist, kMinDist, kBetween };
  Kind kind = Kind::kMaxDist;
  int i = 0;
  int j = 1;
  int k = -1;           ///< kBetween: the finger on the segment
  double distance = 0;  ///< kMaxDist, kMinDist
  double ratio = 0.5;   ///< kBetween, in (0, 1)
  bool toggleable = false;  ///< kMaxDist only: off while the fingers are placed (section 4.5)
  int pieces = 12;      ///< kMinDist: number of convex pieces (2D: 3..64; 3D: 12)
  /// Set on the constraints a 3D hinge with an axis ('hinge I J K RA RB H')
  /// expands to: the spec as written, for messages; such a hinge needs w = 3.
  std::string hinge_axis_spec;
};

/// The spec in the CLI's words ("mindist 1 2 0.5 pieces=12").
[[nodiscard]] std::string to_string(const FingerConstraint& c);

/// Checks a constraint against the finger count (real and ghost fingers); throws InputError naming it.
void validate_constraint(const FingerConstraint& c, int fingers);

/// Largest violation of the exact constraint at a w x n placement (<= 0: satisfied).
[[nodiscard]] double constraint_violation(const FingerConstraint& c, const Eigen::Ref<const Eigen::MatrixXd>& x);

/// The convex pieces of a minimum-distance constraint |Delta| >= r in the
/// coordinates Delta = x_j - x_i of R^w: piece p is the half-space
/// normals[p] . Delta >= offset. They are the outsides of the facets of a
/// polytope inscribed in the ball of radius r (a regular N-gon in 2D, the
/// dodecahedron in 3D), so their union contains {|Delta| >= r} (an
/// over-approximation of the allowed set: see n_finger_caging.cpp for why
/// that is the safe side) and is contained in {|Delta| >= offset}:
/// offset = r cos(pi/N) in 2D, r * 0.7946544723 in 3D (the dodecahedron's
/// inradius / circumradius).
struct MinDistPieces {
  std::vector<Eigen::VectorXd> normals;  ///< unit
  double offset = 0.0;
  /// Pairs of pieces that overlap full-dimensionally and are joined in the
  /// roadmap: neighbours on the ring in 2D (enough, see the .cpp), every
  /// non-opposite pair in 3D.
  std::vector<std::pair<int, int>> adjacent;
  /// negated[p]: the piece of -Delta (swapping i and j); -1 when there is none (odd N).
  std::vector<int> negated;
};
[[nodiscard]] MinDistPieces mindist_pieces(int dimension, double distance, int pieces);

/// The axis finger of a 3D hinge (section 6.4) for links x_i - x_j and
/// x_k - x_j: x_j + h u with u a unit vector perpendicular to both (their
/// normalized cross product; when they are parallel, a fixed perpendicular of
/// the first). With |x_i - x_j| = ra and |x_k - x_j| = rb it satisfies the
/// hinge's five distances exactly, so the axis takes nothing from the real
/// fingers (see n_finger_caging.cpp, private_hinge_axes).
[[nodiscard]] Eigen::Vector3d hinge_axis_point(const Eigen::Vector3d& xi, const Eigen::Vector3d& xj,
                                               const Eigen::Vector3d& xk, double h);

}  // namespace caging
