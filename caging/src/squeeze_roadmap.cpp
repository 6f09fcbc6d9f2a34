#include "caging/squeeze_roadmap.h"

#include <algorithm>
#include <deque>
#include <unordered_set>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

namespace caging {
namespace {

// Runs body(i) for i in [0, n), on `threads` threads; results go to slots
// indexed by i, so the outcome does not depend on the thread count.
template <class Body>
void for_each_index(std::size_t n, int threads, const Body& body) {
  if (threads <= 1 || n < 64) {
    for (std::size_t i = 0; i < n; ++i) body(i);
    return;
  }
  tbb::task_arena arena(threads);
  arena.execute([&] { tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { body(i); }); });
}

}  // namespace

template <int D>
std::size_t SqueezeRoadmap<D>::KeyHash::operator()(const Key& k) const noexcept {
  std::size_t h = 1469598103934665603ull;
  for (int v : k) h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ull;
  return h;
}

template <int D>
typename SqueezeRoadmap<D>::Key SqueezeRoadmap<D>::canonical(const Key& key) const {
  Key best = key;
  Key permuted(key.size());
  for (const auto& p : problem_.symmetries) {
    for (std::size_t i = 0; i < key.size(); ++i) permuted[i] = key[p[i]];
    if (permuted < best) best = permuted;
  }
  return best;
}

template <int D>
SqueezeRoadmap<D>::SqueezeRoadmap(const CellComplex<D>& complex, SqueezeProblem<D> problem, double tolerance,
                                  int threads)
    : complex_(&complex), problem_(std::move(problem)), tolerance_(tolerance) {
  const int cells = static_cast<int>(complex.cells.size());
  const int n = problem_.fingers;
  if (problem_.symmetries.empty()) {
    std::vector<int> identity(n);
    for (int i = 0; i < n; ++i) identity[i] = i;
    problem_.symmetries.push_back(identity);
  }
  std::vector<std::vector<int>> sorted_vertices(cells);
  for (int c = 0; c < cells; ++c) {
    sorted_vertices[c] = complex.cells[c].vertices;
    std::sort(sorted_vertices[c].begin(), sorted_vertices[c].end());
  }
  auto regions = [&](const Key& key) {
    std::vector<FingerRegion> r(key.size());
    for (std::size_t i = 0; i < key.size(); ++i) {
      if (key[i] < cells) r[i] = {key[i], -1};
      else r[i] = {complex.facets[key[i] - cells].cells[0], key[i] - cells};
    }
    return r;
  };
  // The fingers can collapse to one point iff the cells share a vertex (the
  // complex is face to face, so a common point means a common face).
  auto collapsible = [&](const Key& key) {
    std::vector<int> common = sorted_vertices[key[0]];
    for (std::size_t i = 1; i < key.size() && !common.empty(); ++i) {
      std::vector<int> next;
      std::set_intersection(common.begin(), common.end(), sorted_vertices[key[i]].begin(),
                            sorted_vertices[key[i]].end(), std::back_inserter(next));
      common = std::move(next);
    }
    return !common.empty();
  };

  struct Intersection {
    Key key;
    Key a;
    Key b;
    SubproblemResult result;
  };
  std::vector<Intersection> intersections;
  std::unordered_set<Key, KeyHash> seen, scheduled;
  std::vector<Key> level;
  for (int c = 0; c < cells; ++c) {
    Key k = canonical(Key(n, c));
    if (seen.insert(k).second) level.push_back(k);
  }
  while (!level.empty()) {
    std::vector<SubproblemResult> values(level.size());
    for_each_index(level.size(), threads, [&](std::size_t i) { values[i] = problem_.minimize(regions(level[i]), false); });
    stats_.subproblems += static_cast<long>(level.size());
    std::vector<int> feasible;
    for (std::size_t i = 0; i < level.size(); ++i) {
      if (values[i].status != SubproblemResult::Status::kOptimal) {
        if (values[i].status == SubproblemResult::Status::kInfeasible) ++stats_.infeasible_cells;
        else ++stats_.numerical_failures;
        continue;
      }
      const int id = graph_.add_vertex(values[i].value, collapsible(level[i]));
      index_.emplace(level[i], id);
      keys_.push_back(level[i]);
      feasible.push_back(id);
    }
    std::vector<Key> next;
    const std::size_t first_new = intersections.size();
    for (int id : feasible) {
      const Key t = keys_[id];
      for (int i = 0; i < n; ++i) {
        if (t[i] >= cells) continue;
        for (int f : complex.cell_facets[t[i]]) {
          const auto& facet = complex.facets[f];
          const int other = facet.cells[0] == t[i] ? facet.cells[1] : facet.cells[0];
          Key ik = t;
          ik[i] = cells + f;
          ik = canonical(ik);
          if (!scheduled.insert(ik).second) continue;
          Key nk = t;
          nk[i] = other;
          nk = canonical(nk);
          intersections.push_back({ik, t, nk, {}});
          if (seen.insert(nk).second) next.push_back(nk);
        }
      }
    }
    for_each_index(intersections.size() - first_new, threads, [&](std::size_t i) {
      auto& x = intersections[first_new + i];
      x.result = problem_.minimize(regions(x.key), false);
    });
    stats_.subproblems += static_cast<long>(intersections.size() - first_new);
    level = std::move(next);
  }
  for (const auto& x : intersections) {
    if (x.result.status == SubproblemResult::Status::kNumericalFailure) ++stats_.numerical_failures;
    if (x.result.status != SubproblemResult::Status::kOptimal) continue;
    const auto a = index_.find(x.a), b = index_.find(x.b);
    if (a == index_.end() || b == index_.end()) continue;
    // The intersection lies in both cells: its minimum is never below theirs.
    const double w = std::max({x.result.value, graph_.value[a->second], graph_.value[b->second]});
    graph_.edges.push_back({a->second, b->second, w});
    intersection_weight_.emplace(x.key, w);
    ++stats_.intersections;
  }
  stats_.configuration_cells = static_cast<long>(keys_.size());
  if (!problem_.excluded_cells.empty()) {
    graph_.excluded.assign(graph_.vertex_count(), 0);
    for (int v = 0; v < graph_.vertex_count(); ++v)
      for (int c : keys_[v]) graph_.excluded[v] = graph_.excluded[v] || problem_.excluded_cells[c];
  }
  solution_ = solve_bottleneck(graph_, tolerance_);
  sets_.assign(solution_.set_count, {});
  for (int v = 0; v < graph_.vertex_count(); ++v) {
    const int s = solution_.set_of_vertex[v];
    if (s < 0) continue;
    if (sets_[s].representative < 0 || graph_.value[v] < graph_.value[sets_[s].representative]) {
      sets_[s].representative = v;
      sets_[s].critical = solution_.critical[v];
    }
  }
}

