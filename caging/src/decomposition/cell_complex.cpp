// CellComplex queries, simplicial complexes from simplices, and the common end
// of both decompositions (edges, box flags, convex merging).
#include "caging/support/progress.h"
#include "caging/decomposition/cell_complex.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "caging/decomposition/decomposition.h"
#include "decomposition/exact_orientation.h"

namespace caging {
namespace {

using internal::Epick;

// Sign of the orientation of x against the plane spanned by `plane` (exact).
int orient_plane(const std::vector<Eigen::Vector3d>& pts, const std::array<int, 3>& plane, int x) {
  const auto& a = pts[plane[0]];
  const auto& b = pts[plane[1]];
  const auto& c = pts[plane[2]];
  const auto& d = pts[x];
  return static_cast<int>(CGAL::orientation(
      Epick::Point_3(a[0], a[1], a[2]), Epick::Point_3(b[0], b[1], b[2]), Epick::Point_3(c[0], c[1], c[2]),
      Epick::Point_3(d[0], d[1], d[2])));
}

// Area of a planar convex polygon given by unordered points (projected onto
// the plane with unit normal n), by angular order around their centroid.
double convex_polygon_area(std::vector<Eigen::Vector2d> q) {
  if (q.size() < 3) return 0.0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : q) c += p;
  c /= static_cast<double>(q.size());
  std::vector<std::pair<double, int>> order;
  order.reserve(q.size());
  for (int i = 0; i < static_cast<int>(q.size()); ++i)
    order.emplace_back(std::atan2(q[i][1] - c[1], q[i][0] - c[0]), i);
  std::sort(order.begin(), order.end());
  double area2 = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto& p = q[order[k].second];
    const auto& r = q[order[(k + 1) % order.size()].second];
    area2 += (p[0] - c[0]) * (r[1] - c[1]) - (p[1] - c[1]) * (r[0] - c[0]);
  }
  return 0.5 * std::abs(area2);
}

double cell_measure(const CellComplex<2>& cx, const CellComplex<2>::Cell& cell) {
  const auto& v = cell.vertices;
  if (v.size() == 3) {
    const Eigen::Vector2d a = cx.points[v[1]] - cx.points[v[0]];
    const Eigen::Vector2d b = cx.points[v[2]] - cx.points[v[0]];
    return 0.5 * std::abs(a[0] * b[1] - a[1] * b[0]);
  }
  std::vector<Eigen::Vector2d> q;
  q.reserve(v.size());
  for (int i : v) q.push_back(cx.points[i]);
  return convex_polygon_area(std::move(q));
}

double cell_measure(const CellComplex<3>& cx, const CellComplex<3>::Cell& cell) {
  const auto& v = cell.vertices;
  if (v.size() == 4) {
    const Eigen::Vector3d a = cx.points[v[1]] - cx.points[v[0]];
    const Eigen::Vector3d b = cx.points[v[2]] - cx.points[v[0]];
    const Eigen::Vector3d c = cx.points[v[3]] - cx.points[v[0]];
    return std::abs(a.dot(b.cross(c))) / 6.0;
  }
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  for (int i : v) center += cx.points[i];
  center /= static_cast<double>(v.size());
  double volume = 0.0;
  for (std::size_t k = 0; k < cell.normals.size(); ++k) {
    const Eigen::Vector3d& n = cell.normals[k];
    // Orthonormal basis (u, w) of the facet plane.
    const Eigen::Vector3d t = std::abs(n[0]) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = n.cross(t).normalized();
    const Eigen::Vector3d w = n.cross(u);
    std::vector<Eigen::Vector2d> q;
    // Input cells: exact plane membership; computed (cover) cells: within rounding.
    const bool exact = cell.facet_planes.size() == cell.normals.size();
    for (int i : v) {
      const bool on = exact ? orient_plane(cx.points, cell.facet_planes[k], i) == 0
                            : std::abs(n.dot(cx.points[i]) - cell.offsets[k]) <= 1e-9;
      if (on) q.emplace_back(cx.points[i].dot(u), cx.points[i].dot(w));
    }
    volume += convex_polygon_area(std::move(q)) * (cell.offsets[k] - n.dot(center)) / 3.0;
  }
  return volume;
}

