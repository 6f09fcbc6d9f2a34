#pragma once
// What the binding files share: keyword options, the conversions between
// numpy arrays and placements, and running a computation so that Ctrl-C
// interrupts it.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <exception>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "caging/run/caging_run.h"
#include "caging/support/cancellation.h"
#include "caging/support/error.h"
#include "caging/io/result_json.h"
#include "caging/geometry/shape_bounds.h"
#include "caging/solvers/deformation.h"
#ifdef CAGING_HAVE_VALIDATION
#include "caging/validation/campaign.h"
#endif

namespace caging::python {

namespace py = pybind11;

/// Keyword options of one call: each is taken into its field by name (the
/// CLI's long option with '-' as '_'); what is left over is a TypeError, as
/// for any Python function.
class Options {
 public:
  Options(const char* function, const py::kwargs& kwargs) : function_(function), kwargs_(kwargs) {}

  template <class T>
  bool take(const char* name, T& field) {
    if (!kwargs_.contains(name)) return false;
    used_.insert(name);
    const py::handle value = kwargs_[name];
    if (value.is_none()) return false;
    try {
      field = value.cast<T>();
    } catch (const py::cast_error&) {
      throw py::type_error(std::string(function_) + "(): " + name + " has the wrong type or is out of range (" +
                           std::string(py::str(py::repr(value))) + ")");
    }
    return true;
  }

  /// Strings or one string (constraint="maxdist 1 2 3" or a list of them).
  bool take_strings(const char* name, std::vector<std::string>& field) {
    if (!kwargs_.contains(name)) return false;
    used_.insert(name);
    const py::handle value = kwargs_[name];
    if (value.is_none()) return false;
    if (py::isinstance<py::str>(value))
      field.push_back(value.cast<std::string>());
    else
      for (const auto& item : value) field.push_back(py::str(item).cast<std::string>());
    return true;
  }

  [[nodiscard]] bool has(const char* name) const { return kwargs_.contains(name); }

  /// TypeError naming the first keyword no field took.
  void finish() const {
    for (const auto& item : kwargs_) {
      const std::string key = py::str(item.first);
      if (!used_.count(key))
        throw py::type_error(std::string(function_) + "() got an unexpected keyword argument '" + key + "'");
    }
  }

 private:
  const char* function_;
  const py::kwargs& kwargs_;
  std::set<std::string> used_;
};

/// min_quality= as --min-quality takes it: "Q", "Q%" or a number (object units).
void take_min_quality(Options& options, std::string& field);

/// The cage options of the CLI (add_cage_options), by their Python names.
void take_cage_options(Options& options, CageRequest& request);

/// The CLI's range checks of the cage options (CLI11 validators there).
void check_cage_request(const CageRequest& request);

#ifdef CAGING_HAVE_VALIDATION
/// The physics options (engine, trials, seconds, margin, seed, exceed_factor,
/// finger_radius, timestep) with the CLI's ranges; without `with_seed` the
/// caller takes "seed" itself (robust() and combined(): the crosscheck's).
void take_physics(Options& options, validation::PhysicsRequest& request, bool with_seed = true);
#endif

/// The scene of a call's object argument (None: the embedded default object;
/// a path; a caging.Object; caging.Bounds; or inner=/outer= options) with the
/// cage options taken from `options` into `request`. disc_fingers: also
/// finger_radius (grow the object for disc/sphere fingers).
/// p as the CLI writes it ("1", "2", "inf") or as a number (1, 2, math.inf).
[[nodiscard]] DeformationNorm robust_norm(const py::handle& p);
/// A 2D placement or formation as an (n, 2) array-like, n its length.
[[nodiscard]] Placement points_of(const py::object& value, const std::string& what);

[[nodiscard]] Scene scene_of(const py::handle& object, Options& options, CageRequest& request, bool disc_fingers);

/// A scene of in-memory shape bounds with the request's overrides.
[[nodiscard]] Scene bounds_scene(const ShapeBounds& bounds, const CageRequest& request);

/// A computed CagingRun with its scene and request: caging.CageResult.
struct Cages {
  Scene scene;
  CageRequest request;
  std::shared_ptr<const CagingRun> run;
};

/// The roadmap of a scene (interruptible; a large one's estimate on stderr).
[[nodiscard]] std::shared_ptr<const CagingRun> build_run(const Scene& scene, const CageRequest& request);

/// What a check (or robust caging) returns to Python: caging.Report, the
/// CLI's JSON and the lines it prints.
struct Report {
  std::string kind;
  Json json;
  std::vector<std::string> lines;
};

/// A line sink that keeps the lines in the report.
[[nodiscard]] inline auto collect(Report& r) {
  return [&r](const std::string& line) { r.lines.push_back(line); };
}

void bind_objects(py::module_& m);
void bind_cages(py::module_& m);
void bind_checks(py::module_& m);  // registers caging.Report
void bind_robust(py::module_& m);  // after bind_checks

/// A path (str or os.PathLike) as a string; empty for None.
[[nodiscard]] std::string path_of(const py::handle& value);

/// An (fingers, dim) array from a placement.
[[nodiscard]] py::array_t<double> placement_array(const Placement& placement);

/// A placement from an (fingers, dim) array-like; InputError naming `what`
/// for a wrong shape or a coordinate that is not finite.
[[nodiscard]] Placement placement_of(const py::handle& value, int fingers, int dimension, const std::string& what);

/// Ctrl-C during a computation with the GIL released: on Python's main
/// thread (where Python handles SIGINT) a handler of our own asks the
/// computation to stop; afterwards Python's handler is back and is run.
/// Returns whether the handler was installed (main thread only).
bool install_interrupt_handler();
/// Puts Python's SIGINT handler back; true when a Ctrl-C came meanwhile.
bool restore_interrupt_handler(bool installed);
/// Records the main thread (at import).
void remember_main_thread();

/// Runs f() with the GIL released, in this thread (a new thread would cost a
/// millisecond of fresh malloc arena per call). A Ctrl-C on the main thread
/// asks the computation to stop (it polls within a second) and is then
/// raised as Python's handler raises it: KeyboardInterrupt.
template <class F>
auto interruptible(F&& f) -> std::invoke_result_t<F> {
  using R = std::invoke_result_t<F>;
  std::optional<R> result;
  std::exception_ptr failure;
  const bool installed = install_interrupt_handler();
  {
    py::gil_scoped_release release;
    try {
      result.emplace(f());
    } catch (...) {
      failure = std::current_exception();
    }
  }
  if (restore_interrupt_handler(installed)) {
    clear_cancellation();
    PyErr_SetInterruptEx(SIGINT);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

/// JSON text as the CLI writes it (--json FILE).
[[nodiscard]] inline std::string json_text(const Json& json) { return dump_json(json); }

/// A JSON value as Python objects (json.loads of its text).
[[nodiscard]] py::object json_object(const Json& json);

}  // namespace caging::python
