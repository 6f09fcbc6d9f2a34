#pragma once
// Figures of the solution sets that keep a formation (thesis Figures
// 8.5-8.7 and chapter VII): each finger's region as a loop, the set's
// representative as dots and the formation placed nearest to it as crosses.
#include <string>
#include <vector>

#include "caging/roadmaps/combined_caging.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/reports/plot_2d.h"

namespace caging::reports {

/// A robust set: the formation placed by the rigid motion of least largest
/// displacement from the representative (the thesis's crosses), each cross
/// with a circle of radius tolerance / ||(1, ..., 1)||_p: every finger may
/// drift that far on its own without breaking the cage (for p = infinity
/// exactly the tolerance, Figure 8.7).
/// "robust set ID (p = P): tolerance T, least deformation D", as figures caption it.
[[nodiscard]] std::string robust_set_caption(const RobustResult& result, const RobustSolutionSet& set);
[[nodiscard]] PlotFigure robust_set_figure(const RobustResult& result, const RobustSolutionSet& set);

/// A combined set: with a formation, the crosses are the formation fitted to
/// the representative by (r, t) = A_p^+ x (section 7.2.1: rotated, scaled
/// and moved); a pair dispersion has no crosses.
[[nodiscard]] PlotFigure combined_set_figure(const CombinedResult& result, const CombinedSolutionSet& set);

/// The formation's points placed by the rotation-and-scale r and translation
/// t that fit `x` best in least squares (A_p^+ x).
[[nodiscard]] std::vector<Vec2> fitted_formation(const std::vector<Eigen::Vector2d>& formation, const Placement& x);

}  // namespace caging::reports
