#pragma once
#include <algorithm>
#include <cstddef>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/solvers/deformation.h"
#include "caging/solvers/dispersion.h"
#include "caging/geometry/object.h"
#include "caging/planners/object_geometry.h"

/// The independent escape-path checker. It uses the object geometry, the
/// dispersion function and nothing else from the library: it never calls the
/// decomposition or roadmap code it is meant to check.
namespace caging::planners {

/// One point per finger, user frame and units (the same type as caging::Placement).
using Placement = std::vector<Eigen::VectorXd>;

/// A dispersion function (thesis chapter IV): convex and invariant under rigid
/// motions of the finger formation. Convexity is a precondition the motion
/// validator relies on for squeezing (the maximum along a straight segment is
/// at an end); the dense re-validation samples and does not rely on it.
struct Dispersion {
  std::string name;
  std::function<double(const Placement&)> value;
  /// Optional: the exact minimum of value() along the straight segment from a
  /// to b (used for stretching). When empty, the segment is sampled at
  /// EscapeOptions::motion_resolution.
  std::function<double(const Placement&, const Placement&)> segment_min;
  /// False: value() is not convex (a formation-keeping measure), so squeeze
  /// motions are sampled at the motion resolution, not judged by their ends.
  bool convex = true;
  /// A formation-keeping or formation-fixing measure (thesis chapters VII,
  /// VIII): the formation whose rigid copies measure (about) 0. The samplers
  /// then place rigid copies of it, each finger moved by less than
  /// `finger_share` x level (a displacement of every finger by that much
  /// keeps the measure below the level).
  Placement formation;
  double finger_share = 1.0;
  /// A formation kept about a fixed axis (3D robust caging, thesis 8.7):
  /// the unit axis, and the samplers turn the formation about it only.
  /// Empty: any rotation (a 2D formation).
  Eigen::VectorXd axis;
  /// Squeeze: the fingers also keep the dispersion at or above this (caging
  /// by a dispersion inside an interval, thesis chapter VII). Motions are
  /// then checked by segment_min or sampled, and the fingers collapse only
  /// onto a formation at or above it.
  double floor = -std::numeric_limits<double>::infinity();
};

/// Separation distance for two fingers (with an exact segment minimum); for
/// n > 2 fingers the greatest pairwise distance (sampled along segments).
[[nodiscard]] Dispersion distance_dispersion();

/// A dispersion function of the core library (its value only: the function
/// under test is shared, the code that finds cages is not), with the stretch
/// segment minimum left to sampling.
[[nodiscard]] Dispersion library_dispersion(std::shared_ptr<const caging::Dispersion> dispersion);

/// The deformation measure delta_p from a 2D formation (thesis section 8.2):
/// the least p-norm of the fingers' displacements from a rigid copy of it.
/// The least over translations at one rotation is the library's (the
/// definition under test is shared, the robust roadmap is not); the least
/// over rotations is the checker's own, certified to 1e-4 of the formation's size by a Lipschitz
/// branch and bound (p = 1, inf) or in closed form (p = 2). Throws InputError for a formation of fewer
/// than 2 fingers or of diameter 0.
[[nodiscard]] Dispersion deformation_dispersion(const caging::Formation& formation, caging::DeformationNorm norm);
/// The same for a 3D formation that may turn about its fixed axis only (and
/// translate freely): the least over the angle about the axis likewise.
[[nodiscard]] Dispersion deformation_dispersion(const caging::AxisFormation& formation, caging::DeformationNorm norm);

/// Squeeze: the fingers keep dispersion < level. Stretch: dispersion > level.
enum class LevelMode { kSqueeze, kStretch };
[[nodiscard]] const char* to_string(LevelMode mode);
/// "squeeze" / "stretch"; throws InputError otherwise.
[[nodiscard]] LevelMode level_mode_from_string(const std::string& name);

struct WorkspaceOptions {
  /// Half-width of the workspace box around the bounding-box center, in units
  /// of the circumradius (>= 3: the box contains the ball of radius 3r, thesis
  /// Proposition 5). The box is enlarged to contain a start placement.
  double box_half_width = 3.0;
  /// Radius of the escape ball in units of the circumradius (>= 1): all fingers
  /// at least this far from the center are in the escape set (n = 2; for n > 2
  /// also a translation direction must be free, see EscapeProblem).
  double escape_ball = 1.0 + 1e-6;
  /// Squeeze only: fingers all within this distance (x circumradius) of their
  /// centroid, with every finger's straight segment to the centroid free, are
  /// collapsed; the returned path then ends with all fingers at the centroid.
  double collapse_radius = 0.02;
};

/// An always-active finger constraint |x_i - x_j| <= distance (fingers from 0).
/// Convex, so a straight motion between two placements that satisfy it does too.
struct MaxDistance {
  int i = 0;
  int j = 1;
  double distance = 0.0;
};

/// A finger constraint |x_i - x_j| >= distance (fingers from 0). Not convex:
/// straight motions are checked exactly (the least distance along the
/// segment of x_j - x_i), and the fingers never count as escaped by
/// collapsing (they cannot); the exact constraint, never an approximation.
struct MinDistance {
  int i = 0;
  int j = 1;
  double distance = 0.0;
};

/// The escape problem: object geometry, n fingers, a dispersion, a mode and
/// the always-active constraints. The last `ghost_fingers` of the n fingers
/// are ghosts (thesis section 6.4): they obey the constraints but are never
/// tested against the object (their workspace is the whole space), are not
/// passed to the dispersion (it sees the real fingers only) and play no part
/// in the escape test.
/// Immutable; the checks are const and thread-safe.
class EscapeProblem {
 public:
  /// Throws InputError on fingers < 1 or a bad object.
  EscapeProblem(const Object& object, int fingers, Dispersion dispersion, LevelMode mode,
                WorkspaceOptions workspace = {}, std::vector<MaxDistance> constraints = {},
                std::vector<MinDistance> min_distances = {}, int ghost_fingers = 0);

