#include "caging/solvers/convex_solver.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "caging/support/error.h"

namespace caging {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();

using Eigen::MatrixXd;
using Eigen::VectorXd;

// The stacked problem with unit rows: A z <= b, E z = e, cones |x_i - x_j| <= d.
struct Stacked {
  int n = 0, w = 0, nv = 0;
  MatrixXd A;
  VectorXd b;
  std::vector<int> a_origin;     // index into the original inequality rows (all fingers, then linear)
  std::vector<double> a_norm;    // norm of the original row
  MatrixXd E;
  VectorXd e;
  // Origin of each equality: >= 0 an original equality row; < 0 a detected pair
  // of inequality rows -(k + 1) (k is the first row; pair_second[.] the other).
  std::vector<int> e_origin;
  std::vector<int> e_pair_second;
  std::vector<double> e_norm;
  std::vector<MaxDistanceConstraint> cones;
  double scale = 1.0;  // length scale of the data (>= 1e-300)
  int total_inequalities = 0;
  int total_equalities = 0;
  bool trivially_infeasible = false;
  VectorXd trivial_y, trivial_eta;
};

// Appends unit rows; detects opposite pairs among the rows of one group.
void add_group(Stacked& s, std::vector<VectorXd>& rows, std::vector<double>& offs, std::vector<int>& origin,
               std::vector<double>& norms, double eq_tol) {
  const int m = static_cast<int>(rows.size());
  std::vector<char> used(m, 0);
  for (int p = 0; p < m; ++p) {
    if (used[p]) continue;
    for (int q = p + 1; q < m; ++q) {
      if (used[q]) continue;
      if ((rows[p] + rows[q]).lpNorm<Eigen::Infinity>() > 1e-13) continue;
      const double sum = offs[p] + offs[q];
      if (std::abs(sum) > eq_tol * (1.0 + std::abs(offs[p]))) continue;
      used[p] = used[q] = 1;
      const int k = s.E.rows();
      s.E.conservativeResize(k + 1, s.nv);
      s.e.conservativeResize(k + 1);
      s.E.row(k) = rows[p].transpose();
      s.e(k) = 0.5 * (offs[p] - offs[q]);
      s.e_origin.push_back(-(origin[p] + 1));
      s.e_pair_second.push_back(origin[q]);
      s.e_norm.push_back(norms[p]);
      break;
    }
  }
  int k = static_cast<int>(s.A.rows());
  int keep = 0;
  for (int p = 0; p < m; ++p) keep += used[p] ? 0 : 1;
  if (keep == 0) return;
  s.A.conservativeResize(k + keep, s.nv);
  s.b.conservativeResize(k + keep);
  for (int p = 0; p < m; ++p) {
    if (used[p]) continue;
    s.A.row(k) = rows[p].transpose();
    s.b(k) = offs[p];
    s.a_origin.push_back(origin[p]);
    s.a_norm.push_back(norms[p]);
    ++k;
  }
}

// One group of inequality rows A y <= b, y the variables from `column` on
// (a finger's polytope, or the linear rows on all of z): unit rows appended
// to s (opposite pairs as equalities), zero rows passed to zero_row. `row`:
// the group's first row in the cell's numbering (advanced past the group);
// `scale` grows to the largest unit offset.
template <typename ZeroRow>
void add_inequality_group(Stacked& s, const MatrixXd& A, const VectorXd& b, int column, int& row, double& scale,
                          double eq_tol, ZeroRow&& zero_row) {
  std::vector<VectorXd> rows;
  std::vector<double> offs, norms;
  std::vector<int> origin;
  for (int r = 0; r < A.rows(); ++r, ++row) {
    const double nr = A.row(r).norm();
    if (nr == 0.0) {
      zero_row(row, b(r));
      continue;
    }
    VectorXd full = VectorXd::Zero(s.nv);
    full.segment(column, A.cols()) = A.row(r).transpose() / nr;
    rows.push_back(full);
    offs.push_back(b(r) / nr);
    norms.push_back(nr);
    origin.push_back(row);
    scale = std::max(scale, std::abs(b(r) / nr));
  }
  add_group(s, rows, offs, origin, norms, eq_tol);
}

Stacked build_stacked(const ConfigurationCell& cell, int n, int w, double eq_tol) {
  Stacked s;
  s.n = n;
  s.w = w;
  s.nv = n * w;
  s.A.resize(0, s.nv);
  s.E.resize(0, s.nv);
  int total = 0;
  for (const HPolytope& p : cell.fingers) total += static_cast<int>(p.A.rows());
  total += static_cast<int>(cell.linear_A.rows());
  s.total_inequalities = total;
  s.total_equalities = static_cast<int>(cell.equality_A.rows());
  double scale = 0.0;
  int row = 0;
  auto zero_row = [&](int origin, double off) {
    // 0 <= off: infeasible when off < 0 (certificate: the row itself)
    if (off < 0.0 && !s.trivially_infeasible) {
      s.trivially_infeasible = true;
      s.trivial_y = VectorXd::Zero(total);
      s.trivial_y(origin) = 1.0;
      s.trivial_eta = VectorXd::Zero(s.total_equalities);
    }
  };
  for (int i = 0; i < n; ++i)
    add_inequality_group(s, cell.fingers[i].A, cell.fingers[i].b, i * w, row, scale, eq_tol, zero_row);
  add_inequality_group(s, cell.linear_A, cell.linear_b, 0, row, scale, eq_tol, zero_row);
  for (int r = 0; r < cell.equality_A.rows(); ++r) {
    const double nr = cell.equality_A.row(r).norm();
    if (nr == 0.0) {
      if (cell.equality_b(r) != 0.0 && !s.trivially_infeasible) {
        s.trivially_infeasible = true;
        s.trivial_y = VectorXd::Zero(total);
        s.trivial_eta = VectorXd::Zero(s.total_equalities);
        s.trivial_eta(r) = cell.equality_b(r) > 0.0 ? -1.0 : 1.0;
      }
      continue;
    }
    const int k = s.E.rows();
    s.E.conservativeResize(k + 1, s.nv);
    s.e.conservativeResize(k + 1);
    s.E.row(k) = cell.equality_A.row(r) / nr;
    s.e(k) = cell.equality_b(r) / nr;
    s.e_origin.push_back(r);
    s.e_pair_second.push_back(-1);
    s.e_norm.push_back(nr);
    scale = std::max(scale, std::abs(s.e(k)));
  }
  for (const MaxDistanceConstraint& c : cell.max_distances) {
    s.cones.push_back(c);
    scale = std::max(scale, c.distance);
  }
  s.scale = std::max(scale, 1e-300);
  return s;
}

// ---------------------------------------------------------------------------
// Goldfarb-Idnani dual active-set method for min 1/2 x^T H x s.t. E x = e,
// A x <= b, given J = L^{-T} with H = L L^T (after eiquadprog, Gaspero's
// port of Goldfarb and Idnani 1983 / Powell's QPSOL ideas).
struct GiResult {
  enum Status { kOptimal, kInfeasible, kFailure } status = kFailure;
  VectorXd x;
  std::vector<int> active;  // active inequality rows
  VectorXd y, eta;          // Farkas multipliers (stacked rows) when infeasible
  int iterations = 0;
};

class GoldfarbIdnani {
 public:
  GoldfarbIdnani(const MatrixXd& J0, const Stacked& s, double tol, int max_iter)
      : s_(s), J_(J0), nv_(s.nv), tol_(tol), max_iter_(max_iter) {}

