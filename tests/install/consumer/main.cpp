// Uses the installed caging libraries: the two-finger cages of a polygon file
// (caging::core), then, for each other library installed, one call that needs
// its dependencies at link time: a short OMPL escape search (caging::planners),
// one MuJoCo and one Bullet trial (caging::validation), a Cairo plot encoded by
// libpng and an OSMesa rendering (caging::reports).
// Prints "solution_sets N" (run_install_test.cmake checks it).
#include <cstdio>
#include <exception>

#include "caging/roadmaps/two_finger.h"
#include "caging/geometry/loaders.h"
#ifdef CONSUMER_HAVE_PLANNERS
#include "caging/planners/escape.h"
#endif
#ifdef CONSUMER_HAVE_VALIDATION
#include "caging/validation/validation.h"
#endif
#ifdef CONSUMER_HAVE_REPORTS
#include "caging/reports/image.h"
#include "caging/reports/offscreen_renderer.h"
#include "caging/reports/plot_2d.h"
#endif

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer OBJECT\n");
    return 2;
  }
  try {
    const caging::Object object = caging::load_object(argv[1]);
    const caging::TwoFingerCaging cages(object);
    const caging::CageResult& result = cages.result();
    int squeeze = 0;
    for (const caging::SolutionSet& set : result.solution_sets) squeeze += set.mode == caging::CageMode::kSqueeze;
    std::printf("solution_sets %zu\n", result.solution_sets.size());
    std::printf("squeeze %d stretch %d\n", squeeze, static_cast<int>(result.solution_sets.size()) - squeeze);
    if (squeeze == 0) return 0;
    const caging::SolutionSet& set = result.solution_sets.front();
    (void)set;  // used by the optional libraries below
#ifdef CONSUMER_HAVE_PLANNERS
    {
      const caging::planners::EscapeProblem problem(object, 2, caging::planners::distance_dispersion(),
                                                    caging::planners::LevelMode::kSqueeze);
      caging::planners::EscapeOptions options;
      options.time_limit = 2.0;
      options.max_iterations = 20000;
      const caging::planners::EscapeResult escape =
          caging::planners::find_escape(problem, set.representative, 1.5 * set.critical_value, options);
      std::printf("planners: escape search at 1.5 x the critical value of set %d: %s\n", set.id,
                  caging::planners::to_string(escape.status));
    }
#endif
#ifdef CONSUMER_HAVE_VALIDATION
    namespace val = caging::validation;
    val::CageSpec spec;
    spec.mode = val::Mode::kSqueeze;
    spec.critical_value = set.critical_value;
    spec.placement = set.representative;
    val::ProtocolOptions protocol;
    protocol.trials = 1;
    protocol.seconds = 0.2;
    const val::Validation validation(object, spec, protocol);
    for (const val::Engine engine : {val::Engine::kMuJoCo, val::Engine::kBullet}) {
      const val::TrialResult trial = validation.run_trial(engine, 0);
      std::printf("validation: %s trial, %ld steps\n", val::to_string(engine), trial.steps);
    }
#endif
#ifdef CONSUMER_HAVE_REPORTS
    {
      caging::reports::PlotFigure figure;
      figure.caption = "set 0";
      figure.placements.push_back({set.representative, "0"});
      const caging::reports::Image plot =
          caging::reports::plot_figure(object, figure, caging::reports::fit_view(object, {}, 64, 48));
      caging::reports::OffscreenRenderer renderer(validation.mjcf(), 32, 24);
      const caging::reports::Image snapshot = renderer.render({});
      std::printf("reports: plot %zu PNG bytes, snapshot %d colours\n", caging::reports::encode_png(plot).size(),
                  snapshot.distinct_colours());
    }
#endif
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
  return 0;
}