  [[nodiscard]] int dimension() const { return geometry_.dimension(); }
  [[nodiscard]] int fingers() const { return fingers_; }
  /// The fingers that collide and count in the dispersion: 0 .. real_fingers() - 1.
  [[nodiscard]] int real_fingers() const { return fingers_ - ghosts_; }
  [[nodiscard]] int ghost_fingers() const { return ghosts_; }
  /// Sampling bounds of a ghost finger (per coordinate): the box widened by
  /// the sum of the maxdist distances, which bounds how far a ghost tied to a
  /// real finger can be from it.
  [[nodiscard]] double ghost_margin() const { return ghost_margin_; }
  [[nodiscard]] LevelMode mode() const { return mode_; }
  [[nodiscard]] const Dispersion& dispersion() const { return dispersion_; }
  [[nodiscard]] const ObjectGeometry& geometry() const { return geometry_; }
  [[nodiscard]] const WorkspaceOptions& workspace_options() const { return workspace_; }
  [[nodiscard]] const std::vector<MaxDistance>& constraints() const { return constraints_; }
  [[nodiscard]] const std::vector<MinDistance>& min_distances() const { return min_distances_; }
  /// Empty when x satisfies every constraint; otherwise which one it violates.
  [[nodiscard]] std::optional<std::string> constraint_problem(const Placement& x) const;
  /// Workspace box (per coordinate of one finger), user frame.
  [[nodiscard]] const Eigen::VectorXd& box_lower() const { return lower_; }
  [[nodiscard]] const Eigen::VectorXd& box_upper() const { return upper_; }
  [[nodiscard]] double escape_radius() const { return geometry_.circumradius() * workspace_.escape_ball; }
  [[nodiscard]] double collapse_radius() const { return geometry_.circumradius() * workspace_.collapse_radius; }

  /// The dispersion of the real fingers.
  [[nodiscard]] double dispersion_of(const Placement& x) const {
    if (ghosts_ == 0) return dispersion_.value(x);
    return dispersion_.value(Placement(x.begin(), x.begin() + std::min<std::ptrdiff_t>(x.size(), real_fingers())));
  }
  /// The floor less rounding (1e-12 relative): a claimed set's placement of
  /// least dispersion sits on it, computed a few ulps either side.
  [[nodiscard]] double floor_with_rounding() const {
    return dispersion_.floor - 1e-12 * (1.0 + std::abs(dispersion_.floor));
  }
  /// The level constraint: squeeze floor <= dispersion < level, stretch dispersion > level.
  [[nodiscard]] bool satisfies_level(double dispersion, double level) const;

