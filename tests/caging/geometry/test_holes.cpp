// Polygons with holes (issue 16): a polygon of the file strictly inside
// another is a hole of it, a polygon inside a hole an island, and so on by
// nesting level; orientation normalised per level; the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "caging/geometry/holes.h"
#include "caging/geometry/loaders.h"
#include "caging/support/error.h"
#include "support/test_shapes.h"

namespace {

using caging::InputError;
using caging::Object;
using caging::Vec2;

std::string good(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/good/" + name; }
std::string bad(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/bad/" + name; }

using caging::test::signed_area;

std::string error_of(const std::string& path) {
  try {
    (void)caging::load_object(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(loaded)";
}

TEST(Holes, SquareRingHasOneHole) {
  const Object o = caging::load_object(good("ring_square.json"));
  ASSERT_EQ(o.polygons.size(), 1u);
  ASSERT_EQ(o.nested.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 16.0);      // outline counter-clockwise
  EXPECT_DOUBLE_EQ(signed_area(o.nested[0].points), -4.0);  // hole clockwise
  EXPECT_EQ(o.nested[0].level, 1);
  EXPECT_EQ(o.nested[0].parent, 0);
  EXPECT_EQ(o.nested[0].file_polygon, 1);
  EXPECT_EQ(o.vertex_count(), 8);
  EXPECT_EQ(caging::hole_rings(o.nested), std::vector<int>{0});
  ASSERT_EQ(o.notes.size(), 1u);
  EXPECT_EQ(o.notes[0], "1 hole (polygon 1): polygons inside others, by nesting level");
}

TEST(Holes, OrientationIsNormalisedPerLevel) {
  // The ring given the other way round (outline clockwise, hole counter-clockwise).
  const Object o = caging::parse_polygon_json(
      R"({"dimension": 2, "polygons": [[[0,0],[0,4],[4,4],[4,0]], [[1,1],[3,1],[3,3],[1,3]]]})", "ring_cw.json");
  ASSERT_EQ(o.nested.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 16.0);
  EXPECT_DOUBLE_EQ(signed_area(o.nested[0].points), -4.0);
  ASSERT_EQ(o.notes.size(), 2u);  // the outline's reversal is said, as before holes existed
  EXPECT_EQ(o.notes[0], "reversed 1 clockwise polygon to counter-clockwise (polygon 0)");
}

TEST(Holes, IslandInAHoleIsLevelTwo) {
  // [0,12]x[0,6] with holes [1,5]^2 (given clockwise) and [7,11]x[1,5]
  // (counter-clockwise), and the island [2,4]^2 in the first hole.
  const Object o = caging::load_object(good("holes_and_island.json"));
  ASSERT_EQ(o.polygons.size(), 1u);
  ASSERT_EQ(o.nested.size(), 3u);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 72.0);
  const int levels[] = {1, 1, 2}, parents[] = {0, 0, 0}, files[] = {1, 2, 3};
  const double areas[] = {-16.0, -16.0, 4.0};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(o.nested[k].level, levels[k]) << k;
    EXPECT_EQ(o.nested[k].parent, parents[k]) << k;  // level 1: the outline 0; the island: nested ring 0
    EXPECT_EQ(o.nested[k].file_polygon, files[k]) << k;
    EXPECT_DOUBLE_EQ(signed_area(o.nested[k].points), areas[k]) << k;
  }
  EXPECT_EQ(caging::hole_rings(o.nested), (std::vector<int>{0, 1}));
  EXPECT_EQ(o.notes.back(), "2 holes (polygons 1, 2) and 1 island in a hole (polygon 3): polygons inside others, "
                            "by nesting level");
  // Where a finger is: the first hole off its island, the island, the second hole, the solid.
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(1.5, 1.5)), 0);
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(3, 3)), -1);
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(2, 3)), 0);  // on the island: touching it, in the hole
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(9, 3)), 1);
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(6, 3)), -1);
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(20, 3)), -1);
  EXPECT_DOUBLE_EQ(caging::hole_clearance(o.nested, 0, Vec2(1.5, 1.5)), 0.5);
  EXPECT_DOUBLE_EQ(caging::hole_clearance(o.nested, 1, Vec2(9, 3)), 2.0);
}

