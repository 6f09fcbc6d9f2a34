// Reports: offscreen rendering (MuJoCo on OSMesa, no display, no GPU), Cairo
// plots, finger regions, the physics snapshots, the HTML/JSON writer and the
// `caging report` command's bad-input handling. Pixel tests check that what
// is drawn lands where the geometry says.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/reports/finger_regions.h"
#include "caging/reports/image.h"
#include "caging/reports/offscreen_renderer.h"
#include "caging/reports/plot_2d.h"
#include "caging/reports/progress.h"
#include "caging/reports/report.h"
#include "caging/reports/scene_views.h"
#include "caging/validation/validation.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace caging::reports {
namespace {

namespace fs = std::filesystem;
namespace val = caging::validation;

using caging::test::scratch;
using caging::test::slurp;

bool is_background(const std::array<std::uint8_t, 3>& p) {  // the renderer's uniform grey sky
  return std::abs(p[0] - 245) <= 3 && std::abs(p[1] - 245) <= 3 && std::abs(p[2] - 245) <= 3;
}
bool is_orange(const std::array<std::uint8_t, 3>& p) { return p[0] > p[2] + 60 && p[1] > p[2] + 20; }

// A 2 x 2 box (top face at z = 0.25) seen straight down from 6 above its centre.
const char* kBoxScene = R"(<mujoco model="box"><worldbody>
  <geom type="box" size="1 1 0.25" rgba="0.8 0.6 0.3 1"/>
  <body name="finger" mocap="true" pos="1.5 0 0"><geom type="sphere" size="0.1" rgba="0.2 0.4 0.9 1"/></body>
</worldbody></mujoco>)";

TEST(OffscreenRenderer, BoxLandsOnItsProjectedSquare) {
  OffscreenRenderer r(kBoxScene, 320, 240);
  Camera cam;
  cam.distance = 6.0;
  const Image im = r.render(cam);
  ASSERT_EQ(im.width, 320);
  ASSERT_EQ(im.height, 240);
  EXPECT_GT(im.distinct_colours(), 10);
  // Perspective: the top face (z = 0.25) spans 1 / ((6 - 0.25) tan 22.5 deg) of the half-height.
  const double half = 120.0 * 1.0 / ((6.0 - 0.25) * std::tan(22.5 * M_PI / 180.0));  // ~50.4 px
  EXPECT_TRUE(is_orange(im.pixel(160, 120)));
  for (double f : {0.9, -0.9}) {
    EXPECT_TRUE(is_orange(im.pixel(160 + static_cast<int>(f * half), 120))) << f;
    EXPECT_TRUE(is_orange(im.pixel(160, 120 + static_cast<int>(f * half)))) << f;
  }
  for (double f : {1.1, -1.1}) {
    EXPECT_TRUE(is_background(im.pixel(160, 120 + static_cast<int>(f * half)))) << f;
    EXPECT_FALSE(is_orange(im.pixel(160 + static_cast<int>(f * half), 120 + 20))) << f;
  }
  EXPECT_TRUE(is_background(im.pixel(2, 2)));
  // The mocap sphere at x = +1.5 is right of the box (+x is to the right).
  const double sphere_x = 160 + 120.0 * 1.5 / (5.9 * std::tan(22.5 * M_PI / 180.0));
  const auto s = im.pixel(static_cast<int>(std::lround(sphere_x)), 120);
  EXPECT_GT(s[2], s[0] + 60);
  // Moving the mocap body moves the sphere: now it is left of the box.
  r.set_mocap_position(0, Vec3(-1.5, 0, 0));
  const Image moved = r.render(cam);
  EXPECT_TRUE(is_background(moved.pixel(static_cast<int>(std::lround(sphere_x)), 120)));
  const auto l = moved.pixel(320 - static_cast<int>(std::lround(sphere_x)), 120);
  EXPECT_GT(l[2], l[0] + 60);
}

