#include "caging/solvers/dispersion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <tuple>

#include "caging/support/error.h"

namespace caging {
namespace {

void check_placement(const Dispersion& d, const Eigen::Ref<const Eigen::MatrixXd>& x) {
  if (x.cols() != d.fingers())
    throw_input_error("dispersion " + d.name(), "placement has " + std::to_string(x.cols()) + " fingers, expected " +
                                                    std::to_string(d.fingers()));
  if (x.rows() != 2 && x.rows() != 3)
    throw_input_error("dispersion " + d.name(),
                      "placement has dimension " + std::to_string(x.rows()) + ", expected 2 or 3");
}

std::vector<DistanceTerm> ring_terms(int n) {
  std::vector<DistanceTerm> t;
  for (int i = 0; i < n; ++i) t.push_back({i, (i + 1) % n, 1.0});
  return t;
}

std::vector<DistanceTerm> all_pairs(int n) {
  std::vector<DistanceTerm> t;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) t.push_back({i, j, 1.0});
  return t;
}

// Canonical multiset of undirected weighted terms, for the symmetry test.
std::vector<std::tuple<int, int, double>> canonical(const std::vector<DistanceTerm>& terms,
                                                    const std::vector<int>& relabel) {
  std::vector<std::tuple<int, int, double>> c;
  c.reserve(terms.size());
  for (const DistanceTerm& t : terms) {
    const int a = relabel[t.i], b = relabel[t.j];
    c.emplace_back(std::min(a, b), std::max(a, b), t.weight);
  }
  std::sort(c.begin(), c.end());
  return c;
}

}  // namespace

double Dispersion::value(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  check_placement(*this, x);
  double v = 0.0;
  for (const DistanceTerm& t : terms()) {
    const double sq = (x.col(t.i) - x.col(t.j)).squaredNorm();
    switch (form()) {
      case DispersionForm::kSumOfSquares: v += t.weight * sq; break;
      case DispersionForm::kSumOfNorms: v += t.weight * std::sqrt(sq); break;
      case DispersionForm::kMaxOfNorms: v = std::max(v, t.weight * std::sqrt(sq)); break;
    }
  }
  return v;
}

Eigen::MatrixXd Dispersion::gradient(const Eigen::Ref<const Eigen::MatrixXd>& x) const {
  check_placement(*this, x);
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(x.rows(), x.cols());
  if (form() == DispersionForm::kMaxOfNorms) {
    double best = -1.0;
    const DistanceTerm* arg = nullptr;
    for (const DistanceTerm& t : terms()) {
      const double v = t.weight * (x.col(t.i) - x.col(t.j)).norm();
      if (v > best) best = v, arg = &t;
    }
    if (arg != nullptr && best > 0.0) {
      const Eigen::VectorXd u = x.col(arg->i) - x.col(arg->j);
      g.col(arg->i) += arg->weight * u / u.norm();
      g.col(arg->j) -= arg->weight * u / u.norm();
    }
    return g;
  }
  for (const DistanceTerm& t : terms()) {
    const Eigen::VectorXd u = x.col(t.i) - x.col(t.j);
    Eigen::VectorXd gi;
    if (form() == DispersionForm::kSumOfSquares) {
      gi = 2.0 * t.weight * u;
    } else {
      const double nu = u.norm();
      if (nu == 0.0) continue;  // 0 is a subgradient of |.| at 0
      gi = t.weight * u / nu;
    }
    g.col(t.i) += gi;
    g.col(t.j) -= gi;
  }
  return g;
}

Eigen::MatrixXd Dispersion::laplacian() const {
  const int n = fingers();
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(n, n);
  for (const DistanceTerm& t : terms()) {
    l(t.i, t.i) += t.weight;
    l(t.j, t.j) += t.weight;
    l(t.i, t.j) -= t.weight;
    l(t.j, t.i) -= t.weight;
  }
  return l;
}

Eigen::MatrixXd Dispersion::hessian(int w) const {
  if (!is_quadratic()) throw std::logic_error("Dispersion::hessian: " + name() + " is not quadratic");
  const int n = fingers();
  const Eigen::MatrixXd l = laplacian();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n * w, n * w);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < w; ++k) h(i * w + k, j * w + k) = 2.0 * l(i, j);
  return h;
}

