// Shape bounds (chapter V): loading and the exact nesting test. Exact
// constructions (CGAL Epeck) split each inner edge where it meets the outer
// boundary, and each piece is classified exactly by its midpoint.
#include "caging/geometry/shape_bounds.h"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <cstdio>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"

namespace caging {
namespace {

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = Epeck::Point_2;
using Segment = Epeck::Segment_2;

std::string point_text(double x, double y) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g)", x, y);
  return buf;
}

struct Rings {
  std::vector<std::vector<Point>> rings;
  std::vector<CGAL::Bbox_2> boxes;
  explicit Rings(const std::vector<std::vector<Vec2>>& polygons) {
    for (const auto& polygon : polygons) {
      rings.emplace_back();
      CGAL::Bbox_2 box;
      for (const auto& p : polygon) {
        rings.back().emplace_back(p.x(), p.y());
        box += CGAL::Bbox_2(p.x(), p.y(), p.x(), p.y());
      }
      boxes.push_back(box);
    }
  }
  // Closed region: inside or on the boundary of some ring.
  [[nodiscard]] bool contains(const Point& p) const {
    for (std::size_t r = 0; r < rings.size(); ++r)
      if (CGAL::bounded_side_2(rings[r].begin(), rings[r].end(), p, Epeck()) != CGAL::ON_UNBOUNDED_SIDE) return true;
    return false;
  }
};

}  // namespace

std::optional<std::string> polygon_containment_problem(const std::vector<std::vector<Vec2>>& inner,
                                                       const std::vector<std::vector<Vec2>>& outer,
                                                       const std::string& inner_name, const std::string& outer_name) {
  const Rings in(inner), out(outer);
  // The inner boundary in the closed outer region implies the inner region in
  // it (outer components are disjoint and simply connected).
  for (std::size_t r = 0; r < in.rings.size(); ++r) {
    const auto& ring = in.rings[r];
    const std::size_t n = ring.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Point& a = ring[i];
      if (!out.contains(a))
        return "polygon " + std::to_string(r) + " vertex " + std::to_string(i) + " " +
               point_text(inner[r][i].x(), inner[r][i].y()) + " of the " + inner_name + " lies outside the " +
               outer_name;
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Point& a = ring[i];
      const Point& b = ring[(i + 1) % n];
      const Segment s(a, b);
      const CGAL::Bbox_2 sbox = s.bbox();
      // The points where s meets the outer boundary (exact); between two
      // consecutive ones s is wholly inside or wholly outside, so its exact
      // midpoint decides.
      std::vector<Point> pts{a, b};
      for (std::size_t q = 0; q < out.rings.size(); ++q) {
        if (!CGAL::do_overlap(sbox, out.boxes[q])) continue;
        const auto& o = out.rings[q];
        for (std::size_t k = 0; k < o.size(); ++k) {
          const Segment e(o[k], o[(k + 1) % o.size()]);
          if (!CGAL::do_overlap(sbox, e.bbox()) || !CGAL::do_intersect(s, e)) continue;
          const auto hit = CGAL::intersection(s, e);
          if (!hit) continue;
          if (const Point* p = boost::get<Point>(&*hit)) {
            pts.push_back(*p);
          } else if (const Segment* t = boost::get<Segment>(&*hit)) {
            pts.push_back(t->source());
            pts.push_back(t->target());
          }
        }
      }
      std::sort(pts.begin(), pts.end(), [&](const Point& p, const Point& q) {
        return CGAL::compare_distance_to_point(a, p, q) == CGAL::SMALLER;
      });
      for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
        if (pts[k] == pts[k + 1]) continue;
        const Point mid = CGAL::midpoint(pts[k], pts[k + 1]);
        if (!out.contains(mid))
          return "polygon " + std::to_string(r) + " edge " + std::to_string(i) + " of the " + inner_name +
                 " leaves the " + outer_name + " at " +
                 point_text(CGAL::to_double(mid.x()), CGAL::to_double(mid.y()));
      }
    }
  }
  return std::nullopt;
}

void validate_shape_bounds(const ShapeBounds& bounds) {
  const std::string names = bounds.inner.source + " (inner), " + bounds.outer.source + " (outer)";
  if (bounds.inner.dimension != bounds.outer.dimension)
    throw InputError(names + ": the bounds have different dimensions (" + std::to_string(bounds.inner.dimension) +
                     "D inner, " + std::to_string(bounds.outer.dimension) + "D outer)");
  if (bounds.inner.dimension == 3) {
    if (auto problem = mesh_containment_problem(bounds.inner.mesh, bounds.outer.mesh))
      throw InputError(names + ": the inner bound is not inside the outer bound: " + *problem);
    if (auto problem = mesh_contact_problem(bounds.inner.mesh, bounds.outer.mesh))
      throw InputError(names + ": " + *problem);
    return;
  }
  if (auto problem = polygon_containment_problem(bounds.inner.polygons, bounds.outer.polygons))
    throw InputError(names + ": the inner bound is not inside the outer bound: " + *problem);
}

ShapeBounds load_shape_bounds(const std::string& inner_path, const std::string& outer_path) {
  ShapeBounds b{load_object(inner_path), load_object(outer_path)};
  validate_shape_bounds(b);
  return b;
}

}  // namespace caging
