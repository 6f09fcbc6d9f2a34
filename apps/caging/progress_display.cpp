#include "progress_display.h"

#include <chrono>
#include <memory>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <unistd.h>

#include "caging/support/progress.h"

namespace caging::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct OpenStage {
  std::string name;
  Clock::time_point start;
};

// Nested stages (a decomposition inside a repair) form a stack; the line
// shows the innermost with its parents' names.
class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool terminal) : terminal_(terminal) {}

  void operator()(const std::string& stage, double fraction) {
    if (fraction <= 0.0) {
      stack_.push_back({stage, Clock::now()});
      show(0);
      return;
    }
    if (fraction < 1.0) {
      show(static_cast<int>(100 * fraction));
      return;
    }
    const double seconds =
        stack_.empty() ? 0.0 : std::chrono::duration<double>(Clock::now() - stack_.back().start).count();
    if (terminal_) {
      if (!stack_.empty()) stack_.pop_back();
      if (stack_.empty()) std::fprintf(stderr, "\r\033[K");
      else show(-1);
    } else {
      if (seconds >= kLogDoneSeconds) std::fprintf(stderr, "progress: %s: done in %.1f s\n", line().c_str(), seconds);
      if (!stack_.empty()) stack_.pop_back();
    }
    std::fflush(stderr);
  }

 private:
  std::string line() const {
    std::string out;
    for (const auto& s : stack_) out += (out.empty() ? "" : " > ") + s.name;
    return out;
  }

  // percent < 0: the parent again, without a figure.
  void show(int percent) {
    if (terminal_) {
      std::string text = line();
      if (text.size() > 100) text = "..." + text.substr(text.size() - 97);
      if (percent >= 0) text += " " + std::to_string(percent) + "%";
      std::fprintf(stderr, "\r\033[K%s", text.c_str());
    } else if (percent == 0) {
      std::fprintf(stderr, "progress: %s\n", line().c_str());
      last_line_ = Clock::now();
    } else if (Clock::now() - last_line_ >= std::chrono::seconds(kLogLineSeconds)) {
      // A log gets a line every few seconds of a long stage.
      std::fprintf(stderr, "progress: %s: %d%%\n", line().c_str(), percent);
      last_line_ = Clock::now();
    }
    std::fflush(stderr);
  }

  static constexpr double kLogDoneSeconds = 1.0;
  static constexpr int kLogLineSeconds = 5;
  bool terminal_;
  std::vector<OpenStage> stack_;
  Clock::time_point last_line_ = Clock::now();
};

}  // namespace

void install_progress_display() {
  const char* asked = std::getenv("CAGING_PROGRESS");
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  if (asked != nullptr && std::string(asked) == "0") return;
  if (!terminal && (asked == nullptr || std::string(asked) != "1")) return;
  auto display = std::make_shared<ProgressDisplay>(terminal);
  set_progress_handler([display](const std::string& stage, double fraction) { (*display)(stage, fraction); });
}

}  // namespace caging::cli
