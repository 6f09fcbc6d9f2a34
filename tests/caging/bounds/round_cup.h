// Test shapes of the scan-bounds suites: a round cup (a solid of
// revolution with a conical hole) and a soup made defective.
#pragma once
#include <cmath>
#include <utility>
#include <vector>

#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"

namespace caging::test {

// The solid of revolution about the z axis of a profile (r, z) that runs
// from the axis around and back to it, with n sides.
inline TriangleMesh revolved(const std::vector<std::pair<double, double>>& profile, int n) {
  TriangleMesh m;
  const int last = static_cast<int>(profile.size()) - 1;
  m.vertices.emplace_back(0.0, 0.0, profile.front().second);  // the ends on the axis
  m.vertices.emplace_back(0.0, 0.0, profile.back().second);
  for (int p = 1; p < last; ++p)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n;
      m.vertices.emplace_back(profile[p].first * std::cos(u), profile[p].first * std::sin(u), profile[p].second);
    }
  auto id = [&](int p, int i) { return p == 0 ? 0 : p == last ? 1 : 2 + (p - 1) * n + (i % n); };
  for (int p = 0; p < last; ++p)
    for (int i = 0; i < n; ++i) {
      const int a = id(p, i), b = id(p, i + 1), c = id(p + 1, i + 1), d = id(p + 1, i);
      if (p > 0) m.triangles.push_back({a, d, b});
      if (p + 1 < last) m.triangles.push_back({b, d, c});
    }
  return m;
}

// A round cup (24 sides): radius 2.5, height 2, a conical hole (45 degrees)
// from radius 1.7 at the top down to the floor of radius 0.7 at height 1.
// Its one squeezing cage pinches the floor (1 thick); to escape, the lower
// finger passes the bottom rim (r >= 2.5, z = 0) while the upper one is on
// the cone r = z - 0.3: the critical value is (2.5 + 0.3) / sqrt 2 = 1.98
// (1.965 for the inscribed 24-gon's rim).
inline Object round_cup() {
  Object cup;
  cup.dimension = 3;
  cup.source = "round cup";
  cup.mesh = revolved({{0, 0}, {2.5, 0}, {2.5, 2}, {1.7, 2}, {0.7, 1}, {0, 1}}, 24);
  validate_mesh(cup);
  return cup;
}

// The mesh as a defective soup: one face flipped, one removed (a hole).
inline TriangleMesh defective(TriangleMesh m) {
  std::swap(m.triangles[5][1], m.triangles[5][2]);
  m.triangles.erase(m.triangles.begin() + 30);
  return m;
}

}  // namespace caging::test
