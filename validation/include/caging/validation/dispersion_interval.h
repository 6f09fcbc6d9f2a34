#pragma once
// A combined squeezing-stretching cage's claim (thesis chapter VII): fingers
// that keep a quadratic dispersion in [lower, critical) never let the object go.
#include <limits>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "caging/solvers/formation_dispersion.h"

namespace caging::validation {

/// The dispersion a combined cage keeps inside an interval. With it in a
/// CageSpec the critical value is the upper end c, `lower` the lower end a
/// (-inf: none, plain squeezing). Within tolerance every commanded formation
/// has a + m (c - a) <= delta <= c - m (c - a), m the margin; without a lower
/// end a stands for the dispersion's least (collapsed) value in the margin
/// and no floor is kept. 2D only.
struct DispersionInterval {
  std::shared_ptr<const QuadraticDispersion> dispersion;
  double lower = -std::numeric_limits<double>::infinity();
  /// The formation of a formation-fixing dispersion (guides the control's
  /// escape search, as the OMPL checker's samplers); empty for a pair dispersion.
  std::vector<Eigen::Vector2d> formation;
};

}  // namespace caging::validation
