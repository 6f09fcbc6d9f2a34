#pragma once
// The generalized winding number of a point with respect to a triangle mesh
// (sum of solid angles, Van Oosterom-Strackee), the suites' own: 1 inside a
// closed outward mesh, 0 outside, independent of the library's.
#include <cmath>

#include <Eigen/Geometry>

#include "caging/geometry/object.h"

namespace caging::test {

inline double winding_number(const TriangleMesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p, c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    sum += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la);
  }
  return sum / (4.0 * M_PI);
}

}  // namespace caging::test
