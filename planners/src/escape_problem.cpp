#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <sstream>

#include "caging/support/error.h"
#include "caging/planners/escape.h"

namespace caging::planners {
namespace {

std::string format_point(const Eigen::VectorXd& p) {
  std::ostringstream out;
  out.precision(6);
  out << "(";
  for (Eigen::Index k = 0; k < p.size(); ++k) out << (k ? ", " : "") << p[k];
  out << ")";
  return out.str();
}

Placement lerp(const Placement& a, const Placement& b, double t) {
  Placement x(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) x[i] = (1.0 - t) * a[i] + t * b[i];
  return x;
}

double max_finger_displacement(const Placement& a, const Placement& b) {
  double m = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, (b[i] - a[i]).norm());
  return m;
}

// The least deformation over rotations, by the checker's own certified
// search: g(a) = min over translations at rotation a (the library's
// definition, deformation_at_rotation) is Lipschitz in a with constant
// L = || (|o_i - mean o|)_i ||_p, so an interval of half-width w around a
// sample cannot go below g(centre) - L w; intervals that could still beat
// the best value are halved until none can by more than `slack`.
template <typename F>
double certified_deformation(const F& o, const std::vector<Eigen::Matrix<double, F::kDimension, 1>>& x,
                             caging::DeformationNorm norm) {
  if (norm == caging::DeformationNorm::kTwo) return caging::deformation_exact(o, x, norm);  // closed form
  Eigen::Matrix<double, F::kDimension, 1> mean = Eigen::Matrix<double, F::kDimension, 1>::Zero();
  for (const auto& p : o.points) mean += p;
  mean /= o.size();
  // 3D: |o_i - mean| is at least o_i's distance from the axis through the
  // mean, which a turn by a moves it by at most a times: L stays a bound.
  std::vector<double> arms;
  for (const auto& p : o.points) arms.push_back((p - mean).norm());
  const double lipschitz = caging::norm_of(norm, arms);
  auto at = [&](double a) { return caging::deformation_at_rotation(o, x, {std::cos(a), std::sin(a)}, norm); };
  constexpr int kSamples = 32;
  const double h = std::numbers::pi / kSamples;  // half-width of each first interval
  struct Interval {
    double centre, half_width, value;
  };
  std::vector<Interval> open;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < kSamples; ++k) {
    const double a = 2.0 * h * k;
    open.push_back({a, h, at(a)});
    best = std::min(best, open.back().value);
  }
  // Below any tolerance worth checking (those are percents of the formation):
  // the value is never below the true least and exceeds it by at most this.
  const double slack = 1e-4 * lipschitz;
  while (!open.empty()) {
    const Interval i = open.back();
    open.pop_back();
    if (i.value - lipschitz * i.half_width >= best - slack) continue;
    for (const double side : {-0.5, 0.5}) {
      const double c = i.centre + side * i.half_width;
      open.push_back({c, 0.5 * i.half_width, at(c)});
      best = std::min(best, open.back().value);
    }
  }
  return best;
}

}  // namespace

Dispersion distance_dispersion() {
  Dispersion d;
  d.name = "distance";
  d.value = [](const Placement& x) {
    double m = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j) m = std::max(m, (x[i] - x[j]).norm());
    return m;
  };
  d.segment_min = [](const Placement& a, const Placement& b) {
    if (a.size() != 2) return std::numeric_limits<double>::quiet_NaN();
    const Eigen::VectorXd u = a[0] - a[1];
    const Eigen::VectorXd v = (b[0] - b[1]) - u;
    const double vv = v.squaredNorm();
    const double t = vv > 0.0 ? std::clamp(-u.dot(v) / vv, 0.0, 1.0) : 0.0;
    return (u + t * v).norm();
  };
  return d;
}

