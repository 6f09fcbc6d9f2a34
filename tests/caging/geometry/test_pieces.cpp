// Objects given as pieces (issue 16): OBJ 'o' groups that overlap (the convex
// hulls of collision models), several files, a scene's list. The object is the
// exact union of its pieces; a defect inside one piece is still refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "caging/geometry/loaders.h"
#include "caging/geometry/mesh_booleans.h"
#include "caging/geometry/pieces.h"
#include "caging/io/scene.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/run/caging_run.h"
#include "caging/support/error.h"
#include "support/mesh_volume.h"
#include "support/scratch_cli.h"

namespace {

using caging::InputError;
using caging::Object;
using caging::Vec3;
namespace fs = std::filesystem;
namespace test = caging::test;

const fs::path kReal = fs::path(CAGING_TEST_DATA_DIR) / "real";

// An axis-aligned box as OBJ text: 8 'v' lines and 12 triangles, the vertex
// numbers shifted by `base` (the vertices written before it).
std::string box_obj(const Vec3& lo, const Vec3& hi, int base, const std::string& group) {
  std::ostringstream s;
  if (!group.empty()) s << "o " << group << "\n";
  for (int i = 0; i < 8; ++i)
    s << "v " << ((i & 1) ? hi.x() : lo.x()) << " " << ((i & 2) ? hi.y() : lo.y()) << " "
      << ((i & 4) ? hi.z() : lo.z()) << "\n";
  const int faces[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                            {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  for (const auto& f : faces) s << "f " << base + f[0] + 1 << " " << base + f[1] + 1 << " " << base + f[2] + 1 << "\n";
  return s.str();
}

std::string off_text(const caging::TriangleMesh& m) {
  std::ostringstream s;
  s.precision(17);
  s << "OFF\n" << m.vertices.size() << " " << m.triangles.size() << " 0\n";
  for (const auto& v : m.vertices) s << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return s.str();
}

bool has_note(const Object& o, const std::string& part) {
  for (const auto& n : o.notes)
    if (n.find(part) != std::string::npos) return true;
  return false;
}

TEST(Pieces, OverlappingCubesAreTheirUnion) {
  // [0,2]^3 and [1,3]^3 overlap in [1,2]^3: the union has volume 8 + 8 - 1 = 15.
  const auto path = test::write("two_cubes.obj", box_obj({0, 0, 0}, {2, 2, 2}, 0, "a") +
                                                     box_obj({1, 1, 1}, {3, 3, 3}, 8, "b"));
  const Object o = caging::load_object(path);
  EXPECT_NEAR(test::mesh_volume(o.mesh), 15.0, 1e-12);
  EXPECT_TRUE(has_note(o, "the 2 pieces (24 triangles) overlap or touch: the object is their exact union"));
}

// A union's triangles depend only on its surface: CGAL 5.5's corefinement
// triangulates the faces it splits in an order that follows the heap's
// layout, and the next union of a tree meets those edges, so its flat
// patches are retriangulated canonically (sorted constrained Delaunay). Here
// the same two boxes, each triangulated along its other diagonals, united
// with an overlapping third: identical vertices and triangles.
TEST(Pieces, AUnionIsTheSameWhateverTheTrianglesOfItsPieces) {
  auto box = [](const Vec3& lo, const Vec3& hi, bool other_diagonals) {
    caging::TriangleMesh m;
    for (int i = 0; i < 8; ++i)
      m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
    // Each face as a quad (counter-clockwise from outside), split along one diagonal or the other.
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
      if (other_diagonals) {
        m.triangles.push_back({q[1], q[2], q[3]});
        m.triangles.push_back({q[1], q[3], q[0]});
      } else {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
      }
    }
    return m;
  };
  const auto first = caging::internal::union_of_meshes(
      {box({0, 0, 0}, {2, 2, 1}, false), box({1, 1, 0.5}, {3, 3, 2}, false), box({-1, 0.5, 0.25}, {1.5, 1.5, 0.75}, false)});
  const auto second = caging::internal::union_of_meshes(
      {box({0, 0, 0}, {2, 2, 1}, true), box({1, 1, 0.5}, {3, 3, 2}, true), box({-1, 0.5, 0.25}, {1.5, 1.5, 0.75}, true)});
  EXPECT_EQ(first.vertices, second.vertices);
  EXPECT_EQ(first.triangles, second.triangles);
  // The union itself: volumes 4, 6 and 1.25; pairwise overlaps 0.5, 0.75 and 0.0625, all three 0.0625.
  EXPECT_NEAR(test::mesh_volume(first), 4 + 6 + 1.25 - 0.5 - 0.75 - 0.0625 + 0.0625, 1e-12);
}

TEST(Pieces, NestedPieceIsAbsorbed) {
  const auto path = test::write("nested.obj", box_obj({0, 0, 0}, {4, 4, 4}, 0, "outer") +
                                                  box_obj({1, 1, 1}, {2, 2, 2}, 8, "inner"));
  const Object o = caging::load_object(path);
  EXPECT_NEAR(test::mesh_volume(o.mesh), 64.0, 1e-12);
  EXPECT_EQ(o.mesh.vertices.size(), 8u);
}

TEST(Pieces, DisjointGroupsLoadAsBefore) {
  // No overlap: the file is one valid mesh of two components, loaded as always
  // (same vertices and triangles, no union note).
  const auto path = test::write("apart.obj", box_obj({0, 0, 0}, {1, 1, 1}, 0, "a") +
                                                 box_obj({3, 0, 0}, {4, 1, 1}, 8, "b"));
  const Object o = caging::load_object(path);
  EXPECT_EQ(o.mesh.vertices.size(), 16u);
  EXPECT_EQ(o.mesh.triangles.size(), 24u);
  EXPECT_FALSE(has_note(o, "union"));
  EXPECT_NEAR(test::mesh_volume(o.mesh), 2.0, 1e-12);
}

TEST(Pieces, DefectInsideOnePieceIsStillRefused) {
  // Piece "b" is a box with a face missing: open, so not a piece; the whole
  // file's message (as before) names the open edge.
  std::string b = box_obj({1, 1, 1}, {3, 3, 3}, 8, "b");
  b = b.substr(0, b.rfind("f "));  // drop the last triangle
  const auto path = test::write("open_piece.obj", box_obj({0, 0, 0}, {2, 2, 2}, 0, "a") + b);
  try {
    (void)caging::load_object(path);
    FAIL() << "an open piece was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("open mesh"), std::string::npos) << e.what();
  }
}

TEST(Pieces, SelfIntersectingPieceIsNamed) {
  // Piece "b" is closed but two of its boxes cross (a closed, self-intersecting
  // piece): the message names the piece.
  const std::string b = box_obj({1, 1, 1}, {3, 3, 3}, 8, "b") + box_obj({2, 2, 0}, {4, 4, 4}, 16, "");
  const auto path = test::write("crossing_piece.obj", box_obj({0, 0, 0}, {2, 2, 2}, 0, "a") + b);
  try {
    (void)caging::load_object(path);
    FAIL() << "a self-intersecting piece was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("piece 'o b' (line 22): self-intersecting mesh"), std::string::npos) << what;
  }
}

// The 'o' groups of an OBJ file as files of their own (every file keeps all
// the 'v' lines, so the face lines stay as they are).
std::vector<std::string> split_groups(const fs::path& obj, const std::string& stem) {
  std::istringstream in(test::slurp(obj));
  std::string vertices, line;
  std::vector<std::string> faces;
  while (std::getline(in, line)) {
    if (line.rfind("v ", 0) == 0) vertices += line + "\n";
    if (line.rfind("o ", 0) == 0) faces.emplace_back();
    if (line.rfind("f ", 0) == 0) faces.back() += line + "\n";
  }
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < faces.size(); ++i)
    paths.push_back(test::write(stem + "_" + std::to_string(i) + ".obj", vertices + faces[i]));
  return paths;
}

TEST(Pieces, YcbHullsAreTheUnionOfTheirPieces) {
  struct Case {
    const char* file;
    std::size_t pieces;
  };
  for (const Case c : {Case{"YcbBanana_collision_vhacd.obj", 6}, Case{"YcbMustardBottle_collision_vhacd.obj", 4}}) {
    SCOPED_TRACE(c.file);
    const Object o = caging::load_object((kReal / c.file).string());
    EXPECT_TRUE(has_note(o, "the " + std::to_string(c.pieces) + " pieces")) << o.notes.front();
    const auto files = split_groups(kReal / c.file, c.file);
    ASSERT_EQ(files.size(), c.pieces);
    double largest = 0.0, sum = 0.0;
    for (const auto& f : files) {
      const double v = test::mesh_volume(caging::load_object(f).mesh);
      largest = std::max(largest, v);
      sum += v;
    }
    // The hulls overlap: the union is more than the largest and less than the sum.
    const double united = test::mesh_volume(o.mesh);
    EXPECT_GT(united, largest);
    EXPECT_LT(united, sum * (1 - 1e-6));
    // The pieces given as separate files: the same union.
    const Object from_files = caging::load_object_pieces(files);
    EXPECT_NEAR(test::mesh_volume(from_files.mesh), united, 1e-12 * united);
    EXPECT_EQ(from_files.mesh.triangles.size(), o.mesh.triangles.size());
  }
}

TEST(Pieces, AUnionThatIsNotManifoldIsRefusedWithTheReason) {
  // The power drill's 9 hulls: however they are paired, some union step is
  // not a manifold surface (CGAL's corefinement refuses it). Known limit: the
  // run says so in one line instead of caging a wrong object.
  try {
    (void)caging::load_object((kReal / "YcbPowerDrill_collision_vhacd.obj").string());
    FAIL() << "the drill's hulls now unite: move it to YcbHullsAreTheUnionOfTheirPieces";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the union of the 9 pieces is not a closed manifold surface"),
              std::string::npos)
        << e.what();
    // A defect conservative bounds repair (the run then cages between them, with a note).
    EXPECT_EQ(e.kind(), caging::InputErrorKind::kMeshDefect);
  }
}

