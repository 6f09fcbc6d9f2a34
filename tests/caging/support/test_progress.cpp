// Stage progress (caging/support/progress.h): what the handler sees, that a
// run reports its stages, that an error still closes a stage, and that the
// CLI prints progress only on a terminal or when asked (CAGING_PROGRESS=1).
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "caging/roadmaps/two_finger.h"
#include "caging/support/progress.h"
#include "support/scratch_cli.h"
#include "support/test_shapes.h"

namespace {

using caging::ProgressStage;

struct Event {
  std::string stage;
  double fraction;
};

// Records every event while alive; restores the previous handler.
class Recorder {
 public:
  Recorder()
      : previous_(caging::set_progress_handler(
            [this](const std::string& stage, double fraction) { events.push_back({stage, fraction}); })) {}
  ~Recorder() { caging::set_progress_handler(std::move(previous_)); }
  std::vector<Event> events;

 private:
  caging::ProgressHandler previous_;
};

TEST(Progress, AStageReportsItsStartPercentsAndEnd) {
  Recorder r;
  {
    ProgressStage stage("work");
    for (int i = 1; i <= 1000; ++i) stage.step(i, 1000);
  }
  // 0, then 1 % .. 99 % once each (the end is the destructor's), then 1.
  ASSERT_EQ(r.events.size(), 101u);
  EXPECT_EQ(r.events.front().stage, "work");
  EXPECT_EQ(r.events.front().fraction, 0.0);
  for (int p = 1; p <= 99; ++p) EXPECT_DOUBLE_EQ(r.events[static_cast<std::size_t>(p)].fraction, p / 100.0);
  EXPECT_EQ(r.events.back().fraction, 1.0);
}

TEST(Progress, AnErrorStillEndsTheStage) {
  Recorder r;
  try {
    ProgressStage stage("failing");
    stage.step(5, 10);
    throw std::runtime_error("bad");
  } catch (const std::runtime_error&) {
  }
  ASSERT_EQ(r.events.size(), 3u);
  EXPECT_EQ(r.events[1].fraction, 0.5);
  EXPECT_EQ(r.events[2].fraction, 1.0);
}

TEST(Progress, StepsFromTwoThreadsReportEachPercentOnce) {
  Recorder r;
  {
    ProgressStage stage("parallel");
    auto half = [&stage](int from) {
      for (int i = from; i < 20000; i += 2) stage.step(i + 1, 20000);
    };
    std::thread other(half, 1);
    half(0);
    other.join();
  }
  ASSERT_GE(r.events.size(), 3u);
  for (std::size_t k = 2; k + 1 < r.events.size(); ++k) EXPECT_GT(r.events[k].fraction, r.events[k - 1].fraction);
  EXPECT_LE(r.events.size(), 101u);
}

TEST(Progress, AHandlerSeesTheRoadmapStagesAndResultsDoNotChange) {
  caging::CageOptions options;
  const auto object = caging::test::canonical("maze.json");
  std::vector<Event> events;
  caging::CageResult with;
  {
    Recorder r;
    with = caging::TwoFingerCaging(object, options).result();
    events = r.events;
  }
  const caging::CageResult without = caging::TwoFingerCaging(object, options).result();
  // The squeezing and stretching roadmaps each start and end.
  int starts = 0, ends = 0;
  for (const auto& e : events) {
    if (e.stage == "squeezing roadmap" || e.stage == "stretching roadmap") {
      starts += e.fraction == 0.0;
      ends += e.fraction == 1.0;
    }
  }
  EXPECT_EQ(starts, 2);
  EXPECT_EQ(ends, 2);
  ASSERT_EQ(with.solution_sets.size(), without.solution_sets.size());
  ASSERT_FALSE(with.solution_sets.empty());
  for (std::size_t k = 0; k < with.solution_sets.size(); ++k)
    EXPECT_EQ(with.solution_sets[k].critical_value, without.solution_sets[k].critical_value);
}

// Not a terminal: nothing on stderr (scripts and the one-line errors stay
// clean); CAGING_PROGRESS=1: a log line per stage, the output unchanged.
TEST(Progress, TheCliPrintsProgressOnlyWhenAsked) {
  const std::string mesh = std::string(CAGING_SOURCE_DIR) + "/tests/data/real/YcbBanana_collision_vhacd.obj";
  const auto quiet = caging::test::run("cages " + mesh + " --mode squeeze", "env -u CAGING_PROGRESS");
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err.find("progress:"), std::string::npos) << quiet.err;
  const auto logged = caging::test::run("cages " + mesh + " --mode squeeze", "CAGING_PROGRESS=1");
  ASSERT_EQ(logged.code, 0) << logged.err;
  const auto sets_line = [](const std::string& out) { return out.substr(out.find("solution sets:")); };
  ASSERT_NE(quiet.out.find("solution sets:"), std::string::npos) << quiet.out;
  EXPECT_EQ(sets_line(logged.out), sets_line(quiet.out));
  for (const char* stage : {"progress: loading ", "uniting 6 mesh pieces", "progress: decomposition: tetrahedralizing",
                            "progress: decomposition: merging", "progress: squeezing roadmap"})
    EXPECT_NE(logged.err.find(stage), std::string::npos) << stage << "\n" << logged.err;
  EXPECT_EQ(logged.err.find("stretching roadmap"), std::string::npos) << logged.err;
}

}  // namespace
