// libFuzzer target: OFF meshes (parse_off, which validates through validate_mesh).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  caging::fuzz::expect_parsed_object(caging::fuzz::input_text(data, size), caging::parse_off, "fuzz.off", 3,
                                     "OFF gave a 2D object");
  return 0;
}
