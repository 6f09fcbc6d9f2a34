// Loaders and validation: every bad case asserts the message (what and where),
// every good case asserts counts, orientation after repair and the notes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "caging/support/error.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/object.h"

namespace {

using caging::InputError;
using caging::Object;

std::string good(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/good/" + name; }
std::string bad(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/bad/" + name; }

/// The message of the InputError thrown by f (fails the test if none is thrown).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

std::string load_error(const std::string& path) {
  return error_of([&] { (void)caging::load_object(path); });
}

#define EXPECT_HAS(message, part) EXPECT_NE((message).find(part), std::string::npos) << "message: " << (message)

/// Asserts a one-line "FILE: ..." message that contains every part.
void expect_message(const std::string& message, const std::string& file, const std::vector<std::string>& parts) {
  EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << "message does not start with the file: " << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  for (const auto& part : parts) EXPECT_HAS(message, part);
}

void expect_bad(const std::string& name, const std::vector<std::string>& parts) {
  expect_message(load_error(bad(name)), bad(name), parts);
}

double signed_area(const std::vector<caging::Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return a / 2;
}

double signed_volume(const caging::TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.vertices[static_cast<std::size_t>(t[0])].dot(
             m.vertices[static_cast<std::size_t>(t[1])].cross(m.vertices[static_cast<std::size_t>(t[2])])) /
         6.0;
  return v;
}

/// Every edge is used exactly twice, once in each direction.
bool closed_and_oriented(const caging::TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]}];
  for (const auto& [e, n] : directed) {
    if (n != 1) return false;
    const auto it = directed.find({e.second, e.first});
    if (it == directed.end() || it->second != 1) return false;
  }
  return true;
}

bool has_note(const Object& o, const std::string& part) {
  for (const auto& n : o.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

// --- binary STL generator ----------------------------------------------------

void put_u32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}
void put_f32(std::string& s, float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  put_u32(s, bits);
}
std::string binary_stl(const std::vector<std::array<std::array<float, 3>, 3>>& triangles, std::uint32_t count,
                       const std::string& header = "binary") {
  std::string s = header;
  s.resize(80, ' ');
  put_u32(s, count);
  for (const auto& t : triangles) {
    for (int k = 0; k < 3; ++k) put_f32(s, 0.0f);
    for (const auto& v : t)
      for (const float c : v) put_f32(s, c);
    s.push_back('\0');
    s.push_back('\0');
  }
  return s;
}
std::vector<std::array<std::array<float, 3>, 3>> tetrahedron() {
  const std::array<float, 3> a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0}, d{0, 0, 1};
  return {{a, c, b}, {a, b, d}, {a, d, c}, {b, c, d}};
}

// ============================================================================
// 2D good
// ============================================================================

TEST(Loaders2D, Square) {
  const Object o = caging::load_object(good("square.json"));
  EXPECT_EQ(o.dimension, 2);
  ASSERT_EQ(o.polygons.size(), 1u);
  EXPECT_EQ(o.polygons[0].size(), 4u);
  EXPECT_EQ(o.vertex_count(), 4);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 1.0);
  EXPECT_TRUE(o.notes.empty());
  EXPECT_EQ(o.source, good("square.json"));
}

TEST(Loaders2D, ClockwiseWithRepeatedVerticesIsRepaired) {
  const Object o = caging::load_object(good("square_cw_repeated.json"));
  ASSERT_EQ(o.polygons.size(), 1u);
  // 7 vertices, two repeated (one consecutive, one closing the ring); the collinear (1, 0) stays.
  EXPECT_EQ(o.polygons[0].size(), 5u);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 4.0);
  bool collinear_kept = false;
  for (const auto& p : o.polygons[0]) collinear_kept |= (p == caging::Vec2(1, 0));
  EXPECT_TRUE(collinear_kept);
  ASSERT_EQ(o.notes.size(), 2u);
  EXPECT_TRUE(has_note(o, "removed 2 repeated consecutive vertices (polygon 0)"));
  EXPECT_TRUE(has_note(o, "reversed 1 clockwise polygon to counter-clockwise (polygon 0)"));
}

