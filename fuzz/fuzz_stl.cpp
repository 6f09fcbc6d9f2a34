// libFuzzer target: STL, ASCII and binary (parse_stl, which validates through validate_mesh).
// Each input is tried twice: as raw bytes (format detection, truncation, ASCII
// syntax), and re-framed as a well-formed binary STL (80-byte header, a triangle
// count matching the size) so that arbitrary float triangles reach validate_mesh.
#include <cstring>

#include "fuzz_common.h"

namespace {

void load(const std::string& bytes) {
  caging::fuzz::expect_parsed_object(bytes, caging::parse_stl, "fuzz.stl", 3, "STL gave a 2D object");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  load(caging::fuzz::input_text(data, size));

  // Binary framing: the triangle records (50 bytes each) come from the input.
  const std::size_t count = size / 50;
  if (count == 0 || count > 10000) return 0;
  std::string binary(84 + 50 * count, '\0');
  std::memcpy(binary.data(), "binary fuzz", 11);
  for (int k = 0; k < 4; ++k) binary[80 + static_cast<std::size_t>(k)] = static_cast<char>((count >> (8 * k)) & 0xff);
  std::memcpy(binary.data() + 84, data, 50 * count);
  load(binary);
  return 0;
}
