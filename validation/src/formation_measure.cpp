// Kept formations (formation_measure.h): the deformation delta_p of a robust
// cage and the quadratic dispersion of a combined cage, as the n-finger
// protocol asks for them.
#include "formation_measure.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "caging/support/error.h"
#include "internal.h"

namespace caging::validation::detail {
namespace {

std::vector<Eigen::Vector2d> planar_points(const Eigen::MatrixXd& m) {
  std::vector<Eigen::Vector2d> p;
  for (Eigen::Index f = 0; f < m.cols(); ++f) p.emplace_back(m(0, f), m(1, f));
  return p;
}

std::vector<Eigen::Vector2d> planar_points(const std::vector<Vec3>& q) {
  std::vector<Eigen::Vector2d> p;
  for (const auto& x : q) p.emplace_back(x.x(), x.y());
  return p;
}

// Column-stacked coordinates z = (x_0, y_0, x_1, ...) of a 2 x n placement.
Eigen::VectorXd stacked(const Eigen::MatrixXd& m) {
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

std::vector<Eigen::Vector2d> planar_points(const planners::Placement& x) {
  std::vector<Eigen::Vector2d> p;
  for (const auto& v : x) p.emplace_back(v[0], v[1]);
  return p;
}

Eigen::VectorXd stacked(const planners::Placement& x) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(2 * static_cast<Eigen::Index>(x.size()));
  for (std::size_t f = 0; f < x.size(); ++f) z.segment<2>(2 * static_cast<Eigen::Index>(f)) = x[f].head<2>();
  return z;
}

double centroid_radius(const std::vector<Vec3>& p) { return FormationRules::radius(p); }

// A random deformation of the start shape (up to 15 % of its radius per
// finger), centred on the origin: the quadratic keys scale it.
std::vector<Vec3> deformed_start_shape(Rng& rng, const std::vector<Vec3>& start, int dimension, double rho0) {
  const Vec3 c0 = FormationRules::centroid(start);
  const double sigma = rng.uniform(0.0, 0.15) * rho0;
  std::vector<Vec3> y(start.size());
  for (std::size_t f = 0; f < start.size(); ++f)
    y[f] = start[f] - c0 + sigma * Vec3(rng.normal(), rng.normal(), dimension == 3 ? rng.normal() : 0.0);
  const Vec3 cy = FormationRules::centroid(y);
  for (auto& q : y) q -= cy;
  return y;
}

std::vector<Eigen::Vector3d> spatial_points(const Eigen::MatrixXd& m) {
  std::vector<Eigen::Vector3d> p;
  for (Eigen::Index f = 0; f < m.cols(); ++f) p.emplace_back(m(0, f), m(1, f), m(2, f));
  return p;
}

std::vector<Eigen::Vector3d> spatial_points(const std::vector<Vec3>& q) { return {q.begin(), q.end()}; }

// The points of a placement in the formation's dimension.
template <typename F>
auto points_for(const Eigen::MatrixXd& m) {
  if constexpr (F::kDimension == 2) return planar_points(m);
  else return spatial_points(m);
}
template <typename F>
auto points_for(const std::vector<Vec3>& q) {
  if constexpr (F::kDimension == 2) return planar_points(q);
  else return spatial_points(q);
}

// delta_p from a formation o (robust caging; F = Formation in 2D,
// AxisFormation in 3D, turning about its axis). Keys are g0(o) + u with
// ||u||_p = target for one rigid copy g0(o) (the start's nearest): a
// convex combination of keys is g0(o) plus the combination of their
// displacements, whose p-norm (a norm is convex) stays below the larger.
template <typename F>
class DeformationMeasure final : public FormationMeasure {
 public:
  static constexpr int kDimension = F::kDimension;
  using Point = Eigen::Matrix<double, kDimension, 1>;
  DeformationMeasure(F formation, DeformationNorm norm) : o_(std::move(formation)), norm_(norm) {}

  std::string name() const override { return std::string("deformation p=") + to_string(norm_); }
  double value(const Eigen::MatrixXd& fingers) const override { return value_and_rotation(fingers, nullptr); }
  double value_and_rotation(const Eigen::MatrixXd& fingers, Eigen::Vector2d* rotation) const override {
    return deformation_exact(o_, points_for<F>(fingers), norm_, rotation);
  }
  double value_near(const Eigen::MatrixXd& fingers, Eigen::Vector2d& rotation) const override {
    return deformation_near(o_, points_for<F>(fingers), norm_, rotation);
  }
  double least() const override { return 0.0; }
  double segment_min(const Eigen::MatrixXd&, const Eigen::MatrixXd&) const override { return 0.0; }

