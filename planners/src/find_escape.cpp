// The OMPL side of the checker: state space, validity, motion validation,
// goal (escape set), planners, seeding, simplification and dense validation.
#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <mutex>
#include <cstdio>
#include <limits>
#include <cstdlib>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <ompl/base/PlannerData.h>

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/samplers/InformedStateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "caging/support/cancellation.h"
#include "caging/support/error.h"
#include "caging/planners/escape.h"

namespace caging::planners {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

// OMPL's process-wide seed can be set only before its first random number:
// set it once, to a constant, and seed every RNG that matters per run.
void init_ompl_once() {
  static std::once_flag flag;
  std::call_once(flag, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_ERROR);
    ompl::RNG::setSeed(1);
  });
}

// splitmix64: the per-run seed sequence.
class SeedSequence {
 public:
  explicit SeedSequence(std::uint64_t seed) : state_(seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL) {}
  std::uint32_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    const auto s = static_cast<std::uint32_t>(z & 0xFFFFFFFFu);
    return s == 0 ? 1u : s;
  }

 private:
  std::uint64_t state_;
};

struct RunContext {
  const EscapeProblem* problem = nullptr;
  double level = 0.0;
  double motion_resolution = 0.01;
  int n = 0;
  int w = 0;
  double formation_radius = 0.0;  ///< squeeze: scale of formations below the level (0: none)
  /// The two-finger distance at which the dispersion equals the level, and the
  /// critical boundary pairs [pairs_begin, pairs_end) within 15% of it on the
  /// allowed side (squeeze below, stretch above).
  double pair_scale = 0.0;
  /// The formation the sampler moves rigidly (the start, or the formation
  /// of a formation-keeping measure), each finger displaced by up to `jitter`.
  Placement shape;
  double jitter = 0.0;
  /// Formation-keeping: how far below the level two fingers' distance can move from the formation's.
  double pair_reach = 0.0;
  bool keeps_formation = false;  ///< the dispersion is a formation-keeping measure
  Eigen::VectorXd axis;  ///< a formation kept about this axis (3D): the rigid copies turn about it only
  std::size_t pairs_begin = 0, pairs_end = 0;
  std::shared_ptr<SeedSequence> seeds;
};

Placement to_placement(const RunContext& ctx, const ob::State* s) {
  const double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  Placement x(ctx.n, Eigen::VectorXd(ctx.w));
  for (int i = 0; i < ctx.n; ++i)
    for (int k = 0; k < ctx.w; ++k) x[i][k] = v[i * ctx.w + k];
  return x;
}

void from_placement(const RunContext& ctx, const Placement& x, ob::State* s) {
  double* v = s->as<ob::RealVectorStateSpace::StateType>()->values;
  for (int i = 0; i < ctx.n; ++i)
    for (int k = 0; k < ctx.w; ++k) v[i * ctx.w + k] = x[i][k];
}

