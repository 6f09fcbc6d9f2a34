// libFuzzer target: scene JSON through caging::load_scene (which reads a file).
// The input is written to scene.json in a private directory that also holds a
// few valid objects, so that scenes naming them reach the object loaders.
#include <filesystem>

#include "caging/io/scene.h"
#include "fuzz_common.h"

#ifndef CAGING_FUZZ_OBJECTS_DIR
#error "CAGING_FUZZ_OBJECTS_DIR must name the directory of objects the scenes may refer to"
#endif

namespace {

const caging::fuzz::TempDir& directory() {
  static const caging::fuzz::TempDir dir;
  static const bool populated = [] {
    for (const auto& entry : std::filesystem::directory_iterator(CAGING_FUZZ_OBJECTS_DIR))
      if (entry.is_regular_file())
        std::filesystem::copy_file(entry.path(), dir.file(entry.path().filename().string()),
                                   std::filesystem::copy_options::overwrite_existing);
    return true;
  }();
  (void)populated;
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = directory().write("scene.json", data, size);
  caging::fuzz::expect_object_or_input_error([&] {
    const caging::Scene scene = caging::load_scene(path);
    caging::fuzz::check_object(scene.object);
    caging::fuzz::require(scene.fingers >= 2, "scene with fewer than 2 fingers");
    if (scene.mode)
      caging::fuzz::require(*scene.mode == "squeeze" || *scene.mode == "stretch" || *scene.mode == "both",
                            "scene with an unknown mode");
  });
  return 0;
}
