#pragma once
// The kept-formation part of one 2D object's report: the robust cages of a
// formation (chapter VIII) and, when asked, its combined squeezing-stretching
// cages (chapter VII), each set with its figure and the OMPL cross-check.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "caging/io/scene.h"
#include "caging/solvers/deformation.h"
#include "caging/reports/progress.h"
#include "caging/reports/report.h"

namespace caging::reports {

/// What `caging report --formation` asks for.
struct FormationRequest {
  std::vector<Eigen::Vector2d> formation;  ///< object frame; empty (and formation_3d): no kept-formation part
  /// The same numbers read as 3D fingers (when they are a multiple of 3):
  /// the robust part of a 3D object, turning about `axis` (section 8.7).
  std::vector<Eigen::Vector3d> formation_3d;
  std::string axis = "z";  ///< "x", "y", "z" or "ax,ay,az" (parse_axis)
  DeformationNorm norm = DeformationNorm::kTwo;  // as `caging robust`
  int m = 16;
  int M = 64;
  bool combined = false;  ///< also combined caging with delta_p^2 of the formation
  double lambda = 0.5;
  double lower = 0.0;     ///< combined: the lower bound (-inf: none)
  /// The cross-check's margin for robust tolerances: they are lower bounds a
  /// few percent below the truth at m = 16, so tightness needs room.
  double robust_eps = 0.1;
};

/// Throws InputError naming the option for a bad request (the formation's
/// size, p, m, M, lambda), before any work.
void validate_formation_request(const FormationRequest& request);

/// Runs the robust (and combined) caging of `request.formation` about
/// `scene`'s object and adds "robust" (and "combined") to `report.data`:
/// parameters, stats, every set (tolerance or interval, quality,
/// representative), the cross-check of the first options.checked_sets sets
/// and a figure of the first options.figure_sets and every checked set,
/// written into `dir` as NAME_robust_setK.png / NAME_combined_setK.png and
/// listed in report.data["figures"]. A 3D object: the robust part of
/// `request.formation_3d` (its sets, cross-check and physics; no figures, no
/// combined part: a note says so), or a note when there is none.
void add_formation_report(ObjectReport& report, const Scene& scene, const FormationRequest& request,
                          const std::string& name, const std::string& dir, const ReportOptions& options,
                          Progress& progress, int progress_index);

}  // namespace caging::reports