// The state sampler: seeded per run, and shaped to the problem (any sampler
// is sound: escapes are verified). Half of the samples put finger 1 near the
// object (where the topology is); for squeezing, half place the other fingers
// within the formation radius of finger 1 (where the level constraint can hold),
// the rest are uniform in the box.
class SeededStateSampler : public ob::RealVectorStateSampler {
 public:
  SeededStateSampler(const ob::StateSpace* space, std::uint32_t seed, std::shared_ptr<const RunContext> ctx = nullptr)
      : ob::RealVectorStateSampler(space), ctx_(std::move(ctx)) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    if (!ctx_) {
      ob::RealVectorStateSampler::sampleUniform(state);
      return;
    }
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    sample_fingers(v);
    if (ctx_->problem->ghost_fingers() > 0 && rng_.uniform01() < kGhostFraction) place_ghosts(v);
  }

 private:
  // Most samples put each ghost near the centre of the fingers its maxdist
  // constraints tie it to (where those constraints can hold: uniform ghosts
  // would almost never satisfy them).
  static constexpr double kGhostFraction = 0.75;
  void place_ghosts(double* v) {
    const auto& problem = *ctx_->problem;
    const int w = ctx_->w;
    std::vector<double> u(w);
    for (int g = problem.real_fingers(); g < ctx_->n; ++g) {
      Eigen::VectorXd centre = Eigen::VectorXd::Zero(w);
      double reach = std::numeric_limits<double>::infinity();
      int partners = 0;
      for (const MaxDistance& c : problem.constraints()) {
        if (c.i != g && c.j != g) continue;
        const int other = c.i == g ? c.j : c.i;
        centre += Eigen::Map<const Eigen::VectorXd>(v + other * w, w);
        reach = std::min(reach, c.distance);
        ++partners;
      }
      if (partners == 0) continue;
      centre /= partners;
      rng_.uniformInBall(reach, u);
      for (int k = 0; k < w; ++k)
        v[g * w + k] = std::clamp(centre[k] + u[k], problem.box_lower()[k] - problem.ghost_margin(),
                                  problem.box_upper()[k] + problem.ghost_margin());
    }
  }

  void sample_fingers(double* v) {
    const auto& problem = *ctx_->problem;
    const int w = ctx_->w;
    const auto& lo = problem.box_lower();
    const auto& hi = problem.box_upper();
    const auto& c = problem.geometry().center();
    const double near = 1.5 * problem.geometry().circumradius();
    if (rng_.uniform01() < kContactFraction) {
      sample_contact(v);
      return;
    }
    auto finger = [&](int i, bool close) {
      for (int k = 0; k < w; ++k)
        v[i * w + k] = close ? rng_.uniformReal(c[k] - near, c[k] + near) : rng_.uniformReal(lo[k], hi[k]);
    };
    finger(0, rng_.uniform01() < 0.5);
    if (!ctx_->shape.empty() && rng_.uniform01() < (ctx_->keeps_formation ? kKeptFormationFraction : kRigidFraction)) {
      sample_moved_shape(v, 0);
      return;
    }
    const bool formation = ctx_->formation_radius > 0.0 && rng_.uniform01() < 0.5;
    std::vector<double> u(w);
    for (int i = 1; i < ctx_->n; ++i) {
      if (formation) {
        rng_.uniformInBall(ctx_->formation_radius, u);
        for (int k = 0; k < w; ++k) v[i * w + k] = std::clamp(v[k] + u[k], lo[k], hi[k]);
      } else {
        finger(i, rng_.uniform01() < 0.5);
      }
    }
  }

  // A third of the samples touch the object: narrow passages (the bottleneck
  // placements at a level just above a critical value) have fingers on the
  // boundary, and uniform samples land there with probability ~0.
  static constexpr double kContactFraction = 1.0 / 3.0;
  // A quarter of the rest move the start formation rigidly (finger 1 to the
  // point already drawn at v), slightly deformed: the dispersion is invariant
  // under rigid motions, so such samples keep the level and lead the trees
  // along corridors the formation must travel in lockstep.
  static constexpr double kRigidFraction = 0.25;
  // A formation-keeping measure is below the level only near rigid copies of
  // its formation (a thin tube around a 3-dimensional set in 2n dimensions):
  // most samples are such copies.
  static constexpr double kKeptFormationFraction = 0.8;

  // The shape moved rigidly, finger `anchor` to the point already drawn at v
  // (as finger `anchor`'s coordinates), the others displaced by up to the jitter.
  void sample_moved_shape(double* v, int anchor_finger) {
    const auto& problem = *ctx_->problem;
    const int w = ctx_->w;
    const auto& lo = problem.box_lower();
    const auto& hi = problem.box_upper();
    Eigen::MatrixXd rotation = Eigen::MatrixXd::Identity(w, w);
    if (w == 2) {
      const double a = rng_.uniformReal(-std::numbers::pi, std::numbers::pi);
      rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    } else if (ctx_->axis.size() == 3) {
      const double a = rng_.uniformReal(-std::numbers::pi, std::numbers::pi);
      rotation = Eigen::AngleAxisd(a, Eigen::Vector3d(ctx_->axis)).toRotationMatrix();
    } else {
      double q[4];
      rng_.quaternion(q);  // x, y, z, w
      rotation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).toRotationMatrix();
    }
    const Eigen::VectorXd anchor = Eigen::Map<const Eigen::VectorXd>(v + anchor_finger * w, w);
    const auto& shape = ctx_->shape;
    std::vector<double> u(w);
    for (int i = 0; i < static_cast<int>(shape.size()); ++i) {
      if (i == anchor_finger) continue;
      rng_.uniformInBall(ctx_->jitter, u);
      const Eigen::VectorXd p = anchor + rotation * (shape[i] - shape[anchor_finger]) +
                                Eigen::Map<const Eigen::VectorXd>(u.data(), w);
      for (int k = 0; k < w; ++k) v[i * w + k] = std::clamp(p[k], lo[k], hi[k]);
    }
  }

  // Half at a vertex, half anywhere on the boundary, pushed off it a little.
  Eigen::VectorXd near_boundary() {
    const auto& geometry = ctx_->problem->geometry();
    const auto& vertices = geometry.vertices();
    const Eigen::VectorXd p =
        rng_.uniform01() < 0.5
            ? vertices[static_cast<std::size_t>(rng_.uniformInt(0, static_cast<int>(vertices.size()) - 1))]
            : geometry.boundary_point(rng_.uniform01(), rng_.uniform01(), rng_.uniform01());
    std::vector<double> u(ctx_->w);
    rng_.uniformInBall(0.01 * geometry.circumradius(), u);
    const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(u.data(), ctx_->w);
    return geometry.interior(p + d) ? Eigen::VectorXd(p - d) : Eigen::VectorXd(p + d);
  }

  // Every finger near the boundary (for squeezing, within the formation
  // radius of finger 1 when a few tries find such a point), preferring
  // placements whose dispersion is within 15% of the level on its allowed
  // side: a bottleneck placement has its dispersion at the level.
  void sample_contact(double* v) {
    const auto& problem = *ctx_->problem;
    const int w = ctx_->w;
    const auto& lo = problem.box_lower();
    const auto& hi = problem.box_upper();
    const bool squeeze = problem.mode() == LevelMode::kSqueeze;
    const double level = ctx_->level;
    Placement x(ctx_->n);
    if (ctx_->keeps_formation) {
      if (rng_.uniform01() < 0.5 && sample_formation_at_pair(x)) {
        for (int i = 0; i < ctx_->n; ++i)
          for (int k = 0; k < w; ++k) v[i * w + k] = std::clamp(x[i][k], lo[k], hi[k]);
        return;
      }
      // A rigid copy of the formation with one of its fingers at the boundary.
      const int k = rng_.uniformInt(0, static_cast<int>(ctx_->shape.size()) - 1);
      const Eigen::VectorXd p = near_boundary();
      for (int c = 0; c < w; ++c) v[k * w + c] = p[c];
      sample_moved_shape(v, k);
      return;
    }
    if (ctx_->pairs_end > ctx_->pairs_begin && rng_.uniform01() < 0.5) {
      sample_critical_pair(x);
      for (int i = 0; i < ctx_->n; ++i)
        for (int k = 0; k < w; ++k) v[i * w + k] = std::clamp(x[i][k], lo[k], hi[k]);
      return;
    }
    for (int attempt = 0; attempt < 16; ++attempt) {
      x[0] = near_boundary();
      for (int i = 1; i < ctx_->n; ++i) {
        x[i] = near_boundary();
        for (int t = 0; t < 8 && ctx_->formation_radius > 0.0 && (x[i] - x[0]).norm() > ctx_->formation_radius; ++t)
          x[i] = near_boundary();
      }
      const double d = problem.dispersion_of(x);
      if (squeeze ? (d < level && d > 0.85 * level) : (d > level && d < 1.15 * level)) break;
    }
    for (int i = 0; i < ctx_->n; ++i)
      for (int k = 0; k < w; ++k) v[i * w + k] = std::clamp(x[i][k], lo[k], hi[k]);
  }

  // Formation-keeping: two fingers i, j at a boundary pair whose distance
  // is within the level's reach of theirs in the formation, the
  // others where the rigid copy that lines the pair up puts them, jittered.
  // (A bottleneck of a kept formation has two fingers in contact.)
  bool sample_formation_at_pair(Placement& x) {
    if (ctx_->w != 2) return false;  // the boundary pairs are 2D
    const auto& shape = ctx_->shape;
    const auto& pairs = ctx_->problem->geometry().critical_pairs();
    const int n = static_cast<int>(shape.size());
    const int i = rng_.uniformInt(0, n - 1);
    int j = rng_.uniformInt(0, n - 2);
    if (j >= i) ++j;
    const double d = (shape[j] - shape[i]).norm();
    auto at = [&](double v) {
      return static_cast<int>(std::lower_bound(pairs.begin(), pairs.end(), v, [](const BoundaryPair& p, double value) {
                                return p.distance < value;
                              }) - pairs.begin());
    };
    const int begin = at(d - ctx_->pair_reach), end = at(d + ctx_->pair_reach);
    if (end <= begin) return false;
    const auto& pair = pairs[static_cast<std::size_t>(rng_.uniformInt(begin, end - 1))];
    const bool swap = rng_.uniform01() < 0.5;
    const Eigen::Vector2d a = swap ? pair.b : pair.a, b = swap ? pair.a : pair.b;
    const Eigen::Vector2d from = shape[j] - shape[i], to = b - a;
    const double angle = std::atan2(to.y(), to.x()) - std::atan2(from.y(), from.x());
    Eigen::Matrix2d rotation;
    rotation << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
    const Eigen::Vector2d mid_shape = 0.5 * (shape[i] + shape[j]), mid = 0.5 * (a + b);
    const auto& geometry = ctx_->problem->geometry();
    std::vector<double> u(2);
    for (int k = 0; k < n; ++k) {
      if (k == i || k == j) {
        // Off the boundary by a little, to the free side.
        rng_.uniformInBall(std::min(0.01 * geometry.circumradius(), 0.1 * ctx_->jitter), u);
        const Eigen::Vector2d p = k == i ? a : b, e(u[0], u[1]);
        x[k] = geometry.interior(p + e) ? Eigen::VectorXd(p - e) : Eigen::VectorXd(p + e);
        continue;
      }
      rng_.uniformInBall(ctx_->jitter, u);
      x[k] = mid + rotation * (shape[k] - mid_shape) + Eigen::Vector2d(u[0], u[1]);
    }
    return true;
  }

  // Two fingers at a boundary pair whose distance is just on the allowed side
  // of the pair scale (each pushed off by less than half the slack, so the
  // pair stays on that side), the others near the boundary.
  void sample_critical_pair(Placement& x) {
    const auto& geometry = ctx_->problem->geometry();
    const auto& pair = geometry.critical_pairs()[static_cast<std::size_t>(
        rng_.uniformInt(static_cast<int>(ctx_->pairs_begin), static_cast<int>(ctx_->pairs_end) - 1))];
    const double slack = std::abs(ctx_->pair_scale - pair.distance);
    const double push = std::min(0.01 * geometry.circumradius(), 0.45 * slack);
    auto off = [&](const Eigen::VectorXd& p) {
      std::vector<double> u(ctx_->w);
      rng_.uniformInBall(push, u);
      const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(u.data(), ctx_->w);
      return geometry.interior(p + d) ? Eigen::VectorXd(p - d) : Eigen::VectorXd(p + d);
    };
    int i = 0, j = 1;
    if (ctx_->n > 2) {
      i = rng_.uniformInt(0, ctx_->n - 1);
      j = rng_.uniformInt(0, ctx_->n - 2);
      if (j >= i) ++j;
    }
    const bool swap = rng_.uniform01() < 0.5;
    x[i] = off(swap ? pair.b : pair.a);
    x[j] = off(swap ? pair.a : pair.b);
    for (int k = 0; k < ctx_->n; ++k) {
      if (k == i || k == j) continue;
      x[k] = near_boundary();
      for (int t = 0; t < 8 && ctx_->formation_radius > 0.0 && (x[k] - x[i]).norm() > ctx_->formation_radius; ++t)
        x[k] = near_boundary();
    }
  }

  std::shared_ptr<const RunContext> ctx_;
};

