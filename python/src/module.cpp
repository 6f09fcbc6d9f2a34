// The Python module caging._caging: exceptions, then the objects, the cages
// and the checks (each in its own file).
#include <atomic>
#include <csignal>
#include <memory>
#include <string>

#include "bindings.h"
#include "caging/support/progress.h"

namespace {

// The core's stage progress to a Python callable (stage, fraction), called
// with the GIL from whichever thread reports; None removes it. The handler is
// swapped with the GIL released: a worker may hold the progress lock while it
// waits for the GIL.
void set_progress(const pybind11::object& callback) {
  namespace py = pybind11;
  caging::ProgressHandler handler;
  if (!callback.is_none()) {
    if (PyCallable_Check(callback.ptr()) == 0)
      throw py::type_error("set_progress(): expected a callable (stage, fraction) or None");
    std::shared_ptr<py::object> fn(new py::object(callback), [](py::object* f) {
      py::gil_scoped_acquire gil;
      delete f;
    });
    handler = [fn](const std::string& stage, double fraction) {
      py::gil_scoped_acquire gil;
      try {
        (*fn)(stage, fraction);
      } catch (py::error_already_set& e) {
        e.discard_as_unraisable("caging progress callback");
      }
    };
  }
  caging::ProgressHandler previous;
  {
    py::gil_scoped_release release;
    previous = caging::set_progress_handler(std::move(handler));
  }
}

}  // namespace

PYBIND11_MODULE(_caging, m) {
  namespace py = pybind11;
  m.doc() = "caging: every cage of a rigid polygon or polyhedron with point fingers (the core of the caging toolkit)";
  m.attr("__version__") = CAGING_VERSION;
  static py::exception<caging::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input (a file, an array, an option): the message names the file or option, the problem and where.";
  static py::exception<caging::Cancelled> cancelled(m, "Cancelled", PyExc_KeyboardInterrupt);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const caging::InputError& e) {
      input_error(e.what());
    } catch (const caging::Cancelled& e) {
      cancelled(e.what());
    }
  });
  // Python runs signal handlers on its main thread only.
  caging::python::remember_main_thread();
  m.def("default_object_name", &caging::default_object_name, "The object used when cages() is given none.");
  m.def("set_progress", &set_progress, py::arg("callback"),
        "Calls callback(stage, fraction) as long computations go (loading, repair, decomposition, roadmaps): 0 "
        "when a stage starts, percentages, 1 when it ends; None stops it. Results do not depend on it.");
  // No Python callable may outlive the interpreter inside the core's handler.
  py::module_::import("atexit").attr("register")(py::cpp_function([] { set_progress(py::none()); }));
  caging::python::bind_objects(m);
  caging::python::bind_cages(m);
  caging::python::bind_checks(m);
  caging::python::bind_robust(m);
}

namespace caging::python {
namespace {

std::atomic<bool> interrupted{false};
struct sigaction python_handler {};
unsigned long main_thread = 0;

extern "C" void on_interrupt(int /*signal*/) {
  interrupted.store(true);
  request_cancellation();  // async-signal-safe: one atomic store
}

}  // namespace

void remember_main_thread() {
  main_thread = py::module_::import("threading").attr("main_thread")().attr("ident").cast<unsigned long>();
}

bool install_interrupt_handler() {
  if (PyThread_get_thread_ident() != main_thread) return false;
  // Ctrl-C ignored (nohup, a background job) or left to kill the process
  // (signal.SIG_DFL): then so it stays.
  struct sigaction current {};
  if (sigaction(SIGINT, nullptr, &current) != 0) return false;
  if (!(current.sa_flags & SA_SIGINFO) && (current.sa_handler == SIG_IGN || current.sa_handler == SIG_DFL))
    return false;
  interrupted.store(false);
  struct sigaction ours {};
  ours.sa_handler = on_interrupt;
  sigemptyset(&ours.sa_mask);
  return sigaction(SIGINT, &ours, &python_handler) == 0;
}

bool restore_interrupt_handler(bool installed) {
  if (!installed) return false;
  sigaction(SIGINT, &python_handler, nullptr);
  return interrupted.exchange(false);
}

}  // namespace caging::python
