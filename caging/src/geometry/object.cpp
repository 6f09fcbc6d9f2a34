#include "caging/geometry/object.h"

namespace caging {

int Object::vertex_count() const {
  if (dimension == 2) {
    std::size_t count = 0;
    for (const auto& polygon : polygons) count += polygon.size();
    for (const auto& ring : nested) count += ring.points.size();
    return static_cast<int>(count);
  }
  return static_cast<int>(mesh.vertices.size());
}

}  // namespace caging
