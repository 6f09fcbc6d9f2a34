#include <chrono>
#include <algorithm>
#include <cmath>
#include <random>

#include "caging/support/error.h"
#include "caging/planners/escape.h"

namespace caging::planners {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// From `first`, the run at the level `escaping`, and `held`, the start's own dispersion (where it cannot move):
// halves the gap, each step keeping the side where an escape is found, until it is within the relative
// tolerance of the larger level or the steps run out. escape_above: escapes lie above (squeeze), else below.
template <class Attempt>
void bisect(double escaping, double held, const EscapeResult& first, bool escape_above, const BracketOptions& options,
            Attempt& attempt, Bracket& out) {
  if (first.status != EscapeStatus::kEscaped) {
    out.no_escape_level = escaping;
    return;
  }
  out.escape_level = escaping;
  out.path = first.path;
  auto gap = [&] { return escape_above ? escaping - held : held - escaping; };
  auto larger = [&] { return escape_above ? escaping : held; };
  while (gap() > options.relative_tolerance * larger() && out.steps < options.max_steps) {
    const double mid = 0.5 * (escaping + held);
    const EscapeResult r = attempt(mid);
    if (r.status == EscapeStatus::kEscaped) {
      escaping = mid;
      out.escape_level = escaping;
      out.path = r.path;
    } else {
      held = mid;
    }
  }
  out.no_escape_level = held;
}
}  // namespace

Bracket bracket_critical_value(const EscapeProblem& problem, const Placement& start, const BracketOptions& options) {
  const auto t0 = Clock::now();
  if (!(options.relative_tolerance > 0.0)) throw InputError("the bracketing tolerance must be positive");
  if (static_cast<int>(start.size()) != problem.fingers()) throw InputError("placement has the wrong number of fingers");
  const double d0 = problem.dispersion_of(start);
  const bool squeeze = problem.mode() == LevelMode::kSqueeze;
  Bracket out;
  EscapeOptions run = options.escape;
  auto attempt = [&](double level) {
    run.seed = options.escape.seed + static_cast<std::uint32_t>(out.steps);
    // The first run (where an escape is expected) gets a larger budget.
    run.time_limit = options.escape.time_limit * (out.steps == 0 ? 4.0 : 1.0);
    ++out.steps;
    return find_escape(problem, start, level, run);
  };

  if (squeeze) {
    double hi = options.initial_escape_level.value_or(2.02 * problem.escape_radius());
    if (hi <= d0) hi = d0 * 1.5 + problem.geometry().tolerance();
    const double cap = 2.0 * (problem.box_upper() - problem.box_lower()).norm();
    EscapeResult r = attempt(hi);
    while (r.status != EscapeStatus::kEscaped && hi < cap && out.steps < options.max_steps) {
      hi *= 2.0;
      r = attempt(hi);
    }
    bisect(hi, d0, r, /*escape_above=*/true, options, attempt, out);
  } else {
    double lo = options.initial_escape_level.value_or(0.0);
    if (lo >= d0) lo = 0.0;
    bisect(lo, d0, attempt(lo), /*escape_above=*/false, options, attempt, out);
  }
  out.seconds = since(t0);
  return out;
}

