// libFuzzer target: MuJoCo models (MJCF) through caging::load_mjcf_body, which
// loads them with MuJoCo's own parser and unites the body's collision geoms.
// The input is written to model.xml in a private directory; body "object".
#include "caging/importers/mjcf_body.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const caging::fuzz::TempDir directory;
  const std::string path = directory.write("model.xml", data, size);
  caging::fuzz::expect_object_or_input_error([&] {
    const caging::MjcfBody body = caging::load_mjcf_body(path, "object");
    caging::fuzz::check_object(body.bounds.inner);
    caging::fuzz::check_object(body.bounds.outer);
    caging::fuzz::require(body.geoms > 0, "an MJCF body without geoms was accepted");
  });
  return 0;
}
