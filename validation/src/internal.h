#pragma once
// Internal pieces shared by the engines: the per-trial random plan and the
// engine runners.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/support/cancellation.h"
#include "caging/solvers/dispersion.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/geometry/object.h"
#include "caging/validation/validation.h"

namespace caging::validation::detail {

/// A deterministic random source (SplitMix64), independent of the standard
/// library's distributions so a seed means the same everywhere.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next();
  double uniform();                    ///< [0, 1)
  double uniform(double a, double b);  ///< [a, b)
  double normal();                     ///< Box-Muller
 private:
  std::uint64_t state_;
};

/// A smooth random scalar signal: sum of K sinusoids, value 0 at t = 0 when
/// `zero_start`, |value| <= amplitude.
struct Signal {
  std::array<double, 3> amp{}, freq{}, phase{};
  bool zero_start = true;
  [[nodiscard]] double operator()(double t) const;
  static Signal random(Rng& rng, double amplitude, double fmin, double fmax, bool zero_start);
};

/// Everything random about one trial.
struct TrialPlan {
  int dimension = 2;
  double seconds = 2.0;
  double timestep = 0.001;
  Vec3 gravity = Vec3::Zero();           ///< acceleration vector at t = 0
  Vec3 gravity_axis = Vec3::UnitZ();     ///< gravity turns about this axis (2D: z) ...
  double gravity_rate = 0.0;             ///< ... at this rate (rad/s): the rig tumbles
  Vec3 pivot = Vec3::Zero();             ///< rotation centre of the rigid motion (object's initial centroid)
  Vec3 mid0 = Vec3::Zero();              ///< start midpoint of the fingers
  Vec3 dir0 = Vec3::UnitX();             ///< start direction finger 1 -> finger 2
  double d_start = 0.0, d_far = 0.0;     ///< deformation from d_start (s = 0) to d_far (s = 1)
  bool exceed = false;
  bool compliant = true;                 ///< the fingers yield (FingerDriver)
  std::array<Signal, 3> translation;     ///< per axis (2D: z unused)
  std::array<Signal, 3> rotation;        ///< 2D: [2] is the angle about z; 3D: a rotation vector
  double psi_rate = 0.0;                 ///< deformation phase rate (rad/s)
  Signal psi;                            ///< deformation phase perturbation
  std::array<Signal, 3> force;           ///< per axis, in force units
  std::array<Signal, 3> torque;          ///< per axis (2D: only z)
  double mass = 0.0;
  /// Exceeded control: an escape path of the two fingers in the object frame
  /// (found by search_escape_path), followed in the object's current frame,
  /// then the fingers hold still. Empty: the random trajectory is used.
  std::vector<std::array<Vec3, 2>> escape_path;
  std::vector<double> path_times;        ///< arrival time at each waypoint
  bool control_search = false;           ///< a path was searched for (exceed)

  /// escape_path: the exceeded control's path (object frame), or null.
  static TrialPlan make(std::uint64_t seed, const ProtocolSetup& setup, const ProtocolOptions& options,
                        const RigidBodyModel& body, const std::vector<std::array<Vec3, 2>>* escape_path);
  [[nodiscard]] double deformation(double t) const;  ///< s(t) in [0, 1]
  [[nodiscard]] double distance(double t) const;     ///< commanded finger distance
  /// Finger centres at plan time t; `opening` in [-1, 1] moves the deformation
  /// that fraction of the rest of the way toward d_far (> 0) or d_start (< 0)
  /// (the compliance's yield).
  void fingers(double t, Vec3& p1, Vec3& p2, double opening = 0.0) const;
  [[nodiscard]] Vec3 gravity_at(double t) const;
  [[nodiscard]] Vec3 force_at(double t) const;       ///< random force + M g(t)
  [[nodiscard]] Vec3 torque_at(double t) const;
};

/// 3x^2 - 2x^3 of x clamped to [0, 1]: how the motion fades in and blends.
inline double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}
inline constexpr double kRamp = 0.2;  ///< seconds over which the motion fades in from rest

