// The report's kept-formation part: the regions of robust and combined sets
// drawn from the roadmaps' cells, the formation's crosses, and `caging
// report --formation` with its cross-check and its bad input.
#include <cmath>
#include <filesystem>

#include <gtest/gtest.h>

#include "caging/geometry/loaders.h"
#include "caging/io/json.h"
#include "caging/reports/finger_regions.h"
#include "caging/reports/formation_figures.h"
#include "caging/reports/image.h"
#include "support/robust_3d_shapes.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace caging::reports {
namespace {

namespace fs = std::filesystem;
using caging::test::scratch;
using caging::test::slurp;

// The slot box of tests/apps/test_cli_robust.cpp: a cavity 3 x 1 under a slot 0.5 wide.
const char* kSlotBox =
    R"({"dimension": 2, "polygons": [[[-2,-1],[2,-1],[2,1],[0.25,1],[0.25,0.5],[1.5,0.5],[1.5,-0.5],[-1.5,-0.5],[-1.5,0.5],[-0.25,0.5],[-0.25,1],[-2,1]]]})";
const char* kCShape = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})";

double outline_length(const FingerRegion& r) {
  double sum = 0.0;
  for (const auto& e : r.outline) sum += (e[1] - e[0]).norm();
  return sum;
}

double area(const FingerRegion& r) {
  double sum = 0.0;
  for (const auto& t : r.triangles)
    sum += 0.5 * std::abs((t[1] - t[0]).x() * (t[2] - t[0]).y() - (t[1] - t[0]).y() * (t[2] - t[0]).x());
  return sum;
}