Dispersion library_dispersion(std::shared_ptr<const caging::Dispersion> dispersion) {
  if (!dispersion) throw InputError("library_dispersion: no dispersion");
  Dispersion d;
  d.name = dispersion->name();
  d.value = [dispersion](const Placement& x) {
    if (x.empty()) return 0.0;
    Eigen::MatrixXd m(x[0].size(), static_cast<Eigen::Index>(x.size()));
    for (std::size_t i = 0; i < x.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = x[i];
    return dispersion->value(m);
  };
  return d;
}

namespace {

template <typename F>
Dispersion kept_formation_dispersion(const F& formation, caging::DeformationNorm norm) {
  using Point = Eigen::Matrix<double, F::kDimension, 1>;
  if (formation.size() < 2) throw InputError("deformation_dispersion: a formation of at least 2 fingers is needed");
  if (!(formation.diameter() > 0.0)) throw InputError("deformation_dispersion: the formation's points coincide");
  Dispersion d;
  d.name = std::string("deformation p=") + caging::to_string(norm);
  d.value = [formation, norm](const Placement& x) {
    std::vector<Point> points;
    points.reserve(x.size());
    for (const auto& p : x) points.push_back(p.head<F::kDimension>());
    return certified_deformation(formation, points, norm);
  };
  d.convex = false;  // the least over rotations of convex functions
  for (const auto& p : formation.points) d.formation.push_back(Eigen::VectorXd(p));
  // Every finger moved by s: the p-norm of the displacements is s n^(1/p).
  const double n = formation.size();
  d.finger_share = norm == caging::DeformationNorm::kOne   ? 1.0 / n
                   : norm == caging::DeformationNorm::kTwo ? 1.0 / std::sqrt(n)
                                                           : 1.0;
  return d;
}

}  // namespace

Dispersion deformation_dispersion(const caging::Formation& formation, caging::DeformationNorm norm) {
  return kept_formation_dispersion(formation, norm);
}

Dispersion deformation_dispersion(const caging::AxisFormation& formation, caging::DeformationNorm norm) {
  Dispersion d = kept_formation_dispersion(formation, norm);
  d.axis = Eigen::VectorXd(formation.axis());
  return d;
}

const char* to_string(LevelMode mode) { return mode == LevelMode::kSqueeze ? "squeeze" : "stretch"; }

LevelMode level_mode_from_string(const std::string& name) {
  if (name == "squeeze") return LevelMode::kSqueeze;
  if (name == "stretch") return LevelMode::kStretch;
  throw InputError("mode must be squeeze or stretch, not '" + name + "'");
}

const char* to_string(EscapeStatus status) {
  switch (status) {
    case EscapeStatus::kEscaped: return "escaped";
    case EscapeStatus::kNotFound: return "not_found";
    case EscapeStatus::kInconclusive: return "inconclusive";
  }
  return "inconclusive";
}

const char* to_string(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass: return "pass";
    case Verdict::kFail: return "fail";
    case Verdict::kInconclusive: return "inconclusive";
  }
  return "inconclusive";
}

