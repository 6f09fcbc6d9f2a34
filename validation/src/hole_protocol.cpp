// The hole-cage protocol (hole_cage.h): one sphere finger in a hole of an
// extruded 2D object, moved through random keys and then pushes, followed in
// the object's frame at every step.
#include "caging/validation/hole_cage.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "internal.h"

namespace caging::validation {
namespace {

constexpr double kKeyInterval = 0.5;    // seconds between the keys of the first half
constexpr double kKeyReach = 0.5;       // keys within this many circumradii of the start
constexpr double kPushSpeed = 1.0;      // circumradii per second in the second half
constexpr double kPushInterval = 0.25;  // seconds between the pushes' new directions

// The finger's path in the world (z = 0), drawn from the trial's seed apart
// from the TrialPlan's loads (a stream of its own, so the loads are the
// two-finger protocol's for the same seed).
struct HoleFingerPath {
  Vec3 start = Vec3::Zero();
  std::vector<Vec3> keys;       // keys[0] = start, arriving at k x kKeyInterval (after the ramp)
  std::vector<Vec3> push_dirs;  // one unit direction per push interval
  double push_start = 0.0;      // time the pushes begin
  double push_speed = 0.0;      // user units per second

  static HoleFingerPath make(std::uint64_t seed, const Vec3& start, double circumradius, double seconds) {
    detail::Rng rng(seed ^ 0x5DEECE66Dull);
    HoleFingerPath p;
    p.start = start;
    p.push_start = 0.5 * seconds;
    p.push_speed = kPushSpeed * circumradius;
    p.keys.push_back(start);
    const int keys = std::max(1, static_cast<int>(std::ceil((p.push_start - detail::kRamp) / kKeyInterval)));
    for (int k = 0; k < keys; ++k) {
      const double angle = rng.uniform(0.0, 2.0 * M_PI), reach = kKeyReach * circumradius * std::sqrt(rng.uniform());
      p.keys.push_back(start + reach * Vec3(std::cos(angle), std::sin(angle), 0.0));
    }
    const int pushes = static_cast<int>(std::ceil((seconds - p.push_start) / kPushInterval)) + 1;
    for (int k = 0; k < pushes; ++k) {
      const double angle = rng.uniform(0.0, 2.0 * M_PI);
      p.push_dirs.emplace_back(std::cos(angle), std::sin(angle), 0.0);
    }
    return p;
  }

  // Through the keys (smoothstep: at rest at each), up to time `t`.
  [[nodiscard]] Vec3 keyed(double t) const {
    const double s = std::max(0.0, t - detail::kRamp) / kKeyInterval;
    const auto k = static_cast<std::size_t>(s);
    if (k + 1 >= keys.size()) return keys.back();
    return keys[k] + detail::smoothstep(s - static_cast<double>(k)) * (keys[k + 1] - keys[k]);
  }

