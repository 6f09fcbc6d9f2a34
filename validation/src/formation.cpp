// The n-finger protocol's formation: the dispersion and constraint checks,
// the keyframe trajectory, the compliant driver and the exceeded control's
// escape paths (planners::find_escape). It uses the object, the dispersion
// and the constraints of the core library and the OMPL checker, never the
// caging roadmap.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "caging/support/cancellation.h"
#include "caging/planners/escape.h"
#include "formation_measure.h"
#include "internal.h"

namespace caging::validation::detail {
namespace {

constexpr int kClearanceSamples = 8;  // points checked on the way to a key

// Smallest |x_j - x_i| along the straight motion of the formation from a to b.
double min_pair_distance_along(const Vec3& ai, const Vec3& aj, const Vec3& bi, const Vec3& bj) {
  const Vec3 u = aj - ai, v = (bj - bi) - u;
  const double vv = v.squaredNorm();
  const double s = vv > 0 ? std::clamp(-u.dot(v) / vv, 0.0, 1.0) : 0.0;
  return (u + s * v).norm();
}

// Every mindist constraint holds along the straight motion a -> b.
bool mindist_along(const FormationRules& rules, const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  for (const auto& c : rules.constraints) {
    if (c.kind != FingerConstraint::Kind::kMinDist) continue;
    const auto i = static_cast<std::size_t>(c.i), j = static_cast<std::size_t>(c.j);
    if (min_pair_distance_along(a[i], a[j], b[i], b[j]) < c.distance - rules.constraint_tolerance) return false;
  }
  return true;
}

// Largest scale about the centroid that keeps the dispersion <= level, the
// maxdist limits and the formation radius (>= 1 when the shape keeps them).
double max_scale(const FormationRules& rules, const std::vector<Vec3>& shape, double level) {
  double alpha = std::numeric_limits<double>::infinity();
  const double d = rules.value(shape);
  if (d > 0) alpha = std::pow(level * (1 - 1e-9) / d, 1.0 / rules.dispersion->scaling_degree());
  for (const auto& c : rules.constraints) {
    if (c.kind != FingerConstraint::Kind::kMaxDist) continue;
    const double dij = (shape[static_cast<std::size_t>(c.i)] - shape[static_cast<std::size_t>(c.j)]).norm();
    if (dij > 0) alpha = std::min(alpha, c.distance * (1 - 1e-9) / dij);
  }
  const double rho = FormationRules::radius(shape);
  if (rho > 0) alpha = std::min(alpha, rules.formation_radius * (1 - 1e-9) / rho);
  return std::isfinite(alpha) ? alpha : 1.0;
}

// The same for a kept formation: the measure's provable scale, capped at the
// formation radius.
double kept_max_scale(const FormationRules& rules, const std::vector<Vec3>& shape, double level) {
  double alpha = rules.measure->max_scale(shape, rules.reference, level);
  const double rho = FormationRules::radius(shape);
  if (rho > 0) alpha = std::min(alpha, rules.formation_radius * (1 - 1e-9) / rho);
  return alpha;
}

// Every waypoint of a control path (0.05 L apart or closer) stays at most
// `ceiling` and keeps the floor.
bool kept_along(const FormationRules& rules, const std::vector<std::vector<Vec3>>& path, double ceiling) {
  return std::all_of(path.begin(), path.end(), [&](const std::vector<Vec3>& q) {
    const double v = rules.value(q);
    return v <= ceiling && v >= rules.floor;
  });
}

// A kept formation's floor (combined caging) holds at the key and along the
// straight way to it (the least of the parabola, exact).
bool floor_kept_along(const FormationRules& rules, const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (!std::isfinite(rules.floor)) return true;
  return rules.value(b) >= rules.floor && rules.measure->segment_min(rules.matrix(a), rules.matrix(b)) >= rules.floor;
}

}  // namespace

Eigen::MatrixXd FormationRules::matrix(const std::vector<Vec3>& p) const {
  Eigen::MatrixXd m(dimension, static_cast<Eigen::Index>(p.size()));
  for (std::size_t f = 0; f < p.size(); ++f) m.col(static_cast<Eigen::Index>(f)) = p[f].head(dimension);
  return m;
}

double FormationRules::value(const std::vector<Vec3>& p) const {
  return measure ? measure->value(matrix(p)) : dispersion->value(matrix(p));
}

double FormationRules::violation(const std::vector<Vec3>& p, std::vector<double>* each) const {
  double worst = -std::numeric_limits<double>::infinity();
  if (each) each->clear();
  if (constraints.empty()) return worst;
  const Eigen::MatrixXd m = matrix(p);
  for (const auto& c : constraints) {
    const double v = constraint_violation(c, m);
    worst = std::max(worst, v);
    if (each) each->push_back(v);
  }
  return worst;
}

Vec3 FormationRules::centroid(const std::vector<Vec3>& p) {
  if (p.size() == 2) return 0.5 * (p[0] + p[1]);  // bit for bit the two-finger midpoint
  Vec3 c = Vec3::Zero();
  for (const auto& q : p) c += q;
  return c / static_cast<double>(p.size());
}

double FormationRules::radius(const std::vector<Vec3>& p) {
  const Vec3 c = centroid(p);
  double r = 0.0;
  for (const auto& q : p) r = std::max(r, (q - c).norm());
  return r;
}

FormationPlan FormationPlan::make(std::uint64_t seed, const TrialPlan& base, const ProtocolSetup& setup,
                                  const FormationRules& rules, const Object* object,
                                  const std::vector<std::vector<Vec3>>* escape_path) {
  // An own random stream: the TrialPlan's draws (forces, gravity, rigid
  // motion) are those of a two-finger trial with the same seed.
  Rng rng(seed ^ 0xF0A3A710D5EEDull);
  FormationPlan p;
  p.base = &base;
  p.keys.push_back(setup.start);
  p.key_times.push_back(0.0);
  if (rules.measure) p.turning_axis = rules.measure->turning_axis();
  const double L = setup.circumradius;
  if (escape_path && !escape_path->empty()) {
    p.escape_path = *escape_path;
    // As the two-finger control: L per second, faster if needed to finish in T / 2.
    p.path_times = path_arrival_times(p.escape_path, L, base.seconds);
    return p;
  }
  const std::vector<Vec3>& start = setup.start;
  const Vec3 c0 = FormationRules::centroid(start);
  const double d0 = rules.value(start);
  const double level = base.exceed ? rules.far : rules.bound;
  double rho0 = FormationRules::radius(start);
  if (!(rho0 > 1e-9 * L)) rho0 = 0.1 * L;
  const int degree = rules.measure ? 2 : rules.dispersion->scaling_degree();
  const std::size_t n = start.size();
  // Keys: the first within 0.3-0.5 s (the two-finger deformation opens within
  // 0.4 s), then every 0.3-1.0 s to past the end of the trial.
  double t = rng.uniform(0.3, 0.5);
  std::vector<Vec3> y(n), key(n);
  while (true) {
    const std::vector<Vec3>& previous = p.keys.back();
    // Within: 40-100 % of the way from the start dispersion to the bound (as
    // the two-finger deformation after 0.4 s); control: 80-100 %.
    const double u = base.exceed ? rng.uniform(0.8, 1.0) : rng.uniform(0.4, 1.0);
    double target = std::min(d0 + u * (level - d0), level * (1 - 1e-9));
    // A combined cage's keys go toward either end of the interval: half of
    // them down toward the floor (stretching), the same share of the way.
    if (rules.measure && std::isfinite(rules.floor) && !base.exceed && rng.uniform() < 0.5)
      target = std::max(d0 - u * (d0 - rules.floor), rules.floor + 1e-9 * std::abs(level - rules.floor));
    // A homogeneous dispersion's key: a random deformation of the start shape
    // (up to 15 % of its radius per finger), the between fingers put back on
    // their segments, then scaled about the centroid to the target dispersion.
    auto scaled_key = [&]() {
      const double sigma = rng.uniform(0.0, 0.15) * rho0;
      for (std::size_t f = 0; f < n; ++f) {
        Vec3 g(rng.normal(), rng.normal(), setup.dimension == 3 ? rng.normal() : 0.0);
        y[f] = start[f] - c0 + sigma * g;
      }
      for (const auto& c : rules.constraints)
        if (c.kind == FingerConstraint::Kind::kBetween)
          y[static_cast<std::size_t>(c.k)] =
              (1 - c.ratio) * y[static_cast<std::size_t>(c.i)] + c.ratio * y[static_cast<std::size_t>(c.j)];
      const Vec3 cy = FormationRules::centroid(y);
      for (auto& q : y) q -= cy;
      const double dy = rules.value(y);
      if (!(dy > 0)) return false;
      double alpha = std::pow(target / dy, 1.0 / degree);
      for (const auto& c : rules.constraints) {
        if (c.kind != FingerConstraint::Kind::kMaxDist) continue;
        const double dij = (y[static_cast<std::size_t>(c.i)] - y[static_cast<std::size_t>(c.j)]).norm();
        if (dij * alpha > c.distance) alpha = c.distance * (1 - 1e-9) / dij;
      }
      for (std::size_t f = 0; f < n; ++f) {
        key[f] = c0 + alpha * y[f];
        if (setup.dimension == 2) key[f].z() = 0.0;
      }
      return true;
    };
    bool accepted = false;
    for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
      if (rules.measure) {
        if (!rules.measure->draw_key(rng, start, rules.reference, target, setup.dimension, key)) continue;
        if (!floor_kept_along(rules, previous, key)) continue;
      } else if (!scaled_key()) {
        continue;
      }
      if (FormationRules::radius(key) > rules.formation_radius * (1 - 1e-9)) continue;
      if (rules.value(key) > level) continue;
      if (rules.violation(key) > rules.constraint_tolerance) continue;
      if (!mindist_along(rules, previous, key)) continue;
      // Keep clear of the object at rest (start frame) at the key and along
      // the way to it: a key that drives a finger into the object would only
      // crush it (the compliance would hold the clock most of the trial).
      bool clear = true;
      for (int k = 1; k <= kClearanceSamples && clear; ++k) {
        const double s = static_cast<double>(k) / kClearanceSamples;
        for (std::size_t f = 0; f < n && clear; ++f)
          clear = signed_distance(*object, (1 - s) * previous[f] + s * key[f]) >= setup.clearance;
      }
      if (!clear) continue;
      accepted = true;
    }
    p.keys.push_back(accepted ? key : previous);  // no key found: hold the shape
    p.key_times.push_back(t);
    if (t > base.seconds) break;
    t += rng.uniform(0.3, 1.0);
  }
  return p;
}

