#pragma once
// The core's stage progress (caging/support/progress.h) on stderr: a line
// redrawn in place on a terminal, plain lines in a log when asked for
// (CAGING_PROGRESS=1: a stage's start, its percentage every 5 s, its end
// when it took a second or more), nothing otherwise (CAGING_PROGRESS=0, or stderr is
// not a terminal), so that scripts and tests see only the one-line errors.

namespace caging::cli {

/// Installs the display for the process when stderr is a terminal or
/// CAGING_PROGRESS=1 (never when CAGING_PROGRESS=0).
void install_progress_display();

}  // namespace caging::cli
