#include "caging/roadmaps/squeeze_roadmap.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "caging/support/cancellation.h"
#include "caging/support/progress.h"
#include "caging/decomposition/convex_cover.h"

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
typename SqueezeRoadmap<D>::Key SqueezeRoadmap<D>::canonical(const Key& key, const std::vector<int>** used) const {
  const std::size_t n = static_cast<std::size_t>(problem_.fingers);
  Key best = key;
  Key permuted(key.size());
  if (used != nullptr) *used = &problem_.symmetries.front();
  for (std::size_t s = 0; s < problem_.symmetries.size(); ++s) {
    const auto& p = problem_.symmetries[s];
    for (std::size_t i = 0; i < n; ++i) permuted[i] = key[p[i]];
    for (std::size_t c = 0; c < problem_.slots.size(); ++c)
      permuted[n + c] = slot_value_maps_[s][c][key[n + problem_.slot_symmetries[s][c].source]];
    if (permuted < best) {
      best = permuted;
      if (used != nullptr) *used = &p;
    }
  }
  return best;
}

template <int D>
void SqueezeRoadmap<D>::decode(const Key& key, std::vector<FingerRegion>& regions,
                               std::vector<PieceRegion>& pieces) const {
  const int cells = static_cast<int>(complex_->cells.size());
  const std::size_t n = static_cast<std::size_t>(problem_.fingers);
  regions.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    if (key[i] < cells) regions[i] = {key[i], -1};
    else regions[i] = {complex_->facets[key[i] - cells].cells[0], key[i] - cells};
  }
  pieces.assign(problem_.slots.size(), {});
  for (std::size_t c = 0; c < problem_.slots.size(); ++c) {
    const auto& slot = problem_.slots[c];
    const int v = key[n + c];
    if (v < slot.pieces) pieces[c] = {v, -1};
    else pieces[c] = {slot.adjacent[v - slot.pieces].first, slot.adjacent[v - slot.pieces].second};
  }
}

template <int D>
SubproblemResult SqueezeRoadmap<D>::solve(const Key& key, bool want_point) const {
  std::vector<FingerRegion> regions;
  std::vector<PieceRegion> pieces;
  decode(key, regions, pieces);
  if (problem_.slots.empty()) return problem_.minimize(regions, want_point);
  return problem_.minimize_pieces(regions, pieces, want_point);
}

template <int D>
bool SqueezeRoadmap<D>::quick_infeasible(const Key& key) const {
  if (!problem_.infeasible_quick) return false;
  std::vector<FingerRegion> regions;
  std::vector<PieceRegion> pieces;
  decode(key, regions, pieces);
  return problem_.infeasible_quick(regions, pieces);
}

template <int D>
void SqueezeRoadmap<D>::order_symmetries() {
  const int n = problem_.fingers;
  // The identity first: canonical() reports it when the key is already least.
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  const std::size_t slot_count = problem_.slots.size();
  if (slot_count == 0) {
    std::erase(problem_.symmetries, identity);
    problem_.symmetries.insert(problem_.symmetries.begin(), identity);
    slot_value_maps_.assign(problem_.symmetries.size(), {});
    return;
  }
  if (problem_.slot_symmetries.size() != problem_.symmetries.size())
    throw std::invalid_argument("SqueezeRoadmap: slot_symmetries must parallel symmetries");
  std::vector<std::vector<int>> perms;
  std::vector<std::vector<typename SqueezeProblem<D>::SlotMap>> maps;
  for (std::size_t s = 0; s < problem_.symmetries.size(); ++s) {
    if (problem_.symmetries[s] == identity) continue;
    perms.push_back(problem_.symmetries[s]);
    maps.push_back(problem_.slot_symmetries[s]);
  }
  std::vector<typename SqueezeProblem<D>::SlotMap> id_map(slot_count);
  for (std::size_t c = 0; c < slot_count; ++c) {
    id_map[c].source = static_cast<int>(c);
    id_map[c].piece_map.resize(problem_.slots[c].pieces);
    std::iota(id_map[c].piece_map.begin(), id_map[c].piece_map.end(), 0);
  }
  perms.insert(perms.begin(), identity);
  maps.insert(maps.begin(), id_map);
  problem_.symmetries = std::move(perms);
  problem_.slot_symmetries = std::move(maps);
  for (const auto& m : problem_.slot_symmetries) slot_value_maps_.push_back(slot_value_map(m));
}