template <int D>
using Key = std::array<int, D>;

}  // namespace

template <int D>
double CellComplex<D>::measure(int cell) const {
  if (cell < 0 || cell >= static_cast<int>(cells.size()))
    throw std::out_of_range("CellComplex::measure: cell " + std::to_string(cell) + " out of range");
  return cell_measure(*this, cells[cell]);
}

template <int D>
int CellComplex<D>::locate(const Point& p, double tol) const {
  // The most interior cell within tolerance (smallest largest violation);
  // a strictly interior hit is returned at once (cells do not overlap).
  int best = -1;
  double best_violation = std::numeric_limits<double>::infinity();
  for (int c = 0; c < static_cast<int>(cells.size()); ++c) {
    const Cell& cell = cells[c];
    double worst = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < cell.normals.size(); ++k) {
      worst = std::max(worst, cell.normals[k].dot(p) - cell.offsets[k]);
      if (worst > tol) break;
    }
    if (worst > tol) continue;
    if (worst < 0.0) return c;
    if (worst < best_violation) {
      best_violation = worst;
      best = c;
    }
  }
  return best;
}

template <int D>
void CellComplex<D>::index_facets() {
  cell_facets.assign(cells.size(), {});
  for (int f = 0; f < static_cast<int>(facets.size()); ++f) {
    for (int c : facets[f].cells) {
      if (c < 0 || c >= static_cast<int>(cells.size()))
        throw std::out_of_range("CellComplex::index_facets: facet " + std::to_string(f) +
                                " names cell " + std::to_string(c));
      cell_facets[c].push_back(f);
    }
  }
}

template <int D>
CellComplex<D> simplicial_complex(std::vector<Eigen::Matrix<double, D, 1>> points,
                                  const std::vector<std::array<int, D + 1>>& simplices) {
  using Point = Eigen::Matrix<double, D, 1>;
  CellComplex<D> cx;
  cx.points = std::move(points);
  const int np = static_cast<int>(cx.points.size());
  const internal::ExactPoints<D> exact(cx.points);
  cx.cells.resize(simplices.size());

  // (sorted facet key, simplex, local facet) for the adjacency sort below.
  struct Entry {
    Key<D> key;
    int simplex;
  };
  std::vector<Entry> entries;
  entries.reserve(simplices.size() * (D + 1));

  for (int s = 0; s < static_cast<int>(simplices.size()); ++s) {
    std::array<int, D + 1> v = simplices[s];
    for (int i : v) {
      if (i < 0 || i >= np)
        throw std::invalid_argument("simplicial_complex: simplex " + std::to_string(s) +
                                    " has point index " + std::to_string(i) + " out of range");
    }
    const int o = exact.orient_simplex(v);
    if (o == 0)
      throw std::invalid_argument("simplicial_complex: simplex " + std::to_string(s) + " is degenerate");
    if (o < 0) std::swap(v[0], v[1]);

    auto& cell = cx.cells[s];
    cell.vertices.assign(v.begin(), v.end());
    for (int opp = 0; opp <= D; ++opp) {
      Key<D> plane{};
      for (int k = 0, j = 0; k <= D; ++k)
        if (k != opp) plane[j++] = v[k];
      // Order the plane so that the interior lies on its positive side.
      if (exact.orient(plane, v[opp]) < 0) std::swap(plane[0], plane[1]);
      Point n;
      if constexpr (D == 2) {
        const Point d = cx.points[plane[1]] - cx.points[plane[0]];
        n = Point(d[1], -d[0]);  // interior on the left of plane[0] -> plane[1]
      } else {
        const Point a = cx.points[plane[1]] - cx.points[plane[0]];
        const Point b = cx.points[plane[2]] - cx.points[plane[0]];
        n = b.cross(a);  // interior along a x b
      }
      n.normalize();
      double offset = 0.0;
      for (int k : plane) offset += n.dot(cx.points[k]);
      cell.normals.push_back(n);
      cell.offsets.push_back(offset / D);
      cell.facet_planes.push_back(plane);

      Key<D> key = plane;
      std::sort(key.begin(), key.end());
      entries.push_back({key, s});
    }
  }

  std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.key != b.key ? a.key < b.key : a.simplex < b.simplex;
  });
  for (std::size_t i = 0; i < entries.size();) {
    std::size_t j = i;
    while (j < entries.size() && entries[j].key == entries[i].key) ++j;
    if (j - i > 2)
      throw std::invalid_argument("simplicial_complex: a facet is shared by " + std::to_string(j - i) +
                                  " simplices (first " + std::to_string(entries[i].simplex) + ")");
    if (j - i == 2) {
      if (entries[i].simplex == entries[i + 1].simplex)
        throw std::invalid_argument("simplicial_complex: simplex " + std::to_string(entries[i].simplex) +
                                    " repeats a point");
      typename CellComplex<D>::Facet f;
      f.cells = {entries[i].simplex, entries[i + 1].simplex};
      f.vertices.assign(entries[i].key.begin(), entries[i].key.end());
      cx.facets.push_back(std::move(f));
    }
    i = j;
  }
  cx.index_facets();
  return cx;
}

