// Constrained triangulation of the box minus the object's polygons (CGAL),
// domain marking by nesting level, then the shared convex merging.
#include <algorithm>
#include <map>
#include <stdexcept>

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "caging/decomposition.h"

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

}  // namespace

Decomposition<2> decompose_2d(const std::vector<std::vector<Vec2>>& polygons, const DecompositionOptions& options) {
  const double h = options.box_half_width;
  if (!(h >= 3.0)) throw std::invalid_argument("decompose_2d: box half-width must be at least 3");
  std::vector<Vec2> points{{-h, -h}, {h, -h}, {h, h}, {-h, h}};
  for (const auto& polygon : polygons) points.insert(points.end(), polygon.begin(), polygon.end());

  Cdt cdt;
  std::vector<Cdt::Vertex_handle> handles;
  handles.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    auto vh = cdt.insert(Kernel::Point_2(points[i].x(), points[i].y()));
    vh->info() = static_cast<int>(i);
    handles.push_back(vh);
  }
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
