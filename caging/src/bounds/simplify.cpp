// Conservative polygon simplification (section 5.3): greedy area-cheapest
// moves that only grow one side, with exact predicates (CGAL Epick) deciding
// every orientation and intersection.
#include "caging/bounds/simplify.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <queue>
#include <stdexcept>
#include <tuple>

#include "caging/support/error.h"
#include "caging/support/progress.h"
#include "caging/geometry/loaders.h"
#include "support/text.h"

namespace caging {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = K::Point_2;
using S2 = K::Segment_2;

int orient(const Vec2& a, const Vec2& b, const Vec2& c) {
  return static_cast<int>(CGAL::orientation(P2(a.x(), a.y()), P2(b.x(), b.y()), P2(c.x(), c.y())));
}

bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  if (std::max(a.x(), b.x()) < std::min(c.x(), d.x()) || std::max(c.x(), d.x()) < std::min(a.x(), b.x()) ||
      std::max(a.y(), b.y()) < std::min(c.y(), d.y()) || std::max(c.y(), d.y()) < std::min(a.y(), b.y()))
    return false;
  return CGAL::do_intersect(S2(P2(a.x(), a.y()), P2(b.x(), b.y())), S2(P2(c.x(), c.y()), P2(d.x(), d.y())));
}

// p on the closed segment ab (exact).
bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  return orient(a, b, p) == 0 && std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}

// p in the closed triangle abc (possibly degenerate), exact.
bool in_closed_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const int o = orient(a, b, c);
  if (o == 0) return on_segment(p, a, b) || on_segment(p, b, c) || on_segment(p, c, a);
  const int s1 = orient(a, b, p), s2 = orient(b, c, p), s3 = orient(c, a, p);
  return s1 != -o && s2 != -o && s3 != -o;
}

// The region on the left of every ring's directed edges only grows. Outer
// bound: counter-clockwise rings (the polygon grows). Inner bound: clockwise
// rings (the exterior grows, the polygon shrinks).
class Simplifier {
 public:
  explicit Simplifier(std::vector<std::vector<Vec2>> rings) {
    for (auto& ring : rings) {
      const int base = static_cast<int>(pt_.size());
      const int n = static_cast<int>(ring.size());
      for (int i = 0; i < n; ++i) {
        pt_.push_back(ring[i]);
        next_.push_back(base + (i + 1) % n);
        prev_.push_back(base + (i + n - 1) % n);
        ring_of_.push_back(static_cast<int>(size_.size()));
      }
      size_.push_back(n);
    }
    alive_.assign(pt_.size(), 1);
    version_.assign(pt_.size(), 0);
    original_ = pt_;
    original_next_ = next_;
    origin_.resize(pt_.size());
    for (int v = 0; v < static_cast<int>(pt_.size()); ++v) origin_[v] = v;
  }

  // Moves are taken only while every input vertex stays within `tolerance` of
  // the new boundary and every new vertex within `tolerance` of the input's
  // boundary (infinite: no limit, as many moves as the target needs).
  void set_tolerance(double tolerance) { tolerance_ = tolerance; }

  // Greedy until at most target vertices remain; returns the vertex count reached.
  int run(int target) {
    int count = static_cast<int>(pt_.size());
    for (int v = 0; v < static_cast<int>(pt_.size()); ++v) push_candidates(v);
    while (count > target && !heap_.empty()) {
      const Candidate c = heap_.top();
      heap_.pop();
      if (!alive_[c.v] || version_[c.v] != c.version) continue;
      if (size_[ring_of_[c.v]] <= 3) continue;
      if (c.kind == 0 ? try_remove(c.v) : try_extend(c.v)) --count;
    }
    return count;
  }

  [[nodiscard]] std::vector<std::vector<Vec2>> rings() const {
    std::vector<std::vector<Vec2>> out(size_.size());
    std::vector<char> seen(pt_.size(), 0);
    for (int v = 0; v < static_cast<int>(pt_.size()); ++v) {
      if (!alive_[v] || seen[v]) continue;
      auto& ring = out[ring_of_[v]];
      int u = v;
      do {
        seen[u] = 1;
        ring.push_back(pt_[u]);
        u = next_[u];
      } while (u != v);
    }
    return out;
  }

 private:
  struct Candidate {
    double cost;
    int v;
    int kind;  // 0: remove v; 1: replace edge (v, next v) by the apex
    int version;
    bool operator<(const Candidate& o) const {  // min-heap on cost, ties by vertex then kind
      return std::tie(cost, v, kind) > std::tie(o.cost, o.v, o.kind);
    }
  };

  static double area2(const Vec2& a, const Vec2& b, const Vec2& c) {
    return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  }

