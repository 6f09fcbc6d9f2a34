// Greedy merging of a face-to-face convex complex into fewer convex cells.
//
// Two convex cells A and B that share a facet on the plane s have a convex
// union iff every vertex of B satisfies every half-space of A but s, and every
// vertex of A every half-space of B but s (points on a plane satisfy it). All
// these signs come from exact orientation predicates on the facet_planes, so
// the result depends only on the input. Merging is greedy over the interior
// facets; three deterministic orders are tried (decreasing measure, increasing
// measure, facet index) and the one leaving the fewest cells is kept.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "caging/decomposition/cell_complex.h"
#include "caging/decomposition/decomposition.h"
#include "decomposition/exact_orientation.h"

namespace caging {
namespace {

template <int D>
struct HalfSpace {
  Eigen::Matrix<double, D, 1> normal;
  double offset;
  std::array<int, D> plane;
  int inside;  // orientation sign of interior points against `plane` (+1 or -1)
};

template <int D>
struct Cluster {
  std::vector<int> vertices;  // sorted
  std::vector<HalfSpace<D>> halfspaces;
  int version = 0;
};

// Length (D = 2) or area (D = 3) of a fine facet, for the merge order.
double facet_measure(const std::vector<Eigen::Vector2d>& pts, const std::vector<int>& v) {
  double best = 0.0;
  for (std::size_t a = 0; a < v.size(); ++a)
    for (std::size_t b = a + 1; b < v.size(); ++b) best = std::max(best, (pts[v[a]] - pts[v[b]]).norm());
  return best;
}

double facet_measure(const std::vector<Eigen::Vector3d>& pts, const std::vector<int>& v) {
  if (v.size() < 3) return 0.0;
  if (v.size() == 3) return 0.5 * (pts[v[1]] - pts[v[0]]).cross(pts[v[2]] - pts[v[0]]).norm();
  // Convex planar polygon with unordered vertices: fan from the centroid in angular order.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int i : v) c += pts[i];
  c /= static_cast<double>(v.size());
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (std::size_t a = 0; a < v.size(); ++a) {
    const Eigen::Vector3d m = (pts[v[a]] - c).cross(pts[v[(a + 1) % v.size()]] - c);
    n += n.dot(m) < 0.0 ? -m : m;
  }
  if (n.norm() == 0.0) return 0.0;
  n.normalize();
  const Eigen::Vector3d t = std::abs(n[0]) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = n.cross(t).normalized();
  const Eigen::Vector3d w = n.cross(u);
  std::vector<std::pair<double, int>> order;
  for (int i : v) order.emplace_back(std::atan2((pts[i] - c).dot(w), (pts[i] - c).dot(u)), i);
  std::sort(order.begin(), order.end());
  double area = 0.0;
  for (std::size_t k = 0; k < order.size(); ++k)
    area += 0.5 * std::abs((pts[order[k].second] - c).cross(pts[order[(k + 1) % order.size()].second] - c).dot(n));
  return area;
}

template <int D>
class Merger {
 public:
  Merger(const CellComplex<D>& fine, const std::vector<char>* labels)
      : fine_(fine), exact_(fine.points), labels_(labels) {}

  // Greedy merging under a few deterministic facet orders; the order giving
  // the fewest cells wins (ties: the first).
  CellComplex<D> run(std::vector<int>& fine_to_coarse) {
    const int nc = static_cast<int>(fine_.cells.size());
    std::vector<double> measure(fine_.facets.size());
    for (int f = 0; f < static_cast<int>(fine_.facets.size()); ++f) {
      const auto& facet = fine_.facets[f];
      for (int c : facet.cells)
        if (c < 0 || c >= nc)
          throw std::invalid_argument("merge_convex_cells: facet " + std::to_string(f) + " names cell " +
                                      std::to_string(c));
      if (facet.cells[0] == facet.cells[1])
        throw std::invalid_argument("merge_convex_cells: facet " + std::to_string(f) + " joins a cell to itself");
      if (static_cast<int>(facet.vertices.size()) < D)
        throw std::invalid_argument("merge_convex_cells: facet " + std::to_string(f) + " has too few vertices");
      measure[f] = facet_measure(fine_.points, facet.vertices);
    }
    std::vector<int> by_index(fine_.facets.size());
    for (int f = 0; f < static_cast<int>(by_index.size()); ++f) by_index[f] = f;
    std::vector<int> decreasing = by_index;
    std::stable_sort(decreasing.begin(), decreasing.end(), [&](int a, int b) { return measure[a] > measure[b]; });
    std::vector<int> increasing = by_index;
    std::stable_sort(increasing.begin(), increasing.end(), [&](int a, int b) { return measure[a] < measure[b]; });

    int best_count = -1;
    std::vector<int> best_owner;
    std::vector<Cluster<D>> best_clusters;
    for (const auto* order : {&decreasing, &increasing, &by_index}) {
      const int count = greedy(*order);
      if (best_count < 0 || count < best_count) {
        best_count = count;
        best_owner = owner_;
        best_clusters = std::move(clusters_);
      }
    }
    owner_ = std::move(best_owner);
    clusters_ = std::move(best_clusters);
    return build(fine_to_coarse);
  }