TEST(OffscreenRenderer, PlusYIsUp) {
  const std::string mjcf = R"(<mujoco><worldbody><geom type="sphere" size="0.3" pos="0 1.5 0" rgba="0.8 0.6 0.3 1"/>
    </worldbody></mujoco>)";
  OffscreenRenderer r(mjcf, 200, 200);
  Camera cam;
  cam.distance = 6.0;
  const Image im = r.render(cam);
  EXPECT_TRUE(is_orange(im.pixel(100, 100 - static_cast<int>(100 * 1.5 / (5.7 * std::tan(22.5 * M_PI / 180))))));
  EXPECT_TRUE(is_background(im.pixel(100, 100)));
}

TEST(OffscreenRenderer, RejectsBadInput) {
  EXPECT_THROW(OffscreenRenderer(kBoxScene, 8, 240), std::invalid_argument);
  EXPECT_THROW(OffscreenRenderer("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>", 64, 64),
               std::runtime_error);
  EXPECT_THROW((void)prepare_for_rendering("<robot/>", 64, 64), std::invalid_argument);
  OffscreenRenderer r(kBoxScene, 64, 64);
  EXPECT_EQ(r.qpos_size(), 0);
  EXPECT_THROW(r.set_qpos({1.0}), std::invalid_argument);
  EXPECT_THROW(r.set_mocap_position(3, Vec3::Zero()), std::invalid_argument);
}

TEST(SceneViews, SquareObjectFramedInTheMiddle) {
  const Object square = test::polygon_object({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}});
  const Placement fingers{Eigen::Vector2d(-0.5, 1.0), Eigen::Vector2d(2.5, 1.0)};
  OffscreenRenderer r(cage_view_mjcf(square, fingers, {}, 0.1), 200, 150);
  const Camera cam = framing_camera(2, Vec3(1, 1, 0), 1.5 * std::sqrt(2.0), 200, 150);
  const Image im = r.render(cam);
  EXPECT_EQ(im.width, 200);
  EXPECT_EQ(im.height, 150);
  EXPECT_TRUE(is_orange(im.pixel(100, 75)));
  EXPECT_TRUE(is_background(im.pixel(3, 3)));
  EXPECT_TRUE(is_background(im.pixel(196, 146)));
  // The framed ball (radius 2.12 at the object's plane) fits the height: the square's edges
  // (at +-1 from the centre) lie well inside the picture.
  int orange_columns = 0;
  for (int x = 0; x < 200; ++x) orange_columns += is_orange(im.pixel(x, 75));
  EXPECT_GT(orange_columns, 20);
  EXPECT_LT(orange_columns, 100);
}

