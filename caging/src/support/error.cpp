#include "caging/support/error.h"

namespace caging {

std::string input_message(const std::string& source, const std::string& what) {
  std::string message = source.empty() ? what : source + ": " + what;
  // The CLI prints the message as one line: no control characters may break it.
  for (char& c : message) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) c = ' ';
  }
  return message;
}

void throw_input_error(const std::string& source, const std::string& what) {
  throw InputError(input_message(source, what));
}

void throw_mesh_defect(const std::string& source, const std::string& what) {
  throw InputError(input_message(source, what), InputErrorKind::kMeshDefect);
}

}  // namespace caging
