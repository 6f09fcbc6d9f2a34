#include "cli_common.h"

#include "caging/io/kept_formation_scene.h"
#include "caging/support/error.h"

#ifdef CAGING_HAVE_IMPORTERS
#include "caging/importers/model_scene.h"
#endif

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <sstream>

namespace caging::cli {

// "x1,y1,x2,y2,...": an even count of finite numbers, at least two fingers.
double parse_dispersion_floor(const std::string& text, const std::string& option) {
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end == text.c_str() || *end != '\0' || !std::isfinite(v))
    throw InputError(option + ": '" + text + "' is not a finite number or -inf");
  return v;
}

namespace {

// The comma-separated numbers of a formation, each finite.
std::vector<double> formation_values(const std::string& text, const std::string& option) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const char* begin = item.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    while (end != nullptr && *end == ' ') ++end;
    if (end == begin || *end != '\0')
      throw InputError(option + ": value " + std::to_string(values.size() + 1) + " ('" + item + "') is not a number");
    if (!std::isfinite(v)) throw InputError(option + ": value " + std::to_string(values.size() + 1) + " is not finite");
    values.push_back(v);
  }
  return values;
}

}  // namespace

std::vector<Eigen::Vector2d> parse_formation_points(const std::string& text, const std::string& option) {
  const std::vector<double> values = formation_values(text, option);
  if (values.size() % 2 != 0)
    throw InputError(option + ": " + std::to_string(values.size()) + " numbers given, an odd count (x,y per finger)");
  if (values.size() < 4)
    throw InputError(option + ": " + std::to_string(values.size() / 2) + " finger(s) given, at least 2 needed");
  std::vector<Eigen::Vector2d> points;
  for (std::size_t i = 0; i < values.size(); i += 2) points.emplace_back(values[i], values[i + 1]);
  return points;
}

std::vector<Eigen::Vector3d> parse_formation_points_3d(const std::string& text, const std::string& option) {
  const std::vector<double> values = formation_values(text, option);
  if (values.size() % 3 != 0)
    throw InputError(option + ": " + std::to_string(values.size()) +
                     " numbers given, expected 3 per finger (x,y,z for a 3D object)");
  if (values.size() < 6)
    throw InputError(option + ": " + std::to_string(values.size() / 3) + " finger(s) given, at least 2 needed");
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < values.size(); i += 3) points.emplace_back(values[i], values[i + 1], values[i + 2]);
  return points;
}

void add_cage_options(CLI::App& app, CageRequest& o, bool object_required, bool disc_fingers) {
  auto* object = app.add_option("OBJECT", o.object,
                                "polygon JSON, OFF/OBJ/STL mesh or scene JSON"
                                " (default: the embedded " + std::string(default_object_name()) + ")");
  auto* inner = app.add_option("--inner", o.inner, "shape bounds: the inner bound P- (certainly occupied), with --outer");
  auto* outer = app.add_option("--outer", o.outer, "shape bounds: the outer bound P+ (nothing outside it), with --inner");
  inner->needs(outer);
  outer->needs(inner);
  inner->excludes(object);
  outer->excludes(object);
  auto* piece = app.add_option("--piece", o.pieces,
                               "a further mesh or polygon file of the same rigid object (repeatable): the object is "
                               "the union of OBJECT and the pieces, which may overlap");
  piece->needs(object);
#ifdef CAGING_HAVE_IMPORTERS
  app.add_option("--body", o.body, "with a MuJoCo model (.xml) as OBJECT: the body whose collision geoms are the object")
      ->needs(object);
#endif
  o.object_required = object_required;  // OBJECT or --inner/--outer: checked in load_scene_for
  if (disc_fingers) {
    app.add_option_function<double>(
        "--finger-radius",
        [&o](double r) {
          o.finger_radius = r;
          o.finger_radius_given = true;
        },
        "disc (2D) or sphere (3D) fingers of this radius: the object is grown into polygonal/polyhedral inner and outer bounds"
        " (default: the scene's, else 0 = point fingers)");
    app.add_option("--arc-segments", o.arc_segments,
                   "sides of the inscribed/circumscribed polygons standing for a disc finger")
        ->capture_default_str();
    app.add_option("--sphere-subdivisions", o.sphere_subdivisions,
                   "3D: subdivisions (0 to 3) of the icosahedra standing for a sphere finger")
        ->capture_default_str();
  }
  app.add_option("--mode", o.mode, "squeeze, stretch or both (default: the scene's, else both)")
      ->check(CLI::IsMember({"squeeze", "stretch", "both"}));
  app.add_option("--fingers", o.fingers, "number of fingers, 2 to 8 (default: the scene's, else 2)");
  app.add_option("--dispersion", o.dispersion,
                 "distance (2 fingers), maxpair, adjmax, adj2, ring1 (default: distance for 2 fingers, else adj2)");
  app.add_option("--constraint", o.constraints,
                 "\"maxdist I J D [toggleable]\", \"mindist I J D [pieces=N]\", \"between I J K [C]\", "
                 "\"hinge I J K RA RB [pieces=N]\" (two fixed-length links jointed at J) or, in 3D, "
                 "\"hinge I J K RA RB H [pieces=N]\" (a hinge with an axis: adds a ghost finger G at distance H "
                 "from J, both links perpendicular to J-G; thesis 6.4) (fingers from 1, ghost fingers after the "
                 "real ones; repeatable)");
  app.add_option("--ghost-fingers", o.ghost_fingers,
                 "declare G ghost fingers, numbered after the real ones, for use in --constraint: they obey the "
                 "constraints but never touch the object and do not count in the dispersion; each must be tied to a "
                 "real finger by maxdist constraints (default: the scene's 'ghost_fingers', else 0)")
      ->check(CLI::Range(0, 4));
  app.add_option("--threads", o.threads, "threads for the n-finger subproblems (the result does not depend on it)")
      ->check(CLI::Range(1, 64));
  app.add_option("--max-subproblems", o.max_subproblems,
                 "refuse n-finger runs estimated to need more convex subproblems than this (runs that would "
                 "need more memory than the machine has are refused anyway)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--min-quality", o.min_quality,
                 "drop solution sets whose quality is below Q (object units) or Q% of the object's radius; the count "
                 "dropped is reported");
  app.add_option("--tolerance", o.tolerance,
                 "the scale (object units) below which the shape is not known: cage between conservative bounds "
                 "within about this distance of it (2D contours; 3D: alpha wrap and voxels of this size), so that "
                 "pockets narrower than the noise hold no cage")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-cells", o.max_cells,
                 "3D: a mesh with more triangles is caged between conservative bounds (outer alpha wrap, inner "
                 "voxels) with at most this many convex cells between them, with a note")
      ->capture_default_str();
  app.add_flag("--repair", o.repair,
               "3D: read the mesh as a triangle soup (self-intersections, holes, non-manifold edges, duplicated or "
               "flipped faces) and cage between conservative bounds of it (meshes refused for such defects are "
               "repaired so anyway, with a note)");
  app.add_option("--max-vertices", o.max_vertices,
                 "2D: an object with more vertices (and no --tolerance) is caged between conservative bounds of at "
                 "most this many each, with a note; 0: never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--box", o.box, "half-width of the workspace box in object radii (>= 3)")->capture_default_str();
  app.add_option("--decomposition", o.decomposition,
                 "convex cells for n-finger squeezing: cover (overlapping cells outside the faces; convex objects and "
                 "polygons), merged (merged triangulation), triangulation; auto = the cover when it has fewer cells, "
                 "else merged")
      ->check(CLI::IsMember({"auto", "cover", "merged", "triangulation"}))
      ->capture_default_str();
  app.add_flag("--triangulation", o.triangulation, "the same as --decomposition triangulation");
}

