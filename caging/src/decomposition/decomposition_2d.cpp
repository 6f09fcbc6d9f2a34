// Constrained triangulation of the box minus the object's polygons (CGAL),
// domain marking by nesting level, then the shared convex merging.
#include <algorithm>
#include <map>
#include <set>
#include <stdexcept>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "caging/decomposition/decomposition.h"

namespace caging {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
struct FaceInfo {
  int nesting = -1;
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<FaceInfo, Kernel>;
using Fb = CGAL::Constrained_triangulation_face_base_2<Kernel, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Tds, CGAL::Exact_predicates_tag>;

// Flood fill: crossing a constrained edge increases the nesting level. Level 0
// is outside the box, 1 the free space, 2 inside an object polygon.
void mark_nesting(Cdt& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::vector<Cdt::Face_handle> frontier{cdt.infinite_face()};
  int level = 0;
  while (!frontier.empty()) {
    std::vector<Cdt::Face_handle> next;
    std::vector<Cdt::Face_handle> stack;
    for (auto start : frontier) {
      if (start->info().nesting != -1) continue;
      start->info().nesting = level;
      stack.push_back(start);
      while (!stack.empty()) {
        auto f = stack.back();
        stack.pop_back();
        for (int i = 0; i < 3; ++i) {
          auto g = f->neighbor(i);
          if (g->info().nesting != -1) continue;
          if (cdt.is_constrained(Cdt::Edge(f, i))) {
            next.push_back(g);
          } else {
            g->info().nesting = level;
            stack.push_back(g);
          }
        }
      }
    }
    frontier = std::move(next);
    ++level;
  }
}

// Shape bounds: the same triangulation with the constraints' provenance kept
// (CDT+), so that crossing an edge tells which boundaries are crossed.
using CdtPlus = CGAL::Constrained_triangulation_plus_2<Cdt>;

// Inserts the points in order, each vertex's info its index; their handles.
template <typename Triangulation>
std::vector<typename Triangulation::Vertex_handle> insert_points(Triangulation& cdt, const std::vector<Vec2>& points) {
  std::vector<typename Triangulation::Vertex_handle> handles;
  handles.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto vh = cdt.insert(Kernel::Point_2(points[i].x(), points[i].y()));
    vh->info() = static_cast<int>(i);
    handles.push_back(vh);
  }
  return handles;
}

// Region bits of a face: inside the box, inside the inner bound, inside the outer bound.
constexpr int kInBox = 1, kInInner = 2, kInOuter = 4;

}  // namespace

