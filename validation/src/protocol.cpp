#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <memory>
#include <stdexcept>
#include <string>

#include "caging/support/cancellation.h"
#include "caging/support/error.h"
#include "formation_measure.h"
#include "internal.h"

namespace caging::validation {

const char* to_string(Engine engine) { return engine == Engine::kMuJoCo ? "mujoco" : "bullet"; }
const char* to_string(Mode mode) { return mode == Mode::kSqueeze ? "squeeze" : "stretch"; }

std::uint64_t trial_seed(std::uint64_t seed, int trial) {
  detail::Rng rng(seed * 0x2545F4914F6CDD1Dull + static_cast<std::uint64_t>(trial) * 0x9E3779B97F4A7C15ull);
  rng.next();
  return rng.next();
}

namespace {

// What both protocols need of the claim's critical value and the options.
// A combined cage's critical value may be zero or negative (a quadratic
// dispersion's least value is below 0), so `positive` is asked for separately.
void check_run_numbers(double critical_value, const ProtocolOptions& options, bool positive = true) {
  if ((positive && !(critical_value > 0)) || !std::isfinite(critical_value))
    throw std::invalid_argument(std::string("validation: the critical value must be ") +
                                (positive ? "positive and " : "") + "finite");
  if (!(options.margin >= 0 && options.margin < 1)) throw std::invalid_argument("validation: margin must be in [0, 1)");
  if (options.trials < 0) throw std::invalid_argument("validation: trials must be >= 0");
  if (!(options.seconds > 0) || !std::isfinite(options.seconds) || !(options.timestep > 0) ||
      options.timestep > options.seconds)
    throw std::invalid_argument("validation: seconds and timestep must be positive and finite");
  if (!(options.exceed_factor > 1)) throw std::invalid_argument("validation: exceed factor must be > 1");
}

// A combined set's representative has its least dispersion, often the
// lower end itself: the start is lifted to `lift_to` (a quarter into the
// band) by a straight move of the pushed-out grasp that keeps the dispersion
// in [lower, c) (the same set) and every finger clear of the object by 1.1 r
// (sampled): scaling about its centroid or one of its fingers (translation
// invariance: the dispersion less its least value scales by the square),
// else along up to 64 random directions (the quadratic's crossing of the
// target from three values; for fingers pressed into corners along their
// line). Unchanged when no move is found (the radius rule then says why).
void lift_start_into_band(const Object& object, const detail::FormationRules& rules, double lower, double lift_to,
                          double r, std::vector<Vec3>& start) {
  const double v = rules.value(start), least = rules.measure->least();
  if (v >= lift_to || !(v > least)) return;
  auto try_move = [&](const std::vector<Vec3>& to) {
    if (rules.measure->segment_min(rules.matrix(start), rules.matrix(to)) < lower) return false;
    for (std::size_t f = 0; f < start.size(); ++f)
      for (int k = 1; k <= 32; ++k)
        if (signed_distance(object, start[f] + (k / 32.0) * (to[f] - start[f])) < 1.1 * r) return false;
    start = to;
    return true;
  };
  const double alpha = std::sqrt((lift_to - least) / (v - least));
  std::vector<Vec3> pivots{detail::FormationRules::centroid(start)};
  pivots.insert(pivots.end(), start.begin(), start.end());
  std::vector<Vec3> to(start.size());
  for (const Vec3& pivot : pivots) {
    for (std::size_t f = 0; f < start.size(); ++f) to[f] = pivot + alpha * (start[f] - pivot);
    if (try_move(to)) return;
  }
  const double step = 0.1 * detail::FormationRules::radius(start) + 1e-3 * r;
  detail::Rng rng(0x11F7B4DDull);
  for (int attempt = 0; attempt < 64; ++attempt) {
    std::vector<Vec3> u(start.size(), Vec3::Zero());
    for (auto& d : u) d.head<2>() = step * Eigen::Vector2d(rng.normal(), rng.normal());
    auto at = [&](double t) {
      for (std::size_t f = 0; f < start.size(); ++f) to[f] = start[f] + t * u[f];
      return rules.value(to);
    };
    // value(t) = v + b t + q t^2 from t = 0, 1/2, 1.
    const double f1 = at(1.0), fm = at(0.5);
    const double q = 2.0 * (v + f1 - 2.0 * fm), b = 4.0 * fm - 3.0 * v - f1;
    const double disc = b * b + 4.0 * q * (lift_to - v);
    if (!(q > 0) || !(disc >= 0)) continue;
    (void)at((-b + std::sqrt(disc)) / (2.0 * q));
    if (try_move(to)) return;
  }
}

}  // namespace

struct Validation::Impl {
  Object object;
  RigidBodyModel body;
  ProtocolSetup setup;
  ProtocolOptions options;
  std::string mjcf;
  std::unique_ptr<detail::MujocoRunner> mujoco;  // built on first use
  std::unique_ptr<detail::BulletRunner> bullet;
  std::map<std::uint64_t, detail::TrialPlan> plans;  // per seed (both engines run the same plan)
  // Exceeded control: escape paths searched once per validation (from the
  // base seed); a trial follows path (seed mod count).
  bool control_searched = false;
  std::vector<std::vector<std::array<Vec3, 2>>> control_paths;

