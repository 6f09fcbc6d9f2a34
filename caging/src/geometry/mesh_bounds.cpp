// 3D shape bounds (chapter V): the exact nesting test of two closed meshes,
// and the hulls and unions that build polyhedral bounds. Exact constructions
// (CGAL Epeck): the inner surface is split where it meets the outer one
// (corefinement), and every piece is classified exactly by its centroid.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/intersection.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>
#include <CGAL/intersections.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <optional>
#include <array>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <tuple>

#include <Eigen/Geometry>

#include "caging/support/error.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/geometry/mesh_booleans.h"
#include "caging/support/run_in_child.h"
#include "geometry/planar_patches.h"
#include "support/raw_bytes.h"

namespace caging {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Epeck = CGAL::Exact_predicates_exact_constructions_kernel;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using EMesh = CGAL::Surface_mesh<Epeck::Point_3>;
using IMesh = CGAL::Surface_mesh<Epick::Point_3>;

std::string point_text(double x, double y, double z) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "(%.17g, %.17g, %.17g)", x, y, z);
  return buf;
}

EMesh to_exact(const TriangleMesh& mesh) {
  EMesh m;
  std::vector<EMesh::Vertex_index> v;
  v.reserve(mesh.vertices.size());
  for (const auto& p : mesh.vertices) v.push_back(m.add_vertex(Epeck::Point_3(p.x(), p.y(), p.z())));
  for (const auto& t : mesh.triangles)
    if (m.add_face(v[t[0]], v[t[1]], v[t[2]]) == EMesh::null_face())
      throw std::runtime_error("mesh bounds: a mesh is not edge-manifold");
  return m;
}

template <class Mesh>
TriangleMesh to_doubles(const Mesh& m) {
  TriangleMesh out;
  std::map<typename Mesh::Vertex_index, int> id;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    id[v] = static_cast<int>(out.vertices.size());
    out.vertices.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z()));
  }
  for (auto f : m.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k == 3) throw std::runtime_error("mesh bounds: a face is not a triangle");
      t[k++] = id.at(v);
    }
    if (k != 3) throw std::runtime_error("mesh bounds: a face is not a triangle");
    out.triangles.push_back(t);
  }
  return out;
}

// Vertices sorted by coordinates, each triangle rotated to start at its least
// vertex, triangles sorted: convex_hull_3 copies its result into the mesh in
// an order that depends on memory addresses, and outputs must not.
TriangleMesh canonical(const TriangleMesh& m) {
  std::vector<int> order(m.vertices.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  auto key = [&](int i) { return std::array<double, 3>{m.vertices[i].x(), m.vertices[i].y(), m.vertices[i].z()}; };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> rank(order.size());
  TriangleMesh out;
  for (std::size_t k = 0; k < order.size(); ++k) {
    rank[order[k]] = static_cast<int>(k);
    out.vertices.push_back(m.vertices[order[k]]);
  }
  for (const auto& t : m.triangles) {
    std::array<int, 3> r{rank[t[0]], rank[t[1]], rank[t[2]]};
    while (r[0] > r[1] || r[0] > r[2]) r = {r[1], r[2], r[0]};
    out.triangles.push_back(r);
  }
  std::sort(out.triangles.begin(), out.triangles.end());
  return out;
}

}  // namespace

