#include "geometry/planar_patches.h"

#include "caging/geometry/triangulation_depths.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Projection_traits_xz_3.h>
#include <CGAL/Projection_traits_yz_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <array>
#include <map>
#include <queue>
#include <stdexcept>
#include <vector>

namespace caging::internal {
// Named, not anonymous: the geometry folder is one unity translation unit
// (holes.cpp has its own Cdt and K).
namespace planar_patch_detail {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Point = K::Point_3;
using VertexIndex = ExactMesh::Vertex_index;
using FaceIndex = ExactMesh::Face_index;
using Triangle = std::array<VertexIndex, 3>;

// A patch: its faces, its boundary edges (as directed in the mesh) and the
// normal of its plane (of its first face, outward as the mesh is oriented).
struct Patch {
  std::vector<FaceIndex> faces;
  std::vector<std::pair<VertexIndex, VertexIndex>> boundary;
  K::Vector_3 normal;
};

std::array<VertexIndex, 3> corners(const ExactMesh& m, FaceIndex f) {
  const auto h = m.halfedge(f);
  return {m.source(h), m.target(h), m.target(m.next(h))};
}

// Faces of one plane continuing each other across an edge: coplanar, and
// the two far vertices on opposite sides of the shared edge.
bool flat_across(const ExactMesh& m, ExactMesh::Halfedge_index h) {
  const Point& p = m.point(m.source(h));
  const Point& q = m.point(m.target(h));
  const Point& r = m.point(m.target(m.next(h)));
  const auto o = m.opposite(h);
  const Point& s = m.point(m.target(m.next(o)));
  return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::NEGATIVE;
}

std::vector<Patch> planar_patches(const ExactMesh& m) {
  std::map<FaceIndex, bool> seen;
  std::vector<Patch> out;
  for (const FaceIndex start : m.faces()) {
    if (seen[start]) continue;
    Patch patch;
    const auto c = corners(m, start);
    patch.normal = CGAL::cross_product(m.point(c[1]) - m.point(c[0]), m.point(c[2]) - m.point(c[0]));
    std::queue<FaceIndex> queue;
    queue.push(start);
    seen[start] = true;
    while (!queue.empty()) {
      const FaceIndex f = queue.front();
      queue.pop();
      patch.faces.push_back(f);
      for (const auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) {
        const FaceIndex g = m.face(m.opposite(h));
        if (g != ExactMesh::null_face() && flat_across(m, h)) {
          if (!seen[g]) seen[g] = true, queue.push(g);
        } else {
          patch.boundary.emplace_back(m.source(h), m.target(h));
        }
      }
    }
    out.push_back(std::move(patch));
  }
  return out;
}

template <typename Gt>
struct Cdt {
  struct FaceInfo {
    int depth = -1;  // constrained edges crossed from the infinite face
  };
  using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexIndex, Gt>;
  using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Gt>;
  using Fb = CGAL::Constrained_triangulation_face_base_2<Gt, Fbi>;
  using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
  using type =
      CGAL::Constrained_Delaunay_triangulation_2<Gt, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>;
};

bool point_less(const Point& a, const Point& b) { return CGAL::compare_xyz(a, b) == CGAL::SMALLER; }

// The patch's constrained Delaunay triangulation, its vertices and
// constraints inserted in sorted order; empty when it does not give as many
// triangles as the patch had (then it is kept as it was).
template <typename Gt>
std::vector<Triangle> triangulated(const ExactMesh& m, const Patch& patch) {
  using T = typename Cdt<Gt>::type;
  std::vector<VertexIndex> vertices;
  for (const FaceIndex f : patch.faces)
    for (const VertexIndex v : corners(m, f)) vertices.push_back(v);
  auto by_point = [&](VertexIndex a, VertexIndex b) { return point_less(m.point(a), m.point(b)); };
  std::sort(vertices.begin(), vertices.end(), by_point);
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  T cdt;
  std::map<VertexIndex, typename T::Vertex_handle> handle;
  for (const VertexIndex v : vertices) {
    const auto h = cdt.insert(m.point(v));
    h->info() = v;
    handle[v] = h;
  }
  if (static_cast<std::size_t>(cdt.number_of_vertices()) != vertices.size()) return {};
  std::vector<std::pair<VertexIndex, VertexIndex>> edges;
  for (auto [a, b] : patch.boundary) edges.emplace_back(std::min(a, b, by_point), std::max(a, b, by_point));
  std::sort(edges.begin(), edges.end(), [&](const auto& x, const auto& y) {
    if (x.first != y.first) return by_point(x.first, y.first);
    return by_point(x.second, y.second);
  });
  try {
    for (const auto& [a, b] : edges) cdt.insert_constraint(handle[a], handle[b]);
  } catch (const std::exception&) {
    return {};  // boundary edges that cross in projection
  }
  if (static_cast<std::size_t>(cdt.number_of_vertices()) != vertices.size()) return {};
  mark_triangulation_depths(cdt);
  std::vector<Triangle> out;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().depth % 2 != 1) continue;
    Triangle t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    const auto n = CGAL::cross_product(m.point(t[1]) - m.point(t[0]), m.point(t[2]) - m.point(t[0]));
    if (CGAL::is_negative(n * patch.normal)) std::swap(t[1], t[2]);
    out.push_back(t);
  }
  if (out.size() != patch.faces.size()) return {};
  return out;
}