  GiResult run() {
    GiResult res;
    const int p = static_cast<int>(s_.E.rows()), m = static_cast<int>(s_.A.rows());
    R_ = MatrixXd::Zero(nv_, nv_);
    x_ = VectorXd::Zero(nv_);
    d_.resize(nv_);
    z_.resize(nv_);
    r_ = VectorXd::Zero(nv_ + 1);
    u_ = VectorXd::Zero(nv_ + 1);
    act_.assign(nv_ + 1, 0);
    iq_ = 0;
    rnorm_ = 1.0;
    // Equalities.
    for (int i = 0; i < p; ++i) {
      const VectorXd np = s_.E.row(i).transpose();
      compute(np);
      const double outside = d_.tail(nv_ - iq_).norm();
      if (outside <= 1e-12 * d_.norm()) {
        const double resid = np.dot(x_) - s_.e(i);
        if (std::abs(resid) <= tol_) continue;  // redundant
        res.status = GiResult::kInfeasible;
        res.y = VectorXd::Zero(m);
        res.eta = VectorXd::Zero(p);
        const double sg = resid > 0.0 ? 1.0 : -1.0;
        res.eta(i) = sg;
        for (int k = 0; k < iq_; ++k) res.eta(-act_[k] - 1) -= sg * r_(k);
        return res;
      }
      double t2 = 0.0;
      if (z_.squaredNorm() > kEps) t2 = (s_.e(i) - np.dot(x_)) / z_.dot(np);
      x_ += t2 * z_;
      u_(iq_) = t2;
      u_.head(iq_) -= t2 * r_.head(iq_);
      act_[iq_] = -i - 1;
      if (!add_constraint()) {
        res.status = GiResult::kFailure;
        return res;
      }
    }
    const int pe = iq_;  // equalities in the active set (never dropped)
    std::vector<char> in_active(m, 0), excluded(m, 0);
    VectorXd sl(m);
    int iter = 0;
    for (;;) {
      // l1: full re-evaluation of the slacks.
      if (++iter > max_iter_) {
        res.status = GiResult::kFailure;
        res.iterations = iter;
        return res;
      }
      if (m > 0) sl.noalias() = s_.b - s_.A * x_;
      std::fill(excluded.begin(), excluded.end(), 0);
      bool added = false;
      while (!added) {
        // l2: choose the most violated constraint.
        int ip = -1;
        double ss = -tol_;
        for (int k = 0; k < m; ++k)
          if (!in_active[k] && !excluded[k] && sl(k) < ss) ss = sl(k), ip = k;
        if (ip < 0) {
          res.status = GiResult::kOptimal;
          res.x = x_;
          for (int k = pe; k < iq_; ++k) res.active.push_back(act_[k]);
          res.iterations = iter;
          return res;
        }
        const VectorXd np = -s_.A.row(ip).transpose();
        u_(iq_) = 0.0;
        act_[iq_] = ip;
        for (;;) {
          // l2a
          compute(np);
          double t1 = kInf;
          int l = -1;
          for (int k = pe; k < iq_; ++k)
            if (r_(k) > 0.0 && u_(k) / r_(k) < t1) t1 = u_(k) / r_(k), l = act_[k];
          double t2 = kInf;
          if (z_.squaredNorm() > kEps) t2 = -sl(ip) / z_.dot(np);
          const double t = std::min(t1, t2);
          if (t >= kInf) {
            // np = sum_k r_k n_k: Farkas combination of ip and the active rows.
            res.status = GiResult::kInfeasible;
            res.y = VectorXd::Zero(m);
            res.eta = VectorXd::Zero(p);
            res.y(ip) = 1.0;
            for (int k = 0; k < iq_; ++k) {
              if (act_[k] < 0)
                res.eta(-act_[k] - 1) += r_(k);
              else
                res.y(act_[k]) += std::max(0.0, -r_(k));
            }
            res.iterations = iter;
            return res;
          }
          if (t2 >= kInf) {
            u_.head(iq_) -= t * r_.head(iq_);
            u_(iq_) += t;
            in_active[l] = 0;
            delete_constraint(l);
            continue;
          }
          x_ += t * z_;
          u_.head(iq_) -= t * r_.head(iq_);
          u_(iq_) += t;
          if (t == t2) {
            if (!add_constraint()) {
              // Degenerate (numerically dependent): give up on this path.
              res.status = GiResult::kFailure;
              res.iterations = iter;
              return res;
            }
            in_active[ip] = 1;
            added = true;
            break;
          }
          in_active[l] = 0;
          delete_constraint(l);
          sl(ip) = s_.b(ip) - s_.A.row(ip).dot(x_);
          if (++iter > max_iter_) {
            res.status = GiResult::kFailure;
            res.iterations = iter;
            return res;
          }
        }
      }
    }
  }

 private:
  void compute(const VectorXd& np) {
    d_.noalias() = J_.transpose() * np;
    z_.noalias() = J_.rightCols(nv_ - iq_) * d_.tail(nv_ - iq_);
    if (iq_ > 0) r_.head(iq_) = R_.topLeftCorner(iq_, iq_).triangularView<Eigen::Upper>().solve(d_.head(iq_));
  }

  bool add_constraint() {
    for (int j = nv_ - 1; j >= iq_ + 1; --j) {
      double cc = d_(j - 1), ss = d_(j);
      const double h = std::hypot(cc, ss);
      if (h == 0.0) continue;
      d_(j) = 0.0;
      ss /= h;
      cc /= h;
      if (cc < 0.0) {
        cc = -cc;
        ss = -ss;
        d_(j - 1) = -h;
      } else {
        d_(j - 1) = h;
      }
      const double xny = ss / (1.0 + cc);
      for (int k = 0; k < nv_; ++k) {
        const double t1 = J_(k, j - 1), t2 = J_(k, j);
        J_(k, j - 1) = t1 * cc + t2 * ss;
        J_(k, j) = xny * (t1 + J_(k, j - 1)) - t2;
      }
    }
    ++iq_;
    R_.col(iq_ - 1).head(iq_) = d_.head(iq_);
    if (std::abs(d_(iq_ - 1)) <= kEps * rnorm_) return false;
    rnorm_ = std::max(rnorm_, std::abs(d_(iq_ - 1)));
    return true;
  }

