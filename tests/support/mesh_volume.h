#pragma once
// The signed volume of a closed, outward triangle mesh (divergence theorem):
// the suites that check unions and bounds compare volumes.
#include <Eigen/Geometry>

#include "caging/geometry/object.h"

namespace caging::test {

inline double mesh_volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

}  // namespace caging::test
