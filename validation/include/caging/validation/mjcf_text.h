#pragma once
// Numbers and vectors as MJCF attribute text: the validation's scenes and the
// report's views and renderer write their MuJoCo models with these.
#include <cstdio>
#include <string>

#include "caging/geometry/object.h"

namespace caging::validation {

/// v printed with `digits` significant digits (17 round-trips every double).
[[nodiscard]] inline std::string mjcf_number(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// "x y z", each as mjcf_number.
[[nodiscard]] inline std::string mjcf_vector(const Vec3& v, int digits) {
  return mjcf_number(v.x(), digits) + " " + mjcf_number(v.y(), digits) + " " + mjcf_number(v.z(), digits);
}

}  // namespace caging::validation