  /// Empty when x is a valid start at this level; otherwise the reason, naming
  /// the finger (numbered from 1).
  [[nodiscard]] std::optional<std::string> placement_problem(const Placement& x, double level) const;
  /// Every finger outside the object's interior, the constraints and the level (no box test).
  [[nodiscard]] bool state_valid(const Placement& x, double level) const;
  /// The straight motion from a to b: each finger's segment misses the
  /// interior (exact test) and the level holds along it (squeeze: at the ends,
  /// by convexity; stretch: Dispersion::segment_min or sampling at `resolution`).
  [[nodiscard]] bool motion_valid(const Placement& a, const Placement& b, double level,
                                  double resolution) const;
  /// In the escape set: all fingers outside the escape ball (and, for n > 2, a
  /// translation direction in which no finger's ray meets the ball), or, for
  /// squeezing, collapsed. `collapse_point` receives the centroid when the
  /// state counts as collapsed (and not as outside the ball).
  [[nodiscard]] bool in_escape_set(const Placement& x, double level,
                                   Eigen::VectorXd* collapse_point = nullptr) const;
  /// Admissible lower bound of the distance (finger coordinates stacked) to the escape set.
  [[nodiscard]] double escape_distance_bound(const Placement& x) const;

  /// Dense re-validation: every state along every segment, with no finger
  /// moving more than `resolution` between checked states, is checked with the
  /// point tests alone (not the segment tests); the last state must be in the
  /// escape set. Returns empty when valid, otherwise what failed.
  [[nodiscard]] std::optional<std::string> dense_problem(const std::vector<Placement>& path, double level,
                                                         double resolution) const;