/// Arrival time at each waypoint of a control's escape path (each waypoint a
/// formation of fingers): after the ramp, at a relative finger speed of
/// `circumradius` per second (the largest move of any finger), faster if
/// needed to finish within half the trial.
template <class Waypoint>
std::vector<double> path_arrival_times(const std::vector<Waypoint>& path, double circumradius, double seconds) {
  double length = 0.0;
  std::vector<double> cumulative{0.0};
  for (std::size_t i = 1; i < path.size(); ++i) {
    double step = 0.0;
    for (std::size_t f = 0; f < path[i].size(); ++f) step = std::max(step, (path[i][f] - path[i - 1][f]).norm());
    length += step;
    cumulative.push_back(length);
  }
  const double speed = std::max(circumradius, length / (0.5 * seconds));
  std::vector<double> times;
  for (double c : cumulative) times.push_back(kRamp + c / speed);
  return times;
}

/// The fingers at time t on a path timed by `times` (path_arrival_times):
/// the first waypoint until times.front() (the ramp), the last from
/// times.back() on, linear in between.
template <class Waypoint>
Waypoint point_on_path(const std::vector<Waypoint>& path, const std::vector<double>& times, double t) {
  if (t >= times.back()) return path.back();
  Waypoint q = path.front();
  if (t > times.front()) {
    std::size_t i = 1;
    while (times[i] < t) ++i;
    const double t0 = times[i - 1], t1 = times[i];
    const double u = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
    for (std::size_t f = 0; f < q.size(); ++f) q[f] = path[i - 1][f] + u * (path[i][f] - path[i - 1][f]);
  }
  return q;
}

/// Where the fingers are at each step of a trial, given the object's pose:
/// the two-finger FingerDriver or the n-finger FormationDriver.
class FingerSource {
 public:
  virtual ~FingerSource() = default;
  /// Finger centres at time t (world), given the object's centroid and its
  /// rotation from the initial frame. Called once per step, t increasing.
  virtual void at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, std::vector<Vec3>& fingers) = 0;
  virtual void contact(bool touching) = 0;
  [[nodiscard]] virtual long yield_steps() const = 0;
};

/// Finger positions over a trial: the plan's open-loop trajectory, or the
/// control's escape path followed in the object's frame and then held.
///
/// Compliance (open-loop trajectory only): kinematic fingers are infinitely
/// stiff, so a formation that closes on an object it straddles (the maze's
/// 5.4-wide block between a finger in a slot and one outside) would drive the
/// finger centres into the object; that is a crushing artefact of position
/// control, not an escape. Real fingers have a bounded grip, so when a finger
/// sphere is pressed deeper than kYield x r into the object (true geometry,
/// current pose) the formation yields: the plan's clock stops (the rigid
/// motion and the deformation hold) and the finger distance moves whichever
/// way lifts the pressed fingers out (from the object's outward normals at
/// them: opening for a pinch from outside, closing for fingers in pockets
/// facing away from each other); once the penetration is below kYield x r the
/// clock runs again and the offset relaxes. Every commanded distance stays
/// between the start distance and d_far (within the tolerance).
class FingerDriver {
 public:
  static constexpr double kYield = 0.3;       ///< yield depth, in finger radii
  static constexpr double kOpenRate = 5.0;    ///< deformation fraction per second while yielding
  static constexpr double kRelaxRate = 1.0;   ///< ... given back per second afterwards

  FingerDriver(const TrialPlan& plan, const Object& object, const ProtocolSetup& setup)
      : plan_(plan), object_(object), setup_(setup) {}
  /// Positions at time t given the object's current pose (centroid position
  /// and rotation from its initial frame). Called once per step, t increasing.
  void at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, Vec3& p1, Vec3& p2);
  /// Whether the engine reported finger-object contact at the last step: the
  /// penetration is only measured then (no contact: the spheres miss the
  /// convex pieces, so they do not penetrate), which keeps 3D steps cheap.
  void contact(bool touching) { touching_ = touching; }
  /// Steps at which the formation yielded (clock held).
  [[nodiscard]] long yield_steps() const { return yield_steps_; }

 private:
  const TrialPlan& plan_;
  const Object& object_;
  const ProtocolSetup& setup_;
  bool holding_ = false;
  Vec3 hold1_ = Vec3::Zero(), hold2_ = Vec3::Zero();
  bool started_ = false;
  double last_t_ = 0.0, clock_ = 0.0, opening_ = 0.0;
  long yield_steps_ = 0;
  bool touching_ = false;
  Vec3 last1_ = Vec3::Zero(), last2_ = Vec3::Zero();
};