bool in_region(const FingerRegion& r, const Vec2& p) {
  auto cross = [](const Vec2& a, const Vec2& b, const Vec2& q) {
    return (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x();
  };
  for (const auto& t : r.triangles) {
    const double s = cross(t[0], t[1], t[2]) > 0 ? 1.0 : -1.0;
    if (s * cross(t[0], t[1], p) >= -1e-9 && s * cross(t[1], t[2], p) >= -1e-9 && s * cross(t[2], t[0], p) >= -1e-9)
      return true;
  }
  return false;
}

// A unit square beside two half squares: their common side meets the
// square's in a T-junction at (1, 0.5). The union is the 2 x 1 rectangle,
// outline 6 long, with nothing drawn on x = 1.
TEST(FingerRegions, CellUnionOutlineShowsNoSeamAtTJunctions) {
  const std::vector<std::vector<Vec2>> cells{
      {Vec2(1, 1), Vec2(0, 0), Vec2(1, 0), Vec2(0, 1)},  // any vertex order
      {Vec2(1, 0), Vec2(2, 0), Vec2(2, 0.5), Vec2(1, 0.5)},
      {Vec2(1, 0.5), Vec2(2, 0.5), Vec2(2, 1), Vec2(1, 1)},
      {Vec2(5, 5), Vec2(6, 5), Vec2(6, 6)}};
  const FingerRegion r = region_of_cells(cells, {0, 1, 2, 1});
  EXPECT_NEAR(area(r), 2.0, 1e-12);
  EXPECT_NEAR(outline_length(r), 6.0, 1e-12);
  for (const auto& e : r.outline) EXPECT_FALSE(e[0].x() == 1.0 && e[1].x() == 1.0) << e[0].transpose();
  EXPECT_TRUE(in_region(r, Vec2(1.5, 0.75)));
  EXPECT_FALSE(in_region(r, Vec2(5.8, 5.2)));
  EXPECT_NEAR(outline_length(region_of_cells(cells, {1})), 3.0, 1e-12);
  EXPECT_THROW((void)region_of_cells(cells, {4}), std::out_of_range);
  EXPECT_THROW((void)region_of_cells(cells, {-1}), std::out_of_range);
}

// A formation moved, turned by 0.7 rad and scaled by 1.3 is fitted exactly.
TEST(FormationFigures, FittedFormationRecoversASimilarity) {
  const std::vector<Eigen::Vector2d> o{{0, 0}, {2, 0}, {1, 1.5}};
  const double c = 1.3 * std::cos(0.7), s = 1.3 * std::sin(0.7);
  Placement x;
  for (const auto& p : o) x.push_back(Eigen::Vector2d(c * p.x() - s * p.y() + 4, s * p.x() + c * p.y() - 1));
  const auto fit = fitted_formation(o, x);
  ASSERT_EQ(fit.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR((fit[i] - Vec2(x[i](0), x[i](1))).norm(), 0.0, 1e-12);
  // A placement that is no similarity is fitted in least squares: the residuals sum to zero.
  x[2] += Eigen::Vector2d(0.3, -0.2);
  const auto ls = fitted_formation(o, x);
  Vec2 sum = Vec2::Zero();
  for (int i = 0; i < 3; ++i) sum += Vec2(x[i](0), x[i](1)) - ls[i];
  EXPECT_NEAR(sum.norm(), 0.0, 1e-12);
}

// The slot box's robust cages of two fingers 2.8 apart, p = infinity: each
// set's crosses are the formation placed within its least deformation of the
// representative, with circles of the tolerance; each finger's region holds
// its finger of the representative.
TEST(FormationFigures, RobustSetsOfTheSlotBox) {
  const Object box = load_object(caging::test::write("slot_box.json", kSlotBox));
  RobustOptions options;
  options.formation.points = {{-1.4, 0}, {1.4, 0}};
  options.norm = DeformationNorm::kInf;
  const RobustCaging robust(box, options);
  const RobustResult& r = robust.result();
  ASSERT_EQ(r.solution_sets.size(), 2u);
  EXPECT_EQ(r.cells.size(), static_cast<std::size_t>(r.stats.workspace_cells));
  for (const auto& s : r.solution_sets) {
    const PlotFigure f = robust_set_figure(r, s);
    ASSERT_EQ(f.regions.size(), 2u);
    ASSERT_EQ(f.crosses.size(), 2u);
    double largest = 0.0;
    for (int i = 0; i < 2; ++i) {
      const Vec2 x(s.representative[i](0), s.representative[i](1));
      EXPECT_TRUE(in_region(f.regions[i], x)) << "set " << s.id << " finger " << i + 1;
      EXPECT_GT(outline_length(f.regions[i]), 0.0);
      EXPECT_DOUBLE_EQ(f.crosses[i].radius, s.tolerance);
      largest = std::max(largest, (f.crosses[i].at - x).norm());
    }
    EXPECT_LE(largest, s.min_deformation + 1e-9) << "set " << s.id;
    // The crosses keep the formation's shape: 2.8 apart.
    EXPECT_NEAR((f.crosses[1].at - f.crosses[0].at).norm(), 2.8, 1e-9);
  }
  options.norm = DeformationNorm::kTwo;  // each finger alone may drift t / sqrt 2
  const RobustCaging two(box, options);
  ASSERT_FALSE(two.result().solution_sets.empty());
  const auto& s2 = two.result().solution_sets.front();
  EXPECT_DOUBLE_EQ(robust_set_figure(two.result(), s2).crosses[0].radius, s2.tolerance / std::sqrt(2.0));
}

// `caging report --formation --combined` on the slot box and the C shape:
// the robust sets with their tolerances in the hand-derived range
// [(2.8 cos(pi/16) - sqrt 4.0625) / 2, (2.8 - sqrt 4.0625) / 2], the C
// shape's combined pinch at 0.5 (2 / 1.44 - 1), cross-checked consistent,
// drawn, in report.json and index.html; the best robust set through physics.
TEST(ReportCli, FormationPartHasRobustAndCombinedSets) {
  const std::string out = (scratch() / "formation_report").string();
  const std::string box = caging::test::write("slot_box.json", kSlotBox);
  auto r = caging::test::run("report --out " + out + " " + box +
                             " --formation -1.4,0,1.4,0 --p inf --sets 1 --iterations 3000 --trials 1 --seconds 1 "
                             "--engine mujoco --figures 2 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  Json report = Json::parse(slurp(fs::path(out) / "report.json"));
  const Json& robust = report["objects"][0]["robust"];
  EXPECT_EQ(robust["p"], "inf");
  ASSERT_EQ(robust["solution_sets"].size(), 2u);
  const Json& best = robust["solution_sets"][0];
  EXPECT_GE(best["tolerance"].get<double>(), 0.3653);
  EXPECT_LE(best["tolerance"].get<double>(), 0.3923);
  EXPECT_EQ(best["crosscheck"]["consistency"], "pass") << best.dump();
  EXPECT_FALSE(robust["solution_sets"][1].contains("crosscheck"));  // --sets 1
  // Physics (the kept-formation protocol): the object stays while the formation is kept.
  const Json& physics = best["physics"];
  ASSERT_TRUE(physics.contains("within")) << physics.dump();
  EXPECT_EQ(physics["within"]["mujoco"]["trials"], 1);
  EXPECT_EQ(physics["within"]["mujoco"]["escapes"], 0);
  EXPECT_EQ(physics["within"]["mujoco"]["invalid"], 0);
  EXPECT_EQ(physics["exceeded"]["mujoco"]["trials"], 1);
  EXPECT_FALSE(physics["within"].contains("bullet"));  // --engine mujoco
  EXPECT_FALSE(robust["solution_sets"][1].contains("physics"));
  for (const auto& s : robust["solution_sets"]) {
    ASSERT_TRUE(s.contains("figure")) << s.dump();  // --figures 2
    const Image png = decode_png(slurp(fs::path(out) / s["figure"].get<std::string>()));
    EXPECT_GT(png.distinct_colours(), 5);
  }
  const std::string html = slurp(fs::path(out) / "index.html");
  EXPECT_NE(html.find("Robust cages of the formation (-1.4, 0), (1.4, 0)"), std::string::npos);
  EXPECT_NE(html.find("slot_box_robust_set"), std::string::npos);

  const std::string c_shape = caging::test::write("c_shape.json", kCShape);
  r = caging::test::run("report --out " + out + " " + c_shape +
                        " --formation -0.1,2,1.1,2 --combined --lambda 0.5 --lower 0 --sets 1 --iterations 3000 "
                        "--no-physics --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  report = Json::parse(slurp(fs::path(out) / "report.json"));
  const Json& combined = report["objects"][0]["combined"];
  ASSERT_EQ(combined["solution_sets"].size(), 1u);
  EXPECT_NEAR(combined["solution_sets"][0]["critical_value"].get<double>(), 0.5 * (2.0 / 1.44 - 1.0), 1e-9);
  EXPECT_EQ(combined["solution_sets"][0]["crosscheck"]["consistency"], "pass");
  EXPECT_TRUE(fs::is_regular_file(fs::path(out) / "c_shape_combined_set0.png"));
  EXPECT_NE(slurp(fs::path(out) / "index.html").find("Combined squeezing-stretching cages"), std::string::npos);
}

TEST(ReportCli, BadFormationRequestsExitTwoWithOneLine) {
  const std::string out = (scratch() / "formation_bad").string();
  const std::string box = caging::test::write("slot_box.json", kSlotBox);
  const std::string cube = caging::test::canonical_path("convex_polyhedron.off");
  for (const auto& [args, part] : std::vector<std::pair<std::string, std::string>>{
           {"--combined", "--combined: give --formation"},
           {"--formation 1,2", "--formation: 1 finger(s) given, at least 2 needed"},
           {"--formation -1.4,0,1.4,0 --p 3", "--p: '3' is not 1, 2 or inf"},
           {"--formation -1.4,0,1.4,0 --m 2", "--m: 2 is below 3"},
           {"--formation -1.4,0,1.4,0 --combined --lambda 1.5", "--lambda: must be in (0, 1)"},
           {"--formation -1.4,0,1.4,0 --combined --lower x", "--lower: 'x' is not a finite number or -inf"}})
    caging::test::expect_refused_with(caging::test::run("report --out " + out + " " + box + " " + args), {part}, args);
  EXPECT_FALSE(fs::exists(fs::path(out) / "report.json"));
  // A 3D object and numbers that make no 3D formation: a note, not an error.
  const auto r = caging::test::run("report --out " + out + " " + cube +
                                   " --formation 0,0,1,0 --no-crosscheck --no-physics --figures 0 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(slurp(fs::path(out) / "report.json").find("the numbers given make no 3D formation"), std::string::npos);
  caging::test::expect_refused_with(
      caging::test::run("report --out " + out + " " + cube + " --formation 0,0,0,1,0,0 --axis 0,0,0"),
      {"--axis"}, "zero axis");
}

// A 3D object's robust part (about the fixed axis): the closed slot prism's
// two sets with the formation across its room (p = 2, m = 8: 0.415 each),
// the axis in report.json and the HTML; combined caging gets a note (2D only).
TEST(ReportCli, FormationPartOfA3dObjectTurnsAboutTheAxis) {
  const std::string out = (scratch() / "formation_3d").string();
  const std::string prism =
      caging::test::write("closed_slot_prism_report.off", caging::test::off_text(caging::test::slot_prism(true)));
  const auto r = caging::test::run("report --out " + out + " " + prism +
                                   " --formation -1.4,0,0,1.4,0,0 --p 2 --m 8 --M 16 --combined --sets 0 --figures 1 "
                                   "--no-physics --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(fs::path(out) / "report.json"));
  const auto& object = report["objects"][0];
  const auto& robust = object["robust"];
  EXPECT_EQ(robust["axis"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
  EXPECT_EQ(robust["formation"], nlohmann::json::parse("[[-1.4, 0.0, 0.0], [1.4, 0.0, 0.0]]"));
  ASSERT_EQ(robust["solution_sets"].size(), 2u);
  for (const auto& set : robust["solution_sets"]) EXPECT_NEAR(set["tolerance"].get<double>(), 0.415348, 1e-5);
  // The first set is drawn (--figures 1): rendered, with its cells and the formation.
  const auto& drawn = robust["solution_sets"][0];
  ASSERT_TRUE(drawn.contains("figure")) << object["notes"].dump();
  EXPECT_FALSE(robust["solution_sets"][1].contains("figure"));
  const std::string file = drawn["figure"].get<std::string>();
  EXPECT_EQ(file, "closed_slot_prism_report_robust_set" + drawn["id"].dump() + ".png");
  const Image image = decode_png(slurp(fs::path(out) / file));
  EXPECT_GT(image.width, 100);
  bool captioned = false;
  for (const auto& f : object["figures"])
    if (f["file"] == file)
      captioned = f["caption"].get<std::string>().find("translucent cells: where each finger may be") !=
                  std::string::npos;
  EXPECT_TRUE(captioned);
  EXPECT_FALSE(object.contains("combined"));
  EXPECT_NE(object["notes"].dump().find("combined caging (--combined) is 2D only"), std::string::npos);
  EXPECT_NE(slurp(fs::path(out) / "index.html")
                .find("Robust cages of the formation (-1.4, 0, 0), (1.4, 0, 0), turning about (0, 0, 1)"),
            std::string::npos);
}

}  // namespace
}  // namespace caging::reports