// Slot values: a piece, or pieces + the index of an adjacent pair; per slot,
// where the symmetry with slot maps `m` sends each.
template <int D>
std::vector<std::vector<int>> SqueezeRoadmap<D>::slot_value_map(
    const std::vector<typename SqueezeProblem<D>::SlotMap>& m) const {
  const std::size_t slot_count = problem_.slots.size();
  std::vector<std::vector<int>> per_slot(slot_count);
  for (std::size_t c = 0; c < slot_count; ++c) {
    const auto& src = problem_.slots[m[c].source];
    const auto& dst = problem_.slots[c];
    if (src.pieces != dst.pieces || src.adjacent.size() != dst.adjacent.size())
      throw std::invalid_argument("SqueezeRoadmap: a symmetry maps a slot onto a different one");
    auto& vm = per_slot[c];
    vm.resize(src.pieces + src.adjacent.size());
    for (int q = 0; q < src.pieces; ++q) vm[q] = m[c].piece_map[q];
    for (std::size_t e = 0; e < src.adjacent.size(); ++e) {
      int a = m[c].piece_map[src.adjacent[e].first], b = m[c].piece_map[src.adjacent[e].second];
      if (a > b) std::swap(a, b);
      const auto it = std::find(dst.adjacent.begin(), dst.adjacent.end(), std::make_pair(a, b));
      if (it == dst.adjacent.end())
        throw std::invalid_argument("SqueezeRoadmap: a symmetry maps an adjacent pair onto a non-adjacent one");
      vm[src.pieces + e] = dst.pieces + static_cast<int>(it - dst.adjacent.begin());
    }
  }
  return per_slot;
}

namespace {

// Exit cells: the fingers can collapse to one point. In a face-to-face
// partition a common point means a common vertex; in a cover the cells'
// intersection is tested directly (memoized by the set of distinct cells).
// With half-space exit cells: the nodes (c, ..., c) of such a cell c.
template <int D>
class CollapseTest {
 public:
  CollapseTest(const CellComplex<D>& complex, const std::vector<char>& halfspace_exit_cells, int fingers)
      : complex_(complex), halfspace_exit_cells_(halfspace_exit_cells), n_(fingers),
        sorted_vertices_(complex.cells.size()) {
    for (std::size_t c = 0; c < complex.cells.size(); ++c) {
      sorted_vertices_[c] = complex.cells[c].vertices;
      std::sort(sorted_vertices_[c].begin(), sorted_vertices_[c].end());
    }
  }

  bool operator()(const std::vector<int>& key) {
    const int cells = static_cast<int>(complex_.cells.size());
    if (!halfspace_exit_cells_.empty()) {
      for (int i = 1; i < n_; ++i)
        if (key[i] != key[0]) return false;
      return key[0] < cells && halfspace_exit_cells_[key[0]] != 0;
    }
    if (complex_.overlapping) {
      std::vector<int> distinct = key;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      const auto it = cache_.find(distinct);
      if (it != cache_.end()) return it->second;
      const bool meet = cells_intersect<D>(complex_, distinct);
      cache_.emplace(std::move(distinct), meet);
      return meet;
    }
    std::vector<int> common = sorted_vertices_[key[0]];
    for (std::size_t i = 1; i < static_cast<std::size_t>(n_) && !common.empty(); ++i) {
      std::vector<int> next;
      std::set_intersection(common.begin(), common.end(), sorted_vertices_[key[i]].begin(),
                            sorted_vertices_[key[i]].end(), std::back_inserter(next));
      common = std::move(next);
    }
    return !common.empty();
  }

 private:
  const CellComplex<D>& complex_;
  const std::vector<char>& halfspace_exit_cells_;
  int n_;
  std::vector<std::vector<int>> sorted_vertices_;
  std::map<std::vector<int>, bool> cache_;
};

template <int D>
bool inside_cell(const CellComplex<D>& complex, int cell, const Eigen::VectorXd& x) {
  const auto& c = complex.cells[cell];
  for (std::size_t k = 0; k < c.normals.size(); ++k)
    if (c.normals[k].dot(x.template head<D>()) > c.offsets[k] + 1e-12) return false;
  return true;
}

}  // namespace

// An intersection between cell a (a node's key) and cell b, which differs
// from a in finger `finger` (b's own label for it: b_finger): that finger
// is confined to `facet`, its cell in a is `a_cell`, in b `b_cell`.
template <int D>
struct SqueezeRoadmap<D>::Intersection {
  Key key;
  Key a;
  Key b;
  int finger = 0;  ///< -1: a piece change (slot `slot`, b's piece `b_cell`)
  int slot = -1;
  int b_finger = 0;
  int a_cell = 0;
  int b_cell = 0;
  SubproblemResult::Status status = SubproblemResult::Status::kInfeasible;
  double value = 0.0;
};

