// Conservative bounds of a dense or defective 3D scan (issue 16, thesis
// chapter V): an alpha wrap outside; inside, an alpha wrap of the eroded
// inside voxels (few triangles, close to the surface), or the voxel union
// itself where that wrap cannot be verified; both bounds verified exactly.
// Private helpers are prefixed scan_ (unity build with the other bounds files).
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/alpha_wrap_3.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "caging/bounds/scan_bounds.h"
#include "caging/decomposition/workspace.h"
#include "caging/geometry/loaders.h"
#include "caging/support/error.h"
#include "caging/support/progress.h"

namespace caging {
namespace {


using ScanK = CGAL::Exact_predicates_inexact_constructions_kernel;
using ScanPoint = ScanK::Point_3;
using ScanTriangle = ScanK::Triangle_3;
using ScanSurface = CGAL::Surface_mesh<ScanPoint>;
namespace PMP = CGAL::Polygon_mesh_processing;

ScanPoint scan_point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

std::string scan_plural(std::size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

TriangleMesh scan_from_surface(const ScanSurface& sm) {
  TriangleMesh out;
  std::map<ScanSurface::Vertex_index, int> index;
  for (auto v : sm.vertices()) {
    index[v] = static_cast<int>(out.vertices.size());
    const ScanPoint& p = sm.point(v);
    out.vertices.emplace_back(p.x(), p.y(), p.z());
  }
  for (auto f : sm.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[static_cast<std::size_t>(k++ % 3)] = index[v];
    out.triangles.push_back(t);
  }
  return out;
}

ScanSurface scan_to_surface(const TriangleMesh& mesh) {
  ScanSurface sm;
  std::vector<ScanSurface::Vertex_index> vs;
  for (const auto& v : mesh.vertices) vs.push_back(sm.add_vertex(scan_point(v)));
  for (const auto& t : mesh.triangles) sm.add_face(vs[t[0]], vs[t[1]], vs[t[2]]);
  return sm;
}

// The soup made a closed, outward-oriented surface S (may still self-intersect).
TriangleMesh scan_close_surface(const TriangleMesh& soup, const std::string& source, std::vector<std::string>& repairs) {
  if (soup.triangles.empty()) throw_input_error(source, "repair: no faces");
  std::vector<ScanPoint> points;
  for (const auto& v : soup.vertices) {
    if (!v.allFinite()) throw_input_error(source, "repair: a vertex coordinate is not a finite number");
    points.push_back(scan_point(v));
  }
  std::vector<std::vector<std::size_t>> polygons;
  for (std::size_t t = 0; t < soup.triangles.size(); ++t) {
    std::vector<std::size_t> p;
    for (int v : soup.triangles[t]) {
      if (v < 0 || static_cast<std::size_t>(v) >= soup.vertices.size())
        throw_input_error(source, "repair: triangle " + std::to_string(t) + " has vertex index " + std::to_string(v) +
                                      " out of range");
      p.push_back(static_cast<std::size_t>(v));
    }
    polygons.push_back(std::move(p));
  }
  // The faces in a canonical order (each from its least vertex, orientation
  // kept; then sorted): what follows depends on the set of faces only.
  for (auto& p : polygons) std::rotate(p.begin(), std::min_element(p.begin(), p.end()), p.end());
  std::sort(polygons.begin(), polygons.end());
  const std::size_t before = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.empty()) throw_input_error(source, "repair: every face is degenerate (zero area)");
  if (polygons.size() != before)
    repairs.push_back(scan_plural(before - polygons.size(), "duplicate or degenerate face") + " removed");
  const auto unoriented = polygons;
  if (!PMP::orient_polygon_soup(points, polygons)) repairs.push_back("non-manifold edges or vertices split");
  std::size_t flipped = 0;
  for (std::size_t f = 0; f < polygons.size(); ++f) flipped += polygons[f] != unoriented[f];
  if (flipped > 0) repairs.push_back(scan_plural(flipped, "face") + " flipped to a consistent orientation");
  ScanSurface sm;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, sm);
  std::vector<ScanSurface::Halfedge_index> holes;
  PMP::extract_boundary_cycles(sm, std::back_inserter(holes));
  for (auto h : holes) PMP::triangulate_hole(sm, h, CGAL::Emptyset_iterator());
  if (!holes.empty()) repairs.push_back(scan_plural(holes.size(), "hole") + " closed");
  if (!CGAL::is_closed(sm)) throw_input_error(source, "repair: the holes of the surface could not be closed");
  PMP::orient(sm, CGAL::parameters::outward_orientation(true));
  if (PMP::does_self_intersect(sm)) repairs.push_back("self-intersections kept (inside: winding number >= 1)");
  return scan_from_surface(sm);
}

// Generalized winding number of p (Van Oosterom-Strackee solid angles).
double scan_winding_number(const TriangleMesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p, c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * M_PI);
}