  void delete_constraint(int l) {
    int qq = -1;
    for (int i = 0; i < iq_; ++i)
      if (act_[i] == l) {
        qq = i;
        break;
      }
    if (qq < 0) return;
    for (int i = qq; i < iq_ - 1; ++i) {
      act_[i] = act_[i + 1];
      u_(i) = u_(i + 1);
      R_.col(i) = R_.col(i + 1);
    }
    act_[iq_ - 1] = act_[iq_];
    u_(iq_ - 1) = u_(iq_);
    act_[iq_] = 0;
    u_(iq_) = 0.0;
    R_.col(iq_ - 1).head(iq_).setZero();
    --iq_;
    if (iq_ == 0) return;
    for (int j = qq; j < iq_; ++j) {
      double cc = R_(j, j), ss = R_(j + 1, j);
      const double h = std::hypot(cc, ss);
      if (h == 0.0) continue;
      cc /= h;
      ss /= h;
      R_(j + 1, j) = 0.0;
      if (cc < 0.0) {
        R_(j, j) = -h;
        cc = -cc;
        ss = -ss;
      } else {
        R_(j, j) = h;
      }
      const double xny = ss / (1.0 + cc);
      for (int k = j + 1; k < iq_; ++k) {
        const double t1 = R_(j, k), t2 = R_(j + 1, k);
        R_(j, k) = t1 * cc + t2 * ss;
        R_(j + 1, k) = xny * (t1 + R_(j, k)) - t2;
      }
      for (int k = 0; k < nv_; ++k) {
        const double t1 = J_(k, j), t2 = J_(k, j + 1);
        J_(k, j) = t1 * cc + t2 * ss;
        J_(k, j + 1) = xny * (J_(k, j) + t1) - t2;
      }
    }
  }

  const Stacked& s_;
  MatrixXd J_, R_;
  VectorXd x_, d_, z_, r_, u_;
  std::vector<int> act_;
  int nv_, iq_ = 0;
  double rnorm_ = 1.0;
  double tol_;
  int max_iter_;
};

// Solves the consistent PSD system H u = g by Cholesky with full pivoting,
// setting the components along (numerically) zero pivots to zero.
VectorXd psd_solve(MatrixXd h, const VectorXd& g) {
  const int k = static_cast<int>(h.rows());
  std::vector<int> perm(k);
  for (int i = 0; i < k; ++i) perm[i] = i;
  double maxd = 0.0;
  for (int i = 0; i < k; ++i) maxd = std::max(maxd, h(i, i));
  const double thr = 1e-12 * std::max(maxd, 1e-300);
  int rank = 0;
  for (; rank < k; ++rank) {
    int piv = rank;
    for (int i = rank + 1; i < k; ++i)
      if (h(i, i) > h(piv, piv)) piv = i;
    if (h(piv, piv) <= thr) break;
    if (piv != rank) {
      h.row(rank).swap(h.row(piv));
      h.col(rank).swap(h.col(piv));
      std::swap(perm[rank], perm[piv]);
    }
    const double dj = std::sqrt(h(rank, rank));
    h(rank, rank) = dj;
    for (int i = rank + 1; i < k; ++i) h(i, rank) /= dj;
    // Full symmetric trailing update (the pivoting swaps rows and columns).
    for (int c = rank + 1; c < k; ++c)
      for (int i = rank + 1; i < k; ++i) h(i, c) -= h(i, rank) * h(c, rank);
  }
  VectorXd gp(k);
  for (int i = 0; i < k; ++i) gp(i) = g(perm[i]);
  VectorXd y = VectorXd::Zero(k);
  if (rank > 0) {
    const auto l = h.topLeftCorner(rank, rank).triangularView<Eigen::Lower>();
    VectorXd t = l.solve(gp.head(rank));
    y.head(rank) = l.transpose().solve(t);
  }
  VectorXd u(k);
  for (int i = 0; i < k; ++i) u(perm[i]) = y(i);
  return u;
}

// Exact primal active-set phase on the true (semidefinite) Hessian, started at
// a feasible x with a working set. Returns true with x optimal (KKT checked).
struct PrimalResult {
  bool optimal = false;
  int iterations = 0;
  std::string message;
};

PrimalResult primal_active_set(const MatrixXd& H, const Stacked& s, VectorXd& x, std::vector<int> work,
                               int max_iter) {
  PrimalResult pr;
  const int nv = s.nv, p = static_cast<int>(s.E.rows()), m = static_cast<int>(s.A.rows());
  std::vector<char> in_work(m, 0);
  for (int k : work) in_work[k] = 1;
  for (int it = 0; it < max_iter; ++it) {
    pr.iterations = it + 1;
    const int k = p + static_cast<int>(work.size());
    MatrixXd Mt(nv, k);
    if (p > 0) Mt.leftCols(p) = s.E.transpose();
    for (std::size_t j = 0; j < work.size(); ++j) Mt.col(p + static_cast<int>(j)) = s.A.row(work[j]).transpose();
    VectorXd g = H * x;
    Eigen::ColPivHouseholderQR<MatrixXd> qr;
    MatrixXd Z;
    if (k > 0) {
      qr.setThreshold(1e-11);
      qr.compute(Mt);
      const int rank = static_cast<int>(qr.rank());
      const MatrixXd Q = qr.householderQ();
      Z = Q.rightCols(nv - rank);
    } else {
      Z = MatrixXd::Identity(nv, nv);
    }
    VectorXd step = VectorXd::Zero(nv);
    if (Z.cols() > 0) {
      const MatrixXd HZ = H * Z;
      const VectorXd u = psd_solve(Z.transpose() * HZ, -(Z.transpose() * g));
      step = Z * u;
    }
    const double xs = 1.0 + x.lpNorm<Eigen::Infinity>();
    if (step.lpNorm<Eigen::Infinity>() > 1e-15 * xs) {
      double alpha = 1.0;
      int block = -1;
      const double sn = step.norm();
      for (int j = 0; j < m; ++j) {
        if (in_work[j]) continue;
        const double ap = s.A.row(j).dot(step);
        if (ap <= 1e-14 * sn) continue;
        const double slack = std::max(0.0, s.b(j) - s.A.row(j).dot(x));
        const double a = slack / ap;
        if (a < alpha) alpha = a, block = j;
      }
      x += alpha * step;
      if (block >= 0) {
        work.push_back(block);
        in_work[block] = 1;
        continue;
      }
      g = H * x;
    }
    // Multipliers: Mt lambda = -g.
    if (k == 0) {
      if (g.lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + H.diagonal().maxCoeff() * xs)) {
        pr.optimal = true;
        return pr;
      }
      pr.message = "unconstrained step did not reach stationarity";
      return pr;
    }
    const VectorXd lambda = qr.solve(-g);
    const double gs = 1.0 + g.lpNorm<Eigen::Infinity>();
    const double resid = (g + Mt * lambda).lpNorm<Eigen::Infinity>();
    if (resid > 1e-9 * gs) {
      pr.message = "stationarity residual " + std::to_string(resid);
      return pr;
    }
    int drop = -1;
    double most = -1e-10 * gs;
    for (std::size_t j = 0; j < work.size(); ++j)
      if (lambda(p + static_cast<int>(j)) < most) most = lambda(p + static_cast<int>(j)), drop = static_cast<int>(j);
    if (drop < 0) {
      pr.optimal = true;
      return pr;
    }
    in_work[work[drop]] = 0;
    work.erase(work.begin() + drop);
  }
  pr.message = "active-set iteration cap";
  return pr;
}