  const detail::TrialPlan& plan(std::uint64_t seed) {
    auto it = plans.find(seed);
    if (it != plans.end()) return it->second;
    const std::vector<std::array<Vec3, 2>>* path = nullptr;
    if (options.exceed && options.control_search) {
      search_control_paths();
      if (!control_paths.empty()) path = &control_paths[seed % control_paths.size()];
    }
    return plans.emplace(seed, detail::TrialPlan::make(seed, setup, options, body, path)).first->second;
  }

  void search_control_paths() {
    if (control_searched) return;
    control_searched = true;
    // Squeeze: distance in [2.2 r, D]; stretch: in [D, start] (D = far_distance).
    // The direction of the deformation, not the side of the bound: the
    // control's start may lie beyond the bound (0.02 L fingers on a thin
    // cage), and taking it for a stretch searched distances in [D, start]
    // with D > start, an empty range (snake sets 10-11 never escaped).
    const bool squeeze = setup.far_distance > setup.start_distance;
    const double dmin = squeeze ? 2.2 * setup.finger_radius : setup.far_distance;
    const double dmax = squeeze ? setup.far_distance : setup.start_distance;
    for (int attempt = 0; attempt < kControlAttempts && static_cast<int>(control_paths.size()) < kControlPaths;
         ++attempt) {
      detail::Rng rng(trial_seed(options.seed ^ 0x5EA4C4A5E5ull, attempt));
      auto path = detail::search_escape_path(object, setup, body.centroid, dmin, dmax, rng, kControlIterations);
      throw_if_cancelled();
      if (path.empty()) continue;
      control_paths.push_back(std::move(path));
    }
  }
  // n fingers (uses_formation_protocol): the rules, the per-seed formation
  // plans (on top of the TrialPlan of the same seed) and the control's paths.
  bool formation = false;
  detail::FormationRules rules;
  std::map<std::uint64_t, detail::FormationPlan> formation_plans;
  std::vector<std::vector<std::vector<Vec3>>> formation_paths;

  const detail::FormationPlan& formation_plan(std::uint64_t seed) {
    auto it = formation_plans.find(seed);
    if (it != formation_plans.end()) return it->second;
    const detail::TrialPlan& base = plan(seed);
    const std::vector<std::vector<Vec3>>* path =
        formation_paths.empty() ? nullptr : &formation_paths[seed % formation_paths.size()];
    return formation_plans.emplace(seed, detail::FormationPlan::make(seed, base, setup, rules, &object, path)).first->second;
  }
  void setup_formation(const CageSpec& cage);