// An integer winding number (p off a closed surface); throws when it is not.
int scan_integer_winding(const TriangleMesh& mesh, const Vec3& p) {
  const double w = scan_winding_number(mesh, p);
  const double r = std::round(w);
  if (std::abs(w - r) > 0.25) throw std::runtime_error("scan_bounds: winding number " + std::to_string(w) + " not an integer");
  return static_cast<int>(r);
}

// The grid of the inner bound: voxel (i, j, k) is [lo + i h, lo + (i + 1) h].
struct ScanGrid {
  Vec3 lo;
  double h = 0.0;
  std::array<int, 3> n{};
  [[nodiscard]] double corner(int axis, int i) const { return lo[axis] + i * h; }
  [[nodiscard]] std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(i) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n[2]) + static_cast<std::size_t>(k);
  }
  [[nodiscard]] std::size_t size() const {
    return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) * static_cast<std::size_t>(n[2]);
  }
  [[nodiscard]] Vec3 centre(int i, int j, int k) const {
    return {corner(0, i) + 0.5 * h, corner(1, j) + 0.5 * h, corner(2, k) + 0.5 * h};
  }
};

// Marks every voxel whose closed box meets a triangle (exact test).
void scan_block_triangles(const TriangleMesh& mesh, const ScanGrid& g, std::vector<char>& blocked) {
  for (const auto& t : mesh.triangles) {
    std::array<int, 3> a{}, b{};
    for (int ax = 0; ax < 3; ++ax) {
      double mn = mesh.vertices[t[0]][ax], mx = mn;
      for (int k = 1; k < 3; ++k) mn = std::min(mn, mesh.vertices[t[k]][ax]), mx = std::max(mx, mesh.vertices[t[k]][ax]);
      a[ax] = std::max(0, static_cast<int>(std::floor((mn - g.lo[ax]) / g.h)) - 1);
      b[ax] = std::min(g.n[ax] - 1, static_cast<int>(std::floor((mx - g.lo[ax]) / g.h)) + 1);
    }
    const ScanTriangle tri(scan_point(mesh.vertices[t[0]]), scan_point(mesh.vertices[t[1]]),
                           scan_point(mesh.vertices[t[2]]));
    for (int i = a[0]; i <= b[0]; ++i)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int k = a[2]; k <= b[2]; ++k) {
          const std::size_t id = g.index(i, j, k);
          if (blocked[id]) continue;
          const ScanK::Iso_cuboid_3 box(g.corner(0, i), g.corner(1, j), g.corner(2, k), g.corner(0, i + 1),
                                        g.corner(1, j + 1), g.corner(2, k + 1));
          if (CGAL::do_intersect(tri, box)) blocked[id] = 1;
        }
  }
}

// Inside voxels: free of every surface, inside each (one winding number per
// 6-connected set of free voxels: constant there as no surface crosses it).
std::vector<char> scan_inside_voxels(const std::vector<const TriangleMesh*>& surfaces, const ScanGrid& g) {
  std::vector<char> blocked(g.size(), 0);
  for (const TriangleMesh* s : surfaces) scan_block_triangles(*s, g, blocked);
  std::vector<char> inside(g.size(), 0), seen(g.size(), 0);
  std::vector<std::array<int, 3>> component;
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j)
      for (int k = 0; k < g.n[2]; ++k) {
        if (blocked[g.index(i, j, k)] || seen[g.index(i, j, k)]) continue;
        component.assign(1, {i, j, k});
        seen[g.index(i, j, k)] = 1;
        bool border = false;
        for (std::size_t q = 0; q < component.size(); ++q) {
          const auto c = component[q];
          for (int ax = 0; ax < 3; ++ax)
            for (int d : {-1, 1}) {
              auto m = c;
              m[ax] += d;
              if (m[ax] < 0 || m[ax] >= g.n[ax]) {
                border = true;
                continue;
              }
              const std::size_t id = g.index(m[0], m[1], m[2]);
              if (blocked[id] || seen[id]) continue;
              seen[id] = 1;
              component.push_back(m);
            }
        }
        if (border) continue;
        const Vec3 p = g.centre(i, j, k);
        if (std::any_of(surfaces.begin(), surfaces.end(),
                        [&](const TriangleMesh* s) { return scan_integer_winding(*s, p) < 1; }))
          continue;
        for (const auto& c : component) inside[g.index(c[0], c[1], c[2])] = 1;
      }
  return inside;
}

