#include "caging/reports/formation_figures.h"

#include <cmath>
#include <string>

#include <Eigen/QR>

#include "caging/reports/finger_regions.h"
#include "report_parts.h"

namespace caging::reports {
namespace {

std::vector<Eigen::Vector2d> points_of(const Placement& x) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& p : x) out.emplace_back(p(0), p(1));
  return out;
}

std::vector<FingerRegion> regions_of(const std::vector<std::vector<Vec2>>& cells,
                                     const std::vector<std::vector<int>>& finger_cells) {
  std::vector<FingerRegion> out;
  for (const auto& ids : finger_cells) out.push_back(region_of_cells(cells, ids));
  return out;
}

}  // namespace

std::vector<Vec2> fitted_formation(const std::vector<Eigen::Vector2d>& formation, const Placement& x) {
  const auto n = static_cast<Eigen::Index>(formation.size());
  Eigen::MatrixXd A(2 * n, 4);
  Eigen::VectorXd b(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector2d& o = formation[static_cast<std::size_t>(i)];
    // Finger i at (o  o^perp) r + t, o^perp = (-o_y, o_x).
    A.row(2 * i) << o.x(), -o.y(), 1.0, 0.0;
    A.row(2 * i + 1) << o.y(), o.x(), 0.0, 1.0;
    b(2 * i) = x[static_cast<std::size_t>(i)](0);
    b(2 * i + 1) = x[static_cast<std::size_t>(i)](1);
  }
  const Eigen::Vector4d rt = A.colPivHouseholderQr().solve(b);
  std::vector<Vec2> out;
  for (Eigen::Index i = 0; i < n; ++i) out.emplace_back(A.row(2 * i).dot(rt), A.row(2 * i + 1).dot(rt));
  return out;
}

std::string robust_set_caption(const RobustResult& result, const RobustSolutionSet& set) {
  return "robust set " + std::to_string(set.id) + " (p = " + to_string(result.norm) + "): tolerance " +
         detail::four_digits(set.tolerance) + ", least deformation " + detail::four_digits(set.min_deformation);
}

PlotFigure robust_set_figure(const RobustResult& result, const RobustSolutionSet& set) {
  PlotFigure f;
  f.regions = regions_of(result.cells, set.finger_cells);
  f.placements.push_back({set.representative, ""});
  const std::vector<Eigen::Vector2d> x = points_of(set.representative);
  Eigen::Vector2d r = Eigen::Vector2d::UnitX(), t = Eigen::Vector2d::Zero();
  (void)deformation_exact(result.formation, x, DeformationNorm::kInf, &r);
  (void)deformation_at_rotation(result.formation, x, r, DeformationNorm::kInf, &t);
  const int n = result.formation.size();
  const double ones = result.norm == DeformationNorm::kOne   ? n
                      : result.norm == DeformationNorm::kTwo ? std::sqrt(static_cast<double>(n))
                                                             : 1.0;
  for (int i = 0; i < n; ++i) f.crosses.push_back({result.formation.placed(i, r, t), set.tolerance / ones});
  f.caption = robust_set_caption(result, set);
  return f;
}

PlotFigure combined_set_figure(const CombinedResult& result, const CombinedSolutionSet& set) {
  PlotFigure f;
  f.regions = regions_of(result.cells, set.finger_cells);
  f.placements.push_back({set.representative, ""});
  if (!result.formation.empty())
    for (const auto& p : fitted_formation(result.formation, set.representative)) f.crosses.push_back({p, 0.0});
  f.caption = "combined set " + std::to_string(set.id) + ": dispersion in [" +
              (std::isfinite(result.lower) ? detail::four_digits(result.lower) : std::string("-inf")) + ", " +
              detail::four_digits(set.critical_value) + ")" + (set.capped ? " (cap)" : "");
  return f;
}

}  // namespace caging::reports
