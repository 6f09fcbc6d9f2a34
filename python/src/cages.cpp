// caging.cages() and the CageResult it returns: solution sets as Python
// objects with numpy arrays, the CLI's JSON and table, and vectorized queries
// on the pre-built roadmap.
#include <cmath>
#include <limits>
#include <thread>

#include "bindings.h"

namespace caging::python {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Placements per stretch of work between two looks for Ctrl-C.
constexpr py::ssize_t kQueryChunk = 4096;

}  // namespace

std::shared_ptr<const CagingRun> build_run(const Scene& scene, const CageRequest& request) {
  (void)cage_options_for(request, scene);  // the box, the decomposition: before any work
  return interruptible([&] {
    return std::make_shared<const CagingRun>(scene, request, [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());  // minutes of work: said before it starts
    });
  });
}

namespace {

Cages compute_cages(const py::object& object, const py::kwargs& kwargs) {
  Options o("cages", kwargs);
  Cages c;
  c.scene = scene_of(object, o, c.request, /*disc_fingers=*/true);
  c.run = build_run(c.scene, c.request);
  return c;
}

/// The answers of one query call: the placements (an (N, fingers, dim)
/// copy of the input) and per placement the answer or why there is none.
struct QueryAnswers {
  py::array_t<double> placements;
  std::vector<TwoFingerCaging::QueryAnswer> answers;
  std::vector<std::string> errors;  ///< per placement: why it could not be answered (invalid="skip"), else empty