// The canonical convex polyhedron, its bounding box's centre and half
// diagonal, and two fingers above and below it.
struct PolyhedronView {
  Object poly = test::canonical("convex_polyhedron.off");
  Vec3 centre;
  double radius = 0.0;
  Placement fingers;
  PolyhedronView() {
    Vec3 lo = poly.mesh.vertices.front(), hi = lo;
    for (const auto& v : poly.mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    centre = 0.5 * (lo + hi);
    radius = 0.5 * (hi - lo).norm();
    fingers = {Eigen::Vector3d(centre + Vec3(0, 0, 1.2 * radius)), Eigen::Vector3d(centre - Vec3(0, 0, 1.2 * radius))};
  }
};

TEST(SceneViews, ThreeDObjectMeshRendersAtTheCentre) {
  const PolyhedronView v;
  const Object& poly = v.poly;
  const Vec3& centre = v.centre;
  const double radius = v.radius;
  const Placement& fingers = v.fingers;
  const std::vector<Placement> path{fingers, {fingers[0] + Eigen::Vector3d(radius, 0, 0), fingers[1]}};
  OffscreenRenderer r(cage_view_mjcf(poly, fingers, path, 0.05 * radius), 160, 120);
  const Image im = r.render(framing_camera(3, centre, 1.5 * radius, 160, 120));
  EXPECT_EQ(im.width, 160);
  EXPECT_EQ(im.height, 120);
  // The translucent object over the sky is still clearly orange at the centre.
  const auto c = im.pixel(80, 60);
  EXPECT_GT(c[0], c[2] + 30);
  EXPECT_TRUE(is_background(im.pixel(2, 118)));
  EXPECT_TRUE(is_background(im.pixel(157, 2)));
}

// A 3D kept-formation set's picture adds each finger's cells (translucent,
// in the finger's colour) and the formation placed nearest (grey spheres).
TEST(SceneViews, FormationViewDrawsRegionsAndTheFormation) {
  const PolyhedronView v;
  const Object& poly = v.poly;
  const Vec3& centre = v.centre;
  const double radius = v.radius;
  const Placement& fingers = v.fingers;
  // Finger 1's cell: a box of half-size radius / 3 around it.
  std::vector<Vec3> box;
  for (int i = 0; i < 8; ++i)
    box.push_back(fingers[0] + radius / 3 * Vec3((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1));
  FormationMarks marks;
  marks.regions = {{box}, {}};
  marks.formation = {centre + Vec3(0.8 * radius, 0, 1.2 * radius), centre + Vec3(0.8 * radius, 0, -1.2 * radius)};
  const Camera camera = framing_camera(3, centre, 1.5 * radius, 160, 120);
  auto count = [&](const Image& im, auto&& test) {
    int n = 0;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) n += test(im.pixel(x, y)) ? 1 : 0;
    return n;
  };
  auto bluish = [](const auto& c) { return c[2] > c[0] + 25; };
  auto grey = [](const auto& c) {
    return c[0] < 110 && std::abs(c[0] - c[1]) < 12 && std::abs(c[1] - c[2]) < 12;
  };
  const Image plain = OffscreenRenderer(cage_view_mjcf(poly, fingers, {}, 0.05 * radius), 160, 120).render(camera);
  const Image marked =
      OffscreenRenderer(formation_view_mjcf(poly, fingers, {}, 0.05 * radius, marks), 160, 120).render(camera);
  EXPECT_GT(count(marked, bluish), count(plain, bluish) + 100);  // the cell covers more than the finger
  EXPECT_GT(count(marked, grey), count(plain, grey) + 4);        // two small dark spheres
  // Without marks it is the cage picture exactly.
  EXPECT_EQ(formation_view_mjcf(poly, fingers, {}, 0.05 * radius, {}), cage_view_mjcf(poly, fingers, {}, 0.05 * radius));
}

TEST(SceneViews, ClippingACellToTheViewBox) {
  std::vector<Vec3> cube;  // [0, 2]^3
  for (int i = 0; i < 8; ++i) cube.emplace_back((i & 1) ? 2 : 0, (i & 2) ? 2 : 0, (i & 4) ? 2 : 0);
  const Eigen::AlignedBox3d box(Vec3(1, 1, 1), Vec3(3, 3, 3));
  auto clipped = clip_convex_cell(cube, box);
  ASSERT_EQ(clipped.size(), 8u);  // the cube [1, 2]^3, each corner once
  for (const auto& v : clipped)
    for (int a = 0; a < 3; ++a) EXPECT_TRUE(std::abs(v(a) - 1) < 1e-12 || std::abs(v(a) - 2) < 1e-12) << v.transpose();
  // A tetrahedron cut by the plane x = 1: the corner (0,0,0)'s side, 4 + 3 vertices.
  const std::vector<Vec3> tet{Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 3, 0), Vec3(0, 0, 3)};
  const auto cut = clip_convex_cell(tet, Eigen::AlignedBox3d(Vec3(-1, -1, -1), Vec3(1, 5, 5)));
  EXPECT_EQ(cut.size(), 6u);  // (0,0,0), (0,3,0), (0,0,3) and (1,0,0), (1,2,0), (1,0,2)
  for (const auto& v : cut) EXPECT_LE(v.x(), 1 + 1e-12);
  EXPECT_EQ(clip_convex_cell(cube, Eigen::AlignedBox3d(Vec3(-1, -1, -1), Vec3(5, 5, 5))), cube);  // inside: itself
  EXPECT_TRUE(clip_convex_cell(cube, Eigen::AlignedBox3d(Vec3(4, 4, 4), Vec3(5, 5, 5))).empty());  // apart
  EXPECT_TRUE(clip_convex_cell(cube, Eigen::AlignedBox3d(Vec3(2, -1, -1), Vec3(3, 3, 3))).empty());  // a face only
}