std::optional<std::string> mesh_containment_problem(const TriangleMesh& inner, const TriangleMesh& outer,
                                                    const std::string& inner_name, const std::string& outer_name) {
  EMesh out = to_exact(outer);
  EMesh in = to_exact(inner);
  {
    const CGAL::Side_of_triangle_mesh<EMesh, Epeck> side(out);
    for (std::size_t i = 0; i < inner.vertices.size(); ++i) {
      const auto& p = inner.vertices[i];
      if (side(Epeck::Point_3(p.x(), p.y(), p.z())) == CGAL::ON_UNBOUNDED_SIDE)
        return "vertex " + std::to_string(i) + " " + point_text(p.x(), p.y(), p.z()) + " of the " + inner_name +
               " lies outside the " + outer_name;
    }
  }
  // Every inner vertex is in the closed outer region: when the surfaces do not
  // meet, the inner surface (so the inner region: validated meshes have no
  // cavities) is inside it.
  if (!PMP::do_intersect(in, out)) return std::nullopt;
  // Split both surfaces along their intersection; between the cuts each piece
  // of the inner surface is wholly inside, on or outside the outer surface.
  PMP::corefine(in, out);
  const CGAL::Side_of_triangle_mesh<EMesh, Epeck> side(out);
  for (auto f : in.faces()) {
    std::vector<Epeck::Point_3> corners;
    for (auto v : CGAL::vertices_around_face(in.halfedge(f), in)) corners.push_back(in.point(v));
    if (corners.size() < 3) continue;
    const Epeck::Point_3 c = CGAL::centroid(corners[0], corners[1], corners[2]);
    if (side(c) != CGAL::ON_UNBOUNDED_SIDE) continue;
    // Name the input triangle that contains the escaping piece.
    std::size_t which = inner.triangles.size();
    for (std::size_t t = 0; t < inner.triangles.size() && which == inner.triangles.size(); ++t) {
      const auto& a = inner.vertices[inner.triangles[t][0]];
      const auto& b = inner.vertices[inner.triangles[t][1]];
      const auto& d = inner.vertices[inner.triangles[t][2]];
      const Epeck::Triangle_3 tri(Epeck::Point_3(a.x(), a.y(), a.z()), Epeck::Point_3(b.x(), b.y(), b.z()),
                                  Epeck::Point_3(d.x(), d.y(), d.z()));
      if (tri.has_on(c)) which = t;
    }
    const std::string where = point_text(CGAL::to_double(c.x()), CGAL::to_double(c.y()), CGAL::to_double(c.z()));
    if (which == inner.triangles.size()) return "the " + inner_name + " leaves the " + outer_name + " at " + where;
    return "triangle " + std::to_string(which) + " of the " + inner_name + " leaves the " + outer_name + " at " +
           where;
  }
  return std::nullopt;
}

std::optional<std::string> mesh_contact_problem(const TriangleMesh& inner, const TriangleMesh& outer,
                                                const std::string& inner_name, const std::string& outer_name) {
  using P3 = Epeck::Point_3;
  if (inner.vertices == outer.vertices && inner.triangles == outer.triangles) return std::nullopt;
  {
    const EMesh in = to_exact(inner), out = to_exact(outer);
    if (!PMP::do_intersect(in, out)) return std::nullopt;
  }
  auto corners = [](const TriangleMesh& m, const std::array<int, 3>& t) {
    std::array<P3, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = P3(m.vertices[t[k]].x(), m.vertices[t[k]].y(), m.vertices[t[k]].z());
    return c;
  };
  auto bbox = [](const TriangleMesh& m, const std::array<int, 3>& t) {
    Eigen::AlignedBox3d b;
    for (int k : t) b.extend(m.vertices[k]);
    return b;
  };
  std::vector<Eigen::AlignedBox3d> outer_boxes;
  outer_boxes.reserve(outer.triangles.size());
  for (const auto& t : outer.triangles) outer_boxes.push_back(bbox(outer, t));
  for (std::size_t i = 0; i < inner.triangles.size(); ++i) {
    const Eigen::AlignedBox3d bi = bbox(inner, inner.triangles[i]);
    const auto a = corners(inner, inner.triangles[i]);
    for (std::size_t j = 0; j < outer.triangles.size(); ++j) {
      if (!bi.intersects(outer_boxes[j])) continue;
      const auto b = corners(outer, outer.triangles[j]);
      std::vector<P3> shared;
      for (const auto& p : a)
        if (std::find(b.begin(), b.end(), p) != b.end()) shared.push_back(p);
      if (shared.size() == 3) continue;  // identical triangles
      const Epeck::Triangle_3 ta(a[0], a[1], a[2]), tb(b[0], b[1], b[2]);
      const auto meet = CGAL::intersection(ta, tb);
      if (!meet) continue;
      // Allowed: the triangles meet exactly in a shared vertex or a shared edge.
      auto is_shared = [&](const P3& p) { return std::find(shared.begin(), shared.end(), p) != shared.end(); };
      std::optional<P3> where;
      if (const P3* p = boost::get<P3>(&*meet)) {
        if (!is_shared(*p)) where = *p;
      } else if (const auto* s = boost::get<Epeck::Segment_3>(&*meet)) {
        if (!is_shared(s->source()) || !is_shared(s->target())) where = CGAL::midpoint(s->source(), s->target());
      } else if (const auto* t = boost::get<Epeck::Triangle_3>(&*meet)) {
        where = CGAL::centroid(t->vertex(0), t->vertex(1), t->vertex(2));
      } else if (const auto* poly = boost::get<std::vector<P3>>(&*meet)) {
        where = CGAL::centroid(poly->at(0), poly->at(1), poly->at(2));
      }
      if (!where) continue;
      return "triangle " + std::to_string(i) + " of the " + inner_name + " meets triangle " + std::to_string(j) +
             " of the " + outer_name + " at " +
             point_text(CGAL::to_double(where->x()), CGAL::to_double(where->y()), CGAL::to_double(where->z())) +
             " (the bounds may touch only in shared vertices, shared edges and identical triangles)";
    }
  }
  return std::nullopt;
}

