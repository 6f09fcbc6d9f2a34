// Objects from files and arrays, shape bounds, and the conversions the other
// binding files share.
#include <cmath>

#include "bindings.h"

#ifdef CAGING_HAVE_IMPORTERS
#include "caging/importers/model_scene.h"
#endif
#include "caging/geometry/loaders.h"
#include "caging/geometry/shape_bounds.h"

namespace caging::python {
namespace {

std::string where(const std::string& source, const std::string& what) { return input_message(source, what); }

// Whether value, as a numpy array, has one of the dtype kinds (b, i, u, f, ...);
// forcecast would otherwise turn strings into numbers and 0.7 into index 0.
bool numeric_array(const py::handle& value, const char* kinds) {
  const py::array a = py::array::ensure(value);
  if (!a) return false;
  const char kind = a.dtype().kind();
  return kind != '\0' && std::string(kinds).find(kind) != std::string::npos;
}

// (rows, cols) of a float array-like; InputError naming `what` otherwise.
py::array_t<double, py::array::c_style | py::array::forcecast> float_matrix(const py::handle& value, int cols,
                                                                            const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  if (!numeric_array(value, "iuf")) throw InputError(what + ": expected an array of numbers");
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 2 || a.shape(1) != cols)
    throw InputError(what + ": expected an array of shape (N, " + std::to_string(cols) + ")");
  const double* p = a.data();
  for (py::ssize_t k = 0; k < a.size(); ++k)
    if (!std::isfinite(p[k]))
      throw InputError(what + ": row " + std::to_string(k / cols) + ", coordinate " + std::to_string(k % cols + 1) +
                       " is not finite");
  return a;
}

Object polygon_object(const py::object& polygons, const std::string& name) {
  Object object;
  object.dimension = 2;
  object.source = name;
  std::vector<py::object> rings;
  const py::array probe = py::array::ensure(polygons);
  if (probe && probe.ndim() == 2)
    rings.push_back(polygons);
  else
    for (const auto& ring : polygons) rings.push_back(py::reinterpret_borrow<py::object>(ring));
  if (rings.empty()) throw InputError(where(name, "no polygons given"));
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const auto a = float_matrix(rings[r], 2, where(name, "polygon " + std::to_string(r)));
    std::vector<Vec2> ring;
    for (py::ssize_t k = 0; k < a.shape(0); ++k) ring.emplace_back(a.at(k, 0), a.at(k, 1));
    object.polygons.push_back(std::move(ring));
  }
  validate_polygons(object);
  return object;
}

Object mesh_object(const py::object& vertices, const py::object& faces, const std::string& name) {
  Object object;
  object.dimension = 3;
  object.source = name;
  const auto v = float_matrix(vertices, 3, where(name, "vertices"));
  py::array_t<long long, py::array::c_style | py::array::forcecast> f;
  if (!numeric_array(faces, "iu")) throw InputError(where(name, "faces: expected an integer array of shape (M, 3)"));
  try {
    f = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(faces);
  } catch (const py::error_already_set&) {
  }
  if (!f || f.ndim() != 2 || f.shape(1) != 3)
    throw InputError(where(name, "faces: expected an integer array of shape (M, 3)"));
  for (py::ssize_t k = 0; k < v.shape(0); ++k) object.mesh.vertices.emplace_back(v.at(k, 0), v.at(k, 1), v.at(k, 2));
  const auto n = static_cast<long long>(v.shape(0));
  for (py::ssize_t t = 0; t < f.shape(0); ++t) {
    std::array<int, 3> tri{};
    for (int c = 0; c < 3; ++c) {
      const long long index = f.at(t, c);
      if (index < 0 || index >= n)
        throw InputError(where(name, "face " + std::to_string(t) + ": vertex index " + std::to_string(index) +
                                         " out of range (0 to " + std::to_string(n - 1) + ")"));
      tri[static_cast<std::size_t>(c)] = static_cast<int>(index);
    }
    object.mesh.triangles.push_back(tri);
  }
  validate_mesh(object);
  return object;
}

Object object_of(const py::handle& value, const char* what) {
  if (py::isinstance<Object>(value)) return value.cast<Object>();
  const std::string path = path_of(value);
  if (path.empty()) throw py::type_error(std::string(what) + ": expected a caging.Object or a path");
  return load_object(path);
}

py::array_t<double> ring_array(const std::vector<Vec2>& ring) {
  py::array_t<double> a({static_cast<py::ssize_t>(ring.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < ring.size(); ++k) m(k, 0) = ring[k].x(), m(k, 1) = ring[k].y();
  return a;
}

py::list polygons_of(const Object& o) {
  py::list out;
  for (const auto& ring : o.polygons) out.append(ring_array(ring));
  return out;
}

// The nested rings of one parity: holes (odd levels) or islands (even levels >= 2).
py::list nested_of(const Object& o, bool holes) {
  py::list out;
  for (const auto& ring : o.nested)
    if ((ring.level % 2 == 1) == holes) out.append(ring_array(ring.points));
  return out;
}

}  // namespace

std::string path_of(const py::handle& value) {
  if (value.is_none()) return {};
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::hasattr(value, "__fspath__")) return py::str(value.attr("__fspath__")()).cast<std::string>();
  return {};
}