 private:
  ObjectGeometry geometry_;
  int fingers_;
  int ghosts_ = 0;
  double ghost_margin_ = 0.0;
  Dispersion dispersion_;
  LevelMode mode_;
  WorkspaceOptions workspace_;
  std::vector<MaxDistance> constraints_;
  std::vector<MinDistance> min_distances_;
  Eigen::VectorXd lower_, upper_;
  std::vector<Eigen::VectorXd> directions_;  // candidate translation directions (n > 2)
};

enum class EscapeStatus { kEscaped, kNotFound, kInconclusive };
[[nodiscard]] const char* to_string(EscapeStatus status);

struct EscapeOptions {
  /// "RRTConnect", "RRT", "RRTstar", "BITstar" or "PRM" (case-insensitive).
  std::string planner = "RRTConnect";
  double time_limit = 1.0;  ///< seconds of planning (wall clock), > 0
  /// When > 0, also stop after this many evaluations of the termination
  /// condition (about one per planner iteration): with a budget that binds
  /// before time_limit, runs are reproducible whatever the machine load.
  std::uint64_t max_iterations = 0;
  std::uint32_t seed = 1;  ///< per-run seed (see find_escape for what it determines)
  /// Motion validation (stretch with a sampled dispersion only): largest
  /// finger displacement between sampled states, x circumradius.
  double motion_resolution = 0.01;
  /// Dense re-validation: largest finger displacement between checked states,
  /// x circumradius.
  double dense_resolution = 0.002;
  /// Extension step of RRT, RRTConnect and RRTstar in the stacked finger
  /// coordinates, x circumradius (0: OMPL's default, 20% of the box diagonal,
  /// which wastes nearly every extension on the level constraint: measured on
  /// the C shape, 0.05 finds escapes 1.02 x above the critical value in < 1 s
  /// where 0.5 finds none in 3 s).
  double range = 0.05;
  bool simplify = true;  ///< shortcut and reduce the path (re-validated afterwards)
};

struct EscapeResult {
  EscapeStatus status = EscapeStatus::kNotFound;
  double level = 0.0;
  std::string planner;
  std::uint32_t seed = 0;
  double seconds = 0.0;
  std::vector<Placement> path;  ///< start ... escape-set state (escaped only; user frame)
  std::string detail;           ///< why inconclusive, or which goal was reached
};

/// Searches for an escape path from `start` whose every state satisfies the
/// level constraint. Throws InputError on a bad start (wrong size, a finger
/// inside the object, the level violated at the start), a bad level or bad
/// options (unknown planner, non-positive time).
///
/// Verdicts: kEscaped only for an exact planner solution that, after
/// simplification, passes dense_problem() at options.dense_resolution
/// (the returned path is the one that passed). kNotFound when the budget ran
/// out without an exact solution; OMPL 1.5's RRTConnect and RRT then also
/// offer an "approximate solution" (the state closest to the escape set),
/// which is discarded and named in `detail`, never counted. kInconclusive for
/// an exact solution that fails the independent dense re-validation, an
/// approximate solution returned before the budget ran out, or any other
/// planner status.
///
/// Determinism: every random choice that shapes the search (state sampler,
/// goal sampler, the planner's own RNG, the path simplifier's RNG, BIT*'s
/// informed sampler) is seeded from options.seed through a per-run seed
/// sequence, independently of OMPL's process-wide seed (which is set once, to
/// a constant, before the first OMPL call). RRTConnect, RRT, RRTstar and
/// BITstar are single-threaded: the same seed gives the same sequence of
/// iterations, hence the same path whenever a path is found within the
/// budget; with max_iterations binding first, the same verdict too. PRM grows
/// its roadmap and checks for a solution in two threads: not reproducible.
[[nodiscard]] EscapeResult find_escape(const EscapeProblem& problem, const Placement& start, double level,
                                       const EscapeOptions& options);

/// Bisection on the level.
struct BracketOptions {
  EscapeOptions escape;
  double relative_tolerance = 0.02;  ///< stop when (bound - other) <= tol * bound
  int max_steps = 30;
  /// The first level tried, where an escape is expected (empty: squeeze
  /// 2.02 x the escape radius, doubled while no escape is found; stretch 0).
  /// This first run gets 4 x the per-run budget.
  std::optional<double> initial_escape_level;
};

struct Bracket {
  /// Squeeze: the lowest level at which an escape was found (an upper bound
  /// on the maximal dispersion, certified by `path`); stretch: the highest
  /// level at which an escape was found (a lower bound on the minimal
  /// dispersion). Empty when no escape was found at all.
  std::optional<double> escape_level;
  std::vector<Placement> path;
  /// The closest level to escape_level at which no escape was found (not a
  /// proof: sampling is incomplete); for squeeze the start's dispersion when
  /// every level tried escaped.
  double no_escape_level = 0.0;
  int steps = 0;
  double seconds = 0.0;
};

/// Throws InputError like find_escape.
[[nodiscard]] Bracket bracket_critical_value(const EscapeProblem& problem, const Placement& start,
                                             const BracketOptions& options);

/// A cage reported by some other method, to be cross-checked.
struct CageClaim {
  int id = 0;
  LevelMode mode = LevelMode::kSqueeze;
  double critical_value = 0.0;
  Placement representative;
};

enum class Verdict { kPass, kFail, kInconclusive };
[[nodiscard]] const char* to_string(Verdict verdict);

struct CrossCheckOptions {
  EscapeOptions escape;  ///< the per-run budget; the seed is varied per run from escape.seed
  double eps = 0.02;
  /// Perturbed placements tried for consistency besides the representative:
  /// random displacements of up to perturbation x circumradius per finger,
  /// kept when valid at the consistency level and joined to the
  /// representative by a valid straight motion (so they lie in the same set).
  int perturbed = 2;
  double perturbation = 0.05;
  /// Tightness runs from the representative until one escapes; run k has a
  /// fresh seed and 2^k x the per-run budget, and the odd runs use RRT.
  int tightness_runs = 3;
};

struct CageCheck {
  int id = 0;
  LevelMode mode = LevelMode::kSqueeze;
  double critical_value = 0.0;
  double consistency_level = 0.0;  ///< squeeze c(1-eps), stretch c(1+eps), moved toward c when the representative violates it
  double tightness_level = 0.0;    ///< squeeze c(1+eps), stretch c(1-eps)
  Verdict consistency = Verdict::kInconclusive;
  Verdict tightness = Verdict::kInconclusive;
  int consistency_runs = 0;
  int tightness_runs = 0;
  std::vector<Placement> counterexample;  ///< escape path breaking consistency (a regression case)
  std::vector<Placement> tightness_path;  ///< the escape found at the tightness level
  std::string detail;
  double seconds = 0.0;
};

/// Consistency: no escape at the consistency level from the representative
/// and from `perturbed` placements of the same set (fail if any escapes,
/// inconclusive if a run is inconclusive or a start is invalid). Tightness:
/// an escape from the representative at the tightness level (fail when not
/// found: a warning, sampling is incomplete). `problem` must have the
/// claim's mode (InputError otherwise). Seeds: options.escape.seed + j for
/// the j-th consistency start, + 1000 + k for the k-th tightness run.
[[nodiscard]] CageCheck crosscheck_cage(const EscapeProblem& problem, const CageClaim& claim,
                                        const CrossCheckOptions& options);

}  // namespace caging::planners
