#pragma once
// Physics validation of a two-finger or n-finger cage in MuJoCo and Bullet.
//
// Independence: this library takes only the object geometry (Object), a
// finger placement, the dispersion (for two fingers the Euclidean distance
// between them; for n fingers a caging::Dispersion), the finger constraints
// and a critical value with its mode. It does not include or call the
// caging roadmap or decomposition code (caging/decomposition/,
// caging/roadmaps/, caging/run/); the n-finger control's
// escape paths come from the independent OMPL checker (planners/).
//
// The protocol, per trial (each trial has its own seed, derived from the base
// seed and the trial number; a seed fully determines the trial):
//  * the fingers are spheres of radius r (default: 0.02 x the object's
//    circumradius L, or less so that the pushed-out start uses at most half
//    of the slack between the placement's distance and the bound), moved kinematically (MuJoCo mocap bodies, Bullet
//    kinematic bodies). They start at the placement pushed out of the object
//    to a clearance of 1.1 r; the object starts at rest in its own frame.
//  * 2D objects are prisms on a planar joint (slide x, slide y, hinge z);
//    fingers move in the plane z = 0. 3D objects are free bodies. The
//    collision geometry is a convex decomposition (2D: ear clipping plus
//    Hertel-Mehlhorn merging, extruded; 3D: TetGen tetrahedra greedily merged
//    while convex).
//  * for T seconds the formation follows a random smooth trajectory: a rigid
//    motion (translation of amplitude 0.3 L, rotation of amplitude 0.6 rad
//    about the object's initial centroid) and a deformation of the finger
//    distance between its start value and the bound: squeeze
//    critical x (1 - m), stretch critical x (1 + m). Random smooth forces
//    (up to force x M g per component) and torques (up to 0.5 force x M g L)
//    and a gravity of `gravity` x L / s^2 in a random direction act on the
//    object (applied at the centroid as an external force, so the model's own
//    gravity is zero and both engines get the same load).
//  * escape: the centroid leaves the ball of radius L + d_max / 2 + r about
//    the fingers' midpoint (d_max: the largest finger distance the trajectory
//    commands). This is a certificate, not a heuristic: beyond it the
//    object's circumscribed ball (radius L) can translate straight away from
//    the midpoint without touching either finger sphere (each within
//    d_max / 2 + r of the midpoint), so the object is no longer enclosed.
//    Conversely every caged state lies inside the ball, so the ball never
//    misses an escape that ends the trial free and far; an escape that happens
//    late in the trial and stays near the fingers is missed (T bounds it).
//  * invalid (never a pass): NaN/Inf state, any MuJoCo warning (bad
//    qpos/qvel/qacc resets, full contact buffers, singular inertia), an
//    engine error, or a penetration deeper than r (the finger centre would be
//    inside the object, which voids the argument that sphere fingers cage
//    whenever point fingers at their centres do).
//  * the deformation: after the first 0.4 s the fingers stay at least 40 %
//    of the way from the start distance (the tightest grasp) to the bound,
//    because rigid kinematic fingers would crush an object slightly turned
//    against the formation (real fingers are compliant); the fingers also
//    yield when pressed deeper than 0.3 r (ProtocolOptions::compliant).
//  * the exceeded control (exceed = true) allows finger distances up to
//    D = critical x exceed_factor (squeeze; stretch: down to critical /
//    exceed_factor). Random shaking alone rarely frees a hooked object (the
//    C shape hangs on the finger in its notch under gravity: 0-45 % escapes
//    at openings of 1.75-2.5 x critical in 2-4 s), so the control searches,
//    once per validation from the base seed, up to 3 escape paths of the two
//    fingers in the object frame (a goal-biased RRT on the object's signed
//    distance with distance <= D and clearance ~1.02 r, sampling translations
//    and rotations of the formation too; no roadmap); trial i follows path
//    (seed mod count) in the object's current frame until both fingers are
//    outside the ball of radius L + 1.5 r about the centroid, then holds the
//    fingers still: the object must then leave the escape ball by physics.
//    When no path is found (6 x 60000 RRT iterations) the caller may supply
//    escape paths found elsewhere (add_control_paths; `caging validate` and
//    `caging simulate` pass the OMPL checker's), else the random trajectory
//    opened to D is used (TrialResult::control_path tells which).
//  * the timestep: options.timestep, shortened in proportion to r for
//    fingers below kSmallFingerRadius L (ProtocolSetup::timestep).
//  * friction 0.5 at every finger-object contact in both engines
//    (contact_friction reads it back).
//
// n fingers (CageSpec::dispersion other than the two-finger distance, or
// constraints; squeezing only, as the n-finger roadmap): the same engines,
// loads, invalidity rules and trial seeds, with these generalizations.
//  * radius: 0.02 L, halved while the pushed-out start raises the dispersion
//    by more than half the slack (bound - dispersion of the placement),
//    breaks a constraint or leaves a finger within r of the object; below
//    kMinFingerRadius L the cage is untestable. The push-out moves each
//    finger to clearance 1.1 r, puts a pair that crossed a maxdist (mindist)
//    limit symmetrically back onto it and a between finger back on its
//    segment. The thin-cage margin rule is the two-finger one.
//  * trajectory: keyframe formations, all with the start's centroid: the
//    start, then every 0.3-1.0 s a random deformation of the start shape (up
//    to 15 % of its radius per finger, between fingers put back on their
//    segments) scaled about the centroid to 40-100 % of the way from the
//    start dispersion to the bound (dispersions are homogeneous), cut back
//    at maxdist limits, and kept only if it keeps every constraint, keeps
//    each mindist along the straight way from the previous key (exact), stays
//    within the formation radius and keeps the fingers at the start
//    clearance from the object at rest along the way (sampled). The shape
//    moves between consecutive keys by convex combination: dispersions are
//    convex and rigid-motion invariant, maxdist is convex and between is
//    linear, so every intermediate shape is within the bound and the
//    constraints (mindist: checked exactly per segment). The TrialPlan's
//    rigid motion (same seed: the same as a two-finger trial's) is applied on
//    top. The monitor re-checks every commanded formation at every step
//    (dispersion <= bound, every constraint; a violation makes the trial
//    invalid) and records the largest dispersion and, per constraint, the
//    largest violation (TrialResult::max_dispersion, max_constraint_violation).
//  * compliance: a finger pressed deeper than 0.3 r holds the clock and the
//    formation yields: scaling about its centroid (opening, capped at the
//    bound, the maxdist limits and the formation radius) when the outward
//    normals at the pressed fingers point away from the centroid, else
//    blending toward the start formation; a yielded shape that would break a
//    mindist is not commanded (the plan's shape is).
//  * escape: the centroid leaves the ball of radius L + rho + r about the
//    fingers' centroid, rho (ProtocolSetup::formation_radius) bounding every
//    commanded finger's distance from the formation's centroid (1.25 x the
//    start's, scaled by (level / start dispersion)^(1/k); keys and yields
//    beyond it are not commanded, the monitor checks it). Certificate: every
//    finger sphere lies in the ball of radius rho + r about the fingers'
//    centroid; beyond L + rho + r the object's circumscribed ball is disjoint
//    from it and stays so when the object translates straight away from the
//    centroid, so the object is not enclosed. For two fingers rho = d / 2
//    and this is the two-finger certificate.
//  * exceeded control: the level is critical x exceed_factor; up to 3 escape
//    paths of the formation from the start at that level are searched once
//    per validation with planners::find_escape (RRTConnect, 20000 iterations,
//    the dispersion and the maxdist / mindist constraints; not with a between
//    constraint, which the OMPL problem cannot state), densified to 0.05 L
//    steps, pushed out to the start clearance and split at corners until
//    every chord midpoint clears r; trial i follows path (seed mod count) in
//    the object's current frame, then holds (as for two fingers). Without a
//    path, the keyframe trajectory opened to 80-100 % of the level. The
//    control's fingers get the default radius 0.02 L when their start fits
//    below the level (as for two fingers); the constraints are recorded, not
//    enforced, along the control (the push-out may cross a maxdist by ~r).
//
// Kept formations (CageSpec::deformation or ::interval; 2D, the n-finger
// protocol's engines, loads, seeds, compliance, certificate and invalidity
// rules), see formation_measure.h:
//  * robust (chapter VIII): the measure is delta_p from the formation o
//    (deformation_exact), the critical value the tolerance t, the bound
//    t (1 - m). The start's nearest rigid copy g0(o) is the reference; keys
//    are g0(o) + u_k with ||u_k||_p = 40-100 % of the way from delta_p(start)
//    to the bound, so every planned formation g0(o) + u(t) has
//    ||u(t)||_p <= t (1 - m) (a convex combination of displacements; a norm is
//    convex) and the trial's rigid motion on top does not change delta_p.
//    Compliance: opening scales about the centroid only as far as the
//    displacement from g0(o) keeps the bound (convex in the scale:
//    bisection); closing blends toward the start (g0(o) + u_0).
//  * combined (chapter VII): a quadratic dispersion delta kept in the band
//    [a + m (c - a), c - m (c - a)] (without a lower end a: below
//    c - m (c - least), no floor). Keys scale a deformed start shape about its
//    centroid to a target toward either end (delta - least scales by the
//    square); a key whose straight way from the previous one dips below the
//    floor (the parabola's least, exact) is redrawn, and a yield below it is
//    not commanded. A representative on the floor (a combined set's has the
//    least dispersion) is lifted a quarter into the band by scaling about its
//    centroid (the dispersion rises along the way, so it is the same set).
//    Thin cages: the margin becomes quality / (4 (c - a)).
//  * a placement or pushed-out start outside the band makes the cage
//    untestable (UntestableCage with the reason), not bad input.
//  * the monitor records the largest and least commanded value
//    (TrialResult::max_dispersion, min_dispersion) and fails a within trial
//    that leaves the band.
//  * exceeded control: the level a + exceed_factor (c - a) (robust: 1.75 t),
//    raised to what a pushed-out escape path reaches (at most a + 1.5 x
//    exceeded_factor (c - a): sphere fingers need more room than points;
//    when fingers of 0.02 L find no path, those of the tolerance run search
//    again), the floor a kept;
//    escape paths from planners::find_escape with
//    deformation_dispersion (the box widened as `caging robust --crosscheck`
//    does) or the quadratic dispersion with its exact segment minimum and
//    Dispersion::floor.
//
// Finger radius: a sphere finger excludes more of the object's configuration
// space than a point finger at its centre, so a placement of centres in a
// point-finger cage stays caged with sphere fingers as long as the centres
// stay outside the object (penetration < r). The radius costs margin only at
// the start (the grasp is pushed out by 1.1 r per finger, which raises the
// start distance by up to 2.2 r and must stay within the bound) and in the
// control experiment (the sphere-finger cage can hold up to roughly
// critical + 2 r, so the control opens well beyond that).
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/solvers/dispersion.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/geometry/object.h"
#include "caging/validation/deformation_tolerance.h"
#include "caging/validation/dispersion_interval.h"
#include "caging/validation/geometry.h"

