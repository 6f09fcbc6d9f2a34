#pragma once
#include <stdexcept>

namespace caging {

/// Thrown by a long computation that noticed a cancellation request (Ctrl-C
/// in the CLI). Nothing it was computing is valid; the CLI exits with 130.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("interrupted") {}
};

/// Asks every running computation to stop. Async-signal-safe (one lock-free
/// atomic store), so a SIGINT handler may call it.
void request_cancellation() noexcept;

/// Whether a cancellation was requested (one relaxed atomic load: cheap
/// enough to poll once per subproblem).
[[nodiscard]] bool cancellation_requested() noexcept;

/// Forgets a request (tests that cancel on purpose and go on).
void clear_cancellation() noexcept;

/// Throws Cancelled when a cancellation was requested. Long loops call it.
void throw_if_cancelled();

}  // namespace caging
