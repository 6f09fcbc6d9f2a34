#pragma once
#include <string>

#include <nlohmann/json.hpp>

#include "caging/cages.h"

namespace caging {

using Json = nlohmann::ordered_json;

/// The result JSON of `caging cages` (DESIGN.md). Wall-clock seconds are
/// included only when asked for, because they would make the output differ
/// from run to run.
[[nodiscard]] Json cages_to_json(const CageResult& result, const std::string& object, bool with_timing);

/// One query answer in the schema of DESIGN.md.
[[nodiscard]] Json query_to_json(const Placement& placement, const TwoFingerCaging::QueryAnswer& answer);

/// A placement as nested arrays.
[[nodiscard]] Json placement_to_json(const Placement& placement);

/// Serializes with two-space indentation; throws std::runtime_error if any
/// number is NaN or infinite (nlohmann would silently write null).
[[nodiscard]] std::string dump_json(const Json& json);

/// Writes to PATH.tmp then renames, so a crash never leaves a truncated file.
/// Throws InputError when the file cannot be written, Cancelled (and writes
/// nothing) when a cancellation was requested.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace caging
