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
// corefinement dereference null (a segfault). The union now runs in a child
// process, so that is a refused union: one line, exit 2.
TEST(MjcfBody, ACorefinementCrashIsARefusal) {
  const std::string path = std::string(CAGING_SOURCE_DIR) + "/tests/data/fuzz_regressions/mjcf_corefinement_crash.xml";
  EXPECT_NE(error_of(path, "object").find("the union of the 3 geoms is not a closed manifold surface"), std::string::npos)
      << error_of(path, "object");
  const auto r = test::run("cages " + path + " --body object");
  EXPECT_EQ(r.code, 2) << r.err;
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
