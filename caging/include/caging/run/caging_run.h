#pragma once
// The facade of the core: a request (an object or scene and the options a
// user sets) in, the scene, the cages and the query answers out. The `caging`
// program and the Python module are thin layers over it, so both give the
// same results and the same JSON.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "caging/bounds/scan_bounds.h"
#include "caging/roadmaps/two_finger.h"
#include "caging/io/claims.h"
#include "caging/support/line_sink.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/io/placements.h"
#include "caging/io/scene.h"

namespace caging {

/// What a user asks of a caging run: the object (a file, a scene, or shape
/// bounds) and the overrides of the scene's settings. The defaults are the CLI's.
struct CageRequest {
  std::string object;                    ///< object or scene file; empty = the embedded default object
  /// Further files of the same rigid object (with an object file, not a scene): the object is their union.
  std::vector<std::string> pieces;
  /// With a MuJoCo model as the object: the body to cage (read by caging::importers, load_mjcf_body;
  /// load_scene_for itself reads no MJCF).
  std::string body;
  std::string mode;                      ///< squeeze | stretch | both (empty: the scene's, else both)
  int fingers = 0;                       ///< 0: the scene's
  int ghost_fingers = -1;                ///< -1: the scene's
  std::string dispersion;                ///< empty: the scene's
  double box = 4.0;                      ///< box half-width in object radii
  bool triangulation = false;            ///< the same as decomposition = "triangulation"
  std::string decomposition = "auto";    ///< auto | cover | merged | triangulation
  std::vector<std::string> constraints;  ///< constraint specs (parse_constraint), appended to the scene's
  int threads = 1;
  /// n-finger runs whose roadmap would need more convex subproblems are refused.
  double max_subproblems = 5e7;
  std::string inner;           ///< shape bounds: the inner bound P- (with outer; instead of object)
  std::string outer;           ///< shape bounds: the outer bound P+
  double finger_radius = 0.0;  ///< disc/sphere finger radius (when finger_radius_given; else the scene's)
  bool finger_radius_given = false;
  int arc_segments = 16;         ///< sides of the polygons standing for a disc finger
  int sphere_subdivisions = 0;   ///< subdivisions of the polyhedra standing for a sphere finger
  bool object_required = false;  ///< object (or inner/outer) must be given: no embedded default
  /// Solution sets of quality below this are dropped (their count reported):
  /// "Q" in object units or "Q%" of the object's radius; empty: every set is kept.
  std::string min_quality;
  /// > 0: the scale (object units) below which a 2D object's shape is not
  /// known: it is caged between conservative bounds within this distance of
  /// it (simplify_within), so that pockets narrower than the noise hold no cage.
  double tolerance = 0.0;
  /// A 2D object with more vertices than this (and no --tolerance) is caged
  /// between conservative bounds of at most this many vertices each, with a
  /// note; 0: never.
  int max_vertices = kDefaultMaxVertices;
  static constexpr int kDefaultMaxVertices = 1000;
  /// 3D: a mesh with more triangles than this (each makes about a cell or
  /// more) is caged between conservative bounds (scan_bounds) with at most
  /// this many convex cells between them, with a note. Must be > 0.
  int max_cells = kDefaultMaxCells;
  /// 3D: read the mesh file as a triangle soup and cage between its
  /// conservative bounds (self-intersections, holes, non-manifold edges,
  /// duplicated or flipped faces allowed). Without it such a mesh is repaired
  /// the same way automatically, with a note saying why.
  bool repair = false;
};

/// The threshold of --min-quality in object units: "Q" as it is, "Q%" times
/// radius / 100. Throws InputError for anything else or a negative value.
[[nodiscard]] double parse_min_quality(const std::string& text, double radius);

/// The name of the object compiled into the library, used when a request names none.
[[nodiscard]] const char* default_object_name();

/// Loads the request's scene (or the embedded default object, or the
/// inner/outer bounds) and applies the overrides; a finger radius > 0 grows
/// the object into polygonal bounds (grow_by_disc) or, for a 3D mesh,
/// polyhedral ones (grow_by_sphere). The loader's repairs (merged vertices,
/// removed zero-area faces, flipped orientation) are said to `notes` as
/// "note: FILE: ..." lines as soon as the file is loaded, before the
/// overrides are checked. A scene whose object is a MuJoCo body needs
/// `models` (load_scene). Throws InputError for bad input.
[[nodiscard]] Scene load_scene_for(const CageRequest& request, const LineSink& notes = {},
                                   const ModelReader& models = {});

/// The request's overrides (fingers, dispersion, ghost fingers, constraints,
/// finger radius) applied to a scene loaded or made by the caller (for
/// example from arrays); load_scene_for is load_scene + apply_request.
[[nodiscard]] Scene apply_request(Scene scene, const CageRequest& request);

/// CageOptions (modes, box, decomposition) for the scene and the request.
[[nodiscard]] CageOptions cage_options_for(const CageRequest& request, const Scene& scene);

/// True when the scene is computed by the two-finger roadmaps (two fingers,
/// the distance, no constraints: chapter III) rather than n-finger squeezing.
[[nodiscard]] bool two_finger_scene(const Scene& scene);

/// The caging computation a scene asks for: the two-finger roadmaps (distance,
/// both modes) or the n-finger squeezing roadmap (any other dispersion or
/// finger count, or with constraints). Immutable once built: queries may run
/// from several threads at once.
class CagingRun {
 public:
  /// Called with a line for the user before a long n-finger roadmap starts
  /// (the estimate); the CLI prints it on stderr.
  using Announce = std::function<void(const std::string&)>;

