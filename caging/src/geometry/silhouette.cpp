// The silhouette of a mesh: its triangles projected (exact orientation test
// for the edge-on ones) and united by polygon_union.cpp, which holds the
// CGAL-heavy part; this file only includes CGAL's predicates.
#include "caging/geometry/silhouette.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <string>
#include <vector>

#include "caging/geometry/loaders.h"
#include "caging/geometry/mesh_booleans.h"
#include "caging/support/error.h"

namespace caging {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

// The two coordinates kept along `axis`, in an order that keeps the plane right-handed seen from +axis.
std::pair<int, int> plane_coordinates(char axis) {
  if (axis == 'x') return {1, 2};
  if (axis == 'y') return {2, 0};
  return {0, 1};
}

std::string plural(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

Object silhouette(const Object& mesh, char axis) {
  if (mesh.dimension != 3) throw_input_error(mesh.source, "silhouette: a 3D mesh is needed (this is a 2D object)");
  if (axis != 'x' && axis != 'y' && axis != 'z')
    throw InputError(std::string("--axis: expected x, y or z, got '") + axis + "'");
  const auto [u, v] = plane_coordinates(axis);
  std::vector<std::vector<Vec2>> triangles;
  triangles.reserve(mesh.mesh.triangles.size());
  for (const auto& t : mesh.mesh.triangles) {
    std::vector<Vec2> p;
    for (int k = 0; k < 3; ++k) {
      const Vec3& q = mesh.mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
      p.emplace_back(q[u], q[v]);
    }
    // Seen edge-on (zero projected area, exactly): no part of the projection
    // that its neighbours do not cover, and not a simple polygon for CGAL.
    if (CGAL::orientation(K::Point_2(p[0].x(), p[0].y()), K::Point_2(p[1].x(), p[1].y()),
                          K::Point_2(p[2].x(), p[2].y())) == CGAL::COLLINEAR)
      continue;
    triangles.push_back(std::move(p));
  }
  if (triangles.empty())
    throw_input_error(mesh.source, std::string("silhouette: every triangle is seen edge-on along ") + axis);
  const internal::PolygonUnion united = internal::union_of_polygons(triangles);
  Object out;
  out.dimension = 2;
  out.source = mesh.source;
  out.polygons = united.outlines;
  out.polygons.insert(out.polygons.end(), united.holes.begin(), united.holes.end());
  validate_polygons(out);  // the nesting (outlines, holes, islands) and the checks of any polygon file
  const auto holes = static_cast<std::size_t>(std::count_if(out.nested.begin(), out.nested.end(),
                                                            [](const NestedRing& r) { return r.level % 2 == 1; }));
  out.notes.clear();  // the validation's own notes describe rings of the union, not the user's file
  out.notes.push_back("silhouette along " + std::string(1, axis) + ": " +
                      plural(triangles.size(), "triangle", "triangles") + " projected (" +
                      plural(mesh.mesh.triangles.size() - triangles.size(), "triangle", "triangles") +
                      " seen edge-on left out), their union " +
                      plural(out.polygons.size() + out.nested.size() - holes, "polygon", "polygons") + " with " +
                      plural(holes, "hole", "holes") + ", " + std::to_string(out.vertex_count()) + " vertices");
  return out;
}

}  // namespace caging
