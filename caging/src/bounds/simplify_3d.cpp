// Conservative simplification of a dense mesh, the outer side (section 5.3):
// the convex hull, or a discrete-orientation polytope built by duality.
#include <algorithm>
#include <cmath>
#include <map>

#include <Eigen/Dense>

#include "caging/support/error.h"
#include "caging/geometry/geodesic_sphere.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/bounds/simplify.h"
#include "caging/geometry/mesh_booleans.h"

namespace caging {
namespace {

// Unit directions: the 6 axis directions, or the vertices of an icosahedron
// subdivided `levels` times (12, 42, 162).
std::vector<Vec3> directions(int levels) {
  if (levels < 0) return {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  return geodesic_sphere(levels).directions;
}

// The vertices of {x : n_j . x <= b_j} (bounded, containing c in its
// interior): the facets of the hull of the dual points n_j / (b_j - n_j . c)
// are its vertices. Near-equal vertices (several planes through one point)
// are merged.
std::vector<Vec3> polytope_vertices(const std::vector<Vec3>& normals, const std::vector<double>& offsets,
                                    const Vec3& c, double merge) {
  std::vector<Vec3> dual;
  for (std::size_t j = 0; j < normals.size(); ++j) dual.push_back(normals[j] / (offsets[j] - normals[j].dot(c)));
  const TriangleMesh hull = internal::convex_hull_mesh(dual, "enclosing mesh: the support planes");
  std::vector<Vec3> out;
  for (const auto& t : hull.triangles) {
    Eigen::Matrix3d m;
    for (int k = 0; k < 3; ++k) m.row(k) = hull.vertices[t[k]].transpose();
    const Vec3 x = c + m.partialPivLu().solve(Vec3::Ones());
    bool known = false;
    for (const auto& y : out) known = known || (x - y).norm() <= merge;
    if (!known) out.push_back(x);
  }
  return out;
}

}  // namespace

Object enclosing_mesh(const Object& object, int max_vertices) {
  if (object.dimension != 3) throw_input_error(object.source, "enclosing mesh: a 3D mesh is needed");
  if (max_vertices < 4)
    throw_input_error(object.source, "enclosing mesh: --max-vertices must be at least 4, got " +
                                         std::to_string(max_vertices));
  const auto& vs = object.mesh.vertices;
  Vec3 lo = vs.front(), hi = vs.front();
  for (const auto& v : vs) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double size = (hi - lo).norm();
  std::vector<Vec3> candidate;
  const TriangleMesh hull = internal::convex_hull_mesh(vs, object.source + ": enclosing mesh");
  if (static_cast<int>(hull.vertices.size()) <= max_vertices) {
    // Scaled about the vertex centroid (inside the hull), so it contains it
    // strictly: the two surfaces then never touch in the decomposition.
    Vec3 c = Vec3::Zero();
    for (const auto& v : hull.vertices) c += v;
    c /= static_cast<double>(hull.vertices.size());
    double reach = 0.0;
    for (const auto& v : hull.vertices) reach = std::max(reach, (v - c).norm());
    const double s = 1.0 + 1e-6 * size / std::max(reach, 1e-300) ;
    for (const auto& v : hull.vertices) candidate.push_back(c + s * (v - c));
  } else {
    const Vec3 c = 0.5 * (lo + hi);
    for (int levels : {2, 1, 0, -1}) {
      const std::vector<Vec3> n = directions(levels);
      std::vector<double> b;
      for (const auto& d : n) {
        double h = -std::numeric_limits<double>::infinity();
        for (const auto& v : vs) h = std::max(h, d.dot(v));
        b.push_back(h + 1e-7 * size);
      }
      auto verts = polytope_vertices(n, b, c, 1e-10 * size);
      if (static_cast<int>(verts.size()) <= max_vertices) {
        candidate = std::move(verts);
        break;
      }
    }
    if (candidate.empty())
      throw_input_error(object.source, "enclosing mesh: no enclosing polytope with at most " +
                                           std::to_string(max_vertices) + " vertices (the box needs 8)");
  }
  Object out;
  out.dimension = 3;
  out.source = object.source + " (enclosing mesh)";
  out.mesh = internal::convex_hull_mesh(candidate, out.source);
  validate_mesh(out);
  out.notes.clear();
  if (static_cast<int>(out.mesh.vertices.size()) > max_vertices)
    throw_input_error(object.source, "enclosing mesh: " + std::to_string(out.mesh.vertices.size()) +
                                         " vertices, more than " + std::to_string(max_vertices));
  if (auto problem = mesh_containment_problem(object.mesh, out.mesh, "object", "enclosing mesh"))
    throw std::runtime_error("enclosing_mesh: containment failed after rounding: " + *problem);
  return out;
}

}  // namespace caging