py::array_t<double> placement_array(const Placement& placement) {
  const py::ssize_t fingers = static_cast<py::ssize_t>(placement.size());
  const py::ssize_t dim = fingers ? placement[0].size() : 0;
  py::array_t<double> a({fingers, dim});
  auto m = a.mutable_unchecked<2>();
  for (py::ssize_t f = 0; f < fingers; ++f)
    for (py::ssize_t i = 0; i < dim; ++i) m(f, i) = placement[static_cast<std::size_t>(f)](i);
  return a;
}

Placement placement_of(const py::handle& value, int fingers, int dimension, const std::string& what) {
  const auto a = float_matrix(value, dimension, what);
  if (a.shape(0) != fingers)
    throw InputError(what + ": " + std::to_string(a.shape(0)) + " fingers given, expected " + std::to_string(fingers));
  Placement p(static_cast<std::size_t>(fingers), Eigen::VectorXd::Zero(dimension));
  for (int f = 0; f < fingers; ++f)
    for (int i = 0; i < dimension; ++i) p[static_cast<std::size_t>(f)](i) = a.at(f, i);
  return p;
}

py::object json_object(const Json& json) { return py::module_::import("json").attr("loads")(py::str(json.dump())); }

void take_min_quality(Options& o, std::string& field) {
  // "Q", "Q%" or a number (object units), as --min-quality takes it.
  py::object min_quality = py::none();
  if (o.take("min_quality", min_quality))
    field = py::isinstance<py::str>(min_quality) ? min_quality.cast<std::string>() : std::string(py::str(min_quality));
}

void take_cage_options(Options& o, CageRequest& r) {
  o.take("mode", r.mode);
  o.take("fingers", r.fingers);
  o.take("ghost_fingers", r.ghost_fingers);
  o.take("dispersion", r.dispersion);
  o.take("box", r.box);
  o.take("triangulation", r.triangulation);
  o.take("decomposition", r.decomposition);
  o.take_strings("constraint", r.constraints);
  o.take_strings("constraints", r.constraints);
  o.take("threads", r.threads);
  o.take("max_subproblems", r.max_subproblems);
  o.take("arc_segments", r.arc_segments);
  o.take("sphere_subdivisions", r.sphere_subdivisions);
  take_min_quality(o, r.min_quality);
  o.take("tolerance", r.tolerance);
  o.take("max_vertices", r.max_vertices);
  o.take("max_cells", r.max_cells);
  o.take("repair", r.repair);
}

void check_cage_request(const CageRequest& r) {
  // The CLI's option checks (CLI11 validators there), so both refuse alike.
  if (!r.mode.empty() && r.mode != "squeeze" && r.mode != "stretch" && r.mode != "both")
    throw InputError("--mode: expected squeeze, stretch or both, got '" + r.mode + "'");
  if (r.decomposition != "auto" && r.decomposition != "cover" && r.decomposition != "merged" &&
      r.decomposition != "triangulation")
    throw InputError("--decomposition: expected auto, cover, merged or triangulation, got '" + r.decomposition + "'");
  if (r.ghost_fingers != -1 && (r.ghost_fingers < 0 || r.ghost_fingers > 4))
    throw InputError("--ghost-fingers: expected 0 to 4, got " + std::to_string(r.ghost_fingers));
  if (r.threads < 1 || r.threads > 64)
    throw InputError("--threads: expected 1 to 64, got " + std::to_string(r.threads));
  if (!(r.max_subproblems > 0.0)) throw InputError("--max-subproblems: must be positive");
}

Scene scene_of(const py::handle& object, Options& o, CageRequest& request, bool disc_fingers) {
  take_cage_options(o, request);
  o.take("body", request.body);  // with a MuJoCo model as the object
  py::object inner = py::none(), outer = py::none();
  if (o.has("inner")) o.take("inner", inner);
  if (o.has("outer")) o.take("outer", outer);
  if (disc_fingers) {
    double radius = 0.0;
    if (o.take("finger_radius", radius)) request.finger_radius = radius, request.finger_radius_given = true;
  }
  check_cage_request(request);
  o.finish();  // a mistyped keyword is said before any file is read
  if (inner.is_none() != outer.is_none()) throw InputError("inner and outer: give both bounds or neither");
  if (!inner.is_none()) {
    if (!object.is_none()) throw InputError("inner/outer: give the shape bounds instead of an object, not both");
    if (py::isinstance<Object>(inner) || py::isinstance<Object>(outer)) {
      ShapeBounds b{object_of(inner, "inner"), object_of(outer, "outer")};
      validate_shape_bounds(b);
      return bounds_scene(b, request);
    }
    if (!request.body.empty()) throw InputError("body: only with a MuJoCo model as the object");
    request.inner = path_of(inner);
    request.outer = path_of(outer);
    return load_scene_for(request);
  }
  if (!request.body.empty() && (py::isinstance<ShapeBounds>(object) || py::isinstance<Object>(object)))
    throw InputError("body: only with a MuJoCo model file as the object");
  if (py::isinstance<ShapeBounds>(object)) return bounds_scene(object.cast<ShapeBounds>(), request);
  if (py::isinstance<Object>(object)) {
    Scene scene;
    scene.object = object.cast<Object>();
    scene.object_path = scene.object.source;
    return apply_request(std::move(scene), request);
  }
  if (!object.is_none() && path_of(object).empty())
    throw py::type_error("object: expected a path, a caging.Object or caging.Bounds, got " +
                         std::string(py::str(py::type::handle_of(object).attr("__name__"))));
  request.object = path_of(object);
#ifdef CAGING_HAVE_IMPORTERS
  return load_scene_with_models(request);
#else
  return load_scene_for(request);
#endif
}