// Per 2x2x2 occupancy pattern: is the voxel surface a manifold at the shared
// corner (both the filled and the empty voxels face-connected in the block)?
std::array<char, 256> scan_manifold_patterns() {
  auto connected = [](int m) {
    if (m == 0) return true;
    int reached = m & -m, grew = 1;
    while (grew) {
      grew = 0;
      for (int b = 0; b < 8; ++b)
        if (reached >> b & 1)
          for (int bit : {1, 2, 4})
            if ((m >> (b ^ bit) & 1) && !(reached >> (b ^ bit) & 1)) reached |= 1 << (b ^ bit), grew = 1;
    }
    return reached == m;
  };
  std::array<char, 256> ok{};
  for (int m = 0; m < 256; ++m) ok[static_cast<std::size_t>(m)] = connected(m) && connected(~m & 255);
  return ok;
}

// Removes voxels until the union is a manifold at every corner (removal only
// shrinks the inner bound: safe). Returns the number removed.
int scan_make_manifold(std::vector<char>& in, const ScanGrid& g) {
  static const std::array<char, 256> ok = scan_manifold_patterns();
  auto filled = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < g.n[0] && j < g.n[1] && k < g.n[2] && in[g.index(i, j, k)];
  };
  int removed = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (int i = 1; i < g.n[0]; ++i)
      for (int j = 1; j < g.n[1]; ++j)
        for (int k = 1; k < g.n[2]; ++k) {
          int mask = 0;
          for (int b = 0; b < 8; ++b)
            if (filled(i - 1 + (b & 1), j - 1 + (b >> 1 & 1), k - 1 + (b >> 2 & 1))) mask |= 1 << b;
          if (ok[static_cast<std::size_t>(mask)]) continue;
          // The filled voxel of the block with the fewest filled face neighbours goes.
          int best = -1, best_neighbours = 7;
          for (int b = 0; b < 8; ++b) {
            if (!(mask >> b & 1)) continue;
            const int x = i - 1 + (b & 1), y = j - 1 + (b >> 1 & 1), z = k - 1 + (b >> 2 & 1);
            const int nb = filled(x - 1, y, z) + filled(x + 1, y, z) + filled(x, y - 1, z) + filled(x, y + 1, z) +
                           filled(x, y, z - 1) + filled(x, y, z + 1);
            if (nb < best_neighbours) best = b, best_neighbours = nb;
          }
          in[g.index(i - 1 + (best & 1), j - 1 + (best >> 1 & 1), k - 1 + (best >> 2 & 1))] = 0;
          ++removed;
          changed = true;
        }
  }
  return removed;
}

struct ScanFaceInfo {
  int nesting = -1;
};
using ScanK2Vb = CGAL::Triangulation_vertex_base_2<ScanK>;
using ScanK2Fb = CGAL::Constrained_triangulation_face_base_2<
    ScanK, CGAL::Triangulation_face_base_with_info_2<ScanFaceInfo, ScanK>>;
using ScanCdt = CGAL::Constrained_Delaunay_triangulation_2<ScanK, CGAL::Triangulation_data_structure_2<ScanK2Vb, ScanK2Fb>>;

// Nesting levels of the faces of a CDT from its constrained edges (odd: inside).
void scan_mark_nesting(ScanCdt& cdt) {
  std::deque<ScanCdt::Edge> border;
  auto flood = [&](ScanCdt::Face_handle start, int level) {
    std::deque<ScanCdt::Face_handle> queue{start};
    while (!queue.empty()) {
      auto f = queue.front();
      queue.pop_front();
      if (f->info().nesting != -1) continue;
      f->info().nesting = level;
      for (int e = 0; e < 3; ++e) {
        auto n = f->neighbor(e);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(ScanCdt::Edge(f, e))) border.emplace_back(f, e);
        else queue.push_back(n);
      }
    }
  };
  flood(cdt.infinite_face(), 0);
  while (!border.empty()) {
    auto e = border.front();
    border.pop_front();
    auto n = e.first->neighbor(e.second);
    if (n->info().nesting == -1) flood(n, e.first->info().nesting + 1);
  }
}

// Calls face(voxel, axis, side) for each face of a member voxel that no
// member shares (side -1 or 1 along the axis), in grid order.
template <class Face>
void scan_for_each_boundary_face(const std::vector<char>& in, const ScanGrid& g, Face&& face) {
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j)
      for (int k = 0; k < g.n[2]; ++k) {
        if (!in[g.index(i, j, k)]) continue;
        const std::array<int, 3> c{i, j, k};
        for (int ax = 0; ax < 3; ++ax)
          for (int d : {-1, 1}) {
            auto m = c;
            m[static_cast<std::size_t>(ax)] += d;
            if (m[ax] >= 0 && m[ax] < g.n[ax] && in[g.index(m[0], m[1], m[2])]) continue;
            face(c, ax, d);
          }
      }
}

