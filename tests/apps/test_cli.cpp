// The `caging` program end to end: exit codes, messages, JSON, determinism.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <chrono>
#include <csignal>
#include <thread>

#include <fcntl.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace {

namespace fs = std::filesystem;

using caging::test::canonical_path;
using caging::test::CliRun;
using caging::test::expect_refused_with;
using caging::test::JsonRun;
using caging::test::run;
using caging::test::run_json;
using caging::test::scratch;
using caging::test::slurp;
using caging::test::write;

// Whether the program was built with a subcommand (planners/, validation/
// and reports/ are optional). `caging NAME --help` cannot tell: without NAME
// the top level takes --help and exits 0.
bool has_subcommand(const std::string& name) {
  const std::string help = run("--help").out;
  return help.find("\n  " + name + " ") != std::string::npos;
}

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
  const JsonRun r = run_json("cages " + object, "c_result.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("solution sets: 1 squeezing, 0 stretching"), std::string::npos) << r.out;
  const auto& j = r.json;
  EXPECT_EQ(j["dimension"], 2);
  EXPECT_EQ(j["fingers"], 2);
  ASSERT_EQ(j["solution_sets"].size(), 1u);
  EXPECT_EQ(j["solution_sets"][0]["mode"], "squeeze");
  EXPECT_NEAR(j["solution_sets"][0]["critical_value"].get<double>(), std::sqrt(2.0), 1e-9);
  EXPECT_GT(j["stats"]["subproblems"].get<long>(), 0);
  // Same input, byte-identical output.
  const JsonRun again = run_json("cages " + object, "c_result2.json");
  ASSERT_EQ(again.code, 0);
  EXPECT_EQ(slurp(r.json_path), slurp(again.json_path));
}

TEST(Cli, ValidateEveryCageTable) {
  // `caging validate`: the phone's 4 cages, 1 trial each on Bullet, within
  // tolerance and exceeded; sets 1 and 2 (quality 0.12 % of c) are reported
  // untestable, never skipped silently.
  if (!has_subcommand("validate")) GTEST_SKIP() << "validate is not built";
  const std::string phone = canonical_path("phone.json");
  const JsonRun r = run_json("validate " + phone + " --trials 1 --engine bullet", "validate_phone.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("esc_tol"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1     squeeze    1.83576 untestable: untestable with a real finger: quality 0.00218023"),
            std::string::npos)
      << r.out;
  const auto& j = r.json;
  ASSERT_EQ(j["cages"].size(), 4u);
  EXPECT_EQ(j["summary"]["cages_run"], 2);
  EXPECT_EQ(j["summary"]["untestable"], 2);
  EXPECT_EQ(j["summary"]["escapes_within_tolerance"], 0);
  EXPECT_EQ(j["cages"][0]["within"]["engines"]["bullet"]["trials"], 1);
  EXPECT_EQ(j["cages"][0]["exceeded"]["engines"]["bullet"]["trials"], 1);
  EXPECT_TRUE(j["cages"][1].contains("untestable"));
  // Each cage says its quality (regression: lost when validate moved into the library).
  EXPECT_NEAR(j["cages"][1]["quality"].get<double>(), 0.00218023, 1e-8);
  EXPECT_NE(r.out.find(phone + ": 4 cages; seed 1"), std::string::npos) << r.out;
  // A missing set is bad input.
  expect_refused_with(run("validate " + phone + " --cage 9 --trials 1"), {"--cage: no solution set 9 (4 sets)"},
                      "validate --cage 9");
}

