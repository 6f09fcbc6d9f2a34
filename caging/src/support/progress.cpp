#include "caging/support/progress.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <utility>

namespace caging {
namespace {

std::mutex progress_mutex;
ProgressHandler progress_handler;
std::atomic<bool> progress_installed{false};

void report(const std::string& stage, double fraction) {
  const std::lock_guard<std::mutex> lock(progress_mutex);
  if (progress_handler) progress_handler(stage, fraction);
}

}  // namespace

ProgressHandler set_progress_handler(ProgressHandler handler) {
  const std::lock_guard<std::mutex> lock(progress_mutex);
  std::swap(progress_handler, handler);
  progress_installed.store(static_cast<bool>(progress_handler), std::memory_order_relaxed);
  return handler;
}

ProgressStage::ProgressStage(std::string name) : name_(std::move(name)) {
  active_ = progress_installed.load(std::memory_order_relaxed);
  if (active_) report(name_, 0.0);
}

ProgressStage::~ProgressStage() {
  if (active_) report(name_, 1.0);
}

void ProgressStage::step(long long done, long long total) {
  if (!active_ || total <= 0) return;
  const int percent = static_cast<int>(100 * std::min(done, total) / total);
  if (percent >= 100) return;  // the destructor reports the end
  int previous = reported_percent_.load(std::memory_order_relaxed);
  do {
    if (percent <= previous) return;
  } while (!reported_percent_.compare_exchange_weak(previous, percent, std::memory_order_relaxed));
  report(name_, percent / 100.0);
}

}  // namespace caging
