// Reference path of the convex subproblem solver: the same problem through
// Ipopt, with every constraint written as a smooth function.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "caging/solvers/convex_solver.h"
#include "caging/support/error.h"

namespace caging {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Ipopt::Index;
using Ipopt::Number;

constexpr double kBig = 1e19;  // Ipopt's default "infinity" is 1e19

// Variables: z (n w), then aux: none (quadratic), s (max form: s >= w^2 |d|^2),
// or t_e (sum form: t_e^2 >= |d_e|^2, t_e >= 0).
// Constraints, in order: linear rows, equality rows, term constraints, maximum distances.
class CellNlp : public Ipopt::TNLP {
 public:
  CellNlp(const Dispersion& d, int w, const ConfigurationCell& cell)
      : form_(d.form()), terms_(d.terms()), n_(d.fingers()), w_(w), nv_(n_ * w) {
    for (int i = 0; i < n_; ++i) {
      const HPolytope& p = cell.fingers[i];
      for (int r = 0; r < p.A.rows(); ++r) {
        VectorXd row = VectorXd::Zero(nv_);
        row.segment(i * w, w) = p.A.row(r).transpose();
        add_linear(row, p.b(r));
      }
    }
    for (int r = 0; r < cell.linear_A.rows(); ++r) add_linear(cell.linear_A.row(r).transpose(), cell.linear_b(r));
    for (int r = 0; r < cell.equality_A.rows(); ++r) {
      const double nr = cell.equality_A.row(r).norm();
      if (nr == 0.0) continue;
      eq_rows_.push_back(cell.equality_A.row(r).transpose() / nr);
      eq_b_.push_back(cell.equality_b(r) / nr);
    }
    maxd_ = cell.max_distances;
    naux_ = form_ == DispersionForm::kSumOfSquares ? 0
            : form_ == DispersionForm::kMaxOfNorms ? 1
                                                    : static_cast<int>(terms_.size());
    nterm_con_ = form_ == DispersionForm::kSumOfSquares ? 0 : static_cast<int>(terms_.size());
    if (form_ == DispersionForm::kSumOfSquares) H_ = d.hessian(w);
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = nvars();
    m = ncons();
    nnz_jac = n * m;
    nnz_h = n * (n + 1) / 2;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* xl, Number* xu, Index m, Number* gl, Number* gu) override {
    for (Index k = 0; k < n; ++k) xl[k] = -kBig, xu[k] = kBig;
    if (form_ == DispersionForm::kSumOfNorms)
      for (int k = 0; k < naux_; ++k) xl[nv_ + k] = 0.0;
    Index c = 0;
    for (double b : lin_b_) gl[c] = -kBig, gu[c] = b, ++c;
    for (double b : eq_b_) gl[c] = b, gu[c] = b, ++c;
    for (int k = 0; k < nterm_con_; ++k, ++c) {
      if (form_ == DispersionForm::kMaxOfNorms) {
        gl[c] = -kBig, gu[c] = 0.0;  // w^2 |d|^2 - s <= 0
      } else {
        gl[c] = 0.0, gu[c] = kBig;  // t^2 - |d|^2 >= 0
      }
    }
    for (const MaxDistanceConstraint& md : maxd_) gl[c] = -kBig, gu[c] = md.distance * md.distance, ++c;
    (void)m;
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool, Number*) override {
    if (!init_x) return true;
    for (Index k = 0; k < n; ++k) x[k] = 0.0;
    // Aux variables start strictly inside their constraints.
    for (int k = 0; k < naux_; ++k) x[nv_ + k] = 1.0;
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override {
    const Eigen::Map<const VectorXd> v(x, nvars());
    if (form_ == DispersionForm::kSumOfSquares) {
      f = 0.5 * v.head(nv_).dot(H_ * v.head(nv_));
    } else if (form_ == DispersionForm::kMaxOfNorms) {
      f = v(nv_);
    } else {
      f = 0.0;
      for (std::size_t k = 0; k < terms_.size(); ++k) f += terms_[k].weight * v(nv_ + static_cast<int>(k));
    }
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* g) override {
    const Eigen::Map<const VectorXd> v(x, n);
    Eigen::Map<VectorXd> gv(g, n);
    gv.setZero();
    if (form_ == DispersionForm::kSumOfSquares) {
      gv.head(nv_) = H_ * v.head(nv_);
    } else if (form_ == DispersionForm::kMaxOfNorms) {
      gv(nv_) = 1.0;
    } else {
      for (std::size_t k = 0; k < terms_.size(); ++k) gv(nv_ + static_cast<int>(k)) = terms_[k].weight;
    }
    return true;
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const Eigen::Map<const VectorXd> v(x, n);
    Index c = 0;
    for (const VectorXd& row : lin_rows_) g[c++] = row.dot(v.head(nv_));
    for (const VectorXd& row : eq_rows_) g[c++] = row.dot(v.head(nv_));
    for (int k = 0; k < nterm_con_; ++k, ++c) {
      const DistanceTerm& t = terms_[k];
      const double dd = diff(v, t.i, t.j).squaredNorm();
      if (form_ == DispersionForm::kMaxOfNorms)
        g[c] = t.weight * t.weight * dd - v(nv_);
      else
        g[c] = v(nv_ + k) * v(nv_ + k) - dd;
    }
    for (const MaxDistanceConstraint& md : maxd_) g[c++] = diff(v, md.i, md.j).squaredNorm();
    (void)m;
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* irow, Index* jcol, Number* vals) override {
    if (vals == nullptr) {
      Index k = 0;
      for (Index r = 0; r < m; ++r)
        for (Index c = 0; c < n; ++c) irow[k] = r, jcol[k] = c, ++k;
      return true;
    }
    const Eigen::Map<const VectorXd> v(x, n);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(vals, m, n);
    J.setZero();
    Index c = 0;
    for (const VectorXd& row : lin_rows_) J.row(c++).head(nv_) = row.transpose();
    for (const VectorXd& row : eq_rows_) J.row(c++).head(nv_) = row.transpose();
    for (int k = 0; k < nterm_con_; ++k, ++c) {
      const DistanceTerm& t = terms_[k];
      const VectorXd d = diff(v, t.i, t.j);
      const double s = form_ == DispersionForm::kMaxOfNorms ? t.weight * t.weight : -1.0;
      J.row(c).segment(t.i * w_, w_) += 2.0 * s * d.transpose();
      J.row(c).segment(t.j * w_, w_) -= 2.0 * s * d.transpose();
      if (form_ == DispersionForm::kMaxOfNorms)
        J(c, nv_) = -1.0;
      else
        J(c, nv_ + k) = 2.0 * v(nv_ + k);
    }
    for (const MaxDistanceConstraint& md : maxd_) {
      const VectorXd d = diff(v, md.i, md.j);
      J.row(c).segment(md.i * w_, w_) += 2.0 * d.transpose();
      J.row(c).segment(md.j * w_, w_) -= 2.0 * d.transpose();
      ++c;
    }
    return true;
  }

  bool eval_h(Index n, const Number*, bool, Number obj_factor, Index, const Number* lambda, bool, Index,
              Index* irow, Index* jcol, Number* vals) override {
    if (vals == nullptr) {
      Index k = 0;
      for (Index r = 0; r < n; ++r)
        for (Index c = 0; c <= r; ++c) irow[k] = r, jcol[k] = c, ++k;
      return true;
    }
    MatrixXd Hl = MatrixXd::Zero(n, n);
    if (form_ == DispersionForm::kSumOfSquares) Hl.topLeftCorner(nv_, nv_) = obj_factor * H_;
    Index c = static_cast<Index>(lin_rows_.size() + eq_rows_.size());
    auto add_pair = [&](int i, int j, double coef) {
      for (int k = 0; k < w_; ++k) {
        Hl(i * w_ + k, i * w_ + k) += coef;
        Hl(j * w_ + k, j * w_ + k) += coef;
        Hl(i * w_ + k, j * w_ + k) -= coef;
        Hl(j * w_ + k, i * w_ + k) -= coef;
      }
    };
    for (int k = 0; k < nterm_con_; ++k, ++c) {
      const DistanceTerm& t = terms_[k];
      if (form_ == DispersionForm::kMaxOfNorms) {
        add_pair(t.i, t.j, 2.0 * t.weight * t.weight * lambda[c]);
      } else {
        add_pair(t.i, t.j, -2.0 * lambda[c]);
        Hl(nv_ + k, nv_ + k) += 2.0 * lambda[c];
      }
    }
    for (const MaxDistanceConstraint& md : maxd_) add_pair(md.i, md.j, 2.0 * lambda[c++]);
    Index k = 0;
    for (Index r = 0; r < n; ++r)
      for (Index cc = 0; cc <= r; ++cc) vals[k++] = Hl(r, cc);
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number*, const Number*, Index,
                         const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    x_ = Eigen::Map<const VectorXd>(x, n);
  }

  [[nodiscard]] Ipopt::SolverReturn status() const { return status_; }
  [[nodiscard]] const VectorXd& x() const { return x_; }
  [[nodiscard]] int nv() const { return nv_; }

 private:
  void add_linear(const VectorXd& row, double b) {
    const double nr = row.norm();
    if (nr == 0.0) {
      if (b < 0.0) trivially_infeasible_ = true;
      return;
    }
    lin_rows_.push_back(row / nr);
    lin_b_.push_back(b / nr);
  }
  [[nodiscard]] VectorXd diff(const Eigen::Map<const VectorXd>& v, int i, int j) const {
    return v.segment(i * w_, w_) - v.segment(j * w_, w_);
  }
  [[nodiscard]] Index nvars() const { return nv_ + naux_; }
  [[nodiscard]] Index ncons() const {
    return static_cast<Index>(lin_rows_.size() + eq_rows_.size() + maxd_.size()) + nterm_con_;
  }

 public:
  bool trivially_infeasible_ = false;

 private:
  DispersionForm form_;
  std::vector<DistanceTerm> terms_;
  int n_, w_, nv_;
  int naux_ = 0, nterm_con_ = 0;
  MatrixXd H_;
  std::vector<VectorXd> lin_rows_, eq_rows_;
  std::vector<double> lin_b_, eq_b_;
  std::vector<MaxDistanceConstraint> maxd_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  VectorXd x_;
};

}  // namespace

SolveResult solve_with_ipopt(const Dispersion& dispersion, int dimension, const ConfigurationCell& cell,
                             const IpoptSettings& settings) {
  if (dimension != 2 && dimension != 3)
    throw_input_error("ipopt solver", "dimension must be 2 or 3, got " + std::to_string(dimension));
  validate_cell(cell, dispersion.fingers(), dimension);
  SolveResult r;
  r.method = "ipopt";
  Ipopt::SmartPtr<CellNlp> nlp = new CellNlp(dispersion, dimension, cell);
  if (nlp->trivially_infeasible_) {
    r.status = SolveStatus::kInfeasible;
    r.message = "a zero row with a negative offset";
    return r;
  }
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", settings.print_level);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", settings.tolerance);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetNumericValue("mu_min", 1e-16);
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetStringValue("hessian_constant",
                                 dispersion.is_quadratic() && cell.max_distances.empty() ? "yes" : "no");
  // Initialize("") so that no ./ipopt.opt is read from the working directory.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    r.message = "Ipopt initialization failed";
    return r;
  }
  const Ipopt::ApplicationReturnStatus st = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(nlp)));
  r.iterations = Ipopt::IsValid(app->Statistics()) ? app->Statistics()->IterationCount() : 0;
  switch (st) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level: {
      const int n = dispersion.fingers();
      const VectorXd z = nlp->x().head(nlp->nv());
      r.placement = Eigen::Map<const MatrixXd>(z.data(), dimension, n);
      r.max_violation = cell_violation(cell, r.placement);
      if (r.max_violation <= settings.feasibility_tolerance) {
        r.status = SolveStatus::kOptimal;
        r.value = dispersion.value(r.placement);
        r.gap = std::numeric_limits<double>::quiet_NaN();  // Ipopt certifies no gap
        if (st == Ipopt::Solved_To_Acceptable_Level) r.message = "solved to acceptable level";
      } else {
        r.status = SolveStatus::kNumericalFailure;
        r.message = "Ipopt point violates a constraint by " + std::to_string(r.max_violation);
      }
      return r;
    }
    case Ipopt::Infeasible_Problem_Detected:
      r.status = SolveStatus::kInfeasible;
      r.message = "Ipopt: infeasible problem detected (local certificate only)";
      return r;
    default:
      r.status = SolveStatus::kNumericalFailure;
      r.message = "Ipopt status " + std::to_string(static_cast<int>(st));
      return r;
  }
}

}  // namespace caging
