#pragma once
#include <string>

#include <vector>

#include "caging/io/claims.h"
#include "caging/io/json.h"
#include "caging/roadmaps/robust_caging.h"

namespace caging {

/// The result JSON of `caging robust`: the formation and parameters, every
/// solution set (tolerance, min deformation, quality, representative,
/// finger cells), the stats, and optionally the query answer. Wall-clock
/// seconds only when asked for (they differ from run to run).
[[nodiscard]] Json robust_to_json(const RobustResult& result, const std::string& object, bool with_timing);

/// One tolerance query answer.
[[nodiscard]] Json robust_answer_to_json(const Placement& placement, const RobustAnswer& answer);

/// What the independent checks are told of a robust run (claims.h): the
/// object (P- with bounds), the formation and the norm; nothing of the roadmap.
[[nodiscard]] CheckedSetting robust_checked_setting(const Object& object, const std::string& name,
                                                    const RobustResult& result);

/// Each set's tolerance as a squeeze claim on the deformation, and the rated
/// placement's when it is caged outside every set (id -1).
[[nodiscard]] std::vector<Claim> robust_claims(const RobustResult& result, const Placement& placement,
                                               const RobustAnswer& answer);

}  // namespace caging
