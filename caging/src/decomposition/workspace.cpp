#include "caging/decomposition/workspace.h"

#include <stdexcept>

namespace caging {

template <int D>
Workspace<D> make_workspace(const Object& object, const DecompositionOptions& options) {
  if (object.dimension != D) throw std::invalid_argument("make_workspace: dimension mismatch");
  Workspace<D> w;
  if constexpr (D == 2) {
    w.normalization = normalization_2d(object);
    std::vector<std::vector<Vec2>> polygons = object.polygons;
    for (auto& polygon : polygons)
      for (auto& p : polygon) p = w.normalization.to_normalized(p);
    w.decomposition = decompose_2d(polygons, options);
  } else {
    w.normalization = normalization_3d(object);
    TriangleMesh mesh = object.mesh;
    for (auto& p : mesh.vertices) p = w.normalization.to_normalized(p);
    w.decomposition = decompose_3d(mesh, options);
  }
  return w;
}

template <int D>
Workspace<D> make_workspace(const ShapeBounds& bounds, const DecompositionOptions& options) {
  if constexpr (D == 3) {
    if (bounds.inner.dimension != 3 || bounds.outer.dimension != 3)
      throw std::invalid_argument("make_workspace: dimension mismatch");
    Workspace<3> w;
    w.normalization = normalization_3d(bounds.outer);
    auto normalized = [&](TriangleMesh mesh) {
      for (auto& p : mesh.vertices) p = w.normalization.to_normalized(p);
      return mesh;
    };
    w.decomposition = decompose_3d_bounded(normalized(bounds.inner.mesh), normalized(bounds.outer.mesh), options);
    return w;
  } else {
    if (bounds.inner.dimension != 2 || bounds.outer.dimension != 2)
      throw std::invalid_argument("make_workspace: dimension mismatch");
    Workspace<2> w;
    w.normalization = normalization_2d(bounds.outer);
    auto normalized = [&](std::vector<std::vector<Vec2>> polygons) {
      for (auto& polygon : polygons)
        for (auto& p : polygon) p = w.normalization.to_normalized(p);
      return polygons;
    };
    w.decomposition = decompose_2d_bounded(normalized(bounds.inner.polygons), normalized(bounds.outer.polygons), options);
    return w;
  }
}

template Workspace<2> make_workspace<2>(const Object&, const DecompositionOptions&);
template Workspace<2> make_workspace<2>(const ShapeBounds&, const DecompositionOptions&);
template Workspace<3> make_workspace<3>(const ShapeBounds&, const DecompositionOptions&);
template Workspace<3> make_workspace<3>(const Object&, const DecompositionOptions&);

}  // namespace caging