// KKT check of x for the true Hessian with the given active rows: multipliers
// by the normal equations, stationarity residual and signs checked.
bool kkt_holds(const MatrixXd& H, const Stacked& s, const VectorXd& x, const std::vector<int>& active) {
  const int p = static_cast<int>(s.E.rows());
  const int k = p + static_cast<int>(active.size());
  const VectorXd g = H * x;
  const double gs = 1.0 + g.lpNorm<Eigen::Infinity>();
  if (k == 0) return g.lpNorm<Eigen::Infinity>() <= 1e-9 * gs;
  MatrixXd M(k, s.nv);
  if (p > 0) M.topRows(p) = s.E;
  for (std::size_t j = 0; j < active.size(); ++j) M.row(p + static_cast<int>(j)) = s.A.row(active[j]);
  const MatrixXd MMt = M * M.transpose();
  Eigen::LLT<MatrixXd> llt(MMt);
  if (llt.info() != Eigen::Success) return false;
  const VectorXd lambda = -llt.solve(M * g);
  if ((g + M.transpose() * lambda).lpNorm<Eigen::Infinity>() > 1e-10 * gs) return false;
  for (int j = p; j < k; ++j)
    if (lambda(j) < -1e-10 * gs) return false;
  return true;
}

// ---------------------------------------------------------------------------
// Primal barrier method (Newton, damped per self-concordance) for
//   min 1/2 v^T P v + q^T v  s.t. G v <= h, cones |scale (x_i - x_j)| <= t,
// with t = v[t_index] + t_const (t_index < 0: constant), equalities handled
// by a null-space basis (v moves along its columns).
struct Cone {
  int i = 0, j = 0;
  double scale = 1.0;
  int t_index = -1;
  double t_const = 0.0;
};

struct Barrier {
  int N = 0, w = 0;
  MatrixXd P;  // empty: none
  VectorXd q;
  MatrixXd G;
  VectorXd h;
  std::vector<Cone> cones;
  bool reduced = false;  // v moves along the columns of Z (equalities)
  MatrixXd Z;            // N x Ny null-space basis when reduced

  [[nodiscard]] double theta() const { return static_cast<double>(G.rows()) + 2.0 * static_cast<double>(cones.size()); }
  [[nodiscard]] double objective(const VectorXd& v) const {
    double f = q.dot(v);
    if (P.size() > 0) f += 0.5 * v.dot(P * v);
    return f;
  }
  // Barrier value; +inf outside the domain.
  [[nodiscard]] double phi(const VectorXd& v) const {
    double f = 0.0;
    if (G.rows() > 0) {
      const VectorXd sl = h - G * v;
      for (int k = 0; k < sl.size(); ++k) {
        if (!(sl(k) > 0.0)) return kInf;
        f -= std::log(sl(k));
      }
    }
    for (const Cone& c : cones) {
      const double t = (c.t_index >= 0 ? v(c.t_index) : 0.0) + c.t_const;
      const double uu = c.scale * c.scale * (v.segment(c.i * w, w) - v.segment(c.j * w, w)).squaredNorm();
      const double psi = t * t - uu;
      if (!(t > 0.0) || !(psi > 0.0)) return kInf;
      f -= std::log(psi);
    }
    return f;
  }
  void derivatives(const VectorXd& v, double tau, VectorXd& g, MatrixXd& H) const {
    g = tau * q;
    if (P.size() > 0) {
      g.noalias() += tau * (P * v);
      H = tau * P;
    } else {
      H = MatrixXd::Zero(N, N);
    }
    if (G.rows() > 0) {
      const VectorXd inv = (h - G * v).cwiseInverse();
      g.noalias() += G.transpose() * inv;
      H.noalias() += G.transpose() * inv.cwiseAbs2().asDiagonal() * G;
    }
    VectorXd dpsi(N);
    for (const Cone& c : cones) {
      const double t = (c.t_index >= 0 ? v(c.t_index) : 0.0) + c.t_const;
      const VectorXd u = c.scale * (v.segment(c.i * w, w) - v.segment(c.j * w, w));
      const double psi = t * t - u.squaredNorm();
      dpsi.setZero();
      if (c.t_index >= 0) dpsi(c.t_index) = 2.0 * t;
      dpsi.segment(c.i * w, w) -= 2.0 * c.scale * u;
      dpsi.segment(c.j * w, w) += 2.0 * c.scale * u;
      g -= dpsi / psi;
      H.noalias() += dpsi * dpsi.transpose() / (psi * psi);
      // - Hess(psi) / psi, Hess(psi) = 2 e_t e_t^T - 2 s^2 D^T D
      if (c.t_index >= 0) H(c.t_index, c.t_index) -= 2.0 / psi;
      const double a = 2.0 * c.scale * c.scale / psi;
      for (int k = 0; k < w; ++k) {
        H(c.i * w + k, c.i * w + k) += a;
        H(c.j * w + k, c.j * w + k) += a;
        H(c.i * w + k, c.j * w + k) -= a;
        H(c.j * w + k, c.i * w + k) -= a;
      }
    }
  }
};

struct BarrierOutcome {
  enum Status { kConverged, kStopped, kFailure } status = kFailure;
  double gap = kInf;
  int newton = 0;
  std::string message;
};

