#pragma once
#include <vector>

#include <Eigen/Core>

namespace caging {

/// A finger placement: one point per finger, in the user's frame and units.
using Placement = std::vector<Eigen::VectorXd>;

}  // namespace caging