Decomposition<2> decompose_2d_bounded(const std::vector<std::vector<Vec2>>& inner,
                                      const std::vector<std::vector<Vec2>>& outer,
                                      const DecompositionOptions& options) {
  const double h = options.box_half_width;
  if (!(h >= 3.0)) throw std::invalid_argument("decompose_2d_bounded: box half-width must be at least 3");
  // Points: box, inner, then outer, equal coordinates shared (P- and P+ may
  // share vertices; with P- = P+ the points are those of decompose_2d).
  std::vector<Vec2> points{{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  std::map<std::pair<double, double>, int> index_of;
  for (int i = 0; i < 4; ++i) index_of[{points[i].x(), points[i].y()}] = i;
  auto add = [&](const Vec2& p) {
    const auto [it, inserted] = index_of.try_emplace({p.x(), p.y()}, static_cast<int>(points.size()));
    if (inserted) points.push_back(p);
    return it->second;
  };
  std::vector<std::vector<int>> rings;
  std::vector<int> ring_bit;
  for (const auto& polygon : inner) {
    rings.emplace_back();
    for (const auto& p : polygon) rings.back().push_back(add(p));
    ring_bit.push_back(kInInner);
  }
  for (const auto& polygon : outer) {
    rings.emplace_back();
    for (const auto& p : polygon) rings.back().push_back(add(p));
    ring_bit.push_back(kInOuter);
  }

  CdtPlus cdt;
  const std::vector<CdtPlus::Vertex_handle> handles = insert_points(cdt, points);
  std::map<CdtPlus::Constraint_id, int> bit_of;
  for (int i = 0; i < 4; ++i) bit_of[cdt.insert_constraint(handles[i], handles[(i + 1) % 4])] = kInBox;
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto& ring = rings[r];
    for (std::size_t i = 0; i < ring.size(); ++i)
      bit_of[cdt.insert_constraint(handles[ring[i]], handles[ring[(i + 1) % ring.size()]])] = ring_bit[r];
  }
  // Nested bounds meet without crossing, so no vertex is added; rounding in
  // the normalization may still make them cross by a hair. Such intersection
  // vertices are kept (numbered after the input, by coordinates).
  if (cdt.number_of_vertices() != points.size()) {
    std::set<CdtPlus::Vertex_handle> known(handles.begin(), handles.end());
    std::vector<std::pair<std::pair<double, double>, CdtPlus::Vertex_handle>> added;
    for (auto v = cdt.finite_vertices_begin(); v != cdt.finite_vertices_end(); ++v)
      if (!known.count(v)) added.push_back({{v->point().x(), v->point().y()}, v});
    std::sort(added.begin(), added.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto& [xy, v] : added) {
      v->info() = static_cast<int>(points.size());
      points.emplace_back(xy.first, xy.second);
    }
  }
  // Bits toggled by crossing each constrained edge (XOR over the constraints covering it).
  std::map<std::pair<int, int>, int> crossing;
  for (auto sc = cdt.subconstraints_begin(); sc != cdt.subconstraints_end(); ++sc) {
    int a = sc->first.first->info(), b = sc->first.second->info();
    if (a > b) std::swap(a, b);
    int bits = 0;
    for (auto& context : *sc->second) bits ^= bit_of.at(context.id());
    crossing[{a, b}] ^= bits;
  }
  auto crossed = [&](CdtPlus::Face_handle f, int i) {
    int a = f->vertex(CdtPlus::cw(i))->info(), b = f->vertex(CdtPlus::ccw(i))->info();
    if (a > b) std::swap(a, b);
    const auto it = crossing.find({a, b});
    return it == crossing.end() ? 0 : it->second;
  };
  // Flood fill of the region bits from the infinite face (outside everything).
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::vector<CdtPlus::Face_handle> stack{cdt.infinite_face()};
  cdt.infinite_face()->info().nesting = 0;
  while (!stack.empty()) {
    auto f = stack.back();
    stack.pop_back();
    for (int i = 0; i < 3; ++i) {
      auto g = f->neighbor(i);
      const int expected = f->info().nesting ^ (cdt.is_constrained(CdtPlus::Edge(f, i)) ? crossed(f, i) : 0);
      if (g->info().nesting == -1) {
        g->info().nesting = expected;
        stack.push_back(g);
      } else if (g->info().nesting != expected && !cdt.is_infinite(g) && !cdt.is_infinite(f)) {
        throw std::runtime_error("decompose_2d_bounded: inconsistent region marking (invalid bounds)");
      }
    }
  }

  struct Triangle {
    std::array<int, 3> t;
    char in_outer;
  };
  std::vector<Triangle> free;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    const int bits = f->info().nesting;
    if (!(bits & kInBox) || (bits & kInInner)) continue;
    std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    free.push_back({t, static_cast<char>((bits & kInOuter) ? 1 : 0)});
  }
  std::sort(free.begin(), free.end(), [](const Triangle& a, const Triangle& b) { return a.t < b.t; });
  std::vector<std::array<int, 3>> triangles;
  Decomposition<2> d;
  for (const auto& tr : free) {
    triangles.push_back(tr.t);
    d.fine_in_outer.push_back(tr.in_outer);
  }
  d.box_half_width = h;
  d.fine = simplicial_complex<2>(points, triangles);
  finish_decomposition<2>(d, options.merge_cells);
  return d;
}

Decomposition<2> decompose_2d(const std::vector<std::vector<Vec2>>& polygons, const DecompositionOptions& options) {
  const double h = options.box_half_width;
  if (!(h >= 3.0)) throw std::invalid_argument("decompose_2d: box half-width must be at least 3");
  std::vector<Vec2> points{{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (const auto& polygon : polygons) points.insert(points.end(), polygon.begin(), polygon.end());

  Cdt cdt;
  const std::vector<Cdt::Vertex_handle> handles = insert_points(cdt, points);
  for (int i = 0; i < 4; ++i) cdt.insert_constraint(handles[i], handles[(i + 1) % 4]);
  std::size_t base = 4;
  for (const auto& polygon : polygons) {
    const std::size_t m = polygon.size();
    for (std::size_t i = 0; i < m; ++i) cdt.insert_constraint(handles[base + i], handles[base + (i + 1) % m]);
    base += m;
  }
  if (cdt.number_of_vertices() != points.size())
    throw std::runtime_error("decompose_2d: the triangulation merged or added vertices (invalid polygons)");
  mark_nesting(cdt);

  // Free triangles (nesting 1) and object triangles (nesting 2), each in a
  // deterministic order (sorted vertex triples).
  std::vector<std::array<int, 3>> triangles, inside;
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
    if (f->info().nesting != 1 && f->info().nesting != 2) continue;
    std::array<int, 3> t{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    // Rotate so the smallest index comes first, keeping orientation.
    while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    (f->info().nesting == 1 ? triangles : inside).push_back(t);
  }
  std::sort(triangles.begin(), triangles.end());
  std::sort(inside.begin(), inside.end());

  Decomposition<2> d;
  d.box_half_width = h;
  d.fine = simplicial_complex<2>(points, triangles);
  finish_decomposition<2>(d, options.merge_cells);
  std::vector<int> piece_of;
  d.object_pieces = merge_convex_cells<2>(simplicial_complex<2>(points, inside), piece_of);
  return d;
}

}  // namespace caging
