#include "caging/roadmaps/squeeze_roadmap.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include "caging/support/cancellation.h"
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
SqueezeRoadmap<D>::SqueezeRoadmap(const CellComplex<D>& complex, SqueezeProblem<D> problem, double tolerance,
                                  int threads)
    : complex_(&complex), problem_(std::move(problem)), tolerance_(tolerance) {
  const int cells = static_cast<int>(complex.cells.size());
  const int n = problem_.fingers;
  // The identity first: canonical() reports it when the key is already least.
  std::vector<int> identity(n);
  std::iota(identity.begin(), identity.end(), 0);
  const std::size_t slot_count = problem_.slots.size();
  if (slot_count > 0) {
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
    // Slot values: a piece, or pieces + the index of an adjacent pair.
    for (const auto& m : problem_.slot_symmetries) {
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
      slot_value_maps_.push_back(std::move(per_slot));
    }
  } else {
    std::erase(problem_.symmetries, identity);
    problem_.symmetries.insert(problem_.symmetries.begin(), identity);
    slot_value_maps_.assign(problem_.symmetries.size(), {});
  }
  std::vector<std::vector<int>> sorted_vertices(cells);
  for (int c = 0; c < cells; ++c) {
    sorted_vertices[c] = complex.cells[c].vertices;
    std::sort(sorted_vertices[c].begin(), sorted_vertices[c].end());
  }
  // Exit cells: the fingers can collapse to one point. In a face-to-face
  // partition a common point means a common vertex; in a cover the cells'
  // intersection is tested directly (memoized by the set of distinct cells).
  std::map<std::vector<int>, bool> collapse_cache;
  auto collapsible = [&](const Key& key) {
    if (!problem_.halfspace_exit_cells.empty()) {
      for (int i = 1; i < n; ++i)
        if (key[i] != key[0]) return false;
      return key[0] < cells && problem_.halfspace_exit_cells[key[0]] != 0;
    }
    if (complex.overlapping) {
      std::vector<int> distinct = key;
      std::sort(distinct.begin(), distinct.end());
      distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
      const auto it = collapse_cache.find(distinct);
      if (it != collapse_cache.end()) return it->second;
      const bool meet = cells_intersect<D>(complex, distinct);
      collapse_cache.emplace(std::move(distinct), meet);
      return meet;
    }
    std::vector<int> common = sorted_vertices[key[0]];
    for (std::size_t i = 1; i < static_cast<std::size_t>(n) && !common.empty(); ++i) {
      std::vector<int> next;
      std::set_intersection(common.begin(), common.end(), sorted_vertices[key[i]].begin(),
                            sorted_vertices[key[i]].end(), std::back_inserter(next));
      common = std::move(next);
    }
    return !common.empty();
  };
  auto inside_cell = [&](int cell, const Eigen::VectorXd& x) {
    const auto& c = complex.cells[cell];
    for (std::size_t k = 0; k < c.normals.size(); ++k)
      if (c.normals[k].dot(x.template head<D>()) > c.offsets[k] + 1e-12) return false;
    return true;
  };

  // An intersection between cell a (a node's key) and cell b, which differs
  // from a in finger `finger` (b's own label for it: b_finger): that finger
  // is confined to `facet`, its cell in a is `a_cell`, in b `b_cell`.
  struct Intersection {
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
  std::vector<Intersection> intersections;
  std::vector<std::vector<Eigen::VectorXd>> cell_minimizer;  // per node
  std::unordered_set<Key, KeyHash> seen, scheduled;
  std::vector<Key> level;
  // Seeds: every (c, ..., c) (the exits and collapsed cells), with every
  // choice of pieces, and the caller's extra seeds.
  {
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
    for (int c = 0; c < cells; ++c) {
      if (!problem_.halfspace_exit_cells.empty() && problem_.halfspace_exit_cells[c] == 0) continue;
      for (const auto& pc : piece_choices) {
        Key k(n, c);
        k.insert(k.end(), pc.begin(), pc.end());
        k = canonical(k);
        if (seen.insert(k).second) level.push_back(k);
      }
    }
    for (const auto& s : problem_.seeds) {
      Key k = canonical(s);
      if (seen.insert(k).second) level.push_back(k);
    }
  }
  while (!level.empty()) {
    std::vector<SubproblemResult> values(level.size());
    std::vector<char> rejected(level.size(), 0);
    for_each_index(level.size(), threads, [&](std::size_t i) {
      throw_if_cancelled();
      if (quick_infeasible(level[i])) {
        rejected[i] = 1;
        values[i].status = SubproblemResult::Status::kInfeasible;
        return;
      }
      values[i] = solve(level[i], false);
    });
    for (char r : rejected) stats_.quick_rejections += r;
    stats_.subproblems += static_cast<long>(level.size()) - std::count(rejected.begin(), rejected.end(), 1);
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
      for (int i = 0; i < n; ++i) {
        for (int f : complex.cell_facets[t[i]]) {
          const auto& facet = complex.facets[f];
          const int other = facet.cells[0] == t[i] ? facet.cells[1] : facet.cells[0];
          Key ik = t;
          ik[i] = cells + f;
          ik = canonical(ik);
          if (!scheduled.insert(ik).second) continue;
          Key nk = t;
          nk[i] = other;
          const std::vector<int>* p = nullptr;
          Key b = canonical(nk, &p);
          // b[j] = nk[p[j]]: finger i of nk is b's finger j with p[j] == i.
          const int j = static_cast<int>(std::find(p->begin(), p->end(), i) - p->begin());
          if (seen.insert(b).second) next.push_back(b);
          intersections.push_back({std::move(ik), t, std::move(b), i, -1, j, t[i], other});
        }
      }
      for (std::size_t c = 0; c < slot_count; ++c) {
        const auto& slot = problem_.slots[c];
        const int q = t[n + c];
        for (std::size_t e = 0; e < slot.adjacent.size(); ++e) {
          const auto [p0, p1] = slot.adjacent[e];
          if (p0 != q && p1 != q) continue;
          Key ik = t;
          ik[n + c] = slot.pieces + static_cast<int>(e);
          ik = canonical(ik);
          if (!scheduled.insert(ik).second) continue;
          Key nk = t;
          nk[n + c] = p0 == q ? p1 : p0;
          Key b = canonical(nk);
          if (seen.insert(b).second) next.push_back(b);
          intersections.push_back({std::move(ik), t, std::move(b), -1, static_cast<int>(c), 0, q, nk[n + c]});
        }
      }
    }
    level = std::move(next);
  }
  // Intersections, once every cell is known. Where a cell's minimizer lies in
  // the intersection (the moving finger's point is in both cells), the
  // intersection's minimum is that cell's: it lies in the cell, so its minimum
  // is not lower. Overlapping covers hit this often. Intersections with an
  // infeasible cell are never edges and are not solved.
  std::vector<std::size_t> to_solve;
  for (std::size_t k = 0; k < intersections.size(); ++k) {
    auto& x = intersections[k];
    const auto a = index_.find(x.a), b = index_.find(x.b);
    if (a == index_.end() || b == index_.end()) continue;
    const auto& za = cell_minimizer[a->second];
    const auto& zb = cell_minimizer[b->second];
    if (x.finger < 0) {
      // A piece change: a's minimizer decides it when it lies in b's piece.
      if (!za.empty() && problem_.piece_contains && problem_.piece_contains(x.slot, x.b_cell, za)) {
        x.status = SubproblemResult::Status::kOptimal;
        x.value = graph_.value[a->second];
        ++stats_.intersections_at_cell_minimizer;
      } else {
        to_solve.push_back(k);
      }
    } else if (!za.empty() && inside_cell(x.b_cell, za[x.finger])) {
      x.status = SubproblemResult::Status::kOptimal;
      x.value = graph_.value[a->second];
      ++stats_.intersections_at_cell_minimizer;
    } else if (!zb.empty() && inside_cell(x.a_cell, zb[x.b_finger])) {
      x.status = SubproblemResult::Status::kOptimal;
      x.value = graph_.value[b->second];
      ++stats_.intersections_at_cell_minimizer;
    } else {
      to_solve.push_back(k);
    }
  }
  cell_minimizer.clear();
  cell_minimizer.shrink_to_fit();
  for_each_index(to_solve.size(), threads, [&](std::size_t i) {
    throw_if_cancelled();
    auto& x = intersections[to_solve[i]];
    if (quick_infeasible(x.key)) {
      x.status = SubproblemResult::Status::kInfeasible;
      x.slot = -2;  // counted below
      return;
    }
    const SubproblemResult r = solve(x.key, false);
    x.status = r.status;
    x.value = r.value;
  });
  {
    long quick = 0;
    for (std::size_t i : to_solve) quick += intersections[i].slot == -2 ? 1 : 0;
    stats_.quick_rejections += quick;
    stats_.subproblems += static_cast<long>(to_solve.size()) - quick;
  }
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
  stats_.configuration_cells = static_cast<long>(keys_.size());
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
  const int cells = static_cast<int>(complex_->cells.size());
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
    for (std::size_t c = 0; c < problem_.slots.size(); ++c) {
      const auto& slot = problem_.slots[c];
      const int q = t[n + c];
      for (std::size_t e = 0; e < slot.adjacent.size(); ++e) {
        const auto [p0, p1] = slot.adjacent[e];
        if (p0 != q && p1 != q) continue;
        Key ik = t;
        ik[n + c] = slot.pieces + static_cast<int>(e);
        const auto w = intersection_weight_.find(canonical(ik));
        if (w == intersection_weight_.end() || !(w->second < critical - tolerance_)) continue;
        Key nk = t;
        nk[n + c] = p0 == q ? p1 : p0;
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
  return solve(keys_[node], true).minimizer;
}

template class SqueezeRoadmap<2>;
template class SqueezeRoadmap<3>;

}  // namespace caging