// stop(v, gap) is called after each centering; returning true stops.
BarrierOutcome run_barrier(const Barrier& bp, VectorXd& v, double tau, double gap_target, int max_newton,
                           const std::function<bool(const VectorXd&, double)>& stop) {
  BarrierOutcome out;
  const double theta = bp.theta();
  const double mu = 16.0;
  VectorXd g;
  MatrixXd H;
  if (!std::isfinite(bp.phi(v))) {
    out.message = "barrier start outside the domain";
    return out;
  }
  for (int outer = 0; outer < 200; ++outer) {
    // Centering.
    bool centered = false;
    double last_lam2 = 0.0;
    for (int it = 0; it < 100; ++it) {
      if (++out.newton > max_newton) {
        out.message = "Newton step cap";
        return out;
      }
      bp.derivatives(v, tau, g, H);
      VectorXd gy;
      MatrixXd Hy;
      if (bp.reduced) {
        gy = bp.Z.transpose() * g;
        Hy = bp.Z.transpose() * H * bp.Z;
      } else {
        gy = g;
        Hy = H;
      }
      Eigen::LLT<MatrixXd> llt(Hy);
      VectorXd dy;
      if (llt.info() == Eigen::Success) {
        dy = -llt.solve(gy);
      } else {
        const double ridge = 1e-14 * (1.0 + Hy.diagonal().cwiseAbs().maxCoeff());
        Eigen::LDLT<MatrixXd> ldlt(Hy + ridge * MatrixXd::Identity(Hy.rows(), Hy.cols()));
        dy = -ldlt.solve(gy);
      }
      const double lam2 = -gy.dot(dy);
      if (!std::isfinite(lam2)) {
        out.message = "non-finite Newton step";
        return out;
      }
      // Converged, or stagnating at the rounding floor with a tiny decrement.
      if (lam2 <= 1e-14 || (lam2 <= 1e-4 && it > 0 && lam2 > 0.1 * last_lam2)) {
        last_lam2 = lam2;
        centered = true;
        break;
      }
      const double lam = std::sqrt(std::max(0.0, lam2));
      const VectorXd dv = bp.reduced ? VectorXd(bp.Z * dy) : dy;
      double step = 1.0;
      VectorXd cand = v + dv;
      int halvings = 0;
      if (lam < 0.25) {
        // Quadratic-convergence region: the full step, kept inside the domain.
        while (!std::isfinite(bp.phi(cand)) && halvings < 60) {
          step *= 0.5;
          cand = v + step * dv;
          ++halvings;
        }
      } else {
        // Backtracking (Armijo) line search on tau f0 + phi.
        const double f_now = tau * bp.objective(v) + bp.phi(v);
        for (;;) {
          const double ph = bp.phi(cand);
          if (std::isfinite(ph) && tau * bp.objective(cand) + ph <= f_now - 0.25 * step * lam2) break;
          if (++halvings >= 60) break;
          step *= 0.5;
          cand = v + step * dv;
        }
      }
      if (halvings >= 60) {
        out.message = "line search failed";
        return out;
      }
      const bool tiny = (step * dv).lpNorm<Eigen::Infinity>() <= 4.0 * kEps * (1.0 + v.lpNorm<Eigen::Infinity>());
      v = cand;
      last_lam2 = lam2;
      if (tiny) {
        // Rounding floor: accept an approximate center (the gap bound below
        // accounts for the residual Newton decrement).
        centered = lam2 <= 1e-3;
        break;
      }
    }
    if (!centered && last_lam2 <= 1e-3) centered = true;
    if (!centered) {
      out.message = "centering did not converge (Newton decrement^2 " + std::to_string(last_lam2) + ")";
      return out;
    }
    // Duality gap of the dual point the barrier gradient defines, with the
    // first-order allowance for an inexact center.
    out.gap = (theta + std::sqrt(theta * last_lam2)) / tau;
    if (stop && stop(v, out.gap)) {
      out.status = BarrierOutcome::kStopped;
      return out;
    }
    if (out.gap <= gap_target) {
      out.status = BarrierOutcome::kConverged;
      return out;
    }
    tau *= mu;
  }
  out.message = "barrier outer iteration cap";
  return out;
}

// Null-space basis and particular solution of E z = e (E with unit rows).
bool equality_basis(const MatrixXd& E, const VectorXd& e, int nv, MatrixXd& Z) {
  if (E.rows() == 0) {
    Z.resize(0, 0);
    return true;
  }
  Eigen::ColPivHouseholderQR<MatrixXd> qr(E.transpose());
  qr.setThreshold(1e-11);
  qr.compute(E.transpose());
  const int rank = static_cast<int>(qr.rank());
  const MatrixXd Q = qr.householderQ();
  Z = Q.rightCols(nv - rank);
  (void)e;
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------

const char* to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal: return "optimal";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kNumericalFailure: return "numerical_failure";
  }
  return "unknown";
}

namespace {

// A block of rows on all the coordinates (`kind`: "linear" or "equality", for
// the messages): its size and finite values.
void check_constraint_rows(const std::string& src, const MatrixXd& A, const VectorXd& b, int columns,
                           const std::string& kind) {
  if (A.rows() > 0 && A.cols() != columns)
    throw_input_error(src, kind + " constraints have " + std::to_string(A.cols()) + " columns, expected " +
                               std::to_string(columns));
  if (A.rows() != b.size()) throw_input_error(src, kind + " constraints: row count and offset count differ");
  if (!A.allFinite() || !b.allFinite()) throw_input_error(src, kind + " constraint data is not finite");
}

}  // namespace

void validate_cell(const ConfigurationCell& cell, int n, int w) {
  const std::string src = "configuration cell";
  if (static_cast<int>(cell.fingers.size()) != n)
    throw_input_error(src, "has " + std::to_string(cell.fingers.size()) + " finger polytopes, expected " +
                               std::to_string(n));
  for (int i = 0; i < n; ++i) {
    const HPolytope& p = cell.fingers[i];
    const std::string f = "finger " + std::to_string(i + 1);
    if (p.A.rows() > 0 && p.A.cols() != w)
      throw_input_error(src, f + ": polytope has " + std::to_string(p.A.cols()) + " columns, expected " +
                                 std::to_string(w));
    if (p.A.rows() != p.b.size())
      throw_input_error(src, f + ": polytope has " + std::to_string(p.A.rows()) + " rows but " +
                                 std::to_string(p.b.size()) + " offsets");
    if (!p.A.allFinite() || !p.b.allFinite()) throw_input_error(src, f + ": polytope data is not finite");
  }
  check_constraint_rows(src, cell.linear_A, cell.linear_b, n * w, "linear");
  check_constraint_rows(src, cell.equality_A, cell.equality_b, n * w, "equality");
  for (std::size_t k = 0; k < cell.max_distances.size(); ++k) {
    const MaxDistanceConstraint& c = cell.max_distances[k];
    const std::string f = "maximum distance " + std::to_string(k + 1);
    if (c.i < 0 || c.i >= n || c.j < 0 || c.j >= n || c.i == c.j)
      throw_input_error(src, f + ": fingers (" + std::to_string(c.i + 1) + ", " + std::to_string(c.j + 1) +
                                 ") must be two different fingers in 1.." + std::to_string(n));
    if (!std::isfinite(c.distance) || c.distance < 0.0)
      throw_input_error(src, f + ": distance must be finite and non-negative");
  }
}

double cell_violation(const ConfigurationCell& cell, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  const int w = static_cast<int>(x.rows()), n = static_cast<int>(x.cols());
  double v = 0.0;
  for (int i = 0; i < n && i < static_cast<int>(cell.fingers.size()); ++i) {
    const HPolytope& p = cell.fingers[i];
    for (int r = 0; r < p.A.rows(); ++r) {
      const double nr = p.A.row(r).norm();
      const double res = p.A.row(r).dot(x.col(i)) - p.b(r);
      v = std::max(v, nr > 0.0 ? res / nr : res);
    }
  }
  VectorXd zz(static_cast<Eigen::Index>(w) * n);
  for (int i = 0; i < n; ++i) zz.segment(i * w, w) = x.col(i);
  for (int r = 0; r < cell.linear_A.rows(); ++r) {
    const double nr = cell.linear_A.row(r).norm();
    const double res = cell.linear_A.row(r).dot(zz) - cell.linear_b(r);
    v = std::max(v, nr > 0.0 ? res / nr : res);
  }
  for (int r = 0; r < cell.equality_A.rows(); ++r) {
    const double nr = cell.equality_A.row(r).norm();
    const double res = std::abs(cell.equality_A.row(r).dot(zz) - cell.equality_b(r));
    v = std::max(v, nr > 0.0 ? res / nr : res);
  }
  for (const MaxDistanceConstraint& c : cell.max_distances)
    v = std::max(v, (x.col(c.i) - x.col(c.j)).norm() - c.distance);
  return v;
}

