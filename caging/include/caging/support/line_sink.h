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

/// printf into a string, however long.
template <class... Args>
[[nodiscard]] std::string printf_line(const char* pattern, Args... args) {
  const int n = std::snprintf(nullptr, 0, pattern, args...);
  if (n <= 0) return {};
  std::string out(static_cast<std::size_t>(n) + 1, '\0');
  std::snprintf(out.data(), out.size(), pattern, args...);
  out.resize(static_cast<std::size_t>(n));
  return out;
}

}  // namespace caging