Scene bounds_scene(const ShapeBounds& bounds, const CageRequest& request) {
  Scene scene;
  scene.bounds = bounds;
  scene.object = bounds.inner;
  scene.object_path = bounds.inner.source + " .. " + bounds.outer.source;
  return apply_request(std::move(scene), request);
}

namespace {

// Rows of three numbers (vertices, triangles) as an (N, 3) array.
template <class T, class Rows>
py::array_t<T> rows_array(const Rows& rows) {
  py::array_t<T> a({static_cast<py::ssize_t>(rows.size()), py::ssize_t{3}});
  auto v = a.template mutable_unchecked<2>();
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (std::size_t i = 0; i < 3; ++i) v(k, i) = rows[k][i];
  return a;
}

}  // namespace

void bind_objects(py::module_& m) {
  py::class_<Object>(m, "Object",
                     "A validated rigid object: 2D polygons or a 3D triangle mesh, in its own frame and units.")
      .def_readonly("dimension", &Object::dimension, "2 (polygons) or 3 (mesh)")
      .def_readonly("source", &Object::source, "the file (or name) it came from, as messages name it")
      .def_readonly("notes", &Object::notes, "repairs made while loading (merged vertices, flipped orientation, ...)")
      .def_property_readonly("vertex_count", &Object::vertex_count)
      .def_property_readonly("polygons", &polygons_of,
                             "2D: the outlines (the polygons not inside another), each an (N, 2) array, "
                             "counter-clockwise")
      .def_property_readonly(
          "holes", [](const Object& o) { return nested_of(o, true); },
          "2D: the holes (polygons inside an outline or an island), each an (N, 2) array, clockwise")
      .def_property_readonly(
          "islands", [](const Object& o) { return nested_of(o, false); },
          "2D: the islands (polygons inside a hole), each an (N, 2) array, counter-clockwise")
      .def_property_readonly(
          "vertices", [](const Object& o) { return rows_array<double>(o.mesh.vertices); },
          "3D: the mesh vertices, an (N, 3) array")
      .def_property_readonly(
          "faces", [](const Object& o) { return rows_array<int>(o.mesh.triangles); },
          "3D: the triangles, an (M, 3) integer array, outward oriented")
      .def("__repr__", [](const Object& o) {
        return "<caging.Object " + std::to_string(o.dimension) + "D, " + std::to_string(o.vertex_count()) +
               " vertices, from " + o.source + ">";
      });

  py::class_<ShapeBounds>(m, "Bounds",
                          "Shape bounds (chapter V): an inner bound P- (certainly occupied) and an outer bound P+ "
                          "(nothing outside it); cages of Bounds cage every shape between them.")
      .def_readonly("inner", &ShapeBounds::inner)
      .def_readonly("outer", &ShapeBounds::outer);

  m.def(
      "load", [](const py::object& path) { return load_object(path_of(path)); }, py::arg("path"),
      "Loads and validates an object file: polygon JSON, OFF, OBJ or STL. Raises InputError naming the file, the "
      "problem and where.");
  m.def("polygon", &polygon_object, py::arg("vertices"), py::arg("name") = "<array>",
        "An object from polygon vertices: an (N, 2) array, or a list of them (several components). Validated as a "
        "file would be (simple, disjoint, finite); raises InputError naming the polygon and the problem.");
  m.def("mesh", &mesh_object, py::arg("vertices"), py::arg("faces"), py::arg("name") = "<array>",
        "An object from a closed triangle mesh: vertices (N, 3), faces (M, 3) of vertex indices. Validated as a "
        "file would be; raises InputError naming the face or edge.");
  m.def(
      "bounds",
      [](const py::object& inner, const py::object& outer) {
        ShapeBounds b{object_of(inner, "inner"), object_of(outer, "outer")};
        validate_shape_bounds(b);
        return b;
      },
      py::arg("inner"), py::arg("outer"),
      "Shape bounds from two objects or paths; the inner bound must lie inside the outer (InputError otherwise).");
}

}  // namespace caging::python
