// Overlapping convex covers of the free workspace (thesis section 4.3): the
// cover of box minus a convex object by the outside half-spaces of its faces,
// and the generic construction of an overlapping complex from H-polytopes.
//
// Why full-dimensional overlaps suffice. The roadmap needs, for every path in
// the free configuration space inside an open sublevel set {delta < d}, a
// chain of cells whose consecutive members share a point of that sublevel set.
// Fingers move one at a time (a product cell changes in one factor); take a
// path that stays in the interior of the free space (possible with an
// arbitrarily small rise of delta) and crosses cell boundaries at points y
// lying on a single boundary hyperplane. When every interior free point lies
// in the interior of some cell, the cell the path enters contains y in its
// interior (y is on no other hyperplane), so it meets the cell being left in
// a full-dimensional set around y. Cells cut out by outside half-spaces have
// that property: a free interior point is strictly outside some face plane
// of each convex piece of the object.
#include "caging/decomposition/convex_cover.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>

#include "caging/support/disjoint_sets.h"
#include "caging/support/error.h"
#include "decomposition/exact_orientation.h"

namespace caging {
namespace {

constexpr double kVertexTolerance = 1e-9;  // normalized units (the box is [-h, h]^D, h >= 3)

template <int D>
using Point = Eigen::Matrix<double, D, 1>;

// Rows equal up to rounding are one row.
constexpr double kDuplicateRowTolerance = 1e-12;

// A row is a facet when the vertices on it span a (D-1)-dimensional face.
template <int D>
bool spans_facet(const std::vector<Point<D>>& on) {
  if (on.size() < static_cast<std::size_t>(D)) return false;
  if constexpr (D == 2) {
    return true;  // two distinct vertices (they are deduplicated)
  } else {
    std::size_t far = 0;
    for (std::size_t i = 1; i < on.size(); ++i)
      if ((on[i] - on[0]).norm() > (on[far] - on[0]).norm()) far = i;
    const Point<D> e = on[far] - on[0];
    for (const auto& v : on)
      if (e.cross(v - on[0]).norm() > kVertexTolerance) return true;
    return false;
  }
}

// The non-redundant rows of a polytope with the given vertices.
template <int D>
HalfSpaces<D> facet_rows(const HalfSpaces<D>& p, const std::vector<Point<D>>& vertices) {
  HalfSpaces<D> out;
  for (std::size_t k = 0; k < p.normals.size(); ++k) {
    std::vector<Point<D>> on;
    for (const auto& v : vertices)
      if (std::abs(p.normals[k].dot(v) - p.offsets[k]) <= kVertexTolerance) on.push_back(v);
    if (spans_facet<D>(on)) {
      out.normals.push_back(p.normals[k]);
      out.offsets.push_back(p.offsets[k]);
    }
  }
  return out;
}

// Full-dimensional: at least D + 1 facets and vertices that are not flat.
template <int D>
bool full_dimensional(const HalfSpaces<D>& facets, const std::vector<Point<D>>& vertices) {
  if (facets.normals.size() < static_cast<std::size_t>(D + 1) || vertices.size() < static_cast<std::size_t>(D + 1))
    return false;
  Point<D> c = Point<D>::Zero();
  for (const auto& v : vertices) c += v;
  c /= static_cast<double>(vertices.size());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(vertices.size()), D);
  for (std::size_t i = 0; i < vertices.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = (vertices[i] - c).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m);
  return svd.singularValues()(D - 1) > kVertexTolerance;
}

template <int D>
bool contains_all(const HalfSpaces<D>& p, const std::vector<Point<D>>& vertices) {
  for (const auto& v : vertices)
    for (std::size_t k = 0; k < p.normals.size(); ++k)
      if (p.normals[k].dot(v) > p.offsets[k] + kVertexTolerance) return false;
  return true;
}

template <int D>
HalfSpaces<D> cell_rows(const CellComplex<D>& cx, int cell) {
  return {cx.cells[cell].normals, cx.cells[cell].offsets};
}

template <int D>
std::vector<int> append_points(CellComplex<D>& cx, const std::vector<Point<D>>& v) {
  std::vector<int> ids;
  for (const auto& x : v) {
    ids.push_back(static_cast<int>(cx.points.size()));
    cx.points.push_back(x);
  }
  return ids;
}

// The bounding box of each cell's vertices (a quick test before the overlap).
template <int D>
void cell_bounds(const CellComplex<D>& cx, std::vector<Point<D>>& lo, std::vector<Point<D>>& hi) {
  lo.clear();
  hi.clear();
  for (const auto& cell : cx.cells) {
    Point<D> l = cx.points[cell.vertices[0]], h = l;
    for (int v : cell.vertices) {
      l = l.cwiseMin(cx.points[v]);
      h = h.cwiseMax(cx.points[v]);
    }
    lo.push_back(l);
    hi.push_back(h);
  }
}

// Cells a and b's intersection as an overlap facet, when it is full-dimensional.
template <int D>
void add_overlap(CellComplex<D>& cx, int a, int b, const std::vector<Point<D>>& lo, const std::vector<Point<D>>& hi) {
  if (((lo[a].array() > hi[b].array() + kVertexTolerance) || (lo[b].array() > hi[a].array() + kVertexTolerance)).any())
    return;
  const HalfSpaces<D> p = stacked(cell_rows(cx, a), cell_rows(cx, b), kDuplicateRowTolerance);
  const auto v = polytope_vertices<D>(p);
  const HalfSpaces<D> f = facet_rows<D>(p, v);
  if (!full_dimensional<D>(f, v)) return;
  typename CellComplex<D>::Facet facet;
  facet.cells = {a, b};
  facet.vertices = append_points(cx, v);
  facet.normals = f.normals;
  facet.offsets = f.offsets;
  cx.facets.push_back(std::move(facet));
}

}  // namespace