namespace caging::validation {

enum class Engine { kMuJoCo, kBullet };
enum class Mode { kSqueeze, kStretch };

[[nodiscard]] const char* to_string(Engine engine);
[[nodiscard]] const char* to_string(Mode mode);

/// What is validated: the finger points (user frame and units), the mode and
/// the critical value of the dispersion. Without a dispersion (or with
/// "distance" and no constraints) it is the two-finger protocol on the
/// distance between two fingers; otherwise the n-finger protocol (see
/// "n fingers" below) on `dispersion` with `constraints` (squeezing only).
struct CageSpec {
  Mode mode = Mode::kSqueeze;
  double critical_value = 0.0;
  std::vector<Eigen::VectorXd> placement;
  std::shared_ptr<const Dispersion> dispersion = nullptr;  ///< null: the distance of two fingers
  /// Finger constraints kept by every formation (a hinge is a maxdist and a
  /// mindist on one pair; toggleable maxdists are on during the trial).
  std::vector<FingerConstraint> constraints = {};
  /// A robust cage (chapter VIII): the fingers keep this formation within
  /// the deformation critical_value (the tolerance t); see "kept formations".
  std::optional<DeformationTolerance> deformation = std::nullopt;
  /// A combined cage (chapter VII): the fingers keep this dispersion in
  /// [lower, critical_value); see "kept formations".
  std::optional<DispersionInterval> interval = std::nullopt;
};

/// True when `cage` is validated by the n-finger protocol (a dispersion other
/// than the two-finger distance, constraints, a deformation tolerance or a
/// dispersion interval).
[[nodiscard]] bool uses_formation_protocol(const CageSpec& cage);

struct ProtocolOptions {
  int trials = 200;
  std::uint64_t seed = 1;
  double seconds = 2.0;           ///< T
  double margin = 0.05;           ///< m
  bool exceed = false;            ///< the control experiment
  double exceed_factor = 1.75;    ///< squeeze: open to c x f; stretch: close to c / f
  double finger_radius = 0.0;     ///< r in user units; 0: min(0.02 L, slack / 4.4), slack = |bound - placement distance|
  double timestep = 0.001;        ///< seconds, both engines (shortened for small fingers: kSmallFingerRadius)
  double gravity = 3.0;           ///< in circumradii per s^2
  double force = 1.0;             ///< random force amplitude in units of M g
  double shake = 2.5;             ///< highest angular frequency (rad/s) of the formation's motion
  bool control_search = true;     ///< exceeded control: follow a searched escape path (else: random trajectory)
  double tumble = 1.0;            ///< gravity turns at tumble x U(0.5, 2.5) rad/s (0: fixed direction)
  /// When the margin would put the bound beyond the placement (quality <
  /// 2 m c) and the radius is automatic: validate with m' = quality / (2 c).
  bool adapt_margin = true;
  /// Compliant fingers: a finger pressed deeper than 0.3 r makes the formation
  /// yield (clock held, opening toward the bound). Off: rigid kinematic
  /// fingers crush an object they straddle (the maze's set 0: invalid trials).
  bool compliant = true;
};

/// Smallest automatic finger radius, in circumradii: below it the engines'
/// soft contacts penetrate deeper than the radius (phone set 1 at 6e-5 L:
/// every trial invalid), so a cage that leaves room only for smaller fingers
/// is reported as untestable instead of being run. At 0.001 L itself (snake
/// sets 10-11, r = 0.00105 L) the trials are valid only with the shortened
/// timestep (kSmallFingerRadius): at dt = 1 ms 2 of 20 MuJoCo trials sank
/// deeper than r; at 0.26 ms none of 50 per engine did (max 0.49 r MuJoCo,
/// 0.36 r Bullet). Going lower would cost steps in proportion to 1 / r, so
/// the threshold stays here.
inline constexpr double kMinFingerRadius = 0.001;

/// Below this finger radius (in circumradii) the timestep shrinks in
/// proportion to r: dt = timestep x r / (kSmallFingerRadius L). A contact
/// sinks in by about the relative speed times the contact time constant
/// (MuJoCo: 5 dt; Bullet: one step before the split impulse), which does not
/// shrink with r: snake sets 10-11 (r = 0.00105 L, squeeze) at dt = 1 ms had
/// 2 of 20 MuJoCo trials deeper than r (max 0.78 r over the valid ones), at
/// 0.5 ms none (0.66 r), at 0.25 ms none (0.37 r, as for 0.02 L fingers at
/// 1 ms). Together with kMinFingerRadius this bounds the cost: at most 4x
/// the steps.
inline constexpr double kSmallFingerRadius = 0.004;

/// Thrown by Validation when no real finger fits the cage's quality band.
class UntestableCage : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The numbers a run derives from the object, the cage and the options.
struct ProtocolSetup {
  int dimension = 2;
  double circumradius = 0.0;      ///< L
  double finger_radius = 0.0;     ///< r
  double margin = 0.0;            ///< the margin used (options.margin, or reduced for a thin cage)
  bool margin_reduced = false;    ///< the thin-cage rule applied (see ProtocolOptions::adapt_margin)
  double quality = 0.0;           ///< |critical - placement distance|
  double clearance = 0.0;         ///< start clearance of each finger from the object
  double bullet_margin = 0.0;     ///< Bullet convex-hull collision margin (counted in the penetration)
  double start_distance = 0.0;    ///< finger distance at the start (after pushing out)
  double bound = 0.0;             ///< squeeze c (1 - m), stretch c (1 + m)
  double far_distance = 0.0;      ///< the other end of the deformation (bound, or the exceeded opening)
  double escape_radius = 0.0;     ///< L + d_max / 2 + r
  double gravity = 0.0;           ///< magnitude, user units / s^2
  double timestep = 0.0;          ///< seconds: options.timestep, shortened for small fingers (kSmallFingerRadius)
  int pieces = 0;                 ///< convex pieces of the collision geometry
  std::vector<Vec3> start;        ///< the finger centres at the start (2D: z = 0)
  /// 3D robust cages about a fixed axis: the object may turn about this unit
  /// axis only (the claim's model; both engines hinge it), zero: free.
  Vec3 turning_axis = Vec3::Zero();
  // n fingers (uses_formation_protocol): start_distance, bound, far_distance
  // and quality are dispersion values, not distances.
  int fingers = 2;
  std::string dispersion = "distance";
  /// Kept formations: the least value every formation keeps within tolerance
  /// (a combined cage's a + m (c - a); -inf: none) or in the control (a).
  double floor = -std::numeric_limits<double>::infinity();
  /// n fingers: every commanded formation has all fingers within this
  /// distance of their centroid (the escape radius is L + it + r).
  double formation_radius = 0.0;
  /// n fingers, exceeded control: escape paths found by planners::find_escape.
  int control_paths = 0;
};

struct TrialResult {
  int trial = 0;
  std::uint64_t seed = 0;
  bool escaped = false;
  bool invalid = false;
  std::string failure;            ///< why the trial is invalid
  double escape_time = -1.0;      ///< seconds, when escaped
  double max_penetration = 0.0;   ///< r - signed distance of a finger centre, on the object's own geometry (steps with contact)
  double engine_max_depth = 0.0;  ///< the engine's own deepest contact (MuJoCo dist, Bullet distance + margin)
  long contact_steps = 0;         ///< steps with at least one finger-object contact
  long contacts = 0;              ///< finger-object contact points summed over steps
  long steps = 0;
  long yield_steps = 0;           ///< steps at which the compliant formation yielded (a finger pressed deeper than 0.3 r)
  double max_distance_error = 0.0;  ///< |commanded - tolerance-side| check: how far the fingers exceeded the bound (0 if never; n fingers: the dispersion)
  /// n fingers: the largest commanded dispersion, and per constraint of the
  /// CageSpec the largest constraint_violation of the commanded formation
  /// over the trial (<= 0: kept at every step). Empty / 0 for two fingers.
  double max_dispersion = 0.0;
  /// n fingers: the least commanded dispersion (a combined cage's floor check).
  double min_dispersion = std::numeric_limits<double>::infinity();
  std::vector<double> max_constraint_violation;
  /// Hole cages (hole_cage.h): the largest signed distance of the finger's
  /// centre from the hole's free region over the steps, in the object's
  /// frame (< 0: inside the hole at every step). -inf for the other protocols.
  double max_hole_exit = -std::numeric_limits<double>::infinity();
  Vec3 final_position = Vec3::Zero();  ///< the object's centroid at the end (world)
  bool control_path = false;      ///< exceeded control: an escape path was found and followed
};

struct EngineResult {
  Engine engine = Engine::kMuJoCo;
  int trials = 0;
  int escapes = 0;                ///< valid trials that escaped
  int invalid = 0;
  double max_penetration = 0.0;   ///< over valid trials (geometric, see TrialResult)
  double engine_max_depth = 0.0;  ///< over valid trials
  double contacts_per_step = 0.0; ///< mean finger-object contact points per step
  double contact_fraction = 0.0;  ///< fraction of steps with contact
  double yield_fraction = 0.0;    ///< fraction of steps at which the formation yielded
  double seconds = 0.0;           ///< wall time of the trials
  double trials_per_second = 0.0;
  std::vector<TrialResult> per_trial;
};

/// The state of a trial at one moment (for pictures): the object's centroid
/// (world) and its rotation from the initial frame, and the finger centres.
struct TrialFrame {
  double time = 0.0;
  Vec3 position = Vec3::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Vec3 finger1 = Vec3::Zero();
  Vec3 finger2 = Vec3::Zero();
  std::vector<Vec3> fingers;  ///< every finger centre (finger1, finger2 are the first two)
};

/// Seed of trial `trial` of a run with base seed `seed` (SplitMix64 mix).
[[nodiscard]] std::uint64_t trial_seed(std::uint64_t seed, int trial);

/// A prepared validation of one cage: geometry, setup and both engines' scenes.
/// Not thread-safe (an engine's model is shared between its trials).
class Validation {
 public:
  /// Throws std::invalid_argument when the placement does not fit: wrong size,
  /// a finger inside the object, or the pushed-out start outside the bound.
  Validation(const Object& object, const CageSpec& cage, const ProtocolOptions& options);
  ~Validation();
  Validation(const Validation&) = delete;
  Validation& operator=(const Validation&) = delete;

