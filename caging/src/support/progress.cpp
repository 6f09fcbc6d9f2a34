#include "caging/support/progress.h"

#include <algorithm>
#include <atomic>
#include <memory>
#include <mutex>
#include <utility>

namespace caging {
namespace {

// The handler is copied out under the lock and called without it: a handler
// may take another lock (Python's GIL) or install a new handler itself.
std::mutex progress_mutex;
std::shared_ptr<const ProgressHandler> progress_handler;
std::atomic<bool> progress_installed{false};

void report(const std::string& stage, double fraction) noexcept {
  std::shared_ptr<const ProgressHandler> handler;
  try {
    {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      handler = progress_handler;
    }
    if (handler) (*handler)(stage, fraction);
  } catch (...) {
    // Progress is for the user's eyes only: a failing handler must not stop
    // (or, from a destructor, terminate) the computation.
  }
}

}  // namespace

ProgressHandler set_progress_handler(ProgressHandler handler) {
  auto next = handler ? std::make_shared<const ProgressHandler>(std::move(handler)) : nullptr;
  std::shared_ptr<const ProgressHandler> previous;
  {
    const std::lock_guard<std::mutex> lock(progress_mutex);
    previous = std::exchange(progress_handler, std::move(next));
    progress_installed.store(static_cast<bool>(progress_handler), std::memory_order_relaxed);
  }
  // A stage reporting on another thread may still hold a copy of the old one.
  return previous ? *previous : ProgressHandler{};
}

ProgressStage::ProgressStage(std::string name) : name_(std::move(name)), owner_(std::this_thread::get_id()) {
  active_ = progress_installed.load(std::memory_order_relaxed);
  if (active_) report(name_, 0.0);
}

ProgressStage::~ProgressStage() {
  if (active_) report(name_, 1.0);
}

void ProgressStage::step(long long done, long long total) {
  // Only the thread that opened the stage reports (workers' steps count
  // through `done`), so the percentages it sends never go backwards.
  if (!active_ || total <= 0 || std::this_thread::get_id() != owner_) return;
  const int percent = static_cast<int>(100 * std::min(done, total) / total);
  if (percent <= reported_percent_ || percent >= 100) return;  // the destructor reports the end
  reported_percent_ = percent;
  report(name_, percent / 100.0);
}

}  // namespace caging
