#pragma once
// 3D robust-caging test objects: solids made of grid cells, and the slot box
// of test_robust_caging.cpp extruded along z (open, or closed at both ends).
#include <array>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"
#include "caging/geometry/placement.h"
#include "caging/roadmaps/robust_caging.h"
#include "support/shapes_3d.h"

namespace caging::test {

// The solid made of the cells (i, j, k) of the grid xs x ys x zs for which
// solid(i, j, k) holds: the faces between a solid cell and an empty one (or
// the outside) as quads facing out of the solid, on shared grid vertices
// (every face is one of the grid's, so no T-junctions).
inline Object grid_solid(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& zs,
                  const std::function<bool(int, int, int)>& solid, const std::string& name) {
  const std::array<const std::vector<double>*, 3> axes{&xs, &ys, &zs};
  Object o;
  o.dimension = 3;
  o.source = name;
  std::map<std::array<int, 3>, int> index;
  auto vertex = [&](const std::array<int, 3>& g) {
    const auto [it, added] = index.emplace(g, static_cast<int>(o.mesh.vertices.size()));
    if (added) o.mesh.vertices.emplace_back(xs[g[0]], ys[g[1]], zs[g[2]]);
    return it->second;
  };
  auto inside = [&](std::array<int, 3> c) {
    for (int d = 0; d < 3; ++d)
      if (c[d] < 0 || c[d] + 1 >= static_cast<int>(axes[d]->size())) return false;
    return solid(c[0], c[1], c[2]);
  };
  for (int i = 0; i + 1 < static_cast<int>(xs.size()); ++i)
    for (int j = 0; j + 1 < static_cast<int>(ys.size()); ++j)
      for (int k = 0; k + 1 < static_cast<int>(zs.size()); ++k) {
        if (!solid(i, j, k)) continue;
        for (int d = 0; d < 3; ++d)
          for (int side : {0, 1}) {
            std::array<int, 3> next{i, j, k};
            next[d] += side == 1 ? 1 : -1;
            if (inside(next)) continue;
            // The face's corners in the cyclic order of the other two axes
            // (a, b): e_a x e_b = e_d, so that order faces +d.
            const int a = (d + 1) % 3, b = (d + 2) % 3;
            std::array<std::array<int, 3>, 4> q;
            const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
            for (int c = 0; c < 4; ++c) {
              q[c] = {i, j, k};
              q[c][d] += side;
              q[c][a] += corner[c][0];
              q[c][b] += corner[c][1];
            }
            if (side == 0) std::swap(q[1], q[3]);
            const int v0 = vertex(q[0]), v1 = vertex(q[1]), v2 = vertex(q[2]), v3 = vertex(q[3]);
            o.mesh.triangles.push_back({v0, v1, v2});
            o.mesh.triangles.push_back({v0, v2, v3});
          }
      }
  validate_mesh(o);
  return o;
}

// The 2D slot box: a cavity [-1.5, 1.5] x [-0.5, 0.5] under a slot |x| <=
// 0.25 through the top wall (y in [0.5, 1]), in the box [-2, 2] x [-1, 1].
inline const std::vector<double> kXs{-2.0, -1.5, -0.25, 0.25, 1.5, 2.0}, kYs{-1.0, -0.5, 0.5, 1.0};
inline bool slot_section(int i, int j) { return !(j == 1 && i >= 1 && i <= 3) && !(j == 2 && i == 2); }

// Extruded along z over [-1, 1]; closed: with solid caps over [-1.5, -1]
// and [1, 1.5], so the cavity is a room reached only through the slit.
inline Object slot_prism(bool closed) {
  if (!closed) return grid_solid(kXs, kYs, {-1.0, 1.0}, [](int i, int j, int) { return slot_section(i, j); }, "slot prism");
  return grid_solid(kXs, kYs, {-1.5, -1.0, 1.0, 1.5},
                    [](int i, int j, int k) { return k != 1 || slot_section(i, j); }, "closed slot prism");
}

// The closed slot prism with its slit of half-width 0.25 (slit = false) or
// widened to 0.35, on one grid with both (x = +-0.25 and +-0.35), so that
// the two share their common faces triangle for triangle: shape bounds P+
// and P- (less material) for 3D.
inline Object closed_slot_prism_on_bounds_grid(bool widened) {
  const std::vector<double> xs{-2.0, -1.5, -0.35, -0.25, 0.25, 0.35, 1.5, 2.0};
  return grid_solid(
      xs, kYs, {-1.5, -1.0, 1.0, 1.5},
      [widened](int i, int j, int k) {
        if (k != 1) return true;
        if (j == 1) return i == 0 || i == 6;             // the room: x in [-1.5, 1.5]
        if (j == 2) return widened ? (i < 2 || i > 4) : i != 3;  // the slit
        return true;
      },
      widened ? "widened slot prism" : "slot prism");
}

inline constexpr double kL = 2.8;

// Two fingers 2.8 apart along x at height z, kept about z.
inline RobustOptions prism_options(DeformationNorm norm, int m, double z = 0.0, const Eigen::Vector3d& axis = Eigen::Vector3d::UnitZ()) {
  RobustOptions o;
  o.formation_3d.points = {Eigen::Vector3d(-kL / 2, 0.0, z), Eigen::Vector3d(kL / 2, 0.0, z)};
  o.formation_3d.set_axis(axis);
  o.norm = norm;
  o.m = m;
  o.M = 16;
  return o;
}

inline Placement placement_3d(const std::vector<Eigen::Vector3d>& points) {
  Placement p;
  for (const auto& q : points) p.push_back(Eigen::VectorXd(q));
  return p;
}

}  // namespace caging::test
