#pragma once
// The report of the whole pipeline for a list of objects: cages (computed by
// the caller), the OMPL cross-check, the physics validation, figures and
// snapshots; written as DIR/index.html, DIR/report.json and PNGs beside them.
#include <cstdint>
#include <string>
#include <vector>

#include "caging/roadmaps/two_finger.h"
#include "caging/io/result_json.h"
#include "caging/io/scene.h"
#include "caging/reports/progress.h"

namespace caging::reports {

/// Budgets and picture sizes. The defaults keep the canonical report to a
/// few minutes on a 2-core machine; the report states every limit.
struct ReportOptions {
  int checked_sets = 2;               ///< cross-check and physics for the first N sets of each mode (by quality)
  int figure_sets = 12;               ///< per-set figures for the first N sets of the object (and every checked set)
  // OMPL cross-check (planners::crosscheck_cage)
  bool crosscheck = true;
  double crosscheck_eps = 0.02;
  double crosscheck_time = 10.0;      ///< seconds per planner run: a cap far above what the iterations take, so they bind
  std::uint64_t crosscheck_iterations = 20000;  ///< per run: reproducible verdicts
  int crosscheck_perturbed = 1;
  std::uint32_t seed = 1;
  // Physics (validation::Validation)
  bool physics = true;
  bool mujoco = true;
  bool bullet = true;
  int trials = 3;                     ///< per engine, within tolerance and in the exceeded control
  double seconds = 2.0;               ///< simulated seconds per trial
  double margin = 0.05;
  double exceed_factor = 1.75;
  // Pictures
  int width = 640;                    ///< figures
  int height = 480;
  int snapshot_width = 480;           ///< physics snapshots
  int snapshot_height = 360;
  int frames = 0;                     ///< a frame sequence of the escape (0: none)
  bool timing = false;                ///< put wall-clock seconds into report.json (always in the HTML)
};

/// One object's part of the report: `data` (deterministic, goes to
/// report.json) and `timings` (seconds, wall clock).
struct ObjectReport {
  Json data;
  Json timings;
};

/// Runs cross-check, physics and pictures for one object whose cages the
/// caller computed with `cage_options`, writing the PNGs into `dir` with
/// names starting with `name`. `cage_seconds` is the caller's timing.
[[nodiscard]] ObjectReport build_object_report(const Scene& scene, const CageResult& cages,
                                               const CageOptions& cage_options, double cage_seconds,
                                               const std::string& name, const std::string& dir,
                                               const ReportOptions& options, Progress& progress, int progress_index);

/// report.json: settings, every object's data, and (with options.timing) the timings.
[[nodiscard]] Json report_json(const std::vector<ObjectReport>& objects, const ReportOptions& options,
                               double total_seconds);

/// The HTML page (self-contained, images as relative links to files in its directory).
[[nodiscard]] std::string report_html(const std::vector<ObjectReport>& objects, const ReportOptions& options,
                                      double total_seconds);

/// A file-name-safe, unique name for an object (its file stem; _2, _3 ... when taken).
[[nodiscard]] std::string object_name(const std::string& path, std::vector<std::string>& taken);

/// Every relative image path index.html references (src and href of .png).
[[nodiscard]] std::vector<std::string> referenced_files(const std::string& html);

}  // namespace caging::reports