void FormationPlan::shape(double t, std::vector<Vec3>& out) const {
  if (t >= key_times.back()) {
    out = keys.back();
    return;
  }
  std::size_t j = 1;
  while (key_times[j] <= t) ++j;
  const double t0 = key_times[j - 1], t1 = key_times[j];
  const double s = smoothstep((t - t0) / (t1 - t0));
  const auto& a = keys[j - 1];
  const auto& b = keys[j];
  out.resize(a.size());
  for (std::size_t f = 0; f < a.size(); ++f) out[f] = (1 - s) * a[f] + s * b[f];
}

void FormationPlan::place(double t, const std::vector<Vec3>& shape, std::vector<Vec3>& out) const {
  const TrialPlan& b = *base;
  const double ramp = smoothstep(t / kRamp);
  Vec3 tr(b.translation[0](t), b.translation[1](t), b.translation[2](t));
  Vec3 rv(b.rotation[0](t), b.rotation[1](t), b.rotation[2](t));
  tr *= ramp;
  rv *= ramp;
  if (turning_axis) rv = rv.dot(*turning_axis) * *turning_axis;  // a turn about any other axis deforms it
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  if (rv.norm() > 0) R = Eigen::AngleAxisd(rv.norm(), rv.normalized()).toRotationMatrix();
  out.resize(shape.size());
  for (std::size_t f = 0; f < shape.size(); ++f) {
    out[f] = b.pivot + tr + R * (shape[f] - b.pivot);
    if (b.dimension == 2) out[f].z() = 0.0;
  }
}

