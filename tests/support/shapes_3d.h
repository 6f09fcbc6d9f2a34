#pragma once
// 3D test meshes for the shape-bounds suites: boxes, prisms over a polygon,
// and star-shaped polyhedra on the rays of a geodesic sphere.
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "caging/geometry/loaders.h"
#include "caging/geometry/geodesic_sphere.h"
#include "caging/geometry/object.h"

namespace caging::test {

/// The prism over a counter-clockwise polygon in the xy plane, z from z0 to
/// z1, with the given triangulation of the polygon (indices into ring).
inline Object prism(const std::vector<Vec2>& ring, const std::vector<std::array<int, 3>>& cap, double z0, double z1,
                    const std::string& name = "prism") {
  Object o;
  o.dimension = 3;
  o.source = name;
  const int n = static_cast<int>(ring.size());
  for (const auto& p : ring) o.mesh.vertices.emplace_back(p.x(), p.y(), z0);
  for (const auto& p : ring) o.mesh.vertices.emplace_back(p.x(), p.y(), z1);
  for (const auto& t : cap) {
    o.mesh.triangles.push_back({t[0], t[2], t[1]});          // bottom, facing -z
    o.mesh.triangles.push_back({n + t[0], n + t[1], n + t[2]});  // top, facing +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    o.mesh.triangles.push_back({i, j, n + j});
    o.mesh.triangles.push_back({i, n + j, n + i});
  }
  validate_mesh(o);
  return o;
}

/// The axis-aligned box [lo, hi].
inline Object box(const Vec3& lo, const Vec3& hi, const std::string& name = "box") {
  return prism({{lo.x(), lo.y()}, {hi.x(), lo.y()}, {hi.x(), hi.y()}, {lo.x(), hi.y()}}, {{0, 1, 2}, {0, 2, 3}},
               lo.z(), hi.z(), name);
}

/// Builds a mesh from quads (a, b, c, d), counter-clockwise seen from outside.
struct QuadMesh {
  Object o;
  int add(double x, double y, double z) {
    o.mesh.vertices.emplace_back(x, y, z);
    return static_cast<int>(o.mesh.vertices.size()) - 1;
  }
  void quad(int a, int b, int c, int d) {
    o.mesh.triangles.push_back({a, b, c});
    o.mesh.triangles.push_back({a, c, d});
  }
  // Four points at height z on the square of half-width h (counter-clockwise from (-h, -h)).
  std::array<int, 4> ring(double h, double z) { return {add(-h, -h, z), add(h, -h, z), add(h, h, z), add(-h, h, z)}; }
  // The side walls between two rings; outward = true faces away from the axis.
  void walls(const std::array<int, 4>& low, const std::array<int, 4>& high, bool outward) {
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      if (outward) quad(low[i], low[j], high[j], high[i]);
      else quad(low[j], low[i], high[i], high[j]);
    }
  }
  // The annulus between an outer and an inner ring at one height, facing up or down.
  void annulus(const std::array<int, 4>& outer, const std::array<int, 4>& inner, bool up) {
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) % 4;
      if (up) quad(outer[i], outer[j], inner[j], inner[i]);
      else quad(outer[j], outer[i], inner[i], inner[j]);
    }
  }
  void cap(const std::array<int, 4>& r, bool up) { up ? quad(r[0], r[1], r[2], r[3]) : quad(r[0], r[3], r[2], r[1]); }
  Object done(const std::string& name) {
    o.dimension = 3;
    o.source = name;
    validate_mesh(o);
    return o;
  }
};

/// The mesh as OFF text (for the suites that run the CLI on it).
inline std::string off_text(const Object& o) {
  std::string s = "OFF\n" + std::to_string(o.mesh.vertices.size()) + " " + std::to_string(o.mesh.triangles.size()) + " 0\n";
  char buf[128];
  for (const auto& p : o.mesh.vertices) {
    std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z());
    s += buf;
  }
  for (const auto& t : o.mesh.triangles) s += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  return s;
}

/// A cup: the box [-a, a]^2 x [bottom, top] with the blind square hole
/// [-b, b]^2 from the top down to the floor at height `floor`.
inline Object cup(double a, double b, double bottom, double floor, double top, const std::string& name = "cup") {
  QuadMesh m;
  const auto base = m.ring(a, bottom), rim = m.ring(a, top), mouth = m.ring(b, top), ground = m.ring(b, floor);
  m.cap(base, false);
  m.walls(base, rim, true);
  m.annulus(rim, mouth, true);
  m.walls(ground, mouth, false);
  m.cap(ground, true);
  return m.done(name);
}

/// A hollow box: the cube [-a, a]^3 around the cavity [-c, c]^3, reached
/// through a square window of half-width w in the top wall.
inline Object hollow_box(double a, double c, double w, const std::string& name = "hollow") {
  QuadMesh m;
  const auto base = m.ring(a, -a), rim = m.ring(a, a), mouth = m.ring(w, a), throat = m.ring(w, c),
             ceiling = m.ring(c, c), floor = m.ring(c, -c);
  m.cap(base, false);
  m.walls(base, rim, true);
  m.annulus(rim, mouth, true);
  m.walls(throat, mouth, false);
  m.annulus(ceiling, throat, false);
  m.walls(floor, ceiling, false);
  m.cap(floor, true);
  return m.done(name);
}

/// Unit directions of an icosahedron subdivided `levels` times, with its triangles.
using Geodesic = GeodesicSphere;
inline Geodesic geodesic(int levels) { return geodesic_sphere(levels); }

/// The star-shaped polyhedron with vertex radii[k] * direction k. On common
/// rays and triangles, radii between two such polyhedra's give a polyhedron
/// between them (a face's radial function grows with its vertices' radii).
inline Object star_polyhedron(const Geodesic& g, const std::vector<double>& radii, const std::string& name = "star") {
  Object o;
  o.dimension = 3;
  o.source = name;
  for (std::size_t k = 0; k < g.directions.size(); ++k) o.mesh.vertices.push_back(radii[k] * g.directions[k]);
  o.mesh.triangles = g.triangles;
  validate_mesh(o);
  return o;
}

}  // namespace caging::test