  std::vector<Vec3> reference(const std::vector<Vec3>& start) const override {
    const auto x = points_for<F>(start);
    Eigen::Vector2d r = Eigen::Vector2d::UnitX();
    Point t = Point::Zero();
    (void)deformation_exact(o_, x, norm_, &r);
    (void)deformation_at_rotation(o_, x, r, norm_, &t);
    std::vector<Vec3> g(start.size(), Vec3::Zero());
    for (int f = 0; f < o_.size(); ++f) g[static_cast<std::size_t>(f)].template head<kDimension>() = o_.placed(f, r, t);
    return g;
  }

  bool draw_key(Rng& rng, const std::vector<Vec3>&, const std::vector<Vec3>& reference, double target, int,
                std::vector<Vec3>& key) const override {
    std::vector<Vec3> u(reference.size(), Vec3::Zero());
    std::vector<double> lengths;
    for (auto& d : u) {
      for (int k = 0; k < kDimension; ++k) d[k] = rng.normal();
      lengths.push_back(d.norm());
    }
    const double n = norm_of(norm_, lengths);
    if (!(n > 0) || !(target > 0)) return false;
    key.resize(reference.size());
    for (std::size_t f = 0; f < u.size(); ++f) key[f] = reference[f] + (target * (1 - 1e-9) / n) * u[f];
    return true;
  }

  // Scaling by alpha about the centroid c moves the displacement from the
  // reference to u + (alpha - 1)(shape - c), whose p-norm bounds delta_p and
  // is convex in alpha: the largest alpha keeping it <= level by bisection.
  double max_scale(const std::vector<Vec3>& shape, const std::vector<Vec3>& reference, double level) const override {
    const Vec3 c = FormationRules::centroid(shape);
    auto norm_at = [&](double beta) {
      std::vector<double> a;
      for (std::size_t f = 0; f < shape.size(); ++f) a.push_back(((shape[f] - reference[f]) + beta * (shape[f] - c)).norm());
      return norm_of(norm_, a);
    };
    if (norm_at(0.0) > level) return 1.0;
    std::vector<double> w;
    for (const auto& q : shape) w.push_back((q - c).norm());
    const double spread = norm_of(norm_, w);
    if (!(spread > 0)) return 1.0;
    double lo = 0.0, hi = 2.0 * level / spread + 1e-12;  // beyond hi: ||beta w|| - ||u|| > level
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (lo + hi);
      (norm_at(mid) <= level ? lo : hi) = mid;
    }
    return 1.0 + lo;
  }

  // |key_f - centroid| <= |g0(o)_f - centroid of g0(o)| + 2 max |u|, and
  // max |u| <= ||u||_p for every p.
  double formation_radius(const std::vector<Vec3>&, const std::vector<Vec3>& reference, double level) const override {
    return (centroid_radius(reference) + 2.0 * level) * (1 + 1e-9);
  }

  std::optional<Vec3> turning_axis() const override {
    if constexpr (kDimension == 3) return Vec3(o_.axis());
    else return std::nullopt;
  }
  planners::Dispersion checker(double) const override { return planners::deformation_dispersion(o_, norm_); }
  planners::WorkspaceOptions workspace(double circumradius) const override {
    planners::WorkspaceOptions ws;
    ws.box_half_width = std::max(4.0, 2.0 + 2.0 * o_.diameter() / circumradius);
    return ws;
  }

 private:
  F o_;
  DeformationNorm norm_;
};

// A quadratic dispersion delta(z) = z^T Q z + least, Q's null space the
// translations: scaling about the centroid by alpha gives least + alpha^2
// (delta - least), so keys are scaled to a target and the exact least along
// a segment (a parabola) guards the floor.
class IntervalMeasure final : public FormationMeasure {
 public:
  IntervalMeasure(std::shared_ptr<const QuadraticDispersion> q, std::vector<Eigen::Vector2d> formation)
      : q_(std::move(q)), formation_(std::move(formation)) {}

  std::string name() const override { return q_->name(); }
  double value(const Eigen::MatrixXd& fingers) const override { return q_->value(stacked(fingers)); }
  double least() const override { return q_->collapsed_value(); }
  double segment_min(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) const override {
    const Eigen::VectorXd za = stacked(a);
    return q_->segment_minimum(za, stacked(b) - za);
  }
  std::vector<Vec3> reference(const std::vector<Vec3>&) const override { return {}; }

