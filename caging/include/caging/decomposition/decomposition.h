#pragma once
#include <vector>

#include "caging/decomposition/cell_complex.h"
#include "caging/geometry/object.h"

namespace caging {

/// Options for the free-space decomposition.
struct DecompositionOptions {
  /// Half-width of the workspace box around the normalized object (the object
  /// lies in the unit ball). Must be >= 3 (Proposition 5); larger is safer.
  double box_half_width = 4.0;
  /// Merge simplices into larger convex cells for squeezing. When false the
  /// coarse complex equals the fine one.
  bool merge_cells = true;
};

/// 2D: constrained triangulation of box minus polygons (normalized frame),
/// domain marking by nesting level, then greedy convex merging.
[[nodiscard]] Decomposition<2> decompose_2d(const std::vector<std::vector<Vec2>>& polygons,
                                            const DecompositionOptions& options = {});

/// 2D with shape bounds (chapter V, Figure 5.1b): the free space of the inner
/// bound, triangulated with the outer bound's edges as constraints too, so
/// that every cell either lies inside the outer bound or does not meet its
/// interior (Decomposition::fine_in_outer / coarse_in_outer; merging never
/// joins the two kinds). Both in the normalized frame; inner inside outer.
[[nodiscard]] Decomposition<2> decompose_2d_bounded(const std::vector<std::vector<Vec2>>& inner,
                                                    const std::vector<std::vector<Vec2>>& outer,
                                                    const DecompositionOptions& options = {});

/// 3D: tetrahedralization of box minus mesh (normalized frame), then greedy
/// convex merging.
[[nodiscard]] Decomposition<3> decompose_3d(const TriangleMesh& mesh,
                                            const DecompositionOptions& options = {});

/// 3D with shape bounds (chapter V): the free space of the inner mesh,
/// tetrahedralized with the outer mesh's triangles as constraints too, so
/// that every cell lies inside the outer bound or off its interior
/// (fine_in_outer / coarse_in_outer, as decompose_2d_bounded). The surfaces
/// may share vertices and identical triangles, nothing else (TetGen refuses
/// other contacts: std::runtime_error). Normalized frame; inner inside outer.
[[nodiscard]] Decomposition<3> decompose_3d_bounded(const TriangleMesh& inner, const TriangleMesh& outer,
                                                    const DecompositionOptions& options = {});

/// A convex decomposition of a closed mesh (user frame): its interior
/// tetrahedra (TetGen, surface kept unsplit) greedily merged into convex
/// pieces; each piece by its vertices. The pieces' union is the mesh's region.
[[nodiscard]] std::vector<std::vector<Vec3>> convex_pieces_3d(const TriangleMesh& mesh);

/// Builds a simplicial CellComplex (H-rep, facets, edges) from simplices that
/// meet face to face. Each simplex lists D+1 point indices.
template <int D>
[[nodiscard]] CellComplex<D> simplicial_complex(std::vector<Eigen::Matrix<double, D, 1>> points,
                                                const std::vector<std::array<int, D + 1>>& simplices);

/// Greedy convex merging of a face-to-face complex: adjacent cells are merged
/// while their union stays convex (exact orientation predicates). Returns the
/// coarse complex and writes the coarse cell of every input cell. With
/// labels (one per input cell), only cells of equal label are merged.
template <int D>
[[nodiscard]] CellComplex<D> merge_convex_cells(const CellComplex<D>& fine, std::vector<int>& fine_to_coarse,
                                                const std::vector<char>* labels = nullptr);

/// Fills fine_edges and on_box_boundary of a decomposition whose fine complex
/// is set (and coarse_in_outer when fine_in_outer is set).
template <int D>
void finish_decomposition(Decomposition<D>& decomposition, bool merge_cells);

}  // namespace caging
