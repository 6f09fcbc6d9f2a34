#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "internal.h"

namespace caging::validation::detail {

std::uint64_t Rng::next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double Rng::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
double Rng::uniform(double a, double b) { return a + (b - a) * uniform(); }
double Rng::normal() {
  const double u1 = 1.0 - uniform();  // (0, 1]
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

double Signal::operator()(double t) const {
  double v = 0.0;
  for (std::size_t k = 0; k < amp.size(); ++k) {
    v += amp[k] * std::sin(freq[k] * t + phase[k]);
    if (zero_start) v -= amp[k] * std::sin(phase[k]);
  }
  return zero_start ? 0.5 * v : v;  // zero_start halves so |v| <= amplitude
}

Signal Signal::random(Rng& rng, double amplitude, double fmin, double fmax, bool zero_start) {
  Signal s;
  s.zero_start = zero_start;
  double total = 0.0;
  for (std::size_t k = 0; k < s.amp.size(); ++k) {
    s.amp[k] = rng.uniform(0.2, 1.0);
    s.freq[k] = rng.uniform(fmin, fmax);
    s.phase[k] = rng.uniform(0.0, 2.0 * M_PI);
    total += s.amp[k];
  }
  const double scale = amplitude * rng.uniform(0.3, 1.0) / total;
  for (auto& a : s.amp) a *= scale;
  return s;
}

TrialPlan TrialPlan::make(std::uint64_t seed, const ProtocolSetup& setup, const ProtocolOptions& options,
                          const RigidBodyModel& body, const std::vector<std::array<Vec3, 2>>* escape_path) {
  Rng rng(seed);
  TrialPlan p;
  p.dimension = setup.dimension;
  p.seconds = options.seconds;
  p.timestep = setup.timestep;
  p.exceed = options.exceed;
  p.compliant = options.compliant;
  p.mass = body.mass;
  p.pivot = body.centroid;  // world = object frame at the start
  p.mid0 = 0.5 * (setup.start[0] + setup.start[1]);
  p.dir0 = (setup.start[1] - setup.start[0]).normalized();
  p.d_start = setup.start_distance;
  p.d_far = setup.far_distance;
  const double L = setup.circumradius;
  // Gravity direction: uniform on the circle (2D) or the sphere (3D).
  Vec3 g(rng.normal(), rng.normal(), setup.dimension == 3 ? rng.normal() : 0.0);
  if (g.norm() < 1e-12) g = Vec3::UnitX();
  p.gravity = setup.gravity * g.normalized();
  // The gravity direction turns at a random rate about a random axis
  // perpendicular to it (2D: the z axis), as if the whole rig were tumbled.
  Vec3 axis = Vec3::UnitZ();
  if (setup.dimension == 3) {
    Vec3 a(rng.normal(), rng.normal(), rng.normal());
    a -= a.dot(g.normalized()) * g.normalized();
    axis = a.norm() > 1e-12 ? a.normalized() : g.normalized().unitOrthogonal();
  }
  p.gravity_axis = axis;
  p.gravity_rate = (rng.uniform() < 0.5 ? -1.0 : 1.0) * rng.uniform(0.5, 2.5) * options.tumble;
  const double fmin = 0.5, fmax = options.shake;  // rad/s
  for (int k = 0; k < 3; ++k) {
    const bool used = setup.dimension == 3 || k < 2;
    p.translation[k] = Signal::random(rng, used ? 0.3 * L : 0.0, fmin, fmax, true);
  }
  for (int k = 0; k < 3; ++k) {
    const bool used = setup.dimension == 3 || k == 2;
    p.rotation[k] = Signal::random(rng, used ? 0.6 : 0.0, fmin, fmax, true);
  }
  p.psi_rate = rng.uniform(2.0, 5.0);
  p.psi = Signal::random(rng, 1.0, fmin, fmax, true);
  const double F = options.force * body.mass * setup.gravity;
  for (int k = 0; k < 3; ++k) {
    const bool fused = setup.dimension == 3 || k < 2;
    const bool tused = setup.dimension == 3 || k == 2;
    p.force[k] = Signal::random(rng, fused ? F : 0.0, 1.0, 8.0, false);
    p.torque[k] = Signal::random(rng, tused ? 0.5 * F * L : 0.0, 1.0, 8.0, false);
  }
  if (options.exceed && options.control_search) {
    // The exceeded control follows one of the escape paths searched for this
    // validation (Validation::Impl::control_paths, from the base seed).
    p.control_search = true;
    if (escape_path) p.escape_path = *escape_path;
    // Relative finger speed: L per second, faster if needed to finish in T / 2.
    if (!p.escape_path.empty()) p.path_times = path_arrival_times(p.escape_path, L, options.seconds);
  }
  return p;
}

void FingerDriver::at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, Vec3& p1, Vec3& p2) {
  const auto& path = plan_.escape_path;
  if (path.empty()) {
    const double dt = started_ ? t - last_t_ : 0.0;
    last_t_ = t;
    bool yielding = false;
    double relief = 0.0;  // > 0: moving s toward 1 (d_far) lifts the pressed fingers out
    if (started_ && touching_) {
      // Penetration of the last commanded spheres in the object's current pose.
      // Unit vector along which finger 2 moves when s grows toward d_far:
      // +(finger 1 -> finger 2) when d_far > d_start (squeeze), the opposite
      // when the deformation closes the fingers (stretch: snake set 23's
      // control yielded deeper into the object and crushed every trial).
      const Vec3 dir = (plan_.d_far >= plan_.d_start ? 1.0 : -1.0) * (last2_ - last1_).normalized();
      const double r = setup_.finger_radius;
      double pen = 0.0;
      int f = 0;
      for (const Vec3* p : {&last1_, &last2_}) {
        Vec3 q = plan_.pivot + rotation.transpose() * (*p - position);
        if (plan_.dimension == 2) q.z() = 0.0;
        const double d = signed_distance(object_, q);
        pen = std::max(pen, r - d);
        if (r - d > kYield * r) {
          // Outward normal (object frame -> world) by central differences.
          const Vec3 n = signed_distance_gradient(object_, q, 1e-3 * r);
          relief += (r - d) * (rotation * n).dot(f == 0 ? Vec3(-dir) : dir);
        }
        ++f;
      }
      yielding = plan_.compliant && pen > kYield * r;
    }
    if (yielding) {
      // Move the deformation whichever way lifts the pressed fingers out:
      // usually opening (a pinch from outside), closing when the fingers sit
      // in pockets facing away from each other (maze set 29 in the control).
      const double sign = relief >= 0.0 ? 1.0 : -1.0;
      opening_ = std::clamp(opening_ + sign * kOpenRate * dt, -1.0, 1.0);
      ++yield_steps_;
    } else {
      clock_ += dt;
      opening_ = opening_ > 0 ? std::max(0.0, opening_ - kRelaxRate * dt) : std::min(0.0, opening_ + kRelaxRate * dt);
    }
    plan_.fingers(clock_, p1, p2, opening_);
    last1_ = p1, last2_ = p2;
    started_ = true;
    return;
  }
  if (holding_) {
    p1 = hold1_, p2 = hold2_;
    return;
  }
  // Relative positions on the path at time t (still at the start during the ramp).
  const std::array<Vec3, 2> q = point_on_path(path, plan_.path_times, t);
  // Object frame -> world: x_world = position + R (x_object - centroid0).
  const Vec3 c0 = plan_.pivot;
  p1 = position + rotation * (q[0] - c0);
  p2 = position + rotation * (q[1] - c0);
  if (plan_.dimension == 2) p1.z() = p2.z() = 0.0;
  if (t >= plan_.path_times.back()) {
    holding_ = true;
    hold1_ = p1, hold2_ = p2;
  }
}

double TrialPlan::deformation(double t) const {
  const double psi_t = psi_rate * t + psi(t);
  const double base = 0.5 * (1.0 - std::cos(psi_t));
  // After the first 0.4 s the fingers stay at least 40 % of the way from the
  // start (the tightest grasp) to the bound: rigid kinematic fingers would
  // otherwise crush an object that is slightly turned against the formation.
  if (!exceed) return base + smoothstep(t / 0.4) * 0.4 * (1.0 - base);
  // Control: open within 0.4 s, then stay between 80 and 100 % open.
  return smoothstep(t / 0.4) * (0.9 + 0.1 * std::cos(psi_t));
}

double TrialPlan::distance(double t) const { return d_start + (d_far - d_start) * deformation(t); }

void TrialPlan::fingers(double t, Vec3& p1, Vec3& p2, double opening) const {
  const double ramp = smoothstep(t / kRamp);
  const double s = deformation(t);
  // opening > 0 moves s toward 1 (d_far), opening < 0 toward 0 (d_start).
  const double o = std::clamp(opening, -1.0, 1.0);
  const double d = d_start + (d_far - d_start) * (o >= 0 ? s + o * (1.0 - s) : s * (1.0 + o));
  const Vec3 q1 = mid0 - 0.5 * d * dir0;
  const Vec3 q2 = mid0 + 0.5 * d * dir0;
  Vec3 tr(translation[0](t), translation[1](t), translation[2](t));
  Vec3 rv(rotation[0](t), rotation[1](t), rotation[2](t));
  tr *= ramp;
  rv *= ramp;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (rv.norm() > 0) R = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  p1 = pivot + tr + R * (q1 - pivot);
  p2 = pivot + tr + R * (q2 - pivot);
  if (dimension == 2) p1.z() = p2.z() = 0.0;
}

Vec3 TrialPlan::gravity_at(double t) const {
  if (gravity_rate == 0.0) return gravity;
  return Eigen::AngleAxisd(gravity_rate * t, gravity_axis) * gravity;
}

Vec3 TrialPlan::force_at(double t) const {
  const double ramp = smoothstep(t / kRamp);
  return ramp * Vec3(force[0](t), force[1](t), force[2](t)) + mass * gravity_at(t);
}

Vec3 TrialPlan::torque_at(double t) const {
  const double ramp = smoothstep(t / kRamp);
  return ramp * Vec3(torque[0](t), torque[1](t), torque[2](t));
}

void TrialMonitor::measure_penetration(const Vec3& x, const Eigen::Matrix3d& R, const std::vector<Vec3>& fingers) {
  for (const Vec3& p : fingers) {
    Vec3 q = plan->pivot + R.transpose() * (p - x);
    if (plan->dimension == 2) q.z() = 0.0;
    const double pen = setup->finger_radius - signed_distance(*object, q);
    result->max_penetration = std::max(result->max_penetration, pen);
  }
}

void TrialMonitor::fail(const std::string& why) {
  if (!result->invalid) result->failure = why;
  result->invalid = true;
}

bool TrialMonitor::after_step(double t, const Vec3& x, const Eigen::Matrix3d& rotation, const std::vector<Vec3>& fingers) {
  ++result->steps;
  result->final_position = x;
  if (!x.allFinite()) {
    fail("non-finite object position at t=" + std::to_string(t));
    return false;
  }
  if (formation) return after_formation_step(t, x, rotation, fingers);
  // One finger: a hole cage's (hole_protocol.cpp), which watches the hole itself.
  const bool pair = fingers.size() >= 2;
  const Vec3& p1 = fingers[0];
  const Vec3& p2 = pair ? fingers[1] : fingers[0];
  if (!plan->exceed && pair) {
    // The protocol itself must keep the tolerance (a check of our own trajectory).
    const double d = (p2 - p1).norm();
    const double excess = setup->bound > setup->start_distance ? d - setup->bound : setup->bound - d;
    result->max_distance_error = std::max(result->max_distance_error, excess);
    if (excess > 1e-9 * setup->circumradius) {
      fail("finger distance left the tolerance");
      return false;
    }
  }
  if (result->max_penetration > setup->finger_radius) {
    fail("penetration " + std::to_string(result->max_penetration) + " deeper than the finger radius at t=" +
         std::to_string(t));
    return false;
  }
  if ((x - 0.5 * (p1 + p2)).norm() > setup->escape_radius) {
    result->escaped = true;
    result->escape_time = t;
    return false;
  }
  return true;
}

}  // namespace caging::validation::detail
