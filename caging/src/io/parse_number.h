#pragma once
// The number a whole piece of text spells, for the scene and placement readers.
#include <cctype>
#include <cstddef>
#include <exception>
#include <optional>
#include <string>
#include <type_traits>

namespace caging::internal {

/// std::stol (Number = long) or std::stod (double) of `text`, or nothing when
/// it is no number, out of range, or followed by other characters.
/// `trailing_space`: whitespace after the number is allowed (as it is before:
/// std::sto* skips it); it is skipped even where no number was read, so that
/// text of whitespace only reads as 0 (the placement reader's behaviour, kept).
template <typename Number>
std::optional<Number> whole_number(const std::string& text, bool trailing_space = false) {
  static_assert(std::is_same_v<Number, long> || std::is_same_v<Number, double>);
  std::size_t used = 0;
  Number v = 0;
  try {
    if constexpr (std::is_same_v<Number, long>) v = std::stol(text, &used);
    else v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (trailing_space)
    while (used < text.size() && std::isspace(static_cast<unsigned char>(text[used]))) ++used;
  if (used == 0 || used != text.size()) return std::nullopt;
  return v;
}

}  // namespace caging::internal
