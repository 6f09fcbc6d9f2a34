#pragma once
// The checker's runs as the user asks for them: `check` (one escape search
// from a placement below or above a level) and `crosscheck` (every claimed
// cage tested for consistency and tightness), with their JSON. The CLI and
// the Python module call these. Independence: they take the setting (object,
// dispersion, constraints) and the claims (claims.h), never the roadmap.
#include <cstdint>
#include <string>

#include "caging/io/claims.h"
#include "caging/io/json.h"
#include "caging/support/line_sink.h"
#include "caging/planners/escape.h"

namespace caging::planners {

struct CheckRequest {
  std::string mode = "squeeze";  ///< squeeze: the dispersion stays below the level; stretch: above
  std::string planner = "RRTConnect";
  double time = 5.0;  ///< planning budget in seconds
  std::uint32_t seed = 1;
  std::uint64_t iterations = 0;  ///< also stop after this many iterations (0: time only)
  double box = 4.0;              ///< box half-width in object radii
  std::string label;             ///< the object as the verdict line names it (empty: the setting's path)
};

struct CheckReport {
  EscapeResult result;
  Json json;  ///< what `caging check --json` writes
};

/// One escape search from `placement` (setting.fingers fingers) at `level`
/// with the distance dispersion. Prints the verdict lines to `print`.
/// Throws InputError for bad input (another dispersion, bad budgets).
[[nodiscard]] CheckReport run_check(const CheckedSetting& setting, const std::vector<Eigen::VectorXd>& placement,
                                    double level, const CheckRequest& request, const LineSink& print = {});

struct CrossCheckRequest {
  double eps = 0.02;  ///< consistency at c(1-eps), tightness at c(1+eps) (squeeze)
  double time = 0.5;  ///< per planner run (measured: 96% of the canonical cages tight)
  /// Also stop each run after this many iterations (0: time only): with a
  /// time far above what they take, verdicts that do not depend on the load.
  std::uint64_t iterations = 0;
  std::uint32_t seed = 1;
  int perturbed = 2;       ///< perturbed placements of each set besides the representative
  int tightness_runs = 3;  ///< tightness attempts before a cage counts as not tight
  std::string planner = "RRTConnect";
  double box = 4.0;  ///< box half-width in object radii (the roadmap's)
};

struct CrossCheckReport {
  std::vector<CageCheck> checks;  ///< one per checked set (unbounded sets are skipped)
  int consistency_failures = 0;   ///< escapes below a claimed critical value: a bug in the library
  int tight = 0;                  ///< cages shown tight
  Json json;                      ///< what `caging crosscheck --json` writes
};

/// Throws InputError naming the option when a request is out of range.
void validate_request(const CrossCheckRequest& request);

/// Checks every claim (the solution sets of a run in `setting`) with the
/// independent OMPL checker; prints a table row per claim and a summary line.
[[nodiscard]] CrossCheckReport crosscheck_cages(const CheckedSetting& setting, const std::vector<Claim>& claims,
                                                const CrossCheckRequest& request, const LineSink& print = {});

}  // namespace caging::planners
