#include "caging/roadmaps/n_finger_caging.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include "caging/solvers/convex_solver.h"
#include "caging/support/error.h"
#include "caging/solvers/polytope_distance.h"
#include "caging/roadmaps/squeeze_roadmap.h"
#include "caging/decomposition/workspace.h"
#include "roadmaps/engine_by_dimension.h"
#include "roadmaps/roadmap_tolerance.h"
#include "roadmaps/solution_order.h"

namespace caging {
namespace {

using internal::kRoadmapTolerance;

template <int D>
HalfSpaces<D> cell_half_spaces(const CellComplex<D>& cx, int cell) {
  return {cx.cells[cell].normals, cx.cells[cell].offsets};
}

// Thin cells. A mesh whose coordinates were rounded has faces that are
// nearly but not exactly coplanar, and its tetrahedralization then holds
// slivers: cells of width ~1e-8 whose face planes meet at angles near zero.
// No active-set method resolves such rows (the fast path gives up and the
// barrier path returns values off by 1e-5, enough to invent cages). A cell
// thinner than kThinWidth is therefore replaced, for the solvers only, by a
// well-conditioned polytope containing it: the slab across its thin
// direction widened by kThinMargin on each side (so that a neighbour's face,
// at an angle near zero to the slab, never meets the slab's far face inside
// the cell), cut by the prism over its outline in that plane. A larger free
// space only adds motions, so no false cage can come of it; values drop by
// about kThinMargin at most (normalized units: the object's radius is 1).
constexpr double kThinWidth = 1e-6;
constexpr double kThinMargin = 1e-5;

template <int D>
void append_row(HalfSpaces<D>& p, const Eigen::Matrix<double, D, 1>& normal, double offset) {
  p.normals.push_back(normal);
  p.offsets.push_back(offset);
}

// The superset described above, or nothing when the cell is not thin.
template <int D>
std::optional<HalfSpaces<D>> thin_cell_superset(const CellComplex<D>& cx, int cell) {
  using Vec = Eigen::Matrix<double, D, 1>;
  const auto& ids = cx.cells[cell].vertices;
  Vec centre = Vec::Zero();
  for (int v : ids) centre += cx.points[v];
  centre /= static_cast<double>(ids.size());
  Eigen::MatrixXd m(static_cast<Eigen::Index>(ids.size()), D);
  for (std::size_t i = 0; i < ids.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = (cx.points[ids[i]] - centre).transpose();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullV);
  const Eigen::MatrixXd V = svd.matrixV();
  auto extent = [&](const Vec& u) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int v : ids) {
      lo = std::min(lo, u.dot(cx.points[v]));
      hi = std::max(hi, u.dot(cx.points[v]));
    }
    return std::pair{lo, hi};
  };
  const Vec n = V.col(D - 1);
  const auto [lo, hi] = extent(n);
  if (hi - lo >= kThinWidth) return std::nullopt;
  HalfSpaces<D> p;
  append_row<D>(p, n, hi + kThinMargin);
  append_row<D>(p, -n, -(lo - kThinMargin));
  // The outline in the plane: in 3D the convex hull of the projected vertices.
  std::vector<Vec> outline;
  if constexpr (D == 3) {
    const Vec e1 = V.col(0), e2 = V.col(1);
    std::vector<Eigen::Vector2d> q;
    for (int v : ids) q.emplace_back(e1.dot(cx.points[v]), e2.dot(cx.points[v]));
    std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y(); });
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
    };
    std::vector<Eigen::Vector2d> hull(2 * q.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {  // Andrew's monotone chain, counter-clockwise
      while (k >= 2 && cross(hull[k - 2], hull[k - 1], q[i]) <= 0) --k;
      hull[k++] = q[i];
    }
    for (std::size_t i = q.size() - 1, t = k + 1; i > 0; --i) {
      while (k >= t && cross(hull[k - 2], hull[k - 1], q[i - 1]) <= 0) --k;
      hull[k++] = q[i - 1];
    }
    hull.resize(k > 1 ? k - 1 : k);
    // Every edge, short ones too: any direction with its vertices' largest
    // offset bounds the cell, and dropping one would let its neighbours run on.
    for (std::size_t i = 0; hull.size() >= 3 && i < hull.size(); ++i) {
      const Eigen::Vector2d d = hull[(i + 1) % hull.size()] - hull[i];
      const Eigen::Vector2d u(d.y() / d.norm(), -d.x() / d.norm());
      outline.push_back(u.x() * e1 + u.y() * e2);
    }
  }
  for (const Vec& u : outline) append_row<D>(p, u, extent(u).second);
  // The bounding box in the plane as well; widened like the slab across a
  // second thin direction (a needle), whose rows would be as ill-conditioned.
  for (int k = 0; k + 1 < D; ++k) {
    const Vec u = V.col(k);
    const auto [a, b] = extent(u);
    const double margin = b - a < kThinWidth ? kThinMargin : 0.0;
    append_row<D>(p, u, b + margin);
    append_row<D>(p, -u, -(a - margin));
  }
  return p;
}

// A shared facet is the intersection of its two cells: both H-representations
// stacked, rows repeated exactly (a shared box face) once (the solver turns
// the opposite rows into one equality). An overlap of a cover has its own
// rows (stacking would repeat the box's rows), except next to a thin cell,
// whose superset replaces its rows. `cells`: each cell's region as the
// solvers see it.
template <int D>
HPolytope facet_polytope(const CellComplex<D>& cx, int facet, const std::vector<HalfSpaces<D>>& cells,
                         const std::vector<char>& thin) {
  const auto& f = cx.facets[facet];
  if (!f.normals.empty() && !thin[f.cells[0]] && !thin[f.cells[1]]) return to_hpolytope<D>({f.normals, f.offsets});
  return to_hpolytope<D>(stacked(cells[f.cells[0]], cells[f.cells[1]], /*tolerance=*/0.0));
}

// Minimum distances by convex pieces (chapter VI), and why the reported cages
// are safe for the constraint the user wrote, |x_i - x_j| >= r.
//
// The pieces OVER-approximate the allowed set: their union A contains
// F = {|Delta| >= r} (finger_constraints.h). The roadmap computes, over the
// free space with A in place of F, the least level c at which a placement
// can escape. Every escape path that respects F respects A, so for a
// placement x that satisfies F:  no escape below c in A  =>  no escape below
// c under the true constraint. A reported critical value is therefore never
// above the true one (it may be below it: the approximation can only lose
// cages or lower critical values, never invent them). Exits stay true exits:
// the pieces depend on Delta only, so A is translation invariant and every
// formation in a half-space exit cell translates away (Proposition 16). An
// under-approximation would be unsafe: an escape through F \ A would be missed.
//
// What is claimed, precisely: every placement in a reported set that
// satisfies the user's constraints and has dispersion below the critical
// value is caged. The representative is chosen to satisfy them (inner
// pieces, below); query() tests the exact constraints. Not claimed: that the
// fingers can reach every such placement with the always-active mindist on
// (reachability is judged in A, which allows slightly closer fingers).
//
// One mindist constraint as a piece slot: fingers and pieces (normalized offset).
struct MinDistSlot {
  int i = 0;
  int j = 1;
  double distance = 0.0;  // user units, for matching under symmetries
  MinDistPieces pieces;
  double exact_offset = 0.0;  // the distance, normalized: n_q . Delta >= it implies |Delta| >= distance
};

// A finger permutation p of the dispersion is a symmetry of the problem when
// it maps every constraint kind onto itself (Y.col(k) = X.col(p[k]): the
// constraint (a, b) on Y is (p[a], p[b]) on X). For the mindist slots it also
// says where each slot of the relabelled key comes from: the same pair gives
// the same pieces, the swapped pair the negated pieces (which an odd piece
// count does not have: then p is no symmetry).
struct ProblemSymmetry {
  std::vector<int> perm;
  std::vector<std::pair<int, bool>> slot_source;  // per slot: source slot, negated
};

// The permutations (real fingers, then ghosts) that keep the dispersion and
// map the constraint set onto itself (a mindist's orientation aside). Ghost
// fingers (numbered after the n real ones) are relabelled among themselves
// only: each dispersion symmetry is tried with every permutation of the
// ghosts (the roadmap's keys hold the real fingers only: every ghost is in
// the one ghost cell, so the roadmap sees the real part of each).
std::vector<std::vector<int>> constraint_symmetries(const Dispersion& dispersion, int ghosts,
                                                    const std::vector<DistanceConstraint>& constraints,
                                                    const std::vector<FingerConstraint>& others) {
  auto normalized = [](std::vector<std::tuple<int, int, int, double, int>> v) {
    for (auto& [kind, i, j, d, extra] : v)
      if (i > j && kind != 2) std::swap(i, j);
    std::sort(v.begin(), v.end());
    return v;
  };
  // (kind, i, j, value, extra): 0 maxdist always, 1 maxdist toggleable, 2 between (i, j ordered so the ratio is <= 1/2), 3 mindist.
  auto describe = [&](const std::vector<int>* p) {
    auto f = [&](int x) { return p == nullptr ? x : (*p)[x]; };
    std::vector<std::tuple<int, int, int, double, int>> v;
    for (const auto& c : constraints) v.emplace_back(0, f(c.i), f(c.j), c.distance, 0);
    for (const auto& c : others) {
      if (c.kind == FingerConstraint::Kind::kMaxDist) v.emplace_back(c.toggleable ? 1 : 0, f(c.i), f(c.j), c.distance, 0);
      if (c.kind == FingerConstraint::Kind::kMinDist) v.emplace_back(3, f(c.i), f(c.j), c.distance, c.pieces);
      if (c.kind == FingerConstraint::Kind::kBetween) {
        int a = f(c.i), b = f(c.j);
        double r = c.ratio;
        if (r > 0.5 || (r == 0.5 && a > b)) std::swap(a, b), r = 1.0 - r;
        v.emplace_back(2, a, b, r, f(c.k));
      }
    }
    return normalized(v);
  };
  const auto base = describe(nullptr);
  const int n = dispersion.fingers();
  std::vector<int> ghost_perm(ghosts);
  std::iota(ghost_perm.begin(), ghost_perm.end(), n);
  std::vector<std::vector<int>> full;
  for (const auto& real : dispersion.symmetries()) {
    std::vector<int> g = ghost_perm;
    do {
      std::vector<int> p = real;
      p.insert(p.end(), g.begin(), g.end());
      full.push_back(std::move(p));
    } while (std::next_permutation(g.begin(), g.end()));
  }
  std::erase_if(full, [&](const std::vector<int>& p) { return describe(&p) != base; });
  return full;
}

