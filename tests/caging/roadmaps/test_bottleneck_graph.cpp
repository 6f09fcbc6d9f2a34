#include <cmath>

#include <gtest/gtest.h>

#include "caging/roadmaps/bottleneck_graph.h"

namespace caging {
namespace {

TEST(BottleneckGraph, PathAndPocket) {
  // exit(0) -e 3- a(1) -e 2- b(0.5) ; a -e 5- c(0.2) (a pocket behind a high edge)
  BottleneckGraph g;
  const int exit = g.add_vertex(0.0, true);
  const int a = g.add_vertex(1.0, false);
  const int b = g.add_vertex(0.5, false);
  const int c = g.add_vertex(0.2, false);
  g.edges = {{exit, a, 3.0}, {a, b, 2.0}, {a, c, 5.0}};
  const auto s = solve_bottleneck(g);
  EXPECT_DOUBLE_EQ(s.critical[exit], 0.0);
  EXPECT_DOUBLE_EQ(s.critical[a], 3.0);
  EXPECT_DOUBLE_EQ(s.critical[b], 3.0);
  EXPECT_DOUBLE_EQ(s.critical[c], 5.0);
  // a and b share one set (edge 2 < 3); c is alone (critical 5).
  EXPECT_EQ(s.set_count, 2);
  EXPECT_EQ(s.set_of_vertex[exit], -1);
  EXPECT_EQ(s.set_of_vertex[a], s.set_of_vertex[b]);
  EXPECT_NE(s.set_of_vertex[c], s.set_of_vertex[a]);
}

TEST(BottleneckGraph, EdgeAtCriticalValueDoesNotMerge) {
  // Two pockets meeting at the saddle that is also their way out.
  BottleneckGraph g;
  const int exit = g.add_vertex(0.0, true);
  const int saddle = g.add_vertex(2.0, false);
  const int p = g.add_vertex(1.0, false);
  const int q = g.add_vertex(1.0, false);
  g.edges = {{exit, saddle, 2.0}, {saddle, p, 2.0}, {saddle, q, 2.0 + 1e-12}};
  const auto s = solve_bottleneck(g, 1e-9);
  EXPECT_EQ(s.set_count, 2);
  EXPECT_NE(s.set_of_vertex[p], s.set_of_vertex[q]);
  EXPECT_EQ(s.set_of_vertex[saddle], -1);
}

TEST(BottleneckGraph, UnreachableVertexIsNotACage) {
  BottleneckGraph g;
  g.add_vertex(0.0, true);
  g.add_vertex(1.0, false);
  const auto s = solve_bottleneck(g);
  EXPECT_EQ(s.set_count, 0);
  EXPECT_TRUE(std::isinf(s.critical[1]));
}

}  // namespace
}  // namespace caging
