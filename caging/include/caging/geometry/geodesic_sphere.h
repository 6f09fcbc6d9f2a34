#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "caging/geometry/object.h"

namespace caging {

/// An icosahedron subdivided `levels` times, its vertices on the unit sphere
/// (12, 42, 162, ... of them): directions for enclosing polytopes, and a
/// polyhedron inscribed in the unit ball (its triangles outward).
struct GeodesicSphere {
  std::vector<Vec3> directions;
  std::vector<std::array<int, 3>> triangles;
};

inline GeodesicSphere geodesic_sphere(int levels) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  GeodesicSphere g;
  g.directions = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                  {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : g.directions) p.normalize();
  g.triangles = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      const auto [it, fresh] = mid.try_emplace({key.first, key.second}, static_cast<int>(g.directions.size()));
      if (fresh) g.directions.push_back((g.directions[a] + g.directions[b]).normalized());
      return it->second;
    };
    std::vector<std::array<int, 3>> next;
    for (const auto& tri : g.triangles) {
      const int ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]), ca = midpoint(tri[2], tri[0]);
      next.insert(next.end(), {{tri[0], ab, ca}, {tri[1], bc, ab}, {tri[2], ca, bc}, {ab, bc, ca}});
    }
    g.triangles = std::move(next);
  }
  return g;
}

}  // namespace caging
