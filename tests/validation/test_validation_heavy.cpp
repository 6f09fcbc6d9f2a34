// The physics protocol on canonical objects, smaller than the 200-trial runs
// of `caging validate` (label heavy): every cage of star, saw_k3 and the
// hexagon, and culled sets 0-1, within tolerance and exceeded, both engines.
// Zero escapes and zero invalid trials within tolerance, the exceeded control
// escapes in most cages, and the culled box's control follows a searched path
// out. Trials per engine: CAGING_VALIDATION_TRIALS (default 8).
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/geometry/loaders.h"
#include "caging/validation/validation.h"

namespace caging::validation {
namespace {

int trials() {
  if (const char* s = std::getenv("CAGING_VALIDATION_TRIALS")) return std::max(1, std::atoi(s));
  return 8;
}

Object canonical(const std::string& name) {
  return load_object(std::string(CAGING_SOURCE_DIR) + "/scenes/objects/" + name);
}

struct Tally {
  int cages = 0, untestable = 0, within_escapes = 0, invalid = 0, control_escaping = 0, differ_within = 0;
};

void validate_object(const std::string& name, int max_sets, Tally& tally) {
  const Object o = canonical(name);
  const TwoFingerCaging caging(o);
  int n = 0;
  for (const auto& s : caging.result().solution_sets) {
    if (n++ >= max_sets) break;
    const CageSpec spec{s.mode == CageMode::kSqueeze ? Mode::kSqueeze : Mode::kStretch, s.critical_value,
                        s.representative};
    ProtocolOptions opt;
    opt.trials = trials();
    try {
      const Validation within(o, spec, opt);
      opt.exceed = true;
      const Validation exceeded(o, spec, opt);
      ++tally.cages;
      bool escaped = false;
      std::vector<EngineResult> w;
      for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
        w.push_back(within.run(e));
        const EngineResult x = exceeded.run(e);
        std::cout << name << " set " << s.id << " " << to_string(e) << ": within " << w.back().escapes << "/"
                  << w.back().trials << " escapes, " << w.back().invalid << " invalid; exceeded " << x.escapes
                  << " escapes, " << x.invalid << " invalid\n";
        tally.within_escapes += w.back().escapes;
        tally.invalid += w.back().invalid + x.invalid;
        escaped = escaped || x.escapes > 0;
        EXPECT_EQ(w.back().escapes, 0) << name << " set " << s.id << " " << to_string(e);
        EXPECT_EQ(w.back().invalid, 0) << name << " set " << s.id << " " << to_string(e);
      }
      for (std::size_t i = 0; i < w[0].per_trial.size(); ++i)
        tally.differ_within += w[0].per_trial[i].escaped != w[1].per_trial[i].escaped;
      tally.control_escaping += escaped;
    } catch (const UntestableCage& e) {
      ++tally.untestable;
      std::cout << name << " set " << s.id << ": " << e.what() << "\n";
    }
  }
}

TEST(ValidationHeavy, CanonicalObjects) {
  Tally t;
  validate_object("star.json", 100, t);
  validate_object("saw_k3.json", 100, t);
  validate_object("hexagon.off", 100, t);
  validate_object("culled.off", 2, t);
  std::cout << "cages " << t.cages << ", untestable " << t.untestable << ", within escapes " << t.within_escapes
            << ", invalid " << t.invalid << ", controls escaping " << t.control_escaping << "\n";
  EXPECT_EQ(t.cages, 14 + 4 + 1 + 2);
  EXPECT_EQ(t.within_escapes, 0);
  EXPECT_EQ(t.differ_within, 0);
  EXPECT_GT(2 * t.control_escaping, t.cages);
}

TEST(ValidationHeavy, CulledControlFollowsASearchedPathOut) {
  // The culled box's squeezing cage: fingers straddle a 0.5-thick wall; the
  // escape goes along the wall and around the rim of the top hole (distance
  // sqrt(0.5) = c). The control (fingers up to 1.75 c) searches that path once
  // per validation (translation and rotation moves of the formation) and the
  // object leaves.
  const Object o = canonical("culled.off");
  const TwoFingerCaging caging(o);
  const auto& s = caging.result().solution_sets.front();
  ProtocolOptions opt;
  opt.trials = trials();
  opt.exceed = true;
  const Validation v(o, CageSpec{Mode::kSqueeze, s.critical_value, s.representative}, opt);
  for (Engine e : {Engine::kMuJoCo, Engine::kBullet}) {
    const EngineResult r = v.run(e);
    int followed = 0;
    for (const auto& t : r.per_trial) followed += t.control_path;
    EXPECT_EQ(followed, r.trials) << to_string(e);
    EXPECT_GT(2 * r.escapes, r.trials) << to_string(e);
    EXPECT_EQ(r.invalid, 0) << to_string(e);
  }
}

}  // namespace
}  // namespace caging::validation
