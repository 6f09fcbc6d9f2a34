// Hole cages (issue 16): a finger in a hole of a 2D object cages it at every
// dispersion; the run reports one hole cage per hole, queries with a finger in
// a hole answer caged and unbounded, and the cages with every finger outside
// are those of the object with its holes filled.
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "caging/io/result_json.h"
#include "caging/run/caging_run.h"
#include "caging/support/error.h"
#include "support/run_of.h"
#include "support/scratch_cli.h"

namespace caging {
namespace {

std::string good(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/good/" + name; }
std::string bad(const std::string& name) { return std::string(CAGING_TEST_DATA_DIR) + "/bad/" + name; }

constexpr const char* kRingOutline = R"({"dimension": 2, "polygons": [[[0, 0], [4, 0], [4, 4], [0, 4]]]})";
constexpr const char* kKeyRingOutline =
    R"({"dimension": 2, "polygons": [[[0, 0], [6, 0], [6, 1], [9, 1], [9, 2], [6, 2], [6, 6], [0, 6]]]})";

using test::RunOf;

Placement placement(std::initializer_list<double> xy) {
  Placement p;
  const std::vector<double> v(xy);
  for (std::size_t i = 0; i + 1 < v.size(); i += 2) p.push_back(Eigen::Vector2d(v[i], v[i + 1]));
  return p;
}

// The cages with every finger outside: the same sets, values and representatives.
void expect_same_outer_cages(const CageResult& a, const CageResult& b) {
  ASSERT_EQ(a.solution_sets.size(), b.solution_sets.size());
  for (std::size_t k = 0; k < a.solution_sets.size(); ++k) {
    EXPECT_EQ(a.solution_sets[k].mode, b.solution_sets[k].mode) << k;
    EXPECT_DOUBLE_EQ(a.solution_sets[k].critical_value, b.solution_sets[k].critical_value) << k;
    EXPECT_DOUBLE_EQ(a.solution_sets[k].quality, b.solution_sets[k].quality) << k;
  }
  EXPECT_EQ(a.stats.workspace_cells, b.stats.workspace_cells);
  EXPECT_EQ(a.stats.configuration_cells, b.stats.configuration_cells);
}

TEST(HoleCages, RingReportsOneHoleCageUnbounded) {
  const RunOf r(good("ring_square.json"), {});
  const CageResult& result = r.run.result();
  ASSERT_EQ(result.hole_cages.size(), 1u);
  const HoleCage& h = result.hole_cages[0];
  EXPECT_EQ(h.hole, 0);
  EXPECT_EQ(h.file_polygon, 1);
  EXPECT_EQ(h.fingers, (std::vector<int>{1, 2}));
  EXPECT_DOUBLE_EQ(h.point.x(), 2.0);
  EXPECT_DOUBLE_EQ(h.point.y(), 2.0);
  EXPECT_DOUBLE_EQ(h.clearance, 1.0);
  const Json j = cages_to_json(result, "ring", false);
  ASSERT_EQ(j["hole_cages"].size(), 1u);
  EXPECT_TRUE(j["hole_cages"][0]["critical_value"].is_null());
  EXPECT_EQ(j["hole_cages"][0]["unbounded"], true);
  EXPECT_EQ(j["hole_cages"][0]["hole"], 0);
  EXPECT_EQ(j["hole_cages"][0]["polygon"], 1);
  const std::string table = format_cage_table(r.scene, result);
  EXPECT_NE(table.find("hole 0 (polygon 1): caged, unbounded, with any of fingers 1, 2 in it, e.g. at (2, 2), "
                       "clearance 1"),
            std::string::npos)
      << table;
}

TEST(HoleCages, OuterCagesAreThoseOfTheFilledOutline) {
  // The maze with the hole [7.6,8.6]x[6.2,7.2] in its solid: the maze's 31
  // squeezing and 23 stretching sets, value for value (two fingers, both modes).
  const RunOf with_hole(good("maze_with_hole.json"), {});
  const RunOf maze(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/maze.json", {});
  ASSERT_EQ(maze.run.result().solution_sets.size(), 54u);
  expect_same_outer_cages(with_hole.run.result(), maze.run.result());
  EXPECT_EQ(dump_json(cages_to_json(maze.run.result(), "x", false)),
            [&] {
              Json j = cages_to_json(with_hole.run.result(), "x", false);
              EXPECT_EQ(j["hole_cages"].size(), 1u);
              j.erase("hole_cages");
              return dump_json(j);
            }());
  // The ring and the key ring against their outlines (no cage outside either, and no hole cage without a hole).
  for (const auto& [holed, outline] : {std::pair{good("ring_square.json"), kRingOutline},
                                       std::pair{good("key_ring.json"), kKeyRingOutline}}) {
    const RunOf a(holed, {});
    const RunOf b(test::write("outline.json", outline), {});
    SCOPED_TRACE(holed);
    expect_same_outer_cages(a.run.result(), b.run.result());
    EXPECT_TRUE(b.run.result().hole_cages.empty());
  }
  // n-finger squeezing (three fingers, adj2): the star with a hole at its centre
  // has the star's sets.
  CageRequest three;
  three.fingers = 3;
  nlohmann::json star =
      nlohmann::json::parse(test::slurp(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/star.json"));
  star["polygons"].push_back(nlohmann::json::parse("[[-0.3,-0.3],[0.3,-0.3],[0.3,0.3],[-0.3,0.3]]"));
  const std::string holed_star = star.dump();
  const RunOf s3(test::write("star_hole.json", holed_star), three);
  const RunOf f3(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/star.json", three);
  ASSERT_FALSE(f3.run.result().solution_sets.empty());
  expect_same_outer_cages(s3.run.result(), f3.run.result());
  ASSERT_EQ(s3.run.result().hole_cages.size(), 1u);
  EXPECT_EQ(s3.run.result().hole_cages[0].fingers, (std::vector<int>{1, 2, 3}));
  EXPECT_DOUBLE_EQ(s3.run.result().hole_cages[0].clearance, 0.3);
}

TEST(HoleCages, QueryWithAFingerInTheHoleIsCagedUnbounded) {
  const RunOf r(good("ring_square.json"), {});
  const auto a = r.run.query(placement({2, 2, 10, 10}));
  EXPECT_TRUE(a.squeeze.caged);
  EXPECT_TRUE(a.stretch.caged);
  EXPECT_EQ(*a.squeeze.critical_value, std::numeric_limits<double>::infinity());
  EXPECT_EQ(*a.stretch.critical_value, -std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(a.squeeze.dispersion, std::sqrt(128.0));
  ASSERT_EQ(a.in_holes.size(), 1u);
  EXPECT_EQ(a.in_holes[0].finger, 1);
  EXPECT_EQ(a.in_holes[0].hole, 0);
  EXPECT_EQ(a.in_holes[0].file_polygon, 1);
  EXPECT_EQ(format_query_answer(a),
            "squeeze: caged, unbounded, finger 1 in hole 0 (polygon 1), dispersion 11.3137\n"
            "stretch: caged, unbounded, finger 1 in hole 0 (polygon 1), dispersion 11.3137\n");
  const Json j = query_to_json(placement({2, 2, 10, 10}), a);
  EXPECT_TRUE(j["squeeze"]["critical_value"].is_null());
  EXPECT_EQ(j["squeeze"]["unbounded"], true);
  EXPECT_EQ(j["stretch"]["unbounded"], true);
  EXPECT_EQ(j["in_holes"][0]["finger"], 1);

  // Finger 2 in the hole, on its boundary, both fingers in it.
  EXPECT_EQ(r.run.query(placement({-1, 2, 1.5, 2.5})).in_holes.at(0).finger, 2);
  EXPECT_EQ(r.run.query(placement({-1, 2, 3, 2})).in_holes.at(0).finger, 2);  // touching the hole's wall
  EXPECT_EQ(r.run.query(placement({1.5, 1.5, 2.5, 2.5})).in_holes.size(), 2u);
  // The other finger inside the solid: bad input, as for any query.
  EXPECT_THROW((void)r.run.query(placement({2, 2, 0.5, 0.5})), InputError);
  // Both outside: the roadmaps' answer, the same as the filled square's.
  const RunOf filled(test::write("outline_q.json", kRingOutline), {});
  for (const auto& p : {placement({-0.5, 2, 4.5, 2}), placement({-1, -1, 6, 6}), placement({2, -0.2, 2, 4.3})}) {
    const auto x = r.run.query(p), y = filled.run.query(p);
    EXPECT_TRUE(x.in_holes.empty());
    EXPECT_EQ(x.squeeze.caged, y.squeeze.caged);
    EXPECT_EQ(x.squeeze.critical_value, y.squeeze.critical_value);
    EXPECT_EQ(x.stretch.caged, y.stretch.caged);
  }
}

TEST(HoleCages, NFingerQueryAndGhostFingers) {
  CageRequest three;
  three.fingers = 3;
  const RunOf r(good("holes_and_island.json"), three);
  ASSERT_EQ(r.run.result().hole_cages.size(), 2u);
  const auto a = r.run.query(placement({-1, -1, 9, 3, 13, 7}));
  ASSERT_EQ(a.in_holes.size(), 1u);
  EXPECT_EQ(a.in_holes[0].finger, 2);
  EXPECT_EQ(a.in_holes[0].hole, 1);
  EXPECT_EQ(a.in_holes[0].file_polygon, 2);
  EXPECT_TRUE(a.squeeze.caged);
  // A finger on the island is inside the object.
  EXPECT_THROW((void)r.run.query(placement({-1, -1, 3, 3, 13, 7})), InputError);
}

TEST(HoleCages, DiscFingersNeedTheRoomToFit) {
  CageRequest fits;
  fits.finger_radius = 0.9;
  fits.finger_radius_given = true;
  const RunOf r(good("ring_square.json"), fits);
  ASSERT_EQ(r.run.result().hole_cages.size(), 1u);
  EXPECT_DOUBLE_EQ(r.run.result().hole_cages[0].clearance, 1.0);
  EXPECT_TRUE(r.run.query(placement({2, 2, 10, 10})).squeeze.caged);
  EXPECT_THROW((void)r.run.query(placement({1.5, 2, 10, 10})), InputError);  // 0.5 from the wall: overlaps it
  CageRequest too_big = fits;
  too_big.finger_radius = 1.2;
  const RunOf s(good("ring_square.json"), too_big);
  EXPECT_TRUE(s.run.result().hole_cages.empty());
  ASSERT_FALSE(s.run.notes().empty());
  EXPECT_EQ(s.run.notes().back(), "note: hole 0 is narrower than the finger (clearance 1, finger radius 1.2): no hole cage");
}

TEST(HoleCages, RigidMotionInvariance) {
  // The key ring turned by 90 degrees and moved by (10, 20): x' = 10 - y, y' = 20 + x (exact in doubles).
  const char* moved = R"({"dimension": 2, "polygons": [
    [[10, 20], [10, 26], [9, 26], [9, 29], [8, 29], [8, 26], [4, 26], [4, 20]],
    [[6, 24], [8, 24], [8, 22], [6, 22]]]})";
  const RunOf a(good("key_ring.json"), {});
  const RunOf b(test::write("key_ring_moved.json", moved), {});
  const auto& ra = a.run.result();
  const auto& rb = b.run.result();
  ASSERT_EQ(ra.solution_sets.size(), rb.solution_sets.size());
  for (std::size_t k = 0; k < ra.solution_sets.size(); ++k)
    EXPECT_NEAR(ra.solution_sets[k].critical_value, rb.solution_sets[k].critical_value, 1e-9) << k;
  ASSERT_EQ(ra.hole_cages.size(), 1u);
  ASSERT_EQ(rb.hole_cages.size(), 1u);
  EXPECT_NEAR(ra.hole_cages[0].clearance, rb.hole_cages[0].clearance, 1e-12);
  // The moved hole's representative is in the moved hole, and the query agrees.
  const Vec2 p = ra.hole_cages[0].point;
  EXPECT_EQ(b.run.query(placement({10 - p.y(), 20 + p.x(), 0, 0})).in_holes.at(0).hole, 0);
}

TEST(HoleCagesCli, CagesQueryAndRefusals) {
  const auto cages = test::run_json("cages " + good("ring_square.json"), "ring.json");
  ASSERT_EQ(cages.code, 0) << cages.err;
  EXPECT_NE(cages.out.find("hole cages: 1"), std::string::npos) << cages.out;
  EXPECT_EQ(cages.json["hole_cages"][0]["fingers"], (nlohmann::json{1, 2}));
  const auto query = test::run_json("query " + good("ring_square.json") + " --placement 2,2,10,10", "q.json");
  ASSERT_EQ(query.code, 0) << query.err;
  EXPECT_NE(query.out.find("squeeze: caged, unbounded, finger 1 in hole 0 (polygon 1)"), std::string::npos)
      << query.out;
  EXPECT_EQ(query.json["squeeze"]["unbounded"], true);
  // The OMPL check has nothing to search for; simulate nothing to shake: both say why (exit 2, one line).
  test::expect_refused_with(test::run("check " + good("ring_square.json") + " --placement 2,2,10,10 --level 5"),
                            {"check: finger 1 is in hole 0 of the object: caged at every dispersion"}, "check");
  for (const auto& [file, part] :
       {std::pair{"hole_crossing_outline.json", "polygons 0 and 2 cross"},
        std::pair{"holes_overlapping.json", "polygons 1 and 2, holes of polygon 0, overlap"},
        std::pair{"hole_touching.json", "polygons 0 and 1 intersect"}}) {
    const auto r = test::run("cages " + bad(file));
    test::expect_refused_with(r, {bad(file) + ": " + part}, file);
  }
}

}  // namespace
}  // namespace caging
