// Sphere fingers by growing the object (section 3.6): polyhedral bounds of the
// mesh grown by a ball, from a convex decomposition and the exact hulls of
// vertex sums with an inscribed and a circumscribed polyhedron of the ball.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/Geometry>

#include "caging/decomposition/convex_cover.h"
#include "caging/decomposition/decomposition.h"
#include "caging/support/error.h"
#include "caging/geometry/geodesic_sphere.h"
#include "caging/geometry/loaders.h"
#include "bounds/growth_inputs.h"
#include "caging/bounds/offset.h"
#include "caging/geometry/mesh_booleans.h"

namespace caging {
namespace {

// Unit vectors of a geodesic sphere (icosahedron subdivided `levels` times)
// and the distance from the centre to its nearest face plane (its inradius).
struct UnitBall {
  std::vector<Vec3> directions;
  double inradius = 1.0;
};

UnitBall unit_ball(int levels) {
  const GeodesicSphere g = geodesic_sphere(levels);
  const auto& v = g.directions;
  const auto& f = g.triangles;
  UnitBall ball;
  ball.directions = v;
  ball.inradius = 1.0;
  for (const auto& tri : f) {
    const Vec3 n = (v[tri[1]] - v[tri[0]]).cross(v[tri[2]] - v[tri[0]]).normalized();
    ball.inradius = std::min(ball.inradius, std::abs(n.dot(v[tri[0]])));
  }
  ball.inradius *= 1.0 - 1e-12;  // rounding of the computation above
  return ball;
}

std::string number(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::vector<std::vector<Vec3>> pieces_of(const Object& object) {
  if (is_convex_object(object)) return {object.mesh.vertices};
  return convex_pieces_3d(object.mesh);
}

// The union of the hulls of each piece's vertices plus every direction * r.
Object grow(const Object& object, const std::vector<std::vector<Vec3>>& pieces, const UnitBall& ball, double r,
            double radius, const char* which) {
  std::vector<TriangleMesh> hulls;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    std::vector<Vec3> sums;
    sums.reserve(pieces[i].size() * ball.directions.size());
    for (const auto& p : pieces[i])
      for (const auto& u : ball.directions) sums.push_back(p + r * u);
    hulls.push_back(internal::convex_hull_mesh(sums, object.source + ": convex piece " + std::to_string(i)));
  }
  Object out;
  out.dimension = 3;
  out.source = object.source + " grown by " + number(radius) + " (" + which + ")";
  try {
    out.mesh = internal::union_of_meshes(hulls);
  } catch (const std::runtime_error& e) {
    throw_input_error(object.source, "finger radius " + number(radius) + ": the grown " + which +
                                         " could not be built as one manifold mesh (" + e.what() + ")");
  }
  try {
    validate_mesh(out);
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (what.find("nested components") != std::string::npos)
      throw_input_error(object.source, "finger radius " + number(radius) + " closes a cavity of the object (the grown " +
                                           which + " encloses a void); grown objects with cavities are not supported");
    throw_input_error(object.source, "finger radius " + number(radius) + ": the grown " + which +
                                         " is not a valid mesh after rounding (" + what + ")");
  }
  out.notes.clear();
  return out;
}

double extent(const Object& object) {
  double m = 0.0;
  for (const auto& v : object.mesh.vertices) m = std::max(m, v.cwiseAbs().maxCoeff());
  return m;
}

}  // namespace

ShapeBounds grow_by_sphere(const ShapeBounds& bounds, double radius, const SphereOptions& options) {
  internal::check_finger_radius(radius);
  if (bounds.inner.dimension != 3 || bounds.outer.dimension != 3)
    throw InputError("finger radius: sphere fingers need a 3D mesh (disc fingers: grow_by_disc)");
  if (options.subdivisions < 0 || options.subdivisions > 3)
    throw InputError("finger radius: sphere subdivisions must be from 0 to 3, got " +
                     std::to_string(options.subdivisions));
  internal::check_growth_margin(options.margin, "grow_by_sphere");
  if (radius == 0.0) return bounds;
  const UnitBall ball = unit_ball(options.subdivisions);
  // The margin covers the rounding of the sums and of the unions' vertices
  // (and validate_mesh's merging of near-duplicates, 1e-12 of the diagonal).
  const double size = std::max(extent(bounds.inner), extent(bounds.outer)) + radius;
  const double shrink = std::max(options.margin * radius, 1e-10 * size + 64 * DBL_EPSILON * size);
  const double r_in = radius - shrink;          // Q- = r_in * directions lies inside the ball
  const double r_out = (radius + shrink) / ball.inradius;  // Q+ = r_out * directions contains it
  ShapeBounds out;
  // A radius below the rounding margin: the inner bound itself is inside object + ball.
  out.inner = r_in > 0.0 ? grow(bounds.inner, pieces_of(bounds.inner), ball, r_in, radius, "inner bound")
                         : bounds.inner;
  out.outer = grow(bounds.outer, pieces_of(bounds.outer), ball, r_out, radius, "outer bound");
  validate_shape_bounds(out);
  return out;
}

ShapeBounds grow_by_sphere(const Object& object, double radius, const SphereOptions& options) {
  return grow_by_sphere(ShapeBounds{object, object}, radius, options);
}

}  // namespace caging
