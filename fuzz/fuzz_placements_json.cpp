// libFuzzer target: placements, as the CLI and the Python module read them
// (caging/io/placements.h): a JSON array of placements through read_placements (via a file),
// and the same text as a --placement "x1,y1,x2,y2" string through parse_placement.
#include "caging/io/placements.h"
#include "fuzz_common.h"

namespace {

void check(const std::vector<caging::Placement>& placements, int dimension, int fingers) {
  for (const auto& p : placements) {
    caging::fuzz::require(static_cast<int>(p.size()) == fingers, "placement with a wrong number of fingers");
    for (const auto& x : p) {
      caging::fuzz::require(x.size() == dimension, "finger with a wrong number of coordinates");
      for (int i = 0; i < dimension; ++i) caging::fuzz::require(std::isfinite(x(i)), "finger coordinate not finite");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const caging::fuzz::TempDir dir;
  const std::string path = dir.write("placements.json", data, size);
  const std::string text = caging::fuzz::input_text(data, size);
  constexpr int kShapes[][2] = {{2, 2}, {3, 2}, {2, 3}};
  for (const auto& shape : kShapes) {
    const int dimension = shape[0];
    const int fingers = shape[1];
    caging::fuzz::expect_object_or_input_error(
        [&] { check(caging::read_placements(path, dimension, fingers), dimension, fingers); });
    caging::fuzz::expect_object_or_input_error(
        [&] { check({caging::parse_placement(text, dimension, fingers)}, dimension, fingers); });
  }
  return 0;
}