TEST(Loaders2D, TwoDisjointPolygons) {
  const Object o = caging::load_object(good("two_squares.json"));
  ASSERT_EQ(o.polygons.size(), 2u);
  EXPECT_EQ(o.vertex_count(), 8);
  for (const auto& p : o.polygons) EXPECT_DOUBLE_EQ(signed_area(p), 1.0);
  EXPECT_TRUE(has_note(o, "reversed 1 clockwise polygon to counter-clockwise (polygon 1)"));
}

TEST(Loaders2D, NonConvexMaze) {
  const Object o = caging::load_object(good("maze.json"));
  ASSERT_EQ(o.polygons.size(), 1u);
  EXPECT_EQ(o.polygons[0].size(), 8u);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 10.0);
}

TEST(Loaders2D, ValidatePolygonsDirectly) {
  Object o;
  o.dimension = 2;
  o.source = "memory";
  o.polygons = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}}};
  caging::validate_polygons(o);
  EXPECT_GT(signed_area(o.polygons[0]), 0.0);
  o.polygons[0][2].y() = std::numeric_limits<double>::quiet_NaN();
  expect_message(error_of([&] { caging::validate_polygons(o); }), "memory",
                 {"polygon 0 vertex 2 coordinate y is not finite"});
}

// ============================================================================
// 2D bad
// ============================================================================

TEST(Loaders2DBad, MissingAndEmptyFile) {
  expect_message(load_error(bad("does_not_exist.json")), bad("does_not_exist.json"), {"does not exist"});
  expect_bad("empty.json", {"file is empty"});
  expect_message(load_error(std::string(CAGING_TEST_DATA_DIR)), CAGING_TEST_DATA_DIR, {"is a directory"});
  expect_bad("unknown.xyz", {"unknown file extension '.xyz'"});
  expect_message(error_of([] { (void)caging::parse_polygon_json("  \n ", "mem.json"); }), "mem.json",
                 {"file is empty"});
}

TEST(Loaders2DBad, MalformedJsonHasLineAndColumn) {
  // Line 2 is ` "polygons": [[[0, 0], [1, 0] [1, 1]]]}`: the '[' at column 31 is unexpected.
  expect_bad("malformed.json", {"malformed JSON", "unexpected '['", "(line 2, column 31)"});
  // Position on line 1 and after several lines, in memory.
  expect_message(error_of([] { (void)caging::parse_polygon_json("{\"a\": x}", "m.json"); }), "m.json",
                 {"malformed JSON", "(line 1, column 7)"});
  expect_message(error_of([] { (void)caging::parse_polygon_json("{\n\n  \"dimension\": 2,\n  ]", "m.json"); }),
                 "m.json", {"malformed JSON", "(line 4, column 3)"});
  expect_message(error_of([] { (void)caging::parse_polygon_json("{\"dimension\": 2", "m.json"); }), "m.json",
                 {"malformed JSON", "line 1"});
}

TEST(Loaders2DBad, Schema) {
  expect_bad("unknown_key.json", {"unknown key \"colour\""});
  expect_bad("wrong_type.json", {"polygon 0 vertex 1 coordinate y must be a number, got a string", "/polygons/0/1"});
  expect_bad("polygons_not_array.json", {"\"polygons\" must be an array", "got a string"});
  expect_bad("missing_polygons.json", {"missing key \"polygons\""});
  expect_bad("dimension3.json", {"\"dimension\" is 3", "2D"});
  expect_bad("duplicate_key.json", {"duplicate key \"polygons\""});
  expect_bad("not_object.json", {"expected a JSON object", "got an array"});
  expect_bad("vertex_three_values.json", {"polygon 0 vertex 1 must be an array [x, y]", "array of 3 values"});
  expect_bad("too_deep.json", {"nested deeper than 16 levels"});
  expect_message(error_of([] { (void)caging::parse_polygon_json(R"({"dimension": 2, "polygons": []})", "m.json"); }),
                 "m.json", {"no polygons"});
}

TEST(Loaders2DBad, Counts) {
  expect_bad("two_vertices.json", {"polygon 1 has 2 vertices", "at least 3"});
  expect_bad("repeated_only.json", {"polygon 0 has only 2 distinct consecutive vertices"});
}

TEST(Loaders2DBad, Values) {
  // JSON cannot hold NaN, but 1e400 overflows to infinity.
  expect_bad("huge_number.json", {"number 1e400 is not finite", "(line 1, column 52)"});
  expect_bad("big_coordinate.json", {"polygon 0 vertex 2 coordinate x is 10000000000000", "1e12"});
  expect_bad("tiny.json", {"too small", "below the limit 1e-9"});
}