namespace internal {

TriangleMesh convex_hull_mesh(const std::vector<Vec3>& points, const std::string& what) {
  std::vector<Epick::Point_3> p;
  p.reserve(points.size());
  for (const auto& v : points) p.emplace_back(v.x(), v.y(), v.z());
  if (p.size() < 4) throw InputError(what + ": fewer than 4 points, no convex hull with volume");
  // Coplanar input gives a flat, open hull: refused below.
  IMesh m;
  CGAL::convex_hull_3(p.begin(), p.end(), m);
  if (m.number_of_faces() < 4 || !CGAL::is_closed(m)) throw InputError(what + ": the points are coplanar (no volume)");
  return canonical(to_doubles(m));
}

namespace {

// The mesh in doubles as CGAL's, for the repairs below.
IMesh to_cgal(const TriangleMesh& mesh) {
  IMesh m;
  std::vector<IMesh::Vertex_index> v;
  for (const auto& x : mesh.vertices) v.push_back(m.add_vertex(Epick::Point_3(x.x(), x.y(), x.z())));
  for (const auto& t : mesh.triangles)
    if (m.add_face(v[t[0]], v[t[1]], v[t[2]]) == IMesh::null_face())
      throw std::runtime_error("union_of_meshes: the rounded union is not manifold");
  // remove_degenerate_faces asserts a valid halfedge structure (and without
  // assertions would corrupt one): a rounded union can have a vertex whose
  // faces form two fans (found by fuzz_mjcf: two crossing cylinders).
  if (!CGAL::is_valid_polygon_mesh(m)) throw std::runtime_error("union_of_meshes: the rounded union is not manifold");
  return m;
}

// The exact union in doubles. Rounding can flatten the thin triangles that
// corefinement makes where faces cross (a sphere's polytope through a box):
// those are collapsed (CGAL's remove_degenerate_faces), which keeps the
// surface closed, where dropping them would open it.
TriangleMesh rounded(const EMesh& exact) {
  TriangleMesh out = to_doubles(exact);
  auto flat = [&](const std::array<int, 3>& t) {
    const auto p = [&](int i) { return Epick::Point_3(out.vertices[i].x(), out.vertices[i].y(), out.vertices[i].z()); };
    return CGAL::collinear(p(t[0]), p(t[1]), p(t[2]));
  };
  if (std::none_of(out.triangles.begin(), out.triangles.end(), flat)) return canonical(out);
  IMesh m = to_cgal(out);
  PMP::remove_degenerate_faces(m);
  m.collect_garbage();
  if (!CGAL::is_closed(m)) throw std::runtime_error("union_of_meshes: the rounded union is not closed");
  return canonical(to_doubles(m));
}

// Pairwise, as a balanced tree: few and small intermediate unions, each
// retriangulated canonically (CGAL's corefinement triangulates split faces
// in an order that follows the heap's layout; the next union would meet
// those edges and make different vertices). Empty when
// one of them would not be manifold (two pieces that touch along an edge,
// which a third piece may cover: the order matters).
std::optional<EMesh> balanced_union(std::vector<EMesh> level) {
  while (level.size() > 1) {
    std::vector<EMesh> next;
    for (std::size_t i = 0; i + 1 < level.size(); i += 2) {
      EMesh out;
      if (!PMP::corefine_and_compute_union(level[i], level[i + 1], out)) return std::nullopt;
      (void)retriangulate_planar_patches(out);  // the next union's edges: the same whatever the heap's layout
      next.push_back(std::move(out));
    }
    if (level.size() % 2 == 1) next.push_back(std::move(level.back()));
    level = std::move(next);
  }
  return std::move(level.front());
}

// One piece at a time, each time the first remaining piece whose union with
// what has been united so far is manifold (the collision hulls of a model
// touch one another along edges that later pieces cover).
EMesh sequential_union(std::vector<EMesh> rest) {
  EMesh united = std::move(rest.front());
  rest.erase(rest.begin());
  while (!rest.empty()) {
    bool added = false;
    for (std::size_t i = 0; i < rest.size() && !added; ++i) {
      EMesh a = united, b = rest[i], out;
      if (PMP::corefine_and_compute_union(a, b, out)) {
        (void)retriangulate_planar_patches(out);
        united = std::move(out);
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
        added = true;
      }
    }
    if (!added) throw std::runtime_error("union_of_meshes: the union is not a manifold mesh");
  }
  return united;
}

}  // namespace

TriangleMesh close_rounded_mesh(const TriangleMesh& mesh, double tolerance) {
  // Near-duplicate vertices: a sweep along x, each merged into the first
  // vertex within the tolerance.
  const std::size_t n = mesh.vertices.size();
  std::vector<int> order(n), same(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i), same[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return std::tie(mesh.vertices[a].x(), a) < std::tie(mesh.vertices[b].x(), b);
  });
  for (std::size_t i = 0; i < n; ++i) {
    const int a = order[i];
    if (same[a] != a) continue;
    for (std::size_t j = i + 1; j < n && mesh.vertices[order[j]].x() - mesh.vertices[a].x() <= tolerance; ++j) {
      const int b = order[j];
      if (same[b] == b && (mesh.vertices[b] - mesh.vertices[a]).norm() <= tolerance) same[b] = a;
    }
  }
  // The triangles of the edges that collapsed go; the surface stays closed.
  TriangleMesh merged;
  merged.vertices = mesh.vertices;
  for (const auto& t : mesh.triangles) {
    const std::array<int, 3> u{same[t[0]], same[t[1]], same[t[2]]};
    if (u[0] != u[1] && u[1] != u[2] && u[0] != u[2]) merged.triangles.push_back(u);
  }
  IMesh m = to_cgal(merged);
  PMP::remove_degenerate_faces(m);
  m.collect_garbage();
  if (!CGAL::is_closed(m)) throw std::runtime_error("close_rounded_mesh: the mesh is not closed");
  return canonical(to_doubles(m));
}

