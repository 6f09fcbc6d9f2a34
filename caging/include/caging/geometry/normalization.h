#pragma once
#include <Eigen/Core>

#include "caging/geometry/object.h"

namespace caging {

/// The similarity that maps the user's frame into the normalized frame, where
/// the object lies in the closed unit ball: x_n = (x - center) / scale.
/// Distances scale by 1/scale; every reported number is mapped back.
template <int D>
struct Normalization {
  Eigen::Matrix<double, D, 1> center = Eigen::Matrix<double, D, 1>::Zero();
  double scale = 1.0;

  [[nodiscard]] Eigen::Matrix<double, D, 1> to_normalized(const Eigen::Matrix<double, D, 1>& x) const {
    return (x - center) / scale;
  }
  [[nodiscard]] Eigen::Matrix<double, D, 1> to_user(const Eigen::Matrix<double, D, 1>& x) const {
    return x * scale + center;
  }
};

/// Center = middle of the axis-aligned bounding box, scale = the largest
/// distance from it to a vertex (so the object is inside the unit ball).
[[nodiscard]] Normalization<2> normalization_2d(const Object& object);
[[nodiscard]] Normalization<3> normalization_3d(const Object& object);

}  // namespace caging
