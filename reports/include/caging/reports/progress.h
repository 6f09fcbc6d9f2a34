#pragma once
// Progress of a long run on stderr: a redrawn counter and bar when stderr is
// a terminal, one plain line per step otherwise (logs, CI).
#include <cstdio>
#include <string>

namespace caging::reports {

class Progress {
 public:
  /// `out` is usually stderr; `terminal` selects the redrawn bar. quiet: print nothing.
  Progress(std::FILE* out, bool terminal, bool quiet = false);
  /// For stderr, detecting a terminal with isatty.
  [[nodiscard]] static Progress on_stderr(bool quiet = false);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void set_total(int total);
  /// Item `index` (from 0) of the total is being worked on; `what` says what.
  void update(int index, const std::string& what);
  /// On a terminal, the current item's line again with `detail` after it (a
  /// stage of the core's computation; empty: none). Nothing in a log.
  void detail(const std::string& detail);
  /// A line that stays (a warning, a summary).
  void message(const std::string& line);
  void finish();

 private:
  std::FILE* out_;
  bool terminal_;
  bool quiet_;
  int total_ = 0;
  bool bar_shown_ = false;
  int index_ = 0;
  std::string what_;
  void draw(const std::string& detail);
};

}  // namespace caging::reports