// The radius rho at which a line of fingers with spacing rho / (n - 1) has
// dispersion `level` (the scale of formations that can satisfy a squeeze level).
double formation_radius(const EscapeProblem& problem, double level) {
  const int n = problem.fingers();
  if (n < 2) return 0.0;
  auto disp = [&](double rho) {
    Placement x(n, Eigen::VectorXd::Zero(problem.dimension()));
    for (int i = 0; i < n; ++i) x[i][0] = rho * i / (n - 1);
    return problem.dispersion_of(x);
  };
  double a = 0.0, b = (problem.box_upper() - problem.box_lower()).norm();
  if (!(disp(b) > level)) return b;
  for (int it = 0; it < 60; ++it) {
    const double m = 0.5 * (a + b);
    (disp(m) < level ? a : b) = m;
  }
  return a;
}

// A formation-fixing dispersion (convex, 0 at its formation): how far every
// finger may move from the formation in eight fixed directions with the
// value still below the level, the least of them (bisection).
double probed_jitter(const EscapeProblem& problem, double level) {
  const Placement& shape = problem.dispersion().formation;
  if (!(problem.dispersion_of(shape) < level)) return 0.0;
  double diameter = 0.0;
  for (const auto& a : shape)
    for (const auto& b : shape) diameter = std::max(diameter, (a - b).norm());
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  double least = diameter;
  for (int k = 0; k < 8; ++k) {
    Placement direction = shape;
    for (auto& e : direction) {
      for (Eigen::Index c = 0; c < e.size(); ++c) e[c] = g(rng);
      e.normalize();
    }
    auto moved = [&](double s) {
      Placement x = shape;
      for (std::size_t i = 0; i < x.size(); ++i) x[i] += s * direction[i];
      return x;
    };
    double lo = 0.0, hi = diameter;
    if (problem.dispersion_of(moved(hi)) < level) continue;
    for (int it = 0; it < 40; ++it) ((problem.dispersion_of(moved(0.5 * (lo + hi))) < level) ? lo : hi) = 0.5 * (lo + hi);
    least = std::min(least, lo);
  }
  return 0.9 * least;
}