std::vector<Triangle> triangulated_along_normal(const ExactMesh& m, const Patch& patch) {
  // Drop the normal's largest coordinate: the projection keeps the patch flat and simple.
  const auto ax = CGAL::abs(patch.normal.x()), ay = CGAL::abs(patch.normal.y()), az = CGAL::abs(patch.normal.z());
  if (ax >= ay && ax >= az) return triangulated<CGAL::Projection_traits_yz_3<K>>(m, patch);
  if (ay >= az) return triangulated<CGAL::Projection_traits_xz_3<K>>(m, patch);
  return triangulated<CGAL::Projection_traits_xy_3<K>>(m, patch);
}

}  // namespace planar_patch_detail

int retriangulate_planar_patches(ExactMesh& mesh) {
  using namespace planar_patch_detail;
  if (!CGAL::is_triangle_mesh(mesh) || !CGAL::is_closed(mesh)) return 0;
  std::vector<Triangle> triangles;
  int changed = 0;
  for (const Patch& patch : planar_patches(mesh)) {
    std::vector<Triangle> t = patch.faces.size() > 1 ? triangulated_along_normal(mesh, patch) : std::vector<Triangle>{};
    if (t.empty())
      for (const FaceIndex f : patch.faces) t.push_back(corners(mesh, f));
    else
      ++changed;
    triangles.insert(triangles.end(), t.begin(), t.end());
  }
  // The mesh rebuilt in a canonical order: vertices by their points, each
  // triangle from its least vertex, triangles by their vertices.
  std::vector<VertexIndex> order(mesh.vertices().begin(), mesh.vertices().end());
  std::sort(order.begin(), order.end(),
            [&](VertexIndex a, VertexIndex b) { return point_less(mesh.point(a), mesh.point(b)); });
  std::map<VertexIndex, std::size_t> rank;
  for (std::size_t i = 0; i < order.size(); ++i) rank[order[i]] = i;
  std::vector<std::array<std::size_t, 3>> ranked;
  for (const auto& t : triangles) {
    std::array<std::size_t, 3> r{rank[t[0]], rank[t[1]], rank[t[2]]};
    std::rotate(r.begin(), std::min_element(r.begin(), r.end()), r.end());
    ranked.push_back(r);
  }
  std::sort(ranked.begin(), ranked.end());
  ExactMesh rebuilt;
  std::vector<VertexIndex> added;
  for (const VertexIndex v : order) added.push_back(rebuilt.add_vertex(mesh.point(v)));
  for (const auto& r : ranked)
    if (rebuilt.add_face(added[r[0]], added[r[1]], added[r[2]]) == ExactMesh::null_face()) return 0;
  if (!CGAL::is_closed(rebuilt)) return 0;
  mesh = std::move(rebuilt);
  return changed;
}

}  // namespace caging::internal
