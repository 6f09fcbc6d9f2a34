#pragma once
#include <string>

#include "caging/io/claims.h"
#include "caging/io/json.h"
#include "caging/roadmaps/combined_caging.h"

namespace caging {

/// The result JSON of `caging combined`: the dispersion (formation and
/// lambda, or the pair dispersion), the lower bound, every solution set
/// (critical value, least dispersion, quality, representative, finger
/// cells), the stats, and optionally the query answer. Infinite numbers
/// (a lower bound of -inf, no cap) are written as the strings "-inf" and
/// "inf". Wall-clock seconds only when asked for (they differ run to run).
[[nodiscard]] Json combined_to_json(const CombinedResult& result, const std::string& object, bool with_timing);

/// The snapshots of a lower-bound sweep: per lower bound, its solution sets.
[[nodiscard]] Json combined_snapshots_to_json(const std::vector<CombinedSnapshot>& snapshots);

/// One query answer.
[[nodiscard]] Json combined_answer_to_json(const Placement& placement, const CombinedAnswer& answer);

/// What the independent checks are told of a combined run (claims.h): the
/// object, the dispersion (delta_p^2 of the formation, or the pair
/// dispersion for `fingers`) and the lower bound; nothing of the roadmap.
[[nodiscard]] CheckedSetting combined_checked_setting(const Object& object, const std::string& name,
                                                      const CombinedResult& result);

/// Each set's critical value as a squeeze claim (the dispersion kept in
/// [lower, critical)); capped sets too (no escape is claimed below the cap).
[[nodiscard]] std::vector<Claim> combined_claims(const CombinedResult& result);

}  // namespace caging
