// Silhouettes (issue 16): the exact projection of a closed mesh along an
// axis, holes included, as a 2D object; and `caging silhouette` writing it
// as a polygon file that `caging cages` takes.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "caging/geometry/holes.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/silhouette.h"
#include "caging/support/error.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace {

using caging::Object;
using caging::Vec2;

std::string good(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/good/" + name; }

using caging::test::signed_area;

void expect_box(const std::vector<Vec2>& ring, double x0, double y0, double x1, double y1) {
  for (const auto& p : ring) {
    EXPECT_TRUE(p.x() == x0 || p.x() == x1 || p.y() == y0 || p.y() == y1) << p.transpose();
    EXPECT_GE(p.x(), x0);
    EXPECT_LE(p.x(), x1);
    EXPECT_GE(p.y(), y0);
    EXPECT_LE(p.y(), y1);
  }
  EXPECT_DOUBLE_EQ(std::abs(signed_area(ring)), (x1 - x0) * (y1 - y0));
}

TEST(Silhouette, CubeIsTheUnitSquareAlongEveryAxis) {
  const Object cube = caging::load_object(good("cube.off"));
  for (char axis : {'x', 'y', 'z'}) {
    const Object s = caging::silhouette(cube, axis);
    ASSERT_EQ(s.polygons.size(), 1u) << axis;
    EXPECT_TRUE(s.nested.empty()) << axis;
    EXPECT_GT(signed_area(s.polygons[0]), 0.0);  // counter-clockwise
    expect_box(s.polygons[0], 0, 0, 1, 1);
    ASSERT_EQ(s.notes.size(), 1u);
    // 12 triangles: the 4 of the two faces facing the axis project, the 8 of the sides are edge-on.
    EXPECT_EQ(s.notes[0].rfind(std::string("silhouette along ") + axis + ": 4 triangles projected (8 triangles seen "
                               "edge-on left out), their union 1 polygon with 0 holes",
                               0),
              0u)
        << s.notes[0];
  }
}

TEST(Silhouette, BoxWithAThroughHoleHasOneHoleFromAbove) {
  const Object frame = caging::load_object(good("frame_box.off"));  // [0,4]^2 x [0,1] minus [1,3]^2 x [0,1]
  const Object top = caging::silhouette(frame, 'z');
  ASSERT_EQ(top.polygons.size(), 1u);
  ASSERT_EQ(top.nested.size(), 1u);
  EXPECT_EQ(top.nested[0].level, 1);
  expect_box(top.polygons[0], 0, 0, 4, 4);
  expect_box(top.nested[0].points, 1, 1, 3, 3);
  EXPECT_DOUBLE_EQ(signed_area(top.nested[0].points), -4.0);  // a hole: clockwise
  EXPECT_EQ(caging::hole_containing(top.nested, Vec2(2, 2)), 0);
  // From the side (along x: the (y, z) plane) the hole is not seen: a 4 x 1 rectangle.
  const Object side = caging::silhouette(frame, 'x');
  ASSERT_EQ(side.polygons.size(), 1u);
  EXPECT_TRUE(side.nested.empty());
  expect_box(side.polygons[0], 0, 0, 4, 1);
}

TEST(Silhouette, RefusesA2DObjectAndABadAxis) {
  const Object ring = caging::load_object(good("ring_square.json"));
  EXPECT_THROW((void)caging::silhouette(ring, 'z'), caging::InputError);
  EXPECT_THROW((void)caging::silhouette(caging::load_object(good("cube.off")), 'w'), caging::InputError);
}

TEST(SilhouetteCli, WritesAPolygonFileThatCagesTakes) {
  const std::string out = (caging::test::scratch() / "frame_top.json").string();
  const auto r = caging::test::run("silhouette " + good("frame_box.off") + " --axis z --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("their union 1 polygon with 1 hole"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("area 12"), std::string::npos) << r.out;  // 16 - 4
  const Object loaded = caging::load_object(out);
  ASSERT_EQ(loaded.polygons.size(), 1u);
  ASSERT_EQ(loaded.nested.size(), 1u);
  const auto cages = caging::test::run_json("cages " + out, "frame_cages.json");
  ASSERT_EQ(cages.code, 0) << cages.err;
  ASSERT_EQ(cages.json["hole_cages"].size(), 1u);
  EXPECT_EQ(cages.json["hole_cages"][0]["clearance"], 1.0);
  // Bad input: exit 2, one line, nothing written.
  const std::string none = (caging::test::scratch() / "none.json").string();
  caging::test::expect_refused_with(
      caging::test::run("silhouette " + good("ring_square.json") + " --axis z --out " + none),
      {"ring_square.json: silhouette: a 3D mesh is needed"}, "a 2D object");
  caging::test::expect_refused_with(caging::test::run("silhouette " + good("cube.off") + " --axis w --out " + none),
                                    {"--axis"}, "a bad axis");
  EXPECT_FALSE(std::filesystem::exists(none));
}

// A scan's defects do not change the union of its projected triangles: a
// mesh refused as a solid is projected as a soup, with a note, not refused.
TEST(SilhouetteCli, ProjectsADefectiveMeshAsASoup) {
  const std::string bad_dir = std::string(CAGING_TEST_DATA_DIR) + "/bad/";
  struct Case {
    std::string file, defect;
    double area;
  };
  // Two unit cubes overlapping in a quarter of their top view; a box without a lid.
  for (const Case& c : {Case{"self_intersecting.off", "self-intersecting", 1.75}, Case{"open_box.off", "open mesh", 1.0}}) {
    const std::string out = (caging::test::scratch() / ("soup_" + c.file + ".json")).string();
    const auto r = caging::test::run("silhouette " + bad_dir + c.file + " --axis z --out " + out);
    ASSERT_EQ(r.code, 0) << c.file << "\n" << r.err;
    EXPECT_NE(r.err.find("is refused as a solid"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.defect), std::string::npos) << r.err;
    const Object loaded = caging::load_object(out);
    ASSERT_EQ(loaded.polygons.size(), 1u) << c.file;
    double twice_area = 0.0;
    const auto& ring = loaded.polygons[0];
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const auto& a = ring[k];
      const auto& b = ring[(k + 1) % ring.size()];
      twice_area += a.x() * b.y() - a.y() * b.x();
    }
    EXPECT_NEAR(std::abs(twice_area) / 2.0, c.area, 1e-12) << c.file;
  }
}

}  // namespace
