#include "caging/geometry/normalization.h"

#include <algorithm>

namespace caging {
namespace {

template <int D, class Points>
Normalization<D> normalize_points(const Points& points) {
  using V = Eigen::Matrix<double, D, 1>;
  V lo = points.front(), hi = points.front();
  for (const V& p : points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Normalization<D> n;
  n.center = 0.5 * (lo + hi);
  double r = 0.0;
  for (const V& p : points) r = std::max(r, (p - n.center).norm());
  n.scale = r;
  return n;
}

}  // namespace

Normalization<2> normalization_2d(const Object& object) {
  std::vector<Vec2> all;
  for (const auto& polygon : object.polygons) all.insert(all.end(), polygon.begin(), polygon.end());
  return normalize_points<2>(all);
}

Normalization<3> normalization_3d(const Object& object) { return normalize_points<3>(object.mesh.vertices); }

}  // namespace caging
