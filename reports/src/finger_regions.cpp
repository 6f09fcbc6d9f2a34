#include "caging/reports/finger_regions.h"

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

}  // namespace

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