TEST(Image, PngRoundTripAndSize) {
  Image im(7, 5);
  for (std::size_t i = 0; i < im.rgb.size(); ++i) im.rgb[i] = static_cast<std::uint8_t>(i * 37);
  const Image back = decode_png(encode_png(im));
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgb, im.rgb);
  EXPECT_THROW((void)decode_png("not a png"), std::runtime_error);
  const fs::path file = scratch() / "round.png";
  write_png(file.string(), im);
  EXPECT_EQ(decode_png(slurp(file)).rgb, im.rgb);
}

TEST(Plot2d, ObjectDotsAndRegionsWhereTheGeometrySays) {
  const Object square = test::polygon_object({{{0, 0}, {2, 0}, {2, 2}, {0, 2}}});
  const PlotView view = fit_view(square, {Vec2(-1, 1), Vec2(3, 1)}, 400, 300);
  PlotFigure f;
  FingerRegion region;
  region.triangles.push_back({Vec2(-1, 0), Vec2(-0.2, 0), Vec2(-1, 2)});
  f.regions.push_back(region);
  f.placements.push_back({{Eigen::Vector2d(3, 1), Eigen::Vector2d(-1, 1)}, ""});
  const Image im = plot_figure(square, f, view);
  EXPECT_EQ(im.width, 400);
  EXPECT_EQ(im.height, 300);
  auto at = [&](double x, double y) {
    const Vec2 p = view.to_pixel(Vec2(x, y));
    return im.pixel(static_cast<int>(std::lround(p.x())), static_cast<int>(std::lround(p.y())));
  };
  const auto grey = static_cast<std::uint8_t>(std::lround(object_colour()[0] * 255));
  for (const auto& p : {Vec2(1, 0.5), Vec2(0.1, 0.1), Vec2(1.9, 1.9)}) {
    const auto c = at(p.x(), p.y());
    EXPECT_NEAR(c[0], grey, 2);
    EXPECT_EQ(c[0], c[1]);
    EXPECT_EQ(c[1], c[2]);
  }
  for (const auto& p : {Vec2(1, -0.2), Vec2(1, 2.2), Vec2(2.4, 0.2)}) {
    const auto c = at(p.x(), p.y());
    EXPECT_EQ(c[0], 255);
    EXPECT_EQ(c[2], 255);
  }
  // Finger 1's dot at (3, 1) in finger 1's colour; the region (finger 1) tinted blue.
  const auto dot = at(3, 1);
  EXPECT_NEAR(dot[2], finger_colour(0)[2] * 255, 3);
  EXPECT_NEAR(dot[0], finger_colour(0)[0] * 255, 3);
  const auto tint = at(-0.85, 0.3);
  EXPECT_LT(tint[0], 250);
  EXPECT_GT(tint[2], tint[0]);
  EXPECT_THROW((void)fit_view(square, {}, 10, 300), std::invalid_argument);
}