  static constexpr int kControlPaths = 3;          // distinct paths the trials cycle through
  static constexpr int kControlAttempts = 6;       // searches at most
  static constexpr int kControlIterations = 60000; // RRT iterations per search
};

Validation::Validation(const Object& object, const CageSpec& cage, const ProtocolOptions& options)
    : impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  auto& S = impl_->setup;
  impl_->options = options;
  impl_->object = object;
  const int dim = object.dimension;
  if (dim != 2 && dim != 3) throw std::invalid_argument("validation: dimension must be 2 or 3");
  if (uses_formation_protocol(cage)) {
    impl_->setup_formation(cage);
    guard.release();
    return;
  }
  if (cage.placement.size() != 2) throw std::invalid_argument("validation: exactly two fingers are supported");
  check_run_numbers(cage.critical_value, options);
  for (const auto& p : cage.placement)
    if (p.size() != dim) throw std::invalid_argument("validation: a finger has the wrong number of coordinates");
  impl_->body = make_rigid_body(object);
  const auto& B = impl_->body;
  S.dimension = dim;
  S.circumradius = B.circumradius;
  double margin = options.margin;
  {
    // Default radius: 0.02 L, but at most a quarter of the slack between the
    // placement's distance and the bound split over the two fingers (each is
    // pushed out by 1.1 r), so the start stays well inside the tolerance.
    const double d_place = (cage.placement.size() == 2 && cage.placement[0].size() == cage.placement[1].size())
                               ? (cage.placement[1] - cage.placement[0]).norm()
                               : 0.0;
    const bool squeeze = cage.mode == Mode::kSqueeze;
    const double c = cage.critical_value;
    // The cage's quality: how far the placement is inside the critical value.
    const double quality = squeeze ? c - d_place : d_place - c;
    S.quality = quality;
    if (options.adapt_margin && quality > 0 && options.finger_radius <= 0 && margin * c > 0.5 * quality) {
      // A thin cage (phone sets 1, 2: quality 0.12 % of c): the margin would
      // put the bound beyond the placement. Validate the tighter tolerance
      // c (1 -/+ m') with m' = quality / (2 c), half the band (a stricter
      // test: closer to the critical value).
      margin = 0.5 * quality / c;
      S.margin_reduced = true;
    }
    const double bound = squeeze ? c * (1 - margin) : c * (1 + margin);
    const double slack = squeeze ? bound - d_place : d_place - bound;
    S.finger_radius = options.finger_radius > 0 ? options.finger_radius
                                                : std::min(0.02 * B.circumradius, std::max(slack, 0.0) / 4.4);
    if (!(S.finger_radius > 0))
      throw std::invalid_argument("validation: the placement's distance " + std::to_string(d_place) +
                                  " is not inside the tolerance bound " + std::to_string(bound));
    if (options.finger_radius <= 0 && S.finger_radius < kMinFingerRadius * B.circumradius) {
      const double r_min = kMinFingerRadius * B.circumradius;
      char why[400];
      std::snprintf(why, sizeof why,
                    "untestable with a real finger: quality %.6g (%.3g %% of the critical value %.6g) leaves room "
                    "for sphere fingers of radius at most %.3g (%.2g L) inside the tolerance c(1%s%.3g); the "
                    "engines resolve contacts only down to %.3g (%.3g L)",
                    quality, 100.0 * quality / c, c, S.finger_radius, S.finger_radius / B.circumradius,
                    squeeze ? "-" : "+", margin, r_min, kMinFingerRadius);
      throw UntestableCage(why);
    }
  }
  S.margin = margin;
  S.pieces = static_cast<int>(B.pieces.size());
  // The two finger centres pushed out of the object to a clearance 1.1 r.
  auto place = [&](double r) {
    std::vector<Vec3> start;
    for (std::size_t f = 0; f < 2; ++f) {
      const auto& p = cage.placement[f];
      if (!p.allFinite()) throw std::invalid_argument("validation: finger " + std::to_string(f + 1) + " is not finite");
      const Vec3 q(p[0], p[1], dim == 3 ? p[2] : 0.0);
      try {
        start.push_back(push_out(object, q, 1.1 * r, 1e-6 * B.circumradius));
      } catch (const NoRoomToPushOut& e) {
        // A finger in a slit narrower than the sphere (between two collision
        // hulls): this radius cannot be set up there, the cage is not bad input.
        throw UntestableCage("untestable with fingers of radius " + std::to_string(r) + ": finger " +
                             std::to_string(f + 1) + " sits where " + e.what() + " (a slit narrower than the finger)");
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("validation: finger " + std::to_string(f + 1) + ": " + e.what());
      }
    }
    return start;
  };
  const double c = cage.critical_value, m = margin;
  const bool squeeze = cage.mode == Mode::kSqueeze;
  S.bound = squeeze ? c * (1 - m) : c * (1 + m);
  auto far_for = [&](double r) {
    if (!options.exceed) return S.bound;
    if (squeeze) return std::max(c * (1 + m), c * options.exceed_factor);
    return std::max(std::min(c * (1 - m), c / options.exceed_factor), 2.2 * r);  // the spheres must not overlap
  };
  // With the automatic radius, a finger that cannot be pushed out tries the smaller radii below.
  std::optional<UntestableCage> unplaced;
  auto place_or_note = [&](double r) {
    try {
      S.start = place(r);
      unplaced.reset();
    } catch (const UntestableCage& e) {
      if (options.finger_radius > 0) throw;
      unplaced = e;
    }
  };
  place_or_note(S.finger_radius);
  S.far_distance = far_for(S.finger_radius);
  // Pushing the fingers out of the object can move them apart far more than
  // 1.1 r each (a finger deep in a narrow pocket goes out sideways; a real
  // contour's cage at 2.60 started at 3.71, beyond the bound 3.09): with the
  // automatic radius, halve it until the start is on the tolerance's side,
  // down to the smallest radius the engines resolve.
  auto start_inside = [&](const std::vector<Vec3>& start, double far) {
    const double d = (start[1] - start[0]).norm();
    const double limit = options.exceed ? far : S.bound;
    return squeeze ? d < limit : d > limit;
  };
  while (options.finger_radius <= 0 && (unplaced || !start_inside(S.start, S.far_distance)) &&
         0.5 * S.finger_radius >= kMinFingerRadius * B.circumradius) {
    S.finger_radius *= 0.5;
    place_or_note(S.finger_radius);
    S.far_distance = far_for(S.finger_radius);
  }
  if (unplaced) throw *unplaced;
  if (options.exceed && options.finger_radius <= 0 && S.finger_radius < 0.02 * B.circumradius) {
    // The control need not start inside the tolerance, so a cage whose slack
    // limits the radius (thin cages, and cages whose placement lies close to
    // the bound) gets fingers of the default radius 0.02 L there when the
    // pushed-out start is still on the near side of the exceeded distance: a
    // small finger held still is tunnelled through by the object falling onto
    // it (penetration > r at ~20 units/s), which voids the trial (maze set 29
    // at r = 0.0075; gun set 22 at 0.0032 L: 2 of 10 MuJoCo trials).
    try {
      const double r = 0.02 * B.circumradius;
      auto start = place(r);
      const double d = (start[1] - start[0]).norm(), far = far_for(r);
      if (squeeze ? d < far : d > far) {
        S.finger_radius = r;
        S.start = std::move(start);
        S.far_distance = far;
      }
    } catch (const std::invalid_argument&) {
      // keep the radius of the tolerance run
    }
  }
  S.bullet_margin = 0.05 * S.finger_radius;
  S.timestep = options.timestep * std::min(1.0, S.finger_radius / (kSmallFingerRadius * B.circumradius));
  S.clearance = 1.1 * S.finger_radius;
  S.start_distance = (S.start[1] - S.start[0]).norm();
  // A start on the wrong side cannot test this cage (with this radius): the
  // cage is reported untestable with the reason, the campaign goes on.
  auto fmt = [](double v) { return std::to_string(v); };
  const std::string radius_text = "with fingers of radius " + fmt(S.finger_radius) +
                                  (options.finger_radius > 0 ? " (--finger-radius)" : " (the smallest tried)");
  if (!options.exceed && squeeze && !(S.start_distance < S.bound))
    throw UntestableCage(radius_text + " the pushed-out start distance " + fmt(S.start_distance) +
                         " is not below the bound " + fmt(S.bound) + " = critical x (1 - margin)");
  if (!options.exceed && !squeeze && !(S.start_distance > S.bound))
    throw UntestableCage(radius_text + " the pushed-out start distance " + fmt(S.start_distance) +
                         " is not above the bound " + fmt(S.bound) + " = critical x (1 + margin)");
  if (options.exceed && (squeeze ? !(S.start_distance < S.far_distance) : !(S.start_distance > S.far_distance)))
    throw UntestableCage(radius_text + " the pushed-out start distance " + fmt(S.start_distance) +
                         " is beyond the exceeded distance " + fmt(S.far_distance));
  // Escape certificate: if the centroid is farther than L + d_max / 2 + r from
  // the fingers' midpoint (d_max the largest finger distance of the
  // trajectory), the object's circumscribed ball can translate straight away
  // from the midpoint without touching either sphere, so it is not enclosed.
  S.escape_radius = B.circumradius + 0.5 * std::max(S.start_distance, S.far_distance) + S.finger_radius;
  S.gravity = options.gravity * B.circumradius;
  impl_->mjcf = detail::make_mjcf(B, S, S.timestep);
  guard.release();
}