template <int D>
template <class Visit>
void SqueezeRoadmap<D>::for_each_neighbour(const Key& t, Visit&& visit) const {
  const int cells = static_cast<int>(complex_->cells.size());
  const int n = problem_.fingers;
  for (int i = 0; i < n; ++i) {
    for (int f : complex_->cell_facets[t[i]]) {
      const auto& facet = complex_->facets[f];
      Key ik = t;
      ik[i] = cells + f;
      visit(std::move(ik), i, facet.cells[0] == t[i] ? facet.cells[1] : facet.cells[0]);
    }
  }
  for (std::size_t c = 0; c < problem_.slots.size(); ++c) {
    const auto& slot = problem_.slots[c];
    const int q = t[n + c];
    for (std::size_t e = 0; e < slot.adjacent.size(); ++e) {
      const auto [p0, p1] = slot.adjacent[e];
      if (p0 != q && p1 != q) continue;
      Key ik = t;
      ik[n + c] = slot.pieces + static_cast<int>(e);
      visit(std::move(ik), n + static_cast<int>(c), p0 == q ? p1 : p0);
    }
  }
}

// Seeds: every (c, ..., c) (the exits and collapsed cells), with every
// choice of pieces, and the caller's extra seeds; canonical, each once.
template <int D>
std::vector<typename SqueezeRoadmap<D>::Key> SqueezeRoadmap<D>::seeds(std::unordered_set<Key, KeyHash>& seen) const {
  const int cells = static_cast<int>(complex_->cells.size());
  std::vector<Key> piece_choices{Key{}};
  for (const auto& slot : problem_.slots) {
    std::vector<Key> next;
    for (const auto& k : piece_choices)
      for (int q = 0; q < slot.pieces; ++q) {
        Key e = k;
        e.push_back(q);
        next.push_back(std::move(e));
      }
    piece_choices = std::move(next);
  }
  std::vector<Key> level;
  for (int c = 0; c < cells; ++c) {
    if (!problem_.halfspace_exit_cells.empty() && problem_.halfspace_exit_cells[c] == 0) continue;
    for (const auto& pc : piece_choices) {
      Key k(problem_.fingers, c);
      k.insert(k.end(), pc.begin(), pc.end());
      k = canonical(k);
      if (seen.insert(k).second) level.push_back(k);
    }
  }
  for (const auto& s : problem_.seeds) {
    Key k = canonical(s);
    if (seen.insert(k).second) level.push_back(k);
  }
  return level;
}

// The configuration cells, level by level from the seeds: each feasible one
// a node (with its minimizer), each intersection with a neighbour scheduled
// once (solved later, when both cells are known).
template <int D>
void SqueezeRoadmap<D>::enumerate_cells(int threads, std::vector<Intersection>& intersections,
                                        std::vector<std::vector<Eigen::VectorXd>>& cell_minimizer) {
  const int n = problem_.fingers;
  CollapseTest<D> collapsible(*complex_, problem_.halfspace_exit_cells, problem_.fingers);
  std::unordered_set<Key, KeyHash> seen, scheduled;
  std::vector<Key> level = seeds(seen);
  while (!level.empty()) {
    std::vector<SubproblemResult> values = solve_level(level, threads);
    std::vector<int> feasible;
    for (std::size_t i = 0; i < level.size(); ++i) {
      if (values[i].status == SubproblemResult::Status::kInfeasible) {
        ++stats_.infeasible_cells;
        continue;
      }
      // A cell the solver could not decide may be feasible: dropping it could
      // cut an escape route and report a false cage. It is kept as an exit
      // at dispersion 0 (the lowest possible), so it can only merge sets or
      // lower critical values, never make a cage.
      const bool failed = values[i].status != SubproblemResult::Status::kOptimal;
      if (failed) ++stats_.numerical_failures;
      const int id = graph_.add_vertex(failed ? 0.0 : values[i].value, failed || collapsible(level[i]));
      index_.emplace(level[i], id);
      keys_.push_back(level[i]);
      cell_minimizer.push_back(std::move(values[i].minimizer));
      feasible.push_back(id);
    }
    std::vector<Key> next;
    for (int id : feasible) {
      const Key t = keys_[id];
      for_each_neighbour(t, [&](Key ik, int position, int value) {
        ik = canonical(ik);
        if (!scheduled.insert(ik).second) return;
        Key nk = t;
        nk[position] = value;
        if (position < n) {
          const std::vector<int>* p = nullptr;
          Key b = canonical(nk, &p);
          // b[j] = nk[p[j]]: finger i of nk is b's finger j with p[j] == i.
          const int j = static_cast<int>(std::find(p->begin(), p->end(), position) - p->begin());
          if (seen.insert(b).second) next.push_back(b);
          intersections.push_back({std::move(ik), t, std::move(b), position, -1, j, t[position], value});
        } else {
          Key b = canonical(nk);
          if (seen.insert(b).second) next.push_back(b);
          intersections.push_back({std::move(ik), t, std::move(b), -1, position - n, 0, t[position], value});
        }
      });
    }
    level = std::move(next);
  }
}

