// libFuzzer target: Wavefront OBJ meshes (parse_obj, which validates through validate_mesh).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  caging::fuzz::expect_parsed_object(caging::fuzz::input_text(data, size), caging::parse_obj, "fuzz.obj", 3,
                                     "OBJ gave a 2D object");
  return 0;
}