class Validity : public ob::StateValidityChecker {
 public:
  Validity(const ob::SpaceInformationPtr& si, std::shared_ptr<const RunContext> ctx)
      : ob::StateValidityChecker(si), ctx_(std::move(ctx)) {}
  bool isValid(const ob::State* s) const override {
    return si_->satisfiesBounds(s) && ctx_->problem->state_valid(to_placement(*ctx_, s), ctx_->level);
  }

 private:
  std::shared_ptr<const RunContext> ctx_;
};

class Motion : public ob::MotionValidator {
 public:
  Motion(const ob::SpaceInformationPtr& si, std::shared_ptr<const RunContext> ctx)
      : ob::MotionValidator(si), ctx_(std::move(ctx)) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = si_->satisfiesBounds(s2) &&
                    ctx_->problem->motion_valid(to_placement(*ctx_, s1), to_placement(*ctx_, s2), ctx_->level,
                                                ctx_->motion_resolution);
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last) const override {
    if (checkMotion(s1, s2)) return true;
    // Walk along the segment at the motion resolution to the last valid prefix.
    const Placement a = to_placement(*ctx_, s1), b = to_placement(*ctx_, s2);
    double disp = 0.0;
    for (int i = 0; i < ctx_->n; ++i) disp = std::max(disp, (b[i] - a[i]).norm());
    const double step = ctx_->motion_resolution * ctx_->problem->geometry().circumradius();
    const int steps = std::max(1, static_cast<int>(std::ceil(disp / step)));
    double good = 0.0;
    Placement prev = a;
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      Placement x(a.size());
      for (std::size_t i = 0; i < a.size(); ++i) x[i] = (1.0 - t) * a[i] + t * b[i];
      if (!ctx_->problem->motion_valid(prev, x, ctx_->level, ctx_->motion_resolution)) break;
      good = t;
      prev = std::move(x);
    }
    if (last.first) si_->getStateSpace()->interpolate(s1, s2, good, last.first);
    last.second = good;
    return false;
  }

 private:
  std::shared_ptr<const RunContext> ctx_;
};