// One level's subproblems (the quick test first), counted in the stats.
template <int D>
std::vector<SubproblemResult> SqueezeRoadmap<D>::solve_level(const std::vector<Key>& level, int threads) {
  std::vector<SubproblemResult> values(level.size());
  std::vector<char> rejected(level.size(), 0);
  ProgressStage progress("n-finger roadmap: " + std::to_string(level.size()) + " configuration cells");
  std::atomic<long long> done{0};
  for_each_index(level.size(), threads, [&](std::size_t i) {
    throw_if_cancelled();
    progress.step(++done, static_cast<long long>(level.size()));
    if (quick_infeasible(level[i])) {
      rejected[i] = 1;
      values[i].status = SubproblemResult::Status::kInfeasible;
      return;
    }
    values[i] = solve(level[i], false);
  });
  for (char r : rejected) stats_.quick_rejections += r;
  stats_.subproblems += static_cast<long>(level.size()) - std::count(rejected.begin(), rejected.end(), 1);
  return values;
}

// Intersections, once every cell is known. Where a cell's minimizer lies in
// the intersection (the moving finger's point is in both cells), the
// intersection's minimum is that cell's: it lies in the cell, so its minimum
// is not lower. Overlapping covers hit this often. Intersections with an
// infeasible cell are never edges and are not solved. Returns the others.
template <int D>
std::vector<std::size_t> SqueezeRoadmap<D>::decide_at_minimizers(
    std::vector<Intersection>& intersections, const std::vector<std::vector<Eigen::VectorXd>>& cell_minimizer) {
  std::vector<std::size_t> to_solve;
  for (std::size_t k = 0; k < intersections.size(); ++k) {
    auto& x = intersections[k];
    const auto a = index_.find(x.a), b = index_.find(x.b);
    if (a == index_.end() || b == index_.end()) continue;
    const auto& za = cell_minimizer[a->second];
    const auto& zb = cell_minimizer[b->second];
    int decided_by = -1;  // the node whose minimizer decides it
    if (x.finger < 0) {
      // A piece change: a's minimizer decides it when it lies in b's piece.
      if (!za.empty() && problem_.piece_contains && problem_.piece_contains(x.slot, x.b_cell, za))
        decided_by = a->second;
    } else if (!za.empty() && inside_cell<D>(*complex_, x.b_cell, za[x.finger])) {
      decided_by = a->second;
    } else if (!zb.empty() && inside_cell<D>(*complex_, x.a_cell, zb[x.b_finger])) {
      decided_by = b->second;
    }
    if (decided_by < 0) {
      to_solve.push_back(k);
      continue;
    }
    x.status = SubproblemResult::Status::kOptimal;
    x.value = graph_.value[decided_by];
    ++stats_.intersections_at_cell_minimizer;
  }
  return to_solve;
}

template <int D>
void SqueezeRoadmap<D>::solve_intersections(std::vector<Intersection>& intersections,
                                            const std::vector<std::size_t>& to_solve, int threads) {
  std::vector<char> rejected(to_solve.size(), 0);
  ProgressStage progress("n-finger roadmap: " + std::to_string(to_solve.size()) + " intersections");
  std::atomic<long long> done{0};
  for_each_index(to_solve.size(), threads, [&](std::size_t i) {
    throw_if_cancelled();
    progress.step(++done, static_cast<long long>(to_solve.size()));
    auto& x = intersections[to_solve[i]];
    if (quick_infeasible(x.key)) {
      x.status = SubproblemResult::Status::kInfeasible;
      rejected[i] = 1;
      return;
    }
    const SubproblemResult r = solve(x.key, false);
    x.status = r.status;
    x.value = r.value;
  });
  const long quick = std::count(rejected.begin(), rejected.end(), 1);
  stats_.quick_rejections += quick;
  stats_.subproblems += static_cast<long>(to_solve.size()) - quick;
}

