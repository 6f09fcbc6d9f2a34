// libFuzzer target: 2D polygon JSON with holes. parse_polygon_json as in
// fuzz_polygon_json, then, for an object with holes, the hole geometry the
// caging run uses (caging/geometry/holes.h): each nested ring lies strictly
// inside the ring it is nested in, and each hole's representative point lies
// in its hole, strictly away from its boundary (or says there is no room).
#include "caging/geometry/holes.h"
#include "fuzz_common.h"

namespace {

void check_holes(const caging::Object& o) {
  using caging::fuzz::require;
  for (const auto& ring : o.nested) {
    const auto& parent = ring.level == 1 ? o.polygons[static_cast<std::size_t>(ring.parent)]
                                         : o.nested[static_cast<std::size_t>(ring.parent)].points;
    require(caging::strictly_inside_ring(parent, ring.points.front()), "nested ring not inside its parent");
  }
  const auto holes = caging::hole_rings(o.nested);
  for (int h = 0; h < static_cast<int>(holes.size()); ++h) {
    const caging::HoleCage c = caging::hole_representative(o.nested, h);
    require(c.clearance >= 0.0 && std::isfinite(c.clearance), "hole representative clearance negative");
    if (c.clearance > 0.0)  // 0: no room found (then the run reports no hole cage)
      require(caging::hole_containing(o.nested, c.point) == h, "hole representative not in its hole");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  caging::fuzz::expect_object_or_input_error([&] {
    const caging::Object o = caging::parse_polygon_json(caging::fuzz::input_text(data, size), "fuzz.json");
    caging::fuzz::require(o.dimension == 2, "polygon JSON gave a 3D object");
    caging::fuzz::check_object(o);
    check_holes(o);
  });
  return 0;
}