TEST(Loaders2DBad, ZeroArea) { expect_bad("zero_area.json", {"polygon 0 has zero area", "collinear"}); }

TEST(Loaders2DBad, SelfIntersecting) {
  expect_bad("self_intersecting.json", {"polygon 0 is self-intersecting: edges 0 and 2 cross",
                                        "edge 0 runs from vertex 0 to vertex 1", "edge 2 from vertex 2 to vertex 3"});
  // Non-adjacent edges touching at a vertex (a pinched polygon) is also a self-intersection.
  expect_bad("pinched.json", {"polygon 0 is self-intersecting: edges 1 and 4 touch"});
  // The boundary doubling back along itself.
  expect_bad("spike.json", {"polygon 0 is self-intersecting: edges 0 and 1 overlap", "doubles back at vertex 1"});
}

TEST(Loaders2DBad, EdgeNumbersRefertoTheFileAfterRepeatedVertices) {
  // Vertex 1 is repeated: the file's edge 1 is empty, the crossing edges are 2 and 4 of the file.
  const char* text = R"({"dimension": 2, "polygons": [[[0, 0], [5, 0], [5, 0], [5, 5], [3, -1], [0, 5]]]})";
  expect_message(error_of([&] { (void)caging::parse_polygon_json(text, "m.json"); }), "m.json",
                 {"edges 0 and 3 cross"});
}

TEST(Loaders2DBad, PolygonsThatOnlyTouch) {
  // Pieces that meet in a point would make a pinched outline: still refused.
  expect_bad("polygons_touch.json", {"polygons 0 and 1 intersect: edge 1 of polygon 0 and edge 0 of polygon 1 touch"});
}

TEST(Loaders2D, OverlappingPolygonsAreTheirUnion) {
  // [0,2]^2 and [1,3]^2 (issue 16: pieces of one object): one polygon of 8
  // vertices and area 4 + 4 - 1 = 7, counter-clockwise.
  const Object o = caging::load_object(good("polygons_overlapping.json"));
  ASSERT_EQ(o.polygons.size(), 1u);
  EXPECT_EQ(o.polygons[0].size(), 8u);
  double area = 0.0;
  const auto& p = o.polygons[0];
  for (std::size_t i = 0; i < p.size(); ++i) area += p[i].x() * p[(i + 1) % p.size()].y() - p[(i + 1) % p.size()].x() * p[i].y();
  EXPECT_DOUBLE_EQ(area / 2.0, 7.0);
  ASSERT_EQ(o.notes.size(), 1u);
  EXPECT_EQ(o.notes[0], "the 2 polygons (8 vertices) overlap: the object is their exact union (1 polygon, 8 vertices)");
}

TEST(Loaders2D, OverlappingPolygonsThatEncloseAHoleGiveAHole) {
  // Four bars overlapping at the corners of a frame: their union is the
  // square [0,4]^2 (area 16) with the hole [1,3]^2 (area 4, clockwise).
  const char* text = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[0,1]], [[3,0],[4,0],[4,4],[3,4]],
                          [[0,3],[4,3],[4,4],[0,4]], [[0,0],[1,0],[1,4],[0,4]]]})";
  const Object o = caging::parse_polygon_json(text, "frame.json");
  ASSERT_EQ(o.polygons.size(), 1u);
  ASSERT_EQ(o.nested.size(), 1u);
  auto area = [](const std::vector<caging::Vec2>& p) {
    double a = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) a += p[i].x() * p[(i + 1) % p.size()].y() - p[(i + 1) % p.size()].x() * p[i].y();
    return a / 2.0;
  };
  EXPECT_DOUBLE_EQ(area(o.polygons[0]), 16.0);
  EXPECT_DOUBLE_EQ(area(o.nested[0].points), -4.0);
  EXPECT_EQ(o.nested[0].level, 1);
  EXPECT_EQ(o.nested[0].file_polygon, -1);  // made by the union, not a polygon of the file
  ASSERT_EQ(o.notes.size(), 1u);
  EXPECT_NE(o.notes[0].find("their exact union (1 polygon with 1 hole,"), std::string::npos) << o.notes[0];
}

// ============================================================================
// 3D good
// ============================================================================