Validation::~Validation() { delete impl_; }

const ProtocolSetup& Validation::setup() const { return impl_->setup; }
const RigidBodyModel& Validation::body() const { return impl_->body; }
const ProtocolOptions& Validation::options() const { return impl_->options; }
std::string Validation::mjcf() const { return impl_->mjcf; }

TrialResult Validation::run_trial(Engine engine, int trial) const {
  return run_trial_with_seed(engine, trial_seed(impl_->options.seed, trial), trial);
}

TrialResult Validation::run_trial_with_seed(Engine engine, std::uint64_t seed, int trial) const {
  TrialResult r;
  r.trial = trial;
  r.seed = seed;
  const detail::TrialPlan& plan = impl_->plan(seed);
  r.control_path = !plan.escape_path.empty();
  if (impl_->formation) {
    const detail::FormationPlan& fp = impl_->formation_plan(seed);
    r.control_path = !fp.escape_path.empty();
    detail::FormationDriver driver(fp, impl_->rules, impl_->object, impl_->setup);
    if (engine == Engine::kMuJoCo) {
      if (!impl_->mujoco) impl_->mujoco = std::make_unique<detail::MujocoRunner>(impl_->mjcf, impl_->setup.dimension, impl_->setup.turning_axis);
      impl_->mujoco->run(plan, impl_->setup, impl_->object, r, {}, &driver, &impl_->rules);
    } else {
      if (!impl_->bullet) impl_->bullet = std::make_unique<detail::BulletRunner>(impl_->body, impl_->setup);
      impl_->bullet->run(plan, impl_->setup, impl_->object, r, &driver, &impl_->rules);
    }
    return r;
  }
  if (engine == Engine::kMuJoCo) {
    if (!impl_->mujoco) impl_->mujoco = std::make_unique<detail::MujocoRunner>(impl_->mjcf, impl_->setup.dimension, impl_->setup.turning_axis);
    impl_->mujoco->run(plan, impl_->setup, impl_->object, r);
  } else {
    if (!impl_->bullet) impl_->bullet = std::make_unique<detail::BulletRunner>(impl_->body, impl_->setup);
    impl_->bullet->run(plan, impl_->setup, impl_->object, r);
  }
  return r;
}

TrialResult Validation::record_trial(int trial, double interval, std::vector<TrialFrame>& frames) const {
  if (!(interval > 0)) throw std::invalid_argument("validation: the frame interval must be positive");
  TrialResult r;
  r.trial = trial;
  r.seed = trial_seed(impl_->options.seed, trial);
  const detail::TrialPlan& plan = impl_->plan(r.seed);
  r.control_path = !plan.escape_path.empty();
  if (!impl_->mujoco) impl_->mujoco = std::make_unique<detail::MujocoRunner>(impl_->mjcf, impl_->setup.dimension, impl_->setup.turning_axis);
  frames.clear();
  TrialFrame last;
  double next = 0.0;
  const auto observer = [&](const TrialFrame& f) {
    last = f;
    if (f.time + 1e-9 >= next) {
      frames.push_back(f);
      next += interval;
    }
  };
  if (impl_->formation) {
    const detail::FormationPlan& fp = impl_->formation_plan(r.seed);
    r.control_path = !fp.escape_path.empty();
    detail::FormationDriver driver(fp, impl_->rules, impl_->object, impl_->setup);
    impl_->mujoco->run(plan, impl_->setup, impl_->object, r, observer, &driver, &impl_->rules);
  } else {
    impl_->mujoco->run(plan, impl_->setup, impl_->object, r, observer);
  }
  if (frames.empty() || frames.back().time != last.time) frames.push_back(last);
  return r;
}

EngineResult Validation::run(Engine engine) const {
  // Build the engine's model outside the timed loop.
  if (engine == Engine::kMuJoCo && !impl_->mujoco)
    impl_->mujoco = std::make_unique<detail::MujocoRunner>(impl_->mjcf, impl_->setup.dimension, impl_->setup.turning_axis);
  if (engine == Engine::kBullet && !impl_->bullet)
    impl_->bullet = std::make_unique<detail::BulletRunner>(impl_->body, impl_->setup);
  // The control's path search is setup, outside the timed trials.
  if (impl_->options.exceed && impl_->options.control_search) impl_->search_control_paths();
  return detail::run_trials(engine, impl_->options.trials, [&](int i) { return run_trial(engine, i); });
}