class EscapeGoal : public ob::GoalSampleableRegion {
 public:
  EscapeGoal(const ob::SpaceInformationPtr& si, std::shared_ptr<const RunContext> ctx, std::uint32_t seed,
             unsigned int max_samples)
      : ob::GoalSampleableRegion(si), ctx_(std::move(ctx)), rng_(seed), max_samples_(max_samples) {
    setThreshold(0.0);
  }
  bool isSatisfied(const ob::State* s) const override {
    return ctx_->problem->in_escape_set(to_placement(*ctx_, s), ctx_->level);
  }
  bool isSatisfied(const ob::State* s, double* distance) const override {
    const Placement x = to_placement(*ctx_, s);
    const bool sat = ctx_->problem->in_escape_set(x, ctx_->level);
    if (distance) *distance = sat ? 0.0 : ctx_->problem->escape_distance_bound(x);
    return sat;
  }
  double distanceGoal(const ob::State* s) const override {
    const Placement x = to_placement(*ctx_, s);
    return ctx_->problem->in_escape_set(x, ctx_->level) ? 0.0 : ctx_->problem->escape_distance_bound(x);
  }
  unsigned int maxSampleCount() const override { return max_samples_; }

  void sampleGoal(ob::State* s) const override {
    std::lock_guard<std::mutex> lock(mutex_);  // PRM samples from two threads
    Placement x;
    for (int attempt = 0; attempt < 200; ++attempt) {
      x = propose();
      if (si_->satisfiesBounds(from(x, s)) && ctx_->problem->state_valid(x, ctx_->level) &&
          ctx_->problem->in_escape_set(x, ctx_->level))
        return;
    }
  }

 private:
  const ob::State* from(const Placement& x, ob::State* s) const {
    from_placement(*ctx_, x, s);
    return s;
  }
  double uniform(double a, double b) const { return std::uniform_real_distribution<double>(a, b)(rng_); }
  Eigen::VectorXd uniform_box() const {
    const auto& lo = ctx_->problem->box_lower();
    const auto& hi = ctx_->problem->box_upper();
    Eigen::VectorXd p(ctx_->w);
    for (int k = 0; k < ctx_->w; ++k) p[k] = uniform(lo[k], hi[k]);
    return p;
  }
  Eigen::VectorXd outside_ball() const {
    const auto& c = ctx_->problem->geometry().center();
    Eigen::VectorXd p = uniform_box();
    for (int t = 0; t < 100 && (p - c).norm() < ctx_->problem->escape_radius(); ++t) p = uniform_box();
    return p;
  }
  Eigen::VectorXd unit() const {
    Eigen::VectorXd u(ctx_->w);
    std::normal_distribution<double> g(0.0, 1.0);
    do {
      for (int k = 0; k < ctx_->w; ++k) u[k] = g(rng_);
    } while (u.norm() < 1e-9);
    return u.normalized();
  }
  // A rigid copy of the kept formation, finger 1 at `anchor`, slightly deformed.
  Placement moved_formation(const Eigen::VectorXd& anchor) const {
    const auto& shape = ctx_->shape;
    const double a = uniform(-std::numbers::pi, std::numbers::pi);
    Eigen::Matrix2d rotation;
    rotation << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    Placement x(shape.size());
    x[0] = anchor;
    for (std::size_t i = 1; i < shape.size(); ++i)
      x[i] = anchor + rotation * (shape[i] - shape[0]) + uniform(0.0, ctx_->jitter) * unit();
    return x;
  }
  Placement propose() const {
    const auto& problem = *ctx_->problem;
    const int n = ctx_->n;
    Placement x(n);
    const bool squeeze = problem.mode() == LevelMode::kSqueeze;
    if (squeeze && uniform(0.0, 1.0) < 0.5) {
      // Collapsed formation around a free point.
      Eigen::VectorXd m = uniform_box();
      for (int t = 0; t < 100 && problem.geometry().interior(m); ++t) m = uniform_box();
      const double rc = 0.5 * problem.collapse_radius();
      for (int i = 0; i < n; ++i) x[i] = m + uniform(0.0, rc) * unit();
      return x;
    }
    x[0] = outside_ball();
    if (ctx_->keeps_formation) return moved_formation(x[0]);
    if (squeeze) {
      const double reach = std::min(ctx_->level, 2.0 * (problem.box_upper() - problem.box_lower()).maxCoeff());
      const double radius = (n == 2 ? 0.999 : 0.499) * reach;
      for (int i = 1; i < n; ++i) x[i] = x[0] + uniform(0.0, radius) * unit();
      return x;
    }
    const auto& c = problem.geometry().center();
    for (int i = 1; i < n; ++i) {
      if (uniform(0.0, 1.0) < 0.5) {
        x[i] = 2.0 * c - x[0] + uniform(0.0, problem.geometry().circumradius()) * unit();
      } else {
        x[i] = outside_ball();
      }
    }
    return x;
  }