  CagingRun(const Scene& scene, const CageRequest& request, const Announce& announce = {});
  CagingRun(CagingRun&&) noexcept;
  CagingRun& operator=(CagingRun&&) noexcept;
  ~CagingRun();

  [[nodiscard]] const CageResult& result() const;
  /// Squeeze and stretch answers; stretch is never caged for the n-finger
  /// roadmap. Throws InputError for a placement of the wrong size or with a
  /// finger inside the object.
  [[nodiscard]] TwoFingerCaging::QueryAnswer query(const Placement& placement) const;
  /// Lines to tell the user (for example that stretching was not computed).
  [[nodiscard]] const std::vector<std::string>& notes() const { return notes_; }
  /// Fingers of a placement: the real ones, then the ghosts.
  [[nodiscard]] int placement_fingers() const { return placement_fingers_; }
  [[nodiscard]] int dimension() const { return dimension_; }

 private:
  void drop_low_quality_sets(const Scene& scene, const std::string& min_quality);
  void add_hole_cages(const Scene& scene);
  [[nodiscard]] std::optional<TwoFingerCaging::QueryAnswer> hole_answer(const Placement& placement) const;
  /// The hole (2D) or void (3D) holding finger f at p, and p's clearance there; nullopt when none does.
  [[nodiscard]] std::optional<TwoFingerCaging::InHole> enclosure_of(int f, const Eigen::VectorXd& p) const;
  /// p strictly inside the object the roadmaps saw (holes and voids filled).
  [[nodiscard]] bool inside_filled_object(const Eigen::VectorXd& p) const;

  std::unique_ptr<TwoFingerCaging> two_;
  std::unique_ptr<NFingerCaging> many_;
  std::optional<CageResult> filtered_;  ///< the roadmap's result without the low-quality sets
  std::vector<std::string> notes_;
  int placement_fingers_ = 2;
  int dimension_ = 2;
  // Objects with holes (2D): what query() needs to answer a finger in a hole.
  std::vector<NestedRing> nested_;
  std::vector<std::vector<Vec2>> outlines_;  ///< the object the roadmaps saw (holes filled; grown for disc fingers)
  // Objects with enclosed voids (3D): the same for a finger in a void.
  std::vector<TriangleMesh> voids_;
  TriangleMesh solid_;  ///< the object the roadmaps saw (voids filled; grown for sphere fingers)
  bool bounded_ = false;
  int fingers_ = 2;
  double finger_radius_ = 0.0;
  std::shared_ptr<const Dispersion> dispersion_;
};

/// What the independent checks are told of the scene (claims.h).
[[nodiscard]] CheckedSetting checked_setting(const Scene& scene);

/// The claims of a result's solution sets (only set `cage` when >= 0;
/// InputError naming --cage when there is none).
[[nodiscard]] std::vector<Claim> claims_of(const CageResult& result, int cage = -1);

/// The claims of a queried placement: one per mode in which it is caged and
/// that was asked for; InputError when there is none.
[[nodiscard]] std::vector<Claim> claims_of(const Placement& placement, const TwoFingerCaging::QueryAnswer& answer,
                                           bool squeeze, bool stretch);

/// The readable table of solution sets (what `caging cages` prints).
[[nodiscard]] std::string format_cage_table(const Scene& scene, const CageResult& result);

/// The readable lines of one query answer (what `caging query --placement` prints).
[[nodiscard]] std::string format_query_answer(const TwoFingerCaging::QueryAnswer& answer);

}  // namespace caging