// The union of the voxels as a closed mesh: the faces of each plane merged
// into polygons, triangulated keeping every grid point of their boundaries
// (so neighbouring planes share edges exactly: no T-junctions).
TriangleMesh scan_voxel_mesh(const std::vector<char>& in, const ScanGrid& g) {
  // (axis, sign, layer) -> squares (u, v); (u, v) = the next two axes in cyclic order.
  std::map<std::array<int, 3>, std::set<std::pair<int, int>>> planes;
  scan_for_each_boundary_face(in, g, [&](const std::array<int, 3>& c, int ax, int d) {
    planes[{ax, d, c[ax] + (d > 0 ? 1 : 0)}].insert({c[(ax + 1) % 3], c[(ax + 2) % 3]});
  });
  TriangleMesh out;
  std::unordered_map<long long, int> vertex_of;
  auto vertex = [&](int ax, int layer, int u, int v) {
    std::array<int, 3> c{};
    c[static_cast<std::size_t>(ax)] = layer, c[static_cast<std::size_t>((ax + 1) % 3)] = u,
    c[static_cast<std::size_t>((ax + 2) % 3)] = v;
    const long long key = (static_cast<long long>(c[0]) * (g.n[1] + 1) + c[1]) * (g.n[2] + 1) + c[2];
    auto [it, fresh] = vertex_of.emplace(key, static_cast<int>(out.vertices.size()));
    if (fresh) out.vertices.emplace_back(g.corner(0, c[0]), g.corner(1, c[1]), g.corner(2, c[2]));
    return it->second;
  };
  for (const auto& [key, squares] : planes) {
    ScanCdt cdt;
    for (const auto& [u, v] : squares) {
      const std::array<std::array<int, 4>, 4> edges{{{u, v, u + 1, v}, {u + 1, v, u + 1, v + 1},
                                                     {u + 1, v + 1, u, v + 1}, {u, v + 1, u, v}}};
      const std::array<std::pair<int, int>, 4> across{{{u, v - 1}, {u + 1, v}, {u, v + 1}, {u - 1, v}}};
      for (int e = 0; e < 4; ++e)
        if (!squares.count(across[static_cast<std::size_t>(e)])) {
          const auto& s = edges[static_cast<std::size_t>(e)];
          cdt.insert_constraint(ScanK::Point_2(s[0], s[1]), ScanK::Point_2(s[2], s[3]));
        }
    }
    scan_mark_nesting(cdt);
    for (auto f : cdt.finite_face_handles()) {
      if (f->info().nesting % 2 != 1) continue;
      std::array<int, 3> t{};
      for (int q = 0; q < 3; ++q) {
        const auto& p = f->vertex(q)->point();
        t[static_cast<std::size_t>(q)] = vertex(key[0], key[2], static_cast<int>(std::lround(p.x())),
                                                static_cast<int>(std::lround(p.y())));
      }
      if (key[1] < 0) std::swap(t[1], t[2]);
      out.triangles.push_back(t);
    }
  }
  return out;
}

// P+ holds every vertex of the surface strictly inside and meets none of its
// triangles (exact predicates): the surface is in P+'s interior.
void scan_verify_outer(const TriangleMesh& surface, const TriangleMesh& outer) {
  const ScanSurface sm = scan_to_surface(outer);
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<ScanSurface>;
  CGAL::AABB_tree<CGAL::AABB_traits<ScanK, Primitive>> tree(faces(sm).first, faces(sm).second, sm);
  tree.accelerate_distance_queries();
  const CGAL::Side_of_triangle_mesh<ScanSurface, ScanK> side(sm);
  for (const auto& v : surface.vertices)
    if (side(scan_point(v)) != CGAL::ON_BOUNDED_SIDE)
      throw std::runtime_error("scan_bounds: the alpha wrap does not hold an input vertex");
  for (const auto& t : surface.triangles)
    if (tree.do_intersect(ScanTriangle(scan_point(surface.vertices[t[0]]), scan_point(surface.vertices[t[1]]),
                                       scan_point(surface.vertices[t[2]]))))
      throw std::runtime_error("scan_bounds: the alpha wrap meets an input triangle");
}

// CGAL's alpha wrap of a triangle soup: watertight, manifold, outside it.
TriangleMesh scan_wrap(const std::vector<ScanPoint>& points, const std::vector<std::array<std::size_t, 3>>& faces,
                       double alpha, double offset) {
  ScanSurface wrap;
  CGAL::alpha_wrap_3(points, faces, alpha, offset, wrap);
  return scan_from_surface(wrap);
}

