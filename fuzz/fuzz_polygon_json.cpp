// libFuzzer target: 2D polygon JSON (parse_polygon_json, which validates).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  caging::fuzz::expect_parsed_object(caging::fuzz::input_text(data, size), caging::parse_polygon_json, "fuzz.json", 2,
                                     "polygon JSON gave a 3D object");
  return 0;
}