  [[nodiscard]] Placement placement(std::size_t k) const {
    const int fingers = static_cast<int>(placements.shape(1)), dim = static_cast<int>(placements.shape(2));
    Placement p(static_cast<std::size_t>(fingers), Eigen::VectorXd(dim));
    fill(k, p);
    return p;
  }
  void fill(std::size_t k, Placement& p) const {
    const auto fingers = static_cast<std::size_t>(placements.shape(1));
    const auto dim = static_cast<Eigen::Index>(placements.shape(2));
    const double* x = placements.data() + k * fingers * static_cast<std::size_t>(dim);
    for (std::size_t f = 0; f < fingers; ++f, x += dim) p[f] = Eigen::Map<const Eigen::VectorXd>(x, dim);
  }
};

struct ModeArrays {
  py::array_t<bool> caged;
  py::array_t<double> critical_value;
  py::array_t<int> solution_set;
  py::array_t<double> dispersion;
};

ModeArrays mode_arrays(const QueryAnswers& q, bool stretch, bool inner) {
  const auto n = static_cast<py::ssize_t>(q.answers.size());
  ModeArrays out{py::array_t<bool>(n), py::array_t<double>(n), py::array_t<int>(n), py::array_t<double>(n)};
  auto caged = out.caged.mutable_unchecked<1>();
  auto critical = out.critical_value.mutable_unchecked<1>();
  auto set = out.solution_set.mutable_unchecked<1>();
  auto dispersion = out.dispersion.mutable_unchecked<1>();
  for (py::ssize_t k = 0; k < n; ++k) {
    const auto& full = q.answers[static_cast<std::size_t>(k)];
    const TwoFingerCaging::ModeAnswer* a = &(stretch ? full.stretch : full.squeeze);
    if (inner) a = full.inner ? &(stretch ? full.inner->stretch : full.inner->squeeze) : nullptr;
    const bool valid = q.errors[static_cast<std::size_t>(k)].empty();
    caged(k) = a && a->caged;
    critical(k) = a && a->critical_value ? *a->critical_value : kNaN;
    set(k) = a && a->solution_set ? *a->solution_set : -1;
    dispersion(k) = a && valid ? a->dispersion : kNaN;
  }
  return out;
}

// (N, fingers, dim) placements (or one (fingers, dim)) as a contiguous
// (N, fingers, dim) copy; InputError for a wrong shape or a coordinate that is not finite.
py::array_t<double> placements_of(const py::handle& value, const CagingRun& run) {
  using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
  Array a;
  try {
    a = Array::ensure(value);
  } catch (const py::error_already_set&) {
  }
  const int fingers = run.placement_fingers(), dim = run.dimension();
  const std::string shape = "(N, " + std::to_string(fingers) + ", " + std::to_string(dim) + ")";
  if (!a || (a.ndim() != 3 && a.ndim() != 2)) throw InputError("placements: expected an array of shape " + shape);
  const py::ssize_t n = a.ndim() == 3 ? a.shape(0) : 1;
  const py::ssize_t f = a.shape(a.ndim() - 2), d = a.shape(a.ndim() - 1);
  if (f != fingers || d != dim)
    throw InputError("placements: expected an array of shape " + shape + ", got fingers " + std::to_string(f) +
                     " and dimension " + std::to_string(d));
  py::array_t<double> out({n, f, d});
  std::copy(a.data(), a.data() + a.size(), out.mutable_data());
  out.attr("setflags")(py::arg("write") = false);  // the answers are of these placements
  const double* p = out.data();
  for (py::ssize_t k = 0; k < out.size(); ++k)
    if (!std::isfinite(p[k]))
      throw InputError("placements: placement " + std::to_string(k / (f * d)) + ", finger " +
                       std::to_string(k / d % f + 1) + ": coordinate " + std::to_string(k % d + 1) + " is not finite");
  return out;
}

// Answers every placement with the GIL released (other Python threads run,
// and may query the same roadmap), `threads` at a time, looking for Ctrl-C
// between chunks.
QueryAnswers query_all(const Cages& c, const py::handle& value, int threads, const std::string& invalid) {
  if (threads < 1 || threads > 64) throw InputError("threads: expected 1 to 64, got " + std::to_string(threads));
  if (invalid != "raise" && invalid != "skip")
    throw InputError("invalid: expected 'raise' or 'skip', got '" + invalid + "'");
  const bool skip = invalid == "skip";
  QueryAnswers q;
  q.placements = placements_of(value, *c.run);
  const auto n = static_cast<py::ssize_t>(q.placements.shape(0));
  q.answers.resize(static_cast<std::size_t>(n));
  q.errors.resize(static_cast<std::size_t>(n));
  const Placement shape = n > 0 ? q.placement(0) : Placement{};
  for (py::ssize_t begin = 0; begin < n; begin += kQueryChunk) {
    const py::ssize_t end = std::min(n, begin + kQueryChunk);
    // Per thread: the first placement it could not answer, and why.
    std::vector<std::pair<py::ssize_t, std::exception_ptr>> failures(static_cast<std::size_t>(threads), {n, nullptr});
    {
      py::gil_scoped_release release;
      auto work = [&](int t) {
        Placement p = shape;  // one buffer per thread: no allocation per placement
        for (py::ssize_t k = begin + t; k < end; k += threads) {
          const auto i = static_cast<std::size_t>(k);
          q.fill(i, p);
          try {
            q.answers[i] = c.run->query(p);
          } catch (const InputError& e) {
            // "placement: finger 2 is inside the object" -> "placement 7: finger 2 ..."
            std::string what = e.what();
            if (what.rfind("placement: ", 0) == 0) what.erase(0, 11);
            if (skip) {
              q.errors[i] = what;
              continue;
            }
            failures[static_cast<std::size_t>(t)] = {
                k, std::make_exception_ptr(InputError("placement " + std::to_string(k) + ": " + what))};
            return;
          } catch (...) {
            failures[static_cast<std::size_t>(t)] = {k, std::current_exception()};
            return;
          }
        }
      };
      if (threads == 1 || end - begin < 2 * threads) {
        for (int t = 0; t < threads; ++t) work(t);
      } else {
        std::vector<std::thread> pool;
        for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
        work(0);
        for (auto& th : pool) th.join();
      }
    }
    // The first failing placement in order, whatever the thread that met it.
    const auto first = std::min_element(failures.begin(), failures.end(),
                                        [](const auto& a, const auto& b) { return a.first < b.first; });
    if (first->second) std::rethrow_exception(first->second);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  return q;
}

py::dict stats_of(const Cages& c) {
  return json_object(cages_to_json(c.run->result(), c.scene.object_path, true)["stats"]);
}

}  // namespace

// Per placement, the first finger (from 1) inside a hole or enclosed void, 0 for none.
py::array_t<int> hole_fingers(const QueryAnswers& q, bool voids) {
  py::array_t<int> a(static_cast<py::ssize_t>(q.answers.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t k = 0; k < q.answers.size(); ++k) {
    int finger = 0;
    for (const auto& h : q.answers[k].in_holes)
      if (h.in_void == voids && finger == 0) finger = h.finger;
    v(static_cast<py::ssize_t>(k)) = finger;
  }
  return a;
}

void bind_cages(py::module_& m) {
  py::class_<HoleCage>(m, "HoleCage",
                       "A 2D hole of the object: one finger inside it cages the object at every dispersion.")
      .def_readonly("hole", &HoleCage::hole)
      .def_readonly("polygon", &HoleCage::file_polygon, "the hole's polygon number in the file (-1: made by a union)")
      .def_readonly("fingers", &HoleCage::fingers, "the real fingers (from 1) each of which alone cages it there")
      .def_property_readonly(
          "point", [](const HoleCage& h) { return py::array_t<double>(2, h.point.data()); },
          "a finger position inside the hole (user frame)")
      .def_readonly("clearance", &HoleCage::clearance, "the point's distance to the hole's boundary")
      .def("__repr__", [](const HoleCage& h) {
        return "<caging.HoleCage hole " + std::to_string(h.hole) + " clearance " + std::to_string(h.clearance) + ">";
      });
  py::class_<VoidCage>(m, "VoidCage",
                       "An enclosed void of a 3D object: one finger inside it cages the object at every dispersion.")
      .def_readonly("void", &VoidCage::void_index)
      .def_readonly("fingers", &VoidCage::fingers, "the real fingers (from 1) each of which alone cages it there")
      .def_property_readonly(
          "point", [](const VoidCage& v) { return py::array_t<double>(3, v.point.data()); },
          "a finger position inside the void (user frame)")
      .def_readonly("clearance", &VoidCage::clearance, "the point's distance to the void's boundary")
      .def("__repr__", [](const VoidCage& v) {
        return "<caging.VoidCage void " + std::to_string(v.void_index) + " clearance " + std::to_string(v.clearance) +
               ">";
      });

  py::class_<SolutionSet>(m, "SolutionSet", "One solution set: a maximal connected set of caging placements.")
      .def_readonly("id", &SolutionSet::id)
      .def_property_readonly(
          "mode", [](const SolutionSet& s) { return std::string(to_string(s.mode)); },
          "'squeeze' (holds while the dispersion stays below critical_value) or 'stretch' (above)")
      .def_readonly("critical_value", &SolutionSet::critical_value,
                    "the error tolerance in the object's units (inf: caged at any dispersion)")
      .def_property_readonly(
          "representative", [](const SolutionSet& s) { return placement_array(s.representative); },
          "(fingers, dim) array: the placement of least (squeeze) / greatest (stretch) dispersion; "
          "for two fingers a grasp")
      .def_readonly("representative_dispersion", &SolutionSet::representative_dispersion)
      .def_readonly("quality", &SolutionSet::quality, "|critical_value - representative_dispersion|")
      .def_property_readonly(
          "finger_cells",
          [](const SolutionSet& s) {
            py::list out;
            for (const auto& cells : s.finger_cells)
              out.append(py::array_t<int>(static_cast<py::ssize_t>(cells.size()), cells.data()));
            return out;
          },
          "per finger, an integer array of the workspace cell ids (squeeze) or fine-decomposition vertex ids "
          "(stretch) where the finger may be in the set")
      .def("__repr__", [](const SolutionSet& s) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "<caging.SolutionSet %d %s critical %.6g quality %.6g>", s.id, to_string(s.mode),
                      s.critical_value, s.quality);
        return std::string(buf);
      });