// A grid of edge h over the box [lo, hi], off round coordinates (so that
// voxel faces of axis-aligned inputs do not come nearly coplanar with the
// input's or the wrap's: TetGen dislikes it), with two voxels to spare.
ScanGrid scan_grid_over(const Vec3& lo, const Vec3& hi, double h) {
  ScanGrid g;
  g.h = h;
  g.lo = lo - h * Vec3(2.3183, 2.2718, 2.1414);
  for (int ax = 0; ax < 3; ++ax) g.n[static_cast<std::size_t>(ax)] = static_cast<int>(std::ceil((hi[ax] - lo[ax]) / h)) + 4;
  return g;
}

// Removes every voxel of `in` closer than `clearance` to a voxel not in it:
// the boxes left are at least `clearance` from the surface (which lies in
// voxels not in the set). Only the non-members with a member as a face
// neighbour need looking at: the box gap grows with each index offset.
void scan_erode(std::vector<char>& in, const ScanGrid& g, double clearance) {
  const int reach = static_cast<int>(std::ceil(clearance / g.h)) + 1;
  std::vector<std::array<int, 3>> near;
  for (int a = -reach; a <= reach; ++a)
    for (int b = -reach; b <= reach; ++b)
      for (int c = -reach; c <= reach; ++c) {
        double gap2 = 0.0;
        for (int d : {a, b, c}) gap2 += std::pow(std::max(std::abs(d) - 1, 0) * g.h, 2);
        if (gap2 < clearance * clearance) near.push_back({a, b, c});
      }
  auto member = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < g.n[0] && j < g.n[1] && k < g.n[2] && in[g.index(i, j, k)];
  };
  std::vector<char> out = in;
  for (int i = 0; i < g.n[0]; ++i)
    for (int j = 0; j < g.n[1]; ++j)
      for (int k = 0; k < g.n[2]; ++k) {
        if (in[g.index(i, j, k)]) continue;
        if (!(member(i - 1, j, k) || member(i + 1, j, k) || member(i, j - 1, k) || member(i, j + 1, k) ||
              member(i, j, k - 1) || member(i, j, k + 1)))
          continue;
        for (const auto& d : near)
          if (member(i + d[0], j + d[1], k + d[2])) out[g.index(i + d[0], j + d[1], k + d[2])] = 0;
      }
  in = std::move(out);
}

// The boundary squares of a voxel set, two triangles each, as a soup in grid
// order (deterministic; orientation does not matter to the wrap).
void scan_voxel_soup(const std::vector<char>& in, const ScanGrid& g, std::vector<ScanPoint>& points,
                     std::vector<std::array<std::size_t, 3>>& faces) {
  std::unordered_map<long long, std::size_t> vertex_of;
  auto vertex = [&](int i, int j, int k) {
    const long long key = (static_cast<long long>(i) * (g.n[1] + 1) + j) * (g.n[2] + 1) + k;
    auto [it, fresh] = vertex_of.emplace(key, points.size());
    if (fresh) points.emplace_back(g.corner(0, i), g.corner(1, j), g.corner(2, k));
    return it->second;
  };
  scan_for_each_boundary_face(in, g, [&](const std::array<int, 3>& c, int ax, int d) {
    // The square's corners: the face's layer along ax, both steps along the other two axes.
    std::array<std::size_t, 4> q{};
    for (int s = 0; s < 4; ++s) {
      auto p = c;
      p[static_cast<std::size_t>(ax)] += d > 0 ? 1 : 0;
      p[static_cast<std::size_t>((ax + 1) % 3)] += (s == 1 || s == 2) ? 1 : 0;
      p[static_cast<std::size_t>((ax + 2) % 3)] += s >= 2 ? 1 : 0;
      q[static_cast<std::size_t>(s)] = vertex(p[0], p[1], p[2]);
    }
    faces.push_back({q[0], q[1], q[2]});
    faces.push_back({q[0], q[2], q[3]});
  });
}

// The triangles of `inner` that meet a triangle of the surface (exact predicates).
std::vector<std::size_t> scan_triangles_meeting(const TriangleMesh& inner, const TriangleMesh& surface) {
  std::vector<ScanTriangle> triangles;
  for (const auto& t : surface.triangles)
    triangles.emplace_back(scan_point(surface.vertices[t[0]]), scan_point(surface.vertices[t[1]]),
                           scan_point(surface.vertices[t[2]]));
  using Primitive = CGAL::AABB_triangle_primitive<ScanK, std::vector<ScanTriangle>::const_iterator>;
  CGAL::AABB_tree<CGAL::AABB_traits<ScanK, Primitive>> tree(triangles.cbegin(), triangles.cend());
  std::vector<std::size_t> meeting;
  for (std::size_t f = 0; f < inner.triangles.size(); ++f) {
    const auto& t = inner.triangles[f];
    if (tree.do_intersect(ScanTriangle(scan_point(inner.vertices[t[0]]), scan_point(inner.vertices[t[1]]),
                                       scan_point(inner.vertices[t[2]]))))
      meeting.push_back(f);
  }
  return meeting;
}

