#include "caging/bottleneck_graph.h"

#include "caging/disjoint_sets.h"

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

  // Compressed adjacency by edge index (4 bytes an entry: the roadmaps have
  // tens of thousands of edges, and fresh memory costs page faults).
  // The adjacency is scratch memory reused by the thread's next solve: above
  // glibc's mmap threshold (a few 10^4 edges) a fresh buffer is returned to
  // the kernel when freed, and touching it again costs a page fault per 4 KiB.
  thread_local std::vector<int> offset, incident;
  offset.assign(n + 1, 0);
  for (const auto& e : graph.edges) {
    ++offset[e.u + 1];
    ++offset[e.v + 1];
  }
  for (int i = 0; i < n; ++i) offset[i + 1] += offset[i];
  incident.resize(offset[n]);
  {
    std::vector<int> fill(offset.begin(), offset.end() - 1);
    for (int k = 0; k < static_cast<int>(graph.edges.size()); ++k) {
      incident[fill[graph.edges[k].u]++] = k;
      incident[fill[graph.edges[k].v]++] = k;
    }
  }

  // Indexed binary heap on the critical values (decrease-key, at most n
  // entries). The minimax values are maxima of inputs, so they do not depend
  // on the order in which equal keys leave the heap.
  std::vector<int> heap;
  std::vector<int> position(n, -1);  // -1: never queued, -2: done
  auto less = [&](int a, int b) {
    return out.critical[a] < out.critical[b] || (out.critical[a] == out.critical[b] && a < b);
  };
  auto sift_up = [&](std::size_t i) {
    const int v = heap[i];
    while (i > 0) {
      const std::size_t parent = (i - 1) / 2;
      if (!less(v, heap[parent])) break;
      heap[i] = heap[parent];
      position[heap[i]] = static_cast<int>(i);
      i = parent;
    }
    heap[i] = v;
    position[v] = static_cast<int>(i);
  };
  auto sift_down = [&](std::size_t i) {
    const int v = heap[i];
    for (;;) {
      std::size_t child = 2 * i + 1;
      if (child >= heap.size()) break;
      if (child + 1 < heap.size() && less(heap[child + 1], heap[child])) ++child;
      if (!less(heap[child], v)) break;
      heap[i] = heap[child];
      position[heap[i]] = static_cast<int>(i);
      i = child;
    }
    heap[i] = v;
    position[v] = static_cast<int>(i);
  };
  for (int i = 0; i < n; ++i) {
    if (graph.exit[i]) {
      out.critical[i] = graph.value[i];
      heap.push_back(i);
      sift_up(heap.size() - 1);
    }
  }
  while (!heap.empty()) {
    const int u = heap.front();
    position[u] = -2;
    heap.front() = heap.back();
    heap.pop_back();
    if (!heap.empty()) sift_down(0);
    const double c = out.critical[u];
    for (int k = offset[u]; k < offset[u + 1]; ++k) {
      const auto& e = graph.edges[incident[k]];
      const int v = e.u == u ? e.v : e.u;
      if (position[v] == -2) continue;
      const double candidate = std::max({c, e.weight, graph.value[v]});
      if (candidate < out.critical[v]) {
        out.critical[v] = candidate;
        if (position[v] < 0) {
          heap.push_back(v);
          sift_up(heap.size() - 1);
        } else {
          sift_up(static_cast<std::size_t>(position[v]));
        }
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
  constexpr std::size_t kKeptScratch = std::size_t{1} << 20;
  if (incident.capacity() > kKeptScratch) std::vector<int>().swap(incident);
  if (offset.capacity() > kKeptScratch) std::vector<int>().swap(offset);
  return out;
}

}  // namespace caging