  bool draw_key(Rng& rng, const std::vector<Vec3>& start, const std::vector<Vec3>&, double target, int dimension,
                std::vector<Vec3>& key) const override {
    double rho0 = centroid_radius(start);
    if (!(rho0 > 0)) return false;
    const std::vector<Vec3> y = deformed_start_shape(rng, start, dimension, rho0);
    const double alpha = scale_between(shape_value(y), target);
    if (!(alpha > 0)) return false;
    const Vec3 c0 = FormationRules::centroid(start);
    key.resize(y.size());
    for (std::size_t f = 0; f < y.size(); ++f) {
      key[f] = c0 + alpha * y[f];
      key[f].z() = 0.0;
    }
    return true;
  }

  double max_scale(const std::vector<Vec3>& shape, const std::vector<Vec3>&, double level) const override {
    const double alpha = scale_between(shape_value(shape), level) * (1 - 1e-9);
    return alpha > 1.0 ? alpha : 1.0;
  }

  double formation_radius(const std::vector<Vec3>& start, const std::vector<Vec3>&, double level) const override {
    const double rho0 = centroid_radius(start);
    return 1.25 * rho0 * std::max(1.0, scale_between(shape_value(start), level));
  }

  planners::Dispersion checker(double floor) const override {
    planners::Dispersion d;
    d.name = q_->name();
    const auto q = q_;
    d.value = [q](const planners::Placement& x) { return q->value(planar_points(x)); };
    d.segment_min = [q](const planners::Placement& a, const planners::Placement& b) {
      const Eigen::VectorXd za = stacked(a);
      return q->segment_minimum(za, stacked(b) - za);
    };
    d.floor = floor;
    for (const auto& p : formation_) d.formation.push_back(Eigen::VectorXd(p));
    return d;
  }
  planners::WorkspaceOptions workspace(double) const override { return {}; }

 private:
  double shape_value(const std::vector<Vec3>& shape) const { return q_->value(planar_points(shape)); }
  // The scale about the centroid that takes the value from `from` to `to`
  // (0 when the shape is collapsed or `to` is below the least value).
  double scale_between(double from, double to) const {
    const double a = from - least(), b = to - least();
    if (!(a > 0) || !(b >= 0)) return 0.0;
    return std::sqrt(b / a);
  }

  std::shared_ptr<const QuadraticDispersion> q_;
  std::vector<Eigen::Vector2d> formation_;
};

}  // namespace

std::shared_ptr<const FormationMeasure> make_formation_measure(const CageSpec& cage, int dimension, int fingers) {
  if (!cage.deformation && !cage.interval) return nullptr;
  if (cage.deformation && cage.interval)
    throw std::invalid_argument("validation: a cage keeps a deformation tolerance or a dispersion interval, not both");
  if (dimension != 2 && !(dimension == 3 && cage.deformation))
    throw std::invalid_argument("validation: kept formations are 2D only, but for robust cages about an axis in 3D");
  if (!cage.constraints.empty() || cage.dispersion)
    throw std::invalid_argument("validation: a kept formation takes no other dispersion or constraints");
  if (cage.deformation) {
    auto measure = [&](const auto& o) -> std::shared_ptr<const FormationMeasure> {
      if (o.size() != fingers)
        throw std::invalid_argument("validation: the formation has " + std::to_string(o.size()) +
                                    " fingers, the placement " + std::to_string(fingers));
      if (!(o.diameter() > 0)) throw std::invalid_argument("validation: the formation's fingers are all at one point");
      using F = std::decay_t<decltype(o)>;
      return std::make_shared<DeformationMeasure<F>>(o, cage.deformation->norm);
    };
    return dimension == 2 ? measure(cage.deformation->formation) : measure(cage.deformation->formation_3d);
  }
  const DispersionInterval& in = *cage.interval;
  if (!in.dispersion) throw std::invalid_argument("validation: the dispersion interval has no dispersion");
  if (in.dispersion->fingers() != fingers)
    throw std::invalid_argument("validation: the dispersion is for " + std::to_string(in.dispersion->fingers()) +
                                " fingers, the placement has " + std::to_string(fingers));
  if (!(in.lower < cage.critical_value) || std::isnan(in.lower))
    throw std::invalid_argument("validation: the lower end of the interval must be below the critical value");
  return std::make_shared<IntervalMeasure>(in.dispersion, in.formation);
}

}  // namespace caging::validation::detail
