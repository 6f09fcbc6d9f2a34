#include "geometry/polygon_nesting.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <string>

namespace caging::internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;

std::string list_numbers(const std::vector<int>& numbers) {
  std::string out;
  const std::size_t shown = std::min<std::size_t>(numbers.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + std::to_string(numbers[i]);
  if (numbers.size() > shown) out += ", ...";
  return out;
}

}  // namespace

bool RingNesting::any_nested() const {
  return std::any_of(level.begin(), level.end(), [](int l) { return l > 0; });
}

RingNesting nest_rings(const std::vector<std::vector<Vec2>>& rings,
                       const std::set<std::pair<std::size_t, std::size_t>>& meeting) {
  const std::size_t n = rings.size();
  RingNesting out;
  out.level.assign(n, 0);
  out.parent.assign(n, -1);
  if (n <= 1) return out;
  std::vector<std::vector<Point2>> points(n);
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  std::vector<Box> boxes;  // reordered by box_self_intersection_d: bounds keeps ring order
  std::vector<CGAL::Bbox_2> bounds(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& v : rings[i]) {
      points[i].emplace_back(v.x(), v.y());
      bounds[i] += points[i].back().bbox();
    }
    boxes.emplace_back(bounds[i], i);
  }
  // containers[i]: the rings that enclose ring i.
  std::vector<std::vector<std::size_t>> containers(n);
  auto test = [&](std::size_t inner, std::size_t outer) {
    if (meeting.count({std::min(inner, outer), std::max(inner, outer)})) return;
    const CGAL::Bbox_2& a = bounds[inner];
    const CGAL::Bbox_2& b = bounds[outer];
    if (a.xmin() < b.xmin() || a.ymin() < b.ymin() || a.xmax() > b.xmax() || a.ymax() > b.ymax()) return;
    const auto& ring = points[outer];
    if (CGAL::bounded_side_2(ring.begin(), ring.end(), points[inner][0], K()) == CGAL::ON_BOUNDED_SIDE)
      containers[inner].push_back(outer);
  };
  CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& x, const Box& y) {
    test(x.info(), y.info());
    test(y.info(), x.info());
  });
  for (std::size_t i = 0; i < n; ++i) out.level[i] = static_cast<int>(containers[i].size());
  // Disjoint boundaries: the rings around one ring form a chain, and the one
  // directly around it is the deepest of them.
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t c : containers[i])
      if (out.level[c] == out.level[i] - 1) out.parent[i] = static_cast<int>(c);
  return out;
}

std::string assign_rings_by_level(Object& object, std::vector<std::vector<Vec2>> rings, const RingNesting& nesting,
                                  bool file_numbers) {
  const std::size_t n = rings.size();
  // New index of each ring: among the outlines (level 0) or among the nested rings.
  std::vector<int> index(n, -1);
  int outlines = 0, inner = 0;
  for (std::size_t i = 0; i < n; ++i) index[i] = nesting.level[i] == 0 ? outlines++ : inner++;
  object.polygons.clear();
  object.nested.clear();
  std::vector<int> holes, islands;
  for (std::size_t i = 0; i < n; ++i) {
    if (nesting.level[i] == 0) {
      object.polygons.push_back(std::move(rings[i]));
      continue;
    }
    NestedRing ring;
    ring.level = nesting.level[i];
    ring.parent = index[static_cast<std::size_t>(nesting.parent[i])];
    ring.file_polygon = file_numbers ? static_cast<int>(i) : -1;
    ring.points = std::move(rings[i]);
    if (ring.level % 2 == 1) std::reverse(ring.points.begin(), ring.points.end());  // a hole: clockwise
    (ring.level % 2 == 1 ? holes : islands).push_back(static_cast<int>(i));
    object.nested.push_back(std::move(ring));
  }
  if (holes.empty() || !file_numbers) return {};
  std::string note = std::to_string(holes.size()) + (holes.size() == 1 ? " hole (polygon " : " holes (polygons ") +
                     list_numbers(holes) + ")";
  if (!islands.empty())
    note += " and " + std::to_string(islands.size()) + (islands.size() == 1 ? " island in a hole (polygon " :
                                                                              " islands in holes (polygons ") +
            list_numbers(islands) + ")";
  return note + ": polygons inside others, by nesting level";
}

}  // namespace caging::internal