CageCheck crosscheck_cage(const EscapeProblem& problem, const CageClaim& claim, const CrossCheckOptions& options) {
  const auto t0 = Clock::now();
  if (claim.mode != problem.mode()) throw InputError("crosscheck: the claim's mode differs from the problem's");
  if (!(options.eps > 0.0 && options.eps < 1.0)) throw InputError("eps must be in (0, 1)");
  if (!std::isfinite(claim.critical_value)) throw InputError("crosscheck: non-finite critical value");
  CageCheck out;
  out.id = claim.id;
  out.mode = claim.mode;
  out.critical_value = claim.critical_value;
  const double c = claim.critical_value;
  const bool squeeze = claim.mode == LevelMode::kSqueeze;
  out.consistency_level = squeeze ? c * (1.0 - options.eps) : c * (1.0 + options.eps);
  out.tightness_level = squeeze ? c * (1.0 + options.eps) : c * (1.0 - options.eps);

  if (static_cast<int>(claim.representative.size()) != problem.fingers()) {
    out.detail = "representative has the wrong number of fingers";
    out.seconds = since(t0);
    return out;
  }
  const double d_rep = problem.dispersion_of(claim.representative);
  if (!problem.satisfies_level(d_rep, out.consistency_level)) {
    // The set holds no placement at c(1 -/+ eps): test closer to c instead (a stronger claim).
    out.consistency_level = 0.5 * (d_rep + c);
    out.detail = "consistency level moved to the middle of [representative dispersion, critical value]; ";
  }

  std::vector<Placement> starts;
  std::string start_problem;
  if (auto e = problem.placement_problem(claim.representative, out.consistency_level)) {
    start_problem = "representative invalid at the consistency level: " + *e;
  } else {
    starts.push_back(claim.representative);
    std::mt19937_64 rng(options.escape.seed * 7919ULL + static_cast<std::uint64_t>(claim.id));
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double r = problem.geometry().circumradius() * options.perturbation;
    for (int attempt = 0; attempt < 100 * options.perturbed && static_cast<int>(starts.size()) < 1 + options.perturbed;
         ++attempt) {
      Placement x = claim.representative;
      for (auto& p : x) {
        Eigen::VectorXd d(p.size());
        for (Eigen::Index k = 0; k < d.size(); ++k) d[k] = g(rng);
        if (d.norm() > 0.0) p += d.normalized() * (r * u(rng));
      }
      if (problem.placement_problem(x, out.consistency_level)) continue;
      if (!problem.motion_valid(claim.representative, x, out.consistency_level, options.escape.motion_resolution)) continue;
      starts.push_back(std::move(x));
    }
  }

  if (starts.empty()) {
    out.consistency = Verdict::kInconclusive;
    out.detail += start_problem;
  } else {
    out.consistency = Verdict::kPass;
    for (std::size_t j = 0; j < starts.size(); ++j) {
      EscapeOptions run = options.escape;
      run.seed = options.escape.seed + static_cast<std::uint32_t>(j);
      const EscapeResult res = find_escape(problem, starts[j], out.consistency_level, run);
      ++out.consistency_runs;
      if (res.status == EscapeStatus::kEscaped) {
        out.consistency = Verdict::kFail;
        out.counterexample = res.path;
        out.detail += "escape found from start " + std::to_string(j) + " below the claimed critical value; ";
        break;
      }
      if (res.status == EscapeStatus::kInconclusive) {
        out.consistency = Verdict::kInconclusive;
        out.detail += "run " + std::to_string(j) + ": " + res.detail + "; ";
      }
    }
  }

  if (auto e = problem.placement_problem(claim.representative, out.tightness_level)) {
    out.tightness = Verdict::kInconclusive;
    out.detail += "representative invalid at the tightness level: " + *e;
  } else {
    // Sampling finds a narrow passage late or by luck: retry with fresh
    // seeds and doubled budgets (only cages not yet shown tight pay for it),
    // every other run with RRT: growing one tree from the start with a goal
    // bias found escapes through the saws' and the snake's sequences of
    // bottlenecks that RRTConnect's goal tree (rooted all over the huge
    // escape set) did not, in a fraction of the time.
    // A kept formation (robust caging) escapes along corridors RRT follows
    // best (measured on the maze: see the robust crosscheck's note): RRT first.
    const int rrt_turn = problem.dispersion().formation.empty() ? 1 : 0;
    // n fingers search a 2n- or 3n-dimensional space: each tightness run gets
    // (n / 2)^2 the two-finger budget (the star's 3-finger adj2 cages: 43 of
    // 63 shown tight at 0.5 s per run, 56 at 1.5 s).
    const double room = std::max(1.0, std::pow(problem.fingers() / 2.0, 2.0));
    EscapeResult res;
    for (int k = 0; k < std::max(1, options.tightness_runs); ++k) {
      EscapeOptions run = options.escape;
      if (k % 2 == rrt_turn) run.planner = "RRT";
      run.seed = options.escape.seed + 1000u + static_cast<std::uint32_t>(k);
      run.time_limit = options.escape.time_limit * std::ldexp(1.0, k) * room;
      if (run.max_iterations > 0)
        run.max_iterations = static_cast<std::uint64_t>(std::ceil(static_cast<double>(run.max_iterations) * room));
      res = find_escape(problem, claim.representative, out.tightness_level, run);
      ++out.tightness_runs;
      if (res.status == EscapeStatus::kEscaped) break;
    }
    if (res.status == EscapeStatus::kEscaped) {
      out.tightness = Verdict::kPass;
      out.tightness_path = res.path;
    } else if (res.status == EscapeStatus::kNotFound) {
      out.tightness = Verdict::kFail;
      out.detail += "no escape found at the tightness level (sampling is incomplete: a warning)";
    } else {
      out.tightness = Verdict::kInconclusive;
      out.detail += "tightness run: " + res.detail;
    }
  }
  out.seconds = since(t0);
  return out;
}

}  // namespace caging::planners