/// The two-finger FingerDriver as a FingerSource.
class TwoFingerSource final : public FingerSource {
 public:
  TwoFingerSource(const TrialPlan& plan, const Object& object, const ProtocolSetup& setup)
      : driver_(plan, object, setup) {}
  void at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, std::vector<Vec3>& fingers) override {
    fingers.resize(2);
    driver_.at(t, position, rotation, fingers[0], fingers[1]);
  }
  void contact(bool touching) override { driver_.contact(touching); }
  [[nodiscard]] long yield_steps() const override { return driver_.yield_steps(); }

 private:
  FingerDriver driver_;
};

/// The fingers an engine runs: `source`, or when it is null the plan's
/// two-finger FingerDriver, made into `own`.
inline FingerSource& source_or_two_fingers(FingerSource* source, std::unique_ptr<FingerSource>& own,
                                           const TrialPlan& plan, const Object& object, const ProtocolSetup& setup) {
  if (source) return *source;
  own = std::make_unique<TwoFingerSource>(plan, object, setup);
  return *own;
}

/// Runs step(t, t1) for each timestep of the plan (t = k dt, t1 = (k + 1) dt)
/// until it returns false or cancellation is asked for (Validation::run
/// throws Cancelled after the trial).
template <class Step>
void for_each_step(const TrialPlan& plan, Step&& step) {
  const long steps = std::lround(plan.seconds / plan.timestep);
  for (long k = 0; k < steps; ++k) {
    if (cancellation_requested()) break;
    const double t = static_cast<double>(k) * plan.timestep;
    const double t1 = static_cast<double>(k + 1) * plan.timestep;
    if (!step(t, t1)) break;
  }
}

class FormationMeasure;  // formation_measure.h

/// The n-finger formation's rules: the dispersion, the constraints, the
/// bound, and how the monitor checks each commanded formation.
struct FormationRules {
  std::shared_ptr<const Dispersion> dispersion;
  /// Kept formations (robust, combined): the measure instead of `dispersion`,
  /// the rigid copy of the robust formation the keys displace, and the floor
  /// every formation keeps (-inf: none).
  std::shared_ptr<const FormationMeasure> measure;
  std::vector<Vec3> reference;
  double floor = -std::numeric_limits<double>::infinity();
  std::vector<FingerConstraint> constraints;
  int dimension = 2;
  int fingers = 2;
  double bound = 0.0;            ///< within tolerance: dispersion <= bound
  double far = 0.0;              ///< the other end (bound, or the exceeded level)
  /// Kept formations' control: a pushed-out escape path may rise to here
  /// (the exceeded level is then raised to the path's highest value).
  double far_ceiling = 0.0;
  double formation_radius = 0.0; ///< every formation within this of its centroid
  double tolerance = 0.0;        ///< absolute slack of the checks (rounding)
  double constraint_tolerance = 0.0;
  [[nodiscard]] Eigen::MatrixXd matrix(const std::vector<Vec3>& p) const;  ///< w x n
  [[nodiscard]] double value(const std::vector<Vec3>& p) const;
  /// Largest constraint violation (<= 0: all kept); per constraint into `each` when given.
  double violation(const std::vector<Vec3>& p, std::vector<double>* each = nullptr) const;
  /// Largest distance of a finger from the formation's centroid.
  [[nodiscard]] static double radius(const std::vector<Vec3>& p);
  [[nodiscard]] static Vec3 centroid(const std::vector<Vec3>& p);
};