void FormationDriver::yielded(double opening, const std::vector<Vec3>& shape, std::vector<Vec3>& out) const {
  out = shape;
  if (opening == 0.0) return;
  if (opening > 0) {
    // Open: scale about the centroid, at most to the level, the maxdist
    // limits and the formation radius.
    const double level = plan_.base->exceed ? rules_.far : rules_.bound;
    const double most = rules_.measure ? kept_max_scale(rules_, shape, level) : max_scale(rules_, shape, level);
    const double alpha = 1.0 + opening * (std::max(1.0, most) - 1.0);
    const Vec3 c = FormationRules::centroid(shape);
    for (std::size_t f = 0; f < shape.size(); ++f) out[f] = c + alpha * (shape[f] - c);
  } else {
    // Close: blend toward the start formation (the tightest grasp); a convex
    // combination of two allowed shapes with the same centroid.
    const double w = -opening;
    for (std::size_t f = 0; f < shape.size(); ++f) out[f] = (1 - w) * shape[f] + w * setup_.start[f];
  }
  if (plan_.base->dimension == 2)
    for (auto& q : out) q.z() = 0.0;
  // A yield that would break a constraint (mindist) or a kept formation's
  // floor (closing toward the start can dip below it) is not commanded.
  if (rules_.violation(out) > rules_.constraint_tolerance) out = shape;
  if (std::isfinite(rules_.floor) && rules_.value(out) < rules_.floor) out = shape;
}

