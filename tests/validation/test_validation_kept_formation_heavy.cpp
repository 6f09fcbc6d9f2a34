// Kept formations on the maze (label heavy): the robust p = 2 sets of the
// README's formation (the 8 of best quality) and the combined sets of the
// README's formation (lambda 0.5, lower 0), within tolerance and exceeded on
// both engines. Prints per cage the counts and the trials per CPU second
// (validation/README.md, "Kept formations: measured"). Trials per engine:
// CAGING_VALIDATION_TRIALS (default 10).
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/solvers/formation_dispersion.h"
#include "caging/validation/validation.h"
#include "support/test_shapes.h"
#include "validation/physics_trials.h"

namespace caging::validation {
namespace {

using test::ci_trials;

struct Tally {
  int cages = 0, untestable = 0, within_trials = 0, within_escapes = 0, exceeded_trials = 0, exceeded_escapes = 0;
  int invalid = 0, controls_escaping = 0, controls_mostly_escaping = 0;
  double cpu_seconds = 0.0;
  std::vector<std::string> reasons;
};

// Both experiments on both engines for one cage, counted into `tally`.
void run_cage(const Object& o, int id, const CageSpec& spec, int trials, Tally& tally) {
  ProtocolOptions opt;
  opt.trials = trials;
  const std::clock_t begin = std::clock();
  try {
    const Validation within(o, spec, opt);
    opt.exceed = true;
    const Validation exceeded(o, spec, opt);
    ++tally.cages;
    bool escaped = false, mostly = true;
    for (Engine e : test::kEngines) {
      const EngineResult w = within.run(e), x = exceeded.run(e);
      std::printf("set %d %s: within %d/%d escapes (%d invalid, max %.4g <= bound %.4g), exceeded %d/%d (%d invalid, %d paths)\n",
                  id, to_string(e), w.escapes, w.trials, w.invalid,
                  w.per_trial.empty() ? 0.0 : std::max_element(w.per_trial.begin(), w.per_trial.end(),
                                                                [](const TrialResult& a, const TrialResult& b) {
                                                                  return a.max_dispersion < b.max_dispersion;
                                                                })->max_dispersion,
                  within.setup().bound, x.escapes, x.trials, x.invalid, exceeded.setup().control_paths);
      for (const auto& t : w.per_trial)
        if (t.invalid) std::printf("  within trial %d invalid: %s\n", t.trial, t.failure.c_str());
      EXPECT_EQ(w.escapes, 0) << "set " << id << " " << to_string(e);
      tally.within_trials += w.trials;
      tally.within_escapes += w.escapes;
      tally.exceeded_trials += x.trials;
      tally.exceeded_escapes += x.escapes;
      tally.invalid += w.invalid + x.invalid;
      escaped = escaped || x.escapes > 0;
      mostly = mostly && 2 * x.escapes > x.trials;
    }
    tally.controls_escaping += escaped;
    tally.controls_mostly_escaping += mostly;
  } catch (const UntestableCage& e) {
    ++tally.untestable;
    tally.reasons.push_back("set " + std::to_string(id) + ": " + e.what());
    std::printf("set %d untestable: %s\n", id, e.what());
  }
  tally.cpu_seconds += static_cast<double>(std::clock() - begin) / CLOCKS_PER_SEC;
}

void print_tally(const std::string& what, const Tally& t) {
  std::printf("%s: %d cages run, %d untestable; within escapes %d of %d trials; exceeded escapes %d of %d trials, "
              "control escaped in %d of %d cages (most trials in %d); invalid %d; %.1f trials per CPU second\n",
              what.c_str(), t.cages, t.untestable, t.within_escapes, t.within_trials, t.exceeded_escapes,
              t.exceeded_trials, t.controls_escaping, t.cages, t.controls_mostly_escaping, t.invalid,
              (t.within_trials + t.exceeded_trials) / std::max(t.cpu_seconds, 1e-9));
  for (const auto& r : t.reasons) std::printf("  untestable %s\n", r.c_str());
}

TEST(KeptFormationValidationHeavy, TheMazesRobustSetsP2) {
  const Object o = test::canonical("maze.json");
  RobustOptions options;
  options.formation.points = {Eigen::Vector2d(0.8, 1.8), Eigen::Vector2d(4.2, 1.8)};
  options.norm = DeformationNorm::kTwo;
  const RobustCaging robust(o, options);
  std::vector<RobustSolutionSet> sets = robust.result().solution_sets;
  std::printf("maze robust p = 2: %zu sets\n", sets.size());
  std::stable_sort(sets.begin(), sets.end(), [](const auto& a, const auto& b) { return a.quality > b.quality; });
  if (sets.size() > 8) sets.resize(8);
  Tally tally;
  for (const auto& s : sets) {
    CageSpec spec;
    spec.critical_value = s.tolerance;
    spec.placement = s.representative;
    spec.deformation = DeformationTolerance{options.formation, options.norm, {}};
    run_cage(o, s.id, spec, ci_trials(10), tally);
  }
  print_tally("maze robust p=2 (8 best)", tally);
  EXPECT_EQ(tally.within_escapes, 0);
  EXPECT_GT(tally.cages, 0);
  EXPECT_GE(10 * tally.controls_escaping, 9 * tally.cages);  // the control shows escapes in >= 90 % of the cages
}

TEST(KeptFormationValidationHeavy, TheMazesCombinedSets) {
  const Object o = test::canonical("maze.json");
  CombinedOptions options;
  options.formation = {Eigen::Vector2d(6, 4.6), Eigen::Vector2d(4.6, 4.4)};
  options.lambda = 0.5;
  options.lower = 0.0;
  const CombinedCaging combined(o, options);
  const auto& sets = combined.result().solution_sets;
  std::printf("maze combined (lambda 0.5, lower 0): %zu sets\n", sets.size());
  DispersionInterval interval;
  interval.dispersion =
      std::make_shared<const QuadraticDispersion>(QuadraticDispersion::formation(options.formation, options.lambda));
  interval.lower = options.lower;
  interval.formation = options.formation;
  Tally tally;
  for (const auto& s : sets) {
    CageSpec spec;
    spec.critical_value = s.critical_value;
    spec.placement = s.representative;
    spec.interval = interval;
    run_cage(o, s.id, spec, ci_trials(10), tally);
  }
  print_tally("maze combined", tally);
  EXPECT_EQ(tally.within_escapes, 0);
  EXPECT_GT(tally.cages, 0);
  EXPECT_GE(10 * tally.controls_escaping, 9 * tally.cages);  // the control shows escapes in >= 90 % of the cages
}

}  // namespace
}  // namespace caging::validation