  [[nodiscard]] const ProtocolSetup& setup() const;
  [[nodiscard]] const RigidBodyModel& body() const;
  [[nodiscard]] const ProtocolOptions& options() const;

  /// The MuJoCo scene as MJCF text (self-contained; the gravity and random
  /// forces of a trial are applied at run time, so the model's gravity is 0).
  [[nodiscard]] std::string mjcf() const;

  /// One trial (number `trial`, seed trial_seed(options.seed, trial)).
  [[nodiscard]] TrialResult run_trial(Engine engine, int trial) const;
  /// One trial with an explicit seed.
  [[nodiscard]] TrialResult run_trial_with_seed(Engine engine, std::uint64_t seed, int trial = 0) const;
  /// options.trials trials.
  [[nodiscard]] EngineResult run(Engine engine) const;
  /// Exceeded control: runs the path search (once per validation) and tells
  /// whether it found an escape path for the trials to follow.
  [[nodiscard]] bool control_path_found() const;
  /// Exceeded control: escape paths of the two finger points found elsewhere
  /// (the OMPL checker's, for point fingers: user frame, from the cage's
  /// placement), for when the own search finds none (snake sets 0-9: the
  /// pinch must slide along the whole band; culled set 2: round two edges).
  /// Each path starts at the pushed-out start, every waypoint is pushed out
  /// to the start clearance, a segment that passes closer than the search's
  /// clearance (1.02 r) is split at its pushed-out midpoint (up to 8 times),
  /// and a path that still fails, or breaks the exceeded distance (squeeze:
  /// above D; stretch: below D), is dropped. Returns how many paths were
  /// accepted; the trials cycle through the own paths and these (the CLI
  /// adds them only when the own search found none). Call before the trials.
  int add_control_paths(const std::vector<std::vector<std::vector<Eigen::VectorXd>>>& paths);
  /// The Coulomb friction coefficient the engine applies at a finger-object
  /// contact, read back from a contact it generates (finger 1 on a vertex of
  /// the object in its start pose): 0.5 in both engines.
  [[nodiscard]] double contact_friction(Engine engine) const;
  /// Trial `trial` on MuJoCo (the same trial as run_trial), recording the
  /// state at t = 0, then every `interval` seconds of simulated time, and at
  /// the last step (the escape, when it escapes).
  [[nodiscard]] TrialResult record_trial(int trial, double interval, std::vector<TrialFrame>& frames) const;

 private:
  struct Impl;
  Impl* impl_;
};

/// Loads MJCF text in MuJoCo (from memory). Returns an empty string on
/// success, else MuJoCo's error message.
[[nodiscard]] std::string mujoco_parse_error(const std::string& mjcf_text);

}  // namespace caging::validation
