// libFuzzer target: 2D polygon JSON (parse_polygon_json, which validates).
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  caging::fuzz::expect_object_or_input_error([&] {
    const caging::Object o = caging::parse_polygon_json(text, "fuzz.json");
    caging::fuzz::require(o.dimension == 2, "polygon JSON gave a 3D object");
    caging::fuzz::check_object(o);
  });
  return 0;
}