/// Everything random about one n-finger trial beyond the TrialPlan (whose
/// forces, gravity and rigid motion it shares): the keyframe formations the
/// shape passes through, or the control's escape path.
///
/// Keyframes are formations in the start frame, all with the start
/// formation's centroid; keys[0] is the start formation. Between keys j and
/// j + 1 the shape is (1 - s) keys[j] + s keys[j + 1], s a smoothstep of
/// time: a convex combination, so the dispersion (convex, rigid-motion
/// invariant) stays <= the larger end, maxdist (convex) and between (linear)
/// hold, and mindist (not convex) is checked exactly along each segment when
/// the key is drawn (a key that breaks it is redrawn).
struct FormationPlan {
  const TrialPlan* base = nullptr;
  std::vector<std::vector<Vec3>> keys;
  std::vector<double> key_times;  ///< arrival at each key (key_times[0] = 0)
  /// Exceeded control: an escape path of the formation in the object frame
  /// (planners::find_escape, pushed out to the start clearance), followed in
  /// the object's current frame, then held. Empty: the keyframes are used.
  std::vector<std::vector<Vec3>> escape_path;
  std::vector<double> path_times;
  /// The kept formation's turning axis (FormationMeasure::turning_axis): the
  /// rigid motion turns about it only.
  std::optional<Vec3> turning_axis;

  /// Keys also keep every finger at the start clearance from the object at
  /// rest, at the key and along the way to it (sampled).
  static FormationPlan make(std::uint64_t seed, const TrialPlan& base, const ProtocolSetup& setup,
                            const FormationRules& rules, const Object* object,
                            const std::vector<std::vector<Vec3>>* escape_path);
  /// The shape at plan time t (start frame, before the rigid motion).
  void shape(double t, std::vector<Vec3>& out) const;
  /// The rigid motion of the TrialPlan applied to a shape.
  void place(double t, const std::vector<Vec3>& shape, std::vector<Vec3>& out) const;
};

/// Finger positions of an n-finger trial, with the compliance of
/// FingerDriver generalized: when a finger sphere is pressed deeper than
/// kYield x r the clock holds and the formation yields, scaling about its
/// centroid (opening, up to the bound, the maxdist limits and the formation
/// radius) or blending toward the start formation (closing), whichever the
/// object's outward normals at the pressed fingers favour; a yielded shape
/// that would break a mindist is not commanded (the plan's shape is, which
/// keeps every constraint).
class FormationDriver final : public FingerSource {
 public:
  static constexpr double kYield = FingerDriver::kYield;
  static constexpr double kOpenRate = FingerDriver::kOpenRate;
  static constexpr double kRelaxRate = FingerDriver::kRelaxRate;
  FormationDriver(const FormationPlan& plan, const FormationRules& rules, const Object& object,
                  const ProtocolSetup& setup)
      : plan_(plan), rules_(rules), object_(object), setup_(setup) {}
  void at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, std::vector<Vec3>& fingers) override;
  void contact(bool touching) override { touching_ = touching; }
  [[nodiscard]] long yield_steps() const override { return yield_steps_; }

 private:
  void yielded(double opening, const std::vector<Vec3>& shape, std::vector<Vec3>& out) const;
  const FormationPlan& plan_;
  const FormationRules& rules_;
  const Object& object_;
  const ProtocolSetup& setup_;
  bool started_ = false, touching_ = false, holding_ = false;
  double last_t_ = 0.0, clock_ = 0.0, opening_ = 0.0;
  long yield_steps_ = 0;
  std::vector<Vec3> last_, hold_, shape_, work_;
};

/// Exceeded control for n fingers: escape paths of the formation from the
/// start at the exceeded level (planners::find_escape with the dispersion and
/// the maxdist / mindist constraints; none when a between constraint is
/// present: the OMPL problem cannot state it), densified and pushed out to
/// the start clearance. At most `count`.
std::vector<std::vector<std::vector<Vec3>>> search_formation_escapes(const Object& object, const ProtocolSetup& setup,
                                                                     const FormationRules& rules,
                                                                     std::uint64_t seed, int count);

bool segment_free(const Object& object, const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1,
                  double clearance);
/// Smallest finger distance along the linear interpolation (a0,b0) -> (a1,b1).
double min_distance_along(const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1);
std::vector<std::array<Vec3, 2>> search_escape_path(const Object& object, const ProtocolSetup& setup,
                                                    const Vec3& centroid, double min_distance,
                                                    double max_distance, Rng& rng, int max_iterations);

/// Coulomb friction of a finger-object contact, the same in both engines.
/// MuJoCo takes the larger of the two geoms' coefficients (equal priority),
/// Bullet multiplies the two bodies' coefficients: the object gets kFriction
/// in both and the Bullet fingers 1, so Bullet's product is kFriction too
/// (before, 0.5 x 0.5 = 0.25 in Bullet against 0.5 in MuJoCo).
inline constexpr double kFriction = 0.5;
inline constexpr double kBulletFingerFriction = 1.0;