template <int D>
void finish_decomposition(Decomposition<D>& decomposition, bool merge_cells) {
  const auto& fine = decomposition.fine;
  const double h = decomposition.box_half_width;
  if (!(h > 0.0) || !std::isfinite(h))
    throw std::invalid_argument("finish_decomposition: box_half_width must be positive and finite");

  std::vector<std::array<int, 2>> edges;
  for (const auto& cell : fine.cells) {
    const auto& v = cell.vertices;
    for (std::size_t a = 0; a < v.size(); ++a)
      for (std::size_t b = a + 1; b < v.size(); ++b) edges.push_back({std::min(v[a], v[b]), std::max(v[a], v[b])});
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  decomposition.fine_edges = std::move(edges);

  decomposition.on_box_boundary.assign(fine.points.size(), 0);
  for (std::size_t i = 0; i < fine.points.size(); ++i) {
    bool on = false;
    for (int k = 0; k < D; ++k) on = on || fine.points[i][k] == h || fine.points[i][k] == -h;
    decomposition.on_box_boundary[i] = on ? 1 : 0;
  }

  const std::vector<char>* labels = decomposition.fine_in_outer.empty() ? nullptr : &decomposition.fine_in_outer;
  if (labels && labels->size() != fine.cells.size())
    throw std::invalid_argument("finish_decomposition: one fine_in_outer label per fine cell expected");
  if (merge_cells) {
    const ProgressStage progress("decomposition: merging " + std::to_string(fine.cells.size()) + " cells into convex ones");
    decomposition.coarse = merge_convex_cells<D>(fine, decomposition.fine_to_coarse, labels);
  } else {
    decomposition.coarse = fine;
    decomposition.fine_to_coarse.resize(fine.cells.size());
    std::iota(decomposition.fine_to_coarse.begin(), decomposition.fine_to_coarse.end(), 0);
  }
  decomposition.coarse_in_outer.clear();
  if (labels) {
    decomposition.coarse_in_outer.assign(decomposition.coarse.cells.size(), 0);
    for (std::size_t c = 0; c < fine.cells.size(); ++c)
      decomposition.coarse_in_outer[decomposition.fine_to_coarse[c]] = (*labels)[c];
  }
}

template struct CellComplex<2>;
template struct CellComplex<3>;
template CellComplex<2> simplicial_complex<2>(std::vector<Eigen::Matrix<double, 2, 1>>,
                                              const std::vector<std::array<int, 3>>&);
template CellComplex<3> simplicial_complex<3>(std::vector<Eigen::Matrix<double, 3, 1>>,
                                              const std::vector<std::array<int, 4>>&);
template void finish_decomposition<2>(Decomposition<2>&, bool);
template void finish_decomposition<3>(Decomposition<3>&, bool);

}  // namespace caging