// One vertex of each connected component of a mesh (smallest index first).
std::vector<int> scan_component_vertices(const TriangleMesh& mesh) {
  std::vector<int> parent(mesh.vertices.size());
  for (std::size_t v = 0; v < parent.size(); ++v) parent[v] = static_cast<int>(v);
  auto root = [&](int v) {
    while (parent[static_cast<std::size_t>(v)] != v) v = parent[static_cast<std::size_t>(v)] = parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(v)])];
    return v;
  };
  for (const auto& t : mesh.triangles)
    for (int k = 1; k < 3; ++k) {
      const int a = root(t[0]), b = root(t[static_cast<std::size_t>(k)]);
      parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> first;
  for (std::size_t v = 0; v < parent.size(); ++v)
    if (root(static_cast<int>(v)) == static_cast<int>(v)) first.push_back(static_cast<int>(v));
  return first;
}

// The inner bound as a wrap of the eroded inside (voxels of edge h whose boxes
// lie inside S at `clearance` or more from it, wrapped at an offset below the
// clearance). Verified exactly: no wrap triangle meets S, and each connected
// component of the wrap (which then lies in one region of space minus S,
// where the winding number is constant) has winding number >= 1 at a
// vertex. Where the wrap meets S (it bridged a concavity narrower than
// alpha), the voxels near the meeting triangles go and it is wrapped again,
// at most five times. Empty when no voxel is left or no wrap verifies.
TriangleMesh scan_eroded_wrap(const TriangleMesh& surface, double alpha, double offset, double h, double clearance) {
  Vec3 lo = surface.vertices.front(), hi = lo;
  for (const auto& v : surface.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const ScanGrid g = scan_grid_over(lo, hi, h);
  std::vector<char> in = scan_inside_voxels({&surface}, g);
  scan_erode(in, g, clearance);
  for (int attempt = 0; attempt < 5; ++attempt) {
    std::vector<ScanPoint> points;
    std::vector<std::array<std::size_t, 3>> faces;
    scan_voxel_soup(in, g, points, faces);
    if (faces.empty()) return {};
    TriangleMesh wrap = scan_wrap(points, faces, alpha, offset);
    const std::vector<std::size_t> meeting = scan_triangles_meeting(wrap, surface);
    if (meeting.empty()) {
      for (int v : scan_component_vertices(wrap))
        if (scan_integer_winding(surface, wrap.vertices[static_cast<std::size_t>(v)]) < 1) return {};
      return wrap;
    }
    // The voxels near a meeting triangle's box go: a quarter of alpha at
    // first, twice as far each time.
    const double reach = std::ldexp(alpha / 4.0, attempt);
    for (std::size_t f : meeting) {
      Vec3 a = wrap.vertices[static_cast<std::size_t>(wrap.triangles[f][0])], b = a;
      for (int v : wrap.triangles[f])
        a = a.cwiseMin(wrap.vertices[static_cast<std::size_t>(v)]), b = b.cwiseMax(wrap.vertices[static_cast<std::size_t>(v)]);
      std::array<int, 3> from{}, to{};
      for (int ax = 0; ax < 3; ++ax) {
        from[static_cast<std::size_t>(ax)] = std::max(0, static_cast<int>(std::floor((a[ax] - reach - g.lo[ax]) / h)));
        to[static_cast<std::size_t>(ax)] =
            std::min(g.n[ax] - 1, static_cast<int>(std::floor((b[ax] + reach - g.lo[ax]) / h)));
      }
      for (int i = from[0]; i <= to[0]; ++i)
        for (int j = from[1]; j <= to[1]; ++j)
          for (int k = from[2]; k <= to[2]; ++k) in[g.index(i, j, k)] = 0;
    }
  }
  return {};
}

// Largest distance from a vertex of `from` to the surface `to`.
double scan_max_distance(const std::vector<Vec3>& from, const TriangleMesh& to) {
  std::vector<ScanTriangle> triangles;
  for (const auto& t : to.triangles)
    triangles.emplace_back(scan_point(to.vertices[t[0]]), scan_point(to.vertices[t[1]]), scan_point(to.vertices[t[2]]));
  using Primitive = CGAL::AABB_triangle_primitive<ScanK, std::vector<ScanTriangle>::const_iterator>;
  CGAL::AABB_tree<CGAL::AABB_traits<ScanK, Primitive>> tree(triangles.cbegin(), triangles.cend());
  tree.accelerate_distance_queries();
  double d = 0.0;
  for (const auto& v : from) d = std::max(d, std::sqrt(tree.squared_distance(scan_point(v))));
  return d;
}

Object scan_object(TriangleMesh mesh, const std::string& source, const std::string& what) {
  Object o;
  o.dimension = 3;
  o.source = source + " (" + what + ")";
  o.mesh = std::move(mesh);
  try {
    validate_mesh(o);
  } catch (const InputError& e) {
    throw std::runtime_error(std::string("scan_bounds: the ") + what + " is not a valid mesh: " + e.what());
  }
  o.notes.clear();
  return o;
}

// The voxel edge of the eroded inside at wrap size alpha: an eighth of
// alpha, coarser where the object's box would need over 1.5e7 voxels.
double scan_eroded_voxel(const TriangleMesh& surface, double alpha) {
  Vec3 lo = surface.vertices.front(), hi = lo;
  for (const auto& v : surface.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec3 extent = (hi - lo).cwiseMax(Vec3::Constant(1e-12 * (hi - lo).norm()));
  return std::max(alpha / 8.0, std::cbrt(extent.prod() / 1.5e7));
}

// `inner` made the inner bound if it is a valid mesh strictly inside P+
// without contact (exact); the problem otherwise.
std::optional<std::string> scan_set_inner(ScanBounds& b, TriangleMesh inner, const std::string& source,
                                          const std::string& what) {
  try {
    b.bounds.inner = scan_object(std::move(inner), source, "inner bound: " + what);
  } catch (const std::runtime_error& e) {
    return std::string(e.what());
  }
  if (auto problem = mesh_containment_problem(b.bounds.inner.mesh, b.bounds.outer.mesh)) return problem;
  if (auto problem = mesh_contact_problem(b.bounds.inner.mesh, b.bounds.outer.mesh)) return problem;
  b.inner_construction = what;
  return std::nullopt;
}

// The outer bound at one resolution, verified (the inner one still empty).
ScanBounds scan_outer_at(const TriangleMesh& surface, const std::string& source, double alpha, double offset,
                         double h) {
  ScanBounds out;
  out.alpha = alpha, out.offset = offset, out.voxel = h;
  std::vector<ScanPoint> points;
  for (const auto& v : surface.vertices) points.push_back(scan_point(v));
  std::vector<std::array<std::size_t, 3>> faces;
  for (const auto& t : surface.triangles)
    faces.push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2])});
  const TriangleMesh outer = scan_wrap(points, faces, alpha, offset);
  scan_verify_outer(surface, outer);
  out.bounds.outer = scan_object(outer, source, "outer bound: alpha wrap");
  return out;
}

