// MuJoCo models as objects (issue 16): a body's collision geoms, loaded by
// MuJoCo, in the body's frame, united; curved geoms between an inscribed and
// a circumscribed polytope; MuJoCo's own message for a model that fails.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>
#include <string>

#include "caging/importers/mjcf_body.h"
#include "caging/importers/model_scene.h"
#include "caging/io/json.h"
#include "caging/support/error.h"
#include "support/mesh_volume.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace {

using caging::InputError;
namespace test = caging::test;

std::string model(const std::string& body_geoms) {
  return "<mujoco><worldbody><geom type='plane' size='5 5 0.1'/><body name='object' pos='3 2 1'>" + body_geoms +
         "</body></worldbody></mujoco>";
}

std::string error_of(const std::string& path, const std::string& body) {
  try {
    (void)caging::load_mjcf_body(path, body);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool has_note(const caging::MjcfBody& body, const std::string& text) {
  for (const auto& note : body.notes)
    if (note.find(text) != std::string::npos) return true;
  return false;
}

TEST(MjcfBody, BoxesAreUnitedInTheBodyFrame) {
  // A 2x2x2 box and a 1x1x4 bar above it turned 90 degrees about x: the bar
  // lies along y on top of the box (touching its face), union volume 8 + 4 = 12.
  // Without the rotation it would stand along z into the box: 8 + 4 - 1.5 = 10.5.
  // A visual-only geom (contype = conaffinity = 0) is not part of the object.
  const auto path = test::write("boxes.xml", model("<geom type='box' size='1 1 1'/>"
                                                   "<geom type='box' size='0.5 0.5 2' pos='0 0 1.5' "
                                                   "quat='0.70710678118654757 0.70710678118654757 0 0'/>"
                                                   "<geom type='sphere' size='3' contype='0' conaffinity='0'/>"));
  const auto body = caging::load_mjcf_body(path, "object");
  EXPECT_EQ(body.geoms, 2);
  EXPECT_TRUE(body.exact);
  EXPECT_NEAR(test::mesh_volume(body.bounds.inner.mesh), 12.0, 1e-9);
  // The body's frame, not the world's: the body's pos (3 2 1) is not applied.
  double zmax = -1e9;
  for (const auto& v : body.bounds.inner.mesh.vertices) zmax = std::max(zmax, v.z());
  EXPECT_NEAR(zmax, 2.0, 1e-9);
}

TEST(MjcfBody, CurvedGeomsLieBetweenTheBounds) {
  struct Case {
    const char* geom;
    double volume;
  };
  const double pi = std::acos(-1.0);
  for (const Case c : {Case{"<geom type='sphere' size='0.5'/>", 4.0 / 3.0 * pi * 0.125},
                       Case{"<geom type='capsule' size='0.5 1'/>", pi * 0.25 * 2 + 4.0 / 3.0 * pi * 0.125},
                       Case{"<geom type='cylinder' size='0.5 1'/>", pi * 0.25 * 2},
                       Case{"<geom type='ellipsoid' size='0.5 1 1.5'/>", 4.0 / 3.0 * pi * 0.75}}) {
    SCOPED_TRACE(c.geom);
    const auto path = test::write("curved.xml", model(c.geom));
    const auto body = caging::load_mjcf_body(path, "object");
    EXPECT_FALSE(body.exact);
    const double inner = test::mesh_volume(body.bounds.inner.mesh), outer = test::mesh_volume(body.bounds.outer.mesh);
    EXPECT_LT(inner, c.volume);
    EXPECT_GT(outer, c.volume);
    EXPECT_GT(inner, 0.8 * c.volume);  // the polytopes are close to the geom
    EXPECT_LT(outer, 1.25 * c.volume);
  }
}

TEST(MjcfBody, ABoxAndASphereMakeNestedBounds) {
  const auto path = test::write("mixed.xml", model("<geom type='box' size='1 1 1'/><geom type='sphere' size='0.6' "
                                                   "pos='0 0 1.2'/>"));
  const auto body = caging::load_mjcf_body(path, "object");
  EXPECT_FALSE(body.exact);
  EXPECT_EQ(body.geoms, 2);
  // The box is in both bounds; the outer one is a little larger everywhere.
  EXPECT_GT(test::mesh_volume(body.bounds.inner.mesh), 8.0);
  EXPECT_GT(test::mesh_volume(body.bounds.outer.mesh), test::mesh_volume(body.bounds.inner.mesh));
  EXPECT_NO_THROW(caging::validate_shape_bounds(body.bounds));
}

// A cylinder standing through a plate: before, the outer prism's caps lay in
// the inner prism's planes and the united bounds touched there in different
// triangulations (refused: "triangle .. of the inner bound meets .."). The
// outer prism is now taller by its radial margin. Volumes by hand: plate
// 2 x 2 x 0.4; the 16-gon of radius 0.3 (area 8 r^2 sin(pi / 8)) inside, the
// circumscribed one (16 r^2 tan(pi / 16)) outside, over the heights out of the
// plate (the inner prism shrunk and the outer plate grown by 1e-4 of their size).
TEST(MjcfBody, ACylinderThroughAPlateHasNestedBounds) {
  const auto path =
      test::write("plate.xml", model("<geom type='box' size='1 1 0.2'/><geom type='cylinder' size='0.3 1'/>"));
  const auto body = caging::load_mjcf_body(path, "object");
  EXPECT_NO_THROW(caging::validate_shape_bounds(body.bounds));
  const double pi = std::acos(-1.0), r = 0.3;
  const double grow = 1e-4, r_in = (1 - grow) * r, h_in = 1 - grow;
  const double inner = 1.6 + 8 * r_in * r_in * std::sin(pi / 8) * (2 * h_in - 0.4);
  const double r_out = r / std::cos(pi / 16), h_out = 1 + (r_out - r);
  const double outer = (2 + 2 * grow) * (2 + 2 * grow) * (0.4 + 2 * grow) +
                       16 * r * r * std::tan(pi / 16) * 2 * (h_out - 0.2 - grow);
  EXPECT_NEAR(test::mesh_volume(body.bounds.inner.mesh), inner, 1e-9);
  EXPECT_NEAR(test::mesh_volume(body.bounds.outer.mesh), outer, 1e-9);
  const double exact = 1.6 + pi * r * r * 1.6;
  EXPECT_LT(inner, exact);
  EXPECT_GT(outer, exact);
}

// fuzz_mjcf found it (CI, stop 25): two crossing cylinders whose rounded union
// has a vertex where two fans of faces meet; CGAL's degenerate-face repair
// asserts a valid mesh (and, without its assertions, would corrupt one). Such
// a union is now a failed repair, and the polytopes are tried turned about
// their axes: the body loads, its bounds nested.
TEST(MjcfBody, CrossingCylindersFromTheFuzzerLoad) {
  const std::string path = std::string(CAGING_SOURCE_DIR) + "/tests/data/fuzz_regressions/mjcf_crossing_cylinders.xml";
  const auto body = caging::load_mjcf_body(path, "object");
  EXPECT_EQ(body.geoms, 2);
  EXPECT_FALSE(body.exact);
  EXPECT_NO_THROW(caging::validate_shape_bounds(body.bounds));
  // Cylinders of radius 2, height 1 and radius 0.5, height 2: the union is
  // at least the larger one and at most the two together.
  const double pi = std::acos(-1.0), big = pi * 4 * 1, small = pi * 0.25 * 2;
  EXPECT_GT(test::mesh_volume(body.bounds.outer.mesh), big);
  EXPECT_LT(test::mesh_volume(body.bounds.inner.mesh), big + small);
  EXPECT_GT(test::mesh_volume(body.bounds.inner.mesh), 0.95 * big);
}

// A disc-like cylinder with an ellipsoid standing through it (found among
// random bodies): in the first orientation of their polytopes the bounds do
// not come out nested and closed; the second (the prism turned about its
// axis, the ellipsoid's directions about an oblique one, still inscribed and
// circumscribed) does, and the output says so.
TEST(MjcfBody, CurvedPolytopesAreTurnedWhenTheirUnionDoesNotRound) {
  const auto path = test::write("turned.xml", model("<geom type='cylinder' size='3 1'/>"
                                                    "<geom type='ellipsoid' size='1 2 1' quat='1 1 0 0'/>"));
  const auto body = caging::load_mjcf_body(path, "object");
  EXPECT_EQ(body.geoms, 2);
  EXPECT_NO_THROW(caging::validate_shape_bounds(body.bounds));
  EXPECT_TRUE(has_note(body, "turned (orientation 2 of 4)"));
  const double pi = std::acos(-1.0), cylinder = pi * 9 * 2, ellipsoid = 4.0 / 3.0 * pi * 2;
  EXPECT_GT(test::mesh_volume(body.bounds.outer.mesh), cylinder);
  EXPECT_LT(test::mesh_volume(body.bounds.inner.mesh), cylinder + ellipsoid);
  EXPECT_GT(test::mesh_volume(body.bounds.inner.mesh), 0.95 * cylinder);
}

TEST(MjcfBody, BadModelsGetOneLine) {
  const auto good = test::write("good.xml", model("<geom type='box' size='1 1 1'/>"));
  EXPECT_NE(error_of(good, "nope").find("no body named 'nope' (bodies: 'object')"), std::string::npos);
  EXPECT_NE(error_of(good, "").find("name the one to cage with --body"), std::string::npos);
  const auto broken = test::write("broken.xml", "<mujoco><worldbody><body name='x'><geom type='box'/></worldbody>");
  EXPECT_NE(error_of(broken, "x").find("MuJoCo: "), std::string::npos) << error_of(broken, "x");
  const auto visual = test::write("visual.xml", model("<geom type='box' size='1 1 1' contype='0' conaffinity='0'/>"));
  EXPECT_NE(error_of(visual, "object").find("has no collision geom"), std::string::npos);
  EXPECT_NE(error_of((test::scratch() / "missing.xml").string(), "object").find("missing.xml"), std::string::npos);
  for (const auto& message : {error_of(good, "nope"), error_of(broken, "x"), error_of(visual, "object")})
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// fuzz_mjcf found it: a box and a sphere's polytope touching it made CGAL's
// corefinement dereference null (a segfault). The union runs in a child
// process, so such a crash is a failed union, not the end of the program;
// with the inscribed polytopes shrunk by 1e-4 this body no longer touches
// and is caged.
TEST(MjcfBody, ACorefinementCrashIsSurvived) {
  const std::string path = std::string(CAGING_SOURCE_DIR) + "/tests/data/fuzz_regressions/mjcf_corefinement_crash.xml";
  const auto body = caging::load_mjcf_body(path, "object");
  EXPECT_EQ(body.geoms, 3);
  EXPECT_NO_THROW(caging::validate_shape_bounds(body.bounds));
  const auto r = test::run("cages " + path + " --body object");
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST(MjcfBody, TheCliCagesABody) {
  // A U of three boxes (it has no two-finger cage in 3D: it slides off sideways).
  const auto path = test::write(
      "u.xml", model("<geom type='box' size='1 0.2 0.2' pos='0 0 0'/><geom type='box' size='0.2 0.2 1' pos='-0.8 0 "
                     "1'/><geom type='box' size='0.2 0.2 1' pos='0.8 0 1'/>"));
  const auto ok = test::run("cages " + path + " --body object --json " + (test::scratch() / "u.json").string());
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.out.find("object: " + path + "#object"), std::string::npos) << ok.out;
  const auto bad = test::run("cages " + path + " --body nope");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("no body named 'nope'"), std::string::npos) << bad.err;
  const auto not_mjcf = test::run("cages scenes/objects/star.json --body object");
  EXPECT_EQ(not_mjcf.code, 2);
}

// The report and the shared scene loader read a body too, as `cages` does. A
// cup of five boxes (bottom 0.2 thick, walls 0.2 thick and 1.2 high) has one
// squeezing cage, fingers across the bottom, critical 0.2 sqrt 2: the two
// fingers straddle the inner and outer corner where the bottom meets a wall,
// then slide up that wall 0.2 apart and over its rim.
TEST(MjcfBody, TheReportCagesABody) {
  const auto path = test::write(
      "cup.xml", "<mujoco><worldbody><body name='cup'><geom type='box' size='1 1 0.1'/>"
                 "<geom type='box' size='0.1 1 0.6' pos='-0.9 0 0.7'/><geom type='box' size='0.1 1 0.6' pos='0.9 0 0.7'/>"
                 "<geom type='box' size='0.8 0.1 0.6' pos='0 -0.9 0.7'/><geom type='box' size='0.8 0.1 0.6' pos='0 0.9 "
                 "0.7'/></body></worldbody></mujoco>");
  caging::CageRequest request;
  request.object = path;
  request.body = "cup";
  const caging::Scene scene = caging::load_scene_with_models(request);
  EXPECT_EQ(scene.object.dimension, 3);
  EXPECT_FALSE(scene.bounds.has_value());  // boxes are exact
  EXPECT_EQ(scene.object_path, path + "#cup");
  const auto out = test::scratch() / "cup_report";
  const auto r = test::run("report " + path + " --body cup --out " + out.string() +
                           " --no-crosscheck --no-physics --figures 0 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = caging::Json::parse(test::slurp(out / "report.json"));
  EXPECT_EQ(report["objects"][0]["dimension"], 3);
  ASSERT_EQ(report["objects"][0]["solution_sets"].size(), 1u);
  EXPECT_NEAR(report["objects"][0]["solution_sets"][0]["critical_value"].get<double>(), 0.2 * std::sqrt(2.0), 1e-9);
  request.body = "nope";
  EXPECT_THROW((void)caging::load_scene_with_models(request), InputError);
  caging::CageRequest not_a_model;
  not_a_model.object = test::canonical_path("star.json");
  not_a_model.body = "object";
  EXPECT_THROW((void)caging::load_scene_with_models(not_a_model), InputError);
}

// A scene's object may be a body ("object": {"model": FILE, "body": NAME},
// the model relative to the scene): the same cage as --body; the core's
// loader without a model reader refuses it with one line.
TEST(MjcfBody, ASceneNamesABody) {
  (void)test::write("scene_cup.xml",
                    "<mujoco><worldbody><body name='cup'><geom type='box' size='1 1 0.1'/>"
                    "<geom type='box' size='0.1 1 0.6' pos='-0.9 0 0.7'/><geom type='box' size='0.1 1 0.6' pos='0.9 0 0.7'/>"
                    "<geom type='box' size='0.8 0.1 0.6' pos='0 -0.9 0.7'/><geom type='box' size='0.8 0.1 0.6' pos='0 0.9 "
                    "0.7'/></body></worldbody></mujoco>");
  const auto scene = test::write("cup_scene.json", R"({"object": {"model": "scene_cup.xml", "body": "cup"}, "mode": "squeeze"})");
  const auto r = test::run("cages " + scene + " --json " + (test::scratch() / "cup_scene_result.json").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto result = caging::Json::parse(test::slurp(test::scratch() / "cup_scene_result.json"));
  ASSERT_EQ(result["solution_sets"].size(), 1u);
  EXPECT_NEAR(result["solution_sets"][0]["critical_value"].get<double>(), 0.2 * std::sqrt(2.0), 1e-9);
  try {
    (void)caging::load_scene(scene);
    ADD_FAILURE() << "a model object without a reader was loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'object': a MuJoCo model needs the importers"), std::string::npos)
        << e.what();
  }
  const auto wrong_body = test::write("cup_scene_bad.json", R"({"object": {"model": "scene_cup.xml", "body": "mug"}})");
  const auto bad = test::run("cages " + wrong_body);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("no body named 'mug'"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("cup_scene_bad.json: key 'object': "), std::string::npos) << bad.err;
  for (const char* object : {R"({"model": "scene_cup.xml"})", R"({"model": "", "body": "cup"})",
                                    R"({"model": "scene_cup.xml", "body": ""})", R"({"model": 3, "body": "cup"})"}) {
    const auto no_body = test::write("cup_scene_nobody.json", std::string("{\"object\": ") + object + "}");
    test::expect_refused_with(test::run("cages " + no_body),
                              {"a MuJoCo body needs a file name \"model\" and a name \"body\""}, object);
  }
  const auto extra = test::write("cup_scene_extra.json", R"({"object": {"model": "scene_cup.xml", "body": "cup", "pos": 1}})");
  test::expect_refused_with(test::run("cages " + extra), {"key 'object': unknown key 'pos'"}, "an unknown key");
}

}  // namespace
