#include "caging/support/run_in_child.h"

#include <poll.h>
#include <sys/prctl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>

#include "caging/support/cancellation.h"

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

// The child's side: one status byte ('0' result, '1' error message), then
// the bytes. Nothing may unwind out of it: the child would go on running the
// parent's code.
[[noreturn]] void child_main(int fd, const std::function<std::string()>& work, const std::string& what) noexcept {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // dies with the parent
  try {
    std::string reply;
    try {
      reply = '0' + work();
    } catch (const std::exception& e) {
      reply = std::string("1") + e.what();
    } catch (...) {
      reply = "1" + what + ": an unknown exception";
    }
    write_all(fd, reply.data(), reply.size());
  } catch (...) {
    _exit(1);  // out of memory building the reply: the parent reports it
  }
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
  throw_if_cancelled();
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(what + ": cannot create a pipe: " + std::strerror(errno));
  std::fflush(nullptr);  // the child's copy of pending output must not be written twice
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error(what + ": cannot fork: " + std::strerror(err));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], work, what);
  }
  ::close(fds[1]);
  std::string reply;
  char buffer[1 << 16];
  bool stop = false;  // cancelled, or the pipe failed: kill the child
  std::string failure;
  try {
    for (;;) {
      if (cancellation_requested()) {
        stop = true;
        break;
      }
      pollfd p{fds[0], POLLIN, 0};
      const int ready = ::poll(&p, 1, 100);
      if (ready < 0 && errno == EINTR) continue;
      if (ready < 0) {
        failure = std::string("poll failed: ") + std::strerror(errno);
        stop = true;
        break;
      }
      if (ready == 0) continue;
      const ssize_t n = ::read(fds[0], buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      reply.append(buffer, static_cast<std::size_t>(n));
    }
  } catch (const std::bad_alloc&) {
    failure = "out of memory reading the reply";
    stop = true;
  }
  if (stop) ::kill(pid, SIGKILL);
  ::close(fds[0]);
  int status = 0;
  pid_t waited = 0;
  while ((waited = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
  }
  if (!failure.empty()) throw std::runtime_error(what + ": " + failure);
  throw_if_cancelled();  // also when the child ended as the request came
  if (waited != pid) throw std::runtime_error(what + ": lost its child process (" + std::strerror(errno) + ")");
  const bool clean_exit = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!clean_exit || reply.empty()) throw std::runtime_error(what + " " + describe(status));
  if (reply[0] != '0') throw std::runtime_error(reply.substr(1));
  return reply.substr(1);
}

}  // namespace caging