EscapeProblem::EscapeProblem(const Object& object, int fingers, Dispersion dispersion, LevelMode mode,
                             WorkspaceOptions workspace, std::vector<MaxDistance> constraints,
                             std::vector<MinDistance> min_distances, int ghost_fingers)
    : geometry_(object),
      fingers_(fingers),
      ghosts_(ghost_fingers),
      dispersion_(std::move(dispersion)),
      mode_(mode),
      workspace_(workspace),
      constraints_(std::move(constraints)),
      min_distances_(std::move(min_distances)) {
  if (fingers_ < 1 || fingers_ > 64) throw InputError("the number of fingers must be between 1 and 64");
  if (ghosts_ < 0 || ghosts_ >= fingers_)
    throw InputError("ghost fingers: " + std::to_string(ghosts_) + " of " + std::to_string(fingers_) +
                     " fingers (at least one must be real)");
  for (const MaxDistance& c : constraints_) {
    if (c.i < 0 || c.j < 0 || c.i >= fingers_ || c.j >= fingers_ || c.i == c.j)
      throw InputError("a maxdist constraint names fingers " + std::to_string(c.i + 1) + " and " +
                       std::to_string(c.j + 1) + " of " + std::to_string(fingers_));
    if (!(c.distance > 0.0) || !std::isfinite(c.distance))
      throw InputError("a maxdist constraint's distance must be positive and finite");
  }
  for (const MinDistance& c : min_distances_) {
    if (c.i < 0 || c.j < 0 || c.i >= fingers_ || c.j >= fingers_ || c.i == c.j)
      throw InputError("a mindist constraint names fingers " + std::to_string(c.i + 1) + " and " +
                       std::to_string(c.j + 1) + " of " + std::to_string(fingers_));
    if (!(c.distance > 0.0) || !std::isfinite(c.distance))
      throw InputError("a mindist constraint's distance must be positive and finite");
  }
  if (!dispersion_.value) throw InputError("the dispersion function is empty");
  if (!dispersion_.formation.empty()) {
    if (geometry_.dimension() != 2 && dispersion_.axis.size() != geometry_.dimension())
      throw InputError("a formation-keeping measure is 2D, or 3D about a fixed axis");
    if (ghosts_ > 0) throw InputError("a formation-keeping measure takes no ghost fingers");
    if (static_cast<int>(dispersion_.formation.size()) != fingers_ - ghosts_)
      throw InputError("the formation has " + std::to_string(dispersion_.formation.size()) + " fingers, the problem " +
                       std::to_string(fingers_ - ghosts_));
  }
  if (!(workspace_.box_half_width >= 3.0) || !std::isfinite(workspace_.box_half_width))
    throw InputError("workspace box half-width must be >= 3 circumradii");
  if (!(workspace_.escape_ball >= 1.0) || workspace_.escape_ball >= workspace_.box_half_width)
    throw InputError("escape ball must be >= 1 circumradius and inside the box");
  if (!(workspace_.collapse_radius >= 0.0) || workspace_.collapse_radius > 1.0)
    throw InputError("collapse radius must be in [0, 1] circumradii");
  for (const MaxDistance& c : constraints_) ghost_margin_ += c.distance;
  const double h = workspace_.box_half_width * geometry_.circumradius();
  lower_ = geometry_.center().array() - h;
  upper_ = geometry_.center().array() + h;

  if (real_fingers() > 2) {
    // Fixed candidate directions for the translation test (a sufficient condition).
    const int w = dimension();
    if (w == 2) {
      for (int k = 0; k < 72; ++k) {
        const double a = 2.0 * std::numbers::pi * k / 72.0;
        directions_.push_back((Eigen::VectorXd(2) << std::cos(a), std::sin(a)).finished());
      }
    } else {
      const int m = 256;
      const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
      for (int k = 0; k < m; ++k) {
        const double z = 1.0 - 2.0 * (k + 0.5) / m;
        const double rho = std::sqrt(1.0 - z * z);
        directions_.push_back((Eigen::VectorXd(3) << rho * std::cos(golden * k), rho * std::sin(golden * k), z).finished());
      }
    }
  }
}

std::optional<std::string> EscapeProblem::constraint_problem(const Placement& x) const {
  for (const MaxDistance& c : constraints_) {
    const double d = (x[c.i] - x[c.j]).norm();
    if (d > c.distance) {
      std::ostringstream out;
      out.precision(9);
      out << "fingers " << c.i + 1 << " and " << c.j + 1 << " are " << d << " apart, more than maxdist " << c.distance;
      return out.str();
    }
  }
  for (const MinDistance& c : min_distances_) {
    const double d = (x[c.i] - x[c.j]).norm();
    if (d < c.distance) {
      std::ostringstream out;
      out.precision(9);
      out << "fingers " << c.i + 1 << " and " << c.j + 1 << " are " << d << " apart, less than mindist " << c.distance;
      return out.str();
    }
  }
  return std::nullopt;
}

bool EscapeProblem::satisfies_level(double dispersion, double level) const {
  return mode_ == LevelMode::kSqueeze ? dispersion < level && dispersion >= floor_with_rounding() : dispersion > level;
}