// Which slot and orientation slot c's pair (i, j) goes to under p: the first
// unused slot of the same distance and piece count on {p[i], p[j]};
// `reversed` when it is (p[j], p[i]). -1 when none.
int matching_slot(const std::vector<int>& p, int i, int j, double distance, int pieces,
                  const std::vector<std::tuple<int, int, double, int>>& slots, const std::vector<char>& used,
                  bool& reversed) {
  const int a = p[i], b = p[j];
  for (std::size_t q = 0; q < slots.size(); ++q) {
    const auto& [qi, qj, qd, qn] = slots[q];
    if (used[q] || qd != distance || qn != pieces) continue;
    if ((qi == a && qj == b) || (qi == b && qj == a)) {
      reversed = qi == b;
      return static_cast<int>(q);
    }
  }
  return -1;
}

// Odd piece counts (2D): the N-gon has no opposite faces, so a symmetry that
// maps a mindist pair onto another one reversed relabels a cage onto one
// computed with the other slot's pieces negated, a different approximation.
// Orienting the slots (x_j - x_i or x_i - x_j) so that every such map keeps
// the orientation makes those symmetries exact. It is a two-colouring: each
// symmetry says "same" or "opposite" for the pairs of slots it maps; the
// symmetries are taken in order and one whose relations contradict those
// taken is left out (it then maps some odd slot onto itself reversed, up to
// the symmetries taken, which no orientation of an odd N-gon can follow:
// that needs a centrally symmetric polygon). Even counts and 3D (the
// dodecahedron) have the negated pieces and need no orientation.
void orient_odd_mindist(const std::vector<std::vector<int>>& perms, int dimension,
                        std::vector<FingerConstraint>& others) {
  if (dimension != 2) return;
  std::vector<std::size_t> index;  // odd-count mindist constraints of `others`
  std::vector<std::tuple<int, int, double, int>> slots;
  for (std::size_t k = 0; k < others.size(); ++k)
    if (others[k].kind == FingerConstraint::Kind::kMinDist && others[k].pieces % 2 == 1) {
      index.push_back(k);
      slots.emplace_back(others[k].i, others[k].j, others[k].distance, others[k].pieces);
    }
  if (slots.empty()) return;
  const int m = static_cast<int>(slots.size());
  // Union-find with the parity of each slot relative to its root.
  std::vector<int> parent(m), parity(m, 0);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](auto&& self, int v) -> std::pair<int, int> {
    if (parent[v] == v) return {v, 0};
    const auto [r, pr] = self(self, parent[v]);
    parent[v] = r;
    parity[v] ^= pr;
    return {r, parity[v]};
  };
  for (const auto& p : perms) {
    std::vector<std::tuple<int, int, int>> relations;  // slot, slot, opposite
    std::vector<char> used(slots.size(), 0);
    bool ok = true;
    for (int c = 0; c < m && ok; ++c) {
      bool reversed = false;
      const auto& [ci, cj, cd, cn] = slots[c];
      const int q = matching_slot(p, ci, cj, cd, cn, slots, used, reversed);
      if (q < 0) ok = false;
      else used[q] = 1, relations.emplace_back(c, q, reversed ? 1 : 0);
    }
    if (!ok) continue;
    // Tentatively join; keep only if consistent.
    const auto saved_parent = parent;
    const auto saved_parity = parity;
    for (const auto& [a, b, opposite] : relations) {
      const auto [ra, pa] = find(find, a);
      const auto [rb, pb] = find(find, b);
      if (ra == rb) {
        if ((pa ^ pb) != opposite) ok = false;
      } else {
        parent[std::max(ra, rb)] = std::min(ra, rb);
        parity[std::max(ra, rb)] = pa ^ pb ^ opposite;
      }
      if (!ok) break;
    }
    if (!ok) parent = saved_parent, parity = saved_parity;
  }
  for (int c = 0; c < m; ++c)
    if (find(find, c).second == 1) std::swap(others[index[c]].i, others[index[c]].j);
}

// The symmetries of the roadmap: each permutation of `perms` whose mindist
// slots all map onto slots (the same orientation, or reversed with the
// negated pieces, which odd counts lack).
std::vector<ProblemSymmetry> problem_symmetries(const std::vector<std::vector<int>>& perms, int n,
                                                const std::vector<MinDistSlot>& slots) {
  std::vector<ProblemSymmetry> out;
  for (const auto& p : perms) {
    ProblemSymmetry s{std::vector<int>(p.begin(), p.begin() + n), {}};
    std::vector<char> used(slots.size(), 0);
    bool ok = true;
    for (std::size_t c = 0; c < slots.size() && ok; ++c) {
      const int a = p[slots[c].i], b = p[slots[c].j];
      int found = -1;
      bool negated = false;
      for (std::size_t q = 0; q < slots.size() && found < 0; ++q) {
        if (used[q] || slots[q].distance != slots[c].distance ||
            slots[q].pieces.normals.size() != slots[c].pieces.normals.size())
          continue;
        if (slots[q].i == a && slots[q].j == b) found = static_cast<int>(q);
        else if (slots[q].i == b && slots[q].j == a && slots[q].pieces.negated[0] >= 0)
          found = static_cast<int>(q), negated = true;
      }
      if (found < 0) ok = false;
      else used[found] = 1, s.slot_source.emplace_back(found, negated);
    }
    if (ok) out.push_back(std::move(s));
  }
  return out;
}

// A 3D hinge's axis ghost g that no other constraint names (thesis 6.4:
// |x_j - x_g| = h, |x_i - x_g| = sqrt(ra^2 + h^2), |x_k - x_g| = sqrt(rb^2 + h^2)
// with the links |x_i - x_j| = ra, |x_j - x_k| = rb). The three ghost
// distances say that both links are perpendicular to the axis x_g - x_j of
// length h, and for point fingers that takes nothing from the real fingers:
// at any placement with the two link lengths there is such an axis (h times
// a unit vector perpendicular to both links: their normalized cross product,
// or any perpendicular when they are parallel), and along any path of the
// real fingers the axis follows continuously (the cross product's direction
// up to sign, which may turn only where the links are parallel: there the
// axis may rotate about them while the fingers wait, which changes no
// dispersion). So the real fingers' placements, and their connections at
// each dispersion, are exactly those of the two links alone: the ghost and
// its three distances are dropped from the roadmap (saving three mindist
// slots, 12^3 piece choices in 3D) and the axis is put back in the
// representatives. Ghosts named by anything else are kept as variables.
struct HingeAxis {
  int ghost = 0;  // user index
  int i = 0, j = 0, k = 0;
  double h = 0.0;  // user units
};