  void push_candidates(int v) {
    if (!alive_[v]) return;
    const int u = prev_[v], w = next_[v];
    if (orient(pt_[u], pt_[v], pt_[w]) <= 0)
      heap_.push({std::abs(area2(pt_[u], pt_[v], pt_[w])) * 0.5, v, 0, version_[v]});
    Vec2 x;
    if (apex(v, x)) heap_.push({std::abs(area2(pt_[v], x, pt_[w])) * 0.5, v, 1, version_[v]});
  }

  void touch(int v) {
    ++version_[v];
    push_candidates(v);
  }

  // The apex X of edge (v1, v2) = (v, next v): where the lines of the edges
  // before and after meet, beyond the edge on its right (both corners left turns).
  bool apex(int v1, Vec2& x) const {
    const int u = prev_[v1], v2 = next_[v1], w = next_[v2];
    if (u == v2 || w == v1) return false;
    if (orient(pt_[u], pt_[v1], pt_[v2]) <= 0 || orient(pt_[v1], pt_[v2], pt_[w]) <= 0) return false;
    const Vec2 d1 = pt_[v1] - pt_[u], d2 = pt_[w] - pt_[v2];
    const double den = d1.x() * d2.y() - d1.y() * d2.x();
    if (!(std::abs(den) > 1e-300)) return false;
    const Vec2 r = pt_[v2] - pt_[v1];
    const double s = (r.x() * d2.y() - r.y() * d2.x()) / den;
    if (!(s > 0.0) || !std::isfinite(s)) return false;
    x = pt_[v1] + s * d1;
    if (!((x - pt_[v2]).dot(d2) < 0.0)) return false;
    return x.allFinite();
  }

  // No alive vertex other than `skip` in the closed triangle, and the new
  // segments cross no edge other than the ones they replace or adjoin.
  bool region_clear(const std::vector<std::array<Vec2, 3>>& triangles, const std::vector<int>& skip) const {
    for (int q = 0; q < static_cast<int>(pt_.size()); ++q) {
      if (!alive_[q] || std::find(skip.begin(), skip.end(), q) != skip.end()) continue;
      for (const auto& t : triangles)
        if (in_closed_triangle(pt_[q], t[0], t[1], t[2])) return false;
    }
    return true;
  }

  // Segment ab crosses no alive edge except those with an endpoint in `adjacent`.
  bool segment_clear(const Vec2& a, const Vec2& b, const std::vector<int>& adjacent) const {
    for (int q = 0; q < static_cast<int>(pt_.size()); ++q) {
      if (!alive_[q]) continue;
      const int r = next_[q];
      if (std::find(adjacent.begin(), adjacent.end(), q) != adjacent.end() ||
          std::find(adjacent.begin(), adjacent.end(), r) != adjacent.end())
        continue;
      if (segments_meet(a, b, pt_[q], pt_[r])) return false;
    }
    return true;
  }

  // Edge (t, a) followed by the new edge (a, b) must not double back.
  static bool turns_back(const Vec2& t, const Vec2& a, const Vec2& b) {
    return orient(t, a, b) == 0 && (a - t).dot(b - a) < 0.0;
  }

  bool try_remove(int v) {
    const int u = prev_[v], w = next_[v];
    const int t = prev_[u], x = next_[w];
    if (orient(pt_[u], pt_[v], pt_[w]) > 0) return false;
    if (turns_back(pt_[t], pt_[u], pt_[w]) || turns_back(pt_[u], pt_[w], pt_[x])) return false;
    if (!region_clear({{pt_[u], pt_[v], pt_[w]}}, {u, v, w})) return false;
    // Edges touching u or w other than (t,u), (u,v), (v,w), (w,x) are not adjacent in the ring.
    if (!segment_clear(pt_[u], pt_[w], {t, u, v, w})) return false;
    if (size_[ring_of_[v]] == 4 && orient(pt_[t], pt_[u], pt_[w]) == 0) return false;
    if (!within_tolerance(u, w, {pt_[u], pt_[w]})) return false;
    alive_[v] = 0;
    next_[u] = w;
    prev_[w] = u;
    --size_[ring_of_[v]];
    for (int q : {t, u, w, x}) touch(q);
    touch(prev_[t]);
    return true;
  }