std::optional<std::string> EscapeProblem::placement_problem(const Placement& x, double level) const {
  if (static_cast<int>(x.size()) != fingers_)
    return "placement has " + std::to_string(x.size()) + " fingers, expected " + std::to_string(fingers_);
  for (int i = 0; i < fingers_; ++i) {
    if (x[i].size() != dimension())
      return "finger " + std::to_string(i + 1) + " has " + std::to_string(x[i].size()) + " coordinates, expected " +
             std::to_string(dimension());
    if (!x[i].allFinite()) return "finger " + std::to_string(i + 1) + " has a non-finite coordinate";
    if (i < real_fingers() && geometry_.interior(x[i]))
      return "finger " + std::to_string(i + 1) + " at " + format_point(x[i]) + " is inside the object";
  }
  if (auto e = constraint_problem(x)) return e;
  const double d = dispersion_of(x);
  if (mode_ == LevelMode::kSqueeze && d < floor_with_rounding()) {
    std::ostringstream out;
    out.precision(9);
    out << "the placement's dispersion " << d << " is below the floor " << dispersion_.floor;
    return out.str();
  }
  if (!satisfies_level(d, level)) {
    std::ostringstream out;
    out.precision(9);
    out << "the placement's dispersion " << d << " is not " << (mode_ == LevelMode::kSqueeze ? "below" : "above")
        << " the level " << level;
    return out.str();
  }
  return std::nullopt;
}

bool EscapeProblem::state_valid(const Placement& x, double level) const {
  for (int i = 0; i < real_fingers(); ++i)
    if (geometry_.interior(x[i])) return false;
  return !constraint_problem(x) && satisfies_level(dispersion_of(x), level);
}

bool EscapeProblem::motion_valid(const Placement& a, const Placement& b, double level, double resolution) const {
  for (int i = 0; i < real_fingers(); ++i)
    if (geometry_.segment_hits_interior(a[i], b[i])) return false;
  if (!satisfies_level(dispersion_of(a), level) || !satisfies_level(dispersion_of(b), level)) return false;
  if (constraint_problem(a) || constraint_problem(b)) return false;  // maxdist is convex: the ends suffice
  for (const MinDistance& c : min_distances_) {
    // The least |x_j - x_i| along the straight motion: Delta(t) = da + t (db - da).
    const Eigen::VectorXd da = a[c.j] - a[c.i], v = (b[c.j] - b[c.i]) - da;
    const double vv = v.squaredNorm();
    const double t = vv > 0.0 ? std::clamp(-da.dot(v) / vv, 0.0, 1.0) : 0.0;
    if ((da + t * v).norm() < c.distance) return false;
  }
  // A convex dispersion: the maximum is at an end. A formation-keeping measure is not convex: sampled.
  const bool convex_below = mode_ == LevelMode::kSqueeze && dispersion_.convex;
  const bool floored = mode_ == LevelMode::kSqueeze && std::isfinite(dispersion_.floor);
  if (convex_below && !floored) return true;
  if ((mode_ == LevelMode::kStretch || convex_below) && dispersion_.segment_min) {
    const double m = dispersion_.segment_min(a, b);  // the least along the motion: the stretch level or the floor
    if (std::isfinite(m)) return mode_ == LevelMode::kStretch ? m > level : m >= floor_with_rounding();
  }
  const double step = resolution * geometry_.circumradius();
  const int steps = std::max(1, static_cast<int>(std::ceil(max_finger_displacement(a, b) / step)));
  for (int k = 1; k < steps; ++k)
    if (!satisfies_level(dispersion_of(lerp(a, b, static_cast<double>(k) / steps)), level)) return false;
  return true;
}

