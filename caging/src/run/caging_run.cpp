#include "caging/run/caging_run.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "caging/support/cancellation.h"
#include "caging/support/error.h"
#include "caging/geometry/holes.h"
#include "caging/geometry/voids.h"
#include "caging/geometry/loaders.h"
#include "caging/geometry/normalization.h"
#include "caging/geometry/pieces.h"
#include "caging/bounds/offset.h"
#include "caging/bounds/simplify.h"
#include "caging/geometry/shape_bounds.h"
#include "embedded_object.h"
#include "run/scan_scene.h"

namespace caging {
namespace {

// Roadmaps estimated above this many subproblems are announced
// (about a minute of work in 2D, several in 3D, on one core).
constexpr double kLargeRoadmapSubproblems = 1e6;

// Physical memory of the machine in bytes (0 if unknown).
double physical_memory() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

std::string fmt(double v);

// The scene's finger counts and dispersion, into the roadmap's options or
// the checked setting (both carry them under the same names).
template <typename Setting>
void copy_fingers_and_dispersion(const Scene& scene, Setting& out) {
  out.fingers = scene.fingers;
  out.ghost_fingers = scene.ghost_fingers;
  out.dispersion = scene.dispersion;
  out.dispersion_params = scene.dispersion_params;
}

// --min-quality, else the --tolerance: a set whose quality (the room between
// its critical value and its representative) is below the stated noise is a
// pocket of the noise, not a cage a hand can use.
std::string effective_min_quality(const CageRequest& o) {
  if (!o.min_quality.empty() || !(o.tolerance > 0.0)) return o.min_quality;
  return fmt(o.tolerance);
}

// Shape bounds given as files (2D): the outer bound's holes that lie in a
// hole of the inner bound (exact), with the rings inside them. A finger in
// one is off every shape P between the bounds (P+ has no solid there) and
// enclosed by P- (inside one of its hole rings), so by every such P: the
// hole cages between the bounds. The other holes of P+ count as filled.
std::vector<NestedRing> holes_of_every_shape_between(const ShapeBounds& b) {
  const auto& outer = b.outer.nested;
  // By level, as a ring's parent may come after it in the file.
  std::vector<char> keep(outer.size(), 0);
  int deepest = 0;
  for (const auto& r : outer) deepest = std::max(deepest, r.level);
  for (int level = 1; level <= deepest; ++level)
    for (std::size_t i = 0; i < outer.size(); ++i) {
      const NestedRing& r = outer[i];
      if (r.level != level) continue;
      if (level > 1) {
        keep[i] = keep[static_cast<std::size_t>(r.parent)];
        continue;
      }
      for (const NestedRing& h : b.inner.nested)
        keep[i] = keep[i] || (h.level % 2 == 1 && !polygon_containment_problem({r.points}, {h.points}).has_value());
    }
  std::vector<int> kept_index(outer.size(), -1);
  std::vector<NestedRing> kept;
  for (std::size_t i = 0; i < outer.size(); ++i)
    if (keep[i]) {
      kept_index[i] = static_cast<int>(kept.size());
      kept.push_back(outer[i]);
    }
  for (auto& r : kept)
    if (r.level > 1) r.parent = kept_index[static_cast<std::size_t>(r.parent)];
  return kept;
}

// --tolerance, or a 2D object denser than --max-vertices: conservative bounds
// instead of the object (Proposition 15: a cage of the bounds cages it).
void simplify_dense_object(Scene& scene, const CageRequest& o) {
  if (!std::isfinite(o.tolerance) || o.tolerance < 0.0)
    throw InputError("--tolerance: must be a finite number > 0, got " + fmt(o.tolerance));
  if (o.max_vertices < 0) throw InputError("--max-vertices: must be >= 0, got " + std::to_string(o.max_vertices));
  if (o.max_cells <= 0) throw InputError("--max-cells: must be a whole number > 0, got " + std::to_string(o.max_cells));
  if (!scene.simplification.empty()) return;  // a repaired scan: already between its bounds
  const int vertices = scene.object.vertex_count();
  if (o.tolerance > 0.0 && scene.bounds)
    throw InputError("--tolerance: the object is already given by shape bounds (--inner/--outer)");
  if (internal::bound_dense_mesh(scene, o)) return;
  if (o.tolerance > 0.0) {
    scene.bounds = simplify_within(scene.object, o.tolerance);
    scene.simplification = "note: --tolerance " + fmt(o.tolerance) + ": caged between conservative bounds within " +
                           fmt(o.tolerance) + " of the object's " + std::to_string(vertices) +
                           " vertices, sets of quality below it dropped unless --min-quality says otherwise";
  } else if (o.max_vertices > 0 && vertices > o.max_vertices && !scene.bounds && scene.object.dimension == 2) {
    scene.bounds = simplify_conservative(scene.object, o.max_vertices);
    scene.simplification = "note: the object has " + std::to_string(vertices) + " vertices, more than --max-vertices " +
                           std::to_string(o.max_vertices) +
                           ": caged between conservative bounds of at most that many (--tolerance EPS states the "
                           "scale of its noise instead; --max-vertices 0 cages it as it is)";
  } else {
    return;
  }
  scene.simplification += " (inner " + std::to_string(scene.bounds->inner.vertex_count()) + ", outer " +
                          std::to_string(scene.bounds->outer.vertex_count()) + " vertices)";
  scene.object = scene.bounds->inner;
  // A finger is surely in a hole of every shape between the bounds when it is
  // in the outer bound's (smaller) hole: the hole cages are the outer bound's.
  scene.nested_rings = scene.bounds->outer.nested;
}

}  // namespace

const char* default_object_name() { return kDefaultObjectName; }

bool two_finger_scene(const Scene& scene) {
  return scene.fingers == 2 && scene.dispersion == "distance" && scene.max_distances.empty() &&
         scene.constraints.empty();
}

Scene load_scene_for(const CageRequest& o, const LineSink& notes, const ModelReader& models) {
  Scene scene;
  if (!o.inner.empty()) {
    scene.bounds = load_shape_bounds(o.inner, o.outer);
    scene.object = scene.bounds->inner;
    scene.object_path = o.inner + " .. " + o.outer;
  } else if (o.object.empty()) {
    if (o.object_required) throw InputError("OBJECT is required (or --inner FILE --outer FILE)");
    scene.object_path = std::string("embedded:") + kDefaultObjectName;
    scene.object = parse_polygon_json(kDefaultObjectText, scene.object_path);
  } else if (!o.pieces.empty()) {
    if (is_scene_file(o.object))
      throw InputError("--piece: " + o.object + " is a scene; list the pieces in its \"object\" key instead");
    std::vector<std::string> paths{o.object};
    paths.insert(paths.end(), o.pieces.begin(), o.pieces.end());
    scene.object_path = join_pieces(paths);
    scene.object = load_object_pieces(paths);
    for (const auto& note : scene.object.notes) say(notes, "note: " + scene.object_path + ": " + note);
  } else if (o.repair) {
    if (!internal::mesh_file(o.object))
      throw InputError("--repair: for 3D mesh files (.off, .obj, .stl) only, got " + o.object);
    scene = internal::repaired_mesh_scene(o, "");
  } else {
    try {
      scene = load_scene(o.object, models);
    } catch (const InputError& e) {
      // A scan refused for a defect the bounds repair: caged conservatively, with a note.
      if (!internal::mesh_file(o.object) || e.kind() != InputErrorKind::kMeshDefect) throw;
      try {
        scene = internal::repaired_mesh_scene(o, e.what());
      } catch (const InputError& failed) {
        throw InputError(std::string(e.what()) + " (and the conservative repair failed: " + failed.what() + ")");
      }
    }
    for (const auto& note : scene.object.notes) say(notes, "note: " + scene.object_path + ": " + note);
  }
  return apply_request(std::move(scene), o);
}

Scene apply_request(Scene scene, const CageRequest& o) {
  if (o.fingers != 0) {
    if (o.fingers < 2 || o.fingers > 8)
      throw InputError("--fingers: expected 2 to 8 fingers, got " + std::to_string(o.fingers));
    if (o.fingers != scene.fingers &&
        (!scene.max_distances.empty() || !scene.constraints.empty() || scene.ghost_fingers > 0))
      throw InputError("--fingers: the scene's constraints are for " + std::to_string(scene.fingers) + " fingers");
    if (o.fingers != scene.fingers && o.dispersion.empty() && scene.dispersion == "distance" && o.fingers > 2)
      scene.dispersion = "adj2";
    scene.fingers = o.fingers;
  }
  if (!o.dispersion.empty())
    scene.dispersion = o.dispersion;
  else if (scene.fingers > 2 && scene.dispersion == "distance")
    scene.dispersion = "adj2";
  if (o.ghost_fingers >= 0) {
    if (o.ghost_fingers < scene.ghost_fingers)
      throw InputError("--ghost-fingers: the scene already has " + std::to_string(scene.ghost_fingers) +
                       " ghost fingers");
    scene.ghost_fingers = o.ghost_fingers;
  }
  for (const auto& spec : o.constraints) {
    try {
      add_constraints(scene, parse_constraint(spec, scene.fingers, &scene.ghost_fingers));
    } catch (const InputError& e) {
      throw InputError(std::string("--constraint: ") + e.what());
    }
  }
  if (!scene.bounds && scene.object.dimension == 2 && scene.nested_rings.empty())
    scene.nested_rings = scene.object.nested;  // before a disc finger grows the (filled) object
  else if (scene.bounds && scene.object.dimension == 2 && scene.nested_rings.empty())
    scene.nested_rings = holes_of_every_shape_between(*scene.bounds);
  if (!scene.bounds && scene.object.dimension == 3 && scene.voids.empty()) scene.voids = scene.object.voids;
  simplify_dense_object(scene, o);
  if (o.finger_radius_given) {
    if (!std::isfinite(o.finger_radius) || o.finger_radius < 0.0)
      throw InputError("--finger-radius: must be a finite number >= 0, got " + fmt(o.finger_radius));
    scene.finger_radius = o.finger_radius;
  }
  if (scene.finger_radius > 0.0 && scene.object.dimension == 3) {
    SphereOptions sphere;
    sphere.subdivisions = o.sphere_subdivisions;
    scene.bounds = scene.bounds ? grow_by_sphere(*scene.bounds, scene.finger_radius, sphere)
                                : grow_by_sphere(scene.object, scene.finger_radius, sphere);
    scene.object = scene.bounds->inner;
  } else if (scene.finger_radius > 0.0) {
    OffsetOptions offset;
    offset.arc_segments = o.arc_segments;
    scene.bounds = scene.bounds ? grow_by_disc(*scene.bounds, scene.finger_radius, offset)
                                : grow_by_disc(scene.object, scene.finger_radius, offset);
    scene.object = scene.bounds->inner;
  }
  return scene;
}

namespace {

// Refuses, before it is allocated, a roadmap whose estimate passes the
// subproblem limit or this machine's memory, and announces a large one.
std::function<void(const RoadmapSize&)> roadmap_guard(const std::string& what, double limit,
                                                      const CagingRun::Announce& announce) {
  return [what, limit, announce](const RoadmapSize& size) {
    char line[256];
    std::snprintf(line, sizeof line, "%.3g subproblems (%.3g configuration cells), about %.3g MB", size.subproblems,
                  size.configuration_cells, size.bytes / 1e6);
    if (size.subproblems > limit) {
      char limit_text[32];
      std::snprintf(limit_text, sizeof limit_text, "%.3g", limit);
      throw InputError(what + " too large: estimated " + line + ", over the limit of " + limit_text +
                       " (raise it with --max-subproblems)");
    }
    // The estimate is within about 25 % (measured): past the physical memory
    // the run would swap or be killed, whatever the subproblem limit.
    if (const double memory = physical_memory(); memory > 0.0 && size.bytes > memory) {
      char memory_text[32];
      std::snprintf(memory_text, sizeof memory_text, "%.3g", memory / 1e6);
      throw InputError(what + " too large: estimated " + line + ", more than the " + memory_text +
                       " MB of memory of this machine");
    }
    // Minutes of work or more: say so before starting.
    if (size.subproblems > kLargeRoadmapSubproblems && announce) announce(std::string("estimate: ") + line);
  };
}

}  // namespace

CageOptions cage_options_for(const CageRequest& o, const Scene& scene) {
  CageOptions options;
  const std::string mode = !o.mode.empty() ? o.mode : scene.mode.value_or("both");
  options.squeeze = mode != "stretch";
  options.stretch = mode != "squeeze";
  if (!(o.box >= 3.0) || !std::isfinite(o.box) || o.box > 1e6)
    throw InputError("--box: must be a finite number >= 3, got " + std::to_string(o.box));
  options.decomposition.box_half_width = o.box;
  if (o.triangulation && o.decomposition != "auto" && o.decomposition != "triangulation")
    throw InputError("--triangulation conflicts with --decomposition " + o.decomposition);
  options.decomposition.merge_cells = !o.triangulation && o.decomposition != "triangulation";
  return options;
}

CagingRun::CagingRun(CagingRun&&) noexcept = default;
CagingRun& CagingRun::operator=(CagingRun&&) noexcept = default;
CagingRun::~CagingRun() = default;

CagingRun::CagingRun(const Scene& scene, const CageRequest& o, const Announce& announce)
    : placement_fingers_(scene.fingers + scene.ghost_fingers), dimension_(scene.object.dimension) {
  if (!scene.simplification.empty()) notes_.push_back(scene.simplification);
  CageOptions options = cage_options_for(o, scene);
  if (two_finger_scene(scene)) {
    options.before_roadmap = roadmap_guard("two-finger roadmaps", o.max_subproblems, announce);
    if (o.decomposition == "cover")
      throw InputError(
          "--decomposition cover: only for n-finger squeezing (the two-finger roadmaps for the "
          "distance use merged or triangulation)");
    two_ = scene.bounds ? std::make_unique<TwoFingerCaging>(*scene.bounds, options)
                        : std::make_unique<TwoFingerCaging>(scene.object, options);
    drop_low_quality_sets(scene, effective_min_quality(o));
    add_hole_cages(scene);
    return;
  }
  if (!options.squeeze) {
    throw InputError(
        "--mode stretch: stretching is computed for two fingers with the distance and no constraints "
        "only in this version");
  }
  if (options.stretch) notes_.push_back("note: stretching is not computed for this setting (n-finger squeezing only)");
  NFingerOptions n;
  copy_fingers_and_dispersion(scene, n);
  n.max_distances = scene.max_distances;
  n.constraints = scene.constraints;
  n.decomposition = options.decomposition;
  n.cells = o.triangulation ? SqueezeCells::kTriangulation : parse_squeeze_cells(o.decomposition);
  n.threads = o.threads;
  n.before_roadmap = roadmap_guard("n-finger roadmap", o.max_subproblems, announce);
  many_ = scene.bounds ? std::make_unique<NFingerCaging>(*scene.bounds, n)
                       : std::make_unique<NFingerCaging>(scene.object, n);
  if (scene.bounds)
    notes_.push_back("note: with shape bounds, n-finger queries answer for every shape between the bounds only");
  if (many_->numerical_failures() > 0)
    notes_.push_back("warning: " + std::to_string(many_->numerical_failures()) +
                     " subproblems could not be solved; they were counted as escape routes at the lowest possible "
                     "dispersion (cages may be missed or their critical values understated, never overstated)");
  drop_low_quality_sets(scene, effective_min_quality(o));
  add_hole_cages(scene);
}

// The roadmaps cage the object with its holes filled: the same free space for
// fingers outside, which never reach a hole. A finger in a hole cages the
// object at every dispersion (geometry/holes.h), whatever the other fingers
// do: those placements are reported as hole cages, one per hole a finger fits
// in, and answered by query() without the roadmaps.
//
// The same for enclosed voids (3D, geometry/voids.h): the roadmaps saw the
// object with its voids filled, which has the same free space outside.
void CagingRun::add_hole_cages(const Scene& scene) {
  const bool voids = scene.object.dimension == 3;
  const int count = voids ? static_cast<int>(scene.voids.size())
                          : static_cast<int>(hole_rings(scene.nested_rings).size());
  if (count == 0) return;
  if (voids) {
    voids_ = scene.voids;
    solid_ = scene.object.mesh;
  } else {
    nested_ = scene.nested_rings;
    outlines_ = scene.object.polygons;
  }
  bounded_ = scene.bounds.has_value();
  fingers_ = scene.fingers;
  finger_radius_ = scene.finger_radius;
  dispersion_ = make_dispersion(scene.dispersion, scene.fingers, scene.dispersion_params);
  CageResult r = result();
  const std::string what = voids ? "void" : "hole";
  auto add = [&](auto cage, int k, auto& cages) {
    if (!(cage.clearance > finger_radius_)) {
      notes_.push_back("note: " + what + " " + std::to_string(k) + " is narrower than the finger (clearance " +
                       fmt(cage.clearance) + ", finger radius " + fmt(finger_radius_) + "): no " + what + " cage");
      return;
    }
    for (int f = 1; f <= scene.fingers; ++f) cage.fingers.push_back(f);
    cages.push_back(std::move(cage));
  };
  for (int k = 0; k < count; ++k) {
    if (voids)
      add(void_representative(voids_, k), k, r.void_cages);
    else
      add(hole_representative(nested_, k), k, r.hole_cages);
  }
  filtered_ = std::move(r);
}

// A placement with a real finger in a hole (a ghost passes through the object
// and cages nothing): caged in both modes at every dispersion. The other real
// fingers must be off the object, as for the roadmaps' queries.
std::optional<TwoFingerCaging::InHole> CagingRun::enclosure_of(int f, const Eigen::VectorXd& p) const {
  for (int c = 0; c < dimension_; ++c)
    if (!std::isfinite(p[c]))
      throw InputError("placement: finger " + std::to_string(f + 1) + " coordinate " + std::to_string(c + 1) +
                       " is not finite");
  TwoFingerCaging::InHole in{f + 1, -1, -1, dimension_ == 3};
  double clearance = 0.0;
  if (dimension_ == 2) {
    in.hole = hole_containing(nested_, p.head<2>());
    if (in.hole < 0) return std::nullopt;
    clearance = hole_clearance(nested_, in.hole, p.head<2>());
    in.file_polygon = nested_[static_cast<std::size_t>(hole_rings(nested_)[static_cast<std::size_t>(in.hole)])].file_polygon;
  } else {
    in.hole = void_containing(voids_, p.head<3>());
    if (in.hole < 0) return std::nullopt;
    clearance = void_clearance(voids_[static_cast<std::size_t>(in.hole)], p.head<3>());
  }
  const char* what = dimension_ == 2 ? "hole" : "void";
  if (finger_radius_ > 0.0 && clearance < finger_radius_)
    throw InputError("placement: finger " + std::to_string(f + 1) + " overlaps the object: it is in " + what + " " +
                     std::to_string(in.hole) + ", closer than the finger radius " + fmt(finger_radius_) + " to the " +
                     what + "'s boundary");
  return in;
}

bool CagingRun::inside_filled_object(const Eigen::VectorXd& p) const {
  if (dimension_ == 3) return strictly_inside_mesh(solid_, p.head<3>());
  return std::any_of(outlines_.begin(), outlines_.end(),
                     [&](const std::vector<Vec2>& outline) { return strictly_inside_ring(outline, p.head<2>()); });
}

// A placement with a real finger in a hole or void (a ghost passes through
// the object and cages nothing): caged in both modes at every dispersion. The
// other real fingers must be off the object, as for the roadmaps' queries.
std::optional<TwoFingerCaging::QueryAnswer> CagingRun::hole_answer(const Placement& placement) const {
  std::vector<TwoFingerCaging::InHole> in;
  std::vector<bool> enclosed(static_cast<std::size_t>(fingers_), false);
  for (int f = 0; f < fingers_; ++f) {
    if (auto e = enclosure_of(f, placement[static_cast<std::size_t>(f)])) {
      in.push_back(*e);
      enclosed[static_cast<std::size_t>(f)] = true;
    }
  }
  if (in.empty()) return std::nullopt;
  for (int f = 0; f < fingers_; ++f)
    if (!enclosed[static_cast<std::size_t>(f)] && inside_filled_object(placement[static_cast<std::size_t>(f)]))
      throw InputError("placement: finger " + std::to_string(f + 1) +
                       (bounded_ ? " is inside the object's inner bound" : " is inside the object"));
  Eigen::MatrixXd x(dimension_, fingers_);
  for (int f = 0; f < fingers_; ++f) x.col(f) = placement[static_cast<std::size_t>(f)];
  TwoFingerCaging::QueryAnswer a;
  const double d = dispersion_->value(x);
  a.squeeze = {true, std::numeric_limits<double>::infinity(), d, std::nullopt, std::nullopt};
  a.stretch = {true, -std::numeric_limits<double>::infinity(), d, std::nullopt, std::nullopt};
  a.in_holes = std::move(in);
  return a;
}

double parse_min_quality(const std::string& text, double radius) {
  const bool percent = !text.empty() && text.back() == '%';
  const std::string number = percent ? text.substr(0, text.size() - 1) : text;
  std::size_t used = 0;
  double value = 0.0;
  try {
    value = std::stod(number, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (number.empty() || used != number.size() || !std::isfinite(value))
    throw InputError("--min-quality: expected a number (object units) or a percentage of the object's radius "
                     "(e.g. 0.01 or 1%), got '" + text + "'");
  if (value < 0.0) throw InputError("--min-quality: must be >= 0, got '" + text + "'");
  return percent ? value * radius / 100.0 : value;
}

void CagingRun::drop_low_quality_sets(const Scene& scene, const std::string& min_quality) {
  if (min_quality.empty()) return;
  const Object& outermost = scene.bounds ? scene.bounds->outer : scene.object;
  const double radius = outermost.dimension == 2 ? normalization_2d(outermost).scale : normalization_3d(outermost).scale;
  CageResult r = two_ ? two_->result() : many_->result();
  CageResult::QualityFilter filter{parse_min_quality(min_quality, radius), min_quality, 0};
  const auto low = [&](const SolutionSet& s) { return s.quality < filter.min_quality; };
  filter.dropped = static_cast<long>(std::count_if(r.solution_sets.begin(), r.solution_sets.end(), low));
  r.solution_sets.erase(std::remove_if(r.solution_sets.begin(), r.solution_sets.end(), low), r.solution_sets.end());
  r.quality_filter = filter;
  filtered_ = std::move(r);
  notes_.push_back("note: --min-quality " + min_quality + ": dropped " + std::to_string(filter.dropped) + " of " +
                   std::to_string(filter.dropped + static_cast<long>(filtered_->solution_sets.size())) +
                   " solution sets with quality below " + std::to_string(filter.min_quality));
}

const CageResult& CagingRun::result() const {
  if (filtered_) return *filtered_;
  return two_ ? two_->result() : many_->result();
}

TwoFingerCaging::QueryAnswer CagingRun::query(const Placement& placement) const {
  if (static_cast<int>(placement.size()) != placement_fingers_)
    throw InputError("placement: " + std::to_string(placement.size()) + " fingers given, expected " +
                     std::to_string(placement_fingers_));
  for (std::size_t f = 0; f < placement.size(); ++f)
    if (placement[f].size() != dimension_)
      throw InputError("placement: finger " + std::to_string(f + 1) + " has " + std::to_string(placement[f].size()) +
                       " coordinates, expected " + std::to_string(dimension_));
  if (!nested_.empty() || !voids_.empty())
    if (auto answer = hole_answer(placement)) return *answer;
  if (two_) return two_->query(placement);
  return many_->query_both(placement);
}

CheckedSetting checked_setting(const Scene& scene) {
  CheckedSetting s;
  s.object_path = scene.object_path;
  s.object = scene.object;
  copy_fingers_and_dispersion(scene, s);
  s.constraints = constraints_as_written(scene.max_distances, scene.constraints);
  return s;
}

std::vector<Claim> claims_of(const CageResult& result, int cage) {
  std::vector<Claim> out;
  for (const auto& s : result.solution_sets) {
    if (cage >= 0 && s.id != cage) continue;
    out.push_back({s.id, s.mode == CageMode::kSqueeze, s.critical_value, s.quality, s.representative});
  }
  if (cage >= 0 && out.empty())
    throw InputError("--cage: no solution set " + std::to_string(cage) + " (" +
                     std::to_string(result.solution_sets.size()) + " sets)");
  return out;
}

std::vector<Claim> claims_of(const Placement& placement, const TwoFingerCaging::QueryAnswer& answer, bool squeeze,
                             bool stretch) {
  if (!answer.in_holes.empty())
    throw InputError("simulate: finger " + std::to_string(answer.in_holes.front().finger) + " is in hole " +
                     std::to_string(answer.in_holes.front().hole) +
                     ": the placement is caged at every dispersion (a finger cannot leave a hole); nothing to "
                     "simulate");
  std::vector<Claim> out;
  if (answer.squeeze.caged && squeeze) out.push_back({-1, true, *answer.squeeze.critical_value, 0.0, placement});
  if (answer.stretch.caged && stretch) out.push_back({-1, false, *answer.stretch.critical_value, 0.0, placement});
  if (out.empty()) throw InputError("simulate: the placement is not caged (in the requested mode)");
  return out;
}

namespace {

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string point_text(const Eigen::VectorXd& x) {
  std::string s = "(";
  for (int i = 0; i < x.size(); ++i) {
    if (i) s += ", ";
    s += fmt(x(i));
  }
  s += ')';
  return s;
}

}  // namespace

namespace {

std::string finger_list(const std::vector<int>& fingers) {
  std::string out;
  for (std::size_t k = 0; k < fingers.size(); ++k) out += (k ? ", " : "") + std::to_string(fingers[k]);
  return out;
}

// The void cages of a result (nothing for an object without voids).
std::string format_void_cages(const CageResult& r) {
  if (r.void_cages.empty()) return {};
  std::string out = "void cages: " + std::to_string(r.void_cages.size()) +
                    " (a finger in the void cages the object at every dispersion: critical value unbounded)\n";
  for (const auto& v : r.void_cages)
    out += "void " + std::to_string(v.void_index) + ": caged, unbounded, with any of fingers " +
           finger_list(v.fingers) + " in it, e.g. at (" + fmt(v.point.x()) + ", " + fmt(v.point.y()) + ", " +
           fmt(v.point.z()) + "), clearance " + fmt(v.clearance) + "\n";
  return out;
}

// The hole cages of a result (nothing for an object without holes).
std::string format_hole_cages(const CageResult& r) {
  if (r.hole_cages.empty()) return format_void_cages(r);
  std::string out = "hole cages: " + std::to_string(r.hole_cages.size()) +
                    " (a finger in the hole cages the object at every dispersion: critical value unbounded)\n";
  for (const auto& h : r.hole_cages) {
    out += "hole " + std::to_string(h.hole) +
           (h.file_polygon >= 0 ? " (polygon " + std::to_string(h.file_polygon) + ")" : std::string()) +
           ": caged, unbounded, with any of fingers " + finger_list(h.fingers) + " in it, e.g. at (" + fmt(h.point.x()) + ", " +
           fmt(h.point.y()) + "), clearance " + fmt(h.clearance) + "\n";
  }
  return out;
}

}  // namespace

std::string format_cage_table(const Scene& scene, const CageResult& r) {
  std::ostringstream out;
  out << "object: " << scene.object_path << " (" << r.dimension << "D, " << scene.object.vertex_count()
      << " vertices), " << r.fingers << " fingers, dispersion " << r.dispersion << "\n";
  if (r.ghost_fingers > 0)
    out << "ghost fingers: " << r.ghost_fingers << " (numbered " << r.fingers + 1 << " to "
        << r.fingers + r.ghost_fingers
        << "; they never touch the object and do not count in the dispersion; marked ghost: in the representatives)\n";
  if (scene.bounds)
    out << "shape bounds: inner " << scene.bounds->inner.vertex_count() << " vertices, outer "
        << scene.bounds->outer.vertex_count() << " vertices"
        << (scene.finger_radius > 0.0
                ? (r.dimension == 3 ? ", sphere fingers of radius " : ", disc fingers of radius ") +
                      fmt(scene.finger_radius)
                : std::string())
        << "; solution sets cage every shape between them\n";
  for (const auto& c : scene.max_distances)
    out << "constraint: |x" << c.i + 1 << " - x" << c.j + 1 << "| <= " << fmt(c.distance) << " (always active)\n";
  for (const auto& c : scene.constraints) {
    if (c.kind == FingerConstraint::Kind::kMaxDist)
      out << "constraint: |x" << c.i + 1 << " - x" << c.j + 1 << "| <= " << fmt(c.distance)
          << (c.toggleable ? " (toggleable)" : " (always active)") << "\n";
    if (c.kind == FingerConstraint::Kind::kMinDist)
      out << "constraint: |x" << c.i + 1 << " - x" << c.j + 1 << "| >= " << fmt(c.distance) << " (" << c.pieces
          << " convex pieces; cages are safe for the exact constraint)\n";
    if (c.kind == FingerConstraint::Kind::kBetween)
      out << "constraint: x" << c.k + 1 << " = " << fmt(1.0 - c.ratio) << " x" << c.i + 1 << " + " << fmt(c.ratio)
          << " x" << c.j + 1 << "\n";
  }
  out << "workspace: " << r.stats.workspace_cells << " convex cells, " << r.stats.workspace_cells_fine << " simplices; "
      << r.stats.configuration_cells << " configuration cells, " << r.stats.roadmap_vertices
      << " stretching roadmap vertices; " << r.stats.subproblems << " subproblems; " << fmt(r.stats.seconds * 1e3)
      << " ms\n";
  if (r.stats.thin_cells > 0)
    out << "note: " << r.stats.thin_cells
        << " thin workspace cells (nearly coplanar faces) solved through a superset 1e-5 object radii wider\n";
  int squeeze = 0, stretch = 0;
  for (const auto& s : r.solution_sets) (s.mode == CageMode::kSqueeze ? squeeze : stretch)++;
  out << "solution sets: " << squeeze << " squeezing, " << stretch << " stretching\n";
  out << format_hole_cages(r);
  if (r.solution_sets.empty()) return out.str();
  char line[256];
  std::snprintf(line, sizeof line, "%4s  %-8s %12s %12s %12s  %s\n", "id", "mode", "critical", "rep.disp", "quality",
                "representative");
  out << line;
  for (const auto& s : r.solution_sets) {
    std::string rep;
    for (std::size_t f = 0; f < s.representative.size(); ++f) {
      if (f) rep += ' ';
      if (static_cast<int>(f) >= r.fingers && r.ghost_fingers > 0) rep += "ghost:";
      rep += point_text(s.representative[f]);
    }
    std::snprintf(line, sizeof line, "%4d  %-8s %12s %12s %12s  ", s.id, to_string(s.mode),
                  fmt(s.critical_value).c_str(), fmt(s.representative_dispersion).c_str(), fmt(s.quality).c_str());
    out << line << rep << "\n";
  }
  return out.str();
}

namespace {

std::string describe(const char* mode, const TwoFingerCaging::ModeAnswer& a) {
  char buf[256];
  if (a.caged && a.solution_set)
    std::snprintf(buf, sizeof buf, "%s: caged, critical value %.6g (solution set %d), dispersion %.6g", mode,
                  *a.critical_value, *a.solution_set, a.dispersion);
  else if (a.caged)
    std::snprintf(buf, sizeof buf, "%s: caged, critical value %.6g (in no reported solution set), dispersion %.6g",
                  mode, *a.critical_value, a.dispersion);
  else
    std::snprintf(buf, sizeof buf, "%s: not caged, dispersion %.6g", mode, a.dispersion);
  if (a.grasp) return std::string(buf) + "; " + (std::string(mode).rfind("squeeze", 0) == 0 ? "squeezing" : "stretching") + " leads to grasp " +
                      std::to_string(*a.grasp) + " of the set alone";
  return buf;
}

}  // namespace

std::string format_query_answer(const TwoFingerCaging::QueryAnswer& a) {
  std::string out;
  if (!a.in_holes.empty()) {  // caged at every dispersion: say which finger is in which hole
    std::string where;
    for (const auto& h : a.in_holes)
      where += ", finger " + std::to_string(h.finger) + (h.in_void ? " in void " : " in hole ") + std::to_string(h.hole) +
               (h.file_polygon >= 0 ? " (polygon " + std::to_string(h.file_polygon) + ")" : std::string());
    return "squeeze: caged, unbounded" + where + ", dispersion " + fmt(a.squeeze.dispersion) + "\n" +
           "stretch: caged, unbounded" + where + ", dispersion " + fmt(a.stretch.dispersion) + "\n";
  }
  const char* sq = a.inner ? "squeeze (every shape between the bounds)" : "squeeze";
  const char* st = a.inner ? "stretch (every shape between the bounds)" : "stretch";
  out += describe(sq, a.squeeze) + "\n" + describe(st, a.stretch) + "\n";
  if (a.inner) {
    out += describe("squeeze (inner bound only)", a.inner->squeeze) + "\n" +
           describe("stretch (inner bound only)", a.inner->stretch) + "\n";
    for (int f : a.inner->fingers_in_outer) out += "finger " + std::to_string(f) + " is inside the outer bound\n";
  }
  return out;
}

}  // namespace caging