// A closed, outward-oriented mesh of volume 1, loaded without a note.
void expect_clean_unit_mesh(const Object& o, std::size_t vertices, std::size_t triangles) {
  EXPECT_EQ(o.dimension, 3);
  EXPECT_EQ(o.mesh.vertices.size(), vertices);
  EXPECT_EQ(o.mesh.triangles.size(), triangles);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0, 1e-12);
  EXPECT_TRUE(closed_and_oriented(o.mesh));
  EXPECT_TRUE(o.notes.empty());
}

TEST(Loaders3D, CubeOff) {
  const Object o = caging::load_object(good("cube.off"));
  expect_clean_unit_mesh(o, 8, 12);  // 6 quads, fan-triangulated
  EXPECT_EQ(o.vertex_count(), 8);
}

TEST(Loaders3D, InsideOutCubeIsFlipped) {
  const Object o = caging::load_object(good("cube_inside_out.off"));
  EXPECT_EQ(o.mesh.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0, 1e-12);
  EXPECT_TRUE(closed_and_oriented(o.mesh));
  ASSERT_EQ(o.notes.size(), 1u);
  EXPECT_TRUE(has_note(o, "inside out (negative signed volume); flipped"));
}

TEST(Loaders3D, Repairs) {
  const Object o = caging::load_object(good("cube_repairs.off"));
  EXPECT_EQ(o.mesh.vertices.size(), 8u);
  EXPECT_EQ(o.mesh.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0, 1e-12);
  EXPECT_TRUE(closed_and_oriented(o.mesh));
  EXPECT_TRUE(has_note(o, "merged 1 duplicate vertex"));
  EXPECT_TRUE(has_note(o, "merged 1 near-duplicate vertex"));
  EXPECT_TRUE(has_note(o, "ignored 1 unreferenced vertex"));
  EXPECT_TRUE(has_note(o, "removed 1 degenerate (zero-area) face (the first face 6 (line 20))"));
  EXPECT_EQ(o.notes.size(), 4u);
}

TEST(Loaders3D, PolygonsWithCollinearVerticesAreTriangulatedWithoutZeroAreaTriangles) {
  // Two pentagons share vertex 8, the midpoint of edge 1-2: a fan from the first
  // vertex would make a zero-area triangle and, once it is removed, an open mesh.
  expect_clean_unit_mesh(caging::load_object(good("degenerate_closed.off")), 9, 14);  // 3 + 3 for the pentagons, 2 per quad
}

TEST(Loaders3D, TwoComponents) {
  const Object o = caging::load_object(good("two_cubes.off"));
  EXPECT_EQ(o.mesh.vertices.size(), 16u);
  EXPECT_EQ(o.mesh.triangles.size(), 24u);
  EXPECT_NEAR(signed_volume(o.mesh), 2.0, 1e-12);
  EXPECT_TRUE(o.notes.empty());
}

TEST(Loaders3D, ObjQuadsTextureNormalAndRelativeIndices) {
  const Object o = caging::load_object(good("cube_quads.obj"));
  EXPECT_EQ(o.mesh.vertices.size(), 8u);
  EXPECT_EQ(o.mesh.triangles.size(), 12u);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0, 1e-12);
  EXPECT_TRUE(closed_and_oriented(o.mesh));
  EXPECT_TRUE(o.notes.empty());
}

TEST(Loaders3D, AsciiStl) {
  const Object o = caging::load_object(good("tetra_ascii.stl"));
  EXPECT_EQ(o.mesh.vertices.size(), 4u);  // 12 corners shared by position
  EXPECT_EQ(o.mesh.triangles.size(), 4u);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0 / 6.0, 1e-12);
  EXPECT_TRUE(closed_and_oriented(o.mesh));
  EXPECT_TRUE(o.notes.empty());  // sharing corners by position is not a repair in STL
}