struct ConvexSolver::Impl {
  int n = 0, w = 0, nv = 0;
  DispersionForm form = DispersionForm::kSumOfSquares;
  std::vector<DistanceTerm> terms;
  SolverSettings settings;
  MatrixXd H;         // true Hessian (quadratic forms), else empty
  MatrixXd Qform;     // a general quadratic form z^T Q z (the formation dispersion), else empty
  MatrixXd J_reg;     // L^{-T} of H regularized along its null space (quadratic), or identity
  MatrixXd J_ident;   // identity (feasibility phase)

  [[nodiscard]] double value(const VectorXd& z) const {
    if (Qform.size() > 0) return z.dot(Qform * z);
    double v = 0.0;
    for (const DistanceTerm& t : terms) {
      const double sq = (z.segment(t.i * w, w) - z.segment(t.j * w, w)).squaredNorm();
      switch (form) {
        case DispersionForm::kSumOfSquares: v += t.weight * sq; break;
        case DispersionForm::kSumOfNorms: v += t.weight * std::sqrt(sq); break;
        case DispersionForm::kMaxOfNorms: v = std::max(v, t.weight * std::sqrt(sq)); break;
      }
    }
    return v;
  }

  SolveResult finish(const ConfigurationCell& cell, const VectorXd& z, SolveResult r) const {
    r.placement = Eigen::Map<const MatrixXd>(z.data(), w, n);
    r.max_violation = cell_violation(cell, r.placement);
    if (!(r.max_violation <= settings.feasibility_tolerance)) {
      r.status = SolveStatus::kNumericalFailure;
      r.message = "returned point violates a constraint by " + std::to_string(r.max_violation);
      r.value = std::numeric_limits<double>::quiet_NaN();
      return r;
    }
    r.status = SolveStatus::kOptimal;
    r.value = value(z);
    return r;
  }

  // Maps a Farkas vector over stacked unit rows to the original rows and checks it.
  SolveResult infeasible_from_farkas(const ConfigurationCell& cell, const Stacked& s, const VectorXd& y,
                                     const VectorXd& eta, SolveResult r) const {
    VectorXd yo = VectorXd::Zero(s.total_inequalities), eo = VectorXd::Zero(s.total_equalities);
    for (int k = 0; k < y.size(); ++k) yo(s.a_origin[k]) += y(k) / s.a_norm[k];
    for (int k = 0; k < eta.size(); ++k) {
      if (s.e_origin[k] >= 0) {
        eo(s.e_origin[k]) += eta(k) / s.e_norm[k];
      } else if (eta(k) >= 0.0) {
        yo(-s.e_origin[k] - 1) += eta(k) / s.e_norm[k];
      } else {
        yo(s.e_pair_second[k]) += -eta(k) / s.e_norm[k];  // the opposite row has the same norm
      }
    }
    return check_farkas(cell, yo, eo, std::move(r));
  }

  SolveResult check_farkas(const ConfigurationCell& cell, const VectorXd& yo, const VectorXd& eo,
                           SolveResult r) const {
    // Recompute y^T A + eta^T E and y^T b + eta^T e from the original data.
    VectorXd comb = VectorXd::Zero(nv);
    double rhs = 0.0, mass = 0.0;
    int row = 0;
    for (int i = 0; i < n; ++i) {
      const HPolytope& p = cell.fingers[i];
      for (int k = 0; k < p.A.rows(); ++k, ++row) {
        comb.segment(i * w, w) += yo(row) * p.A.row(k).transpose();
        rhs += yo(row) * p.b(k);
        mass += yo(row) * p.A.row(k).norm();
      }
    }
    for (int k = 0; k < cell.linear_A.rows(); ++k, ++row) {
      comb += yo(row) * cell.linear_A.row(k).transpose();
      rhs += yo(row) * cell.linear_b(k);
      mass += yo(row) * cell.linear_A.row(k).norm();
    }
    for (int k = 0; k < cell.equality_A.rows(); ++k) {
      comb += eo(k) * cell.equality_A.row(k).transpose();
      rhs += eo(k) * cell.equality_b(k);
      mass += std::abs(eo(k)) * cell.equality_A.row(k).norm();
    }
    // For every z: y^T (A z - b) + eta^T (E z - e) = comb.z - rhs; feasibility
    // would need comb.z - rhs <= 0, impossible when rhs < 0 and comb ~ 0. The
    // certified violation bound is -rhs / mass for z within |z| <= R where
    // |comb| R << -rhs; we require |comb| <= 1e-9 * (-rhs) / scale.
    // Certified for every placement with |z| <= radius (a generous bound on
    // the cells' extent): there comb.z - rhs >= -rhs - |comb| radius > 0.
    const double radius = 1.0 + 10.0 * std::sqrt(static_cast<double>(n)) * scale_of(cell);
    r.farkas_y = yo;
    r.farkas_eta = eo;
    if (rhs < 0.0 && comb.norm() * radius <= 0.5 * (-rhs)) {
      r.status = SolveStatus::kInfeasible;
      // mass = 0: a zero row 0 <= b < 0, violated by -b everywhere.
      r.infeasibility_bound = mass > 0.0 ? -rhs / mass : -rhs;
      return r;
    }
    r.status = SolveStatus::kNumericalFailure;
    r.message = "infeasibility certificate did not verify (combination " + std::to_string(comb.norm()) +
                ", offset " + std::to_string(rhs) + ")";
    return r;
  }

  static double scale_of(const ConfigurationCell& cell) {
    double s = 0.0;
    for (const HPolytope& p : cell.fingers)
      for (int k = 0; k < p.A.rows(); ++k) {
        const double nr = p.A.row(k).norm();
        if (nr > 0.0) s = std::max(s, std::abs(p.b(k)) / nr);
      }
    return s;
  }

  SolveResult solve(const ConfigurationCell& cell) const;
  SolveResult solve_barrier(const ConfigurationCell& cell, const Stacked& s, const VectorXd& z_feasible,
                            int iterations_so_far) const;
};