  // The pushes: the velocity turns smoothly (smoothstep over each interval)
  // from one direction to the next, from rest at push_start, so that the
  // finger never jerks the object (a velocity jump would need an unbounded
  // contact impulse). Within interval k, at u in [0, 1]: v = speed (d_{k-1}
  // + s(u) (d_k - d_{k-1})), whose integral has S(u) = u^3 - u^4 / 2.
  [[nodiscard]] Vec3 at(double t) const {
    if (t <= push_start) return keyed(t);
    Vec3 p = keyed(push_start), from = Vec3::Zero();
    double done = push_start;
    for (std::size_t k = 0; k < push_dirs.size() && done < t; ++k) {
      const double u = std::min(1.0, (t - done) / kPushInterval);
      p += push_speed * kPushInterval * (u * from + (u * u * u - 0.5 * u * u * u * u) * (push_dirs[k] - from));
      from = push_dirs[k];
      done += kPushInterval;
    }
    return p;
  }
};

// Signed distance of an object-frame point from hole h's free region
// (negative inside, by its clearance; positive outside, by its distance to
// the region's boundary).
double hole_exit(const std::vector<NestedRing>& nested, int hole, const Vec2& q) {
  const double d = hole_clearance(nested, hole, q);
  return hole_containing(nested, q) == hole ? -d : d;
}

// The path as a FingerSource, measuring after every step where the finger
// it commanded for that step lies in the object's frame. Compliant as the
// two-finger protocol's fingers (FingerDriver): while the sphere is pressed
// deeper than kYield r into the object (true geometry, steps with contact)
// the path's clock holds, so a kinematic finger never drives through a wall
// it pushes (real fingers have a bounded force).
class HoleFingerSource final : public detail::FingerSource {
 public:
  HoleFingerSource(const HoleFingerPath& path, const Object& object, int hole, const Vec3& pivot, double radius)
      : path_(path), object_(object), hole_(hole), pivot_(pivot), radius_(radius) {}
  void at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, std::vector<Vec3>& fingers) override {
    if (started_) {
      Vec3 q = pivot_ + rotation.transpose() * (last_ - position);
      q.z() = 0.0;
      max_exit_ = std::max(max_exit_, hole_exit(object_.nested, hole_, Vec2(q.x(), q.y())));
      const bool pressed = touching_ && radius_ - signed_distance(object_, q) > detail::FingerDriver::kYield * radius_;
      if (pressed)
        ++yield_steps_;
      else
        clock_ += t - last_t_;
    }
    started_ = true;
    last_t_ = t;
    last_ = path_.at(clock_);
    fingers.assign(1, last_);
  }
  void contact(bool touching) override { touching_ = touching; }
  [[nodiscard]] long yield_steps() const override { return yield_steps_; }
  [[nodiscard]] double max_exit() const { return max_exit_; }

 private:
  const HoleFingerPath& path_;
  const Object& object_;
  int hole_;
  Vec3 pivot_;
  double radius_;
  bool started_ = false, touching_ = false;
  double last_t_ = 0.0, clock_ = 0.0;
  long yield_steps_ = 0;
  Vec3 last_ = Vec3::Zero();
  double max_exit_ = -std::numeric_limits<double>::infinity();
};

// The outline's boundary point nearest p (object frame).
Vec2 nearest_outline_point(const Object& object, const Vec2& p) {
  Vec2 best = object.polygons.front().front();
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& ring : object.polygons)
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], d = ring[(i + 1) % ring.size()] - a;
      const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
      const Vec2 q = a + u * d;
      if ((q - p).norm() < best_d) {
        best_d = (q - p).norm();
        best = q;
      }
    }
  return best;
}

std::string short_number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

}  // namespace

struct HoleValidation::Impl {
  Object object;
  HoleCage cage;
  RigidBodyModel body;
  ProtocolSetup setup;
  ProtocolOptions options;
  std::string mjcf;
  std::unique_ptr<detail::MujocoRunner> mujoco;  // built on first use
  std::unique_ptr<detail::BulletRunner> bullet;
};

