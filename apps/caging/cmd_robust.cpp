// `caging robust`: robust caging (thesis chapter VIII) of a 2D object by a
// formation: every solution set, and the tolerance of one grasp.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>

#include "caging/geometry/loaders.h"
#include "caging/io/placements.h"
#include "caging/io/robust_json.h"
#include "caging/roadmaps/robust_caging.h"
#include "caging/support/error.h"
#include "cli_common.h"
#include "commands.h"

namespace caging::cli {
namespace {

std::string format_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void print_result(const RobustResult& r) {
  std::cout << "robust caging, p = " << to_string(r.norm) << ", m = " << r.m << ", M = " << r.M << ": "
            << r.solution_sets.size() << " solution set(s) (" << r.stats.configuration_cells
            << " configuration cells, " << r.stats.lower_subproblems + r.stats.upper_subproblems << " subproblems)\n";
  for (const auto& s : r.solution_sets) {
    std::cout << "  set " << s.id << ": tolerance " << format_number(s.tolerance) << ", min deformation "
              << format_number(s.min_deformation) << ", quality " << format_number(s.quality) << ", at";
    for (const auto& p : s.representative) std::cout << " (" << format_number(p(0)) << ", " << format_number(p(1)) << ")";
    std::cout << "\n";
  }
}

}  // namespace

Command add_robust_command(CLI::App& root) {
  auto* app = root.add_subcommand("robust", "robust caging (2D): every cage of a formation, and a grasp's tolerance");
  struct State {
    std::string object;
    std::string inner, outer;
    std::string formation;
    std::string p = "2";
    int m = 16;
    int M = 64;
    int threads = 1;
    std::string placement;
    std::string json;
  };
  auto state = std::make_shared<State>();
  auto* object = app->add_option("OBJECT", state->object, "the object: a 2D polygon file");
  auto* inner = app->add_option("--inner", state->inner, "shape bounds (section 8.6.1): the inner bound P- (with --outer)");
  auto* outer = app->add_option("--outer", state->outer, "shape bounds: the outer bound P+ (with --inner)");
  inner->needs(outer);
  outer->needs(inner);
  inner->excludes(object);
  outer->excludes(object);
  app->add_option("--formation", state->formation, "the formation to keep: x1,y1,x2,y2,... (object frame)")->required();
  app->add_option("--p", state->p, "the norm of the fingers' displacements: 1, 2 or inf")->capture_default_str();
  app->add_option("--m", state->m, "convex pieces covering the unit circle (lower bound), >= 3")->capture_default_str();
  app->add_option("--M", state->M, "rotations of the upper bound, >= 3")->capture_default_str();
  app->add_option("--threads", state->threads, "threads for the node subproblems (same result)")->capture_default_str();
  app->add_option("--placement", state->placement, "the grasp to rate: x1,y1,x2,y2,... (default: the formation as placed)");
  app->add_option("--json", state->json, "write the result JSON here");
  return {app, [state]() {
            RobustOptions options;
            options.formation.points = parse_formation_points(state->formation, "--formation");
            options.norm = parse_deformation_norm(state->p);
            options.m = state->m;
            options.M = state->M;
            options.threads = state->threads;
            const int n = options.formation.size();
            Placement placement;
            if (state->placement.empty())
              for (const auto& p : options.formation.points) placement.push_back(Eigen::VectorXd(p));
            else
              placement = parse_placement(state->placement, 2, n);
            if (state->object.empty() && state->inner.empty()) throw InputError("robust: give OBJECT or --inner and --outer");
            std::optional<ShapeBounds> bounds;
            Object object;
            if (state->inner.empty()) {
              object = load_object(state->object);
            } else {
              bounds = load_shape_bounds(state->inner, state->outer);
              object = bounds->inner;
            }
            const std::string name = bounds ? state->inner : state->object;
            if (object.dimension != 2) throw InputError(name + ": robust caging is 2D only");
            // Before the roadmap: a grasp with a finger inside the object (P-) is bad input.
            std::vector<Eigen::Vector2d> points;
            for (const auto& p : placement) points.emplace_back(p(0), p(1));
            check_fingers_outside(object, points, state->placement.empty() ? "--formation" : "--placement");
            const RobustCaging robust = bounds ? RobustCaging(*bounds, options) : RobustCaging(object, options);
            const RobustAnswer answer = robust.query(placement);
            print_result(robust.result());
            std::cout << "placement: deformation " << format_number(answer.deformation) << ", tolerance "
                      << format_number(answer.tolerance) << (answer.capped ? " (the cap: no escape below it)" : "")
                      << (answer.caged ? ", caged" : ", not caged");
            if (answer.solution_set) std::cout << " (set " << *answer.solution_set << ")";
            std::cout << "\n";
            if (answer.fingers_in_outer) std::cout << "  (a finger is inside the outer bound: not claimed caged)\n";
            Json j = robust_to_json(robust.result(), bounds ? state->inner + " / " + state->outer : state->object,
                                    /*with_timing=*/false);
            j["query"] = robust_answer_to_json(placement, answer);
            write_json_if_asked(state->json, j);
            return 0;
          }};
}

}  // namespace caging::cli