  py::class_<QueryAnswers>(m, "QueryAnswers", "Answers of a vectorized query: per mode, arrays over the N placements.")
      .def("__len__", [](const QueryAnswers& q) { return q.answers.size(); })
      .def_property_readonly(
          "valid",
          [](const QueryAnswers& q) {
            py::array_t<bool> a(static_cast<py::ssize_t>(q.errors.size()));
            auto v = a.mutable_unchecked<1>();
            for (std::size_t k = 0; k < q.errors.size(); ++k) v(static_cast<py::ssize_t>(k)) = q.errors[k].empty();
            return a;
          },
          "False where a placement could not be answered (a finger inside the object; invalid='skip')")
      .def_readonly("placements", &QueryAnswers::placements, "the (N, fingers, dim) placements answered")
      .def_readonly("errors", &QueryAnswers::errors, "per placement, why it could not be answered (empty if it was)")
      .def_property_readonly("squeeze_caged", [](const QueryAnswers& q) { return mode_arrays(q, false, false).caged; })
      .def_property_readonly(
          "squeeze_critical_value", [](const QueryAnswers& q) { return mode_arrays(q, false, false).critical_value; },
          "NaN where not caged")
      .def_property_readonly(
          "squeeze_solution_set", [](const QueryAnswers& q) { return mode_arrays(q, false, false).solution_set; },
          "-1 where in no reported set")
      .def_property_readonly("dispersion",
                             [](const QueryAnswers& q) { return mode_arrays(q, false, false).dispersion; })
      .def_property_readonly("stretch_caged", [](const QueryAnswers& q) { return mode_arrays(q, true, false).caged; })
      .def_property_readonly("stretch_critical_value",
                             [](const QueryAnswers& q) { return mode_arrays(q, true, false).critical_value; })
      .def_property_readonly("stretch_solution_set",
                             [](const QueryAnswers& q) { return mode_arrays(q, true, false).solution_set; })
      .def_property_readonly(
          "inner_squeeze_caged", [](const QueryAnswers& q) { return mode_arrays(q, false, true).caged; },
          "shape bounds: caged by the inner bound alone (section 5.2)")
      .def_property_readonly("inner_squeeze_critical_value",
                             [](const QueryAnswers& q) { return mode_arrays(q, false, true).critical_value; })
      .def_property_readonly(
          "hole_finger", [](const QueryAnswers& q) { return hole_fingers(q, false); },
          "the first finger (from 1) inside a hole of the object, 0 where none is (then both modes are caged, "
          "unbounded)")
      .def_property_readonly(
          "void_finger", [](const QueryAnswers& q) { return hole_fingers(q, true); },
          "3D: the first finger (from 1) inside an enclosed void, 0 where none is (caged, unbounded)")
      .def(
          "to_json",
          [](const QueryAnswers& q) {
            Json answers = Json::array();
            for (std::size_t k = 0; k < q.answers.size(); ++k) {
              const Placement p = q.placement(k);
              answers.push_back(q.errors[k].empty()
                                    ? query_to_json(p, q.answers[k])
                                    : Json{{"placement", placement_to_json(p)}, {"error", q.errors[k]}});
            }
            return json_text(answers);
          },
          "The JSON array `caging query --placements FILE --json OUT` writes (a skipped placement: its error).");

