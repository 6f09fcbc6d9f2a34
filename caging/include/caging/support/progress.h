#pragma once
// Progress of the stages of a long run (loading, repair, bounds,
// decomposition, roadmap), for the user: the CLI draws it on stderr. One
// process-wide handler, as OMPL's output handler and the cancellation flag:
// a stage deep in the core reports without every caller passing a sink
// down. Nothing is reported, at the cost of one atomic load per call, while
// no handler is installed; results never depend on it.
#include <functional>
#include <string>
#include <thread>

namespace caging {

/// Called with a stage's name and how far it is: 0 when it starts, then
/// fractions in (0, 1) (throttled: at most one per percent, increasing), 1
/// when it ends, from the thread that opened the stage (several runs on
/// several threads may call it at once), with no lock of the core held: it
/// may install another handler. What it throws is dropped.
using ProgressHandler = std::function<void(const std::string& stage, double fraction)>;

/// Installs the handler (an empty one removes it); returns the previous one.
ProgressHandler set_progress_handler(ProgressHandler handler);

/// One stage of a run: reported at 0 when made, at 1 when destroyed (also
/// when unwinding from an error), and at the fractions given to `step`.
class ProgressStage {
 public:
  explicit ProgressStage(std::string name);
  ~ProgressStage();
  ProgressStage(const ProgressStage&) = delete;
  ProgressStage& operator=(const ProgressStage&) = delete;

  /// done of total items; reported when it passes the next percent. Any
  /// thread may call it (a parallel loop's workers): only the stage's own
  /// thread's calls report.
  void step(long long done, long long total);

 private:
  std::string name_;
  std::thread::id owner_;
  int reported_percent_ = 0;
  bool active_ = false;
};

}  // namespace caging