TEST(FingerRegions, CShapeSqueezeRegionsHoldTheRepresentative) {
  const Object c = test::c_shape();
  const CageOptions options;
  const TwoFingerCaging caging(c, options);
  const RegionMap map(c, options.decomposition);
  int checked = 0;
  for (const auto& s : caging.result().solution_sets) {
    const auto regions = map.regions(s);
    ASSERT_EQ(regions.size(), 2u);
    for (int f = 0; f < 2; ++f) {
      ASSERT_FALSE(regions[f].triangles.empty());
      EXPECT_FALSE(regions[f].outline.empty());
      const Vec2 p(s.representative[f][0], s.representative[f][1]);
      bool inside = false;
      for (const auto& t : regions[f].triangles) {
        auto cross = [](const Vec2& a, const Vec2& b, const Vec2& q) {
          return (b - a).x() * (q - a).y() - (b - a).y() * (q - a).x();
        };
        inside = inside || (cross(t[0], t[1], p) >= -1e-9 && cross(t[1], t[2], p) >= -1e-9 && cross(t[2], t[0], p) >= -1e-9);
      }
      EXPECT_TRUE(inside) << "set " << s.id << " finger " << f + 1;
    }
    ++checked;
  }
  EXPECT_EQ(checked, 1);  // the C shape has one (squeezing) cage
  SolutionSet bogus = caging.result().solution_sets.front();
  bogus.finger_cells[0].push_back(1 << 28);
  EXPECT_THROW((void)map.regions(bogus), std::out_of_range);
  EXPECT_THROW(RegionMap(test::canonical("convex_polyhedron.off"), options.decomposition), std::invalid_argument);
}

val::CageSpec c_cage() {
  const TwoFingerCaging caging(test::c_shape());
  const auto& s = caging.result().solution_sets.front();
  return {val::Mode::kSqueeze, s.critical_value, s.representative};
}

TEST(Snapshots, RecordedTrialIsTheTrialAndPicturesAreNotBlank) {
  val::ProtocolOptions o;
  o.trials = 1;
  o.seconds = 2.0;
  o.exceed = true;
  const val::Validation v(test::c_shape(), c_cage(), o);
  const val::TrialResult plain = v.run_trial(val::Engine::kMuJoCo, 0);
  std::vector<val::TrialFrame> frames;
  const val::TrialResult recorded = v.record_trial(0, 0.1, frames);
  EXPECT_EQ(recorded.escaped, plain.escaped);
  EXPECT_EQ(recorded.steps, plain.steps);
  EXPECT_EQ(recorded.final_position, plain.final_position);
  ASSERT_GE(frames.size(), 2u);
  EXPECT_EQ(frames.front().time, 0.0);
  EXPECT_NEAR(frames.back().time, recorded.steps * o.timestep, 1e-9);
  EXPECT_EQ(frames.back().position, recorded.final_position);
  const double d0 = (frames.front().finger2 - frames.front().finger1).norm();
  EXPECT_NEAR(d0, v.setup().start_distance, 1e-9);

  val::TrialResult r;
  const auto shots = trial_snapshots(v, 0, 160, 120, r);
  ASSERT_EQ(shots.size(), 3u);
  EXPECT_EQ(shots[0].what, "start");
  EXPECT_EQ(shots[0].time, 0.0);
  EXPECT_EQ(shots[2].what, r.escaped ? "escape" : "end");
  for (const auto& s : shots) {
    EXPECT_EQ(s.image.width, 160);
    EXPECT_EQ(s.image.height, 120);
    EXPECT_GT(s.image.distinct_colours(), 20);
  }
  // At the start the object sits at its own place: the C's centroid is inside
  // the C's solid left bar? No: (1.7, 2) is in the notch. Check the solid corner (0.5, 0.5) instead.
  const val::RigidBodyModel& body = v.body();
  const Camera cam = framing_camera(2, body.centroid, 1.4 * v.setup().circumradius, 160, 120);
  const double h = std::tan(22.5 * M_PI / 180.0) * (cam.distance - 0.5 * body.thickness);
  const double px_per_unit = 60.0 / h;
  const int x = static_cast<int>(std::lround(80 + (0.5 - body.centroid.x()) * px_per_unit));
  const int y = static_cast<int>(std::lround(60 - (0.5 - body.centroid.y()) * px_per_unit));
  EXPECT_TRUE(is_orange(shots[0].image.pixel(x, y)));
  EXPECT_FALSE(is_orange(shots[0].image.pixel(2, 60)));
  EXPECT_THROW((void)trial_frames(v, 0, 1, 64, 64), std::invalid_argument);
}