void FormationDriver::at(double t, const Vec3& position, const Eigen::Matrix3d& rotation, std::vector<Vec3>& fingers) {
  const TrialPlan& base = *plan_.base;
  const auto& path = plan_.escape_path;
  if (!path.empty()) {
    if (holding_) {
      fingers = hold_;
      return;
    }
    const std::vector<Vec3> q = point_on_path(path, plan_.path_times, t);
    // Object frame -> world: x_world = position + R (x_object - centroid0).
    fingers.resize(q.size());
    for (std::size_t f = 0; f < q.size(); ++f) {
      fingers[f] = position + rotation * (q[f] - base.pivot);
      if (base.dimension == 2) fingers[f].z() = 0.0;
    }
    if (t >= plan_.path_times.back()) {
      holding_ = true;
      hold_ = fingers;
    }
    return;
  }
  const double dt = started_ ? t - last_t_ : 0.0;
  last_t_ = t;
  bool yielding = false;
  if (started_ && touching_) {
    // Penetration of the last commanded spheres in the object's current pose;
    // relief > 0: opening (moving the pressed fingers away from the
    // formation's centroid) lifts them out.
    const double r = setup_.finger_radius;
    const Vec3 c = FormationRules::centroid(last_);
    double pen = 0.0, relief = 0.0;
    for (const Vec3& p : last_) {
      Vec3 q = base.pivot + rotation.transpose() * (p - position);
      if (base.dimension == 2) q.z() = 0.0;
      const double d = signed_distance(object_, q);
      pen = std::max(pen, r - d);
      if (r - d > kYield * r) {
        const Vec3 n = signed_distance_gradient(object_, q, 1e-3 * r);
        const Vec3 out = p - c;
        if (out.norm() > 0) relief += (r - d) * (rotation * n).dot(out.normalized());
      }
    }
    yielding = base.compliant && pen > kYield * r;
    if (yielding) {
      opening_ = std::clamp(opening_ + (relief >= 0.0 ? 1.0 : -1.0) * kOpenRate * dt, -1.0, 1.0);
      ++yield_steps_;
    }
  }
  if (!yielding) {
    clock_ += dt;
    opening_ = opening_ > 0 ? std::max(0.0, opening_ - kRelaxRate * dt) : std::min(0.0, opening_ + kRelaxRate * dt);
  }
  plan_.shape(clock_, shape_);
  yielded(opening_, shape_, work_);
  plan_.place(clock_, work_, fingers);
  last_ = fingers;
  started_ = true;
}