TEST(Loaders3D, BinaryStl) {
  const Object o = caging::load_object(good("tetra_binary.stl"));
  EXPECT_EQ(o.mesh.vertices.size(), 4u);
  EXPECT_EQ(o.mesh.triangles.size(), 4u);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0 / 6.0, 1e-7);
  // The generator in this test gives the same object, even with a header that starts with "solid".
  auto tris = tetrahedron();
  const Object p = caging::parse_stl(binary_stl(tris, 4, "solid but binary"), "gen.stl");
  EXPECT_EQ(p.mesh.triangles.size(), 4u);
  EXPECT_NEAR(signed_volume(p.mesh), 1.0 / 6.0, 1e-7);
  // Inside-out binary STL is flipped with a note.
  for (auto& t : tris) std::swap(t[1], t[2]);
  const Object q = caging::parse_stl(binary_stl(tris, 4), "gen.stl");
  EXPECT_NEAR(signed_volume(q.mesh), 1.0 / 6.0, 1e-7);
  EXPECT_TRUE(has_note(q, "flipped"));
}

TEST(Loaders3D, ValidateMeshDirectly) {
  Object o;
  o.dimension = 3;
  o.source = "memory";
  o.mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  o.mesh.triangles = {{{0, 2, 1}}, {{0, 1, 3}}, {{0, 3, 2}}, {{1, 2, 3}}};
  caging::validate_mesh(o);
  EXPECT_NEAR(signed_volume(o.mesh), 1.0 / 6.0, 1e-15);
  o.mesh.triangles[3][1] = 7;
  expect_message(error_of([&] { caging::validate_mesh(o); }), "memory", {"face 3 has vertex index 7 out of range"});
  o.mesh.triangles[3][1] = -2;
  expect_message(error_of([&] { caging::validate_mesh(o); }), "memory", {"face 3 has negative vertex index -2"});
  o.mesh.triangles[3][1] = 2;
  o.mesh.vertices[1].z() = std::numeric_limits<double>::infinity();
  expect_message(error_of([&] { caging::validate_mesh(o); }), "memory", {"vertex 1 coordinate z is not finite"});
}

// ============================================================================
// 3D bad: parsing
// ============================================================================

TEST(Loaders3DBad, EmptyAndWrongFormat) {
  expect_bad("empty.off", {"file is empty"});
  expect_bad("not_off.off", {"not an OFF file", "'OF'", "(line 1)"});
  expect_bad("no_faces.obj", {"no faces"});
  expect_message(error_of([] { (void)caging::parse_off("# only a comment\n", "c.off"); }), "c.off", {"file is empty"});
}

TEST(Loaders3DBad, NotFinite) {
  expect_bad("nan.off", {"vertex 5 coordinate y is not finite", "(line 8)"});
  expect_bad("inf.obj", {"vertex 3 coordinate y is not finite", "(line 4)"});
  expect_bad("nan.stl", {"facet 0 vertex 1 coordinate y is not finite", "(line 5)"});
}

TEST(Loaders3DBad, Limits) {
  expect_bad("too_many.off", {"declares 2000000 vertices, above the limit of 1000000", "(line 2)"});
  expect_bad("big_coordinate.off", {"vertex 7 coordinate z is 10000000000000", "1e12", "(line 10)"});
  expect_bad("tiny.off", {"too small", "below the limit 1e-9"});
}

TEST(Loaders3DBad, Syntax) {
  expect_bad("truncated.off", {"file ends after 5 of 8 vertices"});
  expect_bad("bad_number.off", {"vertex 2 coordinate y: 'abc' is not a number", "(line 5)"});
  expect_bad("face_too_small.off", {"face 1 has 2 vertices", "(line 12)"});
  expect_bad("trailing.off", {"unexpected content after the last face", "(line 17)"});
  expect_bad("bad_ascii.stl", {"facet 0 vertex 2: expected 'vertex x y z' with 3 coordinates, got 2", "(line 6)"});
  expect_bad("bad_reference.obj", {"face 0: bad vertex reference '1/1/1/1'", "(line 4)"});
}

TEST(Loaders3DBad, FaceIndices) {
  expect_bad("negative_index.off", {"face 2 has negative vertex index -1", "(line 13)"});
  expect_bad("bad_index.off", {"face 3 has vertex index 8 out of range", "valid indices 0..7", "(line 14)"});
  expect_bad("bad_index.obj", {"face 2 has vertex index 9 out of range", "the file has 4 vertices", "(line 7)"});
  expect_bad("zero_index.obj", {"face 0 has vertex index 0, which is invalid", "(line 5)"});
  expect_bad("bad_relative.obj", {"face 0 has relative vertex index -4 out of range", "only 3 vertices", "(line 4)"});
}

