#include "caging/bottleneck_graph.h"

#include "caging/disjoint_sets.h"

#include <algorithm>
#include <functional>
#include <numeric>
#include <queue>
#include <utility>

namespace caging {

BottleneckSolution solve_bottleneck(const BottleneckGraph& graph, double tolerance) {
  const int n = graph.vertex_count();
  BottleneckSolution out;
  out.critical.assign(n, std::numeric_limits<double>::infinity());
  out.set_of_vertex.assign(n, -1);

  // Compressed adjacency.
  std::vector<int> offset(n + 1, 0);
  for (const auto& e : graph.edges) {
    ++offset[e.u + 1];
    ++offset[e.v + 1];
  }
  for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
  std::vector<std::pair<int, double>> adjacent(offset[n]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (const auto& e : graph.edges) {
      adjacent[fill[e.u]++] = {e.v, e.weight};
      adjacent[fill[e.v]++] = {e.u, e.weight};
    }
  }

  using Entry = std::pair<double, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (int i = 0; i < n; ++i) {
    if (graph.exit[i]) {
      out.critical[i] = graph.value[i];
      heap.push({graph.value[i], i});
    }
  }
  std::vector<char> done(n, 0);
  while (!heap.empty()) {
    const auto [c, u] = heap.top();
    heap.pop();
    if (done[u] || c != out.critical[u]) continue;
    done[u] = 1;
    for (int k = offset[u]; k < offset[u + 1]; ++k) {
      const auto [v, w] = adjacent[k];
      const double candidate = std::max({c, w, graph.value[v]});
      if (candidate < out.critical[v]) {
        out.critical[v] = candidate;
        heap.push({candidate, v});
      }
    }
  }

  // Two caging vertices are in one solution set when the edge between them
  // stays strictly below their (then equal) critical value (Propositions 1, 11).
  DisjointSets sets(n);
  const bool any_excluded = !graph.excluded.empty(), any_blocked = !graph.edge_joins.empty();
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    if (any_excluded && (graph.excluded[e.u] || graph.excluded[e.v])) continue;
    if (any_blocked && !graph.edge_joins[k]) continue;
    if (e.weight < out.critical[e.u] - tolerance && e.weight < out.critical[e.v] - tolerance) sets.unite(e.u, e.v);
  }
  std::vector<int> label(n, -1);
  for (int i = 0; i < n; ++i) {
    if (any_excluded && graph.excluded[i]) continue;
    if (!(graph.value[i] < out.critical[i] - tolerance) || out.critical[i] == std::numeric_limits<double>::infinity()) continue;
    const int root = sets.find(i);
    if (label[root] < 0) label[root] = out.set_count++;
    out.set_of_vertex[i] = label[root];
  }
  return out;
}

}  // namespace caging
