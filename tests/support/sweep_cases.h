#pragma once
// A table of random-cell sweeps (random_cells.h) checked the same way by the
// fast and the heavy convex-solver suites: the fast path never fails, Ipopt
// at most one cell in 20.
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "support/random_cells.h"

namespace caging::testing {

struct SweepCase {
  const char* name;  ///< dispersion
  int n, w, count;   ///< fingers, dimension, cells
  bool maxdist;      ///< with a random maximum distance
};

/// Runs and checks every case; returns the number of cells swept.
inline int check_sweeps(const std::vector<SweepCase>& cases, std::mt19937& rng) {
  int total = 0;
  for (const SweepCase& c : cases) {
    const Sweep s = sweep(c.name, c.n, c.w, c.count, rng, c.maxdist);
    total += c.count;
    EXPECT_EQ(s.fast_failed, 0) << c.name;
    EXPECT_LE(s.ipopt_failed, c.count / 20) << c.name << " n=" << c.n << " w=" << c.w;
    std::printf("%-8s n=%d w=%d maxdist=%d: %d agree, worst |diff| %.2e, ipopt failures %d\n", c.name, c.n, c.w,
                c.maxdist ? 1 : 0, s.agree, s.worst, s.ipopt_failed);
  }
  return total;
}

}  // namespace caging::testing
