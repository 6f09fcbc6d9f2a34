// Broken and tricky meshes in every format (tests/data/meshes/, written by
// scripts/make_broken_meshes.py): each file either loads to the stated object
// or is refused with exactly the stated message (the problem, and where: face,
// edge, vertex, line or byte offset). The CLI refuses each broken one with exit
// code 2 and that message on one line.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "support/scratch_cli.h"

namespace {

namespace fs = std::filesystem;

const fs::path kDir = fs::path(CAGING_TEST_DATA_DIR) / "meshes";

struct Expected {
  std::string file;
  bool valid = false;
  std::size_t vertices = 0;
  std::size_t triangles = 0;
  std::vector<std::string> notes;
  std::string error;  // the message after "PATH: "

  Expected(std::string f, std::string message) : file(std::move(f)), error(std::move(message)) {}
  Expected(std::string f, std::size_t v, std::size_t t, std::vector<std::string> n)
      : file(std::move(f)), valid(true), vertices(v), triangles(t), notes(std::move(n)) {}
};

// clang-format off
const std::vector<Expected> kExpected = {
    {"all_collinear.obj", "all 3 faces are degenerate (zero area)"},
    {"all_collinear.off", "all 3 faces are degenerate (zero area)"},
    {"all_collinear_ascii.stl", "all 3 faces are degenerate (zero area)"},
    {"all_collinear_binary.stl", "all 3 faces are degenerate (zero area)"},
    {"bowtie_face.obj", "non-manifold mesh: the edge between vertices 5 and 8 is shared by 3 faces (1, 1, 5); an edge may have at most 2 (face 1 is listed twice: it is a polygon whose edges cross, so its triangles overlap)"},
    {"bowtie_face.off", "non-manifold mesh: the edge between vertices 4 and 7 is shared by 3 faces (1, 1, 5); an edge may have at most 2 (face 1 is listed twice: it is a polygon whose edges cross, so its triangles overlap)"},
    {"collinear_extra.obj", 8, 12, {"removed 1 degenerate (zero-area) face (the first face 12 (line 23)); the mesh stays closed"}},
    {"collinear_extra.off", 8, 12, {"removed 1 degenerate (zero-area) face (the first face 12 (line 24)); the mesh stays closed"}},
    {"collinear_extra_ascii.stl", 8, 12, {"removed 1 degenerate (zero-area) face (the first facet 12 (line 86)); the mesh stays closed"}},
    {"collinear_extra_binary.stl", 8, 12, {"removed 1 degenerate (zero-area) face (the first facet 12 (byte offset 684)); the mesh stays closed"}},
    {"collinear_polygon.obj", 9, 14, {}},
    {"collinear_polygon.off", 9, 14, {}},
    {"concave_hexagon.obj", 12, 20, {}},
    {"concave_hexagon.off", 12, 20, {}},
    {"coordinate_beyond_limit.obj", "vertex 6 coordinate y is -2000000000000, beyond the limit |y| <= 1e12 (line 7)"},
    {"coordinate_beyond_limit.off", "vertex 5 coordinate y is -2000000000000, beyond the limit |y| <= 1e12 (line 8)"},
    {"coordinate_beyond_limit_ascii.stl", "facet 2 vertex 1 coordinate y is -2000000000000, beyond the limit |y| <= 1e12 (line 19)"},
    {"coordinate_huge.obj", "vertex 6 coordinate y is 1.0000000000000001e+300, beyond the limit |y| <= 1e12 (line 7)"},
    {"coordinate_huge.off", "vertex 5 coordinate y is 1.0000000000000001e+300, beyond the limit |y| <= 1e12 (line 8)"},
    {"coordinate_huge_ascii.stl", "facet 2 vertex 1 coordinate y is 1.0000000000000001e+300, beyond the limit |y| <= 1e12 (line 19)"},
    {"coordinate_huge_binary.stl", "facet 2 vertex 1 coordinate y is 3.0000000054977558e+38, beyond the limit |y| <= 1e12 (byte offset 212)"},
    {"coordinate_inf.obj", "vertex 6 coordinate y is not finite (line 7)"},
    {"coordinate_inf.off", "vertex 5 coordinate y is not finite (line 8)"},
    {"coordinate_inf_ascii.stl", "facet 2 vertex 1 coordinate y is not finite (line 19)"},
    {"coordinate_inf_binary.stl", "facet 2 vertex 1 coordinate y is not finite (byte offset 212)"},
    {"coordinate_nan.obj", "vertex 6 coordinate y is not finite (line 7)"},
    {"coordinate_nan.off", "vertex 5 coordinate y is not finite (line 8)"},
    {"coordinate_nan_ascii.stl", "facet 2 vertex 1 coordinate y is not finite (line 19)"},
    {"coordinate_nan_binary.stl", "facet 2 vertex 1 coordinate y is not finite (byte offset 212)"},
    {"coordinate_overflow.obj", "vertex 6 coordinate y is not finite (line 7)"},
    {"coordinate_overflow.off", "vertex 5 coordinate y is not finite (line 8)"},
    {"coordinate_overflow_ascii.stl", "facet 2 vertex 1 coordinate y is not finite (line 19)"},
    {"cubes_sharing_edge.obj", "non-manifold mesh: the edge between vertices 3 and 7 is shared by 4 faces (3, 4, 8, 11); an edge may have at most 2"},
    {"cubes_sharing_edge.off", "non-manifold mesh: the edge between vertices 2 and 6 is shared by 4 faces (3, 4, 8, 11); an edge may have at most 2"},
    {"cubes_sharing_edge_ascii.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 1, 1) is shared by 4 facets (6, 9, 17, 22); an edge may have at most 2"},
    {"cubes_sharing_edge_binary.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 1, 1) is shared by 4 facets (6, 9, 17, 22); an edge may have at most 2"},
    {"cubes_sharing_face.obj", "non-manifold mesh: the edge between vertices 2 and 3 is shared by 4 faces (0, 3, 6, 11); an edge may have at most 2"},
    {"cubes_sharing_face.off", "non-manifold mesh: the edge between vertices 1 and 2 is shared by 4 faces (0, 3, 6, 11); an edge may have at most 2"},
    {"cubes_sharing_face_ascii.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 0, 0) is shared by 4 facets (1, 6, 12, 22); an edge may have at most 2"},
    {"cubes_sharing_face_binary.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 0, 0) is shared by 4 facets (1, 6, 12, 22); an edge may have at most 2"},
    {"cubes_sharing_vertex.obj", "non-manifold mesh: 2 separate fans of faces meet at vertex 7 (faces 3 and 8 touch only there)"},
    {"cubes_sharing_vertex.off", "non-manifold mesh: 2 separate fans of faces meet at vertex 6 (faces 3 and 8 touch only there)"},
    {"cubes_sharing_vertex_ascii.stl", "non-manifold mesh: 2 separate fans of faces meet at vertex (1, 1, 1) (facets 9 and 12 touch only there)"},
    {"cubes_sharing_vertex_binary.stl", "non-manifold mesh: 2 separate fans of faces meet at vertex (1, 1, 1) (facets 9 and 12 touch only there)"},
    {"duplicate_face.obj", "duplicate faces: face 4 (line 14) and face 12 (line 22) have the same 3 vertices 1, 2 and 6"},
    {"duplicate_face.off", "duplicate faces: face 4 (line 15) and face 12 (line 23) have the same 3 vertices 0, 1 and 5"},
    {"duplicate_face_ascii.stl", "duplicate faces: facet 4 (line 30) and facet 12 (line 86) have the same 3 vertices (0, 0, 0), (1, 0, 0) and (1, 0, 1)"},
    {"duplicate_face_binary.stl", "duplicate faces: facet 4 (byte offset 284) and facet 12 (byte offset 684) have the same 3 vertices (0, 0, 0), (1, 0, 0) and (1, 0, 1)"},
    {"duplicate_face_reversed.obj", "duplicate faces: face 4 (line 14) and face 12 (line 22) have the same 3 vertices 1, 2 and 6 (in opposite orientations: two coincident walls)"},
    {"duplicate_face_reversed.off", "duplicate faces: face 4 (line 15) and face 12 (line 23) have the same 3 vertices 0, 1 and 5 (in opposite orientations: two coincident walls)"},
    {"duplicate_face_reversed_ascii.stl", "duplicate faces: facet 4 (line 30) and facet 12 (line 86) have the same 3 vertices (0, 0, 0), (1, 0, 0) and (1, 0, 1) (in opposite orientations: two coincident walls)"},
    {"duplicate_face_reversed_binary.stl", "duplicate faces: facet 4 (byte offset 284) and facet 12 (byte offset 684) have the same 3 vertices (0, 0, 0), (1, 0, 0) and (1, 0, 1) (in opposite orientations: two coincident walls)"},
    {"far_away.off", 8, 12, {}},
    {"fin.obj", "non-manifold mesh: the edge between vertices 2 and 3 is shared by 3 faces (0, 3, 6); an edge may have at most 2"},
    {"fin.off", "non-manifold mesh: the edge between vertices 1 and 2 is shared by 3 faces (0, 3, 6); an edge may have at most 2"},
    {"fin_ascii.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 0, 0) is shared by 3 facets (1, 6, 12); an edge may have at most 2"},
    {"fin_binary.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 0, 0) is shared by 3 facets (1, 6, 12); an edge may have at most 2"},
    {"flat_tetra.obj", "zero volume: the component containing face 0 (line 6) is flat (all its vertices lie in one plane)"},
    {"flat_tetra.off", "zero volume: the component containing face 0 (line 7) is flat (all its vertices lie in one plane)"},
    {"flat_tetra_ascii.stl", "zero volume: the component containing facet 0 (line 2) is flat (all its vertices lie in one plane)"},
    {"flat_tetra_binary.stl", "zero volume: the component containing facet 0 (byte offset 84) is flat (all its vertices lie in one plane)"},
    {"folded.obj", "self-intersecting mesh: faces 0 and 2 intersect (face 0 (line 10), face 2 (line 12))"},
    {"folded.off", "self-intersecting mesh: faces 0 and 2 intersect (face 0 (line 11), face 2 (line 13))"},
    {"folded_ascii.stl", "self-intersecting mesh: facets 0 and 2 intersect (facet 0 (line 2), facet 2 (line 16))"},
    {"folded_binary.stl", "self-intersecting mesh: facets 0 and 2 intersect (facet 0 (byte offset 84), facet 2 (byte offset 184))"},
    {"folded_in_plane.obj", "self-intersecting mesh: faces 5 and 10 intersect (face 5 (line 16), face 10 (line 21))"},
    {"folded_in_plane.off", "self-intersecting mesh: faces 5 and 10 intersect (face 5 (line 17), face 10 (line 22))"},
    {"folded_in_plane_ascii.stl", "self-intersecting mesh: facets 5 and 10 intersect (facet 5 (line 37), facet 10 (line 72))"},
    {"folded_in_plane_binary.stl", "self-intersecting mesh: facets 5 and 10 intersect (facet 5 (byte offset 334), facet 10 (byte offset 584))"},
    {"gaps_1e-6.obj", "open mesh: the edge between vertices 1 and 2 belongs to only one face, face 0 (line 26) (a boundary edge; the surface must be closed)"},
    {"gaps_1e-6.off", "open mesh: the edge between vertices 0 and 1 belongs to only one face, face 0 (line 27) (a boundary edge; the surface must be closed)"},
    {"inside_out.obj", 8, 12, {"the mesh was inside out (negative signed volume); flipped its orientation to outward"}},
    {"inside_out.off", 8, 12, {"the mesh was inside out (negative signed volume); flipped its orientation to outward"}},
    {"inside_out_ascii.stl", 8, 12, {"the mesh was inside out (negative signed volume); flipped its orientation to outward"}},
    {"inside_out_binary.stl", 8, 12, {"the mesh was inside out (negative signed volume); flipped its orientation to outward"}},
    {"internal_wall.obj", "non-manifold mesh: the edge between vertices 2 and 5 is shared by 3 faces (0, 1, 10); an edge may have at most 2"},
    {"internal_wall.off", "non-manifold mesh: the edge between vertices 1 and 4 is shared by 3 faces (0, 1, 10); an edge may have at most 2"},
    {"internal_wall_ascii.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 0, 0) is shared by 3 facets (1, 2, 20); an edge may have at most 2"},
    {"internal_wall_binary.stl", "non-manifold mesh: the edge between vertices (1, 1, 0) and (1, 0, 0) is shared by 3 facets (1, 2, 20); an edge may have at most 2"},
    {"interpenetrating.obj", "self-intersecting mesh: faces 1 and 8 intersect (face 1 (line 19), face 8 (line 26))"},
    {"interpenetrating.off", "self-intersecting mesh: faces 1 and 8 intersect (face 1 (line 20), face 8 (line 27))"},
    {"interpenetrating_ascii.stl", "self-intersecting mesh: facets 2 and 16 intersect (facet 2 (line 16), facet 16 (line 114))"},
    {"interpenetrating_binary.stl", "self-intersecting mesh: facets 2 and 16 intersect (facet 2 (byte offset 184), facet 16 (byte offset 884))"},
    {"missing_triangle.obj", "open mesh: the edge between vertices 1 and 5 belongs to only one face, face 9 (line 19) (a boundary edge; the surface must be closed)"},
    {"missing_triangle.off", "open mesh: the edge between vertices 0 and 4 belongs to only one face, face 9 (line 20) (a boundary edge; the surface must be closed)"},
    {"missing_triangle_ascii.stl", "open mesh: the edge between vertices (0, 0, 0) and (0, 0, 1) belongs to only one face, facet 9 (line 65) (a boundary edge; the surface must be closed)"},
    {"missing_triangle_binary.stl", "open mesh: the edge between vertices (0, 0, 0) and (0, 0, 1) belongs to only one face, facet 9 (byte offset 534) (a boundary edge; the surface must be closed)"},
    {"obj_bom.obj", 8, 12, {}},
    {"obj_crlf.obj", 8, 12, {}},
    {"obj_groups.obj", 8, 12, {}},
    {"obj_lines_only.obj", "no faces (no 'f' lines)"},
    {"obj_negative_out_of_range.obj", "face 0 has relative vertex index -9 out of range (only 8 vertices are defined before this line) (line 10)"},
    {"obj_not_an_index.obj", "face 2: bad vertex reference '5.5' (expected v, v/vt, v//vn or v/vt/vn with integer indices) (line 12)"},
    {"obj_out_of_range.obj", "face 1 has vertex index 9 out of range (the file has 8 vertices, valid indices 1..8 or -1..-8) (line 11)"},
    {"obj_quads_and_triangles.obj", 8, 12, {}},
    {"obj_relative.obj", 8, 12, {}},
    {"obj_short_vertex.obj", "vertex 7: expected 'v x y z', got 2 coordinates (line 8)"},
    {"obj_tabs.obj", 8, 12, {}},
    {"obj_two_vertices.obj", "face 6 has 2 vertices; a face needs at least 3 (line 16)"},
    {"obj_vn_only.obj", 8, 12, {}},
    {"obj_vt_only.obj", 8, 12, {}},
    {"obj_vt_vn.obj", 8, 12, {}},
    {"obj_w_and_colours.obj", 8, 12, {}},
    {"obj_zero_index.obj", "face 0 has vertex index 0, which is invalid (OBJ indices start at 1) (line 10)"},
    {"off_binary.off", "binary OFF is not supported (only ASCII OFF) (line 1)"},
    {"off_bom.off", 8, 12, {}},
    {"off_comma_decimal.off", "vertex 2 coordinate y: '1,5' is not a number (line 5)"},
    {"off_comment_first.off", 8, 12, {}},
    {"off_counts_on_header_line.off", 8, 12, {}},
    {"off_crlf.off", 8, 12, {}},
    {"off_empty.off", "file is empty"},
    {"off_face_colours.off", 8, 12, {}},
    {"off_index_out_of_range.off", "face 3 has vertex index 8 out of range (8 vertices, valid indices 0..7) (line 14)"},
    {"off_negative_index.off", "face 3 has negative vertex index -6 (line 14)"},
    {"off_short_face.off", "face 3: expected 4 vertex indices, got 3 (line 14)"},
    {"off_too_few_faces.off", "file ends after 6 of 7 faces (line 16)"},
    {"off_too_many_faces.off", "unexpected content after the last face: '4' (line 16)"},
    {"off_whitespace_only.off", "file is empty"},
    {"one_face_flipped.obj", "inconsistent face orientation: faces 4 and 7 run through their shared edge (vertices 2 and 6) in the same direction"},
    {"one_face_flipped.off", "inconsistent face orientation: faces 4 and 7 run through their shared edge (vertices 1 and 5) in the same direction"},
    {"one_face_flipped_ascii.stl", "inconsistent face orientation: facets 4 and 7 run through their shared edge (vertices (1, 0, 0) and (1, 0, 1)) in the same direction"},
    {"one_face_flipped_binary.stl", "inconsistent face orientation: facets 4 and 7 run through their shared edge (vertices (1, 0, 0) and (1, 0, 1)) in the same direction"},
    {"open_box.obj", "open mesh: the edge between vertices 5 and 6 belongs to only one face, face 1 (line 11) (a boundary edge; the surface must be closed)"},
    {"open_box.off", "open mesh: the edge between vertices 4 and 5 belongs to only one face, face 1 (line 12) (a boundary edge; the surface must be closed)"},
    {"open_box_ascii.stl", "open mesh: the edge between vertices (1, 0, 1) and (0, 0, 1) belongs to only one face, facet 3 (line 23) (a boundary edge; the surface must be closed)"},
    {"open_box_binary.stl", "open mesh: the edge between vertices (1, 0, 1) and (0, 0, 1) belongs to only one face, facet 3 (byte offset 234) (a boundary edge; the surface must be closed)"},
    {"pillow.obj", "duplicate faces: face 0 (line 5) and face 1 (line 6) have the same 3 vertices 1, 2 and 3 (in opposite orientations: two coincident walls)"},
    {"pillow.off", "duplicate faces: face 0 (line 6) and face 1 (line 7) have the same 3 vertices 0, 1 and 2 (in opposite orientations: two coincident walls)"},
    {"pillow_ascii.stl", "duplicate faces: facet 0 (line 2) and facet 1 (line 9) have the same 3 vertices (0, 0, 0), (1, 0, 0) and (0, 1, 0) (in opposite orientations: two coincident walls)"},
    {"pillow_binary.stl", "duplicate faces: facet 0 (byte offset 84) and facet 1 (byte offset 134) have the same 3 vertices (0, 0, 0), (1, 0, 0) and (0, 1, 0) (in opposite orientations: two coincident walls)"},
    {"sliver.obj", 9, 14, {}},
    {"sliver.off", 9, 14, {}},
    {"sliver_ascii.stl", 9, 14, {}},
    {"sliver_binary.stl", 9, 14, {}},
    {"stl_binary_count_huge.stl", "binary STL is truncated: the header declares 4294967295 triangles, which need 84 + 50 * 4294967295 = 214748364834 bytes, but the file has 684 bytes and ends before triangle 12; the data holds exactly 12 whole triangles (a wrong count in the header, or a file cut between two triangles) (byte offset 684)"},
    {"stl_binary_count_too_big.stl", "binary STL is truncated: the header declares 13 triangles, which need 84 + 50 * 13 = 734 bytes, but the file has 684 bytes and ends before triangle 12; the data holds exactly 12 whole triangles (a wrong count in the header, or a file cut between two triangles) (byte offset 684)"},
    {"stl_binary_count_too_small.stl", "binary STL has trailing bytes: the header declares 11 triangles, which need 84 + 50 * 11 = 634 bytes, but the file has 684; the size fits 12 triangles, so the header's count is wrong (byte offset 634)"},
    {"stl_binary_count_zero.stl", "no faces: the binary STL header declares 0 triangles, but the file has 600 bytes after the header; the size fits 12 triangles, so the header's count is wrong (byte offset 80)"},
    {"stl_binary_cube.stl", 8, 12, {}},
    {"stl_binary_header_only.stl", "binary STL is truncated: the header declares 12 triangles, which need 84 + 50 * 12 = 684 bytes, but the file has 84 bytes and ends before triangle 0 (byte offset 84)"},
    {"stl_binary_short_header.stl", "binary STL is truncated: 60 bytes, but the header alone needs 84 (byte offset 60)"},
    {"stl_binary_solid_header.stl", 8, 12, {}},
    {"stl_binary_solid_no_nul_truncated.stl", "binary STL is truncated: the header declares 16843020 triangles, which need 84 + 50 * 16843020 = 842151084 bytes, but the file has 600 bytes and ends inside triangle 10 (byte offset 600)"},
    {"stl_binary_truncated.stl", "binary STL is truncated: the header declares 12 triangles, which need 84 + 50 * 12 = 684 bytes, but the file has 500 bytes and ends inside triangle 8 (byte offset 500)"},
    {"stl_binary_truncated_solid_header.stl", "binary STL is truncated: the header declares 12 triangles, which need 84 + 50 * 12 = 684 bytes, but the file has 500 bytes and ends inside triangle 8 (byte offset 500)"},
    {"stl_bom.stl", 8, 12, {}},
    {"stl_crlf.stl", 8, 12, {}},
    {"stl_empty.stl", "file is empty"},
    {"stl_empty_solid.stl", "no faces (no 'facet' in the ASCII STL)"},
    {"stl_missing_endloop.stl", "facet 0: expected 'vertex' or 'endloop', got 'endfacet' (line 7)"},
    {"stl_named_solid.stl", 8, 12, {}},
    {"stl_nan_normals.stl", 8, 12, {}},
    {"stl_no_endsolid.stl", "file ends before 'endsolid', after 12 facets (line 85)"},
    {"stl_truncated_ascii.stl", "facet 6 vertex 0: expected 'vertex x y z' with 3 coordinates, got 2 (line 46)"},
    {"stl_two_solids.stl", 16, 24, {}},
    {"stl_uppercase.stl", 8, 12, {}},
    {"stl_whitespace_only.stl", "file is empty (only whitespace)"},
    {"t_junction.obj", "open mesh: the edge between vertices 5 and 6 belongs to only one face, face 1 (line 12) (a boundary edge; the surface must be closed)"},
    {"t_junction.off", "open mesh: the edge between vertices 4 and 5 belongs to only one face, face 1 (line 13) (a boundary edge; the surface must be closed)"},
    {"tiny.obj", "object is too small: its bounding-box diagonal is 1.7320508075688771e-11, below the limit 1e-9"},
    {"tiny.off", "object is too small: its bounding-box diagonal is 1.7320508075688771e-11, below the limit 1e-9"},
    {"touching_face_inside.obj", "self-intersecting mesh: faces 3 and 6 intersect (face 3 (line 21), face 6 (line 24))"},
    {"touching_face_inside.off", "self-intersecting mesh: faces 3 and 6 intersect (face 3 (line 22), face 6 (line 25))"},
    {"touching_face_inside_ascii.stl", "self-intersecting mesh: facets 6 and 12 intersect (facet 6 (line 44), facet 12 (line 86))"},
    {"touching_face_inside_binary.stl", "self-intersecting mesh: facets 6 and 12 intersect (facet 6 (byte offset 384), facet 12 (byte offset 684))"},
    {"unwelded.obj", 8, 12, {"merged 16 duplicate vertices (same position as another vertex)"}},
    {"unwelded.off", 8, 12, {"merged 16 duplicate vertices (same position as another vertex)"}},
    {"zero_area_extra.obj", 8, 12, {"removed 1 degenerate (zero-area) face (the first face 12 (line 22)); the mesh stays closed"}},
    {"zero_area_extra.off", 8, 12, {"removed 1 degenerate (zero-area) face (the first face 12 (line 23)); the mesh stays closed"}},
};
// clang-format on

TEST(LoadersMeshes, EveryFileIsListed) {
  std::set<std::string> listed;
  for (const auto& e : kExpected) EXPECT_TRUE(listed.insert(e.file).second) << "listed twice: " << e.file;
  std::set<std::string> present;
  for (const auto& entry : fs::directory_iterator(kDir)) present.insert(entry.path().filename().string());
  EXPECT_EQ(listed, present);
}

TEST(LoadersMeshes, EachFileLoadsOrIsRefusedWithItsMessage) {
  for (const auto& e : kExpected) {
    const std::string path = (kDir / e.file).string();
    try {
      const caging::Object o = caging::load_object(path);
      EXPECT_TRUE(e.valid) << e.file << " loaded, expected: " << e.error;
      EXPECT_EQ(o.dimension, 3) << e.file;
      EXPECT_EQ(o.mesh.vertices.size(), e.vertices) << e.file;
      EXPECT_EQ(o.mesh.triangles.size(), e.triangles) << e.file;
      EXPECT_EQ(o.notes, e.notes) << e.file;
      // Valid objects are closed with a positive volume (validate_mesh orients them outward).
      double volume = 0;
      for (const auto& t : o.mesh.triangles)
        volume += o.mesh.vertices[static_cast<std::size_t>(t[0])].dot(
            o.mesh.vertices[static_cast<std::size_t>(t[1])].cross(o.mesh.vertices[static_cast<std::size_t>(t[2])]));
      EXPECT_GT(volume, 0) << e.file;
    } catch (const caging::InputError& error) {
      EXPECT_FALSE(e.valid) << e.file << " refused: " << error.what();
      EXPECT_EQ(std::string(error.what()), path + ": " + e.error) << e.file;
    }
  }
}

TEST(LoadersMeshes, CliRefusesBrokenFilesWithExitTwoAndOneLine) {
  // One file per kind of problem, spread over the formats (each run starts a process).
  const std::set<std::string> sample = {
      "open_box.off",          "missing_triangle_binary.stl", "internal_wall.obj",
      "cubes_sharing_vertex_ascii.stl", "interpenetrating_binary.stl", "duplicate_face.obj",
      "one_face_flipped.off",  "flat_tetra_ascii.stl",        "coordinate_nan_binary.stl",
      "obj_out_of_range.obj",  "stl_binary_truncated.stl",    "stl_binary_solid_no_nul_truncated.stl"};
  std::size_t ran = 0;
  for (const auto& e : kExpected) {
    if (e.valid || !sample.count(e.file)) continue;
    ++ran;
    const std::string path = (kDir / e.file).string();
    const auto r = caging::test::run("cages '" + path + "'");
    // Defects the conservative repair handles (issue 16) are caged between
    // scan bounds instead, with the precise refusal quoted in a note.
    bool repairable = false;
    for (const char* kind : {"self-intersecting mesh", "open mesh", "non-manifold mesh", "duplicate faces",
                             "inconsistent face orientation"})
      repairable = repairable || e.error.find(kind) != std::string::npos;
    if (repairable) {
      EXPECT_EQ(r.code, 0) << e.file << "\n" << r.err;
      EXPECT_NE(r.err.find("note: " + path + ": refused as it is (" + e.error + "), so repaired: caged between"),
                std::string::npos)
          << e.file << "\n" << r.err;
      continue;
    }
    EXPECT_EQ(r.code, 2) << e.file << "\n" << r.err;
    EXPECT_EQ(r.err, "caging: " + path + ": " + e.error + "\n") << e.file;
    EXPECT_TRUE(r.out.empty()) << e.file << "\n" << r.out;
  }
  EXPECT_EQ(ran, sample.size());
}

}  // namespace