std::vector<HingeAxis> private_hinge_axes(int n, int ghosts, std::vector<DistanceConstraint>& max_in,
                                          std::vector<FingerConstraint>& cons_in, std::vector<int>& kept) {
  std::vector<HingeAxis> out;
  std::vector<char> drop(cons_in.size(), 0);
  std::vector<int> new_index(n + ghosts, -1);
  for (int f = 0; f < n; ++f) new_index[f] = f;
  kept.clear();
  auto names = [](const FingerConstraint& c, int f) { return c.i == f || c.j == f || c.k == f; };
  for (int g = n; g < n + ghosts; ++g) {
    bool ok = true;
    for (const auto& c : max_in) ok = ok && c.i != g && c.j != g;
    std::vector<std::size_t> mine;
    std::string spec;
    for (std::size_t q = 0; q < cons_in.size() && ok; ++q) {
      if (!names(cons_in[q], g)) continue;
      const auto& c = cons_in[q];
      if (c.hinge_axis_spec.empty() || (!spec.empty() && c.hinge_axis_spec != spec) || c.toggleable ||
          c.kind == FingerConstraint::Kind::kBetween)
        ok = false;
      spec = c.hinge_axis_spec;
      mine.push_back(q);
    }
    ok = ok && mine.size() == 6;
    // Partner -> distance, each with one maxdist and one mindist of that distance.
    std::map<int, std::pair<double, int>> partner;  // distance, kinds seen (bit 0 max, bit 1 min)
    for (std::size_t q : mine) {
      if (!ok) break;
      const auto& c = cons_in[q];
      const int other = c.i == g ? c.j : c.i;
      auto [it, fresh] = partner.try_emplace(other, c.distance, 0);
      if (!fresh && it->second.first != c.distance) ok = false;
      it->second.second |= c.kind == FingerConstraint::Kind::kMaxDist ? 1 : 2;
    }
    ok = ok && partner.size() == 3;
    for (const auto& [f, dk] : partner) ok = ok && dk.second == 3 && f < n;
    if (!ok) {
      new_index[g] = n + static_cast<int>(kept.size());
      kept.push_back(g);
      continue;
    }
    // The pivot j is the nearest partner (h < sqrt(r^2 + h^2)); the links
    // (i, j) and (j, k) must be fixed distances of the same hinge with the
    // lengths the ghost distances imply.
    HingeAxis axis;
    axis.ghost = g;
    axis.h = std::numeric_limits<double>::infinity();
    for (const auto& [f, dk] : partner)
      if (dk.first < axis.h) axis.h = dk.first, axis.j = f;
    std::vector<int> ends;
    for (const auto& [f, dk] : partner)
      if (f != axis.j) ends.push_back(f);
    axis.i = ends[0], axis.k = ends[1];
    for (int end : ends) {
      const double arm = partner[end].first;
      const double link = std::sqrt(std::max(0.0, arm * arm - axis.h * axis.h));
      int kinds = 0;
      for (const auto& c : cons_in)
        if (c.hinge_axis_spec == spec && !names(c, g) &&
            ((c.i == end && c.j == axis.j) || (c.j == end && c.i == axis.j)) &&
            std::abs(c.distance - link) <= 1e-12 * arm)
          kinds |= c.kind == FingerConstraint::Kind::kMaxDist ? 1 : 2;
      ok = ok && kinds == 3;
    }
    if (!ok) {
      new_index[g] = n + static_cast<int>(kept.size());
      kept.push_back(g);
      continue;
    }
    for (std::size_t q : mine) drop[q] = 1;
    out.push_back(axis);
  }
  std::vector<FingerConstraint> rest;
  for (std::size_t q = 0; q < cons_in.size(); ++q) {
    if (drop[q]) continue;
    FingerConstraint c = cons_in[q];
    c.i = new_index[c.i];
    c.j = new_index[c.j];
    if (c.k >= 0) c.k = new_index[c.k];
    rest.push_back(std::move(c));
  }
  cons_in = std::move(rest);
  for (auto& c : max_in) c.i = new_index[c.i], c.j = new_index[c.j];
  return out;
}

}  // namespace

template <int D>
struct NFingerEngine {
  Workspace<D> workspace;
  CellComplex<D> cover;  // the overlapping cover, or the partition with exit slabs laid over it, when used
  const CellComplex<D>* cells = nullptr;  // the roadmap's cells: &cover or &workspace.decomposition.coarse
  /// The partition with slabs laid over it: its cell count (the slabs follow);
  /// -1 otherwise.
  int overlay_base = -1;
  std::unique_ptr<Dispersion> dispersion;
  /// With ghost fingers: the same terms over real + ghost fingers (a ghost is
  /// a free variable with no term, so the value is the real fingers' dispersion
  /// exactly); the solvers work with it. Else null (the solvers use `dispersion`).
  std::unique_ptr<Dispersion> solver_dispersion;
  std::unique_ptr<ConvexSolver> solver;
  /// Ghost fingers: the region of each (a box around the workspace box, wide
  /// enough that it never binds: the ghost is within its maxdist chain of a
  /// real finger, which is in the workspace box), and that box's half-width.
  int ghosts = 0;
  int user_ghosts = 0;             ///< as declared (ghosts + hinge_axes.size())
  std::vector<int> ghost_source;   ///< user index of each ghost the roadmap carries
  std::vector<HingeAxis> hinge_axes;  ///< private hinge axes, reduced exactly (see private_hinge_axes)
  std::vector<HPolytope> ghost_polytopes;
  std::vector<double> ghost_half_width;
  std::vector<MaxDistanceConstraint> max_distances;  // normalized units
  std::vector<MaxDistanceConstraint> toggleable_max;  // normalized units; active in the second pass only
  std::vector<MinDistSlot> mindist;                  // normalized offsets
  Eigen::MatrixXd equality_A;                        // between constraints (stacked z, w rows each)
  Eigen::VectorXd equality_b;
  std::vector<FingerConstraint> exact;               // every constraint as written (user units), for queries
  std::vector<std::vector<double>> cell_distance;    // quick rejection: least distance between two cells
  /// Toggleable constraints: the first pass (always-active constraints only)
  /// marks the accessible cells (section 4.6).
  std::unique_ptr<SqueezeRoadmap<D>> first_pass;
  std::vector<int> component;      // toggleable: unreachable component of each node (-1: none)
  std::vector<int> component_set;  // candidate index of each component (-1: not reported)
  int roadmap_sets = 0;            // candidates 0.. are the roadmap's sets, then the components
  std::vector<HPolytope> cell_polytopes;  // thin cells: their well-conditioned superset
  std::vector<HPolytope> facet_polytopes;
  std::vector<char> thin;  // per cell of *cells: seen through its superset
  int thin_cells = 0;
  int fingers_real = 0;  // the real fingers (the first in a key and a placement)
  std::unique_ptr<SqueezeRoadmap<D>> roadmap;
  std::vector<int> set_id;  // roadmap set -> SolutionSet::id
  double value_scale = 1.0;  // normalized dispersion -> user units
  CageResult result;

  bool exact_distance = false;  // two fingers, the distance, no constraints: GJK is exact

  /// A thin cell's finger may lie in its superset, up to kThinMargin off the
  /// free space: moves each such finger to the nearest point of its cell.
  /// True when a finger moved.
  /// Throws std::runtime_error when the nearest point cannot be found.
  bool onto_thin_cells(std::vector<Eigen::VectorXd>& x, const typename SqueezeRoadmap<D>::Key& key) const {
    if (thin_cells == 0 || exact_distance) return false;
    bool moved = false;
    const CellComplex<D>& cx = *cells;
    for (int i = 0; i < fingers_real; ++i) {  // a key holds the real fingers' cells, then the pieces
      if (!thin[key[i]]) continue;
      const auto& cell = cx.cells[key[i]];
      bool inside = true;
      for (std::size_t k = 0; k < cell.normals.size() && inside; ++k)
        inside = cell.normals[k].dot(x[i].template head<D>()) <= cell.offsets[k] + 1e-12;
      if (inside) continue;
      std::vector<Eigen::Matrix<double, D, 1>> point{x[i].template head<D>()}, corners;
      for (int v : cell.vertices) corners.push_back(cx.points[v]);
      const auto nearest = polytope_distance<D>(point, corners);
      if (!nearest.converged) throw std::runtime_error("a representative could not be moved onto its thin cell");
      x[i] = nearest.point_b;
      moved = true;
    }
    return moved;
  }

  /// The constraints as the user wrote them hold at a user-frame placement
  /// (real fingers, then ghosts); a between equality within rounding.
  bool satisfies_exact(const Placement& placement) const {
    Eigen::MatrixXd user(D, static_cast<Eigen::Index>(placement.size()));
    for (std::size_t i = 0; i < placement.size(); ++i) user.col(static_cast<Eigen::Index>(i)) = placement[i];
    for (const auto& c : exact) {
      const double tol = c.kind == FingerConstraint::Kind::kBetween ? 1e-9 * std::max(1.0, user.cwiseAbs().maxCoeff()) : 0.0;
      if (constraint_violation(c, user) > tol) return false;
    }
    return true;
  }

  /// True when x lies in the pieces of the key (within rounding).
  bool in_pieces(const std::vector<Eigen::VectorXd>& x, const typename SqueezeRoadmap<D>::Key& key) const {
    for (std::size_t c = 0; c < mindist.size(); ++c) {
      const auto& m = mindist[c];
      if (m.pieces.normals[key[fingers_real + c]].dot(x[m.j] - x[m.i]) < m.pieces.offset - 1e-12) return false;
    }
    return true;
  }

  /// Finger regions in the partition's cell ids, as a partition's results
  /// report them: an overlaid slab becomes the partition cells it overlaps.
  std::vector<std::vector<int>> partition_regions(std::vector<std::vector<int>> regions) const {
    if (overlay_base < 0) return regions;
    for (auto& ids : regions) {
      std::vector<int> out;
      for (int c : ids) {
        if (c < overlay_base) {
          out.push_back(c);
          continue;
        }
        for (int f : cover.cell_facets[c]) {
          const auto& facet = cover.facets[f];
          const int other = facet.cells[0] == c ? facet.cells[1] : facet.cells[0];
          if (other < overlay_base) out.push_back(other);
        }
      }
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      ids = std::move(out);
    }
    return regions;
  }

  SubproblemResult minimize(const std::vector<FingerRegion>& regions, bool /*want_point*/) const {
    if (exact_distance) return polytope_minimum(regions);
    return minimize(regions, {}, true);
  }

  // The convex pieces as linear rows on z = (x_0, ..., x_{n-1}):
  // n_q . (x_j - x_i) >= offset, i.e. n_q . x_i - n_q . x_j <= -offset.
  void add_piece_row(ConfigurationCell& cell, int slot, int piece, int& row, bool inner = false) const {
    const auto& m = mindist[slot];
    const auto& nq = m.pieces.normals[piece];
    cell.linear_A.row(row).setZero();
    for (int k = 0; k < D; ++k) {
      cell.linear_A(row, m.i * D + k) = nq(k);
      cell.linear_A(row, m.j * D + k) = -nq(k);
    }
    cell.linear_b(row) = -(inner ? m.exact_offset : m.pieces.offset);
    ++row;
  }