// The inner bound of `out` (its outer one made), verified; empty (no
// triangles) when no voxel fits. The wrap of the eroded inside when asked
// for and verified, else the voxel union of edge out.voxel.
void scan_inner_at(ScanBounds& out, const TriangleMesh& surface, const std::string& source, ScanInner inner_kind) {
  const double alpha = out.alpha, offset = out.offset, h = out.voxel;
  const TriangleMesh& outer = out.bounds.outer.mesh;
  if (inner_kind == ScanInner::kErodedWrap) {
    // The wrap's offset (alpha / 8) stays below the clearance (two voxels, >= alpha / 4).
    const double fine = scan_eroded_voxel(surface, alpha), clearance = 2.0 * fine;
    TriangleMesh wrapped = scan_eroded_wrap(surface, alpha, offset, fine, clearance);
    if (!wrapped.triangles.empty() &&
        !scan_set_inner(out, std::move(wrapped), source, "alpha wrap of the eroded inside")) {
      out.voxel = fine, out.clearance = clearance;
      return;
    }
    out.bounds.inner = Object{};
  }

  const ScanGrid g = [&] {
    Vec3 lo = outer.vertices.front(), hi = lo;
    for (const auto& v : outer.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    return scan_grid_over(lo, hi, h);
  }();
  if (static_cast<double>(g.n[0]) * g.n[1] * g.n[2] > 3e7)
    throw_input_error(source, "repair: voxel size " + std::to_string(h) + " is too fine for the object (over 3e7 voxels)");
  std::vector<char> in = scan_inside_voxels({&surface, &outer}, g);
  scan_make_manifold(in, g);
  TriangleMesh inner = scan_voxel_mesh(in, g);
  if (inner.triangles.empty()) return;
  // Every inner vertex (a voxel corner, off the surface) inside the surface.
  for (const auto& v : inner.vertices)
    if (scan_integer_winding(surface, v) < 1) throw std::runtime_error("scan_bounds: an inner vertex is outside the input");
  if (auto problem = scan_set_inner(out, std::move(inner), source, "voxels"))
    throw std::runtime_error("scan_bounds: " + *problem);
}

}  // namespace