SolveResult ConvexSolver::Impl::solve(const ConfigurationCell& cell) const {
  validate_cell(cell, n, w);
  const Stacked s = build_stacked(cell, n, w, settings.equality_tolerance);
  SolveResult r;
  r.method = "active-set";
  if (s.trivially_infeasible) return check_farkas(cell, s.trivial_y, s.trivial_eta, r);
  const double tol = 1e-12 * std::max(1.0, s.scale);
  const bool quadratic = form == DispersionForm::kSumOfSquares;
  GoldfarbIdnani gi(quadratic ? J_reg : J_ident, s, tol, settings.max_iterations);
  GiResult g = gi.run();
  r.iterations = g.iterations;
  if (g.status == GiResult::kInfeasible) return infeasible_from_farkas(cell, s, g.y, g.eta, r);
  if (g.status == GiResult::kFailure) {
    // Degenerate active set in the dual method: no feasible point known. Try
    // the interior-point path from the origin's projection (it has its own phase I).
    VectorXd z0 = VectorXd::Zero(nv);
    if (s.E.rows() > 0) z0 = s.E.completeOrthogonalDecomposition().solve(s.e);
    return solve_barrier(cell, s, z0, r.iterations);
  }
  if (quadratic) {
    VectorXd z = g.x;
    PrimalResult pr;
    if (kkt_holds(H, s, z, g.active)) {
      pr.optimal = true;  // the dual method's point already satisfies the true KKT conditions
    } else {
      pr = primal_active_set(H, s, z, g.active, settings.max_iterations);
    }
    r.iterations += pr.iterations;
    if (pr.optimal) {
      bool cones_ok = true;
      for (const MaxDistanceConstraint& c : s.cones)
        if ((z.segment(c.i * w, w) - z.segment(c.j * w, w)).norm() > c.distance) cones_ok = false;
      if (cones_ok) {
        // Optimal for the relaxation without the cones and feasible for them: optimal.
        r.gap = 0.0;
        return finish(cell, z, r);
      }
    } else if (s.cones.empty()) {
      // Fall back to the interior-point path rather than give up.
      SolveResult b = solve_barrier(cell, s, g.x, r.iterations);
      if (b.status != SolveStatus::kOptimal) b.message = "active set: " + pr.message + "; " + b.message;
      return b;
    }
  }
  return solve_barrier(cell, s, g.x, r.iterations);
}

SolveResult ConvexSolver::Impl::solve_barrier(const ConfigurationCell& cell, const Stacked& s0,
                                              const VectorXd& z_start, int iterations_so_far) const {
  SolveResult r;
  r.method = "interior-point";
  r.iterations = iterations_so_far;
  MatrixXd Zeq;
  equality_basis(s0.E, s0.e, nv, Zeq);
  const double L = std::max(1.0, s0.scale);
  // Two attempts: exact, then with inequalities relaxed by half the
  // feasibility tolerance (for cells whose interior is empty but which the
  // equality detection did not recognize as flat).
  for (int attempt = 0; attempt < 2; ++attempt) {
    const double relax = attempt == 0 ? 0.0 : 0.5 * settings.feasibility_tolerance;
    Stacked s = s0;
    s.b.array() += relax;
    for (MaxDistanceConstraint& c : s.cones) c.distance += relax;
    // Phase I: min sigma s.t. A z - b <= sigma, |x_i - x_j| <= d + sigma, sigma >= -L.
    const int m = static_cast<int>(s.A.rows());
    VectorXd z = z_start;
    double sigma0 = 0.0;
    if (m > 0) sigma0 = std::max(sigma0, (s.A * z - s.b).maxCoeff());
    for (const MaxDistanceConstraint& c : s.cones)
      sigma0 = std::max(sigma0, (z.segment(c.i * w, w) - z.segment(c.j * w, w)).norm() - c.distance);
    bool need_phase1 = m > 0 || !s.cones.empty();
    if (need_phase1) {
      Barrier p1;
      p1.N = nv + 1;
      p1.w = w;
      p1.q = VectorXd::Zero(nv + 1);
      p1.q(nv) = 1.0;
      p1.G = MatrixXd::Zero(m + 1, nv + 1);
      p1.h = VectorXd::Zero(m + 1);
      if (m > 0) {
        p1.G.topLeftCorner(m, nv) = s.A;
        p1.G.block(0, nv, m, 1).setConstant(-1.0);
        p1.h.head(m) = s.b;
      }
      p1.G(m, nv) = -1.0;
      p1.h(m) = L;
      for (const MaxDistanceConstraint& c : s.cones) p1.cones.push_back({c.i, c.j, 1.0, nv, c.distance});
      if (s.E.rows() > 0) {
        p1.reduced = true;
        p1.Z = MatrixXd::Zero(nv + 1, Zeq.cols() + 1);
        p1.Z.topLeftCorner(nv, Zeq.cols()) = Zeq;
        p1.Z(nv, Zeq.cols()) = 1.0;
      }
      VectorXd v(nv + 1);
      v.head(nv) = z;
      v(nv) = sigma0 + 0.01 * L + 1e-3;
      int verdict = 0;  // 1 found interior, 2 infeasible, 3 degenerate
      double lower = 0.0;
      auto stop = [&](const VectorXd& vv, double gap) {
        const double sg = vv(nv);
        if (sg < 0.0 && sg <= 0.5 * (sg - gap)) return verdict = 1, true;
        if (sg - gap > 0.0) return lower = sg - gap, verdict = 2, true;
        if (gap <= 1e-13 * L) return verdict = 3, true;
        return false;
      };
      const BarrierOutcome o1 = run_barrier(p1, v, 1.0 / L, 0.0, settings.max_iterations, stop);
      r.iterations += o1.newton;
      if (o1.status == BarrierOutcome::kFailure) {
        r.message = "phase I: " + o1.message;
        if (attempt == 0) continue;
        return r;
      }
      if (verdict == 2) {
        // Certified: every placement violates some constraint by at least `lower`
        // (plus the relaxation on the second attempt).
        r.status = SolveStatus::kInfeasible;
        r.infeasibility_bound = lower + relax;
        return r;
      }
      if (verdict != 1) {
        r.message = "phase I: the feasible set has no interior at resolution " + std::to_string(1e-13 * L);
        if (attempt == 0) continue;
        return r;
      }
      z = v.head(nv);
    }
    // Phase II.
    Barrier p2;
    p2.w = w;
    int naux = 0;
    if (form == DispersionForm::kMaxOfNorms) naux = 1;
    if (form == DispersionForm::kSumOfNorms) naux = static_cast<int>(terms.size());
    const int N = nv + naux;
    p2.N = N;
    p2.q = VectorXd::Zero(N);
    p2.G = MatrixXd::Zero(m, N);
    if (m > 0) p2.G.leftCols(nv) = s.A;
    p2.h = s.b;
    VectorXd v(N);
    v.head(nv) = z;
    if (form == DispersionForm::kSumOfSquares) {
      p2.P = H;
    } else if (form == DispersionForm::kMaxOfNorms) {
      p2.q(nv) = 1.0;
      double t = 0.0;
      for (const DistanceTerm& e : terms) {
        p2.cones.push_back({e.i, e.j, e.weight, nv, 0.0});
        t = std::max(t, e.weight * (z.segment(e.i * w, w) - z.segment(e.j * w, w)).norm());
      }
      v(nv) = 1.5 * t + 1e-2 * L;
    } else {
      for (std::size_t k = 0; k < terms.size(); ++k) {
        const DistanceTerm& e = terms[k];
        const int ti = nv + static_cast<int>(k);
        p2.q(ti) = e.weight;
        p2.cones.push_back({e.i, e.j, 1.0, ti, 0.0});
        v(ti) = 1.5 * (z.segment(e.i * w, w) - z.segment(e.j * w, w)).norm() + 1e-2 * L;
      }
    }
    for (const MaxDistanceConstraint& c : s.cones) p2.cones.push_back({c.i, c.j, 1.0, -1, c.distance});
    if (s.E.rows() > 0) {
      p2.reduced = true;
      p2.Z = MatrixXd::Zero(N, Zeq.cols() + naux);
      p2.Z.topLeftCorner(nv, Zeq.cols()) = Zeq;
      if (naux > 0) p2.Z.bottomRightCorner(naux, naux).setIdentity();
    }
    const double fscale = std::max(1.0, std::abs(p2.objective(v)));
    const double tau0 = p2.theta() / fscale;
    // Stop when the gap is below value_tolerance * max(1, |objective|).
    auto stop = [&](const VectorXd& vv, double gap) {
      return gap <= settings.value_tolerance * std::max(1.0, std::abs(p2.objective(vv)));
    };
    BarrierOutcome o2 = run_barrier(p2, v, tau0, 0.0, settings.max_iterations, stop);
    r.iterations += o2.newton;
    if (o2.status != BarrierOutcome::kStopped) {
      r.message = "phase II: " + o2.message;
      return r;
    }
    r.gap = o2.gap;
    SolveResult out = finish(cell, VectorXd(v.head(nv)), r);
    if (out.status == SolveStatus::kOptimal && relax > 0.0)
      out.message = "solved with inequalities relaxed by " + std::to_string(relax) + " (flat cell)";
    return out;
  }
  return r;
}

