#pragma once
#include <functional>
#include <string>

namespace caging {

/// Runs `work` in a forked child process and returns the bytes it returned.
///
/// For third-party code that can end the process instead of reporting an
/// error (TetGen 1.5.0 asserts, and its library entry point double-frees on
/// failure): a crash in the child becomes a std::runtime_error in the caller
/// ("WHAT crashed (signal 6, Aborted)"), never the caller's death. An
/// exception thrown by `work` is rethrown as std::runtime_error with its
/// message. A cancellation request (Ctrl-C) kills the child within 0.1 s and
/// throws Cancelled, so uninterruptible library code stays interruptible.
///
/// The child runs only the calling thread (fork), so `work` must not wait for
/// other threads or locks they may hold; allocation is safe (glibc's malloc
/// is reset in the child). The child dies with the parent. If no child can be
/// made (pipe or fork fails), that is the error: the work never runs in the
/// caller. Call it from one thread at a time (a concurrent call's child holds
/// the other's pipe open until it ends). Linux only (prctl).
[[nodiscard]] std::string run_in_child(const std::function<std::string()>& work, const std::string& what);

}  // namespace caging
