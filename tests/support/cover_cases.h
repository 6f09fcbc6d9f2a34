#pragma once
// Cover-versus-partition cases that have cages to compare (shared by the
// fast and heavy cover suites; the runner is cover_compare.h).
#include <string>

#include <gtest/gtest.h>

#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"
#include "support/cover_compare.h"

namespace caging::test {

/// The regular tetrahedron on alternate corners of the cube [-1, 1]^3: a
/// convex polyhedron whose cover (4 cells) and partition (10 merged cells)
/// are small enough for four fingers in a second.
inline Object tetrahedron() {
  Object o;
  o.dimension = 3;
  o.source = "tetrahedron";
  o.mesh.vertices = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  o.mesh.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  validate_mesh(o);
  return o;
}

/// The cover and the merged partition give the same cages, and there are
/// some: a comparison of two empty results would prove nothing.
inline Outcome expect_same_cages(const Object& o, const NFingerOptions& options, const std::string& what) {
  const Outcome cover = solve(o, options, SqueezeCells::kCover);
  EXPECT_EQ(cover.stats.squeeze_cells, SqueezeCells::kCover) << what;
  EXPECT_GT(cover.critical.size(), 0u) << what;
  expect_same(cover, solve(o, options, SqueezeCells::kMerged), what);
  return cover;
}

}  // namespace caging::test