// The refusals the automatic repair acts on are typed, not recognised by
// their words: mesh defects (also inside a named piece) are kMeshDefect,
// syntax and other bad input kOther.
TEST(Pieces, MeshDefectsAreTypedRefusals) {
  auto kind_of = [](const std::string& path) {
    try {
      (void)caging::load_object(path);
    } catch (const InputError& e) {
      return e.kind();
    }
    return static_cast<caging::InputErrorKind>(-1);
  };
  const std::string bad = std::string(CAGING_SOURCE_DIR) + "/tests/data/meshes/";
  EXPECT_EQ(kind_of(bad + "duplicate_face.off"), caging::InputErrorKind::kMeshDefect);
  const auto crossing = test::write(
      "crossing_piece.obj",
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\no first\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
      "v 0.2 0.2 -0.5\nv 0.3 0.2 -0.5\nv 0.2 0.3 -0.5\nv 0.25 0.25 2\no second\nf 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n"
      "f 5 7 6\n");
  EXPECT_EQ(kind_of(crossing), caging::InputErrorKind::kMeshDefect);  // piece 'o second': duplicate faces
  const auto syntax = test::write("syntax.off", "OFF\n3 1 0\n0 0 0\n1 0 x\n");
  EXPECT_EQ(kind_of(syntax), caging::InputErrorKind::kOther);
  EXPECT_EQ(InputError("plain").kind(), caging::InputErrorKind::kOther);
}

