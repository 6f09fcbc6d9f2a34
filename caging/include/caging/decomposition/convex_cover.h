#pragma once
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/decomposition/cell_complex.h"
#include "caging/geometry/half_spaces.h"
#include "caging/geometry/normalization.h"
#include "caging/geometry/object.h"

namespace caging {

/// The convex cells the n-finger squeezing roadmap works on (thesis 4.3
/// allows any finite cover of the free space by convex sets).
enum class SqueezeCells {
  kAuto,           ///< the cover where it is valid and has fewer cells, else the merged partition
  kCover,          ///< overlapping cover by outside half-spaces (convex objects; non-convex polygons by convex pieces)
  kMerged,         ///< the triangulation merged into larger convex cells (a partition)
  kTriangulation,  ///< the triangulation itself (a partition)
};
[[nodiscard]] const char* to_string(SqueezeCells cells);
/// "auto", "cover", "merged" or "triangulation"; throws InputError otherwise.
[[nodiscard]] SqueezeCells parse_squeeze_cells(const std::string& name);

/// True when the object is one convex component: one polygon without reflex
/// vertices (2D), or one connected closed mesh that is convex at every edge
/// (3D; a closed connected embedded surface that is locally convex bounds a
/// convex body). Exact orientation predicates on the user's coordinates.
[[nodiscard]] bool is_convex_object(const Object& object);

/// The supporting planes of a convex object's faces in the normalized frame
/// (coplanar faces give one plane): the object is the intersection of the
/// half-spaces normal . x <= offset. Each offset is the largest normal . v over
/// all vertices, so the object lies inside every half-space despite rounding.
/// Throws InputError if the object is not one convex component.
template <int D>
[[nodiscard]] HalfSpaces<D> convex_object_planes(const Object& object, const Normalization<D>& normalization);

/// The overlapping cover of the box [-h, h]^D minus a convex object given by
/// its face planes: one cell {x in box : normal_f . x >= offset_f} per face f.
/// Each cell lies in the free space (outside the object's interior) and every
/// free point is outside some face plane, so the cells cover box minus object.
template <int D>
[[nodiscard]] CellComplex<D> convex_object_cover(const HalfSpaces<D>& object_planes, double box_half_width);

/// The overlapping cover of the box [-h, h]^D minus an object given as convex
/// pieces (cells of `pieces`, interiors disjoint): one cell per choice of a
/// face of every piece, {x in box : outside that face of each piece}, built
/// piece by piece with empty and contained cells dropped. Each cell avoids
/// every piece's interior; a free point is outside some face of each piece,
/// so the cells cover box minus object.
template <int D>
[[nodiscard]] CellComplex<D> pieces_cover(const CellComplex<D>& pieces, double box_half_width);

/// An overlapping complex from bounded convex cells in H-representation:
/// vertices by enumeration, redundant rows dropped, empty and duplicate cells
/// dropped (in input order), and one facet per pair of cells whose
/// intersection is full-dimensional (width above 1e-9), with its own H- and
/// V-representation. Every point of the free space's interior must lie in the
/// interior of some cell (true for cells cut out by outside half-spaces); then
/// any path can be pushed to cross from cell to cell through full-dimensional
/// overlaps, so lower-dimensional contacts are not needed (see convex_cover.cpp).
/// keep_contained[k] != 0 keeps input cell k even when another contains it
/// (the half-space exit cells of the minimum-distance roadmap).
template <int D>
[[nodiscard]] CellComplex<D> overlapping_complex(const std::vector<HalfSpaces<D>>& cells,
                                                 const std::vector<char>& keep_contained = {});

/// A face-to-face partition with convex cells laid over it (the half-space
/// exit cells of the minimum-distance roadmap, section 6.6 step 1: "the
/// decomposition guarantees that Pi- is one of them"). The partition's cells,
/// facets and numbering are kept; each overlaid cell follows, with an overlap
/// facet (own H-representation) wherever it meets a cell, partition or
/// overlaid, in a full-dimensional set. overlapping is set, so facets with
/// rows are overlaps and those without are the partition's shared facets.
/// Overlaid cells must be bounded, full-dimensional and inside the free space.
/// A path leaving the partition for an overlaid cell O at a point p of O
/// ∩ C (C the partition cell holding p) crosses through the overlap O ∩ C,
/// full-dimensional when p is interior to O (a convex full-dimensional C
/// meets every neighbourhood of p in an open set).
template <int D>
[[nodiscard]] CellComplex<D> with_overlaid_cells(const CellComplex<D>& partition,
                                                 const std::vector<HalfSpaces<D>>& overlay);

/// The vertices of the bounded polytope {x : normals . x <= offsets + tol}
/// (brute-force enumeration over D-subsets of rows; small polytopes only).
/// Empty when the polytope is empty.
template <int D>
[[nodiscard]] std::vector<Eigen::Matrix<double, D, 1>> polytope_vertices(const HalfSpaces<D>& polytope,
                                                                         double tol = 1e-9);

/// Whether the given cells of a complex have a common point (within 1e-9).
/// Uses Helly's theorem: convex sets in R^D meet iff every D + 1 of them do.
template <int D>
[[nodiscard]] bool cells_intersect(const CellComplex<D>& complex, const std::vector<int>& cells);

}  // namespace caging