bool EscapeProblem::in_escape_set(const Placement& x, double level, Eigen::VectorXd* collapse_point) const {
  const Eigen::VectorXd& c = geometry_.center();
  const double R = escape_radius();
  // The real fingers only: a ghost never collides, so it follows any translation.
  const Placement real(x.begin(), x.begin() + real_fingers());
  bool outside = true;
  for (const auto& p : real)
    if ((p - c).norm() < R) outside = false;
  if (outside) {
    if (real_fingers() <= 2) return true;  // a direction perpendicular to the fingers' line is free (Proposition 5)
    // n > 2: some candidate direction u in which no finger's ray meets the ball.
    std::vector<Eigen::VectorXd> cands = directions_;
    for (const auto& p : real) cands.push_back((p - c).normalized());
    for (const auto& u : cands) {
      bool free = true;
      for (const auto& p : real) {
        const Eigen::VectorXd q = p - c;
        const double along = q.dot(u);
        if (along < 0.0 && (q - along * u).norm() < R) {
          free = false;
          break;
        }
      }
      if (free) return true;
    }
  }
  if (mode_ != LevelMode::kSqueeze) return false;
  if (!min_distances_.empty()) return false;  // the fingers cannot collapse
  // Collapsed: every finger (ghosts too, so the final collapse keeps the
  // constraints) near the real fingers' centroid, the real ones with free
  // segments to it.
  Eigen::VectorXd m = Eigen::VectorXd::Zero(dimension());
  for (const auto& p : real) m += p;
  m /= static_cast<double>(real.size());
  const double rc = collapse_radius();
  for (const auto& p : x)
    if ((p - m).norm() > rc) return false;
  if (geometry_.interior(m)) return false;
  for (const auto& p : real)
    if (geometry_.segment_hits_interior(p, m)) return false;
  const Placement collapsed(x.size(), m);
  if (!satisfies_level(dispersion_of(collapsed), level)) return false;
  if (collapse_point) *collapse_point = m;
  return true;
}

double EscapeProblem::escape_distance_bound(const Placement& x) const {
  const Eigen::VectorXd& c = geometry_.center();
  const double R = escape_radius();
  double s = 0.0;
  for (int i = 0; i < real_fingers(); ++i) {
    const double d = std::max(0.0, R - (x[i] - c).norm());
    s += d * d;
  }
  double best = std::sqrt(s);
  if (mode_ == LevelMode::kSqueeze) {
    double pair = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      for (std::size_t j = i + 1; j < x.size(); ++j) pair = std::max(pair, (x[i] - x[j]).norm());
    best = std::min(best, std::max(0.0, pair - 2.0 * collapse_radius()) / std::numbers::sqrt2);
  }
  return best;
}

std::optional<std::string> EscapeProblem::dense_problem(const std::vector<Placement>& path, double level,
                                                        double resolution) const {
  if (path.empty()) return "empty path";
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (static_cast<int>(path[k].size()) != fingers_) return "state " + std::to_string(k) + " has the wrong size";
    for (const auto& p : path[k])
      if (p.size() != dimension() || !p.allFinite()) return "state " + std::to_string(k) + " is malformed";
  }
  const double step = resolution * geometry_.circumradius();
  auto check_state = [&](const Placement& s) -> std::optional<std::string> {
    for (std::size_t i = 0; i < static_cast<std::size_t>(real_fingers()); ++i)
      if (geometry_.interior(s[i])) return "finger " + std::to_string(i + 1) + " inside the object at " + format_point(s[i]);
    if (auto e = constraint_problem(s)) return e;
    const double d = dispersion_of(s);
    if (!satisfies_level(d, level)) return "dispersion " + std::to_string(d) + " violates the level";
    return std::nullopt;
  };
  if (auto e = check_state(path[0])) return "state 0: " + *e;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const int steps = std::max(1, static_cast<int>(std::ceil(max_finger_displacement(path[k], path[k + 1]) / step)));
    for (int j = 1; j <= steps; ++j) {
      if (auto e = check_state(lerp(path[k], path[k + 1], static_cast<double>(j) / steps)))
        return "segment " + std::to_string(k) + " at " + std::to_string(static_cast<double>(j) / steps) + ": " + *e;
    }
  }
  if (!in_escape_set(path.back(), level)) return "the last state is not in the escape set";
  return std::nullopt;
}

}  // namespace caging::planners