TEST(Loaders3DBad, BinaryStlSizes) {
  // 4 triangles declared, 3 and a bit present: 84 + 50 * 3 + 10 = 244 bytes.
  expect_bad("truncated.stl", {"binary STL is truncated", "84 + 50 * 4 = 284 bytes", "the file has 244 bytes",
                               "inside triangle 3", "(byte offset 244)"});
  // A header that starts with "solid" does not make a binary file ASCII.
  expect_bad("truncated_solid_header.stl", {"binary STL is truncated", "(byte offset 244)"});
  expect_bad("short.stl", {"header alone needs 84", "(byte offset 50)"});

  const auto tris = tetrahedron();
  expect_message(error_of([&] { (void)caging::parse_stl(binary_stl(tris, 4) + "xy", "g.stl"); }), "g.stl",
                 {"trailing bytes", "(byte offset 284)"});
  expect_message(error_of([&] { (void)caging::parse_stl(binary_stl({}, 0), "g.stl"); }), "g.stl",
                 {"no faces", "(byte offset 80)"});
  // A huge count is rejected from the size alone, before anything is allocated.
  expect_message(error_of([&] { (void)caging::parse_stl(binary_stl(tris, 4000000000u), "g.stl"); }), "g.stl",
                 {"truncated", "4000000000 triangles", "(byte offset 284)"});
  // Non-finite coordinates: facet 2, vertex 1, y is at 84 + 50 * 2 + 12 + 12 + 4 = 212.
  auto nan_tris = tris;
  nan_tris[2][1][1] = std::numeric_limits<float>::quiet_NaN();
  expect_message(error_of([&] { (void)caging::parse_stl(binary_stl(nan_tris, 4), "g.stl"); }), "g.stl",
                 {"facet 2 vertex 1 coordinate y is not finite", "(byte offset 212)"});
  auto inf_tris = tris;
  inf_tris[0][0][2] = std::numeric_limits<float>::infinity();
  expect_message(error_of([&] { (void)caging::parse_stl(binary_stl(inf_tris, 4), "g.stl"); }), "g.stl",
                 {"facet 0 vertex 0 coordinate z is not finite", "(byte offset 104)"});
}

// ============================================================================
// 3D bad: topology and geometry
// ============================================================================

TEST(Loaders3DBad, OpenMesh) {
  // The cube without its top face (4 5 6 7): the first boundary edge is 4-5, in face 1 (0 4 7 3 is face 3).
  expect_bad("open_box.off", {"open mesh", "edge between vertices 4 and 5", "only one face, face 1 (line 12)"});
  // STL vertices have no numbers: the message gives positions.
  expect_bad("open_ascii.stl", {"open mesh", "edge between vertices (0, 1, 0) and (1, 0, 0)", "facet 0 (line 2)"});
}

TEST(Loaders3DBad, DegenerateFaceWhoseRemovalOpensTheMesh) {
  expect_bad("degenerate_open.off", {"open mesh (after removing 1 degenerate face, the first face 6 (line 20))",
                                     "edge between vertices 1 and 2", "face 5 (line 19)"});
  expect_bad("all_degenerate.off", {"all 2 faces are degenerate"});
}

TEST(Loaders3DBad, NonManifold) {
  expect_bad("nonmanifold.off",
             {"non-manifold mesh", "edge between vertices 0 and 1 is shared by 4 faces (0, 1, 4, 5)"});
  expect_bad("nonmanifold_vertex.off",
             {"non-manifold mesh", "2 separate fans of faces meet at vertex 0", "faces 1 and 4"});
}

TEST(Loaders3DBad, InconsistentOrientation) {
  expect_bad("inconsistent.off", {"inconsistent face orientation", "faces 0 and 2", "same direction"});
}

TEST(Loaders3DBad, SelfIntersecting) {
  expect_bad("self_intersecting.off", {"self-intersecting mesh", "intersect"});
  // The two faces named are from the two overlapping cubes (faces 0-5 and 6-11).
  const std::string m = load_error(bad("self_intersecting.off"));
  const auto pos = m.find("faces ");
  ASSERT_NE(pos, std::string::npos);
  int f = -1, g = -1;
  ASSERT_EQ(std::sscanf(m.c_str() + pos, "faces %d and %d", &f, &g), 2) << m;
  EXPECT_LT(f, 6) << m;
  EXPECT_GE(g, 6) << m;
}

