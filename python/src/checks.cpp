// The three checks from Python: the OMPL escape search (check, crosscheck),
// the physics protocol (validate, simulate, the MJCF of a trial) and the
// report. Each returns a Report: the CLI's JSON and the lines it prints.
#include <optional>

#include "bindings.h"

#ifdef CAGING_HAVE_PLANNERS
#ifdef CAGING_HAVE_IMPORTERS
#include "caging/importers/model_scene.h"
#endif
#include "caging/planners/check_runs.h"
#endif
#ifdef CAGING_HAVE_VALIDATION
#include "caging/validation/campaign.h"
#endif
#ifdef CAGING_HAVE_REPORTS
#include "caging/reports/report_run.h"
#endif

namespace caging::python {
namespace {

/// What a check returns: the JSON the CLI writes with --json, and the lines it prints.

// A cage id argument: None = every set (-1); an int; else TypeError.
int cage_id(const py::object& cage) {
  if (cage.is_none()) return -1;
  if (!py::isinstance<py::int_>(cage) || py::isinstance<py::bool_>(cage)) throw py::type_error("cage: expected an int");
  return cage.cast<int>();
}

// Each of its lines into report.lines.

// The cages a check works on: a CageResult's (its options fixed), or computed
// from the object with the call's cage options.
Cages cages_for(const py::object& object, Options& o, bool disc_fingers) {
  if (py::isinstance<Cages>(object)) {
    for (const char* name :
         {"mode", "fingers", "ghost_fingers", "dispersion", "box", "triangulation", "decomposition", "constraint",
          "constraints", "threads", "max_subproblems", "inner", "outer", "arc_segments", "sphere_subdivisions",
          "min_quality", "tolerance", "max_vertices", "max_cells", "repair"})
      if (o.has(name))
        throw py::type_error(std::string("option '") + name +
                             "' cannot change a CageResult: pass the object to recompute, or omit the option");
    if (disc_fingers && o.has("finger_radius"))
      throw py::type_error("option 'finger_radius' cannot change a CageResult");
    return object.cast<Cages>();
  }
  Cages c;
  c.scene = scene_of(object, o, c.request, disc_fingers);
  return c;
}

void compute(Cages& c) {
  if (c.run) return;
  c.run = build_run(c.scene, c.request);
}

#ifdef CAGING_HAVE_PLANNERS
// The OMPL search's planner and budget, named alike in check() and crosscheck().
template <class Request>
void take_search_budget(Options& o, Request& r) {
  o.take("planner", r.planner);
  o.take("time", r.time);
  o.take("seed", r.seed);
  o.take("iterations", r.iterations);
}

Report check(const py::object& object, const py::object& placement, double level, const py::kwargs& kwargs) {
  Options o("check", kwargs);
  planners::CheckRequest r;
  o.take("mode", r.mode);
  take_search_budget(o, r);
  o.take("box", r.box);
  o.finish();
  Scene scene;
  if (py::isinstance<Object>(object)) {
    scene.object = object.cast<Object>();
    scene.object_path = scene.object.source;
  } else if (!path_of(object).empty()) {
#ifdef CAGING_HAVE_IMPORTERS
    scene = load_scene(path_of(object), mjcf_model_reader());
#else
    scene = load_scene(path_of(object));
#endif
    r.label = path_of(object);
  } else {
    throw py::type_error("check(): object must be a path or a caging.Object (two fingers, or a scene's count)");
  }
  const Placement p = placement_of(placement, scene.fingers, scene.object.dimension, "placement");
  Report out{"check", {}, {}};
  out.json = interruptible([&] { return planners::run_check(checked_setting(scene), p, level, r, collect(out)).json; });
  return out;
}

Report crosscheck(const py::object& object, const py::kwargs& kwargs) {
  Options o("crosscheck", kwargs);
  planners::CrossCheckRequest r;
  o.take("eps", r.eps);
  take_search_budget(o, r);
  o.take("perturbed", r.perturbed);
  o.take("tightness_runs", r.tightness_runs);
  Cages c = cages_for(object, o, /*disc_fingers=*/true);
  o.finish();
  planners::validate_request(r);
  compute(c);
  r.box = c.request.box;
  Report out{"crosscheck", {}, {}};
  out.json = interruptible([&] {
    return planners::crosscheck_cages(checked_setting(c.scene), claims_of(c.run->result()), r, collect(out)).json;
  });
  return out;
}
#endif

#ifdef CAGING_HAVE_VALIDATION
}  // namespace

void take_physics(Options& o, validation::PhysicsRequest& r, bool with_seed) {
  o.take("engine", r.engine);
  o.take("trials", r.trials);
  o.take("seconds", r.seconds);
  o.take("margin", r.margin);
  if (with_seed) o.take("seed", r.seed);
  o.take("exceed_factor", r.exceed_factor);
  o.take("finger_radius", r.finger_radius);
  o.take("timestep", r.timestep);
  // The CLI's ranges (CLI11 checks there).
  if (r.trials < 1 || r.trials > 1000000) throw InputError("--trials: expected 1 to 1000000");
  if (!(r.seconds >= 0.01 && r.seconds <= 600.0)) throw InputError("--seconds: expected 0.01 to 600");
  if (!(r.margin >= 0.0 && r.margin <= 0.9)) throw InputError("--margin: expected 0 to 0.9");
  if (!(r.exceed_factor >= 1.01 && r.exceed_factor <= 100.0)) throw InputError("--exceed-factor: expected 1.01 to 100");
  if (!(r.finger_radius >= 0.0 && r.finger_radius <= 1e12)) throw InputError("--finger-radius: expected 0 to 1e12");
  if (!(r.timestep >= 1e-5 && r.timestep <= 0.01)) throw InputError("--timestep: expected 1e-5 to 0.01");
}

namespace {

Report validate(const py::object& object, const py::object& cage, const py::kwargs& kwargs) {
  Options o("validate", kwargs);
  validation::ValidateRequest r;
  take_physics(o, r.physics);
  o.take("control", r.control);
  Cages c = cages_for(object, o, /*disc_fingers=*/false);
  o.finish();
  const CheckedSetting setting = checked_setting(c.scene);
  validation::check_physics_scene(setting, "validate");
  compute(c);
  const auto claims = claims_of(c.run->result(), cage_id(cage));
  r.sets = c.run->result().solution_sets.size();
  r.notes = c.run->notes();
  Report out{"validate", {}, {}};
  out.json = interruptible([&] { return validation::validate_claims(setting, claims, r, collect(out)).json; });
  return out;
}

// A placement argument read before any work (its mistakes are said at once).
std::optional<Placement> placement_arg(const Cages& c, const py::object& placement, const py::object& cage) {
  if (!placement.is_none() && !cage.is_none()) throw InputError("simulate: give placement or cage, not both");
  if (placement.is_none()) return std::nullopt;
  return placement_of(placement, c.scene.fingers, c.scene.object.dimension, "placement");
}

// The claims of simulate/mjcf: a placement's modes, or the sets (one cage).
std::vector<Claim> simulate_claims_of(const Cages& c, const std::optional<Placement>& p, const py::object& cage) {
  if (!p) return claims_of(c.run->result(), cage_id(cage));
  const CageOptions modes = cage_options_for(c.request, c.scene);
  return claims_of(*p, c.run->query(*p), modes.squeeze, modes.stretch);
}

Report simulate(const py::object& object, const py::object& placement, const py::object& cage,
                const py::kwargs& kwargs) {
  Options o("simulate", kwargs);
  validation::SimulateRequest r;
  take_physics(o, r.physics);
  bool exceed = false, control = false;
  o.take("exceed", exceed);
  o.take("control", control);
  o.take("save_mjcf", r.save_mjcf);
  Cages c = cages_for(object, o, /*disc_fingers=*/false);
  o.finish();
  const CheckedSetting setting = checked_setting(c.scene);
  validation::check_physics_scene(setting, "simulate");
  const std::optional<Placement> p = placement_arg(c, placement, cage);
  compute(c);
  const auto claims = simulate_claims_of(c, p, cage);
  r.within = !exceed;
  r.exceeded = exceed || control;
  r.single = cage_id(cage) >= 0 || p.has_value();
  r.one_run_json = r.single && !control;
  Report out{"simulate", {}, {}};
  out.json = interruptible([&] { return validation::simulate_claims(setting, claims, r, collect(out)).json; });
  return out;
}

std::string mjcf(const py::object& object, const py::object& placement, const py::object& cage,
                 const py::kwargs& kwargs) {
  Options o("mjcf", kwargs);
  validation::PhysicsRequest r;
  take_physics(o, r);
  Cages c = cages_for(object, o, /*disc_fingers=*/false);
  o.finish();
  const CheckedSetting setting = checked_setting(c.scene);
  validation::check_physics_scene(setting, "mjcf");
  if (placement.is_none() && cage_id(cage) < 0) throw InputError("mjcf: give a placement or a cage id");
  const std::optional<Placement> p = placement_arg(c, placement, cage);
  compute(c);
  return validation::claim_mjcf(setting, simulate_claims_of(c, p, cage).front(), r);
}
#endif

#ifdef CAGING_HAVE_REPORTS
Report report(const py::object& objects, const std::string& out_dir, const py::kwargs& kwargs) {
  if (out_dir.empty()) throw py::type_error("report() needs out=DIR");
  Options o("report", kwargs);
  CageRequest cage;
  o.take("mode", cage.mode);
  o.take("fingers", cage.fingers);
  o.take("dispersion", cage.dispersion);
  o.take_strings("constraint", cage.constraints);
  o.take_strings("constraints", cage.constraints);
  o.take("box", cage.box);
  o.take("threads", cage.threads);
  o.take("repair", cage.repair);
  o.take("max_cells", cage.max_cells);
  o.take("tolerance", cage.tolerance);
  o.take("max_vertices", cage.max_vertices);
  take_min_quality(o, cage.min_quality);
  check_cage_request(cage);
  reports::ReportOptions options;
  o.take("sets", options.checked_sets);
  o.take("figures", options.figure_sets);
  o.take("iterations", options.crosscheck_iterations);
  o.take("time", options.crosscheck_time);
  o.take("trials", options.trials);
  o.take("seconds", options.seconds);
  o.take("seed", options.seed);
  o.take("frames", options.frames);
  o.take("timing", options.timing);
  // The CLI's ranges (CLI11 checks there).
  if (options.checked_sets < 0 || options.checked_sets > 1000) throw InputError("--sets: expected 0 to 1000");
  if (options.figure_sets < 0 || options.figure_sets > 1000) throw InputError("--figures: expected 0 to 1000");
  if (options.crosscheck_iterations < 1 || options.crosscheck_iterations > 100000000)
    throw InputError("--iterations: expected 1 to 100000000");
  if (!(options.crosscheck_time >= 0.01 && options.crosscheck_time <= 3600.0))
    throw InputError("--time: expected 0.01 to 3600");
  if (options.trials < 1 || options.trials > 100000) throw InputError("--trials: expected 1 to 100000");
  if (!(options.seconds >= 0.05 && options.seconds <= 600.0)) throw InputError("--seconds: expected 0.05 to 600");
  if (options.frames < 0 || options.frames > 200) throw InputError("--frames: expected 0 to 200");
  std::string engine = "both", size = "640x480", snapshot_size = "480x360";
  bool no_crosscheck = false, no_physics = false, quiet = true;
  o.take("engine", engine);
  o.take("size", size);
  o.take("snapshot_size", snapshot_size);
  o.take("no_crosscheck", no_crosscheck);
  o.take("no_physics", no_physics);
  o.take("quiet", quiet);
  // Kept formations: robust (2D; 3D about axis) and, with combined=True (2D), combined caging of a formation.
  reports::FormationRequest kept;
  py::object formation = py::none(), p = py::str("2");  // as robust()
  o.take("formation", formation);
  o.take("p", p);
  o.take("m", kept.m);
  o.take("M", kept.M);
  o.take("combined", kept.combined);
  o.take("lambda_", kept.lambda);
  o.take("lower", kept.lower);
  o.take("formation_eps", kept.robust_eps);
  std::string axis = "z";
  o.take("axis", axis);  // a 3D formation's fixed axis
  o.finish();
  if (!formation.is_none()) {
    // (n, 2) for 2D objects, (n, 3) for 3D ones (turning about axis).
    const bool spatial = py::len(formation) > 0 && py::len(formation[py::int_(0)]) == 3;
    if (spatial) {
      for (const auto& q : placement_of(formation, static_cast<int>(py::len(formation)), 3, "formation"))
        kept.formation_3d.emplace_back(q(0), q(1), q(2));
      kept.axis = axis;
    } else {
      for (const auto& q : points_of(formation, "formation")) kept.formation.emplace_back(q(0), q(1));
    }
    kept.norm = robust_norm(p);
    if (std::isnan(kept.lower)) throw InputError("--lower: not a number");
  } else if (kept.combined) {
    throw InputError("--combined: give formation");
  }
  if (engine != "mujoco" && engine != "bullet" && engine != "both")
    throw InputError("--engine: expected mujoco, bullet or both, got '" + engine + "'");
  reports::parse_size(size, "--size", options.width, options.height);
  reports::parse_size(snapshot_size, "--snapshot-size", options.snapshot_width, options.snapshot_height);
  options.crosscheck = !no_crosscheck;
  options.physics = !no_physics;
  options.mujoco = engine != "bullet";
  options.bullet = engine != "mujoco";
  std::vector<std::pair<std::string, std::string>> inputs;
  if (objects.is_none())
    inputs = reports::canonical_objects(CAGING_SOURCE_DIR);
  else if (!path_of(objects).empty())
    inputs.emplace_back(path_of(objects), path_of(objects));
  else
    for (const auto& item : objects) inputs.emplace_back(path_of(item), path_of(item));
  for (const auto& [path, shown] : inputs)
    if (path.empty()) throw py::type_error("report: objects must be paths");
  Report out{"report", {}, {}};
  out.json = interruptible([&] {
    reports::Progress progress = reports::Progress::on_stderr(quiet);
    const reports::ReportSummary s =
        reports::write_report(inputs, cage, options, out_dir, progress, collect(out), kept);
    out.lines.push_back(
        printf_line("report: %d objects, %d solution sets, %d images, %d cross-check consistency "
                    "failures, %.1f s",
                    s.objects, s.solution_sets, s.images, s.consistency_failures, s.seconds));
    out.lines.push_back("report: wrote " + s.index_html);
    return s.json;
  });
  return out;
}
#endif

}  // namespace

void bind_checks(py::module_& m) {
  py::class_<Report>(m, "Report",
                     "The result of a check: to_json() is what the CLI writes with --json; str() the lines it prints; "
                     "top-level JSON keys read as attributes (r.summary, r.cages).")
      .def_readonly("kind", &Report::kind, "check, crosscheck, validate, simulate, report or robust")
      .def_readonly("lines", &Report::lines, "the lines the CLI prints")
      .def("to_json", [](const Report& r) { return json_text(r.json); })
      .def("to_dict", [](const Report& r) { return json_object(r.json); })
      .def("__getitem__",
           [](const Report& r, const std::string& key) {
             if (!r.json.is_object() || !r.json.contains(key)) throw py::key_error(key);
             return json_object(r.json[key]);
           })
      .def("__getattr__",
           [](const Report& r, const std::string& key) {
             if (!r.json.is_object() || !r.json.contains(key))
               throw py::attribute_error("'Report' (" + r.kind + ") has no key '" + key + "'");
             return json_object(r.json[key]);
           })
      .def("__str__",
           [](const Report& r) {
             std::string s;
             for (const auto& line : r.lines) s += line + "\n";
             return s;
           })
      .def("__repr__", [](const Report& r) { return "<caging.Report " + r.kind + ">"; });

#ifdef CAGING_HAVE_PLANNERS
  m.def("check", &check, py::arg("object"), py::arg("placement"), py::arg("level"),
        "The independent OMPL escape search from a placement ((fingers, dim) array) below (mode='squeeze') or above "
        "(mode='stretch') a level: options planner, time, seed, iterations, box. Returns a Report (result: escaped, "
        "not_found or inconclusive; path).");
  m.def("crosscheck", &crosscheck, py::arg("object"),
        "OMPL consistency and tightness of every cage: object is a CageResult (its cages) or what cages() takes "
        "(with its options). Options eps, time, iterations, seed, perturbed, tightness_runs, planner. Returns a Report "
        "whose "
        "to_json() equals `caging crosscheck --json`.");
#endif
#ifdef CAGING_HAVE_VALIDATION
  m.def("validate", &validate, py::arg("object"), py::arg("cage") = py::none(),
        "The physics protocol (MuJoCo and Bullet) on every cage (or one cage id): object is a CageResult or what "
        "cages() takes. Options engine, trials, seconds, margin, seed, exceed_factor, finger_radius (the physics "
        "finger), timestep, control. Returns a Report equal to `caging validate --json`.");
  m.def("simulate", &simulate, py::arg("object"), py::arg("placement") = py::none(), py::arg("cage") = py::none(),
        "Physics trials of a placement or of one cage (or every cage): options as validate() plus exceed, control, "
        "save_mjcf. Returns a Report equal to `caging simulate --json`.");
  m.def("mjcf", &mjcf, py::arg("object"), py::arg("placement") = py::none(), py::arg("cage") = py::none(),
        "The MuJoCo scene (MJCF text) of a cage's or a placement's trial within tolerance; loadable with "
        "mujoco.MjModel.from_xml_string when MuJoCo's Python package is installed.");
#endif
#ifdef CAGING_HAVE_REPORTS
  m.def("report", &report, py::arg("objects") = py::none(), py::arg("out") = "",
        "The whole pipeline (cages, OMPL cross-check, physics, figures) for objects (paths; None: the canonical "
        "set) written to out/index.html, report.json and PNGs. Options as `caging report` (sets, figures, "
        "iterations, time, trials, seconds, engine, seed, size, snapshot_size, frames, no_crosscheck, no_physics, "
        "timing, quiet; formation=[(x, y), ...] (3D objects: [(x, y, z), ...] with axis) with p, m, M, "
        "formation_eps and combined=True with lambda_ and lower for the kept-formation part). Returns a Report "
        "whose to_json() is report.json.");
#endif
}

}  // namespace caging::python