bool TrialMonitor::after_formation_step(double t, const Vec3& x, const Eigen::Matrix3d& rotation,
                                        const std::vector<Vec3>& fingers) {
  const FormationRules& F = *formation;
  // The value checked and recorded. A kept formation's measure is followed
  // from the last step's rotation (FormationMeasure::value_near: an upper
  // bound, a thirtieth of the cost of the exact delta_1 / delta_inf), with
  // the exact (global) value every kExactEvery steps and before any verdict
  // against the bound. Recorded values are never below the exact ones.
  constexpr int kExactEvery = 32;
  double value = 0.0;
  if (F.measure) {
    // A formation turning about one axis: in the object's frame (up to a translation, which no measure sees).
    Eigen::MatrixXd m = F.matrix(fingers);
    if (F.measure->turning_axis()) m = rotation.transpose().topLeftCorner(m.rows(), m.rows()) * m;
    bool exact = !rotation_hint || ++steps_since_exact >= kExactEvery;
    if (!exact) {
      value = F.measure->value_near(m, *rotation_hint);
      exact = !plan->exceed && (value - F.bound > F.tolerance || value < F.floor - F.tolerance);
    }
    if (exact) {
      Eigen::Vector2d r = Eigen::Vector2d::UnitX();
      value = F.measure->value_and_rotation(m, &r);
      rotation_hint = r;
      steps_since_exact = 0;
    }
  } else {
    value = F.value(fingers);
  }
  result->max_dispersion = std::max(result->max_dispersion, value);
  result->min_dispersion = std::min(result->min_dispersion, value);
  std::vector<double> each;
  F.violation(fingers, &each);
  auto& worst = result->max_constraint_violation;
  if (worst.empty()) worst = each;
  for (std::size_t i = 0; i < each.size(); ++i) worst[i] = std::max(worst[i], each[i]);
  if (FormationRules::radius(fingers) > F.formation_radius * (1 + 1e-9)) {
    fail("the formation left its radius " + std::to_string(F.formation_radius) + " at t=" + std::to_string(t));
    return false;
  }
  if (!plan->exceed) {
    // The protocol itself must keep the tolerance and the constraints (a
    // check of our own trajectory and yields).
    const double excess = value - F.bound;
    result->max_distance_error = std::max(result->max_distance_error, excess);
    if (excess > F.tolerance) {
      fail("dispersion " + std::to_string(value) + " left the tolerance " + std::to_string(F.bound) +
           " at t=" + std::to_string(t));
      return false;
    }
    if (value < F.floor - F.tolerance) {
      fail("dispersion " + std::to_string(value) + " left the tolerance below " + std::to_string(F.floor) +
           " at t=" + std::to_string(t));
      return false;
    }
    for (std::size_t i = 0; i < each.size(); ++i)
      if (each[i] > F.constraint_tolerance) {
        fail("constraint " + to_string(F.constraints[i]) + " violated by " + std::to_string(each[i]) +
             " at t=" + std::to_string(t));
        return false;
      }
  }
  if (result->max_penetration > setup->finger_radius) {
    fail("penetration " + std::to_string(result->max_penetration) + " deeper than the finger radius at t=" +
         std::to_string(t));
    return false;
  }
  if ((x - FormationRules::centroid(fingers)).norm() > setup->escape_radius) {
    result->escaped = true;
    result->escape_time = t;
    return false;
  }
  return true;
}

