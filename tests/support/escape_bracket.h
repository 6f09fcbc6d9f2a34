#pragma once
// The independent OMPL checker brackets a reported critical value: no escape
// below it (0.97 times, 1 s budget), one above it (1.1 times, 20 s budget).
// Shared by the suites that cross-check constrained cages.
#include <vector>

#include <gtest/gtest.h>

#include "caging/planners/escape.h"

namespace caging::test {

/// Expects no escape from `start` at 0.97 `critical` and one at 1.1 `critical`;
/// returns the escape path found above (empty when none was).
inline std::vector<planners::Placement> expect_escape_only_above(const planners::EscapeProblem& problem,
                                                                 const planners::Placement& start, double critical) {
  namespace cp = caging::planners;
  cp::EscapeOptions opt;
  opt.time_limit = 1.0;
  opt.max_iterations = 200000;
  opt.seed = 3;
  const auto below = cp::find_escape(problem, start, 0.97 * critical, opt);
  EXPECT_EQ(below.status, cp::EscapeStatus::kNotFound) << below.detail;
  opt.time_limit = 20.0;
  opt.max_iterations = 2000000;
  const auto above = cp::find_escape(problem, start, 1.1 * critical, opt);
  EXPECT_EQ(above.status, cp::EscapeStatus::kEscaped) << above.detail;
  return above.path;
}

}  // namespace caging::test
