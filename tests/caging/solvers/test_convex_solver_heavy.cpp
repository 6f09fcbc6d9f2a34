// The big random sweep of the convex solver against Ipopt (ctest label
// `heavy`; several minutes): about 9000 cells.
#include <random>

#include <gtest/gtest.h>

#include "support/random_cells.h"

namespace caging {
namespace {

TEST(ConvexSolverHeavy, RandomCellsAgreeWithIpopt) {
  std::mt19937 rng(31);
  struct Case {
    const char* name;
    int n, w, count;
    bool maxdist;
  };
  const std::vector<Case> cases{
      {"adj2", 2, 2, 1000, false},   {"adj2", 3, 2, 1500, false},  {"adj2", 4, 2, 1000, false},
      {"adj2", 2, 3, 800, false},    {"adj2", 3, 3, 800, false},   {"adj2", 5, 3, 300, false},
      {"maxpair", 3, 2, 500, false}, {"adjmax", 4, 2, 400, false}, {"maxpair", 3, 3, 400, false},
      {"ring1", 3, 2, 400, false},   {"lattice", 4, 2, 400, false}, {"adj2", 3, 2, 600, true},
      {"maxpair", 3, 2, 300, true},  {"ring1", 4, 2, 200, true},
  };
  for (const Case& c : cases) {
    const testing::Sweep s = testing::sweep(c.name, c.n, c.w, c.count, rng, c.maxdist);
    EXPECT_EQ(s.fast_failed, 0) << c.name;
    EXPECT_LE(s.ipopt_failed, c.count / 20) << c.name << " n=" << c.n << " w=" << c.w;
    std::printf("%-8s n=%d w=%d maxdist=%d: %d agree, worst |diff| %.2e, ipopt failures %d\n", c.name, c.n, c.w,
                c.maxdist ? 1 : 0, s.agree, s.worst, s.ipopt_failed);
  }
}

}  // namespace
}  // namespace caging