const char* to_string(SqueezeCells cells) {
  switch (cells) {
    case SqueezeCells::kAuto: return "auto";
    case SqueezeCells::kCover: return "cover";
    case SqueezeCells::kMerged: return "merged";
    case SqueezeCells::kTriangulation: return "triangulation";
  }
  return "?";
}

SqueezeCells parse_squeeze_cells(const std::string& name) {
  for (SqueezeCells c : {SqueezeCells::kAuto, SqueezeCells::kCover, SqueezeCells::kMerged, SqueezeCells::kTriangulation})
    if (name == to_string(c)) return c;
  throw InputError("decomposition \"" + name + "\": expected auto, cover, merged or triangulation");
}

template <int D>
std::vector<Point<D>> polytope_vertices(const HalfSpaces<D>& p, double tol) {
  const int m = static_cast<int>(p.normals.size());
  std::vector<Point<D>> out;
  auto try_rows = [&](const std::array<int, D>& rows) {
    Eigen::Matrix<double, D, D> a;
    Point<D> b;
    for (int k = 0; k < D; ++k) {
      a.row(k) = p.normals[rows[k]].transpose();
      b(k) = p.offsets[rows[k]];
    }
    if (std::abs(a.determinant()) < 1e-12) return;
    const Point<D> x = a.partialPivLu().solve(b);
    for (int j = 0; j < m; ++j)
      if (p.normals[j].dot(x) > p.offsets[j] + tol) return;
    for (const auto& v : out)
      if ((v - x).cwiseAbs().maxCoeff() <= tol) return;
    out.push_back(x);
  };
  if constexpr (D == 2) {
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) try_rows({i, j});
  } else {
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j)
        for (int k = j + 1; k < m; ++k) try_rows({i, j, k});
  }
  return out;
}