PairDispersion::PairDispersion(std::string name, int fingers, DispersionForm form, std::vector<DistanceTerm> terms)
    : name_(std::move(name)), fingers_(fingers), form_(form) {
  const std::string src = "dispersion " + name_;
  if (fingers < 2) throw_input_error(src, "needs at least 2 fingers, got " + std::to_string(fingers));
  for (std::size_t e = 0; e < terms.size(); ++e) {
    const DistanceTerm& t = terms[e];
    const std::string where = "edge " + std::to_string(e + 1) + " (" + std::to_string(t.i + 1) + ", " +
                              std::to_string(t.j + 1) + ")";
    if (t.i < 0 || t.i >= fingers || t.j < 0 || t.j >= fingers)
      throw_input_error(src, where + ": finger index out of range 1.." + std::to_string(fingers));
    if (t.i == t.j) throw_input_error(src, where + ": joins a finger to itself");
    if (!std::isfinite(t.weight) || t.weight < 0.0)
      throw_input_error(src, where + ": weight must be finite and non-negative");
    if (t.weight > 0.0) terms_.push_back(t);
  }
  if (terms_.empty()) throw_input_error(src, "has no edge with positive weight");
}

std::vector<std::vector<int>> PairDispersion::symmetries() const {
  const int n = fingers_;
  if (n > 8) throw std::logic_error("PairDispersion::symmetries: more than 8 fingers");
  std::vector<int> id(n);
  std::iota(id.begin(), id.end(), 0);
  const auto ref = canonical(terms_, id);
  std::vector<std::vector<int>> out;
  std::vector<int> p = id;
  do {
    // Y.col(k) = X.col(p[k]): finger p[k] of X becomes finger k, i.e. relabel p[k] -> k.
    std::vector<int> relabel(n);
    for (int k = 0; k < n; ++k) relabel[p[k]] = k;
    if (canonical(terms_, relabel) == ref) out.push_back(p);
  } while (std::next_permutation(p.begin(), p.end()));
  return out;
}

const std::vector<std::string>& dispersion_names() {
  static const std::vector<std::string> names{"distance", "maxpair", "adjmax", "adj2", "ring1", "lattice"};
  return names;
}

std::unique_ptr<Dispersion> make_dispersion(const std::string& name, int n, const DispersionParams& params) {
  const std::string src = "dispersion " + name;
  const auto& names = dispersion_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw_input_error("dispersion", "unknown name '" + name +
                                        "' (expected one of distance, maxpair, adjmax, adj2, ring1, lattice)");
  if (n < 2) throw_input_error(src, "needs at least 2 fingers, got " + std::to_string(n));
  if (name != "lattice" && !params.edges.empty()) throw_input_error(src, "takes no edges (only lattice does)");
  if (name == "distance") {
    if (n != 2) throw_input_error(src, "is defined for exactly 2 fingers, got " + std::to_string(n));
    return std::make_unique<PairDispersion>(name, n, DispersionForm::kMaxOfNorms, all_pairs(2));
  }
  if (name == "maxpair") return std::make_unique<PairDispersion>(name, n, DispersionForm::kMaxOfNorms, all_pairs(n));
  if (name == "adjmax") return std::make_unique<PairDispersion>(name, n, DispersionForm::kMaxOfNorms, ring_terms(n));
  if (name == "adj2") return std::make_unique<PairDispersion>(name, n, DispersionForm::kSumOfSquares, ring_terms(n));
  if (name == "ring1") return std::make_unique<PairDispersion>(name, n, DispersionForm::kSumOfNorms, ring_terms(n));
  // lattice
  if (params.edges.empty()) throw_input_error(src, "needs at least one edge (i, j, weight)");
  DispersionForm form;
  if (params.p == 1.0) {
    form = DispersionForm::kSumOfNorms;
  } else if (params.p == 2.0) {
    form = DispersionForm::kSumOfSquares;
  } else if (params.p == std::numeric_limits<double>::infinity()) {
    form = DispersionForm::kMaxOfNorms;
  } else {
    throw_input_error(src, "p must be 1, 2 or inf, got " + std::to_string(params.p));
  }
  return std::make_unique<PairDispersion>(name, n, form, params.edges);
}

}  // namespace caging
