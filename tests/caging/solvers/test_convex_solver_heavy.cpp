// The big random sweep of the convex solver against Ipopt (ctest label
// `heavy`; several minutes): about 9000 cells.
#include <random>

#include <gtest/gtest.h>

#include "support/sweep_cases.h"

namespace caging {
namespace {

TEST(ConvexSolverHeavy, RandomCellsAgreeWithIpopt) {
  std::mt19937 rng(31);
  const std::vector<testing::SweepCase> cases{
      {"adj2", 2, 2, 1000, false},   {"adj2", 3, 2, 1500, false},  {"adj2", 4, 2, 1000, false},
      {"adj2", 2, 3, 800, false},    {"adj2", 3, 3, 800, false},   {"adj2", 5, 3, 300, false},
      {"maxpair", 3, 2, 500, false}, {"adjmax", 4, 2, 400, false}, {"maxpair", 3, 3, 400, false},
      {"ring1", 3, 2, 400, false},   {"lattice", 4, 2, 400, false}, {"adj2", 3, 2, 600, true},
      {"maxpair", 3, 2, 300, true},  {"ring1", 4, 2, 200, true},
  };
  (void)testing::check_sweeps(cases, rng);
}

}  // namespace
}  // namespace caging