  /// `inner`: the pieces moved out to the exact distance (each then lies in
  /// the allowed set), for representatives that satisfy the user's constraint.
  SubproblemResult minimize(const std::vector<FingerRegion>& regions, const std::vector<PieceRegion>& pieces,
                            bool with_toggleable, bool inner = false) const {
    ConfigurationCell cell;
    for (const auto& r : regions) cell.fingers.push_back(r.facet < 0 ? cell_polytopes[r.cell] : facet_polytopes[r.facet]);
    cell.fingers.insert(cell.fingers.end(), ghost_polytopes.begin(), ghost_polytopes.end());
    cell.max_distances = max_distances;
    if (with_toggleable) cell.max_distances.insert(cell.max_distances.end(), toggleable_max.begin(), toggleable_max.end());
    int rows = 0;
    for (const auto& p : pieces) rows += p.other < 0 ? 1 : 2;
    const int n = static_cast<int>(cell.fingers.size());
    cell.linear_A.resize(rows, n * D);
    cell.linear_b.resize(rows);
    int row = 0;
    for (std::size_t c = 0; c < pieces.size(); ++c) {
      add_piece_row(cell, static_cast<int>(c), pieces[c].piece, row, inner);
      if (pieces[c].other >= 0) add_piece_row(cell, static_cast<int>(c), pieces[c].other, row, inner);
    }
    cell.equality_A = equality_A;
    cell.equality_b = equality_b;
    SolveResult s = solver->solve(cell);
    if (s.status != SolveStatus::kOptimal && s.status != SolveStatus::kInfeasible) {
      // The fast path gave up: ask the reference solver before counting a
      // failure. One at a time (Ipopt's linear solver keeps global state).
      static std::mutex ipopt_mutex;
      const std::lock_guard<std::mutex> lock(ipopt_mutex);
      s = solve_with_ipopt(solver_dispersion ? *solver_dispersion : *dispersion, D, cell);
    }
    SubproblemResult out;
    if (s.status == SolveStatus::kInfeasible) {
      out.status = SubproblemResult::Status::kInfeasible;
      return out;
    }
    if (s.status != SolveStatus::kOptimal) {
      out.status = SubproblemResult::Status::kNumericalFailure;
      return out;
    }
    out.value = s.value;
    for (Eigen::Index k = 0; k < s.placement.cols(); ++k) out.minimizer.push_back(s.placement.col(k));
    return out;
  }

  // Vertices of a finger's region (a cell, or an overlap / shared facet).
  const std::vector<int>& region_vertices(const FingerRegion& r) const {
    return r.facet < 0 ? cells->cells[r.cell].vertices : cells->facets[r.facet].vertices;
  }
  /// Support function h(u) = max u.x of finger f's region (a ghost's: its box).
  double support(const std::vector<FingerRegion>& regions, int f, const Eigen::VectorXd& u) const {
    if (f >= static_cast<int>(regions.size())) return u.cwiseAbs().sum() * ghost_half_width[f - regions.size()];
    return support(regions[f], u);
  }
  double support(const FingerRegion& r, const Eigen::VectorXd& u) const {
    double best = -std::numeric_limits<double>::infinity();
    for (int v : region_vertices(r)) best = std::max(best, u.dot(cells->points[v]));
    return best;
  }

  // Section 6.7: pairwise tests that need no solve. Exact on the safe side:
  // they only reject what is certainly infeasible (margins 1e-9).
  bool infeasible_quick(const std::vector<FingerRegion>& regions, const std::vector<PieceRegion>& pieces,
                        bool with_toggleable) const {
    const int n = static_cast<int>(regions.size());
    auto too_far = [&](const MaxDistanceConstraint& c) {
      if (c.i >= n || c.j >= n) return false;  // a ghost: its region meets every cell's neighbourhood
      return cell_distance[regions[c.i].cell][regions[c.j].cell] > c.distance + 1e-9;
    };
    for (const auto& c : max_distances)
      if (too_far(c)) return true;
    if (with_toggleable)
      for (const auto& c : toggleable_max)
        if (too_far(c)) return true;
    for (std::size_t c = 0; c < pieces.size(); ++c) {
      const auto& m = mindist[c];
      for (int q : {pieces[c].piece, pieces[c].other}) {
        if (q < 0) continue;
        const Eigen::VectorXd& nq = m.pieces.normals[q];
        // max over the regions of n_q . (x_j - x_i) = h_j(n_q) + h_i(-n_q).
        if (support(regions, m.j, nq) + support(regions, m.i, -nq) < m.pieces.offset - 1e-9) return true;
      }
    }
    return false;
  }

  SubproblemResult polytope_minimum(const std::vector<FingerRegion>& regions) const;

  /// A roadmap placement (real fingers, then the ghosts it carries;
  /// normalized) in the user's frame and numbering, with every private hinge
  /// axis put back: x_g = x_j + h u, u a unit vector perpendicular to both links.
  Placement user_placement(const std::vector<Eigen::VectorXd>& x) const {
    const int n = dispersion->fingers();
    Placement out(n + user_ghosts);
    for (std::size_t f = 0; f < x.size(); ++f) {
      Eigen::Matrix<double, D, 1> p;
      for (int k = 0; k < D; ++k) p(k) = x[f](k);
      const int user = static_cast<int>(f) < n ? static_cast<int>(f) : ghost_source[f - n];
      out[user] = workspace.normalization.to_user(p);
    }
    if constexpr (D == 3) {
      for (const auto& a : hinge_axes) out[a.ghost] = hinge_axis_point(out[a.i], out[a.j], out[a.k], a.h);
    }
    return out;
  }
};

template <int D>
SubproblemResult polytope_minimum_of(const CellComplex<D>& cx, const std::vector<FingerRegion>& regions);

template <int D>
SubproblemResult NFingerEngine<D>::polytope_minimum(const std::vector<FingerRegion>& regions) const {
  return polytope_minimum_of<D>(*cells, regions);
}

template <int D>
SubproblemResult polytope_minimum_of(const CellComplex<D>& cx, const std::vector<FingerRegion>& regions) {
  std::vector<Eigen::Matrix<double, D, 1>> points[2];
  for (int k = 0; k < 2; ++k) {
    const auto& ids = regions[k].facet < 0 ? cx.cells[regions[k].cell].vertices : cx.facets[regions[k].facet].vertices;
    for (int i : ids) points[k].push_back(cx.points[i]);
  }
  const auto d = polytope_distance<D>(points[0], points[1]);
  SubproblemResult out;
  if (!d.converged) {
    out.status = SubproblemResult::Status::kNumericalFailure;
    return out;
  }
  out.value = d.distance;
  out.minimizer = {d.point_a, d.point_b};
  return out;
}

struct NFingerCaging::Impl : internal::EngineByDimension<NFingerEngine> {};