template <int D>
CellComplex<D> overlapping_complex(const std::vector<HalfSpaces<D>>& input, const std::vector<char>& keep_contained) {
  // Cells: vertices, facet rows; empty, flat and contained cells dropped.
  std::vector<HalfSpaces<D>> rows;
  std::vector<std::vector<Point<D>>> vertices;
  std::vector<char> pinned;
  for (std::size_t k = 0; k < input.size(); ++k) {
    const auto& c = input[k];
    const HalfSpaces<D> p = without_duplicate_rows(c, kDuplicateRowTolerance);
    auto v = polytope_vertices<D>(p);
    const HalfSpaces<D> f = facet_rows<D>(p, v);
    if (!full_dimensional<D>(f, v)) continue;
    rows.push_back(f);
    vertices.push_back(std::move(v));
    pinned.push_back(k < keep_contained.size() && keep_contained[k] != 0);
  }
  std::vector<char> keep(rows.size(), 1);
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < rows.size() && keep[a] && !pinned[a]; ++b) {
      if (a == b || !keep[b] || !contains_all(rows[b], vertices[a])) continue;
      // a lies in b: drop a, unless they are equal and a comes first.
      if (!contains_all(rows[a], vertices[b]) || b < a) keep[a] = 0;
    }

  CellComplex<D> cx;
  cx.overlapping = true;
  for (std::size_t a = 0; a < rows.size(); ++a) {
    if (!keep[a]) continue;
    typename CellComplex<D>::Cell cell;
    cell.vertices = append_points(cx, vertices[a]);
    cell.normals = rows[a].normals;
    cell.offsets = rows[a].offsets;
    cx.cells.push_back(std::move(cell));
  }
  std::vector<Point<D>> lo, hi;
  cell_bounds(cx, lo, hi);
  const int n = static_cast<int>(cx.cells.size());
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) add_overlap(cx, a, b, lo, hi);
  cx.index_facets();
  return cx;
}

template <int D>
CellComplex<D> with_overlaid_cells(const CellComplex<D>& partition, const std::vector<HalfSpaces<D>>& overlay) {
  if (partition.overlapping) throw std::invalid_argument("with_overlaid_cells: the complex must be a partition");
  CellComplex<D> cx = partition;
  cx.overlapping = true;
  const int base = static_cast<int>(partition.cells.size());
  for (const auto& c : overlay) {
    const HalfSpaces<D> p = without_duplicate_rows(c, kDuplicateRowTolerance);
    const auto v = polytope_vertices<D>(p);
    const HalfSpaces<D> f = facet_rows<D>(p, v);
    if (!full_dimensional<D>(f, v)) throw std::invalid_argument("with_overlaid_cells: an overlaid cell is not full-dimensional");
    typename CellComplex<D>::Cell cell;
    cell.vertices = append_points(cx, v);
    cell.normals = f.normals;
    cell.offsets = f.offsets;
    cx.cells.push_back(std::move(cell));
  }
  std::vector<Point<D>> lo, hi;
  cell_bounds(cx, lo, hi);
  const int n = static_cast<int>(cx.cells.size());
  for (int a = base; a < n; ++a)
    for (int b = 0; b < n; ++b)
      if (b < base || b > a) add_overlap(cx, a, b, lo, hi);
  cx.index_facets();
  return cx;
}

template <int D>
bool cells_intersect(const CellComplex<D>& cx, const std::vector<int>& cells) {
  std::vector<int> c = cells;
  std::sort(c.begin(), c.end());
  c.erase(std::unique(c.begin(), c.end()), c.end());
  if (c.size() <= static_cast<std::size_t>(D + 1)) {
    HalfSpaces<D> rows;
    for (int id : c) rows = stacked(rows, cell_rows(cx, id), kDuplicateRowTolerance);
    return !polytope_vertices<D>(rows).empty();
  }
  // Helly: every (D + 1)-subset must meet.
  std::vector<char> pick(c.size(), 0);
  std::fill(pick.end() - (D + 1), pick.end(), 1);
  do {
    std::vector<int> subset;
    for (std::size_t i = 0; i < c.size(); ++i)
      if (pick[i]) subset.push_back(c[i]);
    if (!cells_intersect(cx, subset)) return false;
  } while (std::next_permutation(pick.begin(), pick.end()));
  return true;
}