TEST(Progress, PlainLinesWhenNotATerminal) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    Progress p(f, /*terminal=*/false);
    p.set_total(2);
    p.update(0, "a: cages");
    p.update(1, "b: figures");
    p.message("done");
  }
  std::rewind(f);
  char buf[256] = {};
  const std::size_t n = std::fread(buf, 1, sizeof buf - 1, f);
  std::fclose(f);
  EXPECT_EQ(std::string(buf, n), "report: [1/2] a: cages\nreport: [2/2] b: figures\ndone\n");
}

TEST(Report, HtmlReferencesOnlyFilesThatExistAndJsonIsDeterministic) {
  Scene scene;
  scene.object = test::c_shape();
  scene.object_path = "c_shape.json";
  const CageOptions cage_options;
  const TwoFingerCaging caging(scene.object, cage_options);
  ReportOptions o;
  o.checked_sets = 1;
  o.crosscheck_iterations = 1500;
  o.crosscheck_perturbed = 0;
  o.trials = 1;
  o.seconds = 1.0;
  o.bullet = false;
  o.width = 200;
  o.height = 150;
  o.snapshot_width = 120;
  o.snapshot_height = 90;
  Progress quiet(stderr, false, /*quiet=*/true);
  std::string first_json;
  // Run 0 has the physics (and its snapshots); runs 1 and 2 skip it to stay
  // fast and must give byte-identical JSON (the trials' own determinism is
  // test_validation's Validation.SeedDeterminesTrial).
  for (int run = 0; run < 3; ++run) {
    o.physics = run == 0;
    const fs::path dir = scratch() / ("report" + std::to_string(run));
    fs::create_directories(dir);
    std::vector<ObjectReport> objects{
        build_object_report(scene, caging.result(), cage_options, 0.01, "c_shape", dir.string(), o, quiet, 0)};
    const Json& d = objects[0].data;
    ASSERT_EQ(d["solution_sets"].size(), 1u);
    EXPECT_EQ(d["solution_sets"][0]["crosscheck"]["consistency"], "pass");
    if (run == 0) {
      EXPECT_EQ(d["solution_sets"][0]["physics"]["within"]["mujoco"]["escapes"], 0);
      EXPECT_EQ(d["solution_sets"][0]["physics"]["within"]["mujoco"]["invalid"], 0);
      EXPECT_GE(d["snapshots"].size(), 3u);  // start, shaking, end of the within trial
    }
    EXPECT_GE(d["snapshots"].size(), 1u);
    EXPECT_GE(d["figures"].size(), 2u);  // the overview and set 0
    for (const auto& im : d["figures"]) {
      const Image png = decode_png(slurp(dir / im["file"].get<std::string>()));
      EXPECT_EQ(png.width, 200);
      EXPECT_EQ(png.height, 150);
      EXPECT_GT(png.distinct_colours(), 3);
    }
    for (const auto& im : d["snapshots"]) {
      const Image png = decode_png(slurp(dir / im["file"].get<std::string>()));
      EXPECT_EQ(png.width, 120);
      EXPECT_EQ(png.height, 90);
      EXPECT_GT(png.distinct_colours(), 10);
    }
    const std::string html = report_html(objects, o, 1.0);
    const auto files = referenced_files(html);
    EXPECT_GE(files.size(), 3u);
    for (const auto& f : files) {
      EXPECT_EQ(f.find("://"), std::string::npos) << f;
      EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
    }
    EXPECT_EQ(html.find("http"), std::string::npos);
    const std::string json = dump_json(report_json(objects, o, 1.0));
    EXPECT_FALSE(report_json(objects, o, 1.0).contains("timings"));  // wall clock only with --timing
    EXPECT_EQ(json.find("total_seconds"), std::string::npos);
    if (run == 1) {
      first_json = json;
    } else if (run == 2) {
      EXPECT_EQ(json, first_json);
    }
  }
  o.timing = true;
  EXPECT_TRUE(report_json({}, o, 2.5).contains("timings"));
}