  std::shared_ptr<const RunContext> ctx_;
  mutable std::mt19937_64 rng_;
  mutable std::mutex mutex_;
  unsigned int max_samples_;
};

// BIT*'s informed sampler, replaced by seeded rejection sampling in the box
// (no informed measure: only the first solution matters to the checker).
class SeededInformedSampler : public ob::InformedSampler {
 public:
  SeededInformedSampler(const ob::ProblemDefinitionPtr& pdef, unsigned int max_calls, std::uint32_t seed,
                        std::shared_ptr<const RunContext> ctx)
      : ob::InformedSampler(pdef, max_calls), base_(space_.get(), seed, std::move(ctx)) {}
  bool sampleUniform(ob::State* s, const ob::Cost& max_cost) override {
    for (unsigned int k = 0; k < std::clamp(numIters_, 1u, 1000u); ++k) {
      base_.sampleUniform(s);
      if (!opt_->isFinite(max_cost) || opt_->isCostBetterThan(heuristicSolnCost(s), max_cost)) return true;
    }
    return false;
  }
  bool sampleUniform(ob::State* s, const ob::Cost& min_cost, const ob::Cost& max_cost) override {
    for (unsigned int k = 0; k < std::clamp(numIters_, 1u, 1000u); ++k) {
      base_.sampleUniform(s);
      const ob::Cost h = heuristicSolnCost(s);
      if ((!opt_->isFinite(max_cost) || opt_->isCostBetterThan(h, max_cost)) && !opt_->isCostBetterThan(h, min_cost))
        return true;
    }
    return false;
  }
  bool hasInformedMeasure() const override { return false; }
  double getInformedMeasure(const ob::Cost&) const override { return space_->getMeasure(); }

 private:
  SeededStateSampler base_;
};

class EscapeObjective : public ob::PathLengthOptimizationObjective {
 public:
  EscapeObjective(const ob::SpaceInformationPtr& si, std::shared_ptr<SeedSequence> seeds,
                  std::shared_ptr<const RunContext> ctx)
      : ob::PathLengthOptimizationObjective(si), seeds_(std::move(seeds)), ctx_(std::move(ctx)) {
    // Any solution satisfies the objective: RRT* and BIT* stop at the first one.
    setCostThreshold(ob::Cost(std::numeric_limits<double>::infinity()));
  }
  ob::InformedSamplerPtr allocInformedStateSampler(const ob::ProblemDefinitionPtr& pdef,
                                                   unsigned int max_calls) const override {
    return std::make_shared<SeededInformedSampler>(pdef, max_calls, seeds_->next(), ctx_);
  }

 private:
  std::shared_ptr<SeedSequence> seeds_;
  std::shared_ptr<const RunContext> ctx_;
};

// Planners with their protected RNG reseeded from the run's sequence.
template <class P>
class Seeded : public P {
 public:
  Seeded(const ob::SpaceInformationPtr& si, std::uint32_t seed) : P(si) { this->rng_.setLocalSeed(seed); }
};