  py::class_<Cages>(m, "CageResult",
                    "Every solution set of an object, with the pre-built roadmap for queries. Immutable: query() may "
                    "run from several threads at once.")
      .def_property_readonly("solution_sets", [](const Cages& c) { return c.run->result().solution_sets; })
      .def_property_readonly(
          "hole_cages", [](const Cages& c) { return c.run->result().hole_cages; },
          "2D: the holes a single finger cages the object in (at every dispersion)")
      .def_property_readonly(
          "void_cages", [](const Cages& c) { return c.run->result().void_cages; },
          "3D: the enclosed voids a single finger cages the object in (at every dispersion)")
      .def_property_readonly("dimension", [](const Cages& c) { return c.run->result().dimension; })
      .def_property_readonly("fingers", [](const Cages& c) { return c.run->result().fingers; })
      .def_property_readonly("ghost_fingers", [](const Cages& c) { return c.run->result().ghost_fingers; })
      .def_property_readonly("dispersion", [](const Cages& c) { return c.run->result().dispersion; })
      .def_property_readonly(
          "object", [](const Cages& c) { return c.scene.object_path; }, "the object as results name it")
      .def_property_readonly(
          "shape", [](const Cages& c) { return c.scene.object; }, "the (inner) object, a caging.Object")
      .def_property_readonly(
          "notes",
          [](const Cages& c) {
            std::vector<std::string> out;
            for (const auto& note : c.scene.object.notes) out.push_back("note: " + c.scene.object_path + ": " + note);
            for (const auto& note : c.run->notes()) out.push_back(note);
            return out;
          },
          "lines for the user: repairs made while loading, what was not computed, numerical failures")
      .def_property_readonly("stats", &stats_of, "cells, subproblems and wall-clock seconds")
      .def("__len__", [](const Cages& c) { return c.run->result().solution_sets.size(); })
      .def("__getitem__",
           [](const Cages& c, py::ssize_t k) {
             const auto& sets = c.run->result().solution_sets;
             const auto n = static_cast<py::ssize_t>(sets.size());
             if (k < 0) k += n;
             if (k < 0 || k >= n) throw py::index_error("solution set index out of range");
             return sets[static_cast<std::size_t>(k)];
           })
      .def(
          "to_json",
          [](const Cages& c, bool timing) {
            return json_text(cages_to_json(c.run->result(), c.scene.object_path, timing));
          },
          py::arg("timing") = false,
          "The result JSON, byte for byte what `caging cages OBJECT --json FILE` writes (timing: add the seconds).")
      .def(
          "table", [](const Cages& c) { return format_cage_table(c.scene, c.run->result()); },
          "The table `caging cages` prints.")
      .def(
          "query",
          [](const Cages& c, const py::object& placements, int threads, const std::string& invalid) {
            return query_all(c, placements, threads, invalid);
          },
          py::arg("placements"), py::arg("threads") = 1, py::arg("invalid") = "raise",
          "Queries placements, an (N, fingers, dim) array (or one (fingers, dim) placement), on the pre-built "
          "roadmap with the GIL released (threads: how many answer at once): returns QueryAnswers. Raises "
          "InputError for a wrong shape or a coordinate that is not finite, and for a finger inside the object "
          "(naming the placement and the finger) unless invalid='skip', which marks such placements not valid.")
      .def("__repr__", [](const Cages& c) {
        return "<caging.CageResult " + c.scene.object_path + ": " +
               std::to_string(c.run->result().solution_sets.size()) + " solution sets>";
      });

