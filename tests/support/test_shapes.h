#pragma once
// Small objects with hand-derived cages, shared by the suites.
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"

namespace caging::test {

inline Object polygon_object(std::vector<std::vector<Vec2>> polygons) {
  Object o;
  o.dimension = 2;
  o.polygons = std::move(polygons);
  o.source = "test";
  return o;
}

/// The signed area of a ring: positive when counter-clockwise.
inline double signed_area(const std::vector<Vec2>& ring) {
  double a = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i)
    a += ring[i].x() * ring[(i + 1) % ring.size()].y() - ring[(i + 1) % ring.size()].x() * ring[i].y();
  return a / 2.0;
}

/// The C shape of DESIGN.md: a 4 x 4 square with a 3 x 2 notch from the right.
/// One squeezing cage, critical value sqrt(2); no stretching cage.
inline Object c_shape() {
  return polygon_object({{{0, 0}, {4, 0}, {4, 1}, {1, 1}, {1, 3}, {4, 3}, {4, 4}, {0, 4}}});
}

/// A dense star-shaped polygon: n vertices at radius 1 + 0.3 sin(5 t) plus
/// uniform noise of +-0.01 (a stand-in for a scanned outline).
inline Object dense_star(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.01, 0.01);
  std::vector<Vec2> ring;
  for (int k = 0; k < n; ++k) {
    const double t = 2 * std::numbers::pi * k / n;
    const double r = 1.0 + 0.3 * std::sin(5 * t) + noise(rng);
    ring.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  return polygon_object({ring});
}

/// A closed polygonal path through `corners` sampled every `spacing`, each
/// sample but the corners moved off its edge by +-amplitude (alternating sign,
/// random size): a noisy scanned contour.
inline std::vector<Vec2> noisy_ring(const std::vector<Vec2>& corners, double spacing, double amplitude, std::mt19937& rng) {
  std::uniform_real_distribution<double> size(0.5, 1.0);
  std::vector<Vec2> ring;
  int sign = 1;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    const Vec2 a = corners[k], b = corners[(k + 1) % corners.size()];
    const Vec2 normal = Vec2((b - a).y(), -(b - a).x()).normalized();
    const int steps = static_cast<int>(std::ceil((b - a).norm() / spacing));
    ring.push_back(a);
    for (int i = 1; i < steps; ++i, sign = -sign)
      ring.push_back(a + (b - a) * (static_cast<double>(i) / steps) + sign * amplitude * size(rng) * normal);
  }
  return ring;
}

/// The object rotated by `angle`, scaled by `scale` and shifted by `shift` (2D).
inline Object transformed(const Object& o, double angle, const Vec2& shift, double scale) {
  Object out = o;
  const Eigen::Rotation2Dd r(angle);
  for (auto& polygon : out.polygons)
    for (auto& p : polygon) p = scale * (r * p) + shift;
  return out;
}

/// The path of a canonical object in scenes/objects.
inline std::string canonical_path(const std::string& name) {
  return std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name;
}

/// A canonical object from scenes/objects.
inline Object canonical(const std::string& name) { return load_object(canonical_path(name)); }

/// p strictly inside the 2D object's outlines (even-odd; the boundary, within
/// 1e-12, is outside).
inline bool strictly_inside(const Object& o, const Vec2& p) {
  bool inside = false;
  for (const auto& poly : o.polygons) {
    const std::size_t n = poly.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % n];
      const Vec2 ab = b - a, ap = p - a;
      if (std::abs(ab.x() * ap.y() - ab.y() * ap.x()) < 1e-12 && ap.dot(ab) >= -1e-12 &&
          (p - b).dot(-ab) >= -1e-12)
        return false;  // on the boundary
      if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * ab.x() / ab.y()) inside = !inside;
    }
  }
  return inside;
}

}  // namespace caging::test
