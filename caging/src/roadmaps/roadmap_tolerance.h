#pragma once
// The roadmaps work in normalized units (the object lies in the unit ball):
// critical values that agree to this much are taken as equal, in the
// two-finger and the n-finger roadmaps alike (see solve_bottleneck).

namespace caging::internal {

inline constexpr double kRoadmapTolerance = 1e-9;

}  // namespace caging::internal
