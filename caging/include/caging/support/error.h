#pragma once
#include <stdexcept>
#include <string>

namespace caging {

/// Bad user input (a file, a placement, an option). The CLI turns it into exit
/// code 2 and prints what() as one line. The message names the file (or the
/// option), what is wrong, and where ("line 3, column 7", "face 12", "finger 2").
/// What kind of bad input it is, for a caller that acts on it (the automatic
/// conservative repair of scans) rather than on the words of the message.
enum class InputErrorKind {
  kOther,
  /// A mesh that conservative bounds can enclose (scan_bounds.h): it
  /// self-intersects, is open, non-manifold, has duplicate or inconsistently
  /// oriented faces, or is pieces whose union is not a closed manifold.
  kMeshDefect,
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message, InputErrorKind kind = InputErrorKind::kOther)
      : std::runtime_error(message), kind_(kind) {}
  [[nodiscard]] InputErrorKind kind() const { return kind_; }

 private:
  InputErrorKind kind_;
};

/// Builds "SOURCE: WHAT" (SOURCE omitted when empty).
[[nodiscard]] std::string input_message(const std::string& source, const std::string& what);

/// Throws InputError(input_message(source, what)).
[[noreturn]] void throw_input_error(const std::string& source, const std::string& what);
/// The same, of kind kMeshDefect.
[[noreturn]] void throw_mesh_defect(const std::string& source, const std::string& what);

}  // namespace caging
