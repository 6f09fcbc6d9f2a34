#pragma once
#include <string>

#include "caging/roadmaps/two_finger.h"
#include "caging/io/json.h"

namespace caging {

/// The result JSON of `caging cages` (DESIGN.md). Wall-clock seconds are
/// included only when asked for, because they would make the output differ
/// from run to run.
[[nodiscard]] Json cages_to_json(const CageResult& result, const std::string& object, bool with_timing);

/// One query answer in the schema of DESIGN.md.
[[nodiscard]] Json query_to_json(const Placement& placement, const TwoFingerCaging::QueryAnswer& answer);

}  // namespace caging
