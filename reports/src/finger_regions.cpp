#include "caging/reports/finger_regions.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace caging::reports {
namespace {

FingerRegion region_of(const std::vector<std::array<int, 3>>& triangles, const std::vector<Vec2>& points) {
  FingerRegion r;
  std::map<std::pair<int, int>, int> edge_use;
  for (const auto& t : triangles) {
    std::array<Vec2, 3> tri{points[t[0]], points[t[1]], points[t[2]]};
    const double area = (tri[1] - tri[0]).x() * (tri[2] - tri[0]).y() - (tri[1] - tri[0]).y() * (tri[2] - tri[0]).x();
    if (area < 0) std::swap(tri[1], tri[2]);  // counter-clockwise, so the union fills without seams
    r.triangles.push_back(tri);
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++edge_use[{std::min(a, b), std::max(a, b)}];
    }
  }
  for (const auto& [e, n] : edge_use)
    if (n == 1) r.outline.push_back({points[e.first], points[e.second]});
  return r;
}

// A convex cell's vertices in counter-clockwise order about their centroid.
std::vector<Vec2> counter_clockwise(std::vector<Vec2> points) {
  Vec2 c = Vec2::Zero();
  for (const auto& p : points) c += p;
  c /= static_cast<double>(std::max<std::size_t>(1, points.size()));
  std::sort(points.begin(), points.end(), [&](const Vec2& a, const Vec2& b) {
    return std::atan2(a.y() - c.y(), a.x() - c.x()) < std::atan2(b.y() - c.y(), b.x() - c.x());
  });
  return points;
}

// The pieces of segment a-b between the points of `on` that lie on it.
std::vector<std::array<Vec2, 2>> split_at(const Vec2& a, const Vec2& b, const std::vector<Vec2>& on) {
  const Vec2 d = b - a;
  const double len2 = d.squaredNorm();
  std::vector<std::pair<double, Vec2>> cuts{{0.0, a}, {1.0, b}};
  if (len2 > 0)
    for (const auto& p : on) {
      const double s = (p - a).dot(d) / len2;
      if (s <= 0.0 || s >= 1.0) continue;
      const Vec2 off = p - (a + s * d);
      if (off.squaredNorm() <= 1e-18 * len2) cuts.emplace_back(s, p);
    }
  std::sort(cuts.begin(), cuts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::array<Vec2, 2>> out;
  for (std::size_t k = 1; k < cuts.size(); ++k)
    if (cuts[k].second != cuts[k - 1].second) out.push_back({cuts[k - 1].second, cuts[k].second});
  return out;
}

bool lexicographic_less(const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }

}  // namespace

FingerRegion region_of_cells(const std::vector<std::vector<Vec2>>& cells, const std::vector<int>& ids) {
  FingerRegion r;
  std::vector<std::vector<Vec2>> chosen;
  std::vector<Vec2> corners;
  for (int id : std::set<int>(ids.begin(), ids.end())) {
    if (id < 0 || id >= static_cast<int>(cells.size()))
      throw std::out_of_range("region_of_cells: cell id " + std::to_string(id) + " out of range");
    chosen.push_back(counter_clockwise(cells[static_cast<std::size_t>(id)]));
    corners.insert(corners.end(), chosen.back().begin(), chosen.back().end());
  }
  // Edges used once, after splitting at every chosen corner, bound the union.
  auto key = [](const Vec2& a, const Vec2& b) {
    return lexicographic_less(a, b) ? std::make_pair(std::make_pair(a.x(), a.y()), std::make_pair(b.x(), b.y()))
                                    : std::make_pair(std::make_pair(b.x(), b.y()), std::make_pair(a.x(), a.y()));
  };
  std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> use;
  for (const auto& poly : chosen) {
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) r.triangles.push_back({poly[0], poly[k], poly[k + 1]});
    for (std::size_t k = 0; k < poly.size() && poly.size() >= 2; ++k)
      for (const auto& e : split_at(poly[k], poly[(k + 1) % poly.size()], corners)) ++use[key(e[0], e[1])];
  }
  for (const auto& [e, n] : use)
    if (n == 1) r.outline.push_back({Vec2(e.first.first, e.first.second), Vec2(e.second.first, e.second.second)});
  return r;
}

RegionMap::RegionMap(const Object& object, const DecompositionOptions& options) {
  if (object.dimension != 2) throw std::invalid_argument("RegionMap: 2D objects only");
  workspace_ = make_workspace<2>(object, options);
  for (const auto& p : workspace_.decomposition.fine.points) points_.push_back(workspace_.normalization.to_user(p));
}

std::vector<FingerRegion> RegionMap::regions(const SolutionSet& set) const {
  const auto& dec = workspace_.decomposition;
  std::vector<FingerRegion> out;
  for (const auto& ids : set.finger_cells) {
    std::vector<std::array<int, 3>> triangles;
    FingerRegion r;
    if (set.mode == CageMode::kSqueeze) {
      std::set<int> coarse;
      for (int c : ids) {
        if (c < 0 || c >= static_cast<int>(dec.coarse.cells.size()))
          throw std::out_of_range("RegionMap: coarse cell id " + std::to_string(c) + " out of range");
        coarse.insert(c);
      }
      for (std::size_t f = 0; f < dec.fine.cells.size(); ++f)
        if (coarse.count(dec.fine_to_coarse[f])) {
          const auto& v = dec.fine.cells[f].vertices;
          triangles.push_back({v[0], v[1], v[2]});
        }
      r = region_of(triangles, points_);
    } else {
      std::set<int> vertices;
      for (int v : ids) {
        if (v < 0 || v >= static_cast<int>(points_.size()))
          throw std::out_of_range("RegionMap: vertex id " + std::to_string(v) + " out of range");
        vertices.insert(v);
      }
      std::set<int> covered;
      for (const auto& cell : dec.fine.cells) {
        const auto& v = cell.vertices;
        if (vertices.count(v[0]) && vertices.count(v[1]) && vertices.count(v[2])) {
          triangles.push_back({v[0], v[1], v[2]});
          covered.insert(v.begin(), v.end());
        }
      }
      r = region_of(triangles, points_);
      for (int v : vertices)
        if (!covered.count(v)) r.points.push_back(points_[v]);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace caging::reports
