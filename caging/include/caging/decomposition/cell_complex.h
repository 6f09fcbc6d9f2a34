#pragma once
#include <array>
#include <vector>

#include <Eigen/Core>

namespace caging {

/// A decomposition of a region of R^D into convex cells: a partition whose
/// cells meet face to face, or (overlapping = true) a cover by convex cells
/// that overlap, or a partition with overlapping cells laid over it. Points are shared; cells carry their V-representation (vertex
/// indices, including vertices where the boundary is flat) and H-representation
/// (one half-space per facet, unit outward normal: normal . x <= offset).
template <int D>
struct CellComplex {
  using Point = Eigen::Matrix<double, D, 1>;

  struct Cell {
    std::vector<int> vertices;
    std::vector<Point> normals;
    std::vector<double> offsets;
    /// For each half-space, D vertex indices that span its plane (for exact predicates).
    std::vector<std::array<int, D>> facet_planes;
  };

  /// Partition: an interior facet, the (D-1)-dimensional intersection of two
  /// cells. Cover: an overlap, the full-dimensional intersection of two cells.
  struct Facet {
    std::array<int, 2> cells{-1, -1};
    std::vector<int> vertices;  ///< vertex indices of the shared convex facet or overlap
    /// Overlap only: its own H-representation (redundant rows dropped). Empty
    /// for a partition's facet, whose polytope is its two cells' rows stacked.
    std::vector<Point> normals;
    std::vector<double> offsets;
  };

  std::vector<Point> points;
  std::vector<Cell> cells;
  std::vector<Facet> facets;
  std::vector<std::vector<int>> cell_facets;  ///< facet ids of each cell
  /// True when cells overlap: a cover (every facet is an overlap), or a
  /// partition with cells laid over it (with_overlaid_cells: facets with their
  /// own rows are overlaps, the others shared facets). Several cells may then
  /// contain a point (locate returns one of them). Cover and overlaid cells
  /// carry no facet_planes (their vertices are computed, not input points).
  bool overlapping = false;

  /// Area (D = 2) or volume (D = 3) of a cell.
  [[nodiscard]] double measure(int cell) const;
  /// Index of a cell containing p (within tolerance tol on the half-spaces), or -1.
  [[nodiscard]] int locate(const Point& p, double tol = 1e-12) const;
  /// Rebuilds cell_facets from facets.
  void index_facets();
};

/// The free workspace (box minus object) in the normalized frame, twice:
/// a simplicial complex (triangles/tetrahedra, used by stretching and its
/// queries) and a coarse convex partition whose cells are unions of simplices
/// (used by squeezing, where fewer cells mean fewer subproblems).
template <int D>
struct Decomposition {
  CellComplex<D> fine;
  CellComplex<D> coarse;
  std::vector<int> fine_to_coarse;              ///< coarse cell of each fine cell
  std::vector<std::array<int, 2>> fine_edges;   ///< 1-skeleton of the simplicial complex, (i < j)
  std::vector<char> on_box_boundary;            ///< per point: lies on the box boundary
  double box_half_width = 0.0;
  /// 2D only: the object itself as convex pieces (its constrained
  /// triangulation merged), for the cover of a non-convex object.
  CellComplex<D> object_pieces;
  /// Shape bounds only (empty otherwise): per fine / coarse cell, 1 when the
  /// cell lies inside the outer bound P+ (a finger there may be inside the
  /// object), 0 when it does not meet the interior of P+ (chapter V).
  std::vector<char> fine_in_outer;
  std::vector<char> coarse_in_outer;
};

}  // namespace caging