TEST(Holes, RepresentativePointsLieInTheirHoles) {
  const Object ring = caging::load_object(good("ring_square.json"));
  const caging::HoleCage r = caging::hole_representative(ring.nested, 0);
  EXPECT_EQ(r.file_polygon, 1);
  EXPECT_DOUBLE_EQ(r.point.x(), 2.0);  // the middle of the diagonal of [1,3]^2
  EXPECT_DOUBLE_EQ(r.point.y(), 2.0);
  EXPECT_DOUBLE_EQ(r.clearance, 1.0);
  const Object o = caging::load_object(good("holes_and_island.json"));
  for (int h = 0; h < 2; ++h) {
    const caging::HoleCage c = caging::hole_representative(o.nested, h);
    EXPECT_EQ(caging::hole_containing(o.nested, c.point), h);
    EXPECT_NEAR(c.clearance, caging::hole_clearance(o.nested, h, c.point), 1e-15);
    EXPECT_GT(c.clearance, h == 0 ? 0.3 : 1.0) << h;  // a ring 1 wide around the island; a 4 x 4 hole
    EXPECT_LE(c.clearance, h == 0 ? 0.5 : 2.0) << h;
  }
}

TEST(Holes, KeyRingLoads) {
  const Object o = caging::load_object(good("key_ring.json"));
  ASSERT_EQ(o.polygons.size(), 1u);
  ASSERT_EQ(o.nested.size(), 1u);
  EXPECT_DOUBLE_EQ(signed_area(o.polygons[0]), 39.0);  // 6 x 6 and the 3 x 1 prong
  EXPECT_DOUBLE_EQ(signed_area(o.nested[0].points), -4.0);
}

TEST(Holes, RigidMotionKeepsTheNesting) {
  // The ring turned by 30 degrees about the origin and moved by (5, -3).
  const double c = std::cos(M_PI / 6), s = std::sin(M_PI / 6);
  auto moved = [&](double x, double y) {
    return "[" + std::to_string(c * x - s * y + 5) + "," + std::to_string(s * x + c * y - 3) + "]";
  };
  const std::string text = "{\"dimension\": 2, \"polygons\": [[" + moved(0, 0) + "," + moved(4, 0) + "," +
                           moved(4, 4) + "," + moved(0, 4) + "], [" + moved(1, 1) + "," + moved(3, 1) + "," +
                           moved(3, 3) + "," + moved(1, 3) + "]]}";
  const Object o = caging::parse_polygon_json(text, "moved.json");
  ASSERT_EQ(o.nested.size(), 1u);
  EXPECT_NEAR(signed_area(o.polygons[0]), 16.0, 1e-4);  // std::to_string rounds to 6 decimals
  EXPECT_NEAR(signed_area(o.nested[0].points), -4.0, 1e-4);
  EXPECT_EQ(caging::hole_containing(o.nested, Vec2(c * 2 - s * 2 + 5, s * 2 + c * 2 - 3)), 0);
}

TEST(HolesBad, HoleCrossingItsOutlineIsRefused) {
  // [0,10]^2 with the hole [2,4]^2 and a polygon crossing the outline's right side.
  EXPECT_EQ(error_of(bad("hole_crossing_outline.json")),
            bad("hole_crossing_outline.json") +
                ": polygons 0 and 2 cross (edge 1 of polygon 0 and edge 0 of polygon 2 cross) and polygon 1 lies "
                "inside polygon 0: in a file with holes polygons must not cross (a hole lies strictly inside its "
                "outer boundary)");
}

TEST(HolesBad, OverlappingHolesAreRefused) {
  EXPECT_EQ(error_of(bad("holes_overlapping.json")),
            bad("holes_overlapping.json") +
                ": polygons 1 and 2, holes of polygon 0, overlap: edge 1 of polygon 1 and edge 0 of polygon 2 cross "
                "(holes must be disjoint; an island in a hole lies strictly inside it)");
}

TEST(HolesBad, HoleTouchingItsOutlineIsRefused) {
  const std::string e = error_of(bad("hole_touching.json"));
  EXPECT_NE(e.find("hole_touching.json: polygons 0 and 1 intersect: edge 0 of polygon 0 and edge "), std::string::npos)
      << e;
  EXPECT_NE(e.find(" touch"), std::string::npos) << e;
}

TEST(HolesBad, DegenerateHoleIsRefused) {
  const std::string e = [] {
    try {
      (void)caging::parse_polygon_json(
          R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,4],[0,4]], [[1,1],[2,2],[3,3]]]})", "flat_hole.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(loaded)");
  }();
  EXPECT_EQ(e, "flat_hole.json: polygon 1 has zero area (all its vertices are collinear)");
}

}  // namespace