  bool try_extend(int v1) {
    const int u = prev_[v1], v2 = next_[v1], w = next_[v2];
    const int t = prev_[u], y = next_[w];
    Vec2 x;
    if (!apex(v1, x)) return false;
    // Rounding may put X a hair off the lines: push it outward until the old
    // corners are exactly on the kept side of the new edges.
    const Vec2 m = 0.5 * (pt_[v1] + pt_[v2]);
    bool ok = false;
    for (int attempt = 0; attempt < 6 && !ok; ++attempt) {
      ok = orient(pt_[u], x, pt_[v1]) >= 0 && orient(pt_[u], x, pt_[v2]) > 0 && orient(x, pt_[w], pt_[v1]) > 0 &&
           orient(x, pt_[w], pt_[v2]) >= 0 && orient(pt_[v1], pt_[v2], x) < 0;
      if (!ok) x = x + (x - m) * (1e-12 * std::pow(10.0, attempt));
    }
    if (!ok || !x.allFinite()) return false;
    if (turns_back(pt_[t], pt_[u], x) || turns_back(x, pt_[w], pt_[y])) return false;
    const std::vector<std::array<Vec2, 3>> added{
        {pt_[u], x, pt_[v1]}, {pt_[v1], x, pt_[v2]}, {pt_[v2], x, pt_[w]}};
    if (!region_clear(added, {u, v1, v2, w})) return false;
    if (!segment_clear(pt_[u], x, {t, u, v1, v2}) || !segment_clear(x, pt_[w], {v1, v2, w})) return false;
    if (size_[ring_of_[v1]] == 4 && orient(pt_[u], x, pt_[w]) == 0) return false;
    if (!within_tolerance(u, w, {pt_[u], x, pt_[w]}) || !near_input(x, u, w)) return false;
    // v1 becomes X; v2 goes.
    pt_[v1] = x;
    alive_[v2] = 0;
    next_[v1] = w;
    prev_[w] = v1;
    --size_[ring_of_[v1]];
    for (int q : {t, u, v1, w, y}) touch(q);
    touch(prev_[t]);
    return true;
  }

  static double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    const double dd = d.squaredNorm();
    const double t = dd > 0.0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
    return (p - (a + t * d)).norm();
  }

  static double path_distance(const Vec2& p, const std::vector<Vec2>& path) {
    double d = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k + 1 < path.size(); ++k) d = std::min(d, segment_distance(p, path[k], path[k + 1]));
    return d;
  }

  // The move replacing the edges from u to w by `path` keeps every input
  // vertex within the tolerance of the boundary: those of the stretch of
  // input boundary that u .. w stand for within it of `path`, and any other
  // that was within it of a replaced edge (it may have leant on that edge:
  // an apex move leaves the input vertices of the edge it removes to its
  // neighbours) within it of `path` or of the kept edges on either side.
  bool within_tolerance(int u, int w, const std::vector<Vec2>& path) const {
    if (!std::isfinite(tolerance_)) return true;
    for (int q = origin_[u];; q = original_next_[q]) {
      if (path_distance(original_[q], path) > tolerance_) return false;
      if (q == origin_[w]) break;
    }
    std::vector<Vec2> replaced{pt_[u]};
    Eigen::AlignedBox2d reach;
    reach.extend(pt_[u]);
    for (int q = next_[u];; q = next_[q]) {
      replaced.push_back(pt_[q]);
      reach.extend(pt_[q]);
      if (q == w) break;
    }
    reach.min().array() -= tolerance_;
    reach.max().array() += tolerance_;
    const std::vector<Vec2> before{pt_[prev_[u]], pt_[u]}, after{pt_[w], pt_[next_[w]]};
    for (const Vec2& p : original_) {
      if (!reach.contains(p) || path_distance(p, replaced) > tolerance_) continue;
      if (path_distance(p, path) > tolerance_ && path_distance(p, before) > tolerance_ &&
          path_distance(p, after) > tolerance_)
        return false;
    }
    return true;
  }

  // A new vertex x lies within the tolerance of that stretch of input boundary.
  bool near_input(const Vec2& x, int u, int w) const {
    if (!std::isfinite(tolerance_)) return true;
    for (int q = origin_[u]; q != origin_[w]; q = original_next_[q])
      if (segment_distance(x, original_[q], original_[original_next_[q]]) <= tolerance_) return true;
    return false;
  }

  std::vector<Vec2> pt_;
  std::vector<Vec2> original_;
  std::vector<int> original_next_, origin_;
  double tolerance_ = std::numeric_limits<double>::infinity();
  std::vector<int> next_, prev_, ring_of_, size_, version_;
  std::vector<char> alive_;
  std::priority_queue<Candidate> heap_;
};

// Every ring of the object in its stored orientation (outlines and islands
// counter-clockwise, holes clockwise) has the object on its left, so growing
// the left of every ring grows the object (outer bound: outlines and islands
// grow, holes shrink) and growing the right shrinks it (inner bound: holes
// grow). All rings are simplified together, so none crosses another.
std::vector<std::vector<Vec2>> rings_with_object_on_left(const Object& object) {
  std::vector<std::vector<Vec2>> rings = object.polygons;
  for (const auto& ring : object.nested) rings.push_back(ring.points);
  return rings;
}

int ring_count(const Object& object) { return static_cast<int>(object.polygons.size() + object.nested.size()); }