std::vector<std::vector<std::vector<Vec3>>> search_formation_escapes(const Object& object, const ProtocolSetup& setup,
                                                                     const FormationRules& rules,
                                                                     std::uint64_t seed, int count) {
  std::vector<std::vector<std::vector<Vec3>>> paths;
  std::vector<planners::MaxDistance> maxd;
  std::vector<planners::MinDistance> mind;
  for (const auto& c : rules.constraints) {
    if (c.kind == FingerConstraint::Kind::kBetween) return paths;  // not expressible in the OMPL problem
    if (c.kind == FingerConstraint::Kind::kMaxDist) maxd.push_back({c.i, c.j, c.distance});
    if (c.kind == FingerConstraint::Kind::kMinDist) mind.push_back({c.i, c.j, c.distance});
  }
  const int w = setup.dimension;
  const planners::EscapeProblem problem =
      rules.measure ? planners::EscapeProblem(object, rules.fingers, rules.measure->checker(rules.floor),
                                              planners::LevelMode::kSqueeze,
                                              rules.measure->workspace(setup.circumradius))
                    : planners::EscapeProblem(object, rules.fingers, planners::library_dispersion(rules.dispersion),
                                              planners::LevelMode::kSqueeze, {}, maxd, mind);
  planners::Placement start;
  for (const auto& p : setup.start) start.push_back(p.head(w));
  const double L = setup.circumradius;
  // A kept formation's path pushed out to the start clearance can rise above
  // the level (a pinch grazing a corner opens by up to 2.2 r): it is kept if
  // it stays below rules.far_ceiling (the caller then raises the level to
  // it), else, as a path that dips below the floor, dropped, and the search
  // goes on 15 % of the way lower (toward the lower end a), with more
  // attempts, the budget doubling after each `count` of them (the maze's
  // corridors: 20000 iterations found no path for 7 of its 25 combined sets).
  double level = rules.far;
  const double lower_end = !rules.measure ? 0.0 : std::isfinite(rules.floor) ? rules.floor : rules.measure->least();
  const int attempts = rules.measure ? 4 * count : 2 * count;
  for (int attempt = 0; attempt < attempts && static_cast<int>(paths.size()) < count; ++attempt) {
    planners::EscapeOptions eo;
    eo.planner = "RRTConnect";
    // The iteration budget binds long before the time limit, so a seed
    // determines the path whatever the machine load.
    eo.time_limit = 1e6;
    eo.max_iterations = 20000ull << (rules.measure ? attempt / count : 0);
    eo.seed = static_cast<std::uint32_t>(trial_seed(seed ^ 0x0E5CA9E5ull, attempt) >> 32);
    planners::EscapeResult found;
    try {
      found = planners::find_escape(problem, start, level, eo);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception&) {
      return paths;  // the start is not a valid OMPL start: the random control is used
    }
    throw_if_cancelled();
    if (found.status != planners::EscapeStatus::kEscaped || found.path.size() < 2) continue;
    // Densify (no finger moves more than 0.05 L between waypoints), then push
    // every finger out to the start clearance: the OMPL path is for point
    // fingers and may graze the object.
    std::vector<std::vector<Vec3>> path;
    auto lift = [&](const planners::Placement& x) {
      std::vector<Vec3> q(x.size(), Vec3::Zero());
      for (std::size_t f = 0; f < x.size(); ++f) q[f].head(w) = x[f];
      return q;
    };
    for (std::size_t i = 0; i + 1 < found.path.size(); ++i) {
      const auto a = lift(found.path[i]), b = lift(found.path[i + 1]);
      double move = 0.0;
      for (std::size_t f = 0; f < a.size(); ++f) move = std::max(move, (b[f] - a[f]).norm());
      const int pieces = std::max(1, static_cast<int>(std::ceil(move / (0.05 * L))));
      for (int k = 0; k < pieces; ++k) {
        const double s = static_cast<double>(k) / pieces;
        std::vector<Vec3> q(a.size());
        for (std::size_t f = 0; f < a.size(); ++f) q[f] = a[f] + s * (b[f] - a[f]);
        path.push_back(std::move(q));
      }
    }
    path.push_back(lift(found.path.back()));
    path.front() = setup.start;
    auto lifted = [&](std::vector<Vec3> q) {
      for (auto& x : q) {
        try {
          x = push_out(object, x, setup.clearance, 1e-6 * L);
        } catch (const std::invalid_argument&) {
          // keep the point (the path's point fingers are outside the object)
        }
      }
      return q;
    };
    for (std::size_t i = 1; i < path.size(); ++i) path[i] = lifted(path[i]);
    // A chord between pushed-out waypoints may still cut a corner: split it
    // at its pushed-out midpoint until every midpoint clears r.
    std::vector<std::vector<Vec3>> refined{path.front()};
    auto clear = [&](const std::vector<Vec3>& q) {
      return std::all_of(q.begin(), q.end(),
                         [&](const Vec3& x) { return signed_distance(object, x) >= setup.finger_radius; });
    };
    auto refine = [&](auto&& self, const std::vector<Vec3>& a, const std::vector<Vec3>& b, int depth) -> void {
      std::vector<Vec3> mid(a.size());
      for (std::size_t f = 0; f < a.size(); ++f) mid[f] = 0.5 * (a[f] + b[f]);
      if (depth < 8 && !clear(mid)) {
        const auto m = lifted(mid);
        self(self, a, m, depth + 1);
        self(self, m, b, depth + 1);
        return;
      }
      refined.push_back(b);
    };
    for (std::size_t i = 1; i < path.size(); ++i) refine(refine, path[i - 1], path[i], 0);
    if (rules.measure && !kept_along(rules, refined, rules.far_ceiling)) {
      level = lower_end + 0.85 * (level - lower_end);
      continue;
    }
    paths.push_back(std::move(refined));
  }
  return paths;
}

}  // namespace caging::validation::detail
