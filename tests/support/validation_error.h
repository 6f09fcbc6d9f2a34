#pragma once
// The message validate_shape_bounds rejects a pair of bounds with (shared by
// the 2D and 3D shape-bounds suites).
#include <string>

#include "caging/geometry/shape_bounds.h"
#include "caging/support/error.h"

namespace caging::test {

/// validate_shape_bounds's InputError message; "no error" when it accepts the bounds.
inline std::string validation_error(const ShapeBounds& b) {
  try {
    validate_shape_bounds(b);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace caging::test