class SeededSimplifier : public og::PathSimplifier {
 public:
  SeededSimplifier(const ob::SpaceInformationPtr& si, std::uint32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};

std::string canonical_planner(const std::string& name) {
  std::string lower;
  for (char ch : name)
    if (ch != '-' && ch != '_' && ch != '*') lower.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(ch))));
  if (lower == "rrtconnect") return "RRTConnect";
  if (lower == "rrt") return "RRT";
  if (lower == "rrtstar") return "RRTstar";
  if (lower == "bitstar" || lower == "bit") return "BITstar";
  if (lower == "prm") return "PRM";
  throw InputError("unknown planner '" + name + "' (RRTConnect, RRT, RRTstar, BITstar, PRM)");
}

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si, std::uint32_t seed,
                            double range) {
  if (name == "RRTConnect") {
    auto p = std::make_shared<Seeded<og::RRTConnect>>(si, seed);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (name == "RRT") {
    auto p = std::make_shared<Seeded<og::RRT>>(si, seed);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (name == "RRTstar") {
    auto p = std::make_shared<Seeded<og::RRTstar>>(si, seed);
    if (range > 0.0) p->setRange(range);
    return p;
  }
  if (name == "PRM") return std::make_shared<Seeded<og::PRM>>(si, seed);
  auto bit = std::make_shared<og::BITstar>(si);
  bit->setStopOnSolnImprovement(true);
  return bit;
}

std::vector<Placement> to_path(const RunContext& ctx, const og::PathGeometric& path) {
  std::vector<Placement> out;
  out.reserve(path.getStateCount());
  for (std::size_t k = 0; k < path.getStateCount(); ++k) out.push_back(to_placement(ctx, path.getState(k)));
  return out;
}

// Appends the collapse (all fingers at the centroid) when the path ends collapsed.
void finish_path(const EscapeProblem& problem, double level, std::vector<Placement>& path, std::string& detail) {
  if (path.empty()) return;
  Eigen::VectorXd m;
  Placement last = path.back();
  const bool was_outside = [&] {
    for (int i = 0; i < problem.real_fingers(); ++i)
      if ((last[i] - problem.geometry().center()).norm() < problem.escape_radius()) return false;
    return true;
  }();
  if (!was_outside && problem.in_escape_set(last, level, &m)) {
    path.push_back(Placement(last.size(), m));
    detail = "collapsed";
  } else {
    detail = "outside the escape ball";
  }
}

}  // namespace

EscapeResult find_escape(const EscapeProblem& problem, const Placement& start, double level,
                         const EscapeOptions& options) {
  const auto t0 = Clock::now();
  if (!std::isfinite(level)) throw InputError("the level must be finite");
  if (!(options.time_limit > 0.0) || !std::isfinite(options.time_limit))
    throw InputError("the time budget must be positive");
  if (!(options.dense_resolution > 0.0) || !(options.motion_resolution > 0.0))
    throw InputError("resolutions must be positive");
  const std::string planner_name = canonical_planner(options.planner);
  if (auto problem_text = problem.placement_problem(start, level)) throw InputError(*problem_text);

  init_ompl_once();
  EscapeResult result;
  result.level = level;
  result.planner = planner_name;
  result.seed = options.seed;

  auto seeds = std::make_shared<SeedSequence>(options.seed);
  auto ctx = std::make_shared<RunContext>();
  ctx->problem = &problem;
  ctx->level = level;
  ctx->motion_resolution = options.motion_resolution;
  ctx->n = problem.fingers();
  ctx->w = problem.dimension();
  ctx->seeds = seeds;
  ctx->keeps_formation = !problem.dispersion().formation.empty();
  ctx->axis = problem.dispersion().axis;
  if (ctx->keeps_formation) {
    ctx->shape = problem.dispersion().formation;
    ctx->jitter = problem.dispersion().convex ? probed_jitter(problem, level)
                                              : 0.95 * problem.dispersion().finger_share * level;
    // Deformation below the level: two fingers' distance changes by at most |u_i| + |u_j| <= 2 level,
    // whatever p; a formation-fixing dispersion: by about twice the probed reach of one finger.
    ctx->pair_reach = problem.dispersion().convex ? 2.0 * ctx->jitter / 0.9 : 2.0 * level;
  } else {
    ctx->shape = start;
    ctx->jitter = 0.02 * problem.geometry().circumradius();
  }
  // The scales of formations below a level do not apply to a formation-keeping measure (not monotone in spread).
  if (problem.mode() == LevelMode::kSqueeze && !ctx->keeps_formation)
    ctx->formation_radius = formation_radius(problem, level);
  if (!ctx->keeps_formation) {
    ctx->pair_scale = formation_radius(problem, level);
    const auto& pairs = problem.geometry().critical_pairs();
    auto at = [&](double d) {
      return static_cast<std::size_t>(
          std::lower_bound(pairs.begin(), pairs.end(), d, [](const BoundaryPair& p, double v) { return p.distance < v; }) -
          pairs.begin());
    };
    const bool squeeze = problem.mode() == LevelMode::kSqueeze;
    const double s = ctx->pair_scale;
    ctx->pairs_begin = squeeze ? at(0.85 * s) : at(s);
    ctx->pairs_end = squeeze ? at(s) : at(1.15 * s);
  }

  const int dim = ctx->n * ctx->w;
  auto space = std::make_shared<ob::RealVectorStateSpace>(dim);
  ob::RealVectorBounds bounds(dim);
  const double margin = 1e-6 * problem.geometry().circumradius();
  for (int i = 0; i < ctx->n; ++i)
    for (int k = 0; k < ctx->w; ++k) {
      // A ghost (no collision) may be outside the box: its bounds are wider by its reach.
      const double wide = i < problem.real_fingers() ? 0.0 : problem.ghost_margin();
      bounds.setLow(i * ctx->w + k, std::min(problem.box_lower()[k] - wide, start[i][k] - margin));
      bounds.setHigh(i * ctx->w + k, std::max(problem.box_upper()[k] + wide, start[i][k] + margin));
    }
  space->setBounds(bounds);
  space->setStateSamplerAllocator(
      [seeds, ctx](const ob::StateSpace* s) { return std::make_shared<SeededStateSampler>(s, seeds->next(), ctx); });

  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<Validity>(si, ctx));
  si->setMotionValidator(std::make_shared<Motion>(si, ctx));
  si->setup();

  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  {
    ob::ScopedState<> s(space);
    from_placement(*ctx, start, s.get());
    pdef->addStartState(s);
  }
  // BIT* draws every goal sample up front (and connects them all): keep it small.
  auto goal = std::make_shared<EscapeGoal>(si, ctx, seeds->next(), planner_name == "BITstar" ? 32u : 100000u);
  pdef->setGoal(goal);
  pdef->setOptimizationObjective(std::make_shared<EscapeObjective>(si, seeds, ctx));

  // Already in the escape set: a one-state path.
  if (problem.in_escape_set(start, level)) {
    result.path = {start};
    finish_path(problem, level, result.path, result.detail);
    if (auto e = problem.dense_problem(result.path, level, options.dense_resolution)) {
      result.status = EscapeStatus::kInconclusive;
      result.detail = "start in the escape set but dense validation failed: " + *e;
    } else {
      result.status = EscapeStatus::kEscaped;
    }
    result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return result;
  }

  ob::PlannerPtr planner = make_planner(planner_name, si, seeds->next(), options.range * problem.geometry().circumradius());
  planner->setProblemDefinition(pdef);
  planner->setup();

  const auto deadline = t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.time_limit));
  auto evaluations = std::make_shared<std::atomic<std::uint64_t>>(0);
  auto budget_hit = std::make_shared<std::atomic<bool>>(false);
  const std::uint64_t max_it = planner_name == "PRM" ? 0 : options.max_iterations;
  ob::PlannerTerminationCondition ptc([deadline, evaluations, budget_hit, max_it] {
    if (cancellation_requested()) return true;  // Ctrl-C: find_escape throws Cancelled after solve
    if ((max_it > 0 && ++*evaluations > max_it) || Clock::now() >= deadline) {
      *budget_hit = true;
      return true;
    }
    return false;
  });
  if (planner_name == "RRTstar" || planner_name == "BITstar")
    ptc = ob::plannerOrTerminationCondition(ptc, ob::exactSolnPlannerTerminationCondition(pdef));

  const ob::PlannerStatus status = planner->solve(ptc);
  throw_if_cancelled();
  if (std::getenv("CAGING_PLANNER_DEBUG")) {
    ob::PlannerData data(si);
    planner->getPlannerData(data);
    std::fprintf(stderr, "[planner] %s: %u vertices, %u start, %u goal; motions valid %u invalid %u\n",
                 planner_name.c_str(), data.numVertices(), data.numStartVertices(), data.numGoalVertices(),
                 si->getMotionValidator()->getValidMotionCount(), si->getMotionValidator()->getInvalidMotionCount());
  }
  const std::uint32_t simplify_seed = seeds->next();

  if (status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution() && !pdef->hasApproximateSolution()) {
    const auto* raw = pdef->getSolutionPath()->as<og::PathGeometric>();
    std::vector<Placement> raw_path = to_path(*ctx, *raw);
    std::vector<Placement> path = raw_path;
    if (options.simplify) {
      og::PathGeometric copy(*raw);
      SeededSimplifier simplifier(si, simplify_seed);
      simplifier.reduceVertices(copy);
      simplifier.shortcutPath(copy);
      simplifier.collapseCloseVertices(copy);
      path = to_path(*ctx, copy);
    }
    std::string detail;
    finish_path(problem, level, path, detail);
    auto error = problem.dense_problem(path, level, options.dense_resolution);
    if (error && options.simplify) {  // fall back to the planner's own path
      path = raw_path;
      finish_path(problem, level, path, detail);
      error = problem.dense_problem(path, level, options.dense_resolution);
    }
    if (error) {
      result.status = EscapeStatus::kInconclusive;
      result.detail = "dense validation failed: " + *error;
    } else {
      result.status = EscapeStatus::kEscaped;
      result.detail = detail;
      result.path = std::move(path);
    }
  } else if ((status == ob::PlannerStatus::APPROXIMATE_SOLUTION || pdef->hasApproximateSolution()) && *budget_hit) {
    result.status = EscapeStatus::kNotFound;
    result.detail = "budget exhausted; the planner's approximate path (distance " +
                    std::to_string(pdef->getSolutionDifference()) + " to the escape set) was discarded";
  } else if (status == ob::PlannerStatus::APPROXIMATE_SOLUTION || pdef->hasApproximateSolution()) {
    result.status = EscapeStatus::kInconclusive;
    result.detail = std::string("approximate solution (does not reach the escape set; ") + status.asString() + ")";
  } else if (status == ob::PlannerStatus::TIMEOUT || status == ob::PlannerStatus::EXACT_SOLUTION) {
    result.status = EscapeStatus::kNotFound;
    result.detail = std::string("budget exhausted (") + status.asString() + ")";
  } else {
    result.status = EscapeStatus::kInconclusive;
    result.detail = std::string("planner status: ") + status.asString();
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return result;
}

}  // namespace caging::planners