ScanBounds scan_bounds(const TriangleMesh& soup, const std::string& source, const ScanBoundsOptions& options) {
  if (options.max_cells <= 0)
    throw_input_error(source, "--max-cells: must be a whole number > 0, got " + std::to_string(options.max_cells));
  if (!std::isfinite(options.tolerance) || options.tolerance < 0.0)
    throw_input_error(source, "--tolerance: must be a finite number > 0, got " + std::to_string(options.tolerance));
  std::vector<std::string> repairs;
  const TriangleMesh surface = [&] {
    const ProgressStage progress("repair: closing the surface");
    return scan_close_surface(soup, source, repairs);
  }();
  Vec3 lo = surface.vertices.front(), hi = lo;
  for (const auto& v : surface.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double diag = (hi - lo).norm();
  const bool fixed = options.tolerance > 0.0;
  double alpha = fixed ? options.tolerance : diag / 40.0;
  double h = fixed ? alpha / 2.0 : alpha;
  // Small inputs need no more than about ten cells per triangle.
  const int budget = std::min(options.max_cells, std::max(300, 10 * static_cast<int>(std::min<std::size_t>(
                                                                          soup.triangles.size(), 1u << 20))));
  DecompositionOptions decomposition;
  decomposition.box_half_width = options.box_half_width;
  for (int attempt = 0; attempt < 12; ++attempt) {
    const std::string at = " (attempt " + std::to_string(attempt + 1) + ", alpha " + std::to_string(alpha) + ")";
    ScanBounds b = [&] {
      const ProgressStage progress("repair: outer bound, alpha wrap" + at);
      return scan_outer_at(surface, source, alpha, alpha / 8.0, h);
    }();
    // The wrapped inner bound has about as many triangles as the outer one:
    // too many already, a coarser resolution before building it.
    const double outer_estimate = 4.0 * static_cast<double>(b.bounds.outer.mesh.triangles.size());
    if (options.inner == ScanInner::kErodedWrap && !fixed && outer_estimate > 1.3 * budget) {
      const double factor = std::max(1.1, std::sqrt(outer_estimate / (0.9 * budget)));
      alpha *= factor;
      h *= factor;
      continue;
    }
    {
      const ProgressStage progress("repair: inner bound" + at);
      scan_inner_at(b, surface, source, options.inner);
    }
    if (b.bounds.inner.mesh.triangles.empty()) {  // no voxel fits: a finer grid
      if (fixed || h < alpha / 16.0)
        throw_input_error(source, "repair: no voxel of size " + std::to_string(h) +
                                      " fits inside the object (it is thinner than the resolution; a smaller "
                                      "--tolerance may help)");
      h /= 2.0;
      continue;
    }
    // About two cells per triangle of the bounds: decompose only near the budget.
    const double estimate =
        2.0 * static_cast<double>(b.bounds.inner.mesh.triangles.size() + b.bounds.outer.mesh.triangles.size());
    if (estimate > 1.3 * budget && !fixed) {
      const double factor = std::max(1.1, std::sqrt(estimate / (0.9 * budget)));
      alpha *= factor;
      h *= factor;
      continue;
    }
    try {
      const ProgressStage progress("repair: counting the cells between the bounds" + at);
      b.cells = static_cast<int>(make_workspace<3>(b.bounds, decomposition).decomposition.coarse.cells.size());
    } catch (const std::runtime_error&) {
      // TetGen refused this pair (nearly degenerate contacts): the next resolution.
      if (fixed) throw;
      alpha *= 1.1;
      h *= 1.1;
      continue;
    }
    if (b.cells <= (fixed ? options.max_cells : budget)) {
      b.repairs = repairs;
      b.outer_distance = scan_max_distance(b.bounds.outer.mesh.vertices, surface);
      b.inner_distance = scan_max_distance(soup.vertices, b.bounds.inner.mesh);
      return b;
    }
    if (fixed)
      throw_input_error(source, "--tolerance " + std::to_string(options.tolerance) + ": the bounds need " +
                                    std::to_string(b.cells) + " cells, more than --max-cells " +
                                    std::to_string(options.max_cells) + " (raise one of them)");
    // The surfaces' triangles, and so the cells, scale as 1 / size^2.
    const double factor = std::max(1.15, 1.05 * std::sqrt(static_cast<double>(b.cells) / budget));
    alpha *= factor;
    h *= factor;
  }
  throw_input_error(source, "repair: no resolution gives at most --max-cells " + std::to_string(options.max_cells) +
                                " cells (raise it)");
}

}  // namespace caging