namespace {

// Stage 1, the options: the checks that need no workspace (InputError on the
// first that fails).
template <int D>
void validate_options(const NFingerOptions& options) {
  const int user_ghosts = options.ghost_fingers;
  if (user_ghosts < 0 || user_ghosts > 4)
    throw InputError("ghost fingers: expected 0 to 4, got " + std::to_string(user_ghosts));
  const int user_all = options.fingers + user_ghosts;  // real fingers, then ghosts (the user's numbering)
  for (const auto& c : options.max_distances) {
    if (c.i < 0 || c.j < 0 || c.i >= user_all || c.j >= user_all || c.i == c.j)
      throw InputError("constraint maxdist " + std::to_string(c.i + 1) + " " + std::to_string(c.j + 1) +
                       ": fingers must be two different numbers from 1 to " + std::to_string(user_all));
    if (!(c.distance > 0.0) || !std::isfinite(c.distance))
      throw InputError("constraint maxdist " + std::to_string(c.i + 1) + " " + std::to_string(c.j + 1) +
                       ": the distance must be a positive finite number");
  }
  for (const auto& c : options.constraints) {
    validate_constraint(c, user_all);
    if (D == 2 && !c.hinge_axis_spec.empty())
      throw InputError("constraint '" + c.hinge_axis_spec +
                       "': the hinge axis H (a ghost finger) is for 3D objects; in 2D a hinge is 'hinge I J K RA RB'");
  }
}

// The constraints the roadmap carries (user units, roadmap numbering: the
// private hinge axes taken out), sorted by how it uses them.
struct SortedConstraints {
  std::vector<DistanceConstraint> always_max;  // always-active maxdist
  std::vector<FingerConstraint> others;        // toggleable maxdist, mindist, between
  bool has_mindist = false;
  bool has_toggleable = false;
};

// Records every constraint as written (for queries) and the private hinge
// axes in the engine; returns the rest, sorted.
template <int D>
SortedConstraints sort_constraints(NFingerEngine<D>& e, const NFingerOptions& options) {
  e.exact = constraints_as_written(options.max_distances, options.constraints);
  e.user_ghosts = options.ghost_fingers;
  std::vector<DistanceConstraint> max_in = options.max_distances;
  std::vector<FingerConstraint> cons_in = options.constraints;
  e.hinge_axes = private_hinge_axes(options.fingers, options.ghost_fingers, max_in, cons_in, e.ghost_source);
  SortedConstraints out;
  out.always_max = max_in;
  for (const auto& c : cons_in) {
    if (c.kind == FingerConstraint::Kind::kMaxDist && !c.toggleable) {
      out.always_max.push_back({c.i, c.j, c.distance});
      continue;
    }
    out.has_mindist = out.has_mindist || c.kind == FingerConstraint::Kind::kMinDist;
    out.has_toggleable = out.has_toggleable || c.toggleable;
    out.others.push_back(c);
  }
  if (out.has_mindist && D == 3)
    for (const auto& c : out.others)
      if (c.kind == FingerConstraint::Kind::kMinDist && c.pieces != 12)
        throw InputError("constraint '" + to_string(c) + "': in 3D the pieces are the dodecahedron's 12 faces (pieces=12)");
  return out;
}

// Which cells the roadmap works on, and the decomposition that made them.
struct CellChoice {
  DecompositionOptions decomposition;
  bool use_cover = false;
};

// kAuto: the cover when it has fewer cells than the partition (ties go to
// the partition, whose cells meet at facets only, so it has fewer
// intersections). It is tried for one convex component, and for polygons
// small enough that the piece cover is cheap to build. Builds e.cover when
// tried; true when it is used.
template <int D, typename Shape>
bool build_cover(NFingerEngine<D>& e, const Shape& object, const NFingerOptions& options,
                 const DecompositionOptions& decomposition) {
  if constexpr (std::is_same_v<Shape, ShapeBounds>) {
    // The inside/off-P+ labels are per cell of the partition.
    if (options.cells == SqueezeCells::kCover)
      throw InputError("--decomposition cover: not with shape bounds (use merged or triangulation)");
    return false;
  } else {
    const bool convex = is_convex_object(object);
    const bool small_polygon = D == 2 && object.vertex_count() <= 64;
    const bool try_cover = options.cells == SqueezeCells::kCover ||
                           (options.cells == SqueezeCells::kAuto && (convex || small_polygon));
    if (!try_cover) return false;
    if (convex) {
      e.cover = convex_object_cover<D>(convex_object_planes<D>(object, e.workspace.normalization),
                                       decomposition.box_half_width);
    } else if (D == 2) {
      e.cover = pieces_cover<D>(e.workspace.decomposition.object_pieces, decomposition.box_half_width);
    } else {
      throw InputError(object.source + ": decomposition cover: for a 3D object only when it is one convex "
                       "component (use --decomposition merged or triangulation)");
    }
    return options.cells == SqueezeCells::kCover ||
           e.cover.cells.size() < e.workspace.decomposition.coarse.cells.size();
  }
}

// Proposition 16 exits: the fingers cannot collapse, so the exits are
// (H, ..., H) for cells H inside a half-space that misses the object. The
// normalized object lies in the unit ball, so the 2D slabs
// {x in box : +-x_k >= 1} are such cells. Safety of these exits within the
// box: a path that leaves the box through the face x_k = h first has a
// finger at x_k = h; if the formation's diameter is below h - 1 = 3 there,
// all fingers are in that slab, an exit. Critical values whose formations
// are wider than 3 object radii are beyond this model (as for every roadmap
// here, which lives in the box). With shape bounds the normalized outer bound
// lies in the unit ball.
template <int D>
std::vector<HalfSpaces<D>> exit_slabs(double box_half_width) {
  std::vector<HalfSpaces<D>> slabs;
  for (int k = 0; k < D; ++k)
    for (double sign : {1.0, -1.0}) {
      HalfSpaces<D> h = box_half_spaces<D>(box_half_width);
      Eigen::Matrix<double, D, 1> u = Eigen::Matrix<double, D, 1>::Zero();
      u(k) = -sign;
      append_row<D>(h, u, -1.0);
      slabs.push_back(std::move(h));
    }
  return slabs;
}

// The exit slabs added to the cover (kept even where a cover cell contains
// them), or on a partition (merged cells, the triangulation: non-convex
// meshes, shape bounds) laid over its cells, which keep their numbering; a
// common vertex is then no exit.
template <int D>
void add_exit_slabs(NFingerEngine<D>& e, bool use_cover, double box_half_width) {
  const std::vector<HalfSpaces<D>> slabs = exit_slabs<D>(box_half_width);
  if (use_cover) {
    std::vector<HalfSpaces<D>> rows;
    for (int c = 0; c < static_cast<int>(e.cover.cells.size()); ++c) rows.push_back(cell_half_spaces(e.cover, c));
    std::vector<char> keep(rows.size(), 0);
    rows.insert(rows.end(), slabs.begin(), slabs.end());
    keep.resize(rows.size(), 1);
    e.cover = overlapping_complex<D>(rows, keep);
  } else {
    e.cover = with_overlaid_cells<D>(e.workspace.decomposition.coarse, slabs);
    e.overlay_base = static_cast<int>(e.workspace.decomposition.coarse.cells.size());
  }
}

// Stage 2, the cells: the workspace, the cover or the partition, the exit
// slabs with mindist constraints; e.cells points at the ones used.
template <int D, typename Shape>
CellChoice make_cells(NFingerEngine<D>& e, const Shape& object, const NFingerOptions& options, bool has_mindist) {
  CellChoice choice;
  choice.decomposition = options.decomposition;
  DecompositionOptions& decomposition = choice.decomposition;
  if (options.cells == SqueezeCells::kMerged) decomposition.merge_cells = true;
  if (options.cells == SqueezeCells::kTriangulation) decomposition.merge_cells = false;
  if (options.cells == SqueezeCells::kCover) decomposition.merge_cells = false;  // only point location is used
  e.workspace = make_workspace<D>(object, decomposition);
  choice.use_cover = build_cover<D, Shape>(e, object, options, decomposition);
  if (has_mindist) add_exit_slabs<D>(e, choice.use_cover, decomposition.box_half_width);
  if (choice.use_cover || has_mindist) {
    e.cells = &e.cover;
  } else {
    e.cover = {};
    e.cells = &e.workspace.decomposition.coarse;
  }
  return choice;
}

// Each ghost's shortest chain of always-active maxdist constraints to a real
// finger (Floyd-Warshall on the constraint graph, normalized units). A real
// finger lies in the workspace box, so the ghost lies within that chain's
// length of it: a box wider by the length (plus a margin) never binds, and
// the ghost's workspace is in effect the whole space.
template <int D>
void add_ghost_boxes(NFingerEngine<D>& e, const std::vector<DistanceConstraint>& always_max, double box_half_width) {
  const int n = e.dispersion->fingers();
  const int all = n + static_cast<int>(e.ghost_source.size());
  const double scale = e.workspace.normalization.scale;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<std::vector<double>> d(all, std::vector<double>(all, inf));
  for (int a = 0; a < all; ++a) d[a][a] = 0.0;
  for (const auto& c : always_max) d[c.i][c.j] = d[c.j][c.i] = std::min(d[c.i][c.j], c.distance / scale);
  for (int k = 0; k < all; ++k)
    for (int a = 0; a < all; ++a)
      for (int b = 0; b < all; ++b) d[a][b] = std::min(d[a][b], d[a][k] + d[k][b]);
  for (int g = n; g < all; ++g) {
    double reach = inf;
    for (int r = 0; r < n; ++r) reach = std::min(reach, d[g][r]);
    if (!std::isfinite(reach))
      throw InputError("ghost finger " + std::to_string(g + 1) +
                       ": not tied to a real finger by always-active maxdist constraints (a 3D 'hinge I J K RA RB H' "
                       "ties its ghost), so its position would be unconstrained");
    const double half = box_half_width + reach + 1.0;
    e.ghost_polytopes.push_back(to_hpolytope<D>(box_half_spaces<D>(half)));
    e.ghost_half_width.push_back(half);
  }
  e.ghosts = all - n;
  e.solver_dispersion =
      std::make_unique<PairDispersion>(e.dispersion->name(), all, e.dispersion->form(), e.dispersion->terms());
}

// The half-plane exits are safe while the formation fits in the slab between
// the object's ball and the box; a wider minimum distance is refused rather
// than reported as cages that may be false.
void check_mindist_fits(const FingerConstraint& c, double scale, double box_half_width) {
  const double slab = box_half_width - 1.0;  // in object radii
  if (c.distance / scale <= slab) return;
  std::ostringstream limit;
  limit << std::setprecision(6) << slab * scale;
  throw InputError("constraint '" + to_string(c) + "': the minimum distance is above " + limit.str() + " (" +
                   std::to_string(static_cast<int>(slab)) +
                   " object radii), wider than the half-plane exits of this model can hold");
}

// Between: x_k - (1 - c) x_i - c x_j = 0, one row per coordinate. Affine
// invariant, so the same in the normalized frame.
template <int D>
void add_between_equalities(NFingerEngine<D>& e, const std::vector<FingerConstraint>& others) {
  int equalities = 0;
  for (const auto& c : others)
    if (c.kind == FingerConstraint::Kind::kBetween) equalities += D;
  const int all = e.dispersion->fingers() + e.ghosts;
  e.equality_A = Eigen::MatrixXd::Zero(equalities, all * D);
  e.equality_b = Eigen::VectorXd::Zero(equalities);
  int row = 0;
  for (const auto& c : others) {
    if (c.kind != FingerConstraint::Kind::kBetween) continue;
    for (int k = 0; k < D; ++k, ++row) {
      e.equality_A(row, c.k * D + k) = 1.0;
      e.equality_A(row, c.i * D + k) = -(1.0 - c.ratio);
      e.equality_A(row, c.j * D + k) = -c.ratio;
    }
  }
}

// Stage 3, symmetries and constraints: the ghosts' boxes, the relabelling
// symmetries (odd-count mindist slots oriented to follow them), every
// constraint in normalized units and the solver. Returns the symmetries.
template <int D>
std::vector<ProblemSymmetry> add_constraints(NFingerEngine<D>& e, SortedConstraints& sorted, double box_half_width) {
  const double scale = e.workspace.normalization.scale;
  e.value_scale = std::pow(scale, e.dispersion->scaling_degree());
  const int ghosts = static_cast<int>(e.ghost_source.size());  // the ghosts the roadmap carries
  if (ghosts > 0) add_ghost_boxes<D>(e, sorted.always_max, box_half_width);
  for (const auto& c : sorted.always_max) e.max_distances.push_back({c.i, c.j, c.distance / scale});
  const auto perms = constraint_symmetries(*e.dispersion, ghosts, sorted.always_max, sorted.others);
  orient_odd_mindist(perms, D, sorted.others);
  for (const auto& c : sorted.others) {
    if (c.kind == FingerConstraint::Kind::kMaxDist) e.toggleable_max.push_back({c.i, c.j, c.distance / scale});
    if (c.kind != FingerConstraint::Kind::kMinDist) continue;
    check_mindist_fits(c, scale, box_half_width);
    e.mindist.push_back({c.i, c.j, c.distance, mindist_pieces(D, c.distance / scale, c.pieces), c.distance / scale});
  }
  add_between_equalities<D>(e, sorted.others);
  e.solver = std::make_unique<ConvexSolver>(e.solver_dispersion ? *e.solver_dispersion : *e.dispersion, D);
  e.exact_distance = e.dispersion->name() == "distance" && sorted.always_max.empty() && sorted.others.empty();
  return problem_symmetries(perms, e.dispersion->fingers(), e.mindist);
}

// The solvers' view of the cells: each cell's polytope (a thin cell's
// superset), each facet's, and for maxdist constraints the least distance
// between two cells (quick rejection, section 6.7).
template <int D>
void add_solver_regions(NFingerEngine<D>& e) {
  const CellComplex<D>& cx = *e.cells;
  e.thin.assign(cx.cells.size(), 0);
  std::vector<HalfSpaces<D>> regions;
  for (int c = 0; c < static_cast<int>(cx.cells.size()); ++c) {
    auto superset = thin_cell_superset(cx, c);
    e.thin[c] = superset.has_value();
    regions.push_back(superset ? std::move(*superset) : cell_half_spaces(cx, c));
    e.cell_polytopes.push_back(to_hpolytope<D>(regions.back()));
  }
  e.thin_cells = static_cast<int>(std::count(e.thin.begin(), e.thin.end(), 1));
  e.fingers_real = e.dispersion->fingers();
  for (int f = 0; f < static_cast<int>(cx.facets.size()); ++f)
    e.facet_polytopes.push_back(facet_polytope(cx, f, regions, e.thin));
  if (e.max_distances.empty() && e.toggleable_max.empty()) return;
  const int m = static_cast<int>(cx.cells.size());
  e.cell_distance.assign(m, std::vector<double>(m, 0.0));
  for (int a = 0; a < m; ++a)
    for (int b = a + 1; b < m; ++b) {
      std::vector<Eigen::Matrix<double, D, 1>> pa, pb;
      for (int v : cx.cells[a].vertices) pa.push_back(cx.points[v]);
      for (int v : cx.cells[b].vertices) pb.push_back(cx.points[v]);
      const auto d = polytope_distance<D>(pa, pb);
      // Not converged: no rejection (0 is always a valid lower bound).
      e.cell_distance[a][b] = e.cell_distance[b][a] = d.converged ? std::max(0.0, d.distance - 1e-9) : 0.0;
    }
}

// Cells inside a half-space missing the object (every object vertex on the
// far side of one of the cell's rows). With shape bounds, the outer bound's
// (it holds every shape between).
template <int D, typename Shape>
std::vector<char> halfspace_exit_cells(const NFingerEngine<D>& e, const Shape& object) {
  const Object* outermost = nullptr;
  if constexpr (std::is_same_v<Shape, ShapeBounds>) outermost = &object.outer;
  else outermost = &object;
  std::vector<Eigen::Matrix<double, D, 1>> object_points;
  if constexpr (D == 2) {
    for (const auto& poly : outermost->polygons)
      for (const auto& v : poly) object_points.push_back(e.workspace.normalization.to_normalized(v));
  } else {
    for (const auto& v : outermost->mesh.vertices) object_points.push_back(e.workspace.normalization.to_normalized(v));
  }
  const CellComplex<D>& cx = *e.cells;
  std::vector<char> exits(cx.cells.size(), 0);
  for (std::size_t c = 0; c < cx.cells.size(); ++c)
    for (std::size_t r = 0; r < cx.cells[c].normals.size() && !exits[c]; ++r) {
      bool separates = !object_points.empty();
      for (const auto& v : object_points)
        separates = separates && cx.cells[c].normals[r].dot(v) >= cx.cells[c].offsets[r] - 1e-12;
      exits[c] = separates;
    }
  return exits;
}

// The symmetries as the roadmap takes them: finger permutations, and for
// each the source slot and piece map of every mindist slot.
template <int D>
void add_problem_symmetries(SqueezeProblem<D>& problem, const NFingerEngine<D>& e,
                            const std::vector<ProblemSymmetry>& symmetries) {
  for (const auto& sym : symmetries) {
    problem.symmetries.push_back(sym.perm);
    if (e.mindist.empty()) continue;
    std::vector<typename SqueezeProblem<D>::SlotMap> maps;
    for (const auto& [source, negated] : sym.slot_source) {
      typename SqueezeProblem<D>::SlotMap m;
      m.source = source;
      const auto& pieces = e.mindist[source].pieces;
      for (int q = 0; q < static_cast<int>(pieces.normals.size()); ++q)
        m.piece_map.push_back(negated ? pieces.negated[q] : q);
      maps.push_back(std::move(m));
    }
    problem.slot_symmetries.push_back(std::move(maps));
  }
}

// Stage 4, the configuration graph: one roadmap pass's problem; `second`:
// with the toggleable constraints (section 4.6). `exit_cells`: the half-space
// exits (with mindist constraints only).
template <int D>
SqueezeProblem<D> squeeze_problem(const NFingerEngine<D>& e, const std::vector<ProblemSymmetry>& symmetries,
                                  const std::vector<char>& exit_cells, bool second) {
  const NFingerEngine<D>* engine = &e;
  SqueezeProblem<D> problem;
  problem.fingers = e.dispersion->fingers();
  add_problem_symmetries<D>(problem, e, symmetries);
  problem.minimize = [engine, second](const std::vector<FingerRegion>& r, bool want) {
    if (engine->exact_distance) return engine->minimize(r, want);
    return engine->minimize(r, {}, second);
  };
  for (const auto& m : e.mindist)
    problem.slots.push_back({static_cast<int>(m.pieces.normals.size()), m.pieces.adjacent});
  problem.minimize_pieces = [engine, second](const std::vector<FingerRegion>& r, const std::vector<PieceRegion>& p,
                                             bool) { return engine->minimize(r, p, second); };
  if (!e.mindist.empty() || !e.max_distances.empty() || (second && !e.toggleable_max.empty()))
    problem.infeasible_quick = [engine, second](const std::vector<FingerRegion>& r, const std::vector<PieceRegion>& p) {
      return engine->infeasible_quick(r, p, second);
    };
  problem.piece_contains = [engine](int slot, int piece, const std::vector<Eigen::VectorXd>& x) {
    const auto& m = engine->mindist[slot];
    return m.pieces.normals[piece].dot(x[m.j] - x[m.i]) >= m.pieces.offset;
  };
  problem.halfspace_exit_cells = exit_cells;
  problem.excluded_cells = e.workspace.decomposition.coarse_in_outer;  // shape bounds (else empty)
  // Overlaid exit slabs lie outside the unit ball, hence off the outer bound.
  if (!problem.excluded_cells.empty()) problem.excluded_cells.resize(e.cells->cells.size(), 0);
  return problem;
}

// The roadmap's size estimate, for options.before_roadmap. Every choice of
// pieces multiplies the cells (an upper bound, up to the symmetries, which
// the estimate already divides out).
template <int D>
RoadmapSize roadmap_size(const NFingerEngine<D>& e, const std::vector<ProblemSymmetry>& symmetries,
                         bool has_toggleable) {
  std::vector<std::vector<int>> perms;
  for (const auto& sym : symmetries) perms.push_back(sym.perm);
  const CellComplex<D>& cx = *e.cells;
  RoadmapSize size = estimate_squeeze_roadmap(static_cast<int>(cx.cells.size()), static_cast<int>(cx.facets.size()), D,
                                              e.dispersion->fingers(), perms);
  double factor = 1.0;
  for (const auto& m : e.mindist) factor *= static_cast<double>(m.pieces.normals.size());
  size.configuration_cells *= factor;
  size.intersections *= factor;
  size.subproblems *= factor * (has_toggleable ? 2.0 : 1.0);
  size.bytes *= factor;
  return size;
}

// What a first pass adds to the stats.
struct FirstPassStats {
  long subproblems = 0;
  long failures = 0;
};

// Stage 5, propagation: the roadmap, and with toggleable constraints a first
// pass with the always-active constraints only. The first pass's accessible
// cells (connected to an exit, at any dispersion) seed the second pass, so
// that it also enumerates the components the toggleable constraints cut off.
template <int D>
FirstPassStats propagate(NFingerEngine<D>& e, const std::vector<ProblemSymmetry>& symmetries,
                         const std::vector<char>& exit_cells, bool has_toggleable, int threads) {
  FirstPassStats stats;
  const CellComplex<D>& cx = *e.cells;
  SqueezeProblem<D> final_problem = squeeze_problem<D>(e, symmetries, exit_cells, true);
  if (has_toggleable) {
    e.first_pass = std::make_unique<SqueezeRoadmap<D>>(cx, squeeze_problem<D>(e, symmetries, exit_cells, false),
                                                       kRoadmapTolerance, threads);
    const auto& fp = *e.first_pass;
    for (int v = 0; v < fp.node_count(); ++v)
      if (std::isfinite(fp.critical(v))) final_problem.seeds.push_back(fp.cells_of(v));
    stats.subproblems = fp.stats().subproblems;
    stats.failures = fp.stats().numerical_failures;
  }
  e.roadmap = std::make_unique<SqueezeRoadmap<D>>(cx, std::move(final_problem), kRoadmapTolerance, threads);
  return stats;
}

// A set that may be reported: a roadmap solution set, or a component cut off
// by the toggleable constraints.
struct Candidate {
  double critical = 0.0;
  int representative = -1;
  std::vector<int> nodes;  // filled when needed (mindist representatives)
};

// The components cut off from every exit that contain a cell accessible in
// the first pass, as candidates (appended). Those are cages at every
// dispersion: placed there without the toggleable constraints, the fingers
// can never escape once they are on (reported as unbounded). With
// always-active constraints such components are unreachable, hence no
// solution sets (section 4.5). Sets e.component and e.component_set.
template <int D>
void add_component_candidates(NFingerEngine<D>& e, std::vector<Candidate>& candidates) {
  const auto& roadmap = *e.roadmap;
  e.component = roadmap.unreachable_components();
  int components = 0;
  for (int c : e.component) components = std::max(components, c + 1);
  std::vector<char> accessible(components, 0);
  std::vector<int> lowest(components, -1);
  for (int v = 0; v < roadmap.node_count(); ++v) {
    const int c = e.component[v];
    if (c < 0) continue;
    if (lowest[c] < 0 || roadmap.value(v) < roadmap.value(lowest[c])) lowest[c] = v;
    if (!accessible[c]) {
      const int w = e.first_pass->node_of(roadmap.cells_of(v));
      accessible[c] = w >= 0 && std::isfinite(e.first_pass->critical(w));
    }
  }
  e.component_set.assign(components, -1);
  for (int c = 0; c < components; ++c) {
    if (!accessible[c]) continue;
    e.component_set[c] = static_cast<int>(candidates.size());
    candidates.push_back({std::numeric_limits<double>::infinity(), lowest[c], {}});
  }
}

// The candidate sets: the roadmap's solution sets, then (toggleable
// constraints) the cut-off components; with mindist constraints each with
// its nodes.
template <int D>
std::vector<Candidate> candidate_sets(NFingerEngine<D>& e) {
  const auto& roadmap = *e.roadmap;
  std::vector<Candidate> candidates;
  for (const auto& s : roadmap.sets()) candidates.push_back({s.critical, s.representative, {}});
  e.roadmap_sets = static_cast<int>(candidates.size());
  if (e.first_pass) add_component_candidates<D>(e, candidates);
  if (!e.mindist.empty())
    for (int v = 0; v < roadmap.node_count(); ++v) {
      int c = roadmap.set_of(v);
      if (c < 0 && !e.component.empty() && e.component[v] >= 0) c = e.component_set[e.component[v]];
      if (c >= 0) candidates[c].nodes.push_back(v);
    }
  return candidates;
}

// A candidate's representative placement (normalized), its value and node.
struct Representative {
  std::vector<Eigen::VectorXd> point;
  double value = 0.0;
  int node = -1;
};

// With mindist constraints the roadmap's minimizers satisfy the pieces, which
// may be closer than the user's distance. The representative is then the
// least placement of the set over the inner pieces (moved out to the exact
// distance, so they satisfy the user's constraint), found by branch and bound
// over the set's nodes in order of their value (a lower bound). A set
// without such a placement below its critical value holds no certified cage
// for the user's constraint: nothing.
template <int D>
std::optional<Representative> inner_pieces_representative(const NFingerEngine<D>& e, const Candidate& s) {
  const auto& roadmap = *e.roadmap;
  const int n = e.fingers_real;
  auto nodes = s.nodes;
  std::sort(nodes.begin(), nodes.end(), [&](int a, int b) {
    return roadmap.value(a) != roadmap.value(b) ? roadmap.value(a) < roadmap.value(b) : a < b;
  });
  Representative rep{{}, std::numeric_limits<double>::infinity(), s.representative};
  for (int v : nodes) {
    if (!(roadmap.value(v) < std::min(rep.value, s.critical - kRoadmapTolerance))) break;
    const auto& key = roadmap.cells_of(v);
    std::vector<FingerRegion> regions;
    for (int i = 0; i < n; ++i) regions.push_back({key[i], -1});
    std::vector<PieceRegion> pieces;
    for (std::size_t c = 0; c < e.mindist.size(); ++c) pieces.push_back({key[n + c], -1});
    const SubproblemResult r = e.minimize(regions, pieces, true, /*inner=*/true);
    if (r.status == SubproblemResult::Status::kOptimal && r.value < rep.value) {
      rep.value = r.value;
      rep.point = r.minimizer;
      rep.node = v;
    }
  }
  if (!(rep.value < s.critical - kRoadmapTolerance)) return std::nullopt;
  return rep;
}

// Stage 6, the representative of a candidate, or nothing when the set is
// not reported.
template <int D>
std::optional<Representative> representative(const NFingerEngine<D>& e, const Candidate& s) {
  const auto& roadmap = *e.roadmap;
  std::optional<Representative> rep;
  if (!e.mindist.empty()) rep = inner_pieces_representative<D>(e, s);
  else rep = Representative{roadmap.minimizer(s.representative), roadmap.value(s.representative), s.representative};
  if (!rep) return rep;
  if (e.onto_thin_cells(rep->point, roadmap.cells_of(rep->node))) {
    // Moved into the free space: still caged at the set's level if it is
    // below it, in the node's pieces, and the constraints as written hold
    // (the move is a segment inside the node's convex region, along which
    // the convex dispersion stays below its ends' larger value). Otherwise
    // the set was only a pocket of the superset's margin: not reported.
    const int n = e.fingers_real;
    Eigen::MatrixXd x(D, n);
    for (int i = 0; i < n; ++i) x.col(i) = rep->point[i];
    rep->value = e.dispersion->value(x);
    if (!(rep->value < s.critical - kRoadmapTolerance) || !e.in_pieces(rep->point, roadmap.cells_of(rep->node)))
      return std::nullopt;
    if (!e.satisfies_exact(e.user_placement(rep->point))) return std::nullopt;
  }
  return rep;
}

// The sets with a representative, in report order, into e.result (and
// e.set_id).
template <int D>
void report_sets(NFingerEngine<D>& e, const std::vector<Candidate>& candidates) {
  const auto& roadmap = *e.roadmap;
  std::vector<SolutionSet> found;
  std::vector<long> tie;
  std::vector<int> kept_sets;  // candidate of each found entry
  for (std::size_t si = 0; si < candidates.size(); ++si) {
    const auto& s = candidates[si];
    const std::optional<Representative> rep = representative<D>(e, s);
    if (!rep) continue;
    kept_sets.push_back(static_cast<int>(si));
    SolutionSet out;
    out.mode = CageMode::kSqueeze;
    out.critical_value = s.critical * e.value_scale;
    out.representative_dispersion = rep->value * e.value_scale;
    out.quality = out.critical_value - out.representative_dispersion;
    out.representative = e.user_placement(rep->point);
    out.finger_cells = e.partition_regions(roadmap.finger_regions(s.representative));
    found.push_back(std::move(out));
    tie.push_back(s.representative);
  }
  e.set_id.assign(candidates.size(), -1);
  for (int k : internal::report_order(found, tie)) {
    SolutionSet s = found[k];
    s.id = static_cast<int>(e.result.solution_sets.size());
    e.set_id[kept_sets[k]] = s.id;
    e.result.solution_sets.push_back(std::move(s));
  }
}

template <int D>
void fill_stats(NFingerEngine<D>& e, const CellChoice& choice, const FirstPassStats& first,
                std::chrono::steady_clock::time_point start) {
  const auto& roadmap = *e.roadmap;
  e.result.dimension = D;
  e.result.fingers = e.dispersion->fingers();
  e.result.ghost_fingers = e.user_ghosts;
  e.result.dispersion = e.dispersion->name();
  auto& stats = e.result.stats;
  stats.workspace_cells = static_cast<int>(e.cells->cells.size());
  stats.workspace_cells_fine = static_cast<int>(e.workspace.decomposition.fine.cells.size());
  stats.configuration_cells = roadmap.stats().configuration_cells;
  stats.squeeze_cells = choice.use_cover ? SqueezeCells::kCover
                                         : (choice.decomposition.merge_cells ? SqueezeCells::kMerged
                                                                             : SqueezeCells::kTriangulation);
  stats.thin_cells = e.thin_cells;
  stats.subproblems = roadmap.stats().subproblems + first.subproblems;
  stats.numerical_failures = roadmap.stats().numerical_failures + first.failures;
  stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The whole computation, stage by stage.
template <int D, typename Shape>
std::unique_ptr<NFingerEngine<D>> build(const Shape& object, const NFingerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  auto e = std::make_unique<NFingerEngine<D>>();
  e->dispersion = make_dispersion(options.dispersion, options.fingers, options.dispersion_params);
  validate_options<D>(options);
  SortedConstraints sorted = sort_constraints<D>(*e, options);
  const CellChoice cells = make_cells<D, Shape>(*e, object, options, sorted.has_mindist);
  const double box_half_width = cells.decomposition.box_half_width;
  const std::vector<ProblemSymmetry> symmetries = add_constraints<D>(*e, sorted, box_half_width);
  add_solver_regions<D>(*e);
  if (options.before_roadmap) options.before_roadmap(roadmap_size<D>(*e, symmetries, sorted.has_toggleable));
  std::vector<char> exit_cells;
  if (sorted.has_mindist) exit_cells = halfspace_exit_cells<D, Shape>(*e, object);
  const FirstPassStats first = propagate<D>(*e, symmetries, exit_cells, sorted.has_toggleable, options.threads);
  report_sets<D>(*e, candidate_sets<D>(*e));
  fill_stats<D>(*e, cells, first, start);
  return e;
}

// Both answers of section 5.2. Without shape bounds `inner` stays empty and
// `squeeze` is the fundamental answer.
template <int D>
TwoFingerCaging::QueryAnswer query_engine(const NFingerEngine<D>& e, const Placement& placement) {
  const int n = e.dispersion->fingers();
  const int all = n + e.user_ghosts;  // the ghosts last: they are checked against the constraints only
  if (static_cast<int>(placement.size()) != all)
    throw InputError("placement: " + std::to_string(placement.size()) + " fingers given, expected " +
                     std::to_string(all) +
                     (e.user_ghosts > 0 ? " (" + std::to_string(n) + " real, then " + std::to_string(e.user_ghosts) + " ghost)" : ""));
  // The roadmap's column of each user finger (-1: a private hinge axis, checked exactly below only).
  std::vector<int> column(all, -1);
  for (int i = 0; i < n; ++i) column[i] = i;
  for (std::size_t k = 0; k < e.ghost_source.size(); ++k) column[e.ghost_source[k]] = n + static_cast<int>(k);
  const auto& norm = e.workspace.normalization;
  const auto& d = e.workspace.decomposition;
  const bool bounded = !d.coarse_in_outer.empty();
  Eigen::MatrixXd x(D, n + e.ghosts);
  // cells: any cell (the object, or P- alone); off_outer: shape bounds, a cell
  // off the outer bound's interior (-1 when the finger is inside P+).
  typename SqueezeRoadmap<D>::Key cells(n), off_outer(n);
  TwoFingerCaging::InnerAnswer inner;
  bool in_box = true;
  for (int i = 0; i < all; ++i) {
    if (placement[i].size() != D)
      throw InputError("placement: finger " + std::to_string(i + 1) + " has " + std::to_string(placement[i].size()) +
                       " coordinates, expected " + std::to_string(D));
    if (!placement[i].allFinite())
      throw InputError("placement: finger " + std::to_string(i + 1) + " has a coordinate that is not finite");
    Eigen::Matrix<double, D, 1> user;
    for (int k = 0; k < D; ++k) user(k) = placement[i](k);
    const Eigen::Matrix<double, D, 1> p = norm.to_normalized(user);
    if (column[i] >= 0)
      for (int k = 0; k < D; ++k) x(k, column[i]) = p(k);
    if (i >= n) continue;  // a ghost: anywhere, the object's interior included
    if (p.cwiseAbs().maxCoeff() > d.box_half_width) {
      in_box = false;
      continue;
    }
    if (d.fine.locate(p, 1e-12) < 0)
      throw InputError("placement: finger " + std::to_string(i + 1) +
                       (bounded ? " is inside the object's inner bound" : " is inside the object"));
    cells[i] = e.cells->locate(p, 1e-12);  // in a cover any containing cell gives the same answer
    if (bounded) {
      // Every shape between the bounds needs each finger off the outer
      // bound's interior, in a cell that is (the one such cell containing p).
      off_outer[i] = -1;
      for (int c = 0; c < static_cast<int>(d.coarse.cells.size()) && off_outer[i] < 0; ++c) {
        if (d.coarse_in_outer[c]) continue;
        const auto& cell = d.coarse.cells[c];
        bool inside = true;
        for (std::size_t k = 0; k < cell.normals.size() && inside; ++k)
          inside = cell.normals[k].dot(p) - cell.offsets[k] <= 1e-12;
        if (inside) off_outer[i] = c;
      }
      if (off_outer[i] < 0) inner.fingers_in_outer.push_back(i + 1);
    }
  }
  TwoFingerCaging::QueryAnswer answer;
  const double delta = e.dispersion->value(x.leftCols(n));
  answer.squeeze.dispersion = answer.stretch.dispersion = delta * e.value_scale;
  inner.squeeze = inner.stretch = answer.squeeze;
  bool allowed = in_box;
  if (allowed) {
    // The constraints as the user wrote them (with the toggleable ones on):
    // a placement that violates one is not caged by them.
    allowed = e.satisfies_exact(placement);
  }
  // Each mindist constraint: a piece containing x (one exists: the pieces
  // cover the allowed set; any containing one gives the same set).
  std::vector<int> pieces;
  for (std::size_t m = 0; m < e.mindist.size() && allowed; ++m) {
    const auto& c = e.mindist[m];
    int piece = -1;
    for (std::size_t q = 0; q < c.pieces.normals.size() && piece < 0; ++q)
      if (c.pieces.normals[q].dot(x.col(c.j) - x.col(c.i)) >= c.pieces.offset) piece = static_cast<int>(q);
    if (piece < 0) allowed = false;
    pieces.push_back(piece);
  }
  // all_shapes (and without bounds): the node must be in a solution set (its
  // cells off P+); for P- alone a finite critical value suffices, P-'s own
  // (the propagation runs over all of F-; excluded nodes only join no set).
  auto answer_for = [&](typename SqueezeRoadmap<D>::Key key, bool all_shapes) {
    TwoFingerCaging::ModeAnswer a = answer.squeeze;
    for (int c : key)
      if (c < 0) return a;
    key.insert(key.end(), pieces.begin(), pieces.end());
    const int node = e.roadmap->node_of(key);
    if (node < 0) return a;
    int set = e.roadmap->set_of(node);
    const double critical = e.roadmap->critical(node);
    // Toggleable constraints: a region cut off from every exit at any dispersion.
    if (set < 0 && !e.component.empty() && e.component[node] >= 0) set = e.component_set[e.component[node]];
    const bool in_set = set >= 0 && e.set_id[set] >= 0;
    const bool node_ok = all_shapes ? in_set : (in_set || std::isfinite(critical));
    if (node_ok && delta < critical - kRoadmapTolerance) {
      a.caged = true;
      a.critical_value = critical * e.value_scale;
      if (in_set) a.solution_set = e.set_id[set];
    }
    return a;
  };
  if (!allowed) {
    if (bounded) answer.inner = std::move(inner);
    return answer;
  }
  if (!bounded) {
    answer.squeeze = answer_for(cells, true);
    return answer;
  }
  inner.squeeze = answer_for(cells, false);
  answer.squeeze = answer_for(off_outer, true);
  answer.inner = std::move(inner);
  return answer;
}

}  // namespace

std::vector<FingerConstraint> constraints_as_written(const std::vector<DistanceConstraint>& max_distances,
                                                    const std::vector<FingerConstraint>& constraints) {
  std::vector<FingerConstraint> out;
  for (const auto& c : max_distances) {
    FingerConstraint f;
    f.kind = FingerConstraint::Kind::kMaxDist;
    f.i = c.i, f.j = c.j, f.distance = c.distance;
    out.push_back(f);
  }
  out.insert(out.end(), constraints.begin(), constraints.end());
  return out;
}

NFingerCaging::NFingerCaging(const Object& object, const NFingerOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->make(object.dimension, [&](auto d) { return build<decltype(d)::value, Object>(object, options); });
}
NFingerCaging::NFingerCaging(const ShapeBounds& bounds, const NFingerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  validate_shape_bounds(bounds);
  impl_->make(bounds.outer.dimension, [&](auto d) { return build<decltype(d)::value, ShapeBounds>(bounds, options); });
}
NFingerCaging::~NFingerCaging() = default;
NFingerCaging::NFingerCaging(NFingerCaging&&) noexcept = default;
NFingerCaging& NFingerCaging::operator=(NFingerCaging&&) noexcept = default;

const CageResult& NFingerCaging::result() const {
  return impl_->visit([](const auto& e) -> const CageResult& { return e.result; });
}

TwoFingerCaging::ModeAnswer NFingerCaging::query(const Placement& placement) const { return query_both(placement).squeeze; }

TwoFingerCaging::QueryAnswer NFingerCaging::query_both(const Placement& placement) const {
  return impl_->visit([&](const auto& e) { return query_engine(e, placement); });
}

long NFingerCaging::numerical_failures() const { return result().stats.numerical_failures; }

}  // namespace caging
