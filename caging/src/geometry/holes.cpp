// Holes of a 2D object: point location (exact predicates) and a
// representative point of each hole (a constrained triangulation of the hole
// minus its islands, CGAL).
#include "caging/geometry/holes.h"
#include "caging/geometry/triangulation_depths.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <queue>
#include <stdexcept>

namespace caging {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;

struct FaceInfo {
  int depth = -1;  // constrained edges crossed from the infinite face
};
using Vb = CGAL::Triangulation_vertex_base_2<K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// The rings bounding hole h's free region: the hole's ring, then its islands.
std::vector<const NestedRing*> region_rings(const std::vector<NestedRing>& nested, int hole) {
  const std::vector<int> holes = hole_rings(nested);
  if (hole < 0 || hole >= static_cast<int>(holes.size())) throw std::out_of_range("hole_rings: no such hole");
  const int ring = holes[static_cast<std::size_t>(hole)];
  std::vector<const NestedRing*> out{&nested[static_cast<std::size_t>(ring)]};
  for (const auto& r : nested)
    if (r.level == out.front()->level + 1 && r.parent == ring) out.push_back(&r);
  return out;
}

CGAL::Bounded_side side_of(const NestedRing& ring, const Vec2& p) {
  std::vector<Point2> points;
  points.reserve(ring.points.size());
  for (const auto& v : ring.points) points.emplace_back(v.x(), v.y());
  return CGAL::bounded_side_2(points.begin(), points.end(), Point2(p.x(), p.y()), K());
}

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * d)).norm();
}

double ring_distance(const NestedRing& ring, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  const auto& q = ring.points;
  for (std::size_t i = 0; i < q.size(); ++i) best = std::min(best, segment_distance(p, q[i], q[(i + 1) % q.size()]));
  return best;
}

}  // namespace

std::vector<int> hole_rings(const std::vector<NestedRing>& nested) {
  std::vector<int> out;
  for (std::size_t i = 0; i < nested.size(); ++i)
    if (nested[i].level % 2 == 1) out.push_back(static_cast<int>(i));
  return out;
}

int hole_containing(const std::vector<NestedRing>& nested, const Vec2& p) {
  if (!std::isfinite(p.x()) || !std::isfinite(p.y())) return -1;
  const std::vector<int> holes = hole_rings(nested);
  for (std::size_t h = 0; h < holes.size(); ++h) {
    const auto rings = region_rings(nested, static_cast<int>(h));
    if (side_of(*rings.front(), p) == CGAL::ON_UNBOUNDED_SIDE) continue;
    bool in_island = false;
    for (std::size_t k = 1; k < rings.size() && !in_island; ++k)
      in_island = side_of(*rings[k], p) == CGAL::ON_BOUNDED_SIDE;
    if (!in_island) return static_cast<int>(h);  // holes are disjoint: at most one holds p
  }
  return -1;
}

bool strictly_inside_ring(const std::vector<Vec2>& ring, const Vec2& p) {
  NestedRing r;
  r.points = ring;
  return side_of(r, p) == CGAL::ON_BOUNDED_SIDE;
}

double hole_clearance(const std::vector<NestedRing>& nested, int hole, const Vec2& p) {
  double best = std::numeric_limits<double>::infinity();
  for (const NestedRing* ring : region_rings(nested, hole)) best = std::min(best, ring_distance(*ring, p));
  return best;
}

HoleCage hole_representative(const std::vector<NestedRing>& nested, int hole) {
  const auto rings = region_rings(nested, hole);
  Cdt cdt;
  for (const NestedRing* ring : rings) {
    std::vector<Point2> points;
    for (const auto& v : ring->points) points.emplace_back(v.x(), v.y());
    cdt.insert_constraint(points.begin(), points.end(), /*close=*/true);
  }
  mark_triangulation_depths(cdt);
  // The largest triangles of the free region first; their centroids are the candidates.
  std::vector<std::pair<double, Vec2>> candidates;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().depth != 1) continue;
    const Point2 a = f->vertex(0)->point(), b = f->vertex(1)->point(), c = f->vertex(2)->point();
    const double area = std::abs(CGAL::to_double(CGAL::area(a, b, c)));
    candidates.emplace_back(area, Vec2((a.x() + b.x() + c.x()) / 3.0, (a.y() + b.y() + c.y()) / 3.0));
    // The midpoints of its inner edges too (the middle of a square hole is one).
    for (int i = 0; i < 3; ++i) {
      if (cdt.is_constrained({f, i}) || f->neighbor(i)->info().depth != 1) continue;
      const Point2 p = f->vertex(Cdt::cw(i))->point(), q = f->vertex(Cdt::ccw(i))->point();
      candidates.emplace_back(area, Vec2((p.x() + q.x()) / 2.0, (p.y() + q.y()) / 2.0));
    }
  }
  constexpr std::size_t kCandidates = 256;  // bounds the cost on dense rings: candidates x edges
  std::sort(candidates.begin(), candidates.end(), [](const auto& x, const auto& y) {
    return x.first != y.first ? x.first > y.first
                              : std::make_pair(x.second.x(), x.second.y()) < std::make_pair(y.second.x(), y.second.y());
  });
  if (candidates.size() > kCandidates) candidates.resize(kCandidates);
  HoleCage best;
  best.hole = hole;
  best.file_polygon = rings.front()->file_polygon;
  best.clearance = -1.0;
  for (const auto& [area, point] : candidates) {
    if (hole_containing(nested, point) != hole || side_of(*rings.front(), point) != CGAL::ON_BOUNDED_SIDE) continue;
    const double clearance = hole_clearance(nested, hole, point);
    if (clearance > best.clearance) {
      best.clearance = clearance;
      best.point = point;
    }
  }
  if (!(best.clearance > 0.0)) {  // no candidate strictly inside (a hole thinner than rounding): no room for a finger
    best.clearance = 0.0;
    best.point = rings.front()->points.front();
  }
  return best;
}

SolidTriangulation solid_triangulation(const Object& object) {
  Cdt cdt;
  auto insert_ring = [&](const std::vector<Vec2>& ring) {
    std::vector<Point2> points;
    points.reserve(ring.size());
    for (const auto& v : ring) points.emplace_back(v.x(), v.y());
    cdt.insert_constraint(points.begin(), points.end(), /*close=*/true);
  };
  for (const auto& ring : object.polygons) insert_ring(ring);
  for (const auto& ring : object.nested) insert_ring(ring.points);
  mark_triangulation_depths(cdt);  // the rings are disjoint: a face's depth is how many rings enclose it
  SolidTriangulation out;
  std::map<const void*, int> index;  // numbered in the order the faces meet them (deterministic)
  auto index_of = [&](Cdt::Vertex_handle v) {
    const auto [it, added] = index.emplace(&*v, static_cast<int>(out.vertices.size()));
    if (added) out.vertices.emplace_back(v->point().x(), v->point().y());
    return it->second;
  };
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
    if (f->info().depth % 2 == 1)
      out.triangles.push_back({index_of(f->vertex(0)), index_of(f->vertex(1)), index_of(f->vertex(2))});
  return out;
}

}  // namespace caging
