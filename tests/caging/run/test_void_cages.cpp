// Enclosed voids in 3D (issue 16): a shell inside another facing into the
// space it bounds is a void; the loader keeps it apart (the object's mesh has
// it filled), a finger in it cages the object at every dispersion (one void
// cage per void, queries answer caged and unbounded), the cages outside are
// those of the filled object (the culled box with a void in a wall), and the
// other nestings are refused.
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "caging/geometry/loaders.h"
#include "caging/geometry/voids.h"
#include "caging/io/result_json.h"
#include "caging/run/caging_run.h"
#include "caging/support/error.h"
#include "support/run_of.h"
#include "support/scratch_cli.h"

namespace caging {
namespace {

// The six quads of the box [lo, hi]^3 (vertices from `base`), outward or inward.
std::string box_faces(int base, bool outward) {
  const int q[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {0, 4, 7, 3}, {1, 2, 6, 5}};
  std::string out;
  for (const auto& f : q) {
    out += "4";
    for (int k = 0; k < 4; ++k) out += " " + std::to_string(base + f[outward ? k : 3 - k]);
    out += "\n";
  }
  return out;
}

std::string box_vertices(const Vec3& lo, const Vec3& hi) {
  std::string out;
  for (int z = 0; z < 2; ++z)
    for (const auto& [x, y] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{1, 1}, std::pair{0, 1}}) {
      const Vec3 p(x ? hi.x() : lo.x(), y ? hi.y() : lo.y(), z ? hi.z() : lo.z());
      out += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
    }
  return out;
}

// The box [-1, 1]^3, and inside it the box [ilo, ihi] facing inward (a void) or outward.
std::string boxes_off(const Vec3& ilo, const Vec3& ihi, bool inner_inward) {
  return "OFF\n16 12 0\n" + box_vertices(Vec3(-1, -1, -1), Vec3(1, 1, 1)) + box_vertices(ilo, ihi) +
         box_faces(0, true) + box_faces(8, !inner_inward);
}

const std::string kHollowBox = boxes_off(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), true);
const std::string kSolidBox = "OFF\n8 6 0\n" + box_vertices(Vec3(-1, -1, -1), Vec3(1, 1, 1)) + box_faces(0, true);

double volume(const TriangleMesh& m) {
  double v = 0.0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
  return v;
}

using test::RunOf;

TEST(Voids, HollowBoxLoadsWithOneVoidAndTheBoxFilled) {
  const Object o = parse_off(kHollowBox, "hollow.off");
  EXPECT_EQ(o.mesh.vertices.size(), 8u);
  EXPECT_EQ(o.mesh.triangles.size(), 12u);
  EXPECT_NEAR(volume(o.mesh), 8.0, 1e-12);
  ASSERT_EQ(o.voids.size(), 1u);
  EXPECT_EQ(o.voids[0].triangles.size(), 12u);
  EXPECT_NEAR(volume(o.voids[0]), 1.0, 1e-12);  // the void's region, outward from it
  ASSERT_EQ(o.notes.size(), 1u);
  EXPECT_NE(o.notes[0].find("1 enclosed void (the component containing face 6"), std::string::npos) << o.notes[0];
  // Point location and the representative.
  EXPECT_EQ(void_containing(o.voids, Vec3(0.1, -0.2, 0.3)), 0);
  EXPECT_EQ(void_containing(o.voids, Vec3(0.5, 0, 0)), 0);  // on its boundary: closed
  EXPECT_EQ(void_containing(o.voids, Vec3(0.75, 0, 0)), -1);
  EXPECT_TRUE(strictly_inside_mesh(o.mesh, Vec3(0.75, 0, 0)));
  EXPECT_FALSE(strictly_inside_mesh(o.mesh, Vec3(1.5, 0, 0)));
  const VoidCage c = void_representative(o.voids, 0);
  EXPECT_NEAR(c.point.norm(), 0.0, 1e-12);
  EXPECT_NEAR(c.clearance, 0.5, 1e-12);
  EXPECT_NEAR(void_clearance(o.voids[0], Vec3(0.25, 0, 0)), 0.25, 1e-12);
  // The solid box has none.
  EXPECT_TRUE(parse_off(kSolidBox, "solid.off").voids.empty());
}

TEST(Voids, OtherNestingsAreRefused) {
  // The inner shell facing outward, as the box around it: not a void.
  try {
    (void)parse_off(boxes_off(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), false), "same.off");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inaccessible hole"), std::string::npos) << e.what();
  }
  // A void shell crossing the outer surface: self-intersecting.
  try {
    (void)parse_off(boxes_off(Vec3(-0.5, -0.5, -0.5), Vec3(1.5, 0.5, 0.5), true), "crossing.off");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("self-intersecting mesh"), std::string::npos) << e.what();
  }
  // A solid box inside the void.
  const std::string island = "OFF\n24 18 0\n" + box_vertices(Vec3(-1, -1, -1), Vec3(1, 1, 1)) +
                             box_vertices(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)) +
                             box_vertices(Vec3(-0.2, -0.2, -0.2), Vec3(0.2, 0.2, 0.2)) + box_faces(0, true) +
                             box_faces(8, false) + box_faces(16, true);
  try {
    (void)parse_off(island, "island.off");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a solid inside an enclosed void is not supported"), std::string::npos)
        << e.what();
  }
}