TriangleMesh union_of_meshes(const std::vector<TriangleMesh>& meshes) {
  if (meshes.empty()) throw std::invalid_argument("union_of_meshes: no meshes");
  if (meshes.size() == 1) return meshes.front();
  // In a child process: CGAL 5.5's corefinement dereferences null in its
  // constrained triangulation on some degenerate contacts (a sphere's
  // polytope touching a box face, found by fuzz_mjcf), which must be a
  // failed union (std::runtime_error), not the end of the program.
  const std::string bytes = run_in_child(
      [&] {
        std::vector<EMesh> exact;
        for (const auto& m : meshes) {
          exact.push_back(to_exact(m));
          (void)retriangulate_planar_patches(exact.back());  // the union depends on the surfaces only
        }
        auto balanced = balanced_union(exact);
        const TriangleMesh u = rounded(balanced ? *balanced : sequential_union(std::move(exact)));
        std::string out;
        const std::size_t counts[2] = {u.vertices.size(), u.triangles.size()};
        internal::put_raw(out, counts, 2);
        internal::put_raw(out, u.vertices.data(), u.vertices.size());
        internal::put_raw(out, u.triangles.data(), u.triangles.size());
        return out;
      },
      "union_of_meshes: CGAL corefinement");
  constexpr const char* kWhat = "union_of_meshes";
  std::size_t at = 0, counts[2];
  internal::take_raw(bytes, at, counts, 2, kWhat);
  TriangleMesh u;
  u.vertices.resize(counts[0]);
  u.triangles.resize(counts[1]);
  internal::take_raw(bytes, at, u.vertices.data(), counts[0], kWhat);
  internal::take_raw(bytes, at, u.triangles.data(), counts[1], kWhat);
  if (at != bytes.size()) throw std::runtime_error("union_of_meshes: reply of the wrong size");
  return u;
}

}  // namespace internal
}  // namespace caging
