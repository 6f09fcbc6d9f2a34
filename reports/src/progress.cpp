#include "caging/reports/progress.h"

#include <algorithm>

#include <unistd.h>

namespace caging::reports {

Progress::Progress(std::FILE* out, bool terminal, bool quiet) : out_(out), terminal_(terminal), quiet_(quiet) {}

Progress Progress::on_stderr(bool quiet) { return Progress(stderr, ::isatty(STDERR_FILENO) == 1, quiet); }

Progress::~Progress() { finish(); }

void Progress::set_total(int total) { total_ = std::max(total, 0); }

void Progress::update(int index, const std::string& what) {
  if (quiet_) return;
  index_ = index;
  what_ = what;
  if (terminal_) {
    draw("");
  } else {
    std::fprintf(out_, "report: [%d/%d] %s\n", index + 1, std::max(total_, 1), what.c_str());
    std::fflush(out_);
  }
}

void Progress::detail(const std::string& detail) {
  if (quiet_ || !terminal_ || !bar_shown_) return;
  draw(detail);
}

void Progress::draw(const std::string& detail) {
  const int total = std::max(total_, 1);
  constexpr int kWidth = 24;
  const int filled = std::clamp(index_ * kWidth / total, 0, kWidth);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kWidth - filled), '-');
  std::string text = what_.size() > 60 ? what_.substr(0, 57) + "..." : what_;
  if (!detail.empty()) text += " | " + (detail.size() > 60 ? "..." + detail.substr(detail.size() - 57) : detail);
  std::fprintf(out_, "\r\033[K[%s] %d/%d %s", bar.c_str(), index_ + 1, total, text.c_str());
  bar_shown_ = true;
  std::fflush(out_);
}

void Progress::message(const std::string& line) {
  if (quiet_) return;
  if (bar_shown_) std::fprintf(out_, "\r\033[K");
  std::fprintf(out_, "%s\n", line.c_str());
  bar_shown_ = false;
  std::fflush(out_);
}

void Progress::finish() {
  if (quiet_ || !bar_shown_) return;
  std::fprintf(out_, "\r\033[K");
  std::fflush(out_);
  bar_shown_ = false;
}

}  // namespace caging::reports
