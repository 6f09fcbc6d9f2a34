#pragma once
#include <string>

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

}  // namespace caging
