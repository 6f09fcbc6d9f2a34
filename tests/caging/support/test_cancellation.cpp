// Cancellation (Ctrl-C in the CLI): long computations stop with Cancelled
// and write nothing.
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/cancellation.h"
#include "caging/roadmaps/n_finger_caging.h"
#include "caging/io/result_json.h"
#include "caging/support/run_in_child.h"
#include "support/test_shapes.h"

namespace caging {
namespace {

// Each test starts and ends without a pending request.
class Cancellation : public ::testing::Test {
 protected:
  void SetUp() override { clear_cancellation(); }
  void TearDown() override { clear_cancellation(); }
};

TEST_F(Cancellation, ARequestStopsTheRoadmaps) {
  const Object star = test::canonical("star.json");
  request_cancellation();
  EXPECT_THROW(TwoFingerCaging{star}, Cancelled);
  NFingerOptions options;
  options.fingers = 3;
  EXPECT_THROW(NFingerCaging(star, options), Cancelled);
  clear_cancellation();
  EXPECT_EQ(TwoFingerCaging(star).result().solution_sets.size(), 14u);  // the golden count
}

TEST_F(Cancellation, ARequestFromAnotherThreadStopsAParallelRun) {
  // Five fingers on the star's merged partition (its cover takes 0.3 s):
  // about 6e4 subproblems, more than a second of work; the request arrives
  // while the TBB workers solve them, and Cancelled comes out of the parallel loop.
  NFingerOptions options;
  options.fingers = 5;
  options.threads = 2;
  options.cells = SqueezeCells::kMerged;
  std::thread canceller([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    request_cancellation();
  });
  EXPECT_THROW(NFingerCaging(test::canonical("star.json"), options), Cancelled);
  canceller.join();
}

TEST_F(Cancellation, NothingIsWrittenOnceRequested) {
  const auto path = std::filesystem::temp_directory_path() / ("caging_cancel_" + std::to_string(::getpid()) + ".json");
  request_cancellation();
  EXPECT_THROW(write_file_atomically(path.string(), "{}\n"), Cancelled);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  clear_cancellation();
  write_file_atomically(path.string(), "{}\n");
  EXPECT_TRUE(std::filesystem::exists(path));
  std::filesystem::remove(path);
}

// Code run in a child (TetGen) cannot take the program down or hold off Ctrl-C.
TEST_F(Cancellation, ChildProcessCrashesAreErrorsAndRequestsKillIt) {
  EXPECT_EQ(run_in_child([] { return std::string("tets\0and more", 13); }, "work"), std::string("tets\0and more", 13));
  EXPECT_EQ(run_in_child([] { return std::string(1 << 20, 'x'); }, "work").size(), 1u << 20);  // beyond a pipe's buffer
  try {
    (void)run_in_child([]() -> std::string { std::abort(); }, "TetGen");
    FAIL() << "expected runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("TetGen crashed (signal 6", 0), 0u) << e.what();
  }
  try {
    (void)run_in_child([]() -> std::string { throw std::invalid_argument("bad switches"); }, "TetGen");
    FAIL() << "expected runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "bad switches");
  }
  std::thread requester([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    request_cancellation();
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_THROW((void)run_in_child(
                   []() -> std::string {
                     for (;;) pause();  // never answers
                   },
                   "loop"),
               Cancelled);
  requester.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(30));  // not a timing test: it returns at all
}

}  // namespace
}  // namespace caging