TEST(Pieces, YcbHullsGiveTheSameCagesAsTheirUnionAsOneFile) {
  const Object hulls = caging::load_object((kReal / "YcbMustardBottle_collision_vhacd.obj").string());
  const auto union_path = test::write("mustard_union.off", off_text(hulls.mesh));
  const Object united = caging::load_object(union_path);
  const auto a = caging::TwoFingerCaging(hulls).result();
  const auto b = caging::TwoFingerCaging(united).result();
  ASSERT_GT(a.solution_sets.size(), 0u);
  ASSERT_EQ(a.solution_sets.size(), b.solution_sets.size());
  for (std::size_t i = 0; i < a.solution_sets.size(); ++i) {
    EXPECT_DOUBLE_EQ(a.solution_sets[i].critical_value, b.solution_sets[i].critical_value);
    EXPECT_DOUBLE_EQ(a.solution_sets[i].quality, b.solution_sets[i].quality);
  }
}

TEST(Pieces, SeveralFilesAreOneObject) {
  const auto a = test::write("piece_a.obj", box_obj({0, 0, 0}, {2, 2, 2}, 0, ""));
  const auto b = test::write("piece_b.obj", box_obj({1, 1, 1}, {3, 3, 3}, 0, ""));
  const Object o = caging::load_object_pieces({a, b});
  EXPECT_NEAR(test::mesh_volume(o.mesh), 15.0, 1e-12);
  EXPECT_TRUE(has_note(o, "the 2 files (24 triangles) overlap or touch"));

  // The same through a scene's list and through the facade's --piece.
  const auto scene_path = test::write("pieces_scene.json", R"({"object": ["piece_a.obj", "piece_b.obj"]})");
  const caging::Scene scene = caging::load_scene(scene_path);
  EXPECT_NEAR(test::mesh_volume(scene.object.mesh), 15.0, 1e-12);
  EXPECT_NE(scene.object_path.find(" + "), std::string::npos);
  caging::CageRequest request;
  request.object = a;
  request.pieces = {b};
  EXPECT_NEAR(test::mesh_volume(caging::load_scene_for(request).object.mesh), 15.0, 1e-12);
  request.object = scene_path;
  EXPECT_THROW((void)caging::load_scene_for(request), InputError);
}

