#pragma once
// Shared by the physics-validation suites: the trial count in CI, the
// roadmap's solution sets as cages to validate (the roadmap is allowed in
// tests, never in the validation library), one line per engine result, two
// trials compared field by field, and every cage of an object run within
// tolerance and exceeded on both engines.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/solvers/finger_constraints.h"
#include "caging/validation/validation.h"

namespace caging::test {

inline constexpr std::array<validation::Engine, 2> kEngines{validation::Engine::kMuJoCo, validation::Engine::kBullet};

/// Trials per engine: `fallback`, or CAGING_VALIDATION_TRIALS when set.
inline int ci_trials(int fallback) {
  if (const char* s = std::getenv("CAGING_VALIDATION_TRIALS")) return std::max(1, std::atoi(s));
  return fallback;
}

/// A solution set as a cage; `dispersion` null for the two-finger distance.
inline validation::CageSpec cage_spec(const SolutionSet& s,
                                      std::shared_ptr<const Dispersion> dispersion = nullptr) {
  validation::CageSpec spec;
  spec.mode = s.mode == CageMode::kSqueeze ? validation::Mode::kSqueeze : validation::Mode::kStretch;
  spec.critical_value = s.critical_value;
  spec.placement = s.representative;
  spec.dispersion = std::move(dispersion);
  return spec;
}

/// Two-finger solution set `id` of an object.
inline validation::CageSpec cage_of(const Object& o, int id) {
  const TwoFingerCaging caging(o);
  for (const auto& s : caging.result().solution_sets)
    if (s.id == id) return cage_spec(s);
  ADD_FAILURE() << "no solution set " << id;
  return {};
}

/// A finger constraint of `kind` on fingers i, j (and k, for a between).
inline FingerConstraint finger_constraint(FingerConstraint::Kind kind, int i, int j, double distance, int k = -1) {
  FingerConstraint c;
  c.kind = kind;
  c.i = i;
  c.j = j;
  c.k = k;
  c.distance = distance;
  return c;
}

/// A cage to validate, with the id of its solution set.
struct NumberedCage {
  int id = 0;
  validation::CageSpec spec;
};

/// The first `max_sets` two-finger solution sets of an object.
inline std::vector<NumberedCage> two_finger_cages(const Object& o, std::size_t max_sets = SIZE_MAX) {
  const TwoFingerCaging caging(o);
  std::vector<NumberedCage> cages;
  for (const auto& s : caging.result().solution_sets) {
    if (cages.size() == max_sets) break;
    cages.push_back({s.id, cage_spec(s)});
  }
  return cages;
}

inline void print(const std::string& what, const validation::Validation& v, const validation::EngineResult& r) {
  std::cout << what << " " << to_string(r.engine) << ": trials " << r.trials << " escapes " << r.escapes << " invalid "
            << r.invalid << " max_pen " << r.max_penetration << " (r " << v.setup().finger_radius << ") contacts/step "
            << r.contacts_per_step << " contact_frac " << r.contact_fraction << " yield " << r.yield_fraction
            << " trials/s " << r.trials_per_second << "\n";
  for (const auto& t : r.per_trial)
    if (t.invalid) std::cout << "  trial " << t.trial << " invalid: " << t.failure << "\n";
}

/// All trials of `v` on both engines (MuJoCo, Bullet), each result printed.
inline std::array<validation::EngineResult, 2> run_engines(const validation::Validation& v, const std::string& what) {
  std::array<validation::EngineResult, 2> results;
  for (std::size_t k = 0; k < kEngines.size(); ++k) {
    results[k] = v.run(kEngines[k]);
    print(what, v, results[k]);
  }
  return results;
}

/// Two runs of one trial (same seed) give the same trial to the bit.
inline void expect_same_trial(const validation::TrialResult& a, const validation::TrialResult& b,
                              const std::string& what) {
  EXPECT_EQ(a.seed, b.seed) << what;
  EXPECT_EQ(a.escaped, b.escaped) << what;
  EXPECT_EQ(a.invalid, b.invalid) << what;
  EXPECT_EQ(a.escape_time, b.escape_time) << what;
  EXPECT_EQ(a.steps, b.steps) << what;
  EXPECT_EQ(a.contacts, b.contacts) << what;
  EXPECT_EQ(a.yield_steps, b.yield_steps) << what;
  EXPECT_EQ(a.max_penetration, b.max_penetration) << what;
  EXPECT_EQ(a.max_dispersion, b.max_dispersion) << what;
  EXPECT_EQ(a.final_position, b.final_position) << what;
}

/// What validate_cages counts over the cages of an object.
struct CageTally {
  int cages = 0;                 ///< validated (not untestable)
  int untestable = 0;
  int within_escapes = 0;        ///< summed over cages and engines
  int within_invalid = 0;
  int exceeded_invalid = 0;
  int controls_escaping = 0;     ///< cages whose exceeded control escaped on some engine
  int controls_mostly_escaping = 0;  ///< (cage, engine) pairs escaping in at least half the exceeded trials
  int differ_within = 0;         ///< within-tolerance trials whose verdict differs between the engines
};

inline CageTally& operator+=(CageTally& sum, const CageTally& t) {
  sum.cages += t.cages;
  sum.untestable += t.untestable;
  sum.within_escapes += t.within_escapes;
  sum.within_invalid += t.within_invalid;
  sum.exceeded_invalid += t.exceeded_invalid;
  sum.controls_escaping += t.controls_escaping;
  sum.controls_mostly_escaping += t.controls_mostly_escaping;
  sum.differ_within += t.differ_within;
  return sum;
}

/// Each cage within tolerance and exceeded, `trials` per engine: within
/// tolerance no escape, no invalid trial and no constraint violated.
inline CageTally validate_cages(const Object& o, const std::vector<NumberedCage>& cages, int trials,
                                const std::string& what) {
  CageTally tally;
  for (const auto& [id, spec] : cages) {
    const std::string name = what + " set " + std::to_string(id);
    validation::ProtocolOptions opt;
    opt.trials = trials;
    try {
      const validation::Validation within(o, spec, opt);
      opt.exceed = true;
      const validation::Validation exceeded(o, spec, opt);
      ++tally.cages;
      const auto w = run_engines(within, name + " within");
      const auto x = run_engines(exceeded, name + " exceeded");
      bool escaped = false;
      for (std::size_t k = 0; k < kEngines.size(); ++k) {
        const std::string where = name + " " + to_string(kEngines[k]);
        EXPECT_EQ(w[k].escapes, 0) << where;
        EXPECT_EQ(w[k].invalid, 0) << where;
        for (const auto& t : w[k].per_trial)
          for (double c : t.max_constraint_violation) EXPECT_LE(c, 1e-9 * within.setup().circumradius) << where;
        tally.within_escapes += w[k].escapes;
        tally.within_invalid += w[k].invalid;
        tally.exceeded_invalid += x[k].invalid;
        tally.controls_mostly_escaping += 2 * x[k].escapes >= x[k].trials;
        escaped = escaped || x[k].escapes > 0;
      }
      tally.controls_escaping += escaped;
      for (std::size_t i = 0; i < w[0].per_trial.size(); ++i)
        tally.differ_within += w[0].per_trial[i].escaped != w[1].per_trial[i].escaped;
    } catch (const validation::UntestableCage& e) {
      ++tally.untestable;
      std::cout << name << " untestable: " << e.what() << "\n";
    }
  }
  std::cout << what << ": cages " << tally.cages << ", untestable " << tally.untestable << ", within escapes "
            << tally.within_escapes << ", invalid " << tally.within_invalid + tally.exceeded_invalid
            << ", controls escaping " << tally.controls_escaping << "\n";
  return tally;
}

}  // namespace caging::test