bool is_convex_object(const Object& object) {
  if (object.dimension == 2) {
    if (object.polygons.size() != 1) return false;
    const auto& poly = object.polygons[0];
    const internal::ExactPoints<2> exact(poly);
    const int m = static_cast<int>(poly.size());
    for (int i = 0; i < m; ++i)
      if (exact.orient({i, (i + 1) % m}, (i + 2) % m) < 0) return false;
    return m >= 3;
  }
  const auto& mesh = object.mesh;
  if (mesh.triangles.empty()) return false;
  const internal::ExactPoints<3> exact(mesh.vertices);
  std::map<std::pair<int, int>, int> edge_triangle;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t)
    for (int k = 0; k < 3; ++k) edge_triangle[{mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]}] = t;
  DisjointSets components(static_cast<int>(mesh.triangles.size()));
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const auto& tri = mesh.triangles[t];
    for (int k = 0; k < 3; ++k) {
      const auto twin = edge_triangle.find({tri[(k + 1) % 3], tri[k]});
      if (twin == edge_triangle.end()) return false;  // not closed
      const auto& other = mesh.triangles[twin->second];
      int d = -1;
      for (int v : other)
        if (v != tri[k] && v != tri[(k + 1) % 3]) d = v;
      if (d < 0 || exact.orient({tri[0], tri[1], tri[2]}, d) > 0) return false;  // reflex edge
      components.unite(t, twin->second);
    }
  }
  for (int t = 1; t < static_cast<int>(mesh.triangles.size()); ++t)
    if (components.find(t) != components.find(0)) return false;  // several components
  return true;
}

template <int D>
HalfSpaces<D> convex_object_planes(const Object& object, const Normalization<D>& normalization) {
  if (object.dimension != D || !is_convex_object(object))
    throw InputError(object.source + ": decomposition cover: the object is not one convex component "
                     "(use --decomposition merged or triangulation)");
  std::vector<Point<D>> points;
  std::vector<std::vector<std::array<int, D>>> groups;  // faces of each plane, as D spanning vertex ids
  if constexpr (D == 2) {
    const auto& poly = object.polygons[0];
    for (const auto& p : poly) points.push_back(normalization.to_normalized(p));
    const internal::ExactPoints<2> exact(poly);
    const int m = static_cast<int>(poly.size());
    // Start after a strict turn so that collinear runs are not split.
    int start = 0;
    while (exact.orient({(start + m - 1) % m, start}, (start + 1) % m) == 0) ++start;
    for (int k = 0; k < m; ++k) {
      const int i = (start + k) % m;
      if (k == 0 || exact.orient({(i + m - 1) % m, i}, (i + 1) % m) != 0) groups.emplace_back();
      groups.back().push_back({i, (i + 1) % m});
    }
  } else {
    const auto& mesh = object.mesh;
    for (const auto& p : mesh.vertices) points.push_back(normalization.to_normalized(p));
    const internal::ExactPoints<3> exact(mesh.vertices);
    std::map<std::pair<int, int>, int> edge_triangle;
    const int t_count = static_cast<int>(mesh.triangles.size());
    for (int t = 0; t < t_count; ++t)
      for (int k = 0; k < 3; ++k) edge_triangle[{mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]}] = t;
    DisjointSets coplanar(t_count);
    for (int t = 0; t < t_count; ++t) {
      const auto& tri = mesh.triangles[t];
      for (int k = 0; k < 3; ++k) {
        const int u = edge_triangle.at({tri[(k + 1) % 3], tri[k]});
        for (int v : mesh.triangles[u])
          if (v != tri[k] && v != tri[(k + 1) % 3] && exact.orient({tri[0], tri[1], tri[2]}, v) == 0)
            coplanar.unite(t, u);
      }
    }
    std::map<int, int> group_of_root;
    for (int t = 0; t < t_count; ++t) {
      const auto [it, fresh] = group_of_root.emplace(coplanar.find(t), static_cast<int>(groups.size()));
      if (fresh) groups.emplace_back();
      groups[it->second].push_back(mesh.triangles[t]);
    }
  }
  HalfSpaces<D> planes;
  for (const auto& g : groups) {
    // The normal of the largest face of the group (best conditioned).
    Point<D> best = Point<D>::Zero();
    for (const auto& f : g) {
      Point<D> n;
      if constexpr (D == 2) {
        const Point<D> d = points[f[1]] - points[f[0]];
        n = Point<D>(d[1], -d[0]);  // counter-clockwise polygon: outward is to the right
      } else {
        n = (points[f[1]] - points[f[0]]).cross(points[f[2]] - points[f[0]]);
      }
      if (n.norm() > best.norm()) best = n;
    }
    const Point<D> n = best.normalized();
    double offset = -std::numeric_limits<double>::infinity();
    for (const auto& p : points) offset = std::max(offset, n.dot(p));
    planes.normals.push_back(n);
    planes.offsets.push_back(offset);
  }
  return planes;
}