TEST(Report, ObjectNamesAreUniqueAndSafe) {
  std::vector<std::string> taken;
  EXPECT_EQ(object_name("scenes/objects/maze.json", taken), "maze");
  EXPECT_EQ(object_name("other/maze.off", taken), "maze_2");
  EXPECT_EQ(object_name("a b&c.json", taken), "a_b_c");
}

// The square ring's hole cage gets the hole-cage physics (a row of its own):
// no escape within, the control escapes.
TEST(ReportCli, HoleCageHasItsPhysicsRow) {
  const std::string out = (scratch() / "ring").string();
  const std::string ring = std::string(CAGING_TEST_DATA_DIR) + "/good/ring_square.json";
  const auto r = test::run("report --out " + out + " " + ring + " --no-crosscheck --trials 2 --figures 0 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json report = Json::parse(slurp(fs::path(out) / "report.json"));
  const Json& holes = report["objects"][0]["hole_cages"];
  ASSERT_EQ(holes.size(), 1u) << report["objects"][0].dump();
  EXPECT_EQ(holes[0]["polygon"], 1);
  for (const char* engine : {"mujoco", "bullet"}) {
    EXPECT_EQ(holes[0]["physics"]["within"][engine]["escapes"], 0) << engine;
    EXPECT_EQ(holes[0]["physics"]["within"][engine]["trials"], 2) << engine;
    EXPECT_EQ(holes[0]["physics"]["exceeded"][engine]["trials"], 2) << engine;
  }
  EXPECT_NE(slurp(fs::path(out) / "index.html").find("<h3>Hole cages</h3>"), std::string::npos);
}

// A mesh refused as it is (a duplicated face) is reported between scan
// bounds, as `caging cages --repair` cages it, and the report says so.
TEST(ReportCli, RepairedMeshIsReportedWithItsBounds) {
  const std::string out = (scratch() / "repaired").string();
  const std::string mesh = std::string(CAGING_SOURCE_DIR) + "/tests/data/meshes/duplicate_face.off";
  const auto r = test::run("report --out " + out + " " + mesh +
                           " --repair --max-cells 400 --no-crosscheck --no-physics --figures 0 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const Json report = Json::parse(slurp(fs::path(out) / "report.json"));
  bool noted = false;
  for (const auto& n : report["objects"][0]["notes"]) noted = noted || n.get<std::string>().find("caged between") != std::string::npos;
  EXPECT_TRUE(noted) << report["objects"][0]["notes"].dump();
  EXPECT_NE(slurp(fs::path(out) / "index.html").find("caged between"), std::string::npos);
  const auto bad = test::run("report --out " + out + " " + mesh + " --repair --max-cells 0");
  EXPECT_EQ(bad.code, 2) << bad.err;
  EXPECT_NE(bad.err.find("--max-cells"), std::string::npos) << bad.err;
}

TEST(ReportCli, BadArgumentsExitTwoWithOneLine) {
  const std::string out = (scratch() / "cli_out").string();
  const std::string file = (scratch() / "a_file").string();
  std::ofstream(file) << "x";
  const std::string star = test::canonical_path("star.json");
  for (const std::string& args :
       {std::string("report"), "report --out " + out + " /no/such/object.json", "report --out " + out + " --size 10x10",
        "report --out " + out + " --size big", "report --out " + out + " --snapshot-size 20x9000",
        "report --out " + out + " --trials 0", "report --out " + file + " " + star,
        "report --out " + out + " --engine ode", "report --out " + out + " --frames 1 " + star})
    test::expect_refused_with(test::run(args), {}, args);
}

}  // namespace
}  // namespace caging::reports
