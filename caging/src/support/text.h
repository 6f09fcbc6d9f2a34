#pragma once
// Pieces of the core's messages: numbers that read back exactly, counted
// words, axis names. Private to the core (no public header needs them).
#include <cstddef>
#include <cstdio>
#include <string>

namespace caging {

/// The double as text that reads back as the same double (17 significant digits).
inline std::string round_trip_number(double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

/// "1 piece", "3 pieces".
inline std::string plural(std::size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

/// The names of the coordinate axes, for messages.
inline constexpr const char* kAxisName[3] = {"x", "y", "z"};

}  // namespace caging