TEST(VoidCages, HollowBoxReportsOneVoidCageAndAnswersQueries) {
  const RunOf hollow(test::write("hollow_box.off", kHollowBox), {});
  const RunOf solid(test::write("solid_box.off", kSolidBox), {});
  const CageResult& r = hollow.run.result();
  ASSERT_EQ(r.void_cages.size(), 1u);
  EXPECT_EQ(r.void_cages[0].void_index, 0);
  EXPECT_EQ(r.void_cages[0].fingers, (std::vector<int>{1, 2}));
  EXPECT_NEAR(r.void_cages[0].clearance, 0.5, 1e-12);
  EXPECT_TRUE(solid.run.result().void_cages.empty());
  // Outside, the same cages as the solid box (none: it is convex).
  EXPECT_EQ(r.solution_sets.size(), solid.run.result().solution_sets.size());
  EXPECT_EQ(r.stats.workspace_cells, solid.run.result().stats.workspace_cells);
  const Json j = cages_to_json(r, "hollow", false);
  ASSERT_EQ(j["void_cages"].size(), 1u);
  EXPECT_EQ(j["void_cages"][0]["unbounded"], true);
  EXPECT_TRUE(j["void_cages"][0]["critical_value"].is_null());
  EXPECT_NE(format_cage_table(hollow.scene, r).find("void 0: caged, unbounded, with any of fingers 1, 2 in it, e.g. at (0, 0, 0), clearance 0.5"),
            std::string::npos)
      << format_cage_table(hollow.scene, r);
  // A finger in the void: caged at every dispersion.
  const Placement in_void{Vec3(0.1, 0, 0), Vec3(3, 0, 0)};
  const auto a = hollow.run.query(in_void);
  ASSERT_EQ(a.in_holes.size(), 1u);
  EXPECT_TRUE(a.in_holes[0].in_void);
  EXPECT_EQ(a.in_holes[0].finger, 1);
  EXPECT_EQ(a.in_holes[0].hole, 0);
  EXPECT_TRUE(a.squeeze.caged);
  EXPECT_EQ(*a.squeeze.critical_value, std::numeric_limits<double>::infinity());
  EXPECT_EQ(*a.stretch.critical_value, -std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(a.squeeze.dispersion, 2.9);
  EXPECT_EQ(format_query_answer(a).substr(0, 48), "squeeze: caged, unbounded, finger 1 in void 0, d");
  EXPECT_EQ(query_to_json(in_void, a)["in_voids"][0]["void"], 0);
  // The other finger inside the solid: bad input; both outside: the filled box's answer.
  EXPECT_THROW((void)hollow.run.query(Placement{Vec3(0, 0, 0), Vec3(0.75, 0, 0)}), InputError);
  const Placement outside{Vec3(-2, 0, 0), Vec3(2, 0, 0)};
  const auto x = hollow.run.query(outside), y = solid.run.query(outside);
  EXPECT_TRUE(x.in_holes.empty());
  EXPECT_EQ(x.squeeze.caged, y.squeeze.caged);
  EXPECT_EQ(x.stretch.caged, y.stretch.caged);
}

TEST(VoidCages, HollowWallOfTheCulledBoxKeepsItsOuterCages) {
  // The culled box (a 7 x 5 x 3 box hollowed through a window on top: 5
  // squeezing sets and 1 stretching) with a 0.3 x 2 x 1 void in its 0.5-thick
  // wall at x in [3, 3.5]: the culled box's sets, value for value, and one
  // void cage of clearance 0.15.
  const std::string culled = test::slurp(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/culled.off");
  const auto header = culled.find("33 62 0\n");
  const auto faces = culled.find("3 32 1 0");
  ASSERT_NE(header, std::string::npos);
  ASSERT_NE(faces, std::string::npos);
  const std::string hollow_wall = "OFF\n41 68 0\n" + culled.substr(header + 8, faces - header - 8) +
                                  box_vertices(Vec3(3.1, -1, 1), Vec3(3.4, 1, 2)) + culled.substr(faces) +
                                  box_faces(33, false);
  const RunOf hollow(test::write("culled_hollow_wall.off", hollow_wall), {});
  const RunOf solid(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/culled.off", {});
  const auto& a = hollow.run.result().solution_sets;
  const auto& b = solid.run.result().solution_sets;
  ASSERT_EQ(b.size(), 6u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].mode, b[k].mode) << k;
    EXPECT_DOUBLE_EQ(a[k].critical_value, b[k].critical_value) << k;
  }
  ASSERT_EQ(hollow.run.result().void_cages.size(), 1u);
  EXPECT_NEAR(hollow.run.result().void_cages[0].clearance, 0.15, 1e-12);
  EXPECT_EQ(void_containing(hollow.scene.object.voids, hollow.run.result().void_cages[0].point), 0);
}

TEST(VoidCagesCli, CagesAndRefusals) {
  const auto cages = test::run("cages " + test::write("cli_hollow.off", kHollowBox));
  ASSERT_EQ(cages.code, 0) << cages.err;
  EXPECT_NE(cages.out.find("void cages: 1"), std::string::npos) << cages.out;
  // Loading it as it is (`cages` would cage a defective mesh between repaired bounds, with a note).
  const std::string crossing =
      test::write("cli_crossing.off", boxes_off(Vec3(-0.5, -0.5, -0.5), Vec3(1.5, 0.5, 0.5), true));
  test::expect_refused_with(test::run("simplify " + crossing + " --out " + (test::scratch() / "x.json").string()),
                            {"self-intersecting mesh"}, "a void crossing the outer surface");
  test::expect_refused_with(
      test::run("simplify " + test::write("cli_same.off", boxes_off(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5), false)) +
                " --out " + (test::scratch() / "y.json").string()),
      {"inaccessible hole"}, "a shell inside another facing the same way");
}

}  // namespace
}  // namespace caging
