#pragma once
// The inputs the disc (offset.cpp) and the sphere (offset_3d.cpp) growths share.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "caging/support/error.h"

namespace caging::internal {

/// Throws InputError unless the finger radius is a finite number >= 0.
inline void check_finger_radius(double radius) {
  char r[64];
  std::snprintf(r, sizeof r, "%.17g", radius);
  if (!std::isfinite(radius) || radius < 0.0)
    throw InputError(std::string("finger radius: must be a finite number >= 0, got ") + r);
}

/// Throws std::invalid_argument unless the rounding margin is in [0, 0.01)
/// (`who`: the growth, for the message).
inline void check_growth_margin(double margin, const char* who) {
  if (!(margin >= 0.0 && margin < 0.01))
    throw std::invalid_argument(std::string(who) + ": margin must be in [0, 0.01)");
}

}  // namespace caging::internal
