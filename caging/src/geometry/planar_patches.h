#pragma once
// A canonical triangulation of a closed exact mesh's flat parts: the same
// surface gives the same triangles whatever order the faces were made in.
// CGAL 5.5's corefinement orders its work by the addresses of its face boxes
// (ID_FROM_BOX_ADDRESS), so the triangulation of a union's planar patches
// depended on the heap's layout; this makes unions deterministic.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

namespace caging::internal {

using ExactMesh = CGAL::Surface_mesh<CGAL::Exact_predicates_exact_constructions_kernel::Point_3>;

/// Every maximal edge-connected patch of coplanar faces (of more than one
/// face) becomes the constrained Delaunay triangulation of its vertices and
/// boundary edges, built in sorted order. Returns the number of patches
/// retriangulated; a patch whose triangulation does not cover it as before
/// (same face count by Euler's formula) is left as it was.
int retriangulate_planar_patches(ExactMesh& mesh);

}  // namespace caging::internal
