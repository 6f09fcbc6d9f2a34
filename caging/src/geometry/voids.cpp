// Enclosed voids of a 3D object: point location (CGAL Side_of_triangle_mesh,
// exact predicates), clearance and a representative point of each void.
#include "caging/geometry/voids.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace caging {
namespace {

using VoidKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VoidPoint = VoidKernel::Point_3;
using VoidSurface = CGAL::Surface_mesh<VoidPoint>;

VoidSurface surface_of(const TriangleMesh& mesh) {
  VoidSurface sm;
  std::vector<VoidSurface::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(sm.add_vertex(VoidPoint(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles) sm.add_face(v[t[0]], v[t[1]], v[t[2]]);
  return sm;
}

CGAL::Bounded_side side_of_mesh(const TriangleMesh& mesh, const Vec3& p) {
  const VoidSurface sm = surface_of(mesh);
  const CGAL::Side_of_triangle_mesh<VoidSurface, VoidKernel> side(sm);
  return side(VoidPoint(p.x(), p.y(), p.z()));
}

}  // namespace

bool strictly_inside_mesh(const TriangleMesh& mesh, const Vec3& p) {
  return p.allFinite() && side_of_mesh(mesh, p) == CGAL::ON_BOUNDED_SIDE;
}

int void_containing(const std::vector<TriangleMesh>& voids, const Vec3& p) {
  if (!p.allFinite()) return -1;
  for (std::size_t v = 0; v < voids.size(); ++v)
    if (side_of_mesh(voids[v], p) != CGAL::ON_UNBOUNDED_SIDE) return static_cast<int>(v);  // voids are disjoint
  return -1;
}

double void_clearance(const TriangleMesh& region, const Vec3& p) {
  const VoidPoint q(p.x(), p.y(), p.z());
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : region.triangles) {
    const auto& a = region.vertices[t[0]];
    const auto& b = region.vertices[t[1]];
    const auto& c = region.vertices[t[2]];
    const VoidKernel::Triangle_3 tri(VoidPoint(a.x(), a.y(), a.z()), VoidPoint(b.x(), b.y(), b.z()),
                                     VoidPoint(c.x(), c.y(), c.z()));
    best = std::min(best, CGAL::to_double(CGAL::squared_distance(q, tri)));
  }
  return std::sqrt(best);
}

VoidCage void_representative(const std::vector<TriangleMesh>& voids, int v) {
  if (v < 0 || v >= static_cast<int>(voids.size())) throw std::out_of_range("void_representative: no such void");
  const TriangleMesh& region = voids[static_cast<std::size_t>(v)];
  // Volume centroid (signed tetrahedra from the first vertex; the region is outward-oriented).
  const Vec3 o = region.vertices.front();
  double volume = 0.0;
  Vec3 first = Vec3::Zero(), mean = Vec3::Zero();
  for (const auto& t : region.triangles) {
    const Vec3 a = region.vertices[t[0]] - o, b = region.vertices[t[1]] - o, c = region.vertices[t[2]] - o;
    const double w = a.dot(b.cross(c)) / 6.0;
    volume += w;
    first += w * (a + b + c) / 4.0;
  }
  for (const auto& p : region.vertices) mean += p;
  mean /= static_cast<double>(region.vertices.size());
  const Vec3 centroid = volume > 0.0 ? Vec3(o + first / volume) : mean;
  std::vector<Vec3> candidates{centroid, mean};
  for (const auto& p : region.vertices) candidates.push_back(0.5 * (centroid + p));
  for (const auto& t : region.triangles)
    candidates.push_back(0.5 * centroid + (region.vertices[t[0]] + region.vertices[t[1]] + region.vertices[t[2]]) / 6.0);
  constexpr std::size_t kCandidates = 256;  // bounds the cost on dense voids: candidates x faces
  if (candidates.size() > kCandidates) candidates.resize(kCandidates);
  const VoidSurface sm = surface_of(region);
  const CGAL::Side_of_triangle_mesh<VoidSurface, VoidKernel> side(sm);
  VoidCage best;
  best.void_index = v;
  best.clearance = -1.0;
  for (const Vec3& p : candidates) {
    if (!p.allFinite() || side(VoidPoint(p.x(), p.y(), p.z())) != CGAL::ON_BOUNDED_SIDE) continue;
    const double clearance = void_clearance(region, p);
    if (clearance > best.clearance) {
      best.clearance = clearance;
      best.point = p;
    }
  }
  if (!(best.clearance > 0.0)) {  // no candidate strictly inside: no room for a finger
    best.clearance = 0.0;
    best.point = region.vertices.front();
  }
  return best;
}

}  // namespace caging