/// Per-trial bookkeeping shared by the engines.
struct TrialMonitor {
  const ProtocolSetup* setup = nullptr;
  const TrialPlan* plan = nullptr;
  TrialResult* result = nullptr;
  const Object* object = nullptr;
  /// n fingers: the dispersion and constraint checks (null: two fingers, distance).
  const FormationRules* formation = nullptr;
  /// Kept formations: the rotation of the last deformation (the warm start of
  /// FormationMeasure::value_near), once there is one, and the steps since
  /// the last exact (global) evaluation.
  std::optional<Eigen::Vector2d> rotation_hint = std::nullopt;
  int steps_since_exact = 0;
  /// When the engine reports finger contact: the true penetration of each
  /// sphere into the object (r - signed distance of its centre, measured on
  /// the object's own geometry in its current pose), engine-independent.
  void measure_penetration(const Vec3& x, const Eigen::Matrix3d& R, const std::vector<Vec3>& fingers);
  /// A step's finger-object contact points, counted and told to the fingers.
  void count_contacts(int touching, FingerSource& fingers) {
    result->contacts += touching;
    fingers.contact(touching > 0);
    if (touching) ++result->contact_steps;
  }
  /// The engine's own contact depth (reported separately).
  void engine_depth(double depth) { result->engine_max_depth = std::max(result->engine_max_depth, depth); }
  /// After a step: object centroid x, fingers at time t. Returns false when the trial ends.
  bool after_step(double t, const Vec3& x, const Eigen::Matrix3d& rotation, const std::vector<Vec3>& fingers);
  /// The n-finger part of after_step (formation.cpp): every commanded
  /// formation within the bound (within tolerance) and the constraints.
  bool after_formation_step(double t, const Vec3& x, const Eigen::Matrix3d& rotation, const std::vector<Vec3>& fingers);
  void fail(const std::string& why);
};

/// Sees the state after mj_forward at t = 0 and after every step (for pictures).
using StepObserver = std::function<void(const TrialFrame&)>;

class MujocoRunner {
 public:
  /// turning_axis: non-zero when the 3D object hinges about it (make_mjcf's joints).
  MujocoRunner(const std::string& mjcf, int dimension, const Vec3& turning_axis = Vec3::Zero());
  ~MujocoRunner();
  MujocoRunner(const MujocoRunner&) = delete;
  MujocoRunner& operator=(const MujocoRunner&) = delete;
  /// source: the fingers (null: the two-finger FingerDriver of the plan);
  /// formation: the n-finger checks (null: two fingers).
  void run(const TrialPlan& plan, const ProtocolSetup& setup, const Object& object, TrialResult& result,
           const StepObserver& observer = {}, FingerSource* source = nullptr,
           const FormationRules* formation = nullptr);
  /// The friction of the contact the engine makes when finger 1 is at p
  /// (world, object in its start pose); NaN when there is no contact.
  double contact_friction(const Vec3& p);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class BulletRunner {
 public:
  BulletRunner(const RigidBodyModel& body, const ProtocolSetup& setup);
  ~BulletRunner();
  BulletRunner(const BulletRunner&) = delete;
  BulletRunner& operator=(const BulletRunner&) = delete;
  void run(const TrialPlan& plan, const ProtocolSetup& setup, const Object& object, TrialResult& result,
           FingerSource* source = nullptr, const FormationRules* formation = nullptr);
  /// As MujocoRunner::contact_friction.
  double contact_friction(const Vec3& p);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `trials` trials (trial(i) runs number i), timed and summed into one engine's result.
EngineResult run_trials(Engine engine, int trials, const std::function<TrialResult(int)>& trial);

/// MJCF text of the scene.
std::string make_mjcf(const RigidBodyModel& body, const ProtocolSetup& setup, double timestep);

/// Loads MJCF from memory; throws std::runtime_error with MuJoCo's message.
struct MjModelDeleter {
  void operator()(void* m) const;
};
void* load_mujoco_model(const std::string& mjcf);  // returns mjModel*

}  // namespace caging::validation::detail
