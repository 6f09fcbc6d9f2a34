#pragma once
// Runs the n-finger roadmap on a chosen kind of cells and compares outcomes
// (shared by the cover suites).
#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "caging/roadmaps/n_finger_caging.h"

namespace caging::test {

struct Outcome {
  std::vector<double> critical;
  std::vector<double> representative;
  CageStats stats;
};

inline Outcome solve(const Object& o, NFingerOptions options, SqueezeCells cells) {
  options.cells = cells;
  const NFingerCaging caging(o, options);
  Outcome r;
  for (const auto& s : caging.result().solution_sets) {
    r.critical.push_back(s.critical_value);
    r.representative.push_back(s.representative_dispersion);
    // Every reported cage is caging at its own representative.
    const auto q = caging.query(s.representative);
    EXPECT_TRUE(q.caged);
    if (q.caged) {
      EXPECT_EQ(*q.solution_set, s.id);
    }
  }
  std::sort(r.critical.begin(), r.critical.end());
  std::sort(r.representative.begin(), r.representative.end());
  r.stats = caging.result().stats;
  EXPECT_EQ(caging.numerical_failures(), 0);
  return r;
}

inline void expect_same(const Outcome& a, const Outcome& b, const std::string& what) {
  ASSERT_EQ(a.critical.size(), b.critical.size()) << what;
  for (std::size_t i = 0; i < a.critical.size(); ++i) {
    EXPECT_NEAR(a.critical[i], b.critical[i], 1e-7 * std::max(1.0, b.critical[i])) << what;
    EXPECT_NEAR(a.representative[i], b.representative[i], 1e-7 * std::max(1.0, b.representative[i])) << what;
  }
}

}  // namespace caging::test