// The smallest positive eigenvalue of a symmetric positive semidefinite
// matrix and the projector onto its null space (eigenvalues below 1e-9 of the
// largest): what the regularization along the translations needs.
namespace {
struct ConvexSolverNullSpace {
  double positive = 0.0;
  MatrixXd projector;
};
ConvexSolverNullSpace convex_solver_null_space(const MatrixXd& S) {
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(S);
  const VectorXd ev = es.eigenvalues();
  const double top = std::max(ev.maxCoeff(), 1e-300);
  ConvexSolverNullSpace out;
  out.positive = top;
  for (int k = 0; k < ev.size(); ++k)
    if (ev(k) > 1e-9 * top) out.positive = std::min(out.positive, ev(k));
  out.projector = MatrixXd::Zero(S.rows(), S.cols());
  for (int k = 0; k < ev.size(); ++k)
    if (ev(k) <= 1e-9 * top) out.projector += es.eigenvectors().col(k) * es.eigenvectors().col(k).transpose();
  return out;
}
// J = L^{-T} of a positive definite reg = L L^T.
MatrixXd convex_solver_inverse_factor(const MatrixXd& reg) {
  Eigen::LLT<MatrixXd> llt(reg);
  const MatrixXd Lt = llt.matrixU();  // reg = U^T U, L = U^T, J = L^{-T} = U^{-1}
  return Lt.triangularView<Eigen::Upper>().solve(MatrixXd::Identity(reg.rows(), reg.cols()));
}
}  // namespace

ConvexSolver::ConvexSolver(const Dispersion& dispersion, int dimension, SolverSettings settings) {
  if (dimension != 2 && dimension != 3)
    throw_input_error("convex solver", "dimension must be 2 or 3, got " + std::to_string(dimension));
  auto impl = std::make_unique<Impl>();
  impl->n = dispersion.fingers();
  impl->w = dimension;
  impl->nv = impl->n * dimension;
  impl->form = dispersion.form();
  impl->terms = dispersion.terms();
  impl->settings = settings;
  const int nv = impl->nv;
  impl->J_ident = MatrixXd::Identity(nv, nv);
  if (impl->form == DispersionForm::kSumOfSquares) {
    impl->H = dispersion.hessian(dimension);
    // Regularize along the null space of the Laplacian with the smallest
    // positive curvature, so the dual method sees a well-conditioned PD matrix.
    const ConvexSolverNullSpace null = convex_solver_null_space(dispersion.laplacian());
    MatrixXd reg = impl->H;
    for (int i = 0; i < impl->n; ++i)
      for (int j = 0; j < impl->n; ++j)
        for (int k = 0; k < dimension; ++k)
          reg(i * dimension + k, j * dimension + k) += 2.0 * null.positive * null.projector(i, j);
    impl->J_reg = convex_solver_inverse_factor(reg);
  }
  impl_ = std::move(impl);
}

ConvexSolver::ConvexSolver(const Eigen::MatrixXd& quadratic_form, int fingers, int dimension, SolverSettings settings) {
  if (dimension != 2 && dimension != 3)
    throw_input_error("convex solver", "dimension must be 2 or 3, got " + std::to_string(dimension));
  const int nv = fingers * dimension;
  if (fingers < 2 || quadratic_form.rows() != nv || quadratic_form.cols() != nv || !quadratic_form.allFinite())
    throw_input_error("convex solver", "the quadratic form must be a finite " + std::to_string(nv) + " x " +
                                           std::to_string(nv) + " matrix");
  auto impl = std::make_unique<Impl>();
  impl->n = fingers;
  impl->w = dimension;
  impl->nv = nv;
  impl->form = DispersionForm::kSumOfSquares;
  impl->settings = settings;
  impl->J_ident = MatrixXd::Identity(nv, nv);
  impl->Qform = 0.5 * (quadratic_form + quadratic_form.transpose());
  impl->H = 2.0 * impl->Qform;
  // The same regularization, along the Hessian's own null space.
  const ConvexSolverNullSpace null = convex_solver_null_space(impl->H);
  impl->J_reg = convex_solver_inverse_factor(impl->H + null.positive * null.projector);
  impl_ = std::move(impl);
}

ConvexSolver::~ConvexSolver() = default;
ConvexSolver::ConvexSolver(const ConvexSolver& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
ConvexSolver& ConvexSolver::operator=(const ConvexSolver& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
ConvexSolver::ConvexSolver(ConvexSolver&&) noexcept = default;
ConvexSolver& ConvexSolver::operator=(ConvexSolver&&) noexcept = default;

SolveResult ConvexSolver::solve(const ConfigurationCell& cell) const { return impl_->solve(cell); }
int ConvexSolver::fingers() const { return impl_->n; }
int ConvexSolver::dimension() const { return impl_->w; }

}  // namespace caging
