#pragma once
// Internal: the order in which solution sets are reported.
#include <algorithm>
#include <numeric>
#include <vector>

#include "caging/roadmaps/two_finger.h"

namespace caging::internal {

/// Indices of `sets` by decreasing quality, then decreasing critical value,
/// then increasing `tie` (a roadmap vertex), so the order is deterministic.
/// Set: anything with `quality` and `critical_value` (SolutionSet, CombinedSolutionSet).
template <class Set>
std::vector<int> report_order(const std::vector<Set>& sets, const std::vector<long>& tie) {
  std::vector<int> order(sets.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int i, int j) {
    if (sets[i].quality != sets[j].quality) return sets[i].quality > sets[j].quality;
    if (sets[i].critical_value != sets[j].critical_value) return sets[i].critical_value > sets[j].critical_value;
    return tie[i] < tie[j];
  });
  return order;
}

}  // namespace caging::internal
