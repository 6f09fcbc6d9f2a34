#include "caging/roadmaps/bottleneck_graph.h"

#include "caging/support/disjoint_sets.h"

#include <algorithm>
#include <cmath>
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

DescentStates descent_states(const BottleneckGraph& graph, const BottleneckSolution& solution, double tolerance) {
  const int n = graph.vertex_count();
  const auto& set = solution.set_of_vertex;
  const auto& f = graph.value;
  auto inside = [&](std::size_t k) {  // an edge of one solution set that may join it
    const auto& e = graph.edges[k];
    return set[e.u] >= 0 && set[e.u] == set[e.v] && (graph.edge_joins.empty() || graph.edge_joins[k]);
  };
  // Plateaus: vertices joined by an edge at their common value.
  DisjointSets plateau(n);
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    const auto& e = graph.edges[k];
    if (inside(k) && std::abs(e.weight - f[e.u]) <= tolerance && std::abs(e.weight - f[e.v]) <= tolerance)
      plateau.unite(e.u, e.v);
  }
  // Descents between plateaus, from a vertex whose least point lies on the
  // intersection: arcs (from, to) of plateau roots, sorted, as offsets.
  std::vector<std::pair<int, int>> arcs;
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    if (!inside(k)) continue;
    const auto& e = graph.edges[k];
    for (const auto& [from, to] : {std::pair{e.u, e.v}, std::pair{e.v, e.u}})
      if (e.weight <= f[from] + tolerance && f[to] < f[from] - tolerance)
        arcs.emplace_back(plateau.find(from), plateau.find(to));
  }
  std::sort(arcs.begin(), arcs.end());
  arcs.erase(std::unique(arcs.begin(), arcs.end()), arcs.end());
  std::vector<int> first(n + 1, 0);  // plateau r's arcs: arcs[first[r] .. first[r + 1])
  for (const auto& a : arcs) ++first[a.first + 1];
  for (int i = 0; i < n; ++i) first[i + 1] += first[i];
  auto descents = [&](int r) { return first[r + 1] - first[r]; };
  // Minima and their numbering.
  std::vector<int> lowest(n, -1);  // per plateau root
  for (int v = 0; v < n; ++v) {
    if (set[v] < 0) continue;
    const int r = plateau.find(v);
    if (lowest[r] < 0 || f[v] < f[lowest[r]]) lowest[r] = v;
  }
  std::vector<int> minima;
  for (int r = 0; r < n; ++r)
    if (lowest[r] >= 0 && plateau.find(r) == r && descents(r) == 0) minima.push_back(r);
  std::sort(minima.begin(), minima.end(), [&](int a, int b) {
    const int va = lowest[a], vb = lowest[b];
    if (set[va] != set[vb]) return set[va] < set[vb];
    if (f[va] != f[vb]) return f[va] < f[vb];
    return va < vb;
  });
  DescentStates out;
  std::vector<int> reached(n, DescentStates::kNotCaging);  // per plateau root
  for (std::size_t i = 0; i < minima.size(); ++i) {
    reached[minima[i]] = static_cast<int>(i);
    out.minimum_vertex.push_back(lowest[minima[i]]);
    out.minimum_set.push_back(set[lowest[minima[i]]]);
  }
  // The minima each plateau reaches: depth first with memo; a cycle (values
  // that drift within the tolerance along a plateau) counts as several.
  constexpr int kOpen = -3;
  std::vector<std::pair<int, int>> stack;  // (plateau, its next arc)
  for (int r = 0; r < n; ++r) {
    if (lowest[r] < 0 || plateau.find(r) != r || reached[r] != DescentStates::kNotCaging) continue;
    stack.assign(1, {r, first[r]});
    reached[r] = kOpen;
    while (!stack.empty()) {
      auto& [p, next] = stack.back();
      if (next < first[p + 1]) {
        const int q = arcs[static_cast<std::size_t>(next++)].second;
        if (reached[q] == DescentStates::kNotCaging) {
          reached[q] = kOpen;
          stack.emplace_back(q, first[q]);
        }
        continue;
      }
      int only = DescentStates::kNotCaging;
      for (int k = first[p]; k < first[p + 1]; ++k) {
        const int q = arcs[static_cast<std::size_t>(k)].second;
        const int m = reached[q] == kOpen ? DescentStates::kSeveral : reached[q];
        only = only == DescentStates::kNotCaging || only == m ? m : DescentStates::kSeveral;
      }
      reached[p] = only;
      stack.pop_back();
    }
  }
  out.minimum_of_vertex.assign(n, DescentStates::kNotCaging);
  for (int v = 0; v < n; ++v)
    if (set[v] >= 0) out.minimum_of_vertex[v] = reached[plateau.find(v)];
  return out;
}

}  // namespace caging
