// The Python module caging._caging: exceptions, then the objects, the cages
// and the checks (each in its own file).
#include "bindings.h"

PYBIND11_MODULE(_caging, m) {
  namespace py = pybind11;
  m.doc() = "caging: every cage of a rigid polygon or polyhedron with point fingers (the core of the caging toolkit)";
  m.attr("__version__") = CAGING_VERSION;
  static py::exception<caging::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() = "Bad input (a file, an array, an option): the message names the file or option, the problem and where.";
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
  m.def("default_object_name", &caging::default_object_name, "The object used when cages() is given none.");
  caging::python::bind_objects(m);
  caging::python::bind_cages(m);
  caging::python::bind_checks(m);
}
