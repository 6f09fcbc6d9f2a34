#pragma once
// What the golden suites of robust and combined caging share: regenerating
// or loading the stored file, and test names from file names.
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "caging/io/json.h"

namespace caging::test {

/// With CAGING_REGENERATE_GOLDEN set: writes `now` to `path` and returns
/// nothing (the caller skips). Otherwise the stored JSON; nothing, with a
/// test failure, when the file is missing.
inline std::optional<nlohmann::json> golden_or_regenerate(const std::string& path, const Json& now) {
  if (std::getenv("CAGING_REGENERATE_GOLDEN") != nullptr) {
    std::ofstream(path) << dump_json(now) << "\n";
    return std::nullopt;
  }
  std::ifstream in(path);
  if (!in) {
    ADD_FAILURE() << "missing " << path << " (CAGING_REGENERATE_GOLDEN=1 writes it)";
    return std::nullopt;
  }
  return nlohmann::json::parse(in);
}

/// A test name from a golden file name: "maze.2f-p1-m8.json" -> "maze_2f_p1_m8".
inline std::string golden_test_name(const std::string& file) {
  std::string name = file.substr(0, file.size() - 5);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

}  // namespace caging::test