TEST(Cli, ControlFallsBackOnOmplEscapePaths) {
  // Snake set 0 pinches the 0.6-wide band; the escape slides the pinch along
  // the whole band to the tail. The validation's own RRT never gets there
  // (6 searches of 60000 iterations; 300000 did not either), so the control
  // shook at random and never escaped. It now follows the OMPL checker's
  // point-finger paths, pushed out to the sphere fingers' clearance.
  if (!has_subcommand("simulate")) GTEST_SKIP() << "simulate is not built";
  if (!has_subcommand("check")) GTEST_SKIP() << "the OMPL checker is not built";
  const JsonRun r = run_json("simulate " + canonical_path("snake.json") + " --cage 0 --exceed --trials 2 --engine bullet",
                             "snake0_control.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto& j = r.json;
  EXPECT_EQ(j["ompl_control_paths"], 3) << j.dump();
  EXPECT_EQ(j["control_paths_found"], 2) << j.dump();
  EXPECT_EQ(j["invalid"], 0) << j.dump();
  EXPECT_GE(j["escapes"].get<int>(), 1) << j.dump();
}

TEST(Cli, ThreeFingersWithAConstraint) {
  const auto object = write("c3.json", kCShape);
  const std::string args = "cages " + object + " --fingers 3 --constraint \"maxdist 1 2 1.5\"";
  const JsonRun r = run_json(args + " --threads 2", "c3_result.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("constraint: |x1 - x2| <= 1.5"), std::string::npos) << r.out;
  const auto& j = r.json;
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
  const JsonRun one = run_json(args + " --threads 1", "c3_result1.json");
  ASSERT_EQ(one.code, 0);
  EXPECT_EQ(slurp(r.json_path), slurp(one.json_path));
}

// The decomposition choice changes the cells, not the cages.
TEST(Cli, DecompositionChoiceKeepsTheCages) {
  const auto object = canonical_path("convex_polygon.json");
  std::vector<nlohmann::json> results;
  for (const std::string d : {"auto", "cover", "merged", "triangulation"}) {
    const JsonRun r = run_json("cages " + object + " --fingers 3 --decomposition " + d, "convex_" + d + ".json");
    ASSERT_EQ(r.code, 0) << r.err;
    results.push_back(r.json);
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
  expect_refused_with(run("cages " + object + " --mode sideways"), {"sideways"}, "--mode sideways");
}

TEST(Cli, DefaultObjectRuns) {
  const CliRun r = run("cages");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("embedded:"), std::string::npos);
  EXPECT_NE(r.out.find("squeezing"), std::string::npos);
}

TEST(Cli, QueryOne) {
  const auto object = write("c_query.json", kCShape);
  const JsonRun r = run_json("query " + object + " --placement 1.1,2,-0.1,2", "q.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("squeeze: caged"), std::string::npos) << r.out;
  const auto& j = r.json;
  EXPECT_TRUE(j["squeeze"]["caged"].get<bool>());
  EXPECT_NEAR(j["squeeze"]["critical_value"].get<double>(), std::sqrt(2.0), 1e-9);
  EXPECT_EQ(j["squeeze"]["solution_set"], 0);
  EXPECT_FALSE(j["stretch"]["caged"].get<bool>());
  EXPECT_TRUE(j["stretch"]["critical_value"].is_null());
}

TEST(Cli, QueryMany) {
  const auto object = write("c_many.json", kCShape);
  const auto placements = write("p.json", "[[[1.1,2],[-0.1,2]], [[-1,2],[-2,2]], [[1.2,1.5],[-0.2,1.5]]]");
  const JsonRun r = run_json("query " + object + " --placements " + placements, "qm.json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto& j = r.json;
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
      {"cages " + canonical_path("crate.off") + " --fingers 3 --decomposition cover",
       "only when it is one convex component"},
      {"cages " + object + " --decomposition cover", "only for n-finger squeezing"},
      {"cages " + object + " --fingers 3 --triangulation --decomposition merged", "conflicts"},
      {"cages " + object + " --fingers 3 --decomposition voronoi", "voronoi"},
  };
  // A FIFO would block a naive reader: it must be refused, not read.
  const auto fifo = (scratch() / "placements.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  cases.push_back({"query " + object + " --placements " + fifo, "is not a regular file"});
  for (const auto& c : cases) expect_refused_with(run(c.args), {c.message}, c.args);
}

TEST(Cli, DuplicateSceneKeysAreRejected) {
  write("dup_object.json", kCShape);
  struct Case {
    std::string text;
    std::string message;
  };
  const std::vector<Case> cases{
      {"{\"object\": \"dup_object.json\", \"fingers\": 3, \"fingers\": 2}",
       "duplicate key \"fingers\" (line 1, column 45)"},
      {"{\n  \"object\": \"dup_object.json\",\n  \"fingers\": 3,\n  \"dispersion\": {\"name\": \"adj2\", \"name\": \"maxpair\"}\n}",
       "duplicate key \"name\" (line 4, column 34)"},
      {"{\"object\": \"dup_object.json\", \"object\": \"dup_object.json\"}", "duplicate key \"object\" (line 1, column 31)"},
  };
  for (std::size_t k = 0; k < cases.size(); ++k) {
    const auto scene = write("dup_scene" + std::to_string(k) + ".json", cases[k].text);
    expect_refused_with(run("cages " + scene), {scene + ": " + cases[k].message}, cases[k].text);
  }
}

TEST(Cli, SubproblemLimit) {
  const auto object = write("c_limit.json", kCShape);
  // Below the estimate: refused before the roadmap is built, with the estimate.
  expect_refused_with(run("cages " + object + " --fingers 3 --max-subproblems 100"),
                      {"n-finger roadmap too large: estimated ", "over the limit of 100 (raise it with --max-subproblems)"},
                      "--max-subproblems 100");
  // The default limit refuses a hopeless run at once (8 fingers on the maze).
  const std::string maze = canonical_path("maze.json");
  const CliRun hopeless = run("cages " + maze + " --fingers 8 --mode squeeze");
  EXPECT_EQ(hopeless.code, 2) << hopeless.err;
  EXPECT_NE(hopeless.err.find("over the limit of 5e+07"), std::string::npos) << hopeless.err;
  // Past the machine's memory no limit helps.
  const CliRun memory = run("cages " + maze + " --fingers 8 --mode squeeze --max-subproblems 1e30");
  EXPECT_EQ(memory.code, 2) << memory.err;
  EXPECT_NE(memory.err.find("MB of memory of this machine"), std::string::npos) << memory.err;
  // Raised above the estimate: it runs.
  const CliRun allowed = run("cages " + object + " --fingers 3 --mode squeeze --max-subproblems 1e9");
  EXPECT_EQ(allowed.code, 0) << allowed.err;
  EXPECT_EQ(allowed.err.find("estimate:"), std::string::npos) << allowed.err;  // small: nothing announced
  EXPECT_EQ(run("cages " + object + " --fingers 3 --max-subproblems -5").code, 2);
}

// The power drill's 9 collision hulls do not unite into a closed manifold: a
// mesh defect (typed, InputErrorKind::kMeshDefect), so the run cages the
// object between scan bounds and its note quotes the refusal.
TEST(Cli, DrillHullsAreRepairedAutomatically) {
  const std::string drill = std::string(CAGING_SOURCE_DIR) + "/tests/data/real/YcbPowerDrill_collision_vhacd.obj";
  const CliRun r = run("cages " + drill + " --max-cells 400");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("refused as it is (the union of the 9 pieces is not a closed manifold surface"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("shape bounds: inner"), std::string::npos) << r.out;
}

// Two fingers too: the estimate is the roadmaps' exact subproblem count
// (cell pairs, facet-cell pairs, fine point pairs, edge-point pairs), so a
// limit one below what the run reports refuses it before allocating.
TEST(Cli, TwoFingerSubproblemLimit) {
  const auto object = write("c_limit2.json", kCShape);
  const JsonRun full = run_json("cages " + object, "c_limit2_result.json");
  ASSERT_EQ(full.code, 0) << full.err;
  const long subproblems = full.json["stats"]["subproblems"].get<long>();
  ASSERT_GT(subproblems, 100);
  const std::string below = std::to_string(subproblems - 1);
  expect_refused_with(run("cages " + object + " --max-subproblems " + below),
                      {"two-finger roadmaps too large: estimated ", "over the limit of"}, "--max-subproblems " + below);
  EXPECT_EQ(run("cages " + object + " --max-subproblems " + std::to_string(subproblems)).code, 0);
}

// Starts the CLI, sends SIGINT after `delay`, and waits up to `limit` for it.
struct Interrupted {
  int code = -1;            ///< exit code, -1 if it did not exit normally
  double stop_seconds = -1;  ///< from the signal to the exit; -1 if it did not stop within the limit
  std::string err;
};

/// Whether process `pid` has a handler for SIGINT (the SigCgt mask of /proc/PID/status).
bool catches_sigint(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("SigCgt:", 0) != 0) continue;
    const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
    return (mask >> (SIGINT - 1)) & 1ULL;
  }
  return false;
}

Interrupted interrupt_after(const std::vector<std::string>& args, std::chrono::milliseconds delay,
                            std::chrono::milliseconds limit) {
  const auto err_path = scratch() / "interrupt_err.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::vector<std::string> argv_text{CAGING_BINARY};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  Interrupted out;
  const int spawned = posix_spawn(&pid, CAGING_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return out;
  // Under load the child can take longer than `delay` just to start; a SIGINT
  // before its handler is installed would kill it (no exit code 130). So wait
  // until /proc shows SIGINT caught, then give it `delay` of work.
  const auto spawned_at = std::chrono::steady_clock::now();
  while (!catches_sigint(pid) && std::chrono::steady_clock::now() - spawned_at < std::chrono::seconds(30))
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGINT);
  const auto sent = std::chrono::steady_clock::now();
  int status = 0;
  bool exited = false;
  while (std::chrono::steady_clock::now() - sent < limit) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited) {  // do not leave it running
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return out;
  }
  out.stop_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  out.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  out.err = slurp(err_path);
  return out;
}

TEST(Cli, InterruptStopsALongRunWithoutAResult) {
  // Five fingers on the convex octahedron with the merged partition (not the
  // default cover, which takes about a second): minutes of subproblems.
  const std::string object = canonical_path("convex_polyhedron.off");
  const auto json = (scratch() / "interrupted.json").string();
  const Interrupted r = interrupt_after({"cages", object, "--fingers", "5", "--decomposition", "merged", "--json", json},
                                        std::chrono::milliseconds(500), std::chrono::milliseconds(2000));
  ASSERT_GE(r.stop_seconds, 0.0) << "did not stop within 2 s of SIGINT";
  RecordProperty("stop_seconds", std::to_string(r.stop_seconds));
  EXPECT_EQ(r.code, 130) << r.err;
  // The estimate is announced (about 2.3e6 subproblems), then the one line.
  EXPECT_NE(r.err.find("estimate: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("caging: interrupted\n"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(json));
  EXPECT_FALSE(fs::exists(json + ".tmp"));
}

TEST(Cli, InterruptStopsAQueryOfManyPlacements) {
  // 200000 placements (squeeze only): seconds of queries.
  std::string text = "[";
  for (int k = 0; k < 200000; ++k) text += std::string(k ? "," : "") + "[[1.1,2],[-0.1,2]]";
  text += "]";
  const auto object = write("c_interrupt.json", kCShape);
  const auto placements = write("many_placements.json", text);
  const auto json = (scratch() / "interrupted_query.json").string();
  const Interrupted r = interrupt_after({"query", object, "--placements", placements, "--json", json},
                                        std::chrono::milliseconds(500), std::chrono::milliseconds(2000));
  ASSERT_GE(r.stop_seconds, 0.0) << "did not stop within 2 s of SIGINT";
  RecordProperty("stop_seconds", std::to_string(r.stop_seconds));
  EXPECT_EQ(r.code, 130) << r.err;
  EXPECT_FALSE(fs::exists(json));
  EXPECT_FALSE(fs::exists(json + ".tmp"));
}

TEST(Cli, InterruptStopsCrosscheckSimulateAndValidate) {
  const std::string maze = canonical_path("maze.json");
  const std::string star = canonical_path("star.json");
  struct Case {
    std::string command;
    std::vector<std::string> args;
  };
  // Minutes of OMPL planning (54 cages, 5 s per planner run) and of physics trials.
  const std::vector<Case> cases{{"crosscheck", {"crosscheck", maze, "--time", "5"}},
                                {"simulate", {"simulate", star, "--trials", "1000"}},
                                {"validate", {"validate", star, "--trials", "1000"}}};
  for (const auto& c : cases) {
    if (!has_subcommand(c.command)) {
      std::printf("%s is not built: skipped\n", c.command.c_str());
      continue;
    }
    const auto json = (scratch() / ("interrupted_" + c.command + ".json")).string();
    auto args = c.args;
    args.insert(args.end(), {"--json", json});
    // 1 s before SIGINT: under a load of ~17 on two cores the program (MuJoCo,
    // Bullet, CGAL loaded) had not always reached main, and so its handler, at 0.5 s.
    const Interrupted r = interrupt_after(args, std::chrono::milliseconds(1000), std::chrono::milliseconds(2000));
    ASSERT_GE(r.stop_seconds, 0.0) << c.command << " did not stop within 2 s of SIGINT";
    RecordProperty(c.command + "_stop_seconds", std::to_string(r.stop_seconds));
    EXPECT_EQ(r.code, 130) << c.command << "\n" << r.err;
    EXPECT_NE(r.err.find("caging: interrupted\n"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(json)) << c.command;
    EXPECT_FALSE(fs::exists(json + ".tmp")) << c.command;
  }
}

// The same input gives the same bytes, run after run and with any thread
// count: two-finger squeezing and stretching and n-finger squeezing.
TEST(Cli, DeterministicAcrossRunsAndThreadCounts) {
  const std::vector<std::string> settings{
      canonical_path("phone.json") + " --mode both",
      canonical_path("culled.off") + " --mode both",
      canonical_path("convex_polygon.json") + " --fingers 4",
      canonical_path("star.json") + " --fingers 3 --constraint \"maxdist 1 3 3\"",
  };
  int k = 0;
  for (const auto& setting : settings) {
    std::vector<std::string> outputs;
    for (const char* threads : {"1", "1", "2"}) {
      const JsonRun r = run_json("cages " + setting + " --threads " + threads, "det" + std::to_string(k++) + ".json");
      ASSERT_EQ(r.code, 0) << setting << "\n" << r.err;
      outputs.push_back(slurp(r.json_path));
    }
    EXPECT_EQ(outputs[0], outputs[1]) << setting << ": two runs differ";
    EXPECT_EQ(outputs[0], outputs[2]) << setting << ": 1 and 2 threads differ";
    EXPECT_NE(outputs[0].find("\"solution_sets\""), std::string::npos);
  }
}

}  // namespace

TEST(Cli, CrossCheckOfNFingerCages) {
  if (!has_subcommand("crosscheck")) GTEST_SKIP() << "crosscheck is not built";
  const std::string object = canonical_path("convex_polygon.json");
  const JsonRun r =
      run_json("crosscheck " + object + " --fingers 3 --dispersion adj2 --time 0.2 --perturbed 0", "xc_nfinger.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("2 cages: 0 consistency failures"), std::string::npos) << r.out;
  const auto& j = r.json;
  EXPECT_EQ(j["fingers"], 3);
  EXPECT_EQ(j["dispersion"], "adj2");
  ASSERT_EQ(j["cages"].size(), 2u);
  for (const auto& c : j["cages"]) {
    EXPECT_EQ(c["consistency"], "pass");
    EXPECT_NEAR(c["consistency_level"].get<double>(), 0.98 * c["critical_value"].get<double>(), 1e-9);
    EXPECT_GE(c["tightness_runs"].get<int>(), 1);
  }
  expect_refused_with(run("crosscheck " + object + " --tightness-runs 0"), {"--tightness-runs"}, "--tightness-runs 0");
}

TEST(Cli, ValidateAndSimulateNFingerCages) {
  // `caging validate` with 3 fingers and adj2 on the convex polygon: both
  // cages run, the JSON names the setting; simulate refuses a placement with
  // the wrong finger count and a finger inside the object with one line each.
  if (!has_subcommand("validate")) GTEST_SKIP() << "validate is not built";
  const std::string object = canonical_path("convex_polygon.json");
  const JsonRun r = run_json("validate " + object +
                                 " --fingers 3 --dispersion adj2 --constraint \"maxdist 1 2 4.2\" --trials 1 --engine "
                                 "bullet --no-control",
                             "validate_nfinger.json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("3 fingers, adj2 dispersion, constraints: maxdist 1 2 4.2"), std::string::npos) << r.out;
  const auto& j = r.json;
  EXPECT_EQ(j["fingers"], 3);
  EXPECT_EQ(j["dispersion"], "adj2");
  ASSERT_EQ(j["constraints"].size(), 1u);
  ASSERT_FALSE(j["cages"].empty());
  EXPECT_EQ(j["summary"]["escapes_within_tolerance"], 0);
  EXPECT_EQ(j["summary"]["invalid_trials"], 0);
  // 10 cages; in 4 the pair held at 4.2 leaves no room for sphere fingers
  // of radius >= 0.001 L clear of the object: untestable, and said so.
  ASSERT_EQ(j["cages"].size(), 10u);
  EXPECT_EQ(j["summary"]["cages_run"], 6);
  EXPECT_EQ(j["summary"]["untestable"], 4);
  for (const auto& c : j["cages"]) {
    if (c.contains("untestable")) continue;
    const auto& b = c["within"]["engines"]["bullet"];
    EXPECT_EQ(b["trials"], 1);
    EXPECT_LE(b["max_dispersion"].get<double>(), c["within"]["setup"]["bound"].get<double>() * (1 + 1e-9));
    ASSERT_EQ(b["max_constraint_violation"].size(), 1u);
    EXPECT_LE(b["max_constraint_violation"][0].get<double>(), 1e-9);
    EXPECT_EQ(c["within"]["setup"]["fingers"], 3);
  }
  const CliRun wrong = run("simulate " + object + " --fingers 3 --placement 1,1,5,5 --trials 1");
  EXPECT_EQ(wrong.code, 2);
  EXPECT_EQ(wrong.err, "caging: --placement: 4 numbers given, expected 6 (3 fingers in 2D)\n");
  expect_refused_with(run("simulate " + object + " --fingers 3 --placement 2,2,5,5,-3,-3 --trials 1"),
                      {"finger 1 is inside the object"}, "simulate, a finger inside");
}
