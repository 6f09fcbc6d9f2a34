// Robust caging (thesis chapter VIII) and combined squeezing-stretching
// caging (chapter VII) from Python: caging.robust() and caging.combined(),
// with the OMPL checker on their cages when asked; what `caging robust` and
// `caging combined` write with --json.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "bindings.h"
#include "caging/io/kept_formation_scene.h"
#include "caging/geometry/loaders.h"
#include "caging/io/combined_json.h"
#include "caging/io/scene.h"
#include "caging/io/robust_json.h"
#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/support/line_sink.h"
#ifdef CAGING_HAVE_IMPORTERS
#include "caging/importers/model_scene.h"
#endif
#ifdef CAGING_HAVE_PLANNERS
#include "caging/planners/check_runs.h"
#endif

namespace caging::python {

// p as the CLI writes it ("1", "2", "inf") or as a number (1, 2, math.inf).
DeformationNorm robust_norm(const py::handle& p) {
  if (py::isinstance<py::str>(p)) return parse_deformation_norm(p.cast<std::string>());
  double v = 0.0;
  try {
    v = p.cast<double>();
  } catch (const py::cast_error&) {
    throw py::type_error("robust(): p must be 1, 2, 'inf' or math.inf (" + std::string(py::str(py::repr(p))) + ")");
  }
  if (v == 1.0) return DeformationNorm::kOne;
  if (v == 2.0) return DeformationNorm::kTwo;
  if (v == std::numeric_limits<double>::infinity()) return DeformationNorm::kInf;
  throw InputError("--p: '" + std::string(py::str(p)) + "' is not 1, 2 or inf");
}

Placement points_of(const py::object& value, const std::string& what) {
  return placement_of(value, static_cast<int>(py::len(value)), 2, what);
}

namespace {

struct RobustInput {
  Object object;  // P- with bounds
  std::optional<ShapeBounds> bounds;
  std::string name;
  SceneFormation scene;  // a scene's "formation", "robust" and "combined" (empty otherwise)
  double finger_radius = 0.0;  // a scene's
};

RobustInput robust_input(const py::object& object, const std::string& command) {
  RobustInput in;
  if (!path_of(object).empty() && is_scene_file(path_of(object))) {
    // As `caging robust SCENE`: the object (shape bounds, MuJoCo bodies) and the formation's settings.
    in.name = path_of(object);
#ifdef CAGING_HAVE_IMPORTERS
    Scene scene = load_scene(in.name, mjcf_model_reader());
#else
    Scene scene = load_scene(in.name);
#endif
    refuse_constraints_for_kept_formation(scene, in.name, command);
    in.object = std::move(scene.object);
    in.bounds = std::move(scene.bounds);
    in.scene = scene.formation.value_or(SceneFormation{});
    in.finger_radius = scene.finger_radius;
    return in;
  }
  if (py::isinstance<ShapeBounds>(object)) {
    in.bounds = object.cast<ShapeBounds>();
    validate_shape_bounds(*in.bounds);
    in.object = in.bounds->inner;
    in.name = in.object.source.empty() ? "<bounds>" : in.object.source;
  } else if (py::isinstance<Object>(object)) {
    in.object = object.cast<Object>();
    in.name = in.object.source;
  } else if (!path_of(object).empty()) {
    in.name = path_of(object);
    in.object = load_object(in.name);
  } else {
    throw py::type_error("robust(): object must be a path, a caging.Object or caging.Bounds");
  }
  return in;
}

#ifdef CAGING_HAVE_PLANNERS
// crosscheck=True's budget, named as the CLI's --eps, --time, --seed, --iterations.
void take_check_budget(Options& o, planners::CrossCheckRequest& check) {
  o.take("eps", check.eps);
  o.take("time", check.time);
  o.take("seed", check.seed);
  o.take("iterations", check.iterations);
}
#endif

// validate=True and its physics options (as the CLI's --validate: 5 trials
// by default; the seed is the crosscheck's).
struct SetValidation {
  bool validate = false;
  std::uint64_t seed = 1;
#ifdef CAGING_HAVE_VALIDATION
  validation::ValidateRequest request;
#endif
};

SetValidation take_set_validation(Options& o) {
  SetValidation v;
  o.take("validate", v.validate);
#ifdef CAGING_HAVE_VALIDATION
  v.request.physics.trials = 5;
  take_physics(o, v.request.physics, /*with_seed=*/false);
#endif
  return v;
}

// The physics protocol on every set when asked (JSON `validation`), else null.
Json validated_sets(const SetValidation& v, const CheckedSetting& setting, const std::vector<Claim>& claims,
                    const char* function, const LineSink& print) {
  if (!v.validate) return nullptr;
#ifdef CAGING_HAVE_VALIDATION
  validation::check_physics_scene(setting, function);
  validation::ValidateRequest request = v.request;
  request.physics.seed = v.seed;
  return validation::validate_solution_sets(setting, claims, request, print).json;
#else
  (void)setting, (void)claims, (void)print;
  throw InputError(std::string(function) + "(): validate needs the module built with the physics validation");
#endif
}

// The scene's points as a Python list of lists (for placement_of), or the argument.
py::object formation_or_scene(const py::object& formation, const SceneFormation& scene) {
  if (!formation.is_none() || scene.points.empty()) return formation;
  py::list points;
  for (const auto& point : scene.points) points.append(py::cast(point));
  return points;
}

Report robust(const py::object& object, const py::object& formation_arg, const py::kwargs& kwargs) {
  Options o("robust", kwargs);
  RobustOptions options;
  py::object p = py::none(), m = py::none(), M = py::none();
  o.take("p", p);
  o.take("m", m);
  o.take("M", M);
  o.take("threads", options.threads);
  py::object placement_arg = py::none(), axis = py::none();
  o.take("placement", placement_arg);
  o.take("axis", axis);  // 3D objects: "x", "y", "z", "ax,ay,az" or a 3-sequence (default z)
  bool crosscheck = false;
  o.take("crosscheck", crosscheck);
#ifdef CAGING_HAVE_PLANNERS
  planners::CrossCheckRequest check;
  check.eps = 0.1;  // the CLI's default for robust cages (lower bounds a few percent below the truth)
  take_check_budget(o, check);
#endif
  SetValidation physics = take_set_validation(o);
#ifdef CAGING_HAVE_PLANNERS
  physics.seed = check.seed;  // --seed: the crosscheck's and the physics' base seed
#endif
  o.finish();
  const RobustInput in = robust_input(object, "robust");
  if (in.finger_radius > 0.0) throw InputError(in.name + ": robust caging takes no finger radius (the scene has one)");
  // The arguments override the scene's settings.
  const RobustSceneSettings from_scene = robust_scene_settings(in.scene, in.name);
  options.norm = !p.is_none() ? robust_norm(p) : from_scene.norm.value_or(DeformationNorm::kTwo);
  options.m = !m.is_none() ? m.cast<int>() : from_scene.m.value_or(options.m);
  options.M = !M.is_none() ? M.cast<int>() : from_scene.M.value_or(options.M);
  if (axis.is_none() && from_scene.axis) axis = py::str(*from_scene.axis);
  const py::object formation = formation_or_scene(formation_arg, in.scene);
  if (formation.is_none()) throw InputError("robust(): give formation (or a scene with a \"formation\")");
  const std::string formation_name = formation_arg.is_none() ? in.name + ": key 'formation'" : "formation";
  const int dimension = in.object.dimension;
  const Placement f = placement_of(formation, static_cast<int>(py::len(formation)), dimension, formation_name);
  if (f.size() < 2) throw InputError("formation: at least 2 fingers needed");
  const int n = static_cast<int>(f.size());
  const Placement placement = placement_arg.is_none() ? f : placement_of(placement_arg, n, dimension, "placement");
  const std::string what = placement_arg.is_none() ? formation_name : "placement";
  if (dimension == 2) {
    if (!axis.is_none()) throw InputError("axis: for a 3D object only (" + in.name + " is 2D)");
    for (const auto& q : f) options.formation.points.emplace_back(q(0), q(1));
    std::vector<Eigen::Vector2d> points;
    for (const auto& q : placement) points.emplace_back(q(0), q(1));
    check_fingers_outside(in.object, points, what);
  } else {
    for (const auto& q : f) options.formation_3d.points.emplace_back(q(0), q(1), q(2));
    Eigen::Vector3d a = Eigen::Vector3d::UnitZ();
    if (py::isinstance<py::str>(axis)) a = parse_axis(axis.cast<std::string>());
    else if (!axis.is_none()) a = placement_of(py::make_tuple(axis), 1, 3, "axis")[0];
    options.formation_3d.set_axis(a);
    std::vector<Eigen::Vector3d> points;
    for (const auto& q : placement) points.emplace_back(q(0), q(1), q(2));
    check_fingers_outside(in.object, points, what);
  }
  Report out{"robust", {}, {}};
  out.json = interruptible([&] {
    const RobustCaging caging = in.bounds ? RobustCaging(*in.bounds, options) : RobustCaging(in.object, options);
    const RobustAnswer answer = caging.query(placement);
    Json j = robust_to_json(caging.result(), in.name, /*with_timing=*/false);
    j["query"] = robust_answer_to_json(placement, answer);
    if (crosscheck) {
#ifdef CAGING_HAVE_PLANNERS
      planners::validate_request(check);
      j["crosscheck"] = planners::crosscheck_cages(robust_checked_setting(in.object, in.name, caging.result()),
                                                   robust_claims(caging.result(), placement, answer), check,
                                                   collect(out))
                            .json;
#else
      throw InputError("robust(): crosscheck needs the module built with the planners");
#endif
    }
    if (physics.validate)
      j["validation"] = validated_sets(physics, robust_checked_setting(in.object, in.name, caging.result()),
                                       robust_claims(caging.result(), placement, answer), "robust", collect(out));
    return j;
  });
  return out;
}

Report combined(const py::object& object, const py::kwargs& kwargs) {
  Options o("combined", kwargs);
  CombinedOptions options;
  py::object formation_arg = py::none(), placement_arg = py::none(), lambda = py::none(), lower = py::none();
  o.take("formation", formation_arg);
  o.take("lambda_", lambda);  // `lambda` is a Python keyword: lambda_=, or **{"lambda": ...}
  o.take("lambda", lambda);
  o.take("dispersion", options.dispersion);
  o.take("fingers", options.fingers);
  o.take("lower", lower);  // a number; -math.inf: none (squeezing)
  const bool lambda_given = !lambda.is_none(), lower_given = !lower.is_none();
  if (lambda_given) options.lambda = lambda.cast<double>();
  if (lower_given) options.lower = lower.cast<double>();
  o.take("threads", options.threads);
  o.take("placement", placement_arg);
  bool crosscheck = false;
  o.take("crosscheck", crosscheck);
#ifdef CAGING_HAVE_PLANNERS
  planners::CrossCheckRequest check;
  take_check_budget(o, check);
#endif
  SetValidation physics = take_set_validation(o);
#ifdef CAGING_HAVE_PLANNERS
  physics.seed = check.seed;  // --seed: the crosscheck's and the physics' base seed
#endif
  o.finish();
  const RobustInput in = robust_input(object, "combined");
  if (in.bounds || in.finger_radius > 0.0)
    throw InputError(in.name + ": combined caging takes an exact object (this one has shape bounds or a finger radius)");
  if (in.object.dimension != 2) throw InputError(in.name + ": combined caging is 2D only");
  // The arguments override the scene's settings.
  const CombinedSceneSettings from_scene = combined_scene_settings(in.scene, in.name);
  if (!lambda_given) options.lambda = from_scene.lambda.value_or(options.lambda);
  if (!lower_given) options.lower = from_scene.lower.value_or(options.lower);
  const py::object formation = options.dispersion.empty() ? formation_or_scene(formation_arg, in.scene) : formation_arg;
  if (formation.is_none() && options.dispersion.empty())
    throw InputError("combined: give formation or dispersion (with fingers)");
  if (!formation.is_none() && !options.dispersion.empty())
    throw InputError("combined: formation or dispersion, not both");
  const std::string formation_name = formation_arg.is_none() ? in.name + ": key 'formation'" : "formation";
  if (!formation.is_none())
    for (const auto& q : points_of(formation, formation_name)) options.formation.emplace_back(q(0), q(1));
  if (std::isnan(options.lower)) throw InputError("--lower: not a number");
  Placement placement;
  std::string what = "placement";
  if (!placement_arg.is_none()) {
    placement = points_of(placement_arg, "placement");
  } else if (!options.formation.empty()) {
    for (const auto& q : options.formation) placement.push_back(Eigen::VectorXd(q));
    what = formation_name;
  }
  std::vector<Eigen::Vector2d> points;
  for (const auto& q : placement) points.emplace_back(q(0), q(1));
  check_fingers_outside(in.object, points, what);
  Report out{"combined", {}, {}};
  out.json = interruptible([&] {
    const CombinedCaging caging(in.object, options);
    Json j = combined_to_json(caging.result(), in.name, /*with_timing=*/false);
    if (!placement.empty()) j["query"] = combined_answer_to_json(placement, caging.query(placement));
    if (crosscheck) {
#ifdef CAGING_HAVE_PLANNERS
      planners::validate_request(check);
      j["crosscheck"] = planners::crosscheck_cages(combined_checked_setting(in.object, in.name, caging.result()),
                                                   combined_claims(caging.result()), check, collect(out))
                            .json;
#else
      throw InputError("combined(): crosscheck needs the module built with the planners");
#endif
    }
    if (physics.validate)
      j["validation"] = validated_sets(physics, combined_checked_setting(in.object, in.name, caging.result()),
                                       combined_claims(caging.result()), "combined", collect(out));
    return j;
  });
  return out;
}

}  // namespace

void bind_robust(py::module_& m) {
  m.def("combined", &combined, py::arg("object"),
        "Combined squeezing-stretching caging (2D, thesis chapter VII): object is a path (a scene gives the "
        "formation and its \"combined\" lambda and lower, which the options override) or a caging.Object. "
        "Options formation ((n, 2) array: the formation-fixing dispersion delta_p^2) with lambda_, or dispersion "
        "('adj2') with fingers; lower (the lower bound, default 0; -math.inf: squeezing), threads, placement (to "
        "query; default the formation), crosscheck (with eps, time, seed, iterations), validate (the physics protocol "
        "on every set, with trials (default 5), engine, seconds, margin, finger_radius, exceed_factor, timestep; seed "
        "as for crosscheck). Returns a Report whose to_json() equals `caging combined --json`.");
  m.def("robust", &robust, py::arg("object"), py::arg("formation") = py::none(),
        "Robust caging (thesis chapter VIII): object is a path (a scene gives the object, its \"formation\" and "
        "its \"robust\" p, m, M and axis, which the arguments override), a caging.Object or caging.Bounds; formation an "
        "(n, 2) array of the fingers to keep up to a rigid motion, or (n, 3) for a 3D object, whose formation "
        "turns about a fixed axis only (axis: 'x', 'y', 'z' (default), 'ax,ay,az' or a 3-sequence). Options p (1, 2 or 'inf'), m, M, threads, "
        "placement (the grasp to rate; default the formation as placed), crosscheck (the OMPL checker on every set; "
        "with eps, time, seed, iterations), validate (the physics protocol on every set, with trials (default 5), "
        "engine, seconds, margin, finger_radius, exceed_factor, timestep; seed as for crosscheck). Returns a Report "
        "whose to_json() equals `caging robust --json`: solution_sets, query (the grasp's tolerance), crosscheck, "
        "validation.");
}

}  // namespace caging::python