// The bound's rings nest as the object's do (no move crosses a ring), so each
// nested ring keeps its level, parent and file number; checked, not assumed.
void keep_nesting_of(const Object& object, Object& bound) {
  bool same = bound.polygons.size() == object.polygons.size() && bound.nested.size() == object.nested.size();
  for (std::size_t i = 0; same && i < object.nested.size(); ++i) {
    same = bound.nested[i].level == object.nested[i].level && bound.nested[i].parent == object.nested[i].parent;
    bound.nested[i].file_polygon = object.nested[i].file_polygon;
  }
  if (!same) throw std::logic_error("simplify: a bound's rings do not nest as the object's (" + bound.source + ")");
}

Object simplified(const Object& object, bool outer, int max_vertices, double tolerance) {
  const ProgressStage progress(std::string("simplifying: the ") + (outer ? "outer" : "inner") + " bound");
  std::vector<std::vector<Vec2>> rings = rings_with_object_on_left(object);
  if (!outer)
    for (auto& ring : rings) std::reverse(ring.begin(), ring.end());
  Simplifier s(rings);
  s.set_tolerance(tolerance);
  const int reached = s.run(max_vertices);
  const char* which = outer ? "outer" : "inner";
  if (reached > max_vertices && !std::isfinite(tolerance))
    throw_input_error(object.source, std::string("cannot simplify the ") + which + " bound to " +
                                         std::to_string(max_vertices) + " vertices (stuck at " +
                                         std::to_string(reached) + ")");
  Object out;
  out.dimension = 2;
  out.source = object.source + " (simplified " + which + " bound)";
  out.polygons = s.rings();
  if (!outer)
    for (auto& ring : out.polygons) std::reverse(ring.begin(), ring.end());
  validate_polygons(out);  // sorts the rings back into outlines and nested rings by level
  out.notes.clear();
  keep_nesting_of(object, out);
  return out;
}

void check_simplifiable(const Object& object) {
  if (object.dimension != 2)
    throw_input_error(object.source, "simplify: 3D meshes are not supported by this version (2D polygons only)");
}

// `small` inside `large`, ring by ring (the two nest alike): outlines and
// islands (even levels) of `small` inside the same ring of `large`, holes
// (odd levels) of `large` inside the same hole of `small`. A point of small
// then lies in some solid ring of small and none of its holes, so in the same
// ring of large and none of large's (smaller) holes.
std::optional<std::string> nested_containment_problem(const Object& small, const Object& large,
                                                      const std::string& small_name, const std::string& large_name) {
  if (auto p = polygon_containment_problem(small.polygons, large.polygons, small_name, large_name)) return p;
  for (std::size_t i = 0; i < small.nested.size(); ++i) {
    const bool hole = small.nested[i].level % 2 == 1;
    const auto& a = hole ? large.nested[i] : small.nested[i];
    const auto& b = hole ? small.nested[i] : large.nested[i];
    const std::string a_name = (hole ? large_name : small_name) + "'s nested ring " + std::to_string(i);
    const std::string b_name = (hole ? small_name : large_name) + "'s nested ring " + std::to_string(i);
    if (auto p = polygon_containment_problem({a.points}, {b.points}, a_name, b_name)) return p;
  }
  return std::nullopt;
}

// Each move keeps the containment by construction; verify it exactly anyway.
ShapeBounds verified(const Object& object, ShapeBounds b) {
  if (auto p = nested_containment_problem(b.inner, object, "simplified inner bound", "object"))
    throw std::logic_error("simplify_conservative: " + *p);
  if (auto p = nested_containment_problem(object, b.outer, "object", "simplified outer bound"))
    throw std::logic_error("simplify_conservative: " + *p);
  return b;
}

}  // namespace

ShapeBounds simplify_conservative(const Object& object, int max_vertices) {
  check_simplifiable(object);
  const int minimum = 3 * ring_count(object);
  if (max_vertices < minimum)
    throw_input_error(object.source, "simplify: --max-vertices " + std::to_string(max_vertices) +
                                         " is below 3 per polygon (" + std::to_string(minimum) + ")");
  const double unlimited = std::numeric_limits<double>::infinity();
  return verified(object, {simplified(object, false, max_vertices, unlimited),
                           simplified(object, true, max_vertices, unlimited)});
}

ShapeBounds simplify_within(const Object& object, double tolerance) {
  check_simplifiable(object);
  if (!std::isfinite(tolerance) || !(tolerance > 0.0))
    throw_input_error(object.source, "--tolerance: must be a finite number > 0, got " + round_trip_number(tolerance));
  const int minimum = 3 * ring_count(object);
  return verified(object, {simplified(object, false, minimum, tolerance), simplified(object, true, minimum, tolerance)});
}

}  // namespace caging
