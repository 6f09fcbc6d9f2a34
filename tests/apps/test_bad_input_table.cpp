// One test per row of the bad-input table of shared/RELIABILITY.md, through the
// `caging` program as a user meets it: exit code 2 and one line naming the file,
// the problem and where (or, for the rows that repair, exit 0 and a note saying
// what was repaired). The loaders' own suites test every message in detail.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "caging/geometry/geodesic_sphere.h"
#include "caging/io/result_json.h"
#include "support/scratch_cli.h"

namespace {

using caging::test::CliRun;
using caging::test::expect_refused_with;
using caging::test::run;
using caging::test::scratch;
using caging::test::write;

std::string bad(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/bad/" + name; }
std::string good(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/good/" + name; }
std::string mesh(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/meshes/" + name; }

/// `caging ARGS` exits 2 with exactly one line on stderr, "caging: FILE: ..." holding every part.
void expect_refused(const std::string& args, const std::string& file, const std::vector<std::string>& parts) {
  const CliRun r = run(args);
  expect_refused_with(r, parts, args);
  EXPECT_EQ(r.err.rfind("caging: " + file + ": ", 0), 0u) << args << "\n" << r.err;
}

/// Loading FILE alone: `cages FILE` refuses it.
void expect_file_refused(const std::string& file, const std::vector<std::string>& parts) {
  expect_refused("cages '" + file + "'", file, parts);
}

constexpr const char* kSquare = R"({"dimension": 2, "polygons": [[[0, 0], [1, 0], [1, 1], [0, 1]]]})";

TEST(BadInputTable, EmptyFileNoPolygonsNoFaces) {
  expect_file_refused(bad("empty.json"), {"file is empty"});
  expect_file_refused(mesh("off_empty.off"), {"file is empty"});
  expect_file_refused(mesh("stl_whitespace_only.stl"), {"file is empty"});
  expect_file_refused(write("none.json", R"({"dimension": 2, "polygons": []})"), {"no polygons"});
  expect_file_refused(mesh("obj_lines_only.obj"), {"no faces"});
  expect_file_refused(mesh("stl_empty_solid.stl"), {"no faces"});
  expect_file_refused(write("none.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), {"no faces", "(line 2)"});
}

TEST(BadInputTable, TruncatedBinaryStlAndWrongFormat) {
  expect_file_refused(mesh("stl_binary_truncated.stl"), {"binary STL is truncated", "(byte offset 500)"});
  expect_file_refused(mesh("stl_binary_truncated_solid_header.stl"), {"binary STL is truncated", "(byte offset 500)"});
  expect_file_refused(mesh("stl_binary_count_too_big.stl"),
                      {"declares 13 triangles", "the data holds exactly 12 whole triangles", "(byte offset 684)"});
  expect_file_refused(bad("not_off.off"), {"not an OFF file", "(line 1)"});
  expect_file_refused(bad("unknown.xyz"), {"unknown file extension '.xyz'"});
}

TEST(BadInputTable, FaceIndexOutOfRangeOrNegative) {
  expect_file_refused(mesh("off_index_out_of_range.off"), {"face 3 has vertex index 8 out of range", "(line 14)"});
  expect_file_refused(mesh("off_negative_index.off"), {"face 3 has negative vertex index -6", "(line 14)"});
  expect_file_refused(mesh("obj_out_of_range.obj"), {"face 1 has vertex index 9 out of range", "(line 11)"});
  expect_file_refused(mesh("obj_negative_out_of_range.obj"),
                      {"face 0 has relative vertex index -9 out of range", "(line 10)"});
}

TEST(BadInputTable, NanOrInfAnywhere) {
  expect_file_refused(mesh("coordinate_nan.off"), {"vertex 5 coordinate y is not finite", "(line 8)"});
  expect_file_refused(mesh("coordinate_inf.obj"), {"vertex 6 coordinate y is not finite", "(line 7)"});
  expect_file_refused(mesh("coordinate_nan_ascii.stl"), {"facet 2 vertex 1 coordinate y is not finite", "(line 19)"});
  expect_file_refused(mesh("coordinate_nan_binary.stl"),
                      {"facet 2 vertex 1 coordinate y is not finite", "(byte offset 212)"});
  expect_file_refused(bad("huge_number.json"), {"number 1e400 is not finite", "(line 1, column 52)"});
  // A placement (typed at the prompt) with a non-finite value.
  const auto square = write("square.json", kSquare);
  expect_refused_with(run("query " + square + " --placement 2,0.5,nan,0.5"), {"not finite"}, "a NaN placement");
}

TEST(BadInputTable, AbsurdSizes) {
  expect_file_refused(bad("too_many.off"), {"declares 2000000 vertices, above the limit of 1000000", "(line 2)"});
  expect_file_refused(mesh("coordinate_huge.obj"), {"vertex 6 coordinate y is 1.0000000000000001e+300", "1e12"});
  expect_file_refused(bad("big_coordinate.json"), {"coordinate x is 10000000000000", "1e12"});
  expect_file_refused(mesh("tiny.off"), {"object is too small", "below the limit 1e-9"});
  expect_file_refused(mesh("stl_binary_count_huge.stl"), {"declares 4294967295 triangles", "(byte offset 684)"});
}

TEST(BadInputTable, DuplicateVerticesAreMergedAndSaid) {
  // Each face of the cube has its own 4 corners: 16 of the 24 are merged, with a note.
  const CliRun r = run("cages '" + mesh("unwelded.off") + "' --fingers 9");  // loads, then stops at --fingers
  EXPECT_NE(r.err.find("note: " + mesh("unwelded.off") + ": merged 16 duplicate vertices"), std::string::npos)
      << r.err;
  // 2D: a clockwise square with a repeated vertex loads, and says both repairs.
  const CliRun s = run("cages " + good("square_cw_repeated.json"));
  EXPECT_EQ(s.code, 0) << s.err;
  EXPECT_NE(s.err.find("note: " + good("square_cw_repeated.json") + ": "), std::string::npos) << s.err;
}

TEST(BadInputTable, ZeroAreaFacesRemovedOrRejected) {
  const CliRun r = run("cages '" + mesh("zero_area_extra.off") + "' --fingers 9");
  EXPECT_NE(r.err.find("removed 1 degenerate (zero-area) face (the first face 12 (line 23)); the mesh stays closed"),
            std::string::npos)
      << r.err;
  expect_file_refused(mesh("all_collinear.off"), {"all 3 faces are degenerate (zero area)"});
  expect_file_refused(bad("zero_area.json"), {"polygon 0 has zero area", "collinear"});
}

TEST(BadInputTable, SelfIntersectingPolygonNamesTheEdges) {
  expect_file_refused(bad("self_intersecting.json"), {"polygon 0 is self-intersecting: edges 0 and 2 cross"});
}

/// A mesh refused for a defect the conservative bounds repair (issue 16):
/// caged between them (exit 0), with a note quoting the precise refusal.
void expect_repaired(const std::string& file, const std::vector<std::string>& parts) {
  const CliRun r = run("cages '" + file + "' --mode squeeze");
  EXPECT_EQ(r.code, 0) << file << "\n" << r.err;
  const auto note = r.err.find("note: " + file + ": refused as it is (");
  ASSERT_NE(note, std::string::npos) << r.err;
  const std::string line = r.err.substr(note, r.err.find('\n', note) - note);
  for (const auto& part : parts) EXPECT_NE(line.find(part), std::string::npos) << line;
  EXPECT_NE(line.find("so repaired: caged between conservative bounds: outer P+ = alpha wrap ("), std::string::npos)
      << line;
}

TEST(BadInputTable, NonManifoldOpenOrSelfIntersectingMesh) {
  expect_repaired(mesh("open_box.obj"), {"open mesh", "only one face, face 1 (line 11)", "1 hole closed"});
  expect_repaired(mesh("internal_wall_binary.stl"), {"non-manifold mesh", "shared by 3 facets"});
  expect_repaired(mesh("cubes_sharing_vertex.off"), {"non-manifold mesh", "meet at vertex 6"});
  expect_repaired(mesh("folded_ascii.stl"), {"self-intersecting mesh", "facets 0 and 2 intersect", "(line 2)"});
  // --repair states it up front; a 2D file is refused for it.
  const CliRun r = run("cages '" + mesh("open_box.obj") + "' --repair --mode squeeze");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: " + mesh("open_box.obj") + ": --repair: caged between conservative bounds"),
            std::string::npos) << r.err;
  expect_refused_with(run("cages '" + good("square.json") + "' --repair"), {"--repair: for 3D mesh files"}, "2D");
  expect_refused_with(run("cages '" + mesh("open_box.obj") + "' --max-cells 0"),
                      {"--max-cells: must be a whole number > 0, got 0"}, "--max-cells 0");
  expect_refused_with(run("cages '" + mesh("open_box.obj") + "' --tolerance -1"), {"--tolerance"}, "negative");
}

TEST(BadInputTable, DenseMeshIsCagedBetweenBoundsWithANote) {
  // A clean sphere of 5,120 triangles, over --max-cells 300.
  const caging::GeodesicSphere g = caging::geodesic_sphere(4);
  std::string off = "OFF\n" + std::to_string(g.directions.size()) + " " + std::to_string(g.triangles.size()) + " 0\n";
  for (const auto& v : g.directions)
    off += std::to_string(v.x()) + " " + std::to_string(v.y()) + " " + std::to_string(v.z()) + "\n";
  for (const auto& t : g.triangles)
    off += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
  const std::string file = write("dense_sphere.off", off);
  const CliRun r = run("cages '" + file + "' --max-cells 300 --mode squeeze");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("note: " + file + ": 5120 triangles (at least about as many cells), more than --max-cells 300: "
                       "caged between conservative bounds: outer P+ = alpha wrap ("),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("shape bounds: inner"), std::string::npos) << r.out;
}

TEST(BadInputTable, InvertedOrientationIsRepairedAndSaid) {
  const CliRun r = run("cages '" + mesh("inside_out.obj") + "' --fingers 9");
  EXPECT_NE(r.err.find("note: " + mesh("inside_out.obj") + ": the mesh was inside out"), std::string::npos) << r.err;
  expect_repaired(mesh("one_face_flipped.off"), {"inconsistent face orientation", "faces 4 and 7"});
}

TEST(BadInputTable, SceneJsonSyntaxTypeUnknownOrMissingKey) {
  write("obj.json", kSquare);
  const auto syntax = write("s1.json", "{\n  \"object\": \"obj.json\",\n  \"fingers\": 3,\n}\n");
  expect_file_refused(syntax, {"malformed JSON", "(line 4, column 1)"});
  const auto type = write("s2.json", "{\n  \"object\": \"obj.json\",\n  \"fingers\": \"three\"\n}\n");
  expect_file_refused(type, {"key 'fingers': expected an integer from 2 to 8", "(line 3, column 3)"});
  const auto unknown = write("s3.json", "{\"object\": \"obj.json\",\n\n   \"fingerz\": 3}\n");
  expect_file_refused(unknown, {"unknown key 'fingerz'", "(line 3, column 4)"});
  const auto missing = write("s4.json", "{\"object\": {\"inner\": \"obj.json\"}}\n");
  expect_file_refused(missing, {"key 'object': shape bounds need file names \"inner\" and \"outer\""});
}

TEST(BadInputTable, FingerPlacementInsideTheObjectOrWrongCoordinates) {
  const auto square = write("square.json", kSquare);
  expect_refused_with(run("query " + square + " --placement 0.5,0.5,2,0.5"), {"finger 1 is inside the object"},
                      "a finger inside");
  expect_refused_with(run("query " + square + " --placement 2,0.5,-1"), {"3 numbers given, expected 4"},
                      "3 coordinates");
  const auto many = write("placements.json", "[[[2, 0.5], [-1, 0.5]], [[2, 0.5], [0.5, 0.5]]]");
  expect_refused_with(run("query " + square + " --placements " + many),
                      {"placement 1: placement: finger 2 is inside the object"}, "a placements file");
}

TEST(BadInputTable, NanInAnyOutputFailsLoudly) {
  // nlohmann::json would write NaN as null: dump_json refuses, naming where it is.
  caging::Json j;
  j["cages"] = {1.0, std::numeric_limits<double>::quiet_NaN()};
  try {
    (void)caging::dump_json(j);
    ADD_FAILURE() << "NaN was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("non-finite number at $.cages[1]"), std::string::npos) << e.what();
  }
  j["cages"] = {1.0, -std::numeric_limits<double>::infinity()};
  EXPECT_THROW((void)caging::dump_json(j), std::runtime_error);
}

}  // namespace
