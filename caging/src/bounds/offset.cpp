// Disc fingers by growing the object (sections 3.6, 5.3): exact Minkowski sums
// with an inscribed and a circumscribed regular polygon (CGAL Epeck).
#include "caging/bounds/offset.h"

#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/minkowski_sum_2.h>

#include <cmath>
#include <cstdio>
#include <iterator>
#include <numbers>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "bounds/growth_inputs.h"

namespace caging {
namespace {

using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<Epeck>;
using PolygonWithHoles = CGAL::Polygon_with_holes_2<Epeck>;

// Regular polygon centred at the origin with vertices at distance `circumradius`.
Polygon regular_polygon(int sides, double circumradius) {
  Polygon q;
  for (int k = 0; k < sides; ++k) {
    const double angle = 2.0 * std::numbers::pi * k / sides;
    q.push_back(Epeck::Point_2(circumradius * std::cos(angle), circumradius * std::sin(angle)));
  }
  return q;
}

std::string point_text(const Epeck::Point_2& p) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g)", CGAL::to_double(p.x()), CGAL::to_double(p.y()));
  return buf;
}

Object grow(const Object& object, const Polygon& disc, double radius, const char* which) {
  std::vector<PolygonWithHoles> sums;
  for (const auto& polygon : object.polygons) {
    Polygon p;
    for (const auto& v : polygon) p.push_back(Epeck::Point_2(v.x(), v.y()));
    if (p.is_clockwise_oriented()) p.reverse_orientation();
    sums.push_back(CGAL::minkowski_sum_2(p, disc));
  }
  std::vector<PolygonWithHoles> joined;
  CGAL::join(sums.begin(), sums.end(), std::back_inserter(joined));
  char r[64];
  std::snprintf(r, sizeof r, "%.9g", radius);
  Object out;
  out.dimension = 2;
  out.source = object.source + " grown by " + r + " (" + which + ")";
  for (const auto& part : joined) {
    if (part.has_holes())
      throw_input_error(object.source, std::string("finger radius ") + r +
                                           " closes a cavity of the object (the grown object has a hole near " +
                                           point_text(*part.holes_begin()->vertices_begin()) +
                                           "); grown objects with holes are not supported");
    std::vector<Vec2> ring;
    for (auto v = part.outer_boundary().vertices_begin(); v != part.outer_boundary().vertices_end(); ++v)
      ring.emplace_back(CGAL::to_double(v->x()), CGAL::to_double(v->y()));
    out.polygons.push_back(std::move(ring));
  }
  validate_polygons(out);
  return out;
}

}  // namespace

ShapeBounds grow_by_disc(const ShapeBounds& bounds, double radius, const OffsetOptions& options) {
  internal::check_finger_radius(radius);
  if (bounds.inner.dimension != 2 || bounds.outer.dimension != 2)
    throw InputError("finger radius: spherical fingers (3D) are not supported by this version");
  if (options.arc_segments < 3 || options.arc_segments > 4096)
    throw InputError("finger radius: arc segments must be from 3 to 4096, got " +
                     std::to_string(options.arc_segments));
  internal::check_growth_margin(options.margin, "grow_by_disc");
  if (radius == 0.0) return bounds;
  const int k = options.arc_segments;
  // Inscribed: vertices on the circle (shrunk by the margin), so inside the disc.
  const Polygon inscribed = regular_polygon(k, radius * (1.0 - options.margin));
  // Circumscribed: apothem = radius (grown by the margin), so it contains the disc.
  const Polygon circumscribed = regular_polygon(k, radius * (1.0 + options.margin) / std::cos(std::numbers::pi / k));
  ShapeBounds out{grow(bounds.inner, inscribed, radius, "inner bound"),
                  grow(bounds.outer, circumscribed, radius, "outer bound")};
  validate_shape_bounds(out);
  return out;
}

ShapeBounds grow_by_disc(const Object& object, double radius, const OffsetOptions& options) {
  return grow_by_disc(ShapeBounds{object, object}, radius, options);
}

}  // namespace caging