 private:
  // One greedy run over the facets in `order`, passes until nothing merges; a
  // failed pair is retried only after one of its sides changed. Returns the cell count.
  int greedy(const std::vector<int>& order) {
    const int nc = static_cast<int>(fine_.cells.size());
    clusters_.assign(nc, Cluster<D>{});
    owner_.resize(nc);
    for (int c = 0; c < nc; ++c) init_cluster(c);
    int count = nc;
    std::unordered_map<std::uint64_t, std::pair<int, int>> failed;
    for (bool changed = true; changed;) {
      changed = false;
      for (int f : order) {
        int a = find(fine_.facets[f].cells[0]);
        int b = find(fine_.facets[f].cells[1]);
        if (a == b) continue;
        if (labels_ && (*labels_)[a] != (*labels_)[b]) continue;  // roots carry their fine cell's label
        if (a > b) std::swap(a, b);
        const std::uint64_t key = (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
        const auto it = failed.find(key);
        if (it != failed.end() && it->second == std::make_pair(clusters_[a].version, clusters_[b].version))
          continue;
        if (try_merge(a, b, fine_.facets[f].vertices)) {
          changed = true;
          --count;
        } else {
          failed[key] = {clusters_[a].version, clusters_[b].version};
        }
      }
    }
    return count;
  }

  int find(int c) {
    while (owner_[c] != c) {
      owner_[c] = owner_[owner_[c]];
      c = owner_[c];
    }
    return c;
  }

  void init_cluster(int c) {
    const auto& cell = fine_.cells[c];
    const std::size_t m = cell.normals.size();
    if (cell.offsets.size() != m || cell.facet_planes.size() != m)
      throw std::invalid_argument("merge_convex_cells: cell " + std::to_string(c) + " has an inconsistent H-rep");
    owner_[c] = c;
    Cluster<D>& cl = clusters_[c];
    cl.vertices = cell.vertices;
    std::sort(cl.vertices.begin(), cl.vertices.end());
    cl.vertices.erase(std::unique(cl.vertices.begin(), cl.vertices.end()), cl.vertices.end());
    for (std::size_t k = 0; k < m; ++k) {
      int inside = 0;
      for (int v : cl.vertices) {
        inside = exact_.orient(cell.facet_planes[k], v);
        if (inside != 0) break;
      }
      if (inside == 0)
        throw std::invalid_argument("merge_convex_cells: cell " + std::to_string(c) + " is flat on half-space " +
                                    std::to_string(k));
      cl.halfspaces.push_back({cell.normals[k], cell.offsets[k], cell.facet_planes[k], inside});
    }
  }

  bool satisfies(const HalfSpace<D>& h, int v) const {
    const int o = exact_.orient(h.plane, v);
    return o == 0 || o == h.inside;
  }

  bool contains_all(const HalfSpace<D>& h, const std::vector<int>& vertices) const {
    for (int v : vertices)
      if (exact_.orient(h.plane, v) != 0) return false;
    return true;
  }

  // Index of the half-space of `cl` whose plane contains all facet vertices, or -1.
  int shared_halfspace(const Cluster<D>& cl, const std::vector<int>& facet_vertices) const {
    for (int k = 0; k < static_cast<int>(cl.halfspaces.size()); ++k)
      if (contains_all(cl.halfspaces[k], facet_vertices)) return k;
    return -1;
  }

  // h1 and h2 bound the same closed half-space (same plane, same side).
  bool same_halfspace(const HalfSpace<D>& h1, const HalfSpace<D>& h2, const std::vector<int>& witnesses) const {
    for (int p : h2.plane)
      if (exact_.orient(h1.plane, p) != 0) return false;
    for (int x : witnesses) {
      const int o1 = exact_.orient(h1.plane, x);
      if (o1 == 0) continue;
      const int o2 = exact_.orient(h2.plane, x);
      return o1 * h1.inside == o2 * h2.inside;
    }
    return false;
  }

  bool try_merge(int a, int b, const std::vector<int>& facet_vertices) {
    Cluster<D>& A = clusters_[a];
    Cluster<D>& B = clusters_[b];
    const int sa = shared_halfspace(A, facet_vertices);
    const int sb = shared_halfspace(B, facet_vertices);
    if (sa < 0 || sb < 0) return false;  // not a face-to-face contact on a cell facet
    for (int k = 0; k < static_cast<int>(A.halfspaces.size()); ++k) {
      if (k == sa) continue;
      for (int v : B.vertices)
        if (!satisfies(A.halfspaces[k], v)) return false;
    }
    for (int k = 0; k < static_cast<int>(B.halfspaces.size()); ++k) {
      if (k == sb) continue;
      for (int v : A.vertices)
        if (!satisfies(B.halfspaces[k], v)) return false;
    }

    std::vector<int> vertices;
    vertices.reserve(A.vertices.size() + B.vertices.size());
    std::set_union(A.vertices.begin(), A.vertices.end(), B.vertices.begin(), B.vertices.end(),
                   std::back_inserter(vertices));
    std::vector<HalfSpace<D>> hs;
    hs.reserve(A.halfspaces.size() + B.halfspaces.size());
    for (int k = 0; k < static_cast<int>(A.halfspaces.size()); ++k)
      if (k != sa) hs.push_back(A.halfspaces[k]);
    const std::size_t na = hs.size();
    for (int k = 0; k < static_cast<int>(B.halfspaces.size()); ++k) {
      if (k == sb) continue;
      bool duplicate = false;
      for (std::size_t j = 0; j < na && !duplicate; ++j) duplicate = same_halfspace(hs[j], B.halfspaces[k], vertices);
      if (!duplicate) hs.push_back(B.halfspaces[k]);
    }
    A.vertices = std::move(vertices);
    A.halfspaces = std::move(hs);
    ++A.version;
    B.vertices.clear();
    B.halfspaces.clear();
    owner_[b] = a;
    return true;
  }

  CellComplex<D> build(std::vector<int>& fine_to_coarse) {
    const int nc = static_cast<int>(fine_.cells.size());
    CellComplex<D> coarse;
    coarse.points = fine_.points;
    std::vector<int> index(nc, -1);
    // Coarse cells numbered by their smallest fine cell (the root is always the smallest: a < b above).
    for (int c = 0; c < nc; ++c) {
      if (find(c) != c) continue;
      index[c] = static_cast<int>(coarse.cells.size());
      typename CellComplex<D>::Cell cell;
      cell.vertices = clusters_[c].vertices;
      for (const auto& h : clusters_[c].halfspaces) {
        cell.normals.push_back(h.normal);
        cell.offsets.push_back(h.offset);
        cell.facet_planes.push_back(h.plane);
      }
      coarse.cells.push_back(std::move(cell));
    }
    fine_to_coarse.assign(nc, -1);
    for (int c = 0; c < nc; ++c) fine_to_coarse[c] = index[find(c)];

    std::map<std::pair<int, int>, std::vector<int>> shared;
    for (const auto& facet : fine_.facets) {
      int a = fine_to_coarse[facet.cells[0]];
      int b = fine_to_coarse[facet.cells[1]];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      auto& v = shared[{a, b}];
      v.insert(v.end(), facet.vertices.begin(), facet.vertices.end());
    }
    for (auto& [pair, v] : shared) {
      std::sort(v.begin(), v.end());
      v.erase(std::unique(v.begin(), v.end()), v.end());
      typename CellComplex<D>::Facet f;
      f.cells = {pair.first, pair.second};
      f.vertices = std::move(v);
      coarse.facets.push_back(std::move(f));
    }
    coarse.index_facets();
    return coarse;
  }

  const CellComplex<D>& fine_;
  internal::ExactPoints<D> exact_;
  std::vector<Cluster<D>> clusters_;
  std::vector<int> owner_;
  const std::vector<char>* labels_ = nullptr;
};

}  // namespace

template <int D>
CellComplex<D> merge_convex_cells(const CellComplex<D>& fine, std::vector<int>& fine_to_coarse,
                                  const std::vector<char>* labels) {
  if (labels && labels->size() != fine.cells.size())
    throw std::invalid_argument("merge_convex_cells: one label per cell expected");
  return Merger<D>(fine, labels).run(fine_to_coarse);
}

template CellComplex<2> merge_convex_cells<2>(const CellComplex<2>&, std::vector<int>&, const std::vector<char>*);
template CellComplex<3> merge_convex_cells<3>(const CellComplex<3>&, std::vector<int>&, const std::vector<char>*);

}  // namespace caging
