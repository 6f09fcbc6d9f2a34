#include "caging/solvers/polytope_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace caging {
namespace {

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

template <int D>
struct SimplexPoint {
  Vec<D> w;  // a - b, a point of the Minkowski difference
  int ia = 0;
  int ib = 0;
};

template <int D>
struct Simplex {
  std::array<SimplexPoint<D>, D + 1> points;
  std::array<double, D + 1> weights{};
  int size = 0;
};

// Closest point to the origin of the hull of the simplex: the projection of
// the origin on the affine hull of one of its faces, the face being the one
// whose projection has positive barycentric weights and least norm. An
// exhaustive search over the (at most 15) faces is cheap and does not depend
// on the numerically fragile Voronoi-region tests of the classic Johnson rule.
template <int D>
Vec<D> reduce_to_closest(Simplex<D>& s) {
  const int n = s.size;
  double best_norm = std::numeric_limits<double>::infinity();
  int best_mask = 0;
  std::array<double, D + 1> best_weights{};
  for (int mask = 1; mask < (1 << n); ++mask) {
    std::array<int, D + 1> idx{};
    int m = 0;
    for (int i = 0; i < n; ++i)
      if (mask & (1 << i)) idx[m++] = i;
    std::array<double, D + 1> lambda{};
    if (m == 1) {
      lambda[0] = 1.0;
    } else {
      const Vec<D>& w0 = s.points[idx[0]].w;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, D, D> gram(m - 1, m - 1);
      Eigen::Matrix<double, Eigen::Dynamic, 1, 0, D, 1> rhs(m - 1);
      for (int i = 1; i < m; ++i) {
        const Vec<D> ei = s.points[idx[i]].w - w0;
        rhs(i - 1) = -ei.dot(w0);
        for (int j = 1; j < m; ++j) gram(i - 1, j - 1) = ei.dot(s.points[idx[j]].w - w0);
      }
      Eigen::LDLT<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, D, D>> ldlt(gram);
      if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) continue;
      // Reject (nearly) degenerate faces: their pivots vanish against the scale.
      const auto diag = ldlt.vectorD();
      const double scale = gram.diagonal().maxCoeff();
      if (!(diag.minCoeff() > 1e-14 * scale)) continue;
      const auto mu = ldlt.solve(rhs);
      double sum = 0.0;
      bool positive = true;
      for (int i = 1; i < m; ++i) {
        lambda[i] = mu(i - 1);
        sum += mu(i - 1);
        if (!(mu(i - 1) > 0.0)) positive = false;
      }
      lambda[0] = 1.0 - sum;
      if (!(lambda[0] > 0.0) || !positive) continue;
    }
    Vec<D> p = Vec<D>::Zero();
    for (int i = 0; i < m; ++i) p += lambda[i] * s.points[idx[i]].w;
    const double norm = p.squaredNorm();
    if (norm < best_norm) {
      best_norm = norm;
      best_mask = mask;
      best_weights = lambda;
    }
  }
  Simplex<D> reduced;
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (best_mask & (1 << i)) {
      reduced.points[m] = s.points[i];
      reduced.weights[m] = best_weights[m];
      ++m;
    }
  }
  reduced.size = m;
  s = reduced;
  Vec<D> v = Vec<D>::Zero();
  for (int i = 0; i < m; ++i) v += s.weights[i] * s.points[i].w;
  return v;
}

