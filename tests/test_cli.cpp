// The `caging` program end to end: exit codes, messages, JSON, determinism.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out;
  std::string err;
};

fs::path scratch() {
  static const fs::path dir = [] {
    auto d = fs::temp_directory_path() / ("caging_cli_test_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun run(const std::string& args) {
  static int counter = 0;
  const auto out = scratch() / ("out" + std::to_string(counter) + ".txt");
  const auto err = scratch() / ("err" + std::to_string(counter++) + ".txt");
  const std::string cmd = std::string(CAGING_BINARY) + " " + args + " >" + out.string() + " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string write(const std::string& name, const std::string& text) {
  const auto p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

// Removes the scratch directory when the suite ends.
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch(), ec);
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

const char* kCShape = R"({"dimension": 2, "polygons": [[[0,0],[4,0],[4,1],[1,1],[1,3],[4,3],[4,4],[0,4]]]})";

TEST(Cli, Version) {
  const CliRun r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("caging "), std::string::npos);
}

TEST(Cli, HelpOnEverySubcommand) {
  for (const char* sub : {"cages", "query"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("--json"), std::string::npos) << sub;
  }
}

TEST(Cli, CagesTableAndJson) {
  const auto object = write("c.json", kCShape);
  const auto json = (scratch() / "c_result.json").string();
  const CliRun r = run("cages " + object + " --json " + json);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("solution sets: 1 squeezing, 0 stretching"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["fingers"], 2);
  ASSERT_EQ(j["solution_sets"].size(), 1u);
  EXPECT_EQ(j["solution_sets"][0]["mode"], "squeeze");
  EXPECT_NEAR(j["solution_sets"][0]["critical_value"].get<double>(), std::sqrt(2.0), 1e-9);
  EXPECT_GT(j["stats"]["subproblems"].get<long>(), 0);
  // Same input, byte-identical output.
  const auto json2 = (scratch() / "c_result2.json").string();
  ASSERT_EQ(run("cages " + object + " --json " + json2).code, 0);
  EXPECT_EQ(slurp(json), slurp(json2));
}

TEST(Cli, ThreeFingersWithAConstraint) {
  const auto object = write("c3.json", kCShape);
  const auto json = (scratch() / "c3_result.json").string();
  const CliRun r = run("cages " + object + " --fingers 3 --constraint \"maxdist 1 2 1.5\" --threads 2 --json " + json);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("constraint: |x1 - x2| <= 1.5"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_EQ(j["fingers"], 3);
  EXPECT_EQ(j["dispersion"], "adj2");
  ASSERT_FALSE(j["solution_sets"].empty());
  for (const auto& s : j["solution_sets"]) {
    ASSERT_EQ(s["representative"].size(), 3u);
    const double dx = s["representative"][0][0].get<double>() - s["representative"][1][0].get<double>();
    const double dy = s["representative"][0][1].get<double>() - s["representative"][1][1].get<double>();
    EXPECT_LE(std::hypot(dx, dy), 1.5 + 1e-7);
  }
  // One thread or two: the same bytes.
  const auto json1 = (scratch() / "c3_result1.json").string();
  ASSERT_EQ(run("cages " + object + " --fingers 3 --constraint \"maxdist 1 2 1.5\" --threads 1 --json " + json1).code, 0);
  EXPECT_EQ(slurp(json), slurp(json1));
}

// The decomposition choice changes the cells, not the cages.
TEST(Cli, DecompositionChoiceKeepsTheCages) {
  const auto object = std::string(CAGING_SOURCE_DIR) + "/scenes/objects/convex_polygon.json";
  std::vector<nlohmann::json> results;
  for (const char* d : {"auto", "cover", "merged", "triangulation"}) {
    const auto json = (scratch() / (std::string("convex_") + d + ".json")).string();
    const CliRun r = run("cages " + object + " --fingers 3 --decomposition " + std::string(d) + " --json " + json);
    ASSERT_EQ(r.code, 0) << r.err;
    results.push_back(nlohmann::json::parse(slurp(json)));
  }
  EXPECT_EQ(results[0], results[2]);  // auto: a convex polygon's cover has no fewer cells than the merged partition
  EXPECT_EQ(results[1]["stats"]["workspace_cells"], 6);
  for (const auto& j : results) {
    ASSERT_EQ(j["solution_sets"].size(), results[0]["solution_sets"].size());
    for (std::size_t k = 0; k < j["solution_sets"].size(); ++k)
      EXPECT_NEAR(j["solution_sets"][k]["critical_value"].get<double>(),
                  results[0]["solution_sets"][k]["critical_value"].get<double>(), 1e-7);
  }
}

TEST(Cli, ModeSelection) {
  const auto object = write("c_mode.json", kCShape);
  const CliRun r = run("cages " + object + " --mode stretch");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("solution sets: 0 squeezing, 0 stretching"), std::string::npos) << r.out;
  const CliRun bad = run("cages " + object + " --mode sideways");
  EXPECT_EQ(bad.code, 2);
}

TEST(Cli, DefaultObjectRuns) {
  const CliRun r = run("cages");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("embedded:"), std::string::npos);
  EXPECT_NE(r.out.find("squeezing"), std::string::npos);
}