template <int D>
void SqueezeRoadmap<D>::add_edges(const std::vector<Intersection>& intersections) {
  for (const auto& x : intersections) {
    const bool failed = x.status == SubproblemResult::Status::kNumericalFailure;
    if (failed) ++stats_.numerical_failures;
    if (x.status != SubproblemResult::Status::kOptimal && !failed) continue;
    const auto a = index_.find(x.a), b = index_.find(x.b);
    if (a == index_.end() || b == index_.end()) continue;
    // The intersection lies in both cells: its minimum is never below theirs.
    // An undecided intersection is kept at that lower bound (the safe side:
    // dropping it could split a set and report a false cage).
    const double w = std::max({failed ? 0.0 : x.value, graph_.value[a->second], graph_.value[b->second]});
    graph_.edges.push_back({a->second, b->second, w});
    intersection_weight_.emplace(x.key, w);
    ++stats_.intersections;
  }
}

// The bottleneck solution and each set's least node.
template <int D>
void SqueezeRoadmap<D>::find_sets() {
  const int n = problem_.fingers;
  if (!problem_.excluded_cells.empty()) {
    graph_.excluded.assign(graph_.vertex_count(), 0);
    for (int v = 0; v < graph_.vertex_count(); ++v)
      for (int i = 0; i < n; ++i) graph_.excluded[v] = graph_.excluded[v] || problem_.excluded_cells[keys_[v][i]];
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
SqueezeRoadmap<D>::SqueezeRoadmap(const CellComplex<D>& complex, SqueezeProblem<D> problem, double tolerance,
                                  int threads)
    : complex_(&complex), problem_(std::move(problem)), tolerance_(tolerance) {
  order_symmetries();
  std::vector<Intersection> intersections;
  {
    std::vector<std::vector<Eigen::VectorXd>> cell_minimizer;  // per node
    enumerate_cells(threads, intersections, cell_minimizer);
    const std::vector<std::size_t> to_solve = decide_at_minimizers(intersections, cell_minimizer);
    cell_minimizer.clear();
    cell_minimizer.shrink_to_fit();  // before the intersections' solves, which may be many
    solve_intersections(intersections, to_solve, threads);
  }
  add_edges(intersections);
  stats_.configuration_cells = static_cast<long>(keys_.size());
  find_sets();
}

template <int D>
std::vector<int> SqueezeRoadmap<D>::unreachable_components() const {
  const int n = graph_.vertex_count();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  auto unreachable = [&](int v) { return !std::isfinite(solution_.critical[v]); };
  for (const auto& e : graph_.edges)
    if (unreachable(e.u) && unreachable(e.v)) {
      const int a = find(e.u), b = find(e.v);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<int> out(n, -1), label(n, -1);
  int count = 0;
  for (int v = 0; v < n; ++v) {
    if (!unreachable(v)) continue;
    const int r = find(v);
    if (label[r] < 0) label[r] = count++;
    out[v] = label[r];
  }
  return out;
}

template <int D>
int SqueezeRoadmap<D>::node_of(const Key& cells) const {
  const auto it = index_.find(canonical(cells));
  return it == index_.end() ? -1 : it->second;
}

template <int D>
std::vector<std::vector<int>> SqueezeRoadmap<D>::finger_regions(int node) const {
  const int n = problem_.fingers;
  const int set = solution_.set_of_vertex[node];
  const double critical = solution_.critical[node];
  std::vector<std::vector<int>> out(n);
  if (set < 0) return out;
  std::unordered_set<Key, KeyHash> visited{keys_[node]};
  std::deque<Key> queue{keys_[node]};
  while (!queue.empty()) {
    throw_if_cancelled();
    const Key t = queue.front();
    queue.pop_front();
    for (int i = 0; i < n; ++i) out[i].push_back(t[i]);
    for_each_neighbour(t, [&](Key ik, int position, int value) {
      const auto w = intersection_weight_.find(canonical(ik));
      if (w == intersection_weight_.end() || !(w->second < critical - tolerance_)) return;
      Key nk = t;
      nk[position] = value;
      const int other = node_of(nk);
      if (other < 0 || solution_.set_of_vertex[other] != set) return;
      if (visited.insert(nk).second) queue.push_back(nk);
    });
  }
  for (auto& r : out) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  return out;
}

template <int D>
std::vector<Eigen::VectorXd> SqueezeRoadmap<D>::minimizer(int node) const {
  return solve(keys_[node], true).minimizer;
}

template class SqueezeRoadmap<2>;
template class SqueezeRoadmap<3>;

}  // namespace caging
