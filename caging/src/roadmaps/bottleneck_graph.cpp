#include "caging/roadmaps/bottleneck_graph.h"

#include "caging/support/disjoint_sets.h"

#include <algorithm>
#include <functional>
#include <numeric>
#include <utility>

namespace caging {

BottleneckSolution solve_bottleneck(const BottleneckGraph& graph, double tolerance) {
  const int n = graph.vertex_count();
  BottleneckSolution out;
  out.critical.assign(n, std::numeric_limits<double>::infinity());
  out.set_of_vertex.assign(n, -1);

  // Compressed adjacency (neighbour, weight). It is scratch memory reused by
  // the thread's next solve: the roadmaps have tens of thousands of edges,
  // and above glibc's mmap threshold a fresh buffer is returned to the kernel
  // when freed, so touching it again costs a page fault per 4 KiB.
  struct Arc {
    int to;
    double weight;
  };
  thread_local std::vector<int> offset, fill;
  thread_local std::vector<Arc> adjacent;
  offset.assign(n + 1, 0);
  for (const auto& e : graph.edges) {
    ++offset[e.u + 1];
    ++offset[e.v + 1];
  }
  for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
  adjacent.resize(offset[n]);
  fill.assign(offset.begin(), offset.end() - 1);
  for (const auto& e : graph.edges) {
    adjacent[fill[e.u]++] = {e.v, e.weight};
    adjacent[fill[e.v]++] = {e.u, e.weight};
  }

  // Lazy binary heap of (critical value, vertex), its storage reused too.
  // The minimax values are maxima of inputs, so they do not depend on the
  // order in which equal keys leave the heap.
  using Entry = std::pair<double, int>;
  thread_local std::vector<Entry> heap;
  heap.clear();
  const auto later = std::greater<Entry>();
  for (int i = 0; i < n; ++i) {
    if (graph.exit[i]) {
      out.critical[i] = graph.value[i];
      heap.push_back({graph.value[i], i});
    }
  }
  std::make_heap(heap.begin(), heap.end(), later);
  std::vector<char> done(n, 0);
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), later);
    const auto [c, u] = heap.back();
    heap.pop_back();
    if (done[u] || c != out.critical[u]) continue;
    done[u] = 1;
    for (int k = offset[u]; k < offset[u + 1]; ++k) {
      const auto [v, weight] = adjacent[k];
      const double candidate = std::max({c, weight, graph.value[v]});
      if (candidate < out.critical[v]) {
        out.critical[v] = candidate;
        heap.push_back({candidate, v});
        std::push_heap(heap.begin(), heap.end(), later);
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
  // Keep at most a few MiB of scratch per thread.
  constexpr std::size_t kKeptArcs = std::size_t{1} << 18;
  if (adjacent.capacity() > kKeptArcs) std::vector<Arc>().swap(adjacent);
  if (offset.capacity() > kKeptArcs) std::vector<int>().swap(offset), std::vector<int>().swap(fill);
  if (heap.capacity() > kKeptArcs) std::vector<Entry>().swap(heap);
  return out;
}

}  // namespace caging
