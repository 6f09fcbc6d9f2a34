#pragma once
// JSON as every result file is written: ordered keys, two-space indentation,
// no NaN, atomic writes. (No roadmap types: the independent checks use it.)
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace caging {

using Json = nlohmann::ordered_json;

/// A placement (one point per finger) as nested arrays.
[[nodiscard]] Json placement_to_json(const std::vector<Eigen::VectorXd>& placement);

/// Serializes with two-space indentation; throws std::runtime_error if any
/// number is NaN or infinite (nlohmann would silently write null).
[[nodiscard]] std::string dump_json(const Json& json);

/// Writes to PATH.tmp then renames, so a crash never leaves a truncated file.
/// Throws InputError when the file cannot be written, Cancelled (and writes
/// nothing) when a cancellation was requested.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace caging
