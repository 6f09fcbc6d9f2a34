#pragma once
#include <stdexcept>
#include <string>

namespace caging {

/// Bad user input (a file, a placement, an option). The CLI turns it into exit
/// code 2 and prints what() as one line. The message names the file (or the
/// option), what is wrong, and where ("line 3, column 7", "face 12", "finger 2").
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

/// Builds "SOURCE: WHAT" (SOURCE omitted when empty).
[[nodiscard]] std::string input_message(const std::string& source, const std::string& what);

/// Throws InputError(input_message(source, what)).
[[noreturn]] void throw_input_error(const std::string& source, const std::string& what);

}  // namespace caging
