#pragma once
// Shared by the suites that write scratch files or run the `caging` program:
// one scratch directory per test process (removed when the suite ends) and a
// runner that captures the exit code, stdout and stderr.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace caging::test {

namespace fs = std::filesystem;

inline fs::path scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("caging_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch(), ec);
  }
};
inline const auto* const kScratchCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Writes `text` to the scratch file `name`; returns its path.
inline std::string write(const std::string& name, const std::string& text) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

/// Runs `caging ARGS` through the shell (ARGS may quote), capturing both streams.
/// `environment`: VAR=VALUE words put before the command (by default none
/// but CAGING_PROGRESS=0, so a developer's exported CAGING_PROGRESS=1 does
/// not add lines to stderr).
inline CliRun run(const std::string& args, const std::string& environment = "CAGING_PROGRESS=0") {
  static int counter = 0;
  const auto out = scratch() / ("out" + std::to_string(counter) + ".txt");
  const auto err = scratch() / ("err" + std::to_string(counter++) + ".txt");
  const std::string cmd =
      environment + " " + std::string(CAGING_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

/// A run with `--json FILE` (FILE in the scratch directory) and the JSON it
/// wrote (null when it failed).
struct JsonRun : CliRun {
  std::string json_path;
  nlohmann::json json;
};

/// Runs `caging ARGS --json scratch()/FILE`.
inline JsonRun run_json(const std::string& args, const std::string& file) {
  JsonRun r;
  r.json_path = (scratch() / file).string();
  static_cast<CliRun&>(r) = run(args + " --json " + r.json_path);
  if (r.code == 0) r.json = nlohmann::json::parse(slurp(r.json_path));
  return r;
}

/// The user's error: exit code 2 and exactly one line on stderr holding every part.
inline void expect_refused_with(const CliRun& r, const std::vector<std::string>& parts, const std::string& what) {
  EXPECT_EQ(r.code, 2) << what << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << what << "\n" << r.err;
  for (const auto& part : parts) EXPECT_NE(r.err.find(part), std::string::npos) << what << "\n" << r.err;
}

}  // namespace caging::test