namespace {

void to_stderr(const std::string& line) { std::cerr << line << "\n"; }

}  // namespace

Scene load_scene_noting_repairs(const CageRequest& request) {
#ifdef CAGING_HAVE_IMPORTERS
  return load_scene_with_models(request, to_stderr);
#else
  if (!request.body.empty()) throw InputError("--body: only with a MuJoCo model (an .xml OBJECT)");
  return load_scene_for(request, to_stderr);
#endif
}

ModelReader scene_model_reader() {
#ifdef CAGING_HAVE_IMPORTERS
  return mjcf_model_reader();
#else
  return {};
#endif
}

Scene load_kept_formation_scene(const std::string& path, const std::string& command) {
  Scene scene = load_scene(path, scene_model_reader());
  refuse_constraints_for_kept_formation(scene, path, command);
  for (const auto& note : scene.object.notes) std::cerr << "note: " << scene.object_path << ": " << note << "\n";
  return scene;
}

void write_json_if_asked(const std::string& path, const Json& json) {
  if (!path.empty()) write_file_atomically(path, dump_json(json));
}

CagingRun run_announced(const Scene& scene, const CageRequest& request, bool with_notes) {
  CagingRun run(scene, request, to_stderr);
  if (with_notes)
    for (const auto& note : run.notes()) to_stderr(note);
  return run;
}

std::string polygon_file_text(const Object& object) {
  std::vector<const std::vector<Vec2>*> rings;
  for (const auto& p : object.polygons) rings.push_back(&p);
  for (const auto& r : object.nested) rings.push_back(&r.points);
  std::string out = "{\"dimension\": 2, \"polygons\": [";
  char buf[96];
  for (std::size_t i = 0; i < rings.size(); ++i) {
    out += i ? ",\n  [" : "\n  [";
    for (std::size_t k = 0; k < rings[i]->size(); ++k) {
      const auto& p = (*rings[i])[k];
      std::snprintf(buf, sizeof buf, "%s[%.17g, %.17g]", k ? ", " : "", p.x(), p.y());
      out += buf;
    }
    out += "]";
  }
  out += "\n]}\n";
  return out;
}

double polygon_object_area(const Object& object) {
  auto ring_area = [](const std::vector<Vec2>& ring) {
    double a = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i)
      a += 0.5 * (ring[i].x() * ring[(i + 1) % ring.size()].y() - ring[i].y() * ring[(i + 1) % ring.size()].x());
    return a;
  };
  double a = 0.0;  // outlines and islands counter-clockwise, holes clockwise: the signed sum is the area
  for (const auto& p : object.polygons) a += ring_area(p);
  for (const auto& r : object.nested) a += ring_area(r.points);
  return a;
}

}  // namespace caging::cli