template <int D>
CellComplex<D> convex_object_cover(const HalfSpaces<D>& object_planes, double h) {
  std::vector<HalfSpaces<D>> cells;
  for (std::size_t f = 0; f < object_planes.normals.size(); ++f) {
    HalfSpaces<D> c = box_half_spaces<D>(h);
    c.normals.push_back(-object_planes.normals[f]);
    c.offsets.push_back(-object_planes.offsets[f]);
    cells.push_back(std::move(c));
  }
  return overlapping_complex<D>(cells);
}

template <int D>
CellComplex<D> pieces_cover(const CellComplex<D>& pieces, double h) {
  const HalfSpaces<D> box = box_half_spaces<D>(h);
  struct Partial {
    HalfSpaces<D> rows;
    std::vector<Point<D>> vertices;
  };
  std::vector<Partial> cells{{box, polytope_vertices<D>(box)}};
  for (const auto& piece : pieces.cells) {
    std::vector<Partial> next;
    for (const auto& c : cells)
      for (std::size_t k = 0; k < piece.normals.size(); ++k) {
        HalfSpaces<D> outside;
        outside.normals.push_back(-piece.normals[k]);
        outside.offsets.push_back(-piece.offsets[k]);
        HalfSpaces<D> p = stacked(c.rows, outside, kDuplicateRowTolerance);
        auto v = polytope_vertices<D>(p);
        HalfSpaces<D> f = facet_rows<D>(p, v);
        if (full_dimensional<D>(f, v)) next.push_back({std::move(f), std::move(v)});
      }
    // Drop cells contained in another (the union stays the same).
    std::vector<char> keep(next.size(), 1);
    for (std::size_t a = 0; a < next.size(); ++a)
      for (std::size_t b = 0; b < next.size() && keep[a]; ++b) {
        if (a == b || !keep[b] || !contains_all(next[b].rows, next[a].vertices)) continue;
        if (!contains_all(next[a].rows, next[b].vertices) || b < a) keep[a] = 0;
      }
    cells.clear();
    for (std::size_t a = 0; a < next.size(); ++a)
      if (keep[a]) cells.push_back(std::move(next[a]));
  }
  std::vector<HalfSpaces<D>> rows;
  for (auto& c : cells) rows.push_back(std::move(c.rows));
  return overlapping_complex<D>(rows);
}

template CellComplex<2> pieces_cover<2>(const CellComplex<2>&, double);
template CellComplex<3> pieces_cover<3>(const CellComplex<3>&, double);
template std::vector<Point<2>> polytope_vertices<2>(const HalfSpaces<2>&, double);
template std::vector<Point<3>> polytope_vertices<3>(const HalfSpaces<3>&, double);
template CellComplex<2> overlapping_complex<2>(const std::vector<HalfSpaces<2>>&, const std::vector<char>&);
template CellComplex<3> overlapping_complex<3>(const std::vector<HalfSpaces<3>>&, const std::vector<char>&);
template CellComplex<2> with_overlaid_cells<2>(const CellComplex<2>&, const std::vector<HalfSpaces<2>>&);
template CellComplex<3> with_overlaid_cells<3>(const CellComplex<3>&, const std::vector<HalfSpaces<3>>&);
template bool cells_intersect<2>(const CellComplex<2>&, const std::vector<int>&);
template bool cells_intersect<3>(const CellComplex<3>&, const std::vector<int>&);
template HalfSpaces<2> convex_object_planes<2>(const Object&, const Normalization<2>&);
template HalfSpaces<3> convex_object_planes<3>(const Object&, const Normalization<3>&);
template CellComplex<2> convex_object_cover<2>(const HalfSpaces<2>&, double);
template CellComplex<3> convex_object_cover<3>(const HalfSpaces<3>&, double);

}  // namespace caging