TEST(Cli, QueryOne) {
  const auto object = write("c_query.json", kCShape);
  const auto json = (scratch() / "q.json").string();
  const CliRun r = run("query " + object + " --placement 1.1,2,-0.1,2 --json " + json);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("squeeze: caged"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(slurp(json));
  EXPECT_TRUE(j["squeeze"]["caged"].get<bool>());
  EXPECT_NEAR(j["squeeze"]["critical_value"].get<double>(), std::sqrt(2.0), 1e-9);
  EXPECT_EQ(j["squeeze"]["solution_set"], 0);
  EXPECT_FALSE(j["stretch"]["caged"].get<bool>());
  EXPECT_TRUE(j["stretch"]["critical_value"].is_null());
}

TEST(Cli, QueryMany) {
  const auto object = write("c_many.json", kCShape);
  const auto placements = write("p.json", "[[[1.1,2],[-0.1,2]], [[-1,2],[-2,2]], [[1.2,1.5],[-0.2,1.5]]]");
  const auto json = (scratch() / "qm.json").string();
  const CliRun r = run("query " + object + " --placements " + placements + " --json " + json);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(j.size(), 3u);
  EXPECT_TRUE(j[0]["squeeze"]["caged"].get<bool>());
  EXPECT_FALSE(j[1]["squeeze"]["caged"].get<bool>());
  EXPECT_TRUE(j[2]["squeeze"]["caged"].get<bool>());
}

TEST(Cli, BadInputExitsTwoWithOneLine) {
  const auto object = write("c_bad.json", kCShape);
  struct Case {
    std::string args;
    std::string message;
  };
  std::vector<Case> cases{
      {"query " + object + " --placement 0.5,2,-0.1,2", "finger 1 is inside the object"},
      {"query " + object + " --placement 1,2,3", "3 numbers given, expected 4"},
      {"query " + object + " --placement 1,2,x,3", "value 3 ('x') is not a number"},
      {"query " + object, "give --placement or --placements"},
      {"cages " + (scratch() / "missing.json").string(), "missing.json"},
      {"cages " + object + " --fingers 9", "expected 2 to 8 fingers"},
      {"cages " + object + " --fingers 3 --dispersion nonsense", "nonsense"},
      {"cages " + object + " --fingers 3 --constraint \"maxdist 1 4 1.0\"", "finger '4'"},
      {"cages " + object + " --fingers 3 --mode stretch", "stretching"},
      {"cages " + object + " --box 1", "--box"},
      {"cages " + object + " --no-such-option", "no-such-option"},
      {"cages " + std::string(CAGING_SOURCE_DIR) + "/scenes/objects/crate.off --fingers 3 --decomposition cover",
       "only when it is one convex component"},
      {"cages " + object + " --decomposition cover", "only for n-finger squeezing"},
      {"cages " + object + " --fingers 3 --triangulation --decomposition merged", "conflicts"},
      {"cages " + object + " --fingers 3 --decomposition voronoi", "voronoi"},
  };
  // A FIFO would block a naive reader: it must be refused, not read.
  const auto fifo = (scratch() / "placements.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  cases.push_back({"query " + object + " --placements " + fifo, "is not a regular file"});
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << "\n" << r.err;
  }
}

}  // namespace