HoleValidation::HoleValidation(const Object& object, const HoleCage& cage, const ProtocolOptions& options)
    : impl_(std::make_unique<Impl>()) {
  auto& I = *impl_;
  if (object.dimension != 2) throw std::invalid_argument("hole validation: a 2D object is needed");
  if (cage.hole < 0 || cage.hole >= static_cast<int>(hole_rings(object.nested).size()))
    throw std::invalid_argument("hole validation: the object has no hole " + std::to_string(cage.hole));
  if (options.trials < 0 || !(options.seconds > 0) || !std::isfinite(options.seconds) || !(options.timestep > 0) ||
      options.timestep > options.seconds)
    throw std::invalid_argument("hole validation: trials must be >= 0, seconds and timestep positive and finite");
  I.object = object;
  I.cage = cage;
  I.options = options;
  I.body = make_rigid_body(object);
  auto& S = I.setup;
  const double L = I.body.circumradius;
  S.dimension = 2;
  S.circumradius = L;
  S.fingers = 1;
  S.dispersion = "hole";
  S.pieces = static_cast<int>(I.body.pieces.size());
  const double clearance = hole_clearance(object.nested, cage.hole, cage.point);
  const double r = options.finger_radius > 0 ? options.finger_radius : std::min(0.02 * L, clearance / 2.2);
  if (hole_containing(object.nested, cage.point) != cage.hole || !(clearance > 1.1 * r) ||
      (options.finger_radius <= 0 && r < kMinFingerRadius * L))
    throw UntestableCage("untestable with a real finger: hole " + std::to_string(cage.hole) + "'s point (" +
                         short_number(cage.point.x()) + ", " + short_number(cage.point.y()) + ") has clearance " +
                         short_number(clearance) + ", no room for a sphere finger of radius " + short_number(r) +
                         " (it needs more than 1.1 r" +
                         (options.finger_radius > 0 ? ")" : ", r >= " + short_number(kMinFingerRadius * L) + ")"));
  S.finger_radius = r;
  S.clearance = 1.1 * r;
  S.bullet_margin = 0.05 * r;
  S.timestep = options.timestep * std::min(1.0, r / (kSmallFingerRadius * L));
  Vec2 start = cage.point;
  if (options.exceed) {
    // Just outside the outline, where it is nearest the hole.
    const Vec2 edge = nearest_outline_point(object, cage.point);
    const Vec3 out = push_out(object, Vec3(edge.x(), edge.y(), 0.0), S.clearance, 1e-6 * L);
    start = Vec2(out.x(), out.y());
  }
  S.start = {Vec3(start.x(), start.y(), 0.0)};
  // No finger distance to keep: the two-finger fields say so.
  S.start_distance = S.bound = S.far_distance = 0.0;
  S.quality = clearance - r;
  // Escape certificate: the centroid farther than L + r from the finger.
  S.escape_radius = L + r;
  S.gravity = options.gravity * L;
  I.mjcf = detail::make_mjcf(I.body, S, S.timestep);
}

HoleValidation::~HoleValidation() = default;

const ProtocolSetup& HoleValidation::setup() const { return impl_->setup; }
const ProtocolOptions& HoleValidation::options() const { return impl_->options; }

TrialResult HoleValidation::run_trial(Engine engine, int trial) const {
  auto& I = *impl_;
  TrialResult r;
  r.trial = trial;
  r.seed = trial_seed(I.options.seed, trial);
  ProtocolOptions loads = I.options;
  loads.exceed = true;  // the plan's own two-finger motion is unused; no distance to keep
  loads.control_search = false;
  // The plan's loads (gravity, tumbling, forces) are the two-finger protocol's;
  // its finger motion is unused, so it is given the finger twice, 1 apart.
  ProtocolSetup loads_setup = I.setup;
  loads_setup.start = {I.setup.start[0], I.setup.start[0] + Vec3::UnitX()};
  const detail::TrialPlan plan = detail::TrialPlan::make(r.seed, loads_setup, loads, I.body, nullptr);
  const HoleFingerPath path = HoleFingerPath::make(r.seed, I.setup.start[0], I.setup.circumradius, I.options.seconds);
  HoleFingerSource finger(path, I.object, I.cage.hole, I.body.centroid, I.setup.finger_radius);
  prepare(engine);
  if (engine == Engine::kMuJoCo)
    I.mujoco->run(plan, I.setup, I.object, r, {}, &finger);
  else
    I.bullet->run(plan, I.setup, I.object, r, &finger);
  r.max_hole_exit = finger.max_exit();
  // Within the cage the finger must stay in the hole; the control escapes by the certificate alone.
  if (!I.options.exceed && r.max_hole_exit > 0.0 && !r.invalid) r.escaped = true;
  return r;
}

void HoleValidation::prepare(Engine engine) const {
  auto& I = *impl_;
  if (engine == Engine::kMuJoCo && !I.mujoco) I.mujoco = std::make_unique<detail::MujocoRunner>(I.mjcf, 2);
  if (engine == Engine::kBullet && !I.bullet) I.bullet = std::make_unique<detail::BulletRunner>(I.body, I.setup);
}

EngineResult HoleValidation::run(Engine engine) const {
  prepare(engine);  // the engine's model is built outside the timed trials
  return detail::run_trials(engine, impl_->options.trials, [&](int i) { return run_trial(engine, i); });
}

}  // namespace caging::validation