namespace detail {

EngineResult run_trials(Engine engine, int trials, const std::function<TrialResult(int)>& trial) {
  EngineResult out;
  out.engine = engine;
  const auto t0 = std::chrono::steady_clock::now();
  long steps = 0, contacts = 0, contact_steps = 0, yield_steps = 0;
  for (int i = 0; i < trials; ++i) {
    TrialResult r = trial(i);
    throw_if_cancelled();  // the trial may have stopped early: it counts for nothing
    ++out.trials;
    if (r.invalid) {
      ++out.invalid;
    } else {
      if (r.escaped) ++out.escapes;
      out.max_penetration = std::max(out.max_penetration, r.max_penetration);
      out.engine_max_depth = std::max(out.engine_max_depth, r.engine_max_depth);
    }
    steps += r.steps;
    contacts += r.contacts;
    contact_steps += r.contact_steps;
    yield_steps += r.yield_steps;
    out.per_trial.push_back(std::move(r));
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.trials_per_second = out.seconds > 0 ? out.trials / out.seconds : 0.0;
  out.contacts_per_step = steps ? static_cast<double>(contacts) / static_cast<double>(steps) : 0.0;
  out.contact_fraction = steps ? static_cast<double>(contact_steps) / static_cast<double>(steps) : 0.0;
  out.yield_fraction = steps ? static_cast<double>(yield_steps) / static_cast<double>(steps) : 0.0;
  return out;
}

}  // namespace detail

double Validation::contact_friction(Engine engine) const {
  const Vec3 p = impl_->body.centroid + impl_->body.pieces.at(0).vertices.at(0);
  if (engine == Engine::kMuJoCo) {
    if (!impl_->mujoco) impl_->mujoco = std::make_unique<detail::MujocoRunner>(impl_->mjcf, impl_->setup.dimension, impl_->setup.turning_axis);
    return impl_->mujoco->contact_friction(p);
  }
  if (!impl_->bullet) impl_->bullet = std::make_unique<detail::BulletRunner>(impl_->body, impl_->setup);
  return impl_->bullet->contact_friction(p);
}

bool Validation::control_path_found() const {
  if (impl_->options.exceed && impl_->options.control_search) impl_->search_control_paths();
  return !impl_->control_paths.empty();
}

int Validation::add_control_paths(const std::vector<std::vector<std::vector<Eigen::VectorXd>>>& paths) {
  auto& I = *impl_;
  const auto& S = I.setup;
  if (!I.options.exceed || !I.options.control_search) return 0;
  I.search_control_paths();  // the own paths come first
  const double clearance = S.clearance;
  const bool squeeze = S.far_distance > S.start_distance;
  auto distance_ok = [&](const Vec3& a0, const Vec3& b0, const Vec3& a1, const Vec3& b1) {
    // Squeeze: the distance is convex along a straight move (ends suffice).
    return squeeze ? (a1 - b1).norm() <= S.far_distance && (a0 - b0).norm() <= S.far_distance
                   : detail::min_distance_along(a0, b0, a1, b1) >= S.far_distance;
  };
  auto out = [&](const Vec3& q) { return push_out(I.object, q, clearance, 1e-6 * S.circumradius); };
  // Appends the move (a0,b0) -> (a1,b1) to path, split where it grazes the object.
  std::function<bool(std::vector<std::array<Vec3, 2>>&, const Vec3&, const Vec3&, const Vec3&, const Vec3&, int)>
      append = [&](std::vector<std::array<Vec3, 2>>& path, const Vec3& a0, const Vec3& b0, const Vec3& a1,
                   const Vec3& b1, int depth) {
        if (!distance_ok(a0, b0, a1, b1)) return false;
        if (detail::segment_free(I.object, a0, b0, a1, b1, clearance)) {
          path.push_back({a1, b1});
          return true;
        }
        if (depth >= 8) return false;
        const Vec3 am = out(0.5 * (a0 + a1)), bm = out(0.5 * (b0 + b1));
        return append(path, a0, b0, am, bm, depth + 1) && append(path, am, bm, a1, b1, depth + 1);
      };
  int accepted = 0;
  for (const auto& p : paths) {
    if (p.size() < 2) continue;
    for (const auto& w : p)
      if (w.size() != 2 || w[0].size() != S.dimension || w[1].size() != S.dimension)
        throw std::invalid_argument("validation: a control path waypoint has the wrong size");
    std::vector<std::array<Vec3, 2>> path{{S.start[0], S.start[1]}};
    bool ok = true;
    try {
      for (std::size_t k = 1; k < p.size() && ok; ++k) {
        auto lift = [&](const Eigen::VectorXd& v) { return Vec3(v[0], v[1], S.dimension == 3 ? v[2] : 0.0); };
        const Vec3 a = out(lift(p[k][0])), b = out(lift(p[k][1]));
        const auto& last = path.back();
        ok = append(path, last[0], last[1], a, b, 0);
      }
    } catch (const std::invalid_argument&) {
      ok = false;  // a waypoint inside the object or push_out did not converge
    }
    if (!ok) continue;
    I.control_paths.push_back(std::move(path));
    ++accepted;
  }
  I.plans.clear();  // plans made before hold no path
  return accepted;
}

bool uses_formation_protocol(const CageSpec& cage) {
  if (!cage.constraints.empty() || cage.deformation || cage.interval) return true;
  return cage.dispersion && !(cage.dispersion->name() == "distance" && cage.placement.size() == 2);
}

// The n-finger setup (see "n fingers" in validation.h): the same option
// checks as the two-finger one, the radius rule on the dispersion's slack,
// the push-out keeping the between constraints, and the control's paths.
void Validation::Impl::setup_formation(const CageSpec& cage) {
  auto& S = setup;
  const ProtocolOptions& o = options;
  const int dim = object.dimension;
  auto fmt = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  const int n = static_cast<int>(cage.placement.size());
  if (n < 2) throw std::invalid_argument("validation: the placement has " + std::to_string(n) + " fingers (at least 2)");
  if (cage.mode != Mode::kSqueeze)
    throw std::invalid_argument("validation: the n-finger protocol (a dispersion or constraints) is for squeezing only");
  check_run_numbers(cage.critical_value, o, /*positive=*/!cage.interval);
  for (int f = 0; f < n; ++f) {
    const auto& p = cage.placement[static_cast<std::size_t>(f)];
    if (p.size() != dim)
      throw std::invalid_argument("validation: finger " + std::to_string(f + 1) + " has " + std::to_string(p.size()) +
                                  " coordinates, the object is " + std::to_string(dim) + "D");
    if (!p.allFinite()) throw std::invalid_argument("validation: finger " + std::to_string(f + 1) + " is not finite");
  }
  rules.measure = detail::make_formation_measure(cage, dim, n);
  if (!rules.measure) try {
    rules.dispersion = cage.dispersion ? cage.dispersion : std::shared_ptr<const Dispersion>(make_dispersion("distance", n));
    if (rules.dispersion->fingers() != n)
      throw std::invalid_argument("validation: the placement has " + std::to_string(n) + " fingers, the dispersion " +
                                  rules.dispersion->name() + " is for " + std::to_string(rules.dispersion->fingers()));
    for (const auto& c : cage.constraints) validate_constraint(c, n);
  } catch (const InputError& e) {
    throw std::invalid_argument(std::string("validation: ") + e.what());
  }
  formation = true;
  control_searched = true;  // the two-finger RRT is not used
  rules.constraints = cage.constraints;
  rules.dimension = dim;
  rules.fingers = n;
  body = make_rigid_body(object);
  const auto& B = body;
  const double L = B.circumradius;
  S.dimension = dim;
  S.circumradius = L;
  S.fingers = n;
  S.dispersion = rules.measure ? rules.measure->name() : rules.dispersion->name();
  if (rules.measure && rules.measure->turning_axis()) S.turning_axis = *rules.measure->turning_axis();
  // A kept formation that does not fit the protocol's band is untestable (the
  // run goes on), a dispersion's is bad input (as before).
  auto refuse = [&](const std::string& why) -> void {
    if (rules.measure) throw UntestableCage(why);
    throw std::invalid_argument(why);
  };
  S.pieces = static_cast<int>(B.pieces.size());
  rules.constraint_tolerance = 1e-9 * L;
  std::vector<Vec3> placed;
  for (const auto& p : cage.placement) placed.emplace_back(p[0], p[1], dim == 3 ? p[2] : 0.0);
  std::vector<double> each;
  rules.violation(placed, &each);
  for (std::size_t i = 0; i < each.size(); ++i)
    if (each[i] > rules.constraint_tolerance)
      throw std::invalid_argument("validation: the placement violates the constraint " +
                                  to_string(rules.constraints[i]) + " by " + fmt(each[i]));
  const double c = cage.critical_value;
  const double d_place = rules.value(placed);
  const double quality = c - d_place;
  S.quality = quality;
  // The claim's interval [a, c): a the combined cage's lower end, else the
  // measure's least value (0 for a dispersion and the deformation); the
  // margin is a share of its span.
  const double lower = cage.interval ? cage.interval->lower : -std::numeric_limits<double>::infinity();
  const double a = std::isfinite(lower) ? lower : (rules.measure ? rules.measure->least() : 0.0);
  const double span = c - a;
  if (d_place < lower - 1e-9 * std::max(1.0, std::abs(span)))
    throw std::invalid_argument("validation: the placement's " + S.dispersion + " dispersion " + fmt(d_place) +
                                " is below the interval's lower end " + fmt(lower));
  // A thin cage: half the band (as for two fingers); with a floor a quarter
  // from each end, so the band between floor and bound stays open when the
  // placement sits on the lower end (a combined set's representative does).
  const double share = std::isfinite(lower) ? 0.25 : 0.5;
  double margin = o.margin;
  if (o.adapt_margin && quality > 0 && o.finger_radius <= 0 && margin * span > share * quality) {
    margin = share * quality / span;
    S.margin_reduced = true;
  }
  S.margin = margin;
  S.bound = a == 0.0 ? c * (1 - margin) : c - margin * span;
  S.floor = std::isfinite(lower) ? lower + margin * span : lower;
  const double slack = S.bound - std::max(d_place, S.floor);
  if (!(slack > 0))
    refuse("validation: the placement's " + S.dispersion + " " + fmt(d_place) + " is not inside the tolerance bound " +
           fmt(S.bound) + (S.margin_reduced ? "" : " (the margin " + fmt(margin) + " of the claim's interval)"));
  const double lift_to = S.floor + 0.25 * (S.bound - S.floor);
  auto lift_into_band = [&](std::vector<Vec3>& start, double r) {
    if (rules.measure && std::isfinite(S.floor)) lift_start_into_band(object, rules, lower, lift_to, r, start);
  };
  // Every finger pushed out of the object to a clearance 1.1 r; a finger on a
  // between constraint's segment is put back on it (and must clear r).
  auto place = [&](double r) {
    std::vector<Vec3> start(placed.begin(), placed.end());  // segment fingers: placed until put back on it
    std::vector<bool> on_segment(placed.size(), false);
    for (const auto& k : rules.constraints)
      if (k.kind == FingerConstraint::Kind::kBetween) on_segment[static_cast<std::size_t>(k.k)] = true;
    for (std::size_t f = 0; f < placed.size(); ++f) {
      if (on_segment[f]) continue;
      try {
        start[f] = push_out(object, placed[f], 1.1 * r, 1e-6 * L);
      } catch (const NoRoomToPushOut& e) {
        throw UntestableCage("untestable with fingers of radius " + std::to_string(r) + ": finger " +
                             std::to_string(f + 1) + " sits where " + e.what() + " (a slit narrower than the finger)");
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("validation: finger " + std::to_string(f + 1) + ": " + e.what());
      }
    }
    // A representative often sits on a maxdist (or mindist) limit, which
    // the push-out crosses: move the pair symmetrically back onto it (fits()
    // then asks every finger to clear r).
    for (int round = 0; round < 4; ++round)
      for (const auto& k : rules.constraints) {
        if (k.kind == FingerConstraint::Kind::kBetween) continue;
        Vec3& a = start[static_cast<std::size_t>(k.i)];
        Vec3& b = start[static_cast<std::size_t>(k.j)];
        const double d = (b - a).norm();
        const bool over = k.kind == FingerConstraint::Kind::kMaxDist && d > k.distance;
        const bool under = k.kind == FingerConstraint::Kind::kMinDist && d < k.distance && d > 0;
        if (!over && !under) continue;
        const double target = over ? k.distance * (1 - 1e-12) : k.distance * (1 + 1e-12);
        const Vec3 mid = 0.5 * (a + b), u = (b - a) / d;
        a = mid - 0.5 * target * u;
        b = mid + 0.5 * target * u;
      }
    for (const auto& k : rules.constraints)
      if (k.kind == FingerConstraint::Kind::kBetween)
        start[static_cast<std::size_t>(k.k)] =
            (1 - k.ratio) * start[static_cast<std::size_t>(k.i)] + k.ratio * start[static_cast<std::size_t>(k.j)];
    lift_into_band(start, r);
    return start;
  };
  // Does the start at radius r fit: constraints kept, segment fingers clear
  // of the object, and the push-out uses at most half the slack (the
  // two-finger rule r <= slack / 4.4 says the same for the distance).
  auto fits = [&](const std::vector<Vec3>& start, double r, std::string* why) {
    std::vector<double> v;
    rules.violation(start, &v);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] > rules.constraint_tolerance) {
        if (why) *why = "the pushed-out start violates " + to_string(rules.constraints[i]) + " by " + fmt(v[i]);
        return false;
      }
    for (std::size_t f = 0; f < start.size(); ++f)
      if (signed_distance(object, start[f]) < r) {
        if (why) *why = "finger " + std::to_string(f + 1) + " of the start is within r of the object";
        return false;
      }
    const double from = std::isfinite(S.floor) ? std::max(d_place, lift_to) : d_place;
    if (rules.value(start) - from > 0.5 * (S.bound - from)) {
      if (why) *why = "the push-out raises the dispersion to " + fmt(rules.value(start)) + ", beyond half the slack";
      return false;
    }
    if (rules.value(start) < S.floor) {
      if (why) *why = "the pushed-out start's dispersion " + fmt(rules.value(start)) + " is below the floor " + fmt(S.floor);
      return false;
    }
    return true;
  };
  double r = o.finger_radius;
  if (r > 0) {
    S.start = place(r);
    std::vector<double> v;
    rules.violation(S.start, &v);
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] > rules.constraint_tolerance)
        throw std::invalid_argument("validation: with fingers of radius " + fmt(r) + " the pushed-out start violates " +
                                    to_string(rules.constraints[i]) + " by " + fmt(v[i]) +
                                    "; use a smaller --finger-radius");
  } else {
    r = 0.02 * L;
    const double r_min = kMinFingerRadius * L;
    std::string why;
    while (true) {
      try {
        S.start = place(r);
        if (fits(S.start, r, &why)) break;
      } catch (const UntestableCage& e) {
        why = e.what();  // a finger in a slit: a smaller radius may fit
      }
      r *= 0.5;
      if (r < r_min) {
        char text[600];
        std::snprintf(text, sizeof text,
                      "untestable with a real finger: quality %.6g (%.3g %% of the critical value %.6g) leaves room "
                      "for no sphere finger of radius >= %.3g (%.3g L) inside the tolerance c(1-%.3g): %s",
                      quality, 100.0 * quality / c, c, r_min, kMinFingerRadius, margin, why.c_str());
        throw UntestableCage(text);
      }
    }
  }
  S.far_distance = o.exceed ? a + std::max(1 + margin, o.exceed_factor) * span : S.bound;
  // The control keeps the claim's lower end itself (the planners' floor).
  rules.floor = o.exceed ? lower : S.floor;
  // The fingers' radius and start, first choice first.
  std::vector<std::pair<double, std::vector<Vec3>>> fingers{{r, S.start}};
  if (o.exceed && o.finger_radius <= 0 && r < 0.02 * L) {
    // As for two fingers: the control need not start inside the tolerance,
    // so it gets fingers of the default radius when their start keeps the
    // constraints and stays below the exceeded level (a thin finger held
    // still is tunnelled through by the object falling onto it); those of
    // the tolerance run stay the second choice.
    try {
      const double r2 = 0.02 * L;
      auto start = place(r2);
      const bool clear = std::all_of(start.begin(), start.end(),
                                     [&](const Vec3& q) { return signed_distance(object, q) >= r2; });
      if (clear && rules.violation(start) <= rules.constraint_tolerance && rules.value(start) < S.far_distance &&
          rules.value(start) >= rules.floor)
        fingers.insert(fingers.begin(), {r2, std::move(start)});
    } catch (const std::invalid_argument&) {
      // keep the radius of the tolerance run
    }
  }
  // Dispersion cages keep the one choice (as before kept formations came):
  // their control's level and fingers do not move.
  if (!rules.measure) fingers.resize(1);
  const double exceeded_level = S.far_distance;
  auto use_fingers = [&](double radius, const std::vector<Vec3>& start) {
    S.finger_radius = radius;
    S.clearance = 1.1 * radius;
    S.bullet_margin = 0.05 * radius;
    S.timestep = o.timestep * std::min(1.0, radius / (kSmallFingerRadius * L));  // as for two fingers
    S.start = start;
    S.start_distance = rules.value(S.start);
    S.far_distance = exceeded_level;
    rules.far = S.far_distance;
    // Formation radius: the keys may open the start shape to the level (the
    // dispersion is homogeneous of degree k: scale (level / start)^(1/k)) with
    // a deformation on top; keys and yields beyond it are not commanded.
    if (rules.measure) {
      // Kept formations: the measure bounds its keys (robust: about the start's
      // nearest rigid copy of the formation, which the keys displace).
      rules.reference = rules.measure->reference(S.start);
      rules.formation_radius = rules.measure->formation_radius(S.start, rules.reference, S.far_distance);
    } else {
      const double rho0 = std::max(detail::FormationRules::radius(S.start), 0.1 * L);
      const double k = rules.dispersion->scaling_degree();
      rules.formation_radius =
          1.25 * rho0 * std::max(1.0, std::pow(S.far_distance / std::max(S.start_distance, 1e-300), 1.0 / k));
    }
  };
  use_fingers(fingers[0].first, fingers[0].second);
  r = S.finger_radius;
  if (!o.exceed && !(S.start_distance < S.bound))
    refuse("validation: with fingers of radius " + fmt(r) + " the start dispersion " + fmt(S.start_distance) +
           " is not below the bound " + fmt(S.bound) + " = critical x (1 - margin); use a smaller --finger-radius or margin");
  if (!o.exceed && S.start_distance < S.floor)
    refuse("validation: with fingers of radius " + fmt(r) + " the start dispersion " + fmt(S.start_distance) +
           " is below the floor " + fmt(S.floor) + " = lower + margin x (critical - lower)");
  if (o.exceed && !(S.start_distance < S.far_distance))
    refuse("validation: with fingers of radius " + fmt(r) + " the start dispersion " + fmt(S.start_distance) +
           " is beyond the exceeded level " + fmt(S.far_distance));
  rules.bound = S.bound;
  rules.tolerance = 1e-9 * std::max(std::abs(S.far_distance), std::abs(span));
  if (o.exceed && o.control_search) {
    // Kept formations: sphere fingers need more room than the point fingers
    // of the claim (the C pinch: sqrt 2 apart for points, about 1.58 for
    // spheres of 0.02 L, above a + 1.75 (c - a)), so a pushed-out path may
    // rise to a + 1.5 (level - a) and the level becomes the highest value it
    // reaches; and when the default radius leaves no room for a path (a thin
    // cage), the tolerance run's fingers search again (their smaller
    // timestep keeps them from being tunnelled through). The JSON's
    // far_distance and finger_radius say which.
    rules.far_ceiling = rules.measure ? a + 1.5 * (exceeded_level - a) : exceeded_level;
    for (std::size_t k = 0; k < fingers.size() && formation_paths.empty(); ++k) {
      if (k > 0) use_fingers(fingers[k].first, fingers[k].second);
      formation_paths = detail::search_formation_escapes(object, S, rules, o.seed, kControlPaths);
    }
    if (formation_paths.empty() && fingers.size() > 1) use_fingers(fingers[0].first, fingers[0].second);
    if (rules.measure) {
      for (const auto& path : formation_paths)
        for (const auto& q : path) S.far_distance = std::max(S.far_distance, rules.value(q));
      rules.far = S.far_distance;
    }
    if (!formation_paths.empty()) {
      // Every trial follows a path (then holds): its formations bound rho,
      // a tighter certificate than the keys' bound.
      double rho = 0.0;
      for (const auto& path : formation_paths)
        for (const auto& q : path) rho = std::max(rho, detail::FormationRules::radius(q) * (1 + 1e-9));
      rules.formation_radius = rho;
    }
  }
  S.control_paths = static_cast<int>(formation_paths.size());
  S.formation_radius = rules.formation_radius;
  // Escape certificate (validation.h): every finger sphere lies in the ball
  // of radius formation_radius + r about the fingers' centroid.
  S.escape_radius = L + S.formation_radius + S.finger_radius;
  S.gravity = o.gravity * L;
  mjcf = detail::make_mjcf(B, S, S.timestep);
}

std::string mujoco_parse_error(const std::string& mjcf_text) {
  try {
    detail::MjModelDeleter{}(detail::load_mujoco_model(mjcf_text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

}  // namespace caging::validation