TEST(Pieces, PiecesOfDifferentDimensionsAreRefused) {
  const auto a = test::write("piece_3d.obj", box_obj({0, 0, 0}, {2, 2, 2}, 0, ""));
  const auto b = test::write("piece_2d.json", R"({"dimension": 2, "polygons": [[[0,0],[1,0],[0,1]]]})");
  try {
    (void)caging::load_object_pieces({a, b});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("is 2D, but"), std::string::npos) << e.what();
  }
}

TEST(MinQuality, DropsTheSetsBelowTheThresholdAndCountsThem) {
  caging::CageRequest request;  // the embedded maze: sets of many qualities
  const caging::Scene scene = caging::load_scene_for(request);
  const caging::CagingRun all(scene, request);
  const auto& sets = all.result().solution_sets;
  ASSERT_GT(sets.size(), 4u);
  std::vector<double> q;
  for (const auto& s : sets) q.push_back(s.quality);
  std::sort(q.begin(), q.end());
  const double threshold = (q[q.size() / 2] + q[q.size() / 2 - 1]) / 2.0;
  long expected_dropped = 0;
  for (double v : q) expected_dropped += v < threshold ? 1 : 0;
  ASSERT_GT(expected_dropped, 0);

  char text[64];
  std::snprintf(text, sizeof text, "%.17g", threshold);
  request.min_quality = text;
  const caging::CagingRun some(scene, request);
  ASSERT_TRUE(some.result().quality_filter.has_value());
  EXPECT_EQ(some.result().quality_filter->dropped, expected_dropped);
  EXPECT_EQ(some.result().solution_sets.size(), sets.size() - static_cast<std::size_t>(expected_dropped));
  for (const auto& s : some.result().solution_sets) EXPECT_GE(s.quality, threshold);
  // Kept sets keep their ids and numbers.
  for (const auto& s : some.result().solution_sets) {
    const auto& original = sets[static_cast<std::size_t>(s.id)];
    EXPECT_EQ(original.id, s.id);
    EXPECT_EQ(original.critical_value, s.critical_value);
  }
}

TEST(MinQuality, PercentOfTheRadiusAndBadValues) {
  EXPECT_DOUBLE_EQ(caging::parse_min_quality("2%", 5.0), 0.1);
  EXPECT_DOUBLE_EQ(caging::parse_min_quality("0.25", 5.0), 0.25);
  for (const char* bad : {"", "%", "abc", "1e999", "-1", "1%%", "0.1x"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW((void)caging::parse_min_quality(bad, 1.0), InputError);
  }
}

}  // namespace
