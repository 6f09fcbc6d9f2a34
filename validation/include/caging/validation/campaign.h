#pragma once
// The physics runs as the user asks for them: `validate` (every claimed cage,
// within tolerance and the exceeded control, on both engines) and `simulate`
// (one placement or one cage), with their JSON and table lines. The CLI and
// the Python module call these. Independence: they take the setting (object,
// dispersion, constraints) and the claims (claims.h: placement, mode,
// critical value), never the roadmap that made them.
#include <cstdint>
#include <string>
#include <vector>

#include "caging/geometry/holes.h"
#include "caging/io/claims.h"
#include "caging/io/json.h"
#include "caging/support/line_sink.h"
#include "caging/validation/validation.h"

namespace caging::validation {

/// The protocol settings both runs take (validation/README.md).
struct PhysicsRequest {
  std::string engine = "both";  ///< mujoco, bullet or both
  int trials = 200;             ///< per cage, engine and experiment
  double seconds = 2.0;         ///< simulated seconds per trial
  double margin = 0.05;         ///< squeeze below c(1-m), stretch above c(1+m)
  std::uint64_t seed = 1;       ///< trial i uses a seed derived from it and i
  double exceed_factor = 1.75;  ///< control: squeeze opens to c x F, stretch closes to c / F
  double finger_radius = 0.0;   ///< sphere finger radius (0: automatic, reported)
  double timestep = 0.001;      ///< seconds
};

/// Throws InputError for a scene physics cannot model (ghost fingers).
void check_physics_scene(const CheckedSetting& setting, const char* command);

/// The MuJoCo scene (MJCF) of a claim's trial within tolerance.
[[nodiscard]] std::string claim_mjcf(const CheckedSetting& setting, const Claim& claim, const PhysicsRequest& request);

struct ValidateRequest {
  PhysicsRequest physics;
  bool control = true;             ///< also the exceeded control
  std::size_t sets = 0;            ///< how many sets the run has, for the header (0: as many as claims)
  std::vector<std::string> notes;  ///< the run's notes, printed after the formation (n fingers)
  /// The run's hole cages (2D objects with holes): validated after the
  /// claims by the hole-cage protocol (hole_cage.h), a row per hole and
  /// engine (cage "hN", mode "hole", critical value inf), in the JSON under
  /// "hole_cages", and counted in the summary like the other cages.
  std::vector<HoleCage> hole_cages;
};

struct ValidateSummary {
  int cages_run = 0;
  int untestable = 0;
  int escapes_within_tolerance = 0;  ///< must be 0
  int control_cages = 0;
  int control_cages_escaping = 0;
  int invalid_trials = 0;
  int verdicts_differ_within = 0;
  int verdicts_differ_exceeded = 0;
};

struct ValidateReport {
  ValidateSummary summary;
  Json json;  ///< what `caging validate --json` writes
};

/// The protocol on every claim (a table row per cage and engine, a summary
/// line). A claim no real finger fits is reported untestable, not an error.
[[nodiscard]] ValidateReport validate_claims(const CheckedSetting& setting, const std::vector<Claim>& claims,
                                             const ValidateRequest& request, const LineSink& print = {});

/// `caging robust|combined --validate` (and the Python validate=): validate_claims
/// on the solution sets' claims of a kept formation's setting (a queried
/// placement's claim, id -1, is left out), with the exceeded control.
/// Throws InputError for a scene physics cannot model.
[[nodiscard]] ValidateReport validate_solution_sets(const CheckedSetting& setting, std::vector<Claim> claims,
                                                    ValidateRequest request, const LineSink& print = {});

struct SimulateRequest {
  PhysicsRequest physics;
  bool within = true;     ///< the trials within tolerance
  bool exceeded = false;  ///< the exceeded control
  /// One target asked for by the user (--placement or --cage): what cannot be
  /// validated is then bad input, and the JSON has DESIGN.md's one-run shape.
  bool single = false;
  bool one_run_json = false;  ///< DESIGN.md's one-run JSON (a single claim, one experiment)
  std::string save_mjcf;      ///< write each target's MJCF here (per cage: FILE_cageID.xml)
};

struct SimulateReport {
  Json json;  ///< what `caging simulate --json` writes
};

/// Physics trials of each claim; the table rows go to `print` after the runs.
[[nodiscard]] SimulateReport simulate_claims(const CheckedSetting& setting, const std::vector<Claim>& claims,
                                             const SimulateRequest& request, const LineSink& print = {});

}  // namespace caging::validation
