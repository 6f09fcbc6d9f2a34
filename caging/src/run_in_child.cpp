#include "caging/run_in_child.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "caging/cancellation.h"

namespace caging {
namespace {

// Writes everything or gives up (the parent then sees a short message).
void write_all(int fd, const char* data, std::size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data += n;
    size -= static_cast<std::size_t>(n);
  }
}

// The child's side: one status byte ('0' result, '1' error message), then the bytes.
[[noreturn]] void child_main(int fd, const std::function<std::string()>& work) {
  std::string reply;
  try {
    reply = '0' + work();
  } catch (const std::exception& e) {
    reply = std::string("1") + e.what();
  } catch (...) {
    reply = "1an unknown exception";
  }
  write_all(fd, reply.data(), reply.size());
  ::close(fd);
  _exit(0);  // no atexit handlers, no stdio flush of the parent's buffers
}

std::string describe(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = strsignal(sig);
    return "crashed (signal " + std::to_string(sig) + ", " + (name ? name : "unknown") + ")";
  }
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status)) + " before answering";
  return "stopped unexpectedly";
}

}  // namespace

std::string run_in_child(const std::function<std::string()>& work, const std::string& what) {
  int fds[2];
  if (::pipe(fds) != 0) return work();  // no isolation available: run here
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return work();
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], work);
  }
  ::close(fds[1]);
  std::string reply;
  char buffer[1 << 16];
  bool cancelled = false;
  for (;;) {
    if (cancellation_requested()) {
      cancelled = true;
      ::kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, 100);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (cancelled) throw Cancelled();
  const bool clean_exit = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!clean_exit || reply.empty()) throw std::runtime_error(what + " " + describe(status));
  if (reply[0] != '0') throw std::runtime_error(reply.substr(1));
  return reply.substr(1);
}

}  // namespace caging