template <int D>
int SqueezeRoadmap<D>::node_of(const Key& cells) const {
  const auto it = index_.find(canonical(cells));
  return it == index_.end() ? -1 : it->second;
}

template <int D>
std::vector<std::vector<int>> SqueezeRoadmap<D>::finger_regions(int node) const {
  const int cells = static_cast<int>(complex_->cells.size());
  const int n = problem_.fingers;
  const int set = solution_.set_of_vertex[node];
  const double critical = solution_.critical[node];
  std::vector<std::vector<int>> out(n);
  if (set < 0) return out;
  std::unordered_set<Key, KeyHash> visited{keys_[node]};
  std::deque<Key> queue{keys_[node]};
  while (!queue.empty()) {
    const Key t = queue.front();
    queue.pop_front();
    for (int i = 0; i < n; ++i) out[i].push_back(t[i]);
    for (int i = 0; i < n; ++i) {
      for (int f : complex_->cell_facets[t[i]]) {
        const auto& facet = complex_->facets[f];
        Key ik = t;
        ik[i] = cells + f;
        const auto w = intersection_weight_.find(canonical(ik));
        if (w == intersection_weight_.end() || !(w->second < critical - tolerance_)) continue;
        Key nk = t;
        nk[i] = facet.cells[0] == t[i] ? facet.cells[1] : facet.cells[0];
        const int other = node_of(nk);
        if (other < 0 || solution_.set_of_vertex[other] != set) continue;
        if (visited.insert(nk).second) queue.push_back(nk);
      }
    }
  }
  for (auto& r : out) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  return out;
}

template <int D>
std::vector<Eigen::VectorXd> SqueezeRoadmap<D>::minimizer(int node) const {
  std::vector<FingerRegion> r;
  for (int c : keys_[node]) r.push_back({c, -1});
  return problem_.minimize(r, true).minimizer;
}

template class SqueezeRoadmap<2>;
template class SqueezeRoadmap<3>;

}  // namespace caging
