// The union of overlapping polygons (a 2D object given as pieces): CGAL's
// Boolean set operations with exact constructions, rounded to doubles at the end.
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <iterator>
#include <vector>

#include "caging/geometry/mesh_booleans.h"

namespace caging::internal {
namespace {

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using EPolygon = CGAL::Polygon_2<Epeck>;
using EPolygonWithHoles = CGAL::Polygon_with_holes_2<Epeck>;

std::vector<Vec2> to_doubles(const EPolygon& p) {
  std::vector<Vec2> out;
  out.reserve(p.size());
  for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v)
    out.emplace_back(CGAL::to_double(v->x()), CGAL::to_double(v->y()));
  return out;
}

}  // namespace

PolygonUnion union_of_polygons(const std::vector<std::vector<Vec2>>& polygons) {
  std::vector<EPolygon> input;
  input.reserve(polygons.size());
  for (const auto& polygon : polygons) {
    EPolygon p;
    for (const auto& v : polygon) p.push_back(Epeck::Point_2(v.x(), v.y()));
    if (p.is_clockwise_oriented()) p.reverse_orientation();
    input.push_back(std::move(p));
  }
  std::vector<EPolygonWithHoles> joined;
  CGAL::join(input.begin(), input.end(), std::back_inserter(joined));
  PolygonUnion out;
  for (const auto& piece : joined) {
    out.outlines.push_back(to_doubles(piece.outer_boundary()));
    for (auto h = piece.holes_begin(); h != piece.holes_end(); ++h) out.holes.push_back(to_doubles(*h));
  }
  return out;
}

}  // namespace caging::internal