  m.def("cages", &compute_cages, py::arg("object") = py::none(),
        R"doc(Every solution set (cage) of an object, as `caging cages` computes it.

object: a path (polygon JSON, OFF/OBJ/STL mesh or scene JSON), a caging.Object
(caging.polygon / caging.mesh / caging.load), caging.Bounds, or None (the
embedded default object; or inner=/outer= shape bounds).

Options (the CLI's, '-' as '_'): mode ('squeeze', 'stretch', 'both'),
fingers (2 to 8), dispersion ('distance', 'maxpair', 'adjmax', 'adj2',
'ring1'), constraint (a spec or a list: 'maxdist I J D [toggleable]',
'mindist I J D [pieces=N]', 'between I J K [C]', 'hinge I J K RA RB [H]'),
ghost_fingers, decomposition ('auto', 'cover', 'merged', 'triangulation'),
threads, box, max_subproblems, inner, outer (paths or Objects),
finger_radius, arc_segments, sphere_subdivisions, min_quality ('Q' or
'Q%'), tolerance (cage between conservative bounds within it; 3D: the
alpha wrap's and the voxels' size), max_vertices (2D: denser objects are
caged between bounds of at most this many vertices; 0: never), max_cells
(3D: denser meshes are caged between scan bounds of at most this many
cells) and repair (3D: read the mesh as a triangle soup and cage between
conservative bounds of it).

Returns a CageResult; its to_json() equals the CLI's JSON. Raises
InputError (bad input, with the CLI's message) and KeyboardInterrupt on Ctrl-C.)doc");

  // For bench/bench_python.py: the same work as a C++ caller's, timed in
  // C++, so the bindings' overhead is measured side by side in one process.
  m.def(
      "_time_query_loop",
      [](const Cages& c, const py::object& placements, int repeats) {
        const py::array_t<double> array = placements_of(placements, *c.run);
        QueryAnswers q;
        q.placements = array;
        std::vector<Placement> ps;
        for (py::ssize_t k = 0; k < array.shape(0); ++k) ps.push_back(q.placement(static_cast<std::size_t>(k)));
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        std::size_t caged = 0;
        for (int r = 0; r < repeats; ++r)
          for (const auto& p : ps) caged += c.run->query(p).squeeze.caged;
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return std::make_pair(s, caged);
      },
      py::arg("result"), py::arg("placements"), py::arg("repeats"));
  m.def(
      "_time_cages",
      [](const std::string& path, int repeats) {
        CageRequest request;
        request.object = path;
        py::gil_scoped_release release;
        const auto t0 = std::chrono::steady_clock::now();
        for (int r = 0; r < repeats; ++r) {
          const Scene scene = load_scene_for(request);
          const CagingRun run(scene, request);
        }
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      },
      py::arg("path"), py::arg("repeats"));

  m.def(
      "query",
      [](const py::object& object, const py::object& placements, const py::kwargs& kwargs) {
        py::dict options;
        int threads = 1;
        std::string invalid = "raise";
        for (const auto& item : kwargs) {
          const std::string key = py::str(item.first);
          if (key == "query_threads")
            threads = item.second.cast<int>();
          else if (key == "invalid")
            invalid = item.second.cast<std::string>();
          else
            options[item.first] = item.second;
        }
        const Cages c = compute_cages(object, py::kwargs(options));
        return query_all(c, placements, threads, invalid);
      },
      py::arg("object"), py::arg("placements"),
      "Builds the roadmap of an object (options as for cages(), plus query_threads and invalid as for "
      "CageResult.query) and queries the placements; for many calls on one "
      "object, keep the CageResult of cages() and call its query().");
}

}  // namespace caging::python
