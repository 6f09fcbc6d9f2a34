// libFuzzer target: Wavefront OBJ meshes (parse_obj, which validates through validate_mesh).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  caging::fuzz::expect_object_or_input_error([&] {
    const caging::Object o = caging::parse_obj(text, "fuzz.obj");
    caging::fuzz::require(o.dimension == 3, "OBJ gave a 2D object");
    caging::fuzz::check_object(o);
  });
  return 0;
}
