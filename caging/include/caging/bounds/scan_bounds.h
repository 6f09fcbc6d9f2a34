#pragma once
#include <string>
#include <vector>

#include "caging/geometry/object.h"
#include "caging/geometry/shape_bounds.h"

namespace caging {

/// Default budget of convex cells (coarse cells of the decomposition between
/// the bounds) for a dense or defective 3D mesh: keeps a 16k-triangle scan's
/// two-finger roadmap well under a minute and 2 GB.
inline constexpr int kDefaultMaxCells = 2000;

/// How the inner bound P- is built.
enum class ScanInner {
  /// CGAL's alpha wrap of the inside voxels eroded by a clearance (few
  /// triangles, close to the surface), falling back to kVoxels where it
  /// cannot be verified.
  kErodedWrap,
  kVoxels,  ///< the union of the inside voxels (a staircase: many triangles, coarse voxels)
};

struct ScanBoundsOptions {
  /// Upper limit on the coarse cells of decompose_3d_bounded between the
  /// bounds (> 0). The resolution (from a fortieth of the diagonal) is
  /// coarsened until it holds, and until at most ten cells per input triangle
  /// (at least 300): a small input needs no finer bounds.
  int max_cells = kDefaultMaxCells;
  /// > 0: the scale of the scan's noise. Both bounds are built at this
  /// resolution (alpha = tolerance, offset = tolerance / 8; the eroded
  /// inside's voxels tolerance / 8, the voxel bound's tolerance / 2) and not coarsened:
  /// more than max_cells is then an InputError. 0: chosen from max_cells.
  double tolerance = 0.0;
  double box_half_width = 4.0;  ///< the workspace box of the cell count (normalized units)
  ScanInner inner = ScanInner::kErodedWrap;
};

/// Conservative bounds of a scanned triangle soup and what they are.
struct ScanBounds {
  ShapeBounds bounds;
  double alpha = 0.0;     ///< alpha of the outer wrap (user units)
  double offset = 0.0;    ///< distance of the outer wrap from the input
  double voxel = 0.0;     ///< voxel edge of the inner bound (of the eroded inside for the wrap)
  double clearance = 0.0;  ///< least distance of the eroded voxels from the input (0: voxels)
  /// "alpha wrap of the eroded inside" or "voxels" (ScanInner::kVoxels, or the wrap did not verify)
  std::string inner_construction;
  int cells = 0;          ///< coarse cells of the decomposition between the bounds
  double outer_distance = 0.0;  ///< largest distance of an outer-bound vertex from the input surface
  double inner_distance = 0.0;  ///< largest distance of an input vertex from the inner bound's surface
  std::vector<std::string> repairs;  ///< what the soup needed ("3 holes closed", ...), in order
};

/// Conservative shape bounds (thesis chapter V) of a 3D triangle soup that
/// may self-intersect, have holes, non-manifold edges, duplicated or flipped
/// faces. The soup is first made a closed oriented surface S (duplicate
/// points and faces merged, degenerate faces dropped, orientation made
/// consistent, holes closed by minimal-area patches, each component facing
/// out; enclosed voids are then filled, which no outside finger can tell).
/// "Inside" is where S's winding number is >= 1 (an integer: S is closed).
/// Outer P+: CGAL's 3D alpha wrap of S (watertight, manifold, at `offset`
/// outside it; holes and handles wider than alpha survive), verified to hold
/// every vertex of S strictly inside and to meet none of its triangles
/// (exact predicates). Inner P- (ScanInner::kErodedWrap, the default): the
/// voxels of edge alpha / 8 that meet no triangle of S (exact triangle-box
/// tests) and lie inside it (winding numbers, constant on each connected set
/// of such voxels), less those closer than a clearance (two voxels) to a
/// voxel not among them, wrapped by CGAL's alpha wrap at P+'s alpha and
/// offset (below the clearance): about as many triangles as P+, near the
/// surface. Verified exactly: no triangle of it meets one of S, and each of
/// its connected components has winding number >= 1 at a vertex. Where the
/// wrap meets S (it bridged a concavity narrower than alpha, or faces of S
/// inside the union where S self-intersects), the voxels near the meeting
/// triangles are removed and the rest wrapped again (at most five times);
/// when no wrap verifies, the voxel bound below is used, and
/// ScanBounds::inner_construction says which. Inner P- (ScanInner::kVoxels):
/// the union of the grid voxels of edge `voxel` that meet neither S nor P+
/// and lie inside both, less the voxels that would make it non-manifold,
/// meshed with coplanar faces merged. Both are validated meshes, P- strictly
/// inside P+ (mesh_containment_problem and mesh_contact_problem), with at
/// most options.max_cells cells between them. The faces are taken in a
/// canonical order: the result does not depend on the order of the soup's
/// triangles.
/// Throws InputError naming `source` for an empty soup, a soup that cannot be
/// closed, bad options, or when no resolution meets the budget; never returns
/// unverified bounds.
[[nodiscard]] ScanBounds scan_bounds(const TriangleMesh& soup, const std::string& source,
                                     const ScanBoundsOptions& options = {});

}  // namespace caging