template <int D, class GetA, class GetB>
Simplex<D> run_gjk(int na, GetA get_a, int nb, GetB get_b, const GjkSettings& settings, int& iterations,
                   bool& converged) {
  Simplex<D> s;
  s.points[0] = {get_a(0) - get_b(0), 0, 0};
  s.weights[0] = 1.0;
  s.size = 1;
  Vec<D> v = s.points[0].w;
  double vv = v.squaredNorm();
  iterations = 0;
  converged = true;
  // Below this squared distance (relative to the inputs' squared extent) the hulls touch.
  constexpr double kTouching = 1e-28;
  for (;;) {
    if (vv <= kTouching) break;
    if (++iterations > settings.max_iterations) {
      converged = false;
      break;
    }
    int ia = 0;
    double best = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < na; ++i) {
      const double d = -v.dot(get_a(i));
      if (d > best) best = d, ia = i;
    }
    int ib = 0;
    best = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < nb; ++i) {
      const double d = v.dot(get_b(i));
      if (d > best) best = d, ib = i;
    }
    const Vec<D> w = get_a(ia) - get_b(ib);
    if (vv - v.dot(w) <= settings.relative_tolerance * vv) break;
    bool repeated = false;
    for (int i = 0; i < s.size; ++i)
      if (s.points[i].ia == ia && s.points[i].ib == ib) repeated = true;
    if (repeated) break;
    Simplex<D> candidate = s;
    candidate.points[candidate.size++] = {w, ia, ib};
    const Vec<D> next = reduce_to_closest(candidate);
    const double next_vv = next.squaredNorm();
    if (!(next_vv < vv)) break;  // no progress: v is optimal to working precision
    s = candidate;
    v = next;
    vv = next_vv;
    if (s.size == D + 1) {  // the origin is enclosed
      vv = 0.0;
      break;
    }
  }
  return s;
}

}  // namespace

template <int D>
PolytopeDistance<D> polytope_distance(const std::vector<Vec<D>>& points_a, const std::vector<Vec<D>>& points_b,
                                      const GjkSettings& settings) {
  PolytopeDistance<D> result;
  result.weights_a.assign(points_a.size(), 0.0);
  result.weights_b.assign(points_b.size(), 0.0);
  bool converged = true;
  const Simplex<D> s = run_gjk<D>(
      static_cast<int>(points_a.size()), [&](int i) -> const Vec<D>& { return points_a[i]; },
      static_cast<int>(points_b.size()), [&](int i) -> const Vec<D>& { return points_b[i]; }, settings,
      result.iterations, converged);
  result.converged = converged;
  for (int i = 0; i < s.size; ++i) {
    result.weights_a[s.points[i].ia] += s.weights[i];
    result.weights_b[s.points[i].ib] += s.weights[i];
  }
  for (std::size_t i = 0; i < points_a.size(); ++i) result.point_a += result.weights_a[i] * points_a[i];
  for (std::size_t i = 0; i < points_b.size(); ++i) result.point_b += result.weights_b[i] * points_b[i];
  result.distance = s.size == D + 1 ? 0.0 : (result.point_a - result.point_b).norm();
  if (result.distance < 1e-14) result.distance = 0.0;
  return result;
}

template <int D>
double polytope_distance_indexed(const std::vector<Vec<D>>& points, const std::vector<int>& a,
                                 const std::vector<int>& b, const GjkSettings& settings) {
  int iterations = 0;
  bool converged = true;
  const Simplex<D> s = run_gjk<D>(
      static_cast<int>(a.size()), [&](int i) -> const Vec<D>& { return points[a[i]]; },
      static_cast<int>(b.size()), [&](int i) -> const Vec<D>& { return points[b[i]]; }, settings, iterations,
      converged);
  if (s.size == D + 1) return 0.0;
  Vec<D> v = Vec<D>::Zero();
  for (int i = 0; i < s.size; ++i) v += s.weights[i] * s.points[i].w;
  const double d = v.norm();
  return d < 1e-14 ? 0.0 : d;
}

template <int D>
double point_segment_distance(const Vec<D>& p, const Vec<D>& a, const Vec<D>& b) {
  const Vec<D> ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return (a + t * ab - p).norm();
}

template PolytopeDistance<2> polytope_distance<2>(const std::vector<Vec<2>>&, const std::vector<Vec<2>>&,
                                                  const GjkSettings&);
template PolytopeDistance<3> polytope_distance<3>(const std::vector<Vec<3>>&, const std::vector<Vec<3>>&,
                                                  const GjkSettings&);
template double polytope_distance_indexed<2>(const std::vector<Vec<2>>&, const std::vector<int>&,
                                             const std::vector<int>&, const GjkSettings&);
template double polytope_distance_indexed<3>(const std::vector<Vec<3>>&, const std::vector<int>&,
                                             const std::vector<int>&, const GjkSettings&);
template double point_segment_distance<2>(const Vec<2>&, const Vec<2>&, const Vec<2>&);
template double point_segment_distance<3>(const Vec<3>&, const Vec<3>&, const Vec<3>&);

}  // namespace caging
