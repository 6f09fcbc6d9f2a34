#pragma once
// Kept formations: what the n-finger protocol keeps when the measure is not
// a homogeneous dispersion: a robust cage's deformation delta_p from a
// formation (chapter VIII), or a combined cage's quadratic dispersion inside
// an interval (chapter VII). The plan, the driver and the monitor ask the
// measure for what the homogeneous dispersion gave them by scaling.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/planners/escape.h"
#include "caging/validation/validation.h"

namespace caging::validation::detail {

class Rng;

class FormationMeasure {
 public:
  virtual ~FormationMeasure() = default;
  /// "deformation p=2", "formation" or the pair dispersion's name.
  [[nodiscard]] virtual std::string name() const = 0;
  /// The measure of a w x n placement (invariant under rigid motions).
  [[nodiscard]] virtual double value(const Eigen::MatrixXd& fingers) const = 0;
  /// The exact value and, for a deformation, the rotation of the rigid copy
  /// nearest to the fingers (the hint value_near starts from).
  [[nodiscard]] virtual double value_and_rotation(const Eigen::MatrixXd& fingers, Eigen::Vector2d* rotation) const {
    (void)rotation;
    return value(fingers);
  }
  /// An upper bound of value(fingers) near the placement whose
  /// value_and_rotation (or value_near) gave `rotation`, which it updates:
  /// the monitor's cheap evaluation between exact ones. Default: the exact value.
  [[nodiscard]] virtual double value_near(const Eigen::MatrixXd& fingers, Eigen::Vector2d& rotation) const {
    (void)rotation;
    return value(fingers);
  }
  /// The least value any placement has (0; a quadratic dispersion's collapsed value).
  [[nodiscard]] virtual double least() const = 0;
  /// A lower bound of the value along the straight motion a -> b (exact for
  /// the quadratic dispersion: the floor of a combined cage is checked with it).
  [[nodiscard]] virtual double segment_min(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const = 0;
  /// The formation the keys displace, placed as the start (robust: the rigid
  /// copy g0(o) nearest to it); empty when keys scale the start shape.
  [[nodiscard]] virtual std::vector<Vec3> reference(const std::vector<Vec3>& start) const = 0;
  /// A key formation (start frame) whose value is at most `target` (robust:
  /// the reference displaced by ||u||_p = target) or about `target`
  /// (quadratic: a deformation of the start scaled about its centroid).
  /// False when none was drawn.
  virtual bool draw_key(Rng& rng, const std::vector<Vec3>& start, const std::vector<Vec3>& reference, double target,
                        int dimension, std::vector<Vec3>& key) const = 0;
  /// The largest alpha >= 1 such that scaling `shape` about its centroid by
  /// alpha provably keeps the value <= level (1 when it cannot open).
  [[nodiscard]] virtual double max_scale(const std::vector<Vec3>& shape, const std::vector<Vec3>& reference,
                                         double level) const = 0;
  /// A bound on every planned formation's finger distance from its centroid
  /// for keys up to `level` (the escape certificate's rho).
  [[nodiscard]] virtual double formation_radius(const std::vector<Vec3>& start, const std::vector<Vec3>& reference,
                                                double level) const = 0;
  /// The one axis the measure lets the formation turn about (3D robust
  /// cages), or none when it is invariant under every rotation. With an
  /// axis, the plan's rigid motion turns about it only, and the monitor
  /// measures the fingers in the object's frame (the claim is about where
  /// they are relative to the object, which may tumble).
  [[nodiscard]] virtual std::optional<Vec3> turning_axis() const { return std::nullopt; }
  /// The OMPL checker's measure for the control's escape search, keeping `floor`.
  [[nodiscard]] virtual planners::Dispersion checker(double floor) const = 0;
  /// The OMPL workspace for that search (a robust formation may turn round
  /// the object: the checker's box is widened as `caging robust --crosscheck` does).
  [[nodiscard]] virtual planners::WorkspaceOptions workspace(double circumradius) const = 0;
};

/// The measure of a cage with a deformation tolerance or a dispersion
/// interval (null otherwise). Throws std::invalid_argument for a bad spec
/// (a 3D object, the formation's or dispersion's finger count, no dispersion,
/// a lower end not below the critical value).
[[nodiscard]] std::shared_ptr<const FormationMeasure> make_formation_measure(const CageSpec& cage, int dimension,
                                                                             int fingers);

}  // namespace caging::validation::detail
