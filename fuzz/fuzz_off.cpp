// libFuzzer target: OFF meshes (parse_off, which validates through validate_mesh).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  caging::fuzz::expect_object_or_input_error([&] {
    const caging::Object o = caging::parse_off(text, "fuzz.off");
    caging::fuzz::require(o.dimension == 3, "OFF gave a 2D object");
    caging::fuzz::check_object(o);
  });
  return 0;
}