TEST(Loaders3DBad, ZeroVolume) { expect_bad("flat.off", {"zero volume", "flat", "face 0"}); }

TEST(Loaders3DBad, NestedComponents) {
  expect_bad("nested.off",
             {"the component containing face 6 (line 25) is inside the component containing face 0 (line 19)",
              "inaccessible hole"});
}

TEST(LoadersLimits, FileSizeIsCheckedBeforeReading) {
  // A sparse file just above 256 MiB: rejected from its size, nothing is read.
  const auto dir = std::filesystem::temp_directory_path() / "caging_test_loaders";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "huge.off").string();
  { std::ofstream(path) << "OFF\n"; }
  std::filesystem::resize_file(path, caging::kMaxInputFileBytes + 1);
  expect_message(load_error(path), path, {"file is 268435457 bytes, above the limit of 268435456 bytes (256 MiB)"});
  std::filesystem::remove(path);
}

TEST(LoadersLimits, BinaryStlTriangleCountIsCheckedBeforeAllocating) {
  const std::uint32_t count = static_cast<std::uint32_t>(caging::kMaxInputFaces) + 1;
  std::string bytes(84 + 50 * static_cast<std::size_t>(count), '\0');
  for (int k = 0; k < 4; ++k) bytes[80 + static_cast<std::size_t>(k)] = static_cast<char>((count >> (8 * k)) & 0xff);
  expect_message(error_of([&] { (void)caging::parse_stl(bytes, "big.stl"); }), "big.stl",
                 {"declares 1000001 triangles, above the limit of 1000000", "(byte offset 80)"});
}

TEST(LoadersLimits, ValidationIsIdempotent) {
  Object o = caging::load_object(good("cube_repairs.off"));
  const auto notes = o.notes.size();
  const auto mesh = o.mesh;
  caging::validate_mesh(o);
  EXPECT_EQ(o.notes.size(), notes);
  EXPECT_EQ(o.mesh.vertices, mesh.vertices);
  EXPECT_EQ(o.mesh.triangles, mesh.triangles);
  Object p = caging::load_object(good("square_cw_repeated.json"));
  const auto polygons = p.polygons;
  caging::validate_polygons(p);
  EXPECT_EQ(p.notes.size(), 2u);
  EXPECT_EQ(p.polygons, polygons);
}

// ============================================================================
// Robustness: no crash, only InputError, on corrupted inputs
// ============================================================================

TEST(LoadersRobustness, TruncationsAndByteFlipsNeverCrash) {
  const std::vector<std::string> files = {good("square.json"),    good("maze.json"),       good("cube.off"),
                                          good("cube_quads.obj"), good("tetra_ascii.stl"), good("tetra_binary.stl")};
  std::uint32_t state = 12345;
  auto next = [&] { return state = state * 1664525u + 1013904223u; };
  for (const auto& file : files) {
    std::ifstream in(file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string ext = std::filesystem::path(file).extension().string();
    auto parse = [&](const std::string& s) {
      if (ext == ".json") return caging::parse_polygon_json(s, "f");
      if (ext == ".off") return caging::parse_off(s, "f");
      if (ext == ".obj") return caging::parse_obj(s, "f");
      return caging::parse_stl(s, "f");
    };
    int accepted = 0;
    for (std::size_t cut = 0; cut <= text.size(); ++cut) {
      try {
        (void)parse(text.substr(0, cut));
        ++accepted;
      } catch (const InputError&) {
      }
    }
    EXPECT_GE(accepted, 1) << file;  // at least the whole file
    const char replacements[] = {'0', '9', '-', ' ', '\n', '/', '[', ']', ',', 'x', '\0', '\xff', 'e', '.'};
    for (int trial = 0; trial < 400; ++trial) {
      std::string s = text;
      const int flips = 1 + static_cast<int>(next() % 3);
      for (int k = 0; k < flips; ++k) s[next() % s.size()] = replacements[next() % sizeof replacements];
      try {
        const Object o = parse(s);
        if (o.dimension == 2) {
          for (const auto& p : o.polygons) EXPECT_GT(signed_area(p), 0.0);
        } else {
          EXPECT_GT(signed_volume(o.mesh), 0.0);
          EXPECT_TRUE(closed_and_oriented(o.mesh));
        }
      } catch (const InputError&) {
      }
    }
  }
}

}  // namespace
