#pragma once
// Lines for the user from a library run (table rows, summaries): the CLI
// prints them on stdout, the Python module keeps them in the result.
#include <cstdio>
#include <functional>
#include <string>

namespace caging {

using LineSink = std::function<void(const std::string&)>;

/// Sends a line to the sink, if there is one.
inline void say(const LineSink& sink, const std::string& line) {
  if (sink) sink(line);
}

/// printf into a string (one table row: at most 1023 characters).
template <class... Args>
[[nodiscard]] std::string printf_line(const char* pattern, Args... args) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, pattern, args...);
  return buf;
}

}  // namespace caging
